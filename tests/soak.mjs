// The soak of issue #8, shared by `soak.test.mjs` (short, in `cargo xtask test`)
// and `bench.mjs` (5 minutes, in `cargo xtask bench`): 20 axis-angle widgets
// (the lesson that animates), all playing, on one page in a grid that fits the
// viewport, so that every widget is on screen and draws (the loader's frame
// gate holds the frames of off-screen widgets).
//
// Memory is read after a forced garbage collection: the JS heap through CDP
// (Runtime.getHeapUsage, main frame) and the wasm memory
// (WebAssembly.Memory.buffer.byteLength of the widgets' instance, which only
// grows, so it shows any leak in the Rust heap).
//
// WebGL2: a browser keeps 16 WebGL contexts per page (Chromium loses the
// oldest beyond that), so on that backend 4 of the 20 widgets are paused by
// the loader (state kept, API answering, no drawing) and 16 animate.

import { loaderFiles } from "./lib.mjs";

/** Widgets on the soak page. */
export const SOAK_WIDGETS = 20;
/** Five columns of four widgets of 310 × 235 CSS px. */
export const SOAK_VIEWPORT = { width: 1600, height: 1000 };

/** Opens sandbox.html in `context` and mounts the 20 widgets; resolves when every one has drawn. */
export async function openSoakPage(context, base) {
  const page = await context.newPage();
  await page.setViewportSize(SOAK_VIEWPORT);
  const errors = [];
  page.on("pageerror", (e) => errors.push(`[pageerror] ${e.message}`));
  page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  await page.goto(base + "sandbox.html");
  await page.evaluate(async (n) => {
    const { mount } = await import("./mat4lab.js");
    const main = document.getElementById("sandbox");
    // CSSOM, not style attributes: the page's CSP allows no inline styles.
    for (const [k, v] of Object.entries({
      display: "grid",
      "grid-template-columns": "repeat(5, 310px)",
      gap: "4px",
      margin: "0",
      padding: "4px",
      "max-width": "none",
    })) main.style.setProperty(k, v);
    document.body.style.setProperty("margin", "0");
    const handles = [];
    for (let i = 0; i < n; i++) {
      const el = document.createElement("div");
      el.id = `soak-${i}`;
      el.style.setProperty("width", "310px");
      el.style.setProperty("height", "235px");
      main.append(el);
      // A different axis for each, all animating.
      handles.push(mount(el, { lesson: "axis-angle", axis: [1, (i % 5) - 2, 1 + (i % 3)], angle: `${5 * i}deg`, animate: true, persist: false }));
    }
    await Promise.all(handles);
  }, SOAK_WIDGETS);
  await page.waitForFunction(
    (n) => [...Array(n).keys()].every((i) => document.getElementById(`soak-${i}`).mat4lab?.firstFrameMs !== undefined),
    SOAK_WIDGETS,
    { timeout: 180_000 },
  );
  return { page, errors };
}

/** Memory after a garbage collection, and each widget's frames and restarts so far. */
export async function sample(context, page) {
  const cdp = await context.newCDPSession(page);
  await cdp.send("HeapProfiler.collectGarbage");
  const heap = await cdp.send("Runtime.getHeapUsage");
  await cdp.detach();
  // The glue files' hashed names, as the page's loader names them.
  const files = await loaderFiles(new URL("mat4lab.js", page.url()).href);
  const inPage = await page.evaluate(async ({ n, files }) => {
    const widgets = [...Array(n).keys()].map((i) => document.getElementById(`soak-${i}`).mat4lab);
    const backend = widgets[0].backend;
    // The glue module is loaded and initialized: init() returns its exports.
    const glue = await import(`./${files[backend].glue}`);
    const wasm = (await glue.default()).memory.buffer.byteLength;
    const onScreen = widgets.map((w) => {
      const r = w.element.getBoundingClientRect();
      return r.bottom <= innerHeight && r.right <= innerWidth && r.top >= 0 && r.left >= 0;
    });
    return {
      backend,
      wasm,
      frames: widgets.map((w) => w.stats.frames),
      restarts: widgets.map((w) => w.stats.restarts),
      paused: widgets.map((w) => w.stats.paused),
      onScreen,
    };
  }, { n: SOAK_WIDGETS, files });
  return { t: Date.now(), jsHeap: heap.usedSize, ...inPage };
}

/** Every widget's matrix() (null for one that threw), and whether each is 4 rows of 4 finite numbers. */
export async function matrices(page) {
  return page.evaluate((n) => {
    return [...Array(n).keys()].map((i) => {
      try {
        const m = document.getElementById(`soak-${i}`).mat4lab.matrix();
        const ok = Array.isArray(m) && m.length === 4 && m.every((r) => r.length === 4 && r.every(Number.isFinite));
        return ok ? m : null;
      } catch {
        return null;
      }
    });
  }, SOAK_WIDGETS);
}

/**
 * Runs the soak: `firstAt` seconds after every widget drew, the first sample;
 * at `seconds`, the last. Returns both, the change of each memory figure in
 * percent of the first, and the matrices at the end.
 */
export async function soak(context, base, { seconds, firstAt }) {
  const { page, errors } = await openSoakPage(context, base);
  const started = Date.now();
  await page.waitForTimeout(firstAt * 1000);
  const first = await sample(context, page);
  await page.waitForTimeout(Math.max(0, seconds * 1000 - (Date.now() - started)));
  const end = await sample(context, page);
  const m = await matrices(page);
  await page.close();
  const pct = (a, b) => (100 * (b - a)) / a;
  return {
    first,
    end,
    jsHeapChangePct: pct(first.jsHeap, end.jsHeap),
    wasmChangePct: pct(first.wasm, end.wasm),
    matrices: m,
    errors,
    seconds: (end.t - started) / 1000,
  };
}
