// The widget's element: its reserved size and placeholder, its canvas, and
// the errors, notices and messages shown in it. Nothing is inserted as HTML:
// option strings only ever reach textContent.

import { download, megabytes } from "./download";

/** How long a notice ("Graphics were reset…") stays (ms). */
export const NOTICE_MS = 10_000;
/** How the keyboard moves in and out of a widget (see InputGuards in guards.ts). */
export const KEYBOARD_HINT = "Tab moves through its controls; Escape, then Tab, leaves it.";

/** Styles of a visually hidden element that screen readers still read. */
export const VISUALLY_HIDDEN: Record<string, string> = {
  position: "absolute",
  width: "1px",
  height: "1px",
  overflow: "hidden",
  clip: "rect(0 0 0 0)",
  "white-space": "nowrap",
};

/** Sets styles through the CSSOM (allowed under a strict CSP, unlike style="" attributes). */
export function css(el: ElementCSSInlineStyle, props: Record<string, string>): void {
  for (const [k, v] of Object.entries(props)) el.style.setProperty(k, v);
}

/** A new `div` of class `className` with ARIA role `role` and styles `props` (not yet in the page). */
export function box(className: string, role: string, props: Record<string, string>): HTMLDivElement {
  const div = document.createElement("div");
  div.className = className;
  div.setAttribute("role", role);
  css(div, props);
  return div;
}

/** The panic message in `element`, with a Reload button (in an iframe it reloads just that). */
export function showCrash(element: Element, text: string): void {
  showError(element, text);
  const box = element.querySelector(":scope > .mat4lab-error");
  if (box && !box.querySelector(":scope > button.mat4lab-reload")) {
    const button = document.createElement("button");
    button.type = "button";
    button.className = "mat4lab-reload";
    button.textContent = "Reload";
    button.addEventListener("click", () => location.reload());
    css(button, { "margin-left": "0.5em" });
    box.append(" ", button);
  }
}

/** A short notice over the widget (role=status), removed after NOTICE_MS. */
export function showNotice(element: Element, text: string): void {
  element.querySelector(":scope > .mat4lab-notice")?.remove();
  const notice = box("mat4lab-notice", "status", {
    position: "absolute",
    top: "8px",
    left: "50%",
    transform: "translateX(-50%)",
    padding: "0.4em 0.8em",
    "border-radius": "6px",
    background: "rgba(20, 20, 30, 0.85)",
    color: "#fff",
    font: "13px/1.4 system-ui, sans-serif",
    "pointer-events": "none",
    "z-index": "5",
  });
  notice.textContent = text;
  element.append(notice);
  setTimeout(() => notice.remove(), NOTICE_MS);
}

export function showError(element: Element, text: string): void {
  element.querySelector(":scope > canvas.mat4lab-canvas")?.remove();
  element.querySelector(":scope > .mat4lab-loading")?.remove();
  let shown = element.querySelector(":scope > .mat4lab-error");
  if (!shown) {
    shown = box("mat4lab-error", "alert", {
      padding: "1em",
      border: "1px solid #c33",
      "border-radius": "6px",
      background: "#fff4f4",
      color: "#611",
      font: "14px/1.4 system-ui, sans-serif",
    });
    element.append(shown);
  }
  shown.textContent = text;
  element.classList.add("mat4lab-failed");
}

/** A visually hidden live region with the startup messages (the canvas shows them too). */
export function showMessages(element: Element, messages: string[]): void {
  element.querySelector(":scope > .mat4lab-messages")?.remove();
  if (messages.length === 0) return;
  const list = box("mat4lab-messages", "status", VISUALLY_HIDDEN);
  list.textContent = messages.join("\n");
  element.append(list);
}

/**
 * Below this width (CSS px) the widget puts its 3D view above its panel
 * (`NARROW_WIDTH` in crates/mat4lab-ui/src/app.rs).
 */
export const NARROW_WIDTH = 560;

/**
 * The height (CSS px) of a widget whose element has none of its own, for its
 * `width` and the viewport's `viewportHeight`: 540 side by side; narrower,
 * where the view sits above the panel, 1.8 × the width (the view about as
 * tall as wide, the panel below it), up to 760, and no more than 90 % of
 * the viewport (a phone shows it whole), but never under 540.
 */
export function autoHeight(width: number, viewportHeight: number): number {
  if (!(width > 0) || width >= NARROW_WIDTH) return 540;
  const tall = Math.min(width * 1.8, 760, viewportHeight * 0.9);
  return Math.round(Math.max(540, tall));
}

/**
 * Reserves the widget's size before it starts (no layout jump when it does)
 * and shows a placeholder with the download's progress.
 */
export function reserve(element: Element): void {
  if (element.classList.contains("mat4lab-host")) return;
  element.classList.add("mat4lab-host");
  const styled = element as Element & ElementCSSInlineStyle;
  if (getComputedStyle(element).position === "static") css(styled, { position: "relative" });
  // An element without a height of its own gets a usable one, for its width
  // (again when that changes: a phone turned, a column reflowed).
  if (element.clientHeight < 120) {
    const fit = (): void => css(styled, { height: `${autoHeight(element.clientWidth, window.innerHeight)}px` });
    fit();
    if (typeof ResizeObserver === "function") new ResizeObserver(fit).observe(element);
  }
  if (element.querySelector(":scope > .mat4lab-loading")) return;
  const placeholder = document.createElement("div");
  placeholder.className = "mat4lab-loading";
  css(placeholder, {
    position: "absolute",
    inset: "0",
    display: "flex",
    "flex-direction": "column",
    "align-items": "center",
    "justify-content": "center",
    gap: "0.5em",
    font: "14px/1.4 system-ui, sans-serif",
    color: "#555",
    background: "rgba(128, 128, 128, 0.08)",
  });
  const label = document.createElement("div");
  const bar = document.createElement("progress");
  bar.className = "mat4lab-progress";
  bar.setAttribute("aria-label", "Mat4 Lab download");
  // Hidden until the download knows its size: an indeterminate bar animates,
  // and each one repainted the page at every frame while the page waited for
  // the WebGPU adapter, in the same GPU process, which delayed the wasm
  // request. The label says "Mat4 Lab" meanwhile.
  css(bar, { width: "min(60%, 20em)", visibility: "hidden" });
  placeholder.append(label, bar);
  const update = (): void => {
    if (!placeholder.isConnected) {
      download.listeners.delete(update);
      return;
    }
    if (download.done) {
      label.textContent = "Mat4 Lab";
      css(bar, { display: "none" });
    } else if (download.loaded > 0) {
      label.textContent = download.total
        ? `Loading Mat4 Lab… ${megabytes(download.loaded)} of ${megabytes(download.total)}`
        : `Loading Mat4 Lab… ${megabytes(download.loaded)}`;
      if (download.total) {
        css(bar, { visibility: "visible" });
        bar.max = download.total;
        bar.value = Math.min(download.loaded, download.total);
      }
    } else {
      label.textContent = "Mat4 Lab";
    }
  };
  element.append(placeholder);
  download.listeners.add(update);
  update();
}

/** A new canvas for the widget in `element` (the first, or after a restart). */
export function newCanvas(element: Element): HTMLCanvasElement {
  const canvas = document.createElement("canvas");
  canvas.className = "mat4lab-canvas";
  canvas.setAttribute("aria-label", `Mat4 Lab: interactive 4×4 matrix widget. ${KEYBOARD_HINT}`);
  css(canvas, { display: "block", width: "100%", height: "100%" });
  element.append(canvas);
  return canvas;
}
