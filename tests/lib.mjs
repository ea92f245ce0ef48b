// Shared helpers of the browser tests: launching the system Chromium with the
// flags of one graphics backend, collecting console output, decoding screenshots.

import { mkdtemp, rm, mkdir, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import { join, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { inflateSync } from "node:zlib";
import { before, after } from "node:test";
import { chromium } from "playwright-core";

/** "webgpu" (Chromium with SwiftShader WebGPU) or "webgl2" (no WebGPU flags). */
export const GPU = process.env.MAT4LAB_GPU ?? "webgpu";
/** Where `cargo xtask test` serves dist/. */
export const BASE = process.env.MAT4LAB_URL ?? "http://127.0.0.1:8080/";
/** Where the tests write their measurements (read back by xtask). */
export const OUTPUT = join(dirname(fileURLToPath(import.meta.url)), "output");

const COMMON_ARGS = [
  "--headless=new",
  "--no-sandbox",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--no-first-run",
];
// WebGPU only draws in headless Chromium on this stack through SwiftShader's Vulkan.
const WEBGPU_ARGS = [
  "--enable-unsafe-webgpu",
  "--enable-features=Vulkan",
  "--use-vulkan=swiftshader",
  "--use-angle=swiftshader",
  "--enable-unsafe-swiftshader",
];

/**
 * Launches Chromium with a fresh profile; `close()` also deletes the profile.
 * `contextOptions` (Playwright's, such as a phone's `viewport`, `isMobile`,
 * `hasTouch`) override the desktop defaults; its `args` are added to the
 * Chromium flags (such as `--max-active-webgl-contexts=4`).
 */
export async function launch(gpu = GPU, { args = [], ...contextOptions } = {}) {
  const profile = await mkdtemp(join(tmpdir(), "mat4lab-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    // The brief's exact headless mode is passed in args, so Playwright adds none of its own.
    headless: false,
    args: [...COMMON_ARGS, ...(gpu === "webgpu" ? WEBGPU_ARGS : []), ...args],
    viewport: { width: 1200, height: 900 },
    ...contextOptions,
  });
  return {
    context,
    async close() {
      await context.close();
      await rm(profile, { recursive: true, force: true });
    },
  };
}

/**
 * One browser for the tests of a file: launched before them and closed after
 * them (node:test hooks). Its `context` is there once the tests run, and
 * `open(path, { init })` opens a page of the site in it (see `openPage`).
 * `output`, if given, is called after the tests and returns the `[name, data]`
 * of a measurement file, written (`writeOutput`) before the browser closes.
 * `contextOptions` go to `launch()`.
 */
export function browserForTests(gpu = GPU, { output, contextOptions } = {}) {
  const holder = { browser: null };
  before(async () => {
    holder.browser = await launch(gpu, contextOptions);
  });
  after(async () => {
    if (output) await writeOutput(...output());
    await holder.browser?.close();
  });
  return {
    get context() {
      return holder.browser.context;
    },
    open(path, options) {
      return openPage(holder.browser.context, path, options);
    },
  };
}

/**
 * A new page of `context` at `BASE + path`, its console watched from the start
 * (`watch`); `init`, an init script or a list of them, runs before the page's
 * own scripts. Returns `{ page, log }`.
 */
export async function openPage(context, path, { init } = {}) {
  const page = await context.newPage();
  for (const script of [init ?? []].flat()) await page.addInitScript(script);
  const log = watch(page);
  await page.goto(BASE + path);
  return { page, log };
}

/**
 * Waits until the widgets `ids` (an element id or a list of them) of `target`
 * (a page or an iframe's frame) have drawn their first frame
 * (`element.mat4lab.firstFrameMs` is set).
 */
export async function waitForFirstFrames(target, ids = "mat4lab", timeout = 60_000) {
  await target.waitForFunction(
    (ids) => ids.every((id) => document.getElementById(id)?.mat4lab?.firstFrameMs !== undefined),
    [ids].flat(),
    { timeout },
  );
}

/**
 * In `sandbox.html` (`page`): appends one `<div class="widget">` a widget of
 * `widgets` (`{ id, options, height }`; `height` a CSS length) to `#sandbox`,
 * then, with `spacer`, a 3000 px spacer below them (the page scrolls); mounts
 * them in order (`mount()`) and, unless `wait` is false, waits for the first
 * frame of each (widgets off screen draw none: wait for those with
 * `waitForWidget`, which scrolls to them).
 */
export async function mountInSandbox(page, widgets, { spacer = false, wait = true } = {}) {
  await page.evaluate(
    async ({ widgets, spacer }) => {
      const { mount } = await import("./mat4lab.js");
      const main = document.getElementById("sandbox");
      const elements = widgets.map(({ id, height }) => {
        const el = document.createElement("div");
        el.id = id;
        el.className = "widget";
        if (height) el.style.setProperty("height", height);
        main.append(el);
        return el;
      });
      if (spacer) {
        const gap = document.createElement("div");
        gap.style.setProperty("height", "3000px");
        main.append(gap);
      }
      for (const [i, { options }] of widgets.entries()) await mount(elements[i], options);
    },
    { widgets, spacer },
  );
  if (wait) await waitForFirstFrames(page, widgets.map((w) => w.id));
}

/** Records console messages, page errors and requests leaving the origin of `BASE`. */
export function watch(page) {
  const log = { errors: [], warnings: [], all: [], foreign: [] };
  const origin = new URL(BASE).origin;
  page.on("console", (m) => {
    const line = `[${m.type()}] ${m.text()}`;
    log.all.push(line);
    if (m.type() === "error") log.errors.push(line);
    if (m.type() === "warning") log.warnings.push(line);
  });
  page.on("pageerror", (e) => {
    log.errors.push(`[pageerror] ${e.message}`);
    log.all.push(`[pageerror] ${e.message}`);
  });
  page.on("request", (r) => {
    const url = r.url();
    if (!url.startsWith(origin) && !url.startsWith("data:") && !url.startsWith("blob:")) log.foreign.push(url);
  });
  return log;
}

/** Waits until `element.mat4lab` has drawn its first frame (or the element shows an error). */
export async function waitForWidget(page, selector, timeout = 60_000) {
  // Auto-mounted widgets start when they scroll into view.
  await page.evaluate((sel) => document.querySelector(sel)?.scrollIntoView({ block: "center" }), selector);
  await page.waitForFunction(
    (sel) => {
      const el = document.querySelector(sel);
      return el && ((el.mat4lab && el.mat4lab.firstFrameMs !== undefined) || el.querySelector(".mat4lab-error"));
    },
    selector,
    { timeout },
  );
  // Let a few more frames land (fonts, the offscreen 3D pass, the present).
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 200)))));
}

/**
 * Presses `key` in the page and waits for the widget `#id` to run two UI
 * passes after it: egui moves the focus once a pass at most, so two keys in
 * one pass would count as one. The passes are counted from when the press has
 * been delivered, not from before it: frames that were already coming (a
 * button's fade, say) would otherwise end the wait before the key was seen.
 * Software frames on a loaded machine can take hundreds of ms (the wait ends
 * after 10 s).
 */
export async function pressKey(page, key, id = "mat4lab") {
  const frames = () => page.evaluate((i) => document.getElementById(i).mat4lab.stats.frames, id);
  await page.keyboard.press(key);
  const after = await frames();
  for (let t = 0; t < 200 && (await frames()) < after + 2; t++) await page.waitForTimeout(50);
  await page.waitForTimeout(50);
}

/**
 * The rotation matrix (rows, homogeneous 4x4) by `angle` radians about `axis`
 * (any length): Rodrigues' formula (tutorial section 5), computed here
 * independently of the Rust code, for the tests to check the widget against.
 */
export function rodrigues([x, y, z], angle) {
  const n = Math.hypot(x, y, z);
  [x, y, z] = [x / n, y / n, z / n];
  const c = Math.cos(angle), s = Math.sin(angle), t = 1 - c;
  return [
    [c + t * x * x, t * x * y - s * z, t * x * z + s * y, 0],
    [t * x * y + s * z, c + t * y * y, t * y * z - s * x, 0],
    [t * x * z - s * y, t * y * z + s * x, c + t * z * z, 0],
    [0, 0, 0, 1],
  ];
}

/** Decodes a PNG (8-bit RGB or RGBA, not interlaced, as Chromium writes them) to RGBA pixels. */
export function decodePng(buf) {
  const sig = buf.subarray(0, 8).toString("hex");
  if (sig !== "89504e470d0a1a0a") throw new Error("not a PNG");
  let pos = 8;
  let width = 0, height = 0, colorType = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString("ascii", pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === "IHDR") {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      const depth = data[8];
      colorType = data[9];
      if (depth !== 8 || (colorType !== 2 && colorType !== 6) || data[12] !== 0) {
        throw new Error(`unsupported PNG: depth ${depth}, color type ${colorType}, interlace ${data[12]}`);
      }
    } else if (type === "IDAT") idat.push(data);
    else if (type === "IEND") break;
    pos += 12 + len;
  }
  const bpp = colorType === 6 ? 4 : 3;
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * bpp;
  const out = new Uint8Array(width * height * 4);
  let prev = new Uint8Array(stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const cur = new Uint8Array(stride);
    for (let x = 0; x < stride; x++) {
      const a = x >= bpp ? cur[x - bpp] : 0;
      const b = prev[x];
      const c = x >= bpp ? prev[x - bpp] : 0;
      let v = line[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      cur[x] = v & 0xff;
    }
    for (let x = 0; x < width; x++) {
      out.set([cur[x * bpp], cur[x * bpp + 1], cur[x * bpp + 2], bpp === 4 ? cur[x * bpp + 3] : 255], (y * width + x) * 4);
    }
    prev = cur;
  }
  return { width, height, pixels: out };
}

/**
 * Statistics of a region of an image (fractions of its size): the standard
 * deviation of luma and the number of distinct colours. A blank or one-colour
 * canvas has a deviation near 0 and a handful of colours.
 */
export function pixelStats(img, region = { x0: 0, y0: 0, x1: 1, y1: 1 }) {
  const xa = Math.floor(region.x0 * img.width), xb = Math.ceil(region.x1 * img.width);
  const ya = Math.floor(region.y0 * img.height), yb = Math.ceil(region.y1 * img.height);
  let n = 0, sum = 0, sum2 = 0;
  const colours = new Set();
  for (let y = ya; y < yb; y++) {
    for (let x = xa; x < xb; x++) {
      const i = (y * img.width + x) * 4;
      const r = img.pixels[i], g = img.pixels[i + 1], b = img.pixels[i + 2];
      const l = 0.2126 * r + 0.7152 * g + 0.0722 * b;
      n++;
      sum += l;
      sum2 += l * l;
      colours.add((r << 16) | (g << 8) | b);
    }
  }
  const mean = sum / n;
  return { std: Math.sqrt(Math.max(0, sum2 / n - mean * mean)), colours: colours.size, mean };
}

/** Writes a measurement file for xtask's summary. */
export async function writeOutput(name, data) {
  await mkdir(OUTPUT, { recursive: true });
  await writeFile(join(OUTPUT, name), JSON.stringify(data) + "\n");
}

// Measuring an animating page (tests/bench.mjs and profile.mjs's `compare`).

/** An init script: counts requestAnimationFrame calls (eframe asks for one per frame) in `window.__raf`. */
export const COUNT_RAF = () => {
  window.__raf = 0;
  const raf = window.requestAnimationFrame.bind(window);
  window.requestAnimationFrame = (cb) => {
    window.__raf += 1;
    return raf(cb);
  };
};

/**
 * How long an animating page runs before it is measured (ms): long enough for
 * V8 to move the hot wasm functions from its baseline compiler to the optimizing
 * one (at the ~12 frames per second of SwiftShader that took 3-5 s: the first
 * 2 s of the widget ran at twice the steady time per frame).
 */
export const WARM_UP_MS = 5000;

/** How long a frame-rate window lasts (ms). */
export const WINDOW_MS = 3000;

/**
 * Per requested frame of a page loaded with COUNT_RAF, over one window (ms; null
 * when no frame was requested): `msPerFrame`, the main thread's task time (wall
 * clock: it includes the time the thread was descheduled inside a task, which on
 * 2 shared cores is often spent waiting for the GPU process), and `cpuMsPerFrame`,
 * the main thread's CPU time (CDP's `ThreadTime`, thread ticks: the CPU it used,
 * whether inside a task or not). Also `fps`, frames per second.
 */
export async function perFrame(context, page) {
  const cdp = await context.newCDPSession(page);
  await cdp.send("Performance.enable");
  const metrics = async () => {
    const all = (await cdp.send("Performance.getMetrics")).metrics;
    const value = (name) => {
      const m = all.find((x) => x.name === name);
      if (!m) throw new Error(`CDP Performance.getMetrics has no ${name}`);
      return m.value;
    };
    return { task: value("TaskDuration"), thread: value("ThreadTime") };
  };
  const m0 = await metrics();
  const f0 = await page.evaluate(() => window.__raf);
  const w0 = Date.now();
  await page.waitForTimeout(WINDOW_MS);
  const m1 = await metrics();
  const f1 = await page.evaluate(() => window.__raf);
  const seconds = (Date.now() - w0) / 1000;
  await cdp.detach();
  const frames = f1 - f0;
  const per = (a, b) => (frames > 0 ? ((b - a) * 1000) / frames : null);
  return { msPerFrame: per(m0.task, m1.task), cpuMsPerFrame: per(m0.thread, m1.thread), fps: frames / seconds };
}

/**
 * An init script: counts the calls a page makes to WebGPU and WebGL2, by
 * interface and method (`window.__gpuCalls`, e.g. "GPUQueue.writeBuffer"), and
 * the bytes it hands them to upload (`window.__gpuBytes`: `writeBuffer`,
 * `writeTexture`, `bufferData`, `bufferSubData`, `texImage2D`, `texSubImage2D`,
 * `texImage3D`, `texSubImage3D`). The wrappers cost a little per call: do not time a page loaded with it.
 */
export const COUNT_GPU_CALLS = () => {
  window.__gpuCalls = {};
  window.__gpuBytes = 0;
  const UPLOADS = new Set(["writeBuffer", "writeTexture", "bufferData", "bufferSubData", "texImage2D", "texSubImage2D", "texImage3D", "texSubImage3D"]);
  const bytesOf = (args) => {
    // The data is the first ArrayBuffer view (or ArrayBuffer) among the arguments; a
    // length given after it (writeBuffer's size, bufferSubData's length) is not read.
    const data = args.find((a) => ArrayBuffer.isView(a) || a instanceof ArrayBuffer);
    return data ? data.byteLength : 0;
  };
  for (const name of ["GPUDevice", "GPUQueue", "GPUCommandEncoder", "GPURenderPassEncoder", "GPUCanvasContext", "GPUTexture", "GPUBuffer", "WebGL2RenderingContext"]) {
    const proto = window[name]?.prototype;
    if (!proto) continue;
    for (const method of Object.getOwnPropertyNames(proto)) {
      const d = Object.getOwnPropertyDescriptor(proto, method);
      if (method === "constructor" || typeof d.value !== "function") continue;
      const f = d.value;
      const key = `${name}.${method}`;
      const upload = UPLOADS.has(method);
      proto[method] = function (...args) {
        window.__gpuCalls[key] = (window.__gpuCalls[key] ?? 0) + 1;
        if (upload) window.__gpuBytes += bytesOf(args);
        return f.apply(this, args);
      };
    }
  }
};

/**
 * The GPU work of a page loaded with COUNT_GPU_CALLS over the next `ms`: the calls
 * made in that window by method (a Map, only those made), the bytes uploaded and
 * the frames drawn. Frames are the UI passes of the widget `widget` (a selector),
 * or, without one, the page's requestAnimationFrame calls (COUNT_RAF's, one a frame
 * for eframe).
 */
export async function gpuWorkOver(page, ms, widget = null) {
  const snapshot = () =>
    page.evaluate(
      (sel) => ({
        calls: { ...window.__gpuCalls },
        bytes: window.__gpuBytes,
        frames: sel ? document.querySelector(sel).mat4lab.stats.frames : window.__raf,
      }),
      widget,
    );
  const a = await snapshot();
  await page.waitForTimeout(ms);
  const b = await snapshot();
  const calls = new Map();
  for (const [name, n] of Object.entries(b.calls)) {
    const made = n - (a.calls[name] ?? 0);
    if (made > 0) calls.set(name, made);
  }
  return { calls, bytes: b.bytes - a.bytes, frames: b.frames - a.frames };
}

/** The Content-Type of each file a test server sends, by extension (as serve.rs sends them). */
export const CONTENT_TYPES = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".css": "text/css; charset=utf-8",
  ".wasm": "application/wasm",
  ".svg": "image/svg+xml",
  ".json": "application/json",
  ".ts": "text/plain; charset=utf-8",
};

/**
 * The content hash in the names of the glue and wasm files: 8 hex digits of the
 * CRC-32 of the bytes (crates/xtask/src/build.rs, `hashed_name`).
 */
export const HASH = "[0-9a-f]{8}";

/** Any build's name, as it appears in a file name (`webgpu`, `webgl2_nosimd`). */
const ANY_BUILD = "[a-z0-9_]+?";

/** Matches a URL or path of build `build`'s wasm, `…/mat4lab_web_<build>_bg.<hash>.wasm` (any build's by default). */
export const wasmFile = (build = ANY_BUILD) => new RegExp(`(^|/)mat4lab_web_${build}_bg\\.${HASH}\\.wasm$`);

/** Matches a URL or path of build `build`'s glue module, `…/mat4lab_web_<build>.<hash>.js` (any build's by default). */
export const glueFile = (build = ANY_BUILD) => new RegExp(`(^|/)mat4lab_web_${build}\\.${HASH}\\.js$`);

/**
 * The glue and wasm file names of each build as the loader at `loaderUrl`
 * names them: `{ webgpu: { glue, wasm }, … }` (names relative to the loader).
 */
export async function loaderFiles(loaderUrl = new URL("mat4lab.js", BASE).href) {
  const response = await fetch(loaderUrl);
  if (!response.ok) throw new Error(`${loaderUrl}: HTTP ${response.status}`);
  const js = await response.text();
  const files = {};
  const pattern = new RegExp(`"\\./(mat4lab_web_(${ANY_BUILD})(_bg)?\\.${HASH}\\.(js|wasm))"`, "g");
  for (const [, name, build, bg, ext] of js.matchAll(pattern)) {
    if ((ext === "wasm") !== (bg === "_bg")) continue;
    (files[build] ??= {})[ext === "wasm" ? "wasm" : "glue"] = name;
  }
  return files;
}
