// Starting a widget in an element: when it is near the viewport (if lazy), on
// the page's wasm instance, in its start turn, without taking the focus.

import { hostingWarning } from "./build";
import { reserve, showError, showMessages, showNotice } from "./dom";
import { installGate } from "./frames";
import { type Glue, type Instance, type RustWidget, loadWasm } from "./instance";
import { lazyStarts, nearViewport, whenNearViewport } from "./lazy";
import { countedStart, widgetCanvas } from "./live";
import { storageKey } from "./storage";
import { startTurn } from "./turns";
import { type Author, Widget } from "./widget";

/** Starts the Rust widget on a canvas (from options or from a query). */
export type Starter = (glue: Glue, canvas: HTMLCanvasElement) => Promise<RustWidget>;

function prepare(element: Element | null): HTMLCanvasElement {
  if (!(element instanceof Element)) {
    throw new TypeError("Mat4 Lab mount(): the first argument must be an element or a CSS selector");
  }
  element.mat4lab?.destroy();
  lazyStarts.delete(element);
  nearViewport?.unobserve(element);
  element.querySelector(":scope > .mat4lab-error")?.remove();
  element.querySelector(":scope > .mat4lab-messages")?.remove();
  element.classList.remove("mat4lab-failed");
  reserve(element);
  return widgetCanvas(element);
}

/**
 * A User Timing mark "mat4lab start" (its detail: the element's id) as a
 * widget's start begins: seen in the browser's performance tools, and by the
 * tests of the start turns.
 */
function markStart(element: Element): void {
  try {
    performance.mark("mat4lab start", { detail: element.id || null });
  } catch {
    // An older browser without mark details: no mark.
  }
}

/** Starts a widget in `target` (an element or a selector) with `starter`; see mount(). */
export async function mountWith(target: Element | string, author: Author, persist: boolean, lazy: boolean, starter: Starter): Promise<Widget> {
  const found = typeof target === "string" ? document.querySelector(target) : target;
  // A lazy widget keeps its place (reserve()) until it comes near the viewport.
  if (lazy && found instanceof Element) {
    reserve(found);
    await whenNearViewport(found);
  }
  let canvas = prepare(found);
  const element = found as Element;
  let w: RustWidget;
  let inst: Instance;
  /** Ends this widget's start turn (see startTurn()). */
  let endTurn: (() => void) | null = null;
  try {
    installGate();
    inst = await loadWasm();
    endTurn = await startTurn();
    for (;;) {
      markStart(element);
      inst.starting.add(element);
      try {
        const glue = inst.glue;
        const c = canvas;
        w = await countedStart(() => starter(glue, c), element);
      } finally {
        inst.starting.delete(element);
      }
      if (!inst.dead) break;
      // The instance panicked while this widget started: start it on a fresh one
      // (unless it was this start that panicked).
      const crash = element.querySelector(":scope > .mat4lab-error");
      if (crash) throw new Error(crash.firstChild?.textContent ?? "Mat4 Lab stopped after an internal error");
      canvas.remove();
      canvas = widgetCanvas(element);
      inst = await loadWasm();
    }
  } catch (e) {
    const why = e instanceof Error ? e.message : String(e);
    const text = why.startsWith("Mat4 Lab") ? why : `Mat4 Lab could not start: ${why}`;
    console.error(text);
    showError(element, text);
    endTurn?.();
    throw new Error(text, { cause: e });
  }
  const key = persist ? storageKey(element, author.query !== undefined ? author.query : "") : null;
  const handle = new Widget(element, w, { author, storageKey: key, canvas, instance: inst, onFirstFrame: endTurn });
  element.mat4lab = handle;
  handle._restore();
  handle._started();
  showMessages(element, handle.messages);
  if (hostingWarning) showNotice(element, hostingWarning);
  console.info(`Mat4 Lab: widget started with ${handle.backend}`);
  return handle;
}
