// Browser measurements for `cargo xtask bench` (issue #7), for one graphics
// backend (MAT4LAB_GPU, the same Chromium flags as the tests), against the site
// xtask builds in target/bench-site/ and serves at MAT4LAB_URL, with bare/ (the
// bare egui app) and bench/ (pages written by xtask). Each run starts a fresh Chromium (empty profile,
// no cache). Prints one JSON object: every figure as a list, one value per run.
//
// Not a *.test.mjs file: `cargo xtask test` does not run it.

import { launch, BASE, GPU, COUNT_RAF, WARM_UP_MS, WINDOW_MS, perFrame, loaderFiles } from "./lib.mjs";
import { soak, SOAK_WIDGETS } from "./soak.mjs";
import { launchPhone, throttle, PHONE, PHONE_FIRST_FRAME } from "./phone.mjs";

const RUNS = Number(process.env.BENCH_RUNS ?? 5);
/** Runs of the throttled first frames (the emulated phone, phone.mjs). */
const PHONE_RUNS = Number(process.env.BENCH_PHONE_RUNS ?? 3);
/** The soak (issue #8): how long (s; 0 skips it) and when its first sample is taken. */
const SOAK_SECONDS = Number(process.env.BENCH_SOAK_S ?? 300);
const SOAK_FIRST_AT = Math.min(60, SOAK_SECONDS / 2);
/** Opens `path` in a new page; `beforeGoto(page, context)` runs first and its value is returned as `before`. */
async function open(context, path, beforeGoto) {
  const page = await context.newPage();
  await page.setViewportSize({ width: 1240, height: 2200 });
  await page.addInitScript(COUNT_RAF);
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  const before = await beforeGoto?.(page, context);
  await page.goto(BASE + path);
  return { page, errors, before };
}

/** Waits until every `sel` element's handle has a first frame; returns their times (ms). */
async function firstFrames(page, sel, bare = false) {
  await page.waitForFunction(
    ([sel, bare]) => {
      const els = [...document.querySelectorAll(sel)];
      return els.length > 0 && els.every((el) => (bare ? el.bare?.firstFrameMs() : el.mat4lab?.firstFrameMs) !== undefined);
    },
    [sel, bare],
    { timeout: 120_000 },
  );
  return page.evaluate(
    ([sel, bare]) => [...document.querySelectorAll(sel)].map((el) => (bare ? el.bare.firstFrameMs() : el.mat4lab.firstFrameMs)),
    [sel, bare],
  );
}

async function backendOf(page, sel, bare = false) {
  return page.evaluate(([sel, bare]) => {
    const el = document.querySelector(sel);
    return bare ? el.bare.backend() : el.mat4lab.backend;
  }, [sel, bare]);
}

/**
 * Starts a trace of `toplevel` events (every process); resolves with a function
 * that ends it and resolves with its events.
 */
async function startTrace(page, context) {
  const cdp = await context.newCDPSession(page);
  const events = [];
  cdp.on("Tracing.dataCollected", ({ value }) => events.push(...value));
  const complete = new Promise((resolve) => cdp.once("Tracing.tracingComplete", resolve));
  await cdp.send("Tracing.start", { traceConfig: { includedCategories: ["toplevel", "__metadata"] }, transferMode: "ReportEvents" });
  return async () => {
    await cdp.send("Tracing.end");
    await complete;
    await cdp.detach();
    return events;
  };
}

/**
 * Milliseconds of tasks on the GPU process's main thread (CrGpuMain: WebGPU and
 * WebGL commands, raster and the page's compositing all run there) in a trace
 * of `toplevel` events.
 */
function gpuMainBusyMs(events) {
  const gpuPids = new Set(events.filter((e) => e.ph === "M" && e.name === "process_name" && e.args?.name === "GPU Process").map((e) => e.pid));
  const mainThreads = new Set(
    events.filter((e) => e.ph === "M" && e.name === "thread_name" && gpuPids.has(e.pid) && e.args?.name === "CrGpuMain").map((e) => `${e.pid}:${e.tid}`),
  );
  if (mainThreads.size === 0) throw new Error("the trace has no GPU process main thread");
  let us = 0;
  for (const e of events) {
    if (e.ph === "X" && e.name === "ThreadControllerImpl::RunTask" && mainThreads.has(`${e.pid}:${e.tid}`)) us += e.dur ?? 0;
  }
  return us / 1000;
}

/** requestAnimationFrame calls per second over a window. */
async function rafPerSecond(page) {
  const f0 = await page.evaluate(() => window.__raf);
  const w0 = Date.now();
  await page.waitForTimeout(WINDOW_MS);
  const f1 = await page.evaluate(() => window.__raf);
  return (f1 - f0) / ((Date.now() - w0) / 1000);
}

const settle = (page) => page.waitForTimeout(WARM_UP_MS);

const results = { backend: GPU, runs: RUNS, errors: [] };
function push(key, value) {
  (results[key] ??= []).push(value);
}

/** Opens `path` in a new page of `context` (after `beforeGoto`, if given), returns what `measure(page, before)` returns, closes the page. */
async function onPage(context, path, measure, beforeGoto) {
  const { page, errors, before } = await open(context, path, beforeGoto);
  try {
    return await measure(page, before);
  } finally {
    results.errors.push(...errors);
    await page.close();
  }
}

/** Like onPage(), as the only page of a fresh browser (`measure(page, context, before)`). */
async function inFreshBrowser(path, measure, beforeGoto) {
  const browser = await launch(GPU);
  try {
    return await onPage(browser.context, path, (page, before) => measure(page, browser.context, before), beforeGoto);
  } finally {
    await browser.close();
  }
}

/** Per frame, animating, after the warm-up: pushes `<key>_main_thread_ms_per_frame`, `<key>_main_thread_cpu_ms_per_frame` and `<key>_fps`. */
async function animating(context, path, key, bare) {
  await onPage(context, path, async (page) => {
    await firstFrames(page, bare ? "#app" : "[data-mat4lab]", bare);
    await settle(page);
    const r = await perFrame(context, page);
    push(`${key}_main_thread_ms_per_frame`, r.msPerFrame);
    push(`${key}_main_thread_cpu_ms_per_frame`, r.cpuMsPerFrame);
    push(`${key}_fps`, r.fps);
  });
}

for (let run = 0; run < RUNS; run++) {
  // First frame: each page is the first and only page of a fresh browser, so
  // none inherits another's warm GPU process, compiled code or garbage (taken
  // one after another in one browser, the later pages were 1.5-2.5 x faster
  // than the first and the order decided the ratio). The order alternates.
  const firstFramePages = [
    () =>
      inFreshBrowser("index.html", async (page) => {
        push("demo_first_frame_ms", Math.min(...(await firstFrames(page, "#widget-z, #widget-tilted, #widget-api"))));
        push("backend_demo", await backendOf(page, "#widget-z"));
      }),
    () =>
      inFreshBrowser("bench/one.html", async (page) => {
        push("one_first_frame_ms", (await firstFrames(page, "[data-mat4lab]"))[0]);
      }),
    // The demo page's floor: the same page (text, boxes, iframe) with the bare
    // app in the first widget's box (`bare-demo.html`, written by the bench).
    () =>
      inFreshBrowser("bare-demo.html", async (page) => {
        push("bare_demo_first_frame_ms", (await firstFrames(page, "#app", true))[0]);
      }),
    () =>
      inFreshBrowser("bare/index.html", async (page) => {
        push("bare_first_frame_ms", (await firstFrames(page, "#app", true))[0]);
        push("backend_bare", await backendOf(page, "#app", true));
      }),
  ];
  if (run % 2 === 1) firstFramePages.reverse();
  for (const measure of firstFramePages) await measure();
  // Ten widgets on one page, also first in a fresh browser (it is compared with
  // the one-widget page): all drawn, memory.
  await inFreshBrowser("bench/ten.html", async (page, context) => {
    const times = await firstFrames(page, "[data-mat4lab]");
    push("ten_all_drawn_ms", Math.max(...times));
    push("ten_widgets", times.length);
    await settle(page);
    const cdp = await context.newCDPSession(page);
    await cdp.send("HeapProfiler.collectGarbage");
    const heap = await cdp.send("Runtime.getHeapUsage");
    await cdp.detach();
    push("ten_js_heap_bytes", heap.usedSize);
    const files = await loaderFiles();
    const wasm = await page.evaluate(async (files) => {
      const backend = document.querySelector("[data-mat4lab]").mat4lab.backend;
      // The glue module is already loaded and initialized: init() returns its exports.
      const glue = await import(`../${files[backend].glue}`);
      return (await glue.default()).memory.buffer.byteLength;
    }, files);
    push("ten_wasm_memory_bytes", wasm);
  });

  // The same page again in a fresh browser, traced this time (the tracing would
  // slow the timed run above): the work of the browser's GPU process until 1 s
  // after all ten have drawn.
  await inFreshBrowser(
    "bench/ten.html",
    async (page, _context, endTrace) => {
      await firstFrames(page, "[data-mat4lab]");
      await page.waitForTimeout(1000);
      push("ten_gpu_main_busy_ms", gpuMainBusyMs(await endTrace()));
    },
    startTrace,
  );

  const browser = await launch(GPU);
  const { context } = browser;
  try {
    // Per frame, animating: the axis-angle lesson (the one that animates) against the animating bare app.
    await animating(context, "bench/heavy.html", "heavy", false);
    await animating(context, "bare/index.html?animate", "bare", true);
    // Frames requested by a still widget, and by an animating one scrolled out of view.
    await onPage(context, "bench/idle.html", async (page) => {
      await firstFrames(page, "[data-mat4lab]");
      await settle(page);
      push("idle_raf_per_s", await rafPerSecond(page));
    });
    await onPage(context, "bench/offscreen.html", async (page) => {
      await firstFrames(page, "[data-mat4lab]");
      await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight));
      await settle(page);
      push("offscreen_raf_per_s", await rafPerSecond(page));
    });
  } finally {
    await browser.close();
  }
  console.error(`bench (${GPU}): run ${run + 1}/${RUNS} done`);
}

/**
 * The first frame (ms from navigation) of `path` on the emulated phone
 * (phone.mjs), as the only page of a fresh browser.
 */
async function phoneFirstFrame(path) {
  const browser = await launchPhone(GPU);
  try {
    const page = await browser.context.newPage();
    page.on("pageerror", (e) => results.errors.push(e.message));
    page.on("console", (m) => m.type() === "error" && results.errors.push(m.text()));
    await throttle(browser.context, page);
    await page.goto(BASE + path);
    await page.waitForFunction(PHONE_FIRST_FRAME, null, { timeout: 120_000 });
    return await page.evaluate(PHONE_FIRST_FRAME);
  } finally {
    await browser.close();
  }
}

// Throttled first frames (issue 34, item 9): embed.html filling the phone's
// viewport, and the bare app's page, each in a fresh browser, the order
// alternating.
for (let run = 0; run < PHONE_RUNS; run++) {
  const pages = [
    async () => push("phone_embed_first_frame_ms", await phoneFirstFrame("embed.html?lesson=axis-angle")),
    async () => push("phone_bare_first_frame_ms", await phoneFirstFrame("bare/index.html")),
  ];
  if (run % 2 === 1) pages.reverse();
  for (const measure of pages) await measure();
  console.error(`bench (${GPU}): phone run ${run + 1}/${PHONE_RUNS} done (CPU ${PHONE.cpuRate} x, ${PHONE.bitsPerSecond / 1e6} Mbit/s)`);
}
results.phone_runs = PHONE_RUNS;

// The soak, once (it is long): 20 animating widgets, memory after the first
// minute and at the end (see soak.mjs).
if (SOAK_SECONDS > 0) {
  console.error(`bench (${GPU}): soak of ${SOAK_WIDGETS} widgets for ${SOAK_SECONDS} s`);
  const browser = await launch(GPU);
  try {
    const r = await soak(browser.context, BASE, { seconds: SOAK_SECONDS, firstAt: SOAK_FIRST_AT });
    const drew = r.end.frames.filter((f, i) => f > r.first.frames[i]).length;
    results.soak = {
      widgets: SOAK_WIDGETS,
      seconds: r.seconds,
      first_at_s: SOAK_FIRST_AT,
      js_heap_first_bytes: r.first.jsHeap,
      js_heap_end_bytes: r.end.jsHeap,
      js_heap_change_pct: r.jsHeapChangePct,
      wasm_first_bytes: r.first.wasm,
      wasm_end_bytes: r.end.wasm,
      wasm_change_pct: r.wasmChangePct,
      answered_matrix: r.matrices.filter((m) => m !== null).length,
      drew_after_first_sample: drew,
      paused: r.end.paused.filter(Boolean).length,
      restarts: r.end.restarts.reduce((a, b) => a + b, 0),
      frames_per_widget: (r.end.frames.reduce((a, b) => a + b, 0) - r.first.frames.reduce((a, b) => a + b, 0)) / SOAK_WIDGETS,
    };
    results.errors.push(...r.errors);
  } finally {
    await browser.close();
  }
}

console.log(JSON.stringify(results));
