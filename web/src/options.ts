// The options the loader handles itself (LOADER_KEYS: persist, lazy), taken
// out of mount()'s options, a query string or an element's data-* before the
// rest goes to the core. Pure, but for prefersReducedMotion().

import { LESSONS, LOADER_KEYS, QUERY_ONLY_KEY, type Mat4LabOptions } from "./generated";

/** A key the loader handles itself. */
export type LoaderKey = keyof typeof LOADER_KEYS;
/** The loader's own options, read. */
export type LoaderFlags = Record<LoaderKey, boolean>;

/** The loader's keys, in LOADER_KEYS' order. */
export const LOADER_KEY_LIST = Object.keys(LOADER_KEYS) as LoaderKey[];

/** A boolean option: absent is `fallback`, `false` and the text "false" are false, anything else true. */
export function flag(value: unknown, fallback: boolean): boolean {
  if (value === undefined) return fallback;
  return !(value === false || String(value).trim() === "false");
}

/** Whether the page asks for reduced motion (the widget then starts still unless `animate` is set). */
export function prefersReducedMotion(): boolean {
  return window.matchMedia?.("(prefers-reduced-motion: reduce)").matches ?? false;
}

/** The core's options (what the wasm's start() and set() take), as given. */
export type CoreOptions = Record<string, unknown>;

/**
 * Splits mount() options into the core's options and the loader's (LOADER_KEYS,
 * with their defaults). `reducedMotion` is asked only when `animate` is not set.
 */
export function splitOptions(
  options: Mat4LabOptions | null | undefined,
  reducedMotion: () => boolean,
): { core: CoreOptions } & LoaderFlags {
  const core: CoreOptions = { ...(options ?? {}) };
  const flags = {} as LoaderFlags;
  for (const key of LOADER_KEY_LIST) flags[key] = flag(core[key], LOADER_KEYS[key]);
  for (const key of LOADER_KEY_LIST) delete core[key];
  if (!("animate" in core) && reducedMotion()) core.animate = false;
  return { core, ...flags };
}

/**
 * The same for a query string: the loader's keys are taken out of it (their
 * defaults are LOADER_KEYS' unless `defaults` says otherwise), and
 * `animate=false` is added under reduced motion unless the query sets
 * `animate` or is a share link's `state`.
 */
export function splitQuery(
  query: string,
  defaults: Partial<LoaderFlags>,
  reducedMotion: () => boolean,
): { query: string } & LoaderFlags {
  const fallback: LoaderFlags = { ...LOADER_KEYS, ...defaults };
  const flags: LoaderFlags = { ...fallback };
  const kept: string[] = [];
  let animate = false;
  let state = false;
  for (const pair of String(query).replace(/^\?/, "").split("&")) {
    if (pair === "") continue;
    const [rawKey = "", ...rest] = pair.split("=");
    let key = rawKey;
    try {
      key = decodeURIComponent(rawKey.replace(/\+/g, " "));
    } catch {
      // Kept as typed; the core names it.
    }
    // The page's backend choice (build.ts), not an option of the widget.
    if (key === "mat4lab_backend") continue;
    if (isLoaderKey(key)) {
      flags[key] = flag(decodeURIComponent(rest.join("=")), fallback[key]);
      continue;
    }
    animate ||= key === "animate";
    state ||= key === QUERY_ONLY_KEY;
    kept.push(pair);
  }
  if (!animate && !state && reducedMotion()) kept.push("animate=false");
  return { query: kept.length ? `?${kept.join("&")}` : "", ...flags };
}

function isLoaderKey(key: string): key is LoaderKey {
  // (Not Object.hasOwn: Safari 15.0-15.3, which the no-SIMD build serves, lacks it.)
  return Object.prototype.hasOwnProperty.call(LOADER_KEYS, key);
}

/**
 * The options of an auto-mounted element: its data-* attributes (its
 * `dataset`), as text. HTML spells a two-word key with a hyphen
 * (`data-angle-unit`, which the dataset calls `angleUnit`); the option is
 * `angle_unit`, so capitals become `_` + lower case (`data-angle_unit` works too).
 */
export function datasetOptions(dataset: DOMStringMap | Record<string, string | undefined>): Record<string, string | undefined> {
  const options: Record<string, string | undefined> = {};
  for (const [key, value] of Object.entries(dataset)) {
    if (key !== "mat4lab") options[key.replace(/[A-Z]/g, (c) => `_${c.toLowerCase()}`)] = value;
  }
  return options;
}

/** A lesson's title (for the canvas's label and the mirror); an unknown id stands for itself. */
export function lessonTitle(id: string): string {
  return LESSONS.find((l) => l.id === id)?.title ?? id;
}
