// Mat4 Lab loader: `mount()`, the auto-mount of `[data-mat4lab]` elements, and
// `mountFromQuery()` for embed.html. An ES module with no dependencies and
// nothing inline, so it runs under `script-src 'self' 'wasm-unsafe-eval'`.
//
// The wasm is fetched and compiled once per page (on the first mount) and
// shared by every widget. Matrices are returned by rows: `matrix()[i][j]` is
// M_ij (the Rust side stores column-major; the conversion happens there).
//
// Events: `on("change", cb)` fires after each change the student makes in the
// widget (typing, the slider, Play/Pause), with the new state. It does NOT fire
// for `set()`: the caller already knows, and two widgets kept in sync through
// `on("change") -> other.set()` cannot loop. Listeners run in a microtask, so a
// listener may call `set()` on any widget.

import init, { start, startFromQuery, setPanicListener } from "./mat4lab_web.js";

/** @type {Promise<void> | null} */
let wasmReady = null;
/** Live widgets, to show a message in each if the shared wasm panics. */
const live = new Set();

function loadWasm() {
  wasmReady ??= init({ module_or_path: new URL("./mat4lab_web_bg.wasm", import.meta.url) }).then(() => {
    setPanicListener(onPanic);
  });
  return wasmReady;
}

function onPanic(message) {
  const text =
    `Mat4 Lab stopped after an internal error (${message}). ` +
    "Reload the page to start it again.";
  console.error(text);
  for (const w of live) showError(w.element, text);
}

/** Sets styles through the CSSOM (allowed under a strict CSP, unlike style="" attributes). */
function css(el, props) {
  for (const [k, v] of Object.entries(props)) el.style.setProperty(k, v);
}

function showError(element, text) {
  element.querySelector(":scope > canvas.mat4lab-canvas")?.remove();
  let box = element.querySelector(":scope > .mat4lab-error");
  if (!box) {
    box = document.createElement("div");
    box.className = "mat4lab-error";
    box.setAttribute("role", "alert");
    css(box, {
      padding: "1em",
      border: "1px solid #c33",
      "border-radius": "6px",
      background: "#fff4f4",
      color: "#611",
      font: "14px/1.4 system-ui, sans-serif",
    });
    element.append(box);
  }
  box.textContent = text;
  element.classList.add("mat4lab-failed");
}

/** A visually hidden live region with the startup messages (the canvas shows them too). */
function showMessages(element, messages) {
  if (messages.length === 0) return;
  const box = document.createElement("div");
  box.className = "mat4lab-messages";
  box.setAttribute("role", "status");
  css(box, {
    position: "absolute",
    width: "1px",
    height: "1px",
    overflow: "hidden",
    clip: "rect(0 0 0 0)",
    "white-space": "nowrap",
  });
  box.textContent = messages.join("\n");
  element.append(box);
}

function prepare(element) {
  if (!(element instanceof Element)) {
    throw new TypeError("Mat4 Lab mount(): the first argument must be an element or a CSS selector");
  }
  element.mat4lab?.destroy();
  element.querySelector(":scope > .mat4lab-error")?.remove();
  element.querySelector(":scope > .mat4lab-messages")?.remove();
  element.classList.remove("mat4lab-failed");
  element.classList.add("mat4lab-host");
  if (getComputedStyle(element).position === "static") css(element, { position: "relative" });
  // An element without a height of its own gets a usable one.
  if (element.clientHeight < 120) css(element, { height: "540px" });
  const canvas = document.createElement("canvas");
  canvas.className = "mat4lab-canvas";
  canvas.setAttribute("aria-label", "Mat4 Lab: interactive 4×4 matrix widget");
  css(canvas, { display: "block", width: "100%", height: "100%" });
  element.append(canvas);
  return canvas;
}

/** The handle of one widget (see mat4lab.d.ts). */
class Mat4LabWidget {
  #w;
  #listeners = new Set();

  constructor(element, w) {
    this.element = element;
    this.#w = w;
    w.setChangeListener((stateJson) => {
      queueMicrotask(() => {
        const state = JSON.parse(stateJson);
        for (const cb of [...this.#listeners]) {
          try {
            cb(state);
          } catch (e) {
            console.error("Mat4 Lab: a change listener threw", e);
          }
        }
      });
    });
  }

  /** The lesson's result as 4 rows: `matrix()[i][j]` is M_ij. */
  matrix() {
    return this.#w.matrix();
  }

  /** Sets options strictly; throws an Error naming the key, and changes nothing, on bad input. */
  set(options) {
    this.#w.set(options);
  }

  /** The JSON options that reproduce this view exactly. */
  state() {
    return JSON.parse(this.#w.state());
  }

  /** Subscribes to "change"; returns the function that unsubscribes. */
  on(event, callback) {
    if (event !== "change") throw new TypeError(`Mat4 Lab: unknown event "${event}"; the only event is "change"`);
    if (typeof callback !== "function") throw new TypeError("Mat4 Lab: on() needs a callback function");
    this.#listeners.add(callback);
    return () => this.#listeners.delete(callback);
  }

  /** "webgpu" or "webgl2". */
  get backend() {
    return this.#w.backend();
  }

  /** Messages about options rejected at start (the widget used the defaults). */
  get messages() {
    return this.#w.messages();
  }

  /** performance.now() of the first rendered frame, or undefined before it. */
  get firstFrameMs() {
    return this.#w.firstFrameMs();
  }

  /** Stops the widget and frees its canvas and GPU resources. Idempotent. */
  destroy() {
    if (!this.#w) return;
    live.delete(this);
    this.#listeners.clear();
    const w = this.#w;
    this.#w = null;
    const canvas = this.element.querySelector(":scope > canvas.mat4lab-canvas");
    const backend = w.backend();
    w.destroy();
    w.free();
    // Give the WebGL context back now rather than at garbage collection: a page
    // gets only about 16 live WebGL contexts. (The WebGPU device is destroyed
    // when wgpu drops it.)
    if (backend === "webgl2") canvas?.getContext("webgl2")?.getExtension("WEBGL_lose_context")?.loseContext();
    if (this.element.mat4lab === this) delete this.element.mat4lab;
    this.element.querySelector(":scope > .mat4lab-messages")?.remove();
  }
}

async function mountWith(element, starter) {
  if (typeof element === "string") element = document.querySelector(element);
  const canvas = prepare(element);
  let w;
  try {
    await loadWasm();
    w = await starter(canvas);
  } catch (e) {
    const why = e instanceof Error ? e.message : String(e);
    const text = why.startsWith("Mat4 Lab") ? why : `Mat4 Lab could not start: ${why}`;
    console.error(text);
    showError(element, text);
    throw new Error(text, { cause: e });
  }
  const handle = new Mat4LabWidget(element, w);
  live.add(handle);
  element.mat4lab = handle;
  showMessages(element, handle.messages);
  console.info(`Mat4 Lab: widget started with ${handle.backend}`);
  return handle;
}

/**
 * Starts a widget in `element` with `options` (see mat4lab.d.ts). A bad option
 * never throws: it keeps its default and is shown and logged. The promise
 * rejects (after showing a message in the element) only when the widget cannot
 * run at all, e.g. without WebGPU and WebGL2.
 */
export function mount(element, options = {}) {
  return mountWith(element, (canvas) => start(canvas, options));
}

/**
 * Like mount(), with the options of a query string (`"?lesson=axis-angle&angle=30deg"`),
 * parsed by the same rules as data-* attributes. Used by embed.html.
 */
export function mountFromQuery(element, query = location.search) {
  return mountWith(element, (canvas) => startFromQuery(canvas, String(query)));
}

/** The options of an auto-mounted element: its data-* attributes, as text. */
function datasetOptions(element) {
  const options = {};
  for (const [key, value] of Object.entries(element.dataset)) {
    if (key !== "mat4lab") options[key] = value;
  }
  return options;
}

/** Mounts every `[data-mat4lab]` element under `root` that has no widget yet. */
export async function autoMount(root = document) {
  const elements = [...root.querySelectorAll("[data-mat4lab]")].filter((el) => !el.mat4lab);
  const results = await Promise.allSettled(elements.map((el) => mount(el, datasetOptions(el))));
  return results.filter((r) => r.status === "fulfilled").map((r) => r.value);
}

/** Resolves with the auto-mounted handles once every `[data-mat4lab]` element has started (or failed). */
export const ready = new Promise((resolve) => {
  const go = () => autoMount().then(resolve);
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", go, { once: true });
  else go();
});
