// Persistence: each widget's state in localStorage (unless `persist: false`),
// under a key of the page's path, the query it was mounted from and the
// element's id (or its index among the page's widgets).

/** The prefix of every key (a new version of the stored state would get a new one). */
export const STORAGE_PREFIX = "mat4lab:v1:";

/** The key of a widget on page `path`, mounted from query `extra` (or ""), in the element known as `id`. */
export function storageKeyFor(path: string, extra: string, id: string): string {
  return `${STORAGE_PREFIX}${path}${extra}#${id}`;
}

/** How an element is known in its key: its id, or `#` and its index among the page's widgets. */
export function elementKeyId(id: string, index: () => number): string {
  return id || `#${index()}`;
}

/** The storage key of the widget in `element` (see storageKeyFor()). */
export function storageKey(element: Element, extra = ""): string {
  const id = elementKeyId(element.id, () => [...document.querySelectorAll("[data-mat4lab], .mat4lab-host")].indexOf(element));
  return storageKeyFor(location.pathname, extra, id);
}

export function storageGet(key: string): string | null {
  try {
    return localStorage.getItem(key);
  } catch {
    return null;
  }
}

export function storageSet(key: string, value: string | null): void {
  try {
    if (value === null) localStorage.removeItem(key);
    else localStorage.setItem(key, value);
  } catch {
    // Storage full or forbidden (private mode, sandboxed iframe): keep going.
  }
}
