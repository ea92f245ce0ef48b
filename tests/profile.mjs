// Where the time goes, for BENCHMARKS.md's notes (issue #7): profiles one page
// of a served site in the same headless Chromium as the tests and the bench.
// Not a *.test.mjs file: `cargo xtask test` does not run it, and it asserts
// nothing; it prints tables.
//
//   node profile.mjs cpu   <path> [seconds] [warm-up s]   main-thread CPU profile of an
//                                                         animating page, per frame
//   node profile.mjs trace <path> [seconds] [warm-up s]   Chrome trace of an animating page:
//                                                         each busy thread's top slices
//   node profile.mjs calls <path> [seconds] [warm-up s]   the page's WebGPU or WebGL2 calls and
//                                                         bytes uploaded per frame (counted, not
//                                                         timed), by method
//   node profile.mjs start <path> [loads]                 cold loads: when the first WebGPU
//                                                         adapter came, the widgets' starts
//                                                         and first frames
//   node profile.mjs coldtrace <path> [loads]             Chrome trace of cold loads, from
//                                                         navigation to the first frame (with
//                                                         PROFILE_UNTIL=every, to the last
//                                                         widget's first frame): each busy
//                                                         thread's top slices, and when the
//                                                         GPU process's main thread was busy
//   node profile.mjs coldcpu <path> [loads]               main-thread CPU profile of cold
//                                                         loads, from navigation until every
//                                                         widget has drawn (averaged); PROFILE_PHONE=1
//                                                         on the emulated phone (phone.mjs)
//   node profile.mjs phone <path> [loads]                 cold loads on the emulated phone (phone.mjs:
//                                                         CPU 4 x slower, 10 Mbit/s, 40 ms, 390 x 844):
//                                                         when each file downloaded, the start mark
//                                                         and the first frame
//   node profile.mjs phonetrace <path> [loads]            the same, traced: each busy thread's top
//                                                         slices until the first frame
//   node profile.mjs compare <rounds> <site> <site>...    main thread per frame (task time and
//                                                         CPU time) of bench/heavy.html and the
//                                                         animating bare app, as the bench
//                                                         measures them, on each served site in
//                                                         turn (a fresh browser each, the order
//                                                         alternating): two builds of the same commit;
//                                                         PROFILE_FPS=n holds both apps to n frames a
//                                                         second
//
// MAT4LAB_GPU picks the backend (webgpu, webgl2) and MAT4LAB_URL the site, as
// for the tests. The bench pages (bench/heavy.html, bench/ten.html, bare/) are
// in the site `cargo xtask bench` builds, target/bench-site/; serve it with e.g.
// `python3 -m http.server -d target/bench-site 8091`. For Rust function names,
// build with `MAT4LAB_WASM_NAMES=1 cargo xtask build` and serve dist/ with
// target/bench-site/bench and bare copied in (such a build skips wasm-opt, so
// do not take its times for the bench's).

import { launch, BASE, GPU, COUNT_RAF, COUNT_GPU_CALLS, WARM_UP_MS, perFrame, gpuWorkOver } from "./lib.mjs";
import { launchPhone, throttle, PHONE_FIRST_FRAME } from "./phone.mjs";

const [mode, path = "bench/heavy.html", ...rest] = process.argv.slice(2);
const USAGE =
  "usage: node profile.mjs cpu|trace|calls <path> [seconds] [warm-up s] | start|coldtrace|coldcpu|phone|phonetrace <path> [loads] | compare <rounds> <site URL> <site URL>...";

/**
 * In the page (a function, not a string: the demo pages' CSP forbids eval): the
 * first-frame times (ms from navigation; undefined until drawn) of the bare app, if
 * the page has one (bare-demo.html keeps the demo page's empty widget boxes), else of
 * every widget, reduced by `query`: "every" or "some" (whether they have drawn),
 * "min" or "max" (of those drawn).
 */
const FIRST_FRAMES = (query) => {
  const app = document.querySelector("#app");
  const times = app
    ? [app.bare?.firstFrameMs()]
    : [...document.querySelectorAll("[data-mat4lab], .widget, .mat4lab-embed")].map((el) => el.mat4lab?.firstFrameMs);
  const drawn = times.filter((t) => t !== undefined);
  if (query === "every") return times.length > 0 && drawn.length === times.length;
  if (query === "some") return drawn.length > 0;
  return Math[query](...drawn);
};

/** Waits until every widget of `page` (or the bare app) has drawn, or (`which = "some"`) the first. */
const waitDrawn = (page, which = "every", polling = "raf") =>
  page.waitForFunction(FIRST_FRAMES, which, { timeout: 120_000, polling });

/** The page's first frame (`"min"`) or its last widget's (`"max"`), ms from navigation. */
const frameMs = (page, pick) => page.evaluate(FIRST_FRAMES, pick);

/** Records when this document's first `requestAdapter()` resolved (ms since navigation). */
const TIME_ADAPTER = () => {
  if (!navigator.gpu) return;
  const request = navigator.gpu.requestAdapter.bind(navigator.gpu);
  navigator.gpu.requestAdapter = (...args) =>
    request(...args).then((adapter) => {
      window.__adapterMs ??= performance.now();
      return adapter;
    });
};

/**
 * An init script (with its argument, frames per second): holds each
 * `requestAnimationFrame` callback until at least 1/fps s after the previous one
 * ran, with a timer, so two apps can be measured at the same frame rate (for
 * `compare` with `PROFILE_FPS`). Below an app's own rate, a frame's share of the
 * main thread's per-second costs is then the same for both. The id it returns is
 * 0, so `cancelAnimationFrame` cancels nothing: eframe cancels only when its
 * runner is dropped, which a measured page never does.
 */
const THROTTLE_RAF = (fps) => {
  const raf = window.requestAnimationFrame.bind(window);
  const interval = 1000 / fps;
  let last = -Infinity;
  window.requestAnimationFrame = (cb) => {
    const wait = Math.max(0, last + interval - performance.now());
    setTimeout(
      () =>
        raf((t) => {
          last = performance.now();
          cb(t);
        }),
      wait,
    );
    return 0;
  };
};

async function openPage(browser, initScripts = []) {
  const page = await browser.context.newPage();
  // The bench's viewport: every widget of bench/ten.html is on screen.
  await page.setViewportSize({ width: 1240, height: 2200 });
  for (const script of initScripts) {
    if (Array.isArray(script)) await page.addInitScript(...script);
    else await page.addInitScript(script);
  }
  return page;
}

/** A page of `path` (with `initScripts`, as `openPage`) that has drawn and then run for `warm` s. */
async function warmedUp(browser, initScripts, warm) {
  const page = await openPage(browser, initScripts);
  await page.goto(BASE + path);
  await waitDrawn(page);
  await page.waitForTimeout(warm * 1000);
  return page;
}

/** `rows` ([name, value]) as right-aligned values, the largest `n` first. */
function table(rows, n, digits) {
  return [...rows]
    .sort((a, b) => b[1] - a[1])
    .slice(0, n)
    .map(([name, v]) => `${v.toFixed(digits).padStart(9)}  ${name.slice(0, 150)}`)
    .join("\n");
}

const label = (frame) =>
  (frame.functionName || `(${frame.url.split("/").pop() || "native"})`).replace(/::h[0-9a-f]{16}\b/, "");

/**
 * The most a sample counts for (µs; the sampling interval is 100 µs). On these 2
 * cores the main thread is often descheduled while the GPU process and
 * SwiftShader's threads run: the sample after such a gap has a delta of
 * milliseconds, and counting all of it charged the function it landed in (one
 * button's layout once showed 0.3 ms a frame from 4 samples). Capped, the figures
 * are close to CPU time; the uncapped sum is printed beside them.
 */
const SAMPLE_CAP_US = 300;

/** How many rows the tables of totals print (`PROFILE_ROWS`, for `cpu` and `coldcpu`). */
const rows = (fallback) => Number(process.env.PROFILE_ROWS ?? fallback);

/** Self and total time (ms) per function name of a CDP CPU profile, each sample capped at SAMPLE_CAP_US. */
function profileTimes(profile) {
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const parent = new Map();
  for (const n of profile.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
  const sampled = new Map();
  profile.samples.forEach((id, i) =>
    sampled.set(id, (sampled.get(id) ?? 0) + Math.min(profile.timeDeltas[i] ?? 0, SAMPLE_CAP_US) / 1000),
  );
  const self = new Map();
  const total = new Map();
  for (const [id, ms] of sampled) {
    const name = label(byId.get(id).callFrame);
    self.set(name, (self.get(name) ?? 0) + ms);
    // A recursive function counts once per sample.
    const seen = new Set();
    for (let p = id; p !== undefined; p = parent.get(p)) {
      const n = label(byId.get(p).callFrame);
      if (seen.has(n)) continue;
      seen.add(n);
      total.set(n, (total.get(n) ?? 0) + ms);
    }
  }
  for (const m of [self, total]) for (const k of ["(idle)", "(root)"]) m.delete(k);
  return { self, total };
}

/**
 * `calls`: what an animating page asks of the GPU per frame, counted with
 * COUNT_GPU_CALLS (the wrappers slow each call a little, so nothing is timed): each
 * WebGPU or WebGL2 method's calls per frame and the bytes uploaded per frame.
 * Frames are eframe's animation-frame requests (`COUNT_RAF`), one per frame
 * for the widget and the bare app alike.
 */
async function calls(seconds = 3, warm = 3) {
  const browser = await launch(GPU);
  try {
    const page = await warmedUp(browser, [COUNT_RAF, COUNT_GPU_CALLS], warm);
    const work = await gpuWorkOver(page, seconds * 1000);
    const frames = work.frames;
    if (frames <= 0) throw new Error(`${path}: no frame in ${seconds} s (is it animating?)`);
    const each = [...work.calls].map(([name, n]) => [name, n / frames]);
    const total = each.reduce((sum, [, n]) => sum + n, 0);
    console.log(`${path} on ${GPU}: ${frames} frames in ${seconds} s; ${total.toFixed(1)} calls and ${(work.bytes / frames).toFixed(0)} bytes uploaded a frame`);
    console.log("\n-- calls a frame\n" + table(each, rows(60), 2));
  } finally {
    await browser.close();
  }
}

async function cpu(seconds = 4, warm = 7) {
  const browser = await launch(GPU);
  try {
    const page = await warmedUp(browser, [COUNT_RAF], warm);
    const cdp = await browser.context.newCDPSession(page);
    await cdp.send("Profiler.enable");
    await cdp.send("Profiler.setSamplingInterval", { interval: 100 });
    const before = await page.evaluate(() => window.__raf);
    await cdp.send("Profiler.start");
    await page.waitForTimeout(seconds * 1000);
    const { profile } = await cdp.send("Profiler.stop");
    const frames = (await page.evaluate(() => window.__raf)) - before;
    const { self, total } = profileTimes(profile);
    const busy = [...self.values()].reduce((a, b) => a + b, 0);
    const eachFrame = (m) => [...m].map(([k, v]) => [k, v / frames]);
    const idle = new Set(profile.nodes.filter((n) => ["(idle)", "(root)"].includes(n.callFrame.functionName)).map((n) => n.id));
    const uncapped = profile.samples.reduce((sum, id, i) => sum + (idle.has(id) ? 0 : (profile.timeDeltas[i] ?? 0) / 1000), 0);
    console.log(
      `${path} on ${GPU}: ${frames} frames in ${seconds} s; main thread busy ${(busy / frames).toFixed(2)} ms a frame ` +
        `(samples capped at ${SAMPLE_CAP_US} µs; uncapped ${(uncapped / frames).toFixed(2)} ms) ` +
        `("(program)" is the browser's own work, outside JS and wasm: ${((self.get("(program)") ?? 0) / frames).toFixed(2)} ms)`,
    );
    console.log("\n-- self time, ms a frame\n" + table(eachFrame(self), 40, 3));
    console.log("\n-- total time (with callees), ms a frame\n" + table(eachFrame(total), rows(60), 3));
  } finally {
    await browser.close();
  }
}

/** Per thread: the self time (ms) of each slice name, from a trace's complete events. */
function traceTimes(events) {
  const names = new Map();
  for (const e of events) if (e.ph === "M" && e.name === "thread_name") names.set(`${e.pid}:${e.tid}`, e.args.name);
  const byThread = new Map();
  for (const e of events) {
    if (e.ph !== "X" || e.dur === undefined) continue;
    const k = `${e.pid}:${e.tid}`;
    if (!byThread.has(k)) byThread.set(k, []);
    byThread.get(k).push(e);
  }
  const threads = [];
  for (const [k, slices] of byThread) {
    slices.sort((a, b) => a.ts - b.ts || b.dur - a.dur);
    const open = [];
    const self = new Map();
    let busy = 0;
    for (const e of slices) {
      while (open.length && open.at(-1).ts + open.at(-1).dur <= e.ts) open.pop();
      if (open.length) self.set(open.at(-1).name, (self.get(open.at(-1).name) ?? 0) - e.dur / 1000);
      else busy += e.dur / 1000;
      self.set(e.name, (self.get(e.name) ?? 0) + e.dur / 1000);
      open.push(e);
    }
    threads.push({ name: names.get(k) ?? k, busy, self });
  }
  return threads.sort((a, b) => b.busy - a.busy);
}

const TRACE_CATEGORIES = [
  "toplevel", "devtools.timeline", "blink", "cc", "viz", "gpu", "gpu.angle", "webgl", "v8",
  "disabled-by-default-gpu.service", "gpu.dawn", "disabled-by-default-gpu.dawn", "webgpu", "disabled-by-default-webgpu", "fonts", "loading",
];

async function trace(seconds = 2, warm = 6) {
  const browser = await launch(GPU);
  try {
    const page = await warmedUp(browser, [COUNT_RAF], warm);
    const cdp = await browser.context.newCDPSession(page);
    const events = [];
    cdp.on("Tracing.dataCollected", (d) => events.push(...d.value));
    const complete = new Promise((resolve) => cdp.once("Tracing.tracingComplete", resolve));
    const before = await page.evaluate(() => window.__raf);
    await cdp.send("Tracing.start", { traceConfig: { includedCategories: TRACE_CATEGORIES }, transferMode: "ReportEvents" });
    await page.waitForTimeout(seconds * 1000);
    await cdp.send("Tracing.end");
    await complete;
    const frames = (await page.evaluate(() => window.__raf)) - before;
    console.log(`${path} on ${GPU}: about ${frames} frames in ${seconds} s (the trace's own cost included)`);
    for (const t of traceTimes(events).filter((t) => t.busy >= 20 * seconds)) {
      console.log(`\n-- ${t.name}: busy ${t.busy.toFixed(0)} ms; self time of its slices (ms)\n${table(t.self, 15, 1)}`);
    }
  } finally {
    await browser.close();
  }
}

async function start(loads = 5) {
  for (let i = 0; i < loads; i++) {
    const browser = await launch(GPU);
    try {
      const page = await openPage(browser, [TIME_ADAPTER]);
      await page.goto(BASE + path);
      await waitDrawn(page);
      const r = await page.evaluate(() => ({
        domContentLoaded: performance.getEntriesByType("navigation")[0]?.domContentLoadedEventEnd,
        adapter: window.__adapterMs,
        wasm: performance.getEntriesByType("resource").find((e) => e.name.endsWith(".wasm")),
        starts: performance.getEntriesByName("mat4lab start").map((m) => m.startTime),
        firstFrames: [...document.querySelectorAll("[data-mat4lab], .widget")].map((el) => el.mat4lab?.firstFrameMs),
      }));
      const ms = (x) => (x === undefined ? "-" : x.toFixed(0));
      console.log(
        `load ${i + 1}: DOMContentLoaded ${ms(r.domContentLoaded)}, first adapter ${ms(r.adapter)}, ` +
          `wasm ${ms(r.wasm?.startTime)}-${ms(r.wasm?.responseEnd)}, starts ${r.starts.map(ms).join(" ")}, ` +
          `first frames ${r.firstFrames.map(ms).join(" ")} (ms from navigation)`,
      );
    } finally {
      await browser.close();
    }
  }
}

/**
 * `coldtrace`: traces cold loads (a fresh browser each) from before navigation until the
 * page's first frame, and prints each busy thread's top slices up to that frame.
 */
async function coldtrace(loads = 1) {
  // PROFILE_UNTIL=every: until every widget has drawn (a page of several widgets).
  const untilEvery = process.env.PROFILE_UNTIL === "every";
  for (let i = 0; i < loads; i++) {
    const browser = await launch(GPU);
    try {
      const page = await openPage(browser);
      const cdp = await browser.context.newCDPSession(page);
      const events = [];
      cdp.on("Tracing.dataCollected", (d) => events.push(...d.value));
      const complete = new Promise((resolve) => cdp.once("Tracing.tracingComplete", resolve));
      await cdp.send("Tracing.start", { traceConfig: { includedCategories: TRACE_CATEGORIES }, transferMode: "ReportEvents" });
      const t0 = Date.now();
      await page.goto(BASE + path);
      await waitDrawn(page, untilEvery ? "every" : "some", 10);
      const wallMs = Date.now() - t0;
      const firstFrame = await frameMs(page, "min");
      const last = untilEvery ? `, the last widget's ${(await frameMs(page, "max"))?.toFixed(0)} ms` : "";
      await cdp.send("Tracing.end");
      await complete;
      // The trace began just before navigation: its earliest slice (any thread) stands
      // for t0, and the cut is the first frame's wall time after it.
      const start = Math.min(...events.filter((e) => e.ph === "X" && e.ts > 0).map((e) => e.ts));
      const cut = start + wallMs * 1000;
      const before = events.filter((e) => e.ph !== "X" || e.ts < cut);
      console.log(`${path} on ${GPU}, load ${i + 1}: first frame ${firstFrame?.toFixed(0)} ms from navigation${last}; the trace's first ${wallMs} ms`);
      for (const t of traceTimes(before).filter((t) => t.busy >= 20)) {
        console.log(`\n-- ${t.name}: busy ${t.busy.toFixed(0)} ms; self time of its slices (ms)\n${table(t.self, 12, 1)}`);
      }
    } finally {
      await browser.close();
    }
  }
}

/**
 * `coldcpu`: the page's main-thread CPU profile from navigation until every widget (or
 * the bare app) has drawn, in cold loads (a fresh browser each), averaged over the loads. The profiler starts on a
 * file of the same site, so the page loads in the process it profiles.
 */
async function coldcpu(loads = 1) {
  // PROFILE_PHONE=1: on the emulated phone (phone.mjs).
  const onPhone = process.env.PROFILE_PHONE === "1";
  const sum = { self: new Map(), total: new Map() };
  const drawnAt = [];
  for (let i = 0; i < loads; i++) {
    const browser = onPhone ? await launchPhone(GPU) : await launch(GPU);
    try {
      const page = onPhone ? await browser.context.newPage() : await openPage(browser);
      await page.goto(new URL("favicon.svg", BASE).href);
      const cdp = onPhone ? await throttle(browser.context, page) : await browser.context.newCDPSession(page);
      await cdp.send("Profiler.enable");
      await cdp.send("Profiler.setSamplingInterval", { interval: 100 });
      await cdp.send("Profiler.start");
      await page.goto(BASE + path);
      await waitDrawn(page, "every", 10);
      const { profile } = await cdp.send("Profiler.stop");
      drawnAt.push(await frameMs(page, "max"));
      const times = profileTimes(profile);
      for (const k of ["self", "total"]) for (const [name, ms] of times[k]) sum[k].set(name, (sum[k].get(name) ?? 0) + ms);
    } finally {
      await browser.close();
    }
  }
  const each = (m) => [...m].map(([k, v]) => [k, v / loads]);
  const busy = [...sum.self.values()].reduce((a, b) => a + b, 0) / loads;
  console.log(
    `${path} on ${GPU}: all drawn at ${drawnAt.map((t) => t.toFixed(0)).join(" ")} ms; main thread busy ${busy.toFixed(0)} ms ` +
      `a load until then ("(program)": ${((sum.self.get("(program)") ?? 0) / loads).toFixed(0)} ms)`,
  );
  console.log("\n-- self time, ms a load\n" + table(each(sum.self), 30, 1));
  console.log("\n-- total time (with callees), ms a load\n" + table(each(sum.total), rows(50), 1));
}

/**
 * `phone` and `phonetrace`: cold loads on the emulated phone (a fresh browser
 * each): when each file of the page came (request start to response end, ms
 * from navigation), the User Timing marks and measures, and the first frame;
 * `traced`, also each busy thread's top slices until the first frame.
 */
async function phone(loads = 3, traced = false) {
  const frames = [];
  for (let i = 0; i < loads; i++) {
    const browser = await launchPhone(GPU);
    try {
      const page = await browser.context.newPage();
      const cdp = await throttle(browser.context, page);
      const events = [];
      if (traced) {
        cdp.on("Tracing.dataCollected", (d) => events.push(...d.value));
        await cdp.send("Tracing.start", { traceConfig: { includedCategories: TRACE_CATEGORIES }, transferMode: "ReportEvents" });
      }
      const t0 = Date.now();
      await page.goto(BASE + path);
      await page.waitForFunction(PHONE_FIRST_FRAME, null, { timeout: 120_000, polling: 10 });
      const wallMs = Date.now() - t0;
      const r = await page.evaluate(() => {
        const nav = performance.getEntriesByType("navigation")[0];
        return {
          dcl: nav?.domContentLoadedEventEnd,
          resources: performance.getEntriesByType("resource").map((e) => [e.name.split("/").pop(), e.startTime, e.responseStart, e.responseEnd, e.encodedBodySize]),
          marks: performance.getEntriesByType("mark").map((m) => [m.name, m.startTime]),
          measures: performance.getEntriesByType("measure").map((m) => [m.name, m.startTime, m.duration]),
        };
      });
      r.firstFrame = await page.evaluate(PHONE_FIRST_FRAME);
      frames.push(r.firstFrame);
      const ms = (x) => (x === undefined ? "-" : x.toFixed(0));
      console.log(`\n${path} on ${GPU}, phone load ${i + 1}: first frame ${ms(r.firstFrame)} ms, DOMContentLoaded ${ms(r.dcl)}`);
      for (const [name, start, first, end, bytes] of r.resources) console.log(`  ${name.padEnd(48)} ${ms(start).padStart(6)} ${ms(first).padStart(6)} ${ms(end).padStart(6)}  ${bytes} B`);
      for (const [name, at] of r.marks) console.log(`  mark ${name} at ${ms(at)}`);
      for (const [name, at, d] of r.measures) console.log(`  measure ${name} at ${ms(at)} for ${ms(d)}`);
      if (traced) {
        const complete = new Promise((resolve) => cdp.once("Tracing.tracingComplete", resolve));
        await cdp.send("Tracing.end");
        await complete;
        const start = Math.min(...events.filter((e) => e.ph === "X" && e.ts > 0).map((e) => e.ts));
        const before = events.filter((e) => e.ph !== "X" || e.ts < start + wallMs * 1000);
        for (const t of traceTimes(before).filter((t) => t.busy >= 50)) {
          console.log(`\n-- ${t.name}: busy ${t.busy.toFixed(0)} ms; self time of its slices (ms)\n${table(t.self, 14, 1)}`);
        }
      }
    } finally {
      await browser.close();
    }
  }
  const sorted = [...frames].sort((a, b) => a - b);
  console.log(`\n${path} on ${GPU}, phone: first frames ${frames.map((t) => t.toFixed(0)).join(" ")} ms; median ${sorted[(sorted.length - 1) >> 1].toFixed(0)}`);
}

/** `PROFILE_FPS` for `compare`: run both apps at this frame rate (see THROTTLE_RAF); unset, at their own. */
const FPS = process.env.PROFILE_FPS === undefined ? null : Number(process.env.PROFILE_FPS);
if (FPS !== null && !(FPS > 0)) {
  console.error(`PROFILE_FPS must be a positive number of frames per second, got: ${process.env.PROFILE_FPS}`);
  process.exit(2);
}

/** `compare`: per frame, heavy and bare, each round on every site (fresh browsers, alternating order): task time and CPU time. */
async function compare(rounds, sites) {
  const median = (a) => [...a].sort((x, y) => x - y)[(a.length - 1) >> 1];
  const measures = [
    ["task time (wall)", "msPerFrame"],
    ["CPU time", "cpuMsPerFrame"],
  ];
  const got = new Map(sites.map((s) => [s, { heavy: [], bare: [] }]));
  for (let round = 0; round < rounds; round++) {
    for (const site of round % 2 ? [...sites].reverse() : sites) {
      const browser = await launch(GPU);
      try {
        for (const [key, page_path] of [["heavy", "bench/heavy.html"], ["bare", "bare/index.html?animate"]]) {
          const page = await openPage(browser, FPS ? [[THROTTLE_RAF, FPS], COUNT_RAF] : [COUNT_RAF]);
          await page.goto(new URL(page_path, site).href);
          await waitDrawn(page);
          await page.waitForTimeout(WARM_UP_MS);
          const r = await perFrame(browser.context, page);
          if (r.msPerFrame === null) throw new Error(`${page.url()} requested no frame`);
          got.get(site)[key].push(r);
          await page.close();
        }
      } finally {
        await browser.close();
      }
    }
  }
  for (const [title, field] of measures) {
    console.log(`main thread ${title}: site: ms a frame, heavy / bare, medians; ratio of the medians; median of the round-by-round ratios`);
    for (const [site, runs] of got) {
      const heavy = runs.heavy.map((r) => r[field]);
      const bare = runs.bare.map((r) => r[field]);
      const rounds_ratio = median(heavy.map((h, i) => h / bare[i]));
      console.log(
        `${site}: ${median(heavy).toFixed(2)} / ${median(bare).toFixed(2)} ms; ${(median(heavy) / median(bare)).toFixed(2)} x; ` +
          `${rounds_ratio.toFixed(2)} x; ${median(runs.heavy.map((r) => r.fps)).toFixed(1)} / ${median(runs.bare.map((r) => r.fps)).toFixed(1)} frames/s  (heavy ${heavy.map((v) => v.toFixed(2)).join(" ")}; bare ${bare.map((v) => v.toFixed(2)).join(" ")})`,
      );
    }
  }
}

if (mode === "compare") {
  const [rounds, ...sites] = [path, ...rest];
  if (!(Number(rounds) > 0) || sites.length === 0 || sites.some((s) => !URL.canParse(s))) {
    console.error(`${USAGE}\n(compare needs a positive number of rounds and site URLs, got: ${[path, ...rest].join(" ")})`);
    process.exit(2);
  }
  await compare(Number(rounds), sites);
  process.exit(0);
}

const numbers = rest.map(Number);
if (numbers.some((n) => !Number.isFinite(n) || n <= 0)) {
  console.error(`${USAGE}\n(the numbers must be positive, got: ${rest.join(" ")})`);
  process.exit(2);
}
if (mode === "cpu") await cpu(...numbers);
else if (mode === "calls") await calls(...numbers);
else if (mode === "trace") await trace(...numbers);
else if (mode === "start") await start(...numbers);
else if (mode === "coldtrace") await coldtrace(...numbers);
else if (mode === "coldcpu") await coldcpu(...numbers);
else if (mode === "phone") await phone(...numbers);
else if (mode === "phonetrace") await phone(numbers[0] ?? 1, true);
else {
  console.error(USAGE);
  process.exit(2);
}
