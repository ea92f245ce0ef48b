// Mat4 Lab loader: `mount()`, the auto-mount of `[data-mat4lab]` elements, and
// `mountFromQuery()` for embed.html. An ES module with no dependencies and
// nothing inline, so it runs under `script-src 'self' 'wasm-unsafe-eval'`.
//
// The wasm is fetched and compiled once per page (on the first mount) and
// shared by every widget. Matrices are returned by rows: `matrix()[i][j]` is
// M_ij (the Rust side stores column-major; the conversion happens there).
//
// Frames: a widget starts when it scrolls near the viewport (auto-mount; or
// mount(el, { lazy: true })) and requests no animation frames while off screen,
// hidden, or idle (see the frame gate below). Each widget keeps its state in
// localStorage (unless `persist: false`); each has a hidden HTML mirror of its
// matrix and checks for screen readers.
//
// Events: `on("change", cb)` fires after each change the student makes in the
// widget (typing, the slider, Play/Pause), with the new state. It does NOT fire
// for `set()`: the caller already knows, and two widgets kept in sync through
// `on("change") -> other.set()` cannot loop. Listeners run in a microtask, so a
// listener may call `set()` on any widget.

// Three builds of the same widget sit beside this file: mat4lab_web_webgpu.*
// (only wgpu's WebGPU backend, the smaller download), mat4lab_web_webgl2.* (only
// WebGL2), both with wasm SIMD, and mat4lab_web_webgl2_nosimd.* for browsers
// without SIMD. compileWasm() picks one, once per page, and downloads and
// compiles only that one.
//
// Instances: the inline widgets of a page share one wasm instance (one
// download, one compile, one memory). The wasm is built with panic = abort, so
// after a panic that instance cannot be trusted: the widget that panicked shows
// the message with a Reload button, and every other widget of the instance is
// started again, with its last state, on a fresh instance (the glue module
// imported again under another URL, so its module globals are new, and
// instantiated from the already compiled WebAssembly.Module: nothing is
// downloaded or compiled twice but the glue JS). The same restart, on the same
// instance, follows a lost GPU device or WebGL context.
//
// A same-origin iframe that loads this loader from the same folder (embed.html
// on the page's own site) takes the page's compiled module too, through
// fromParent(): a page with inline widgets and such iframes downloads and
// compiles the wasm once. A cross-origin iframe (an LMS) compiles its own.

/** The page's build and its compiled wasm: { build, module } (set by compileWasm()). */
let compiled = null;
/** @type {Promise<void> | null} */
let compiling = null;
/** The instance new widgets start on (a promise of an Instance); a fresh one after a panic. */
let instanceReady = null;
/** Instances created so far (the n-th one imports its glue as `…js?instance=n`). */
let instanceCount = 0;
/** Live widgets, across instances (visibility, theme and drag events wake them). */
const live = new Set();
/** How long a notice ("Graphics were reset…") stays (ms). */
const NOTICE_MS = 10_000;
/** How the keyboard moves in and out of a widget (see Mat4LabWidget's #onKeyDown). */
const KEYBOARD_HINT = "Tab moves through its controls; Escape, then Tab, leaves it.";
/** What a swipe does over a widget that does not have the focus (see Mat4LabWidget's #onTouch). */
const TOUCH_HINT = "Swipes scroll the page: tap the widget first to use it";
/** The touch events (and touch pointers) a widget without the focus keeps from eframe. */
const TOUCH_EVENTS = ["touchstart", "touchmove", "touchend", "touchcancel", "pointerdown", "pointermove", "pointerup", "pointercancel"];
/** What the wheel does over a widget that does not have the focus (see Mat4LabWidget's #onWheel). */
const WHEEL_HINT = "The wheel scrolls the page: click the widget first (or hold Ctrl) to zoom or scroll in it";

// WebGL2 contexts: Chromium lets a page hold 16 at once and loses the oldest
// when a 17th is made. Restarting a widget whose context was lost that way
// would take the context of another (which would restart, and so on), so a
// widget that loses its context while the page holds more than the limit is
// paused instead: it keeps its state and answers the API, draws nothing, and
// starts again on a click, or when it is on screen and a context is free.
const GL_CONTEXT_LIMIT = 16;
/** Widgets being started (or restarted) on WebGL2 now: each is about to hold a context. */
let glStarting = 0;

/** WebGL contexts the page's widgets hold, or are about to. */
function glContextsHeld() {
  let n = glStarting;
  for (const w of live) if (w._holdsGl) n++;
  return n;
}

/** Restarts paused widgets that are on screen while contexts are free. */
function resumePaused() {
  for (const w of live) {
    if (glContextsHeld() >= GL_CONTEXT_LIMIT) return;
    if (w._pausedOnScreen) w._resume();
  }
}

/**
 * Runs `start`, the start of the widget in `element`: counted in glStarting
 * when the page uses a WebGL2 build, and unable to take the keyboard focus
 * (see withoutFocusGrab()) unless `mayFocus`.
 */
async function countedStart(start, element, mayFocus = false) {
  const gl = compiled?.build.startsWith("webgl2") ?? false;
  if (gl) glStarting++;
  try {
    return await (mayFocus ? start() : withoutFocusGrab(element, start));
  } finally {
    if (gl) glStarting--;
  }
}

// ---------------------------------------------------------------------------
// No focus grab on start.
//
// eframe focuses its hidden text input as an app starts ("focus the app on
// startup"): right for an app that is the whole page, wrong for a widget in a
// course page. Each start took the keyboard from whatever the reader was in
// (an answer field of the LMS, which got a blur and lost the keys typed next,
// or the page itself, so Tab went on from inside the last widget started), and
// a screen reader was moved into the widget unasked. While a widget starts,
// focus() on an element inside it does nothing unless the focus is already in
// that widget; the reader's own clicks and Tab focus it as before.

/** Elements whose widget is starting, with how many starts of each run now. */
const focusGuarded = new Map();
const nativeFocus = HTMLElement.prototype.focus;

function guardedFocus(...args) {
  for (const element of focusGuarded.keys()) {
    if (element.contains(this) && !element.contains(document.activeElement)) return;
  }
  return nativeFocus.apply(this, args);
}

/** Runs `start` (a widget's start in `element`) with focus() inside `element` guarded. */
async function withoutFocusGrab(element, start) {
  if (focusGuarded.size === 0) HTMLElement.prototype.focus = guardedFocus;
  focusGuarded.set(element, (focusGuarded.get(element) ?? 0) + 1);
  try {
    return await start();
  } finally {
    const n = focusGuarded.get(element) - 1;
    if (n > 0) focusGuarded.set(element, n);
    else focusGuarded.delete(element);
    // (Unless other code of the page has replaced focus() meanwhile.)
    if (focusGuarded.size === 0 && HTMLElement.prototype.focus === guardedFocus) HTMLElement.prototype.focus = nativeFocus;
  }
}

/** One wasm instance and the widgets running on it. */
class Instance {
  /** Set by the panic listener: nothing may call into this instance any more. */
  dead = false;
  /** Running widgets by their Rust id (Widget.id()). */
  widgets = new Map();
  /** Elements whose widget is starting on this instance (no id yet). */
  starting = new Set();

  constructor(glue, n) {
    this.glue = glue;
    this.n = n;
  }
}

/**
 * A function returning a v128 (i8x16.popcnt of a splat): valid only where the
 * browser has wasm SIMD (as in the wasm-feature-detect package).
 */
const SIMD_PROBE = new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0, 10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11]);

/**
 * The build this browser runs: "webgpu" when its WebGPU gives an adapter, else
 * "webgl2"; both use wasm SIMD, so a browser without it (Safari before 16.4)
 * gets "webgl2_nosimd".
 */
async function pickBuild() {
  if (!WebAssembly.validate(SIMD_PROBE)) {
    console.info("Mat4 Lab: no WebAssembly SIMD here, using the WebGL2 build without it");
    return "webgl2_nosimd";
  }
  try {
    if (navigator.gpu && (await navigator.gpu.requestAdapter())) return "webgpu";
  } catch (e) {
    console.info("Mat4 Lab: WebGPU is not usable here, using WebGL2", e);
  }
  return "webgl2";
}

/** The build this page runs (a promise of pickBuild()'s answer), asked once. */
let buildChoice = null;

/** The page's build, picked on the first call. */
function chosenBuild() {
  buildChoice ??= pickBuild();
  return buildChoice;
}

/**
 * Where a page's loader offers its compiled wasm to the iframes of the same
 * origin that load this same loader (embed.html): one key per folder of files.
 */
const SHARE_KEY = Symbol.for(`mat4lab.compiled ${new URL("./", import.meta.url).href}`);

/**
 * The parent page's offer of its compiled wasm (the function under SHARE_KEY),
 * if the parent is of the same origin and loads the loader from this folder;
 * else null.
 */
function parentShare() {
  try {
    // Reading a cross-origin parent throws: then the iframe compiles its own.
    const share = window.parent !== window ? window.parent[SHARE_KEY] : undefined;
    return typeof share === "function" ? share : null;
  } catch {
    return null;
  }
}

/**
 * The compiled wasm of the parent page's loader (see parentShare()), or null.
 * An iframe that gets it downloads and compiles nothing (its instances are
 * still its own).
 */
async function fromParent() {
  const share = parentShare();
  if (!share) return null;
  try {
    const got = await share();
    return got && got.module && typeof got.build === "string" ? got : null;
  } catch {
    return null;
  }
}

/** Downloads and compiles the page's wasm, once (while it streams in). */
function compileWasm() {
  compiling ??= (async () => {
    compiled = await fromParent();
    if (compiled) return;
    const build = await chosenBuild();
    // The first instance's glue JS loads while the wasm streams in (loadWasm()
    // imports the same URL, which the module map then has): on the one-widget
    // page it was fetched 20 ms after the compile otherwise. A failure shows there.
    import(glueUrl(build, 0)).catch(() => {});
    const url = new URL(`./mat4lab_web_${build}_bg.wasm`, import.meta.url);
    const response = await fetchWithProgress(url);
    if (!response.ok) throw new Error(`Mat4 Lab could not download ${url.pathname}: HTTP ${response.status} ${response.statusText}`);
    // Streaming compilation needs the wasm MIME type; a server without it still works, slower.
    const module = (response.headers.get("Content-Type") ?? "").startsWith("application/wasm")
      ? await WebAssembly.compileStreaming(response)
      : await WebAssembly.compile(await response.arrayBuffer());
    compiled = { build, module };
  })();
  compiling.catch(() => (compiling = null));
  return compiling;
}

// Same-origin iframes of this page (embed.html) take the wasm compiled here
// instead of downloading and compiling it again (see fromParent()), and start
// their widgets in this page's turns (see startTurn()).
Object.defineProperty(window, SHARE_KEY, {
  value: () => compileWasm().then(() => ({ build: compiled.build, module: compiled.module, turn: compiled.turn ?? localTurn })),
  configurable: true,
});

// ---------------------------------------------------------------------------
// Start turns: the page's first widget starts alone.
//
// The first widget to start (an iframe of the same origin counts: it asks the
// page) starts alone, and the others once it has drawn its first frame, failed,
// gone off screen or been destroyed, or after FIRST_ALONE_MS. Started together,
// each one's start and first UI pass (text layout and glyphs, 100 ms or more)
// ran before any of them showed.
// - WebGPU (the widgets share one device, shared_gpu.rs): on the demo page its
//   first widget drew at 843 instead of 1088 ms (8 alternating cold loads,
//   medians); the ten-widget page was all drawn at 1071 instead of 1125 ms.
// - WebGL2 (a context per widget): the demo page's first widget drew at 629
//   instead of 761 ms (8 alternating cold loads, medians; every load of one
//   faster than every load of the other). The ten-widget page, every widget on
//   screen, was all drawn later, at 1632 instead of 1442 ms (8 loads): its first
//   widget's start no longer overlaps the nine others'. A reader looks at the
//   first widget; a course page starts its widgets as they come into view. (An
//   earlier build, 2026-12-17, measured no gain on the demo page: 848 vs 862 ms.)

/** How long the other widgets wait at most for the first one's first frame (ms). */
const FIRST_ALONE_MS = 5000;
/** The first widget's turn: a promise resolved when the others may start. */
let firstTurnOver = null;

/**
 * This page's turn for a widget about to start: resolves when it may start,
 * with a function to call once its first frame is drawn (or it will draw
 * none), or with null when nobody waits for it.
 */
function localTurn() {
  if (firstTurnOver) return firstTurnOver.then(() => null);
  let over;
  firstTurnOver = new Promise((resolve) => (over = resolve));
  setTimeout(over, FIRST_ALONE_MS);
  // A timer, not at once: the first frame is committed before the others'
  // starts take the main thread. (Resolving twice changes nothing.)
  return Promise.resolve(() => setTimeout(over, 0));
}

/** The turn of a widget about to start (the parent page's, in an iframe that shares its wasm). */
async function startTurn() {
  const turn = typeof compiled.turn === "function" ? compiled.turn : localTurn;
  try {
    const end = await turn();
    return typeof end === "function" ? end : null;
  } catch {
    // The parent page went away: nobody waits.
    return null;
  }
}

// The build is picked as soon as the loader runs, not at the first mount: the
// WebGPU adapter request takes 100-400 ms here (it starts the browser's GPU
// process), and so runs while the page still loads (on the demo page the wasm
// request started ~400 ms after the loader had loaded). Nothing is downloaded
// before a widget mounts. A same-origin iframe whose page shares its module
// (see fromParent()) asks nothing.
if (!parentShare()) chosenBuild();

/**
 * The glue module of `build` for wasm instance `n`. The first instance has the
 * plain URL (what the bench imports to read its memory); each later one its
 * own, so its module globals are new.
 */
function glueUrl(build, n) {
  return `./mat4lab_web_${build}.js${n === 0 ? "" : `?instance=${n}`}`;
}

/** The instance new widgets start on: the current one, or a fresh one after a panic. */
function loadWasm() {
  if (!instanceReady) {
    const ready = (async () => {
      await compileWasm();
      const n = instanceCount++;
      const glue = await import(glueUrl(compiled.build, n));
      await glue.default({ module_or_path: compiled.module });
      const inst = new Instance(glue, n);
      glue.setPanicListener((message, id) => onPanic(inst, message, id));
      return inst;
    })();
    ready.catch(() => {
      if (instanceReady === ready) instanceReady = null;
    });
    instanceReady = ready;
  }
  return instanceReady;
}

/**
 * The panic listener of instance `inst`, called inside the panicking wasm code
 * with its message and the id of the widget that was running (if known). Marks
 * the instance dead at once; the rest runs after the wasm call has unwound.
 */
function onPanic(inst, message, id) {
  if (inst.dead) return;
  inst.dead = true;
  // New widgets, and the restarted ones, go to a fresh instance.
  instanceReady = null;
  const text =
    `Mat4 Lab stopped after an internal error (${message}). ` +
    "Reload the page to start it again.";
  console.error(text);
  const culprit = id === undefined ? undefined : inst.widgets.get(id);
  queueMicrotask(() => {
    if (culprit) culprit._crashed(text);
    // A panic outside any running widget: one that was starting.
    else for (const element of inst.starting) showCrash(element, text);
    const others = [...inst.widgets.values()].filter((w) => w !== culprit);
    if (others.length > 0) {
      console.warn(`Mat4 Lab: restarting ${others.length} other widget(s) of this page on a fresh wasm instance, with their state`);
    }
    for (const w of others) w._restart("panic");
  });
}

/** The panic message in `element`, with a Reload button (in an iframe it reloads just that). */
function showCrash(element, text) {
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
function showNotice(element, text) {
  element.querySelector(":scope > .mat4lab-notice")?.remove();
  const box = document.createElement("div");
  box.className = "mat4lab-notice";
  box.setAttribute("role", "status");
  css(box, {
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
  box.textContent = text;
  element.append(box);
  setTimeout(() => box.remove(), NOTICE_MS);
}

/** Sets styles through the CSSOM (allowed under a strict CSP, unlike style="" attributes). */
function css(el, props) {
  for (const [k, v] of Object.entries(props)) el.style.setProperty(k, v);
}

/** Lesson titles, for the canvas's aria-label and the accessibility mirror. */
const LESSON_TITLES = {
  multiply: "Multiplication",
  homogeneous: "Homogeneous coordinates",
  inverse: "Inverses",
  basis: "Orthonormal basis",
  "axis-angle": "Angle and axis",
  explore: "Explore",
};

/** Styles of a visually hidden element that screen readers still read. */
const VISUALLY_HIDDEN = {
  position: "absolute",
  width: "1px",
  height: "1px",
  overflow: "hidden",
  clip: "rect(0 0 0 0)",
  "white-space": "nowrap",
};

// ---------------------------------------------------------------------------
// The download: progress in bytes for the placeholders.

/** Bytes of the wasm downloaded so far, and its Content-Length (0 when unknown). */
const download = { loaded: 0, total: 0, done: false, listeners: new Set() };

// The placeholders show the progress at most this often (ms). Each update is a
// style, layout and paint of every placeholder and a new frame of the page, and
// the download arrives in dozens of chunks: on a software-rendered browser each
// frame of a long page costs its GPU process tens of milliseconds, which the
// widgets' own WebGPU requests then wait behind.
const PROGRESS_INTERVAL_MS = 250;
let progressTimer = 0;

function showProgress() {
  progressTimer = 0;
  for (const cb of download.listeners) cb();
}

function downloadChanged() {
  if (download.done) {
    clearTimeout(progressTimer);
    showProgress();
  } else if (!progressTimer) {
    progressTimer = setTimeout(showProgress, PROGRESS_INTERVAL_MS);
  }
}

/**
 * Fetches `url` as a Response whose body counts its bytes into `download` as
 * it streams (wasm-bindgen's init still compiles it while it downloads).
 */
async function fetchWithProgress(url) {
  const response = await fetch(url);
  if (!response.ok || !response.body) return response;
  download.total = Number(response.headers.get("Content-Length")) || 0;
  const reader = response.body.getReader();
  const stream = new ReadableStream({
    async pull(controller) {
      const { done, value } = await reader.read();
      if (done) {
        download.done = true;
        downloadChanged();
        controller.close();
        return;
      }
      download.loaded += value.byteLength;
      downloadChanged();
      controller.enqueue(value);
    },
    cancel(reason) {
      return reader.cancel(reason);
    },
  });
  return new Response(stream, { status: response.status, statusText: response.statusText, headers: response.headers });
}

function megabytes(bytes) {
  return `${(bytes / 1e6).toFixed(1)} MB`;
}

// ---------------------------------------------------------------------------
// The frame gate. eframe's web runner asks for an animation frame on every
// frame, painting or not, so an idle widget would still cost 60 callbacks a
// second. The loader routes window.requestAnimationFrame through this gate,
// which knows each widget's frames (a request made inside a widget's frame is
// that widget's; the frame hook from Rust claims a frame) and holds the request
// of a widget that is off screen, or idle: no paint in its last IDLE_FRAMES
// frames and no repaint wanted by egui. Input on the widget, set(), resizes and
// theme changes let the held request go. Requests of other code pass through.

const IDLE_FRAMES = 2;
const nativeRaf = window.requestAnimationFrame.bind(window);
const nativeCancel = window.cancelAnimationFrame.bind(window);
/** The gate's record of the frame callback running now. */
let running = null;
/** Held (or released but not yet run) requests by the id handed out. */
const gated = new Map();
let nextGatedId = 0x40000000;
let gateInstalled = false;

/** One widget's frame bookkeeping. */
class FrameOwner {
  onScreen = true;
  wantsMore = true;
  emptyRun = 0;
  painted = false;
  /** Native requestAnimationFrame calls made for this widget. */
  requests = 0;
  held = new Set();

  get holding() {
    return !this.onScreen || document.hidden || (!this.wantsMore && this.emptyRun >= IDLE_FRAMES);
  }

  /** Called from Rust after each UI pass. */
  framePainted(wantsMore) {
    this.painted = true;
    this.wantsMore = wantsMore;
    if (running && !running.owner) running.owner = this;
    // A pass outside any frame (eframe runs one on a click) is activity too.
    if (!running) this.release();
  }

  /** Lets the held frame request go (if the widget is on screen). */
  release() {
    this.emptyRun = 0;
    if (this.holding) return;
    for (const rec of this.held) schedule(rec);
    this.held.clear();
  }
}

function schedule(rec) {
  if (rec.owner) rec.owner.requests++;
  rec.nativeId = nativeRaf((t) => runFrame(rec, t));
}

function runFrame(rec, t) {
  if (rec.gatedId) gated.delete(rec.gatedId);
  const previous = running;
  running = rec;
  if (rec.owner) rec.owner.painted = false;
  try {
    rec.cb(t);
  } finally {
    running = previous;
    const o = rec.owner;
    if (o) o.emptyRun = o.painted ? 0 : o.emptyRun + 1;
  }
}

function gatedRequestAnimationFrame(cb) {
  const owner = running?.owner ?? null;
  const rec = { cb, owner, nativeId: 0, gatedId: 0 };
  if (!owner) {
    schedule(rec);
    return rec.nativeId;
  }
  rec.gatedId = nextGatedId++;
  gated.set(rec.gatedId, rec);
  if (owner.holding) owner.held.add(rec);
  else schedule(rec);
  return rec.gatedId;
}

function gatedCancelAnimationFrame(id) {
  const rec = gated.get(id);
  if (!rec) return nativeCancel(id);
  gated.delete(id);
  rec.owner?.held.delete(rec);
  if (rec.nativeId) nativeCancel(rec.nativeId);
}

function installGate() {
  if (gateInstalled) return;
  gateInstalled = true;
  window.requestAnimationFrame = gatedRequestAnimationFrame;
  window.cancelAnimationFrame = gatedCancelAnimationFrame;
  document.addEventListener("visibilitychange", () => {
    for (const w of live) w._visibilityChanged();
  });
  // Runs before eframe's own listener picks the change up in its next frame.
  window.matchMedia?.("(prefers-color-scheme: dark)").addEventListener?.("change", () => {
    for (const w of live) w._wake();
  });
  // A drag that leaves the widget still belongs to it.
  for (const type of ["pointerup", "pointermove", "touchmove", "touchend"]) {
    document.addEventListener(
      type,
      (e) => {
        if (type === "pointermove" && e.buttons === 0) return;
        for (const w of live) w._wake();
      },
      { capture: true, passive: true },
    );
  }
}

/** Events on a widget's element after which eframe needs a frame. */
const INPUT_EVENTS = [
  "pointerdown", "pointermove", "pointerup", "pointerleave", "pointerout", "mousemove", "mouseleave",
  "wheel", "touchstart", "keydown", "keyup", "input", "compositionend", "paste", "copy", "cut",
  "focus", "blur", "focusin", "focusout", "dragover", "drop",
];

// ---------------------------------------------------------------------------
// Starting on scroll, and knowing what is on screen.

/** Started widgets: which are on screen (frames are held for the others). */
const visibility =
  typeof IntersectionObserver === "function"
    ? new IntersectionObserver((entries) => {
        for (const e of entries) e.target.mat4lab?._onScreen(e.isIntersecting);
      })
    : null;

/** How near the viewport (px) a widget comes before it starts. */
const NEAR_MARGIN_PX = 200;
/** Elements waiting to start until they come near the viewport. */
const lazyStarts = new WeakMap();
const nearViewport =
  typeof IntersectionObserver === "function"
    ? new IntersectionObserver(
        (entries) => {
          for (const e of entries) {
            if (!e.isIntersecting) continue;
            nearViewport.unobserve(e.target);
            const go = lazyStarts.get(e.target);
            lazyStarts.delete(e.target);
            go?.();
          }
        },
        { rootMargin: `${NEAR_MARGIN_PX}px` },
      )
    : null;

/**
 * Whether `element` is shown and within NEAR_MARGIN_PX of the viewport right
 * now (a layout read; reserve() has just made one). Such a widget starts at
 * once instead of at the observer's first callback, which comes with the
 * page's first rendering: on the demo page, on WebGL2, that held the wasm
 * download back until 250-290 ms, against 130 ms on the one-widget page.
 * Clipping by a scrolled ancestor is not seen here (the observer sees it):
 * such a widget just starts a little early.
 */
function nearViewportNow(element) {
  const m = NEAR_MARGIN_PX;
  let win = window;
  for (let el = element; ; ) {
    const r = el.getBoundingClientRect();
    if (r.width === 0 && r.height === 0) return false;
    if (!(r.bottom >= -m && r.right >= -m && r.top <= win.innerHeight + m && r.left <= win.innerWidth + m)) return false;
    if (win.parent === win) return true;
    // In an iframe, the iframe must be near its page's viewport too: an iframe
    // further down a course page waits like an inline widget would. A
    // cross-origin page hides the iframe element (null): the observer decides,
    // since it sees the top page's viewport.
    el = win.frameElement;
    if (!el) return false;
    win = win.parent;
  }
}

// ---------------------------------------------------------------------------
// The element: its reserved size, placeholder, errors, messages, mirror.

function showError(element, text) {
  element.querySelector(":scope > canvas.mat4lab-canvas")?.remove();
  element.querySelector(":scope > .mat4lab-loading")?.remove();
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
  element.querySelector(":scope > .mat4lab-messages")?.remove();
  if (messages.length === 0) return;
  const box = document.createElement("div");
  box.className = "mat4lab-messages";
  box.setAttribute("role", "status");
  css(box, VISUALLY_HIDDEN);
  box.textContent = messages.join("\n");
  element.append(box);
}

/**
 * Reserves the widget's size before it starts (no layout jump when it does)
 * and shows a placeholder with the download's progress.
 */
function reserve(element) {
  if (element.classList.contains("mat4lab-host")) return;
  element.classList.add("mat4lab-host");
  if (getComputedStyle(element).position === "static") css(element, { position: "relative" });
  // An element without a height of its own gets a usable one.
  if (element.clientHeight < 120) css(element, { height: "540px" });
  if (element.querySelector(":scope > .mat4lab-loading")) return;
  const box = document.createElement("div");
  box.className = "mat4lab-loading";
  css(box, {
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
  // the WebGPU adapter, in the same GPU process (demo page, 5 alternating
  // cold loads: the wasm request went out at a median 612 instead of 716 ms on
  // WebGPU, 189 instead of 255 on WebGL2). The label says "Mat4 Lab" meanwhile.
  css(bar, { width: "min(60%, 20em)", visibility: "hidden" });
  box.append(label, bar);
  const update = () => {
    if (!box.isConnected) {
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
  element.append(box);
  download.listeners.add(update);
  update();
}

function prepare(element) {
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
  return newCanvas(element);
}

/** A new canvas for the widget in `element` (the first, or after a restart). */
function newCanvas(element) {
  const canvas = document.createElement("canvas");
  canvas.className = "mat4lab-canvas";
  canvas.setAttribute("aria-label", `Mat4 Lab: interactive 4×4 matrix widget. ${KEYBOARD_HINT}`);
  css(canvas, { display: "block", width: "100%", height: "100%" });
  element.append(canvas);
  return canvas;
}

/** Formats a matrix entry for the mirror: 6 significant digits, tiny values as 0. */
function entryText(x) {
  if (Math.abs(x) < 5e-13) return "0";
  return String(Number(x.toPrecision(6)));
}

/**
 * The accessibility mirror: a visually hidden region, first in the widget's
 * Tab order, with the result matrix as a table (row and column headers, M_ij)
 * and the checks; polite live region, shown while it has focus.
 */
function createMirror(element) {
  const box = document.createElement("div");
  box.className = "mat4lab-mirror";
  box.tabIndex = 0;
  box.setAttribute("role", "region");
  box.setAttribute("aria-live", "polite");
  const hidden = () => {
    for (const k of ["inset", "padding", "background", "color", "z-index", "max-height", "overflow-y", "border"]) {
      box.style.removeProperty(k);
    }
    css(box, VISUALLY_HIDDEN);
  };
  const shown = () => {
    for (const k of Object.keys(VISUALLY_HIDDEN)) box.style.removeProperty(k);
    css(box, {
      position: "absolute",
      inset: "0 auto auto 0",
      padding: "0.75em",
      background: "#fff",
      color: "#111",
      border: "2px solid #236",
      "z-index": "10",
      "max-height": "100%",
      "overflow-y": "auto",
      font: "14px/1.4 system-ui, sans-serif",
    });
  };
  hidden();
  box.addEventListener("focusin", shown);
  box.addEventListener("focusout", hidden);
  element.prepend(box);
  return box;
}

function renderMirror(box, { lesson, rows, checks, shareLink }) {
  const title = LESSON_TITLES[lesson] ?? lesson;
  box.setAttribute("aria-label", `Mat4 Lab, ${title}: the matrix and checks as text`);
  const parts = [];
  const heading = document.createElement("p");
  heading.textContent = `Lesson: ${title}.`;
  parts.push(heading);
  if (rows) {
    const table = document.createElement("table");
    table.className = "mat4lab-mirror-matrix";
    const caption = document.createElement("caption");
    caption.textContent = "The result matrix M (M_ij: row i, column j)";
    const head = document.createElement("tr");
    head.append(document.createElement("td"));
    for (let j = 0; j < 4; j++) {
      const th = document.createElement("th");
      th.scope = "col";
      th.textContent = `column ${j}`;
      head.append(th);
    }
    const thead = document.createElement("thead");
    thead.append(head);
    const tbody = document.createElement("tbody");
    rows.forEach((row, i) => {
      const tr = document.createElement("tr");
      const th = document.createElement("th");
      th.scope = "row";
      th.textContent = `row ${i}`;
      tr.append(th);
      row.forEach((x, j) => {
        const td = document.createElement("td");
        td.dataset.value = String(x);
        td.setAttribute("aria-label", `M_${i}${j} = ${entryText(x)}`);
        td.textContent = entryText(x);
        tr.append(td);
      });
      tbody.append(tr);
    });
    table.append(caption, thead, tbody);
    parts.push(table);
  }
  if (checks.length > 0) {
    const list = document.createElement("ul");
    list.className = "mat4lab-mirror-checks";
    for (const [name, value] of checks) {
      const li = document.createElement("li");
      li.textContent = name.startsWith("det") ? `${name} = ${value.toFixed(6)}` : `${name}: residual ${value.toExponential(1)}`;
      list.append(li);
    }
    parts.push(list);
  }
  // The share action, for keyboard and screen-reader users (and anyone who tabs here).
  const share = document.createElement("p");
  const button = document.createElement("button");
  button.type = "button";
  button.className = "mat4lab-copy-link";
  button.textContent = "Copy a link to this view";
  const status = document.createElement("span");
  status.setAttribute("role", "status");
  button.addEventListener("click", () => {
    const link = shareLink();
    navigator.clipboard?.writeText(link).then(
      () => (status.textContent = " Copied."),
      // No clipboard (permissions, an insecure origin): show the link to copy by hand.
      () => (status.textContent = ` ${link}`),
    ) ?? (status.textContent = ` ${link}`);
  });
  share.append(button, status);
  parts.push(share);
  box.replaceChildren(...parts);
}

// ---------------------------------------------------------------------------
// Options the loader handles itself, persistence.

const STORAGE_PREFIX = "mat4lab:v1:";

function flag(value, fallback) {
  if (value === undefined) return fallback;
  return !(value === false || String(value).trim() === "false");
}

function prefersReducedMotion() {
  return window.matchMedia?.("(prefers-reduced-motion: reduce)").matches ?? false;
}

/** Splits mount() options into the core's options and the loader's (persist, lazy). */
function splitOptions(options) {
  const core = { ...(options ?? {}) };
  const persist = flag(core.persist, true);
  const lazy = flag(core.lazy, false);
  delete core.persist;
  delete core.lazy;
  if (!("animate" in core) && prefersReducedMotion()) core.animate = false;
  return { core, persist, lazy };
}

/** The same for a query string: the loader's keys are taken out of it. */
function splitQuery(query, lazyByDefault = false) {
  const kept = [];
  let persist = true;
  let lazy = lazyByDefault;
  let animate = false;
  let state = false;
  for (const pair of String(query).replace(/^\?/, "").split("&")) {
    if (pair === "") continue;
    const [rawKey, ...rest] = pair.split("=");
    let key = rawKey;
    try {
      key = decodeURIComponent(rawKey.replace(/\+/g, " "));
    } catch {
      // Kept as typed; the core names it.
    }
    if (key === "persist") {
      persist = flag(decodeURIComponent(rest.join("=")), true);
      continue;
    }
    if (key === "lazy") {
      lazy = flag(decodeURIComponent(rest.join("=")), lazyByDefault);
      continue;
    }
    animate ||= key === "animate";
    state ||= key === "state";
    kept.push(pair);
  }
  if (!animate && !state && prefersReducedMotion()) kept.push("animate=false");
  return { query: kept.length ? `?${kept.join("&")}` : "", persist, lazy };
}

function storageKey(element, extra = "") {
  const id =
    element.id ||
    `#${[...document.querySelectorAll("[data-mat4lab], .mat4lab-host")].indexOf(element)}`;
  return `${STORAGE_PREFIX}${location.pathname}${extra}#${id}`;
}

function storageGet(key) {
  try {
    return localStorage.getItem(key);
  } catch {
    return null;
  }
}

function storageSet(key, value) {
  try {
    if (value === null) localStorage.removeItem(key);
    else localStorage.setItem(key, value);
  } catch {
    // Storage full or forbidden (private mode, sandboxed iframe): keep going.
  }
}

// ---------------------------------------------------------------------------
// The handle.

/** The handle of one widget (see mat4lab.d.ts). It outlives restarts of its graphics. */
class Mat4LabWidget {
  /** The Rust Widget (null while restarting, after a crash, after destroy()). */
  #w = null;
  /** The Instance it runs on. */
  #instance = null;
  /** Its Rust id in that instance. */
  #id = 0;
  #listeners = new Set();
  #frames = new FrameOwner();
  #author;
  #storageKey;
  #messages;
  #mirror;
  #canvas;
  /** eframe's hidden text input (focused while a field is edited), or null. */
  #agent = null;
  #resize;
  #backend;
  /** The last state JSON (kept on every change, to restart with after a fault). */
  #stateJson = null;
  /** UI passes run, over all restarts. */
  #frameCount = 0;
  /** Native frame requests of the earlier runners (FrameOwner counts the current one's). */
  #requestsBefore = 0;
  #firstFrameMs;
  #dark = false;
  #restarts = 0;
  #restarting = false;
  /** Why the widget is down for good (its panic message), or null. */
  #down = null;
  #destroyed = false;
  #onInput = () => this.#frames.release();
  /** Paused after losing its WebGL context to the browser's limit (see GL_CONTEXT_LIMIT). */
  #paused = false;
  #onContextLost = () => {
    if (!this.#alive() || this.#restarting || this.#paused) return;
    // This widget counts too: more than the limit means the browser dropped the oldest.
    if (glContextsHeld() > GL_CONTEXT_LIMIT) this.#pause();
    else this.#lost("its WebGL2 context was lost");
  };
  #onPausedClick = () => this._resume();
  /** When the wheel hint was last shown (ms, performance.now()). */
  #wheelHintAt = -Infinity;
  // The wheel scrolls the page. eframe prevents the default of every wheel
  // event over the canvas, so a course page stopped scrolling wherever a
  // widget passed under the pointer (a Chromebook's touchpad scrolls with
  // wheel events too). Now, as with embedded maps, the wheel goes to the widget
  // only while the focus is in it (after a click or Tab) or with Ctrl held (a
  // touchpad's pinch); otherwise it scrolls the page, and a hint says how to zoom.
  #onWheel = (e) => {
    if (e.ctrlKey || e.metaKey || this.element.contains(document.activeElement)) return;
    if (e.target !== this.#canvas) return;
    e.stopImmediatePropagation();
    const now = performance.now();
    if (now - this.#wheelHintAt > NOTICE_MS) {
      this.#wheelHintAt = now;
      showNotice(this.element, WHEEL_HINT);
    }
  };
  /** When the touch hint was last shown (ms, performance.now()). */
  #touchHintAt = -Infinity;
  // Touch, likewise: eframe prevents the default of touchstart and touchmove
  // over its canvas, so a swipe over a widget never scrolled the page (on a
  // phone, where a widget is the page's width, there was nowhere else to
  // swipe). While the focus is not in the widget, its touches (and touch
  // pointers) are kept from eframe: a swipe scrolls the page, and a tap only
  // focuses the widget (the browser's own focus on tap), after which touch
  // works the widget as before.
  #onTouch = (e) => {
    if (e.target !== this.#canvas || this.element.contains(document.activeElement)) return;
    if (e.type.startsWith("pointer") && e.pointerType !== "touch") return;
    e.stopImmediatePropagation();
    const now = performance.now();
    if ((e.type === "touchstart" || e.type === "pointerdown") && now - this.#touchHintAt > NOTICE_MS) {
      this.#touchHintAt = now;
      showNotice(this.element, TOUCH_HINT);
    }
  };
  /** Escape was the last key pressed in the canvas: the next Tab leaves the widget. */
  #escaped = false;
  // No keyboard trap (WCAG 2.1.2). While the canvas has the focus, eframe keeps
  // Tab from the browser, for egui's own Tab order through the controls, so
  // Tab alone never left the widget. Escape, then Tab (or Shift+Tab), now
  // leaves it: the Tab goes to the browser and not to eframe. Said in the
  // canvas's label and shown when the canvas gets the focus from the keyboard.
  #onKeyDown = (e) => {
    if (e.target === this.#mirror || !this.element.contains(e.target)) return;
    if (e.key === "Escape") {
      this.#escaped = true;
    } else if (e.key === "Tab" && this.#escaped) {
      this.#escaped = false;
      e.stopImmediatePropagation();
    } else if (!["Shift", "Control", "Alt", "Meta"].includes(e.key)) {
      this.#escaped = false;
    }
  };
  /** The hint, when the keyboard brings the focus to the canvas from another element. */
  #onFocusIn = (e) => {
    // eframe moves the focus between the canvas and its text input (through
    // none, when it blurs one first) as fields are edited: that is not coming in.
    const from = e.relatedTarget;
    if (!from || from === this.#canvas || from === this.#agent) return;
    if (e.target === this.#canvas && this.#canvas.matches(":focus-visible")) showNotice(this.element, KEYBOARD_HINT);
  };
  /** The focus went to an element outside the widget: an Escape pressed before no longer counts. */
  #onFocusOut = (e) => {
    if (e.relatedTarget instanceof Node && !this.element.contains(e.relatedTarget)) this.#escaped = false;
  };
  /** Called once: at the first frame, or when there will be none soon (off screen, destroyed). */
  #onFirstFrame = null;

  constructor(element, w, { author, storageKey, canvas, instance, onFirstFrame = null }) {
    this.element = element;
    this.#onFirstFrame = onFirstFrame;
    this.#author = author;
    this.#storageKey = storageKey;
    this.#messages = w.messages();
    this.#mirror = createMirror(element);
    // Before the input listeners: a wheel or swipe that scrolls the page wakes nothing.
    element.addEventListener("wheel", this.#onWheel, { capture: true, passive: true });
    for (const type of TOUCH_EVENTS) element.addEventListener(type, this.#onTouch, { capture: true, passive: true });
    for (const type of INPUT_EVENTS) element.addEventListener(type, this.#onInput, { capture: true, passive: true });
    element.addEventListener("keydown", this.#onKeyDown, { capture: true });
    element.addEventListener("focusin", this.#onFocusIn);
    element.addEventListener("focusout", this.#onFocusOut);
    if (typeof ResizeObserver === "function") {
      this.#resize = new ResizeObserver(() => this.#onInput());
      this.#resize.observe(element);
    }
    visibility?.observe(element);
    this.#attach(w, instance, canvas);
  }

  /** Connects the Rust Widget `w` (on `instance`, drawing into `canvas`) to this handle. */
  #attach(w, instance, canvas) {
    const onScreen = this.#frames.onScreen;
    this.#frames = new FrameOwner();
    this.#frames.onScreen = onScreen;
    this.#w = w;
    this.#instance = instance;
    this.#id = w.id();
    this.#canvas = canvas;
    this.#backend = w.backend();
    instance.widgets.set(this.#id, this);
    live.add(this);
    w.setChangeListener((stateJson) => {
      this.#stateJson = stateJson;
      this.#saved(stateJson);
      queueMicrotask(() => {
        if (!this.#alive()) return;
        this.#refresh();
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
    w.setFrameListener((wantsMore) => {
      this.#frameCount++;
      this.#frames.framePainted(wantsMore);
      this.#firstFrameDone();
      if (!this.#placeholderGone) this.#removePlaceholder();
    });
    // A lost GPU: WebGPU reports it through wgpu (from inside the wasm, so the
    // restart waits for that call to return); WebGL2 on the canvas.
    if (this.#backend === "webgpu") {
      w.setDeviceLostListener((message) => queueMicrotask(() => this.#lost(`its WebGPU device was lost (${message})`)));
    }
    canvas.addEventListener("webglcontextlost", this.#onContextLost);
    // eframe's hidden text input, after the canvas: focused by eframe while a
    // field is edited, but no stop of its own for Tab (it would hold the Tab
    // that leaves the widget).
    const agent = canvas.nextElementSibling;
    this.#agent = agent instanceof HTMLInputElement ? agent : null;
    if (this.#agent) this.#agent.tabIndex = -1;
    if (!onScreen) w.setVisible(false);
    w.requestRepaint();
    // Lost while it started (before the listener above): handled the same way.
    if (this.#backend === "webgl2" && canvas.getContext("webgl2")?.isContextLost()) queueMicrotask(this.#onContextLost);
  }

  /** Tells whoever waits for this widget's first frame (the start turns) that it is drawn, or will not be soon. */
  #firstFrameDone() {
    const f = this.#onFirstFrame;
    this.#onFirstFrame = null;
    f?.();
  }

  /** Whether the Rust Widget may be called. */
  #alive() {
    return this.#w !== null && !this.#instance.dead;
  }

  /** The Rust Widget, or an Error saying why there is none. */
  #api() {
    if (this.#alive()) return this.#w;
    if (this.#down) throw new Error(this.#down);
    if (this.#destroyed) throw new Error("Mat4 Lab: this widget was destroyed");
    throw new Error("Mat4 Lab: this widget is restarting its graphics; try again in a moment");
  }

  /**
   * Disconnects the Rust Widget: destroys it when its instance is alive; else
   * (after a panic) calls nothing in it and just drops the canvas.
   */
  #detach() {
    const w = this.#w;
    if (!w) return;
    const alive = this.#alive();
    const heldGl = this._holdsGl;
    this.#w = null;
    this.#instance.widgets.delete(this.#id);
    live.delete(this);
    const canvas = this.#canvas;
    canvas.removeEventListener("webglcontextlost", this.#onContextLost);
    if (alive) {
      try {
        w.destroy();
        w.free();
      } catch (e) {
        console.warn("Mat4 Lab: stopping the widget's runner failed", e);
      }
    }
    canvas.remove();
    // Frames requested for this runner: held ones are dropped, scheduled ones cancelled.
    for (const [id, rec] of gated) {
      if (rec.owner !== this.#frames) continue;
      if (rec.nativeId) nativeCancel(rec.nativeId);
      gated.delete(id);
    }
    this.#frames.held.clear();
    this.#requestsBefore += this.#frames.requests;
    this.#frames.requests = 0;
    // Give the WebGL context back now rather than at garbage collection: a page
    // gets only about 16 live WebGL contexts. (Rust destroy() destroys a WebGPU device.)
    if (this.#backend === "webgl2") canvas.getContext("webgl2")?.getExtension("WEBGL_lose_context")?.loseContext();
    // A context is free now: a paused widget on screen may have it (not while this one restarts).
    if (heldGl && !this.#restarting) queueMicrotask(resumePaused);
  }

  /** A lost GPU device or context: restart with the state, on the same instance. */
  #lost(why) {
    if (!this.#alive() || this.#restarting) return;
    console.warn(`Mat4 Lab: ${why}; restarting the widget with its state`);
    this._restart("gpu");
  }

  /**
   * Starts the widget again in the same element with its last state, on the
   * current instance (a fresh one after a panic): `reason` is "gpu" or "panic".
   */
  async _restart(reason) {
    if (this.#restarting || this.#destroyed || this.#down) return;
    this.#restarting = true;
    this.#paused = false;
    this.element.querySelector(":scope > .mat4lab-paused")?.remove();
    if (this.#alive()) {
      try {
        this.#stateJson = this.#w.state();
      } catch {
        // Keep the cached state.
      }
    }
    const hadFocus = this.element.contains(document.activeElement);
    this.#detach();
    try {
      let w, inst, canvas;
      do {
        canvas = newCanvas(this.element);
        inst = await loadWasm();
        inst.starting.add(this.element);
        try {
          const options = this.#stateJson === null ? (this.#author.options ?? {}) : JSON.parse(this.#stateJson);
          // A widget that had the focus before the restart may take it again.
          w = await countedStart(() => inst.glue.start(canvas, options), this.element, hadFocus);
        } finally {
          inst.starting.delete(this.element);
        }
        // The instance panicked meanwhile (in another widget): once more, on a fresh one.
        if (inst.dead) canvas.remove();
      } while (inst.dead);
      if (this.#destroyed) {
        w.destroy();
        w.free();
        return;
      }
      this.#restarts++;
      this.#attach(w, inst, canvas);
      this.#refresh();
      showNotice(
        this.element,
        reason === "gpu"
          ? "Graphics were reset; your matrix was kept"
          : "Mat4 Lab restarted this widget after an error in another one; your matrix was kept",
      );
      console.info(`Mat4 Lab: widget restarted with ${this.#backend} (after ${reason === "gpu" ? "a GPU reset" : "a panic"})`);
    } catch (e) {
      const why = e instanceof Error ? e.message : String(e);
      const text = why.startsWith("Mat4 Lab") ? why : `Mat4 Lab could not restart: ${why}`;
      console.error(text);
      this.#down = text;
      showError(this.element, text);
    } finally {
      this.#restarting = false;
    }
  }

  /** Whether this widget holds a WebGL context (for the page's count). */
  get _holdsGl() {
    return this.#backend === "webgl2" && this.#w !== null && !this.#paused;
  }

  /** Whether this widget is paused (see GL_CONTEXT_LIMIT) and on screen. */
  get _pausedOnScreen() {
    return this.#paused && this.#frames.onScreen;
  }

  /** Lost its WebGL context to the page's limit: keep the widget (state, API), stop drawing. */
  #pause() {
    this.#paused = true;
    this.#w.setVisible(false);
    console.warn(
      `Mat4 Lab: a widget lost its WebGL2 context: this page has more widgets than the ${GL_CONTEXT_LIMIT} ` +
        "WebGL contexts a browser keeps at once; it is paused, with its state, until it is clicked",
    );
    const box = document.createElement("div");
    box.className = "mat4lab-paused";
    box.setAttribute("role", "status");
    css(box, {
      position: "absolute",
      inset: "0",
      display: "flex",
      "align-items": "center",
      "justify-content": "center",
      "text-align": "center",
      padding: "1em",
      background: "rgba(128, 128, 128, 0.85)",
      color: "#fff",
      font: "14px/1.4 system-ui, sans-serif",
      cursor: "pointer",
      "z-index": "5",
    });
    box.textContent = "Paused: this page has more 3D widgets than the browser draws at once. Click to resume.";
    box.addEventListener("click", this.#onPausedClick);
    this.element.append(box);
  }

  /** Restarts a paused widget (its context was lost: it needs a new canvas). */
  _resume() {
    if (!this.#paused) return;
    this.#paused = false;
    this.element.querySelector(":scope > .mat4lab-paused")?.remove();
    this._restart("gpu");
  }

  /** This widget's code panicked: show the message, call nothing in its instance. */
  _crashed(text) {
    this.#down = text;
    this.#paused = false;
    this.element.querySelector(":scope > .mat4lab-paused")?.remove();
    this.#detach();
    showCrash(this.element, text);
  }

  #placeholderGone = false;

  #removePlaceholder() {
    this.#placeholderGone = true;
    this.element.querySelector(":scope > .mat4lab-loading")?.remove();
  }

  /** Restores the saved state, if any (a bad one is dropped). */
  _restore() {
    if (!this.#storageKey) return;
    const saved = storageGet(this.#storageKey);
    if (saved === null) return;
    let state;
    try {
      state = JSON.parse(saved);
    } catch {
      state = null;
    }
    const messages = state ? this.#api().replace(state) : ["unreadable"];
    if (messages.length > 0) {
      console.warn(`Mat4 Lab: the saved state of this widget was dropped (${messages.join("; ")})`);
      storageSet(this.#storageKey, null);
      this.#replaceWithAuthor();
    }
  }

  #replaceWithAuthor() {
    const a = this.#author;
    const w = this.#api();
    this.#messages = a.query !== undefined ? w.replaceFromQuery(a.query) : w.replace(a.options);
    showMessages(this.element, this.#messages);
  }

  #saved(stateJson) {
    if (this.#storageKey) storageSet(this.#storageKey, stateJson);
  }

  /** Updates the cached state, the mirror and the canvas's label after any change. */
  #refresh() {
    if (!this.#alive()) return;
    const w = this.#w;
    this.#stateJson = w.state();
    const state = JSON.parse(this.#stateJson);
    const title = LESSON_TITLES[state.lesson] ?? state.lesson;
    this.#canvas.setAttribute("aria-label", `Mat4 Lab, ${title} lesson: interactive 4×4 matrix widget. ${KEYBOARD_HINT}`);
    renderMirror(this.#mirror, {
      lesson: state.lesson,
      rows: w.matrix(),
      checks: JSON.parse(w.checks()),
      shareLink: () => this.shareLink(),
    });
  }

  /** After set(), reset(): save, mirror, and a frame. */
  #afterChange() {
    this.#refresh();
    this.#saved(this.#stateJson);
    this.#frames.release();
  }

  _onScreen(onScreen) {
    const changed = onScreen !== this.#frames.onScreen;
    this.#frames.onScreen = onScreen;
    // Off screen, its frames are held: the other widgets need not wait.
    if (!onScreen) this.#firstFrameDone();
    if (this.#paused) {
      if (onScreen) resumePaused();
      return;
    }
    // A widget starts as on screen, so the observer's first report of one that
    // is changes nothing: waking it would cost two more UI passes and paints
    // (egui runs one more after each request) while the page's other widgets start.
    if (changed) this._visibilityChanged();
  }

  _visibilityChanged() {
    if (!this.#alive() || this.#paused) return;
    const visible = this.#frames.onScreen && !document.hidden;
    this.#w.setVisible(visible);
    if (visible) this._wake();
  }

  _wake() {
    if (!this.#alive() || this.#paused) return;
    this.#w.requestRepaint();
    this.#frames.release();
  }

  _started() {
    this.#refresh();
  }

  /** The lesson's result as 4 rows: `matrix()[i][j]` is M_ij. */
  matrix() {
    return this.#api().matrix();
  }

  /** Sets options strictly; throws an Error naming the key, and changes nothing, on bad input. */
  set(options) {
    this.#api().set(options);
    this.#afterChange();
  }

  /**
   * Test only (issue #8): makes the wasm panic in this widget's next frame, as a
   * bug would, to test the panic message. Not part of the API (not in mat4lab.d.ts).
   */
  __testPanic() {
    this.#api().__testPanic();
    this.#frames.release();
  }

  /** The JSON options that reproduce this view exactly. */
  state() {
    return JSON.parse(this.#api().state());
  }

  /** Back to the author's options (forgetting the saved state). */
  reset() {
    this.#replaceWithAuthor();
    if (this.#storageKey) storageSet(this.#storageKey, null);
    this.#refresh();
    this.#frames.release();
  }

  /** A link to embed.html that reproduces this view exactly (`?state=` base64url state JSON). */
  shareLink() {
    return new URL(`embed.html${this.#api().shareQuery()}`, import.meta.url).href;
  }

  /** Copies shareLink() to the clipboard; resolves with the link. */
  async copyLink() {
    const link = this.shareLink();
    await navigator.clipboard.writeText(link);
    return link;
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
    return this.#backend;
  }

  /** Messages about options rejected at start (the widget used the defaults). */
  get messages() {
    return [...this.#messages];
  }

  /** performance.now() of the first rendered frame (of the latest start), or undefined before it. */
  get firstFrameMs() {
    if (this.#alive()) this.#firstFrameMs = this.#w.firstFrameMs();
    return this.#firstFrameMs;
  }

  /** "dark" or "light": the colours the widget draws with now (theme "auto" follows the page). */
  get colorScheme() {
    if (this.#alive()) this.#dark = this.#w.darkMode();
    return this.#dark ? "dark" : "light";
  }

  /**
   * Frame statistics: UI passes run and native animation frames requested
   * (both over all restarts), whether frames are held, and how many times the
   * graphics were restarted after a GPU loss or another widget's panic.
   */
  get stats() {
    return {
      frames: this.#frameCount,
      frameRequests: this.#requestsBefore + this.#frames.requests,
      onScreen: this.#frames.onScreen,
      held: this.#frames.held.size > 0,
      restarts: this.#restarts,
      restarting: this.#restarting,
      paused: this.#paused,
    };
  }

  /** Stops the widget and frees its canvas and GPU resources. Idempotent. */
  destroy() {
    if (this.#destroyed) return;
    this.#destroyed = true;
    this.#firstFrameDone();
    this.#listeners.clear();
    for (const type of INPUT_EVENTS) this.element.removeEventListener(type, this.#onInput, { capture: true });
    this.element.removeEventListener("wheel", this.#onWheel, { capture: true });
    for (const type of TOUCH_EVENTS) this.element.removeEventListener(type, this.#onTouch, { capture: true });
    this.element.removeEventListener("keydown", this.#onKeyDown, { capture: true });
    this.element.removeEventListener("focusin", this.#onFocusIn);
    this.element.removeEventListener("focusout", this.#onFocusOut);
    this.#resize?.disconnect();
    visibility?.unobserve(this.element);
    this.#detach();
    if (this.element.mat4lab === this) delete this.element.mat4lab;
    this.#paused = false;
    for (const sel of [".mat4lab-messages", ".mat4lab-mirror", ".mat4lab-loading", ".mat4lab-notice", ".mat4lab-paused"]) {
      this.element.querySelector(`:scope > ${sel}`)?.remove();
    }
  }
}

async function mountWith(element, author, persist, lazy, starter) {
  if (typeof element === "string") element = document.querySelector(element);
  // A lazy widget keeps its place (reserve()) until it comes near the viewport.
  if (lazy && element instanceof Element) {
    reserve(element);
    await whenNearViewport(element);
  }
  let canvas = prepare(element);
  let w, inst;
  /** Ends this widget's start turn (see startTurn()). */
  let endTurn = null;
  try {
    installGate();
    inst = await loadWasm();
    endTurn = await startTurn();
    for (;;) {
      markStart(element);
      inst.starting.add(element);
      try {
        w = await countedStart(() => starter(inst.glue, canvas), element);
      } finally {
        inst.starting.delete(element);
      }
      if (!inst.dead) break;
      // The instance panicked while this widget started: start it on a fresh one
      // (unless it was this start that panicked).
      const crash = element.querySelector(":scope > .mat4lab-error");
      if (crash) throw new Error(crash.firstChild?.textContent ?? "Mat4 Lab stopped after an internal error");
      canvas.remove();
      canvas = newCanvas(element);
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
  const handle = new Mat4LabWidget(element, w, { author, storageKey: key, canvas, instance: inst, onFirstFrame: endTurn });
  element.mat4lab = handle;
  handle._restore();
  handle._started();
  showMessages(element, handle.messages);
  console.info(`Mat4 Lab: widget started with ${handle.backend}`);
  return handle;
}

/**
 * A User Timing mark "mat4lab start" (its detail: the element's id) as a
 * widget's start begins: seen in the browser's performance tools, and by the
 * tests of the start turns.
 */
function markStart(element) {
  try {
    performance.mark("mat4lab start", { detail: element.id || null });
  } catch {
    // An older browser without mark details: no mark.
  }
}

/** Waits until `element` comes near the viewport (at once if it is, or without IntersectionObserver). */
function whenNearViewport(element) {
  if (!nearViewport || nearViewportNow(element)) return Promise.resolve();
  return new Promise((resolve) => {
    lazyStarts.set(element, resolve);
    nearViewport.observe(element);
  });
}

/**
 * Starts a widget in `element` with `options` (see mat4lab.d.ts). A bad option
 * never throws: it keeps its default and is shown and logged. The promise
 * rejects (after showing a message in the element) only when the widget cannot
 * run at all, e.g. without WebGPU and WebGL2.
 */
export async function mount(element, options = {}) {
  const { core, persist, lazy } = splitOptions(options);
  return mountWith(element, { options: core }, persist, lazy, (glue, canvas) => glue.start(canvas, core));
}

/**
 * Like mount(), with the options of a query string (`"?lesson=axis-angle&angle=30deg"`),
 * parsed by the same rules as data-* attributes. Starts at once unless the
 * query says `lazy=true`, or `defaults.lazy` is true and the query says
 * nothing: embed.html passes that, so an iframe further down a course page
 * starts when it comes near the page's viewport (nearViewportNow()).
 */
export function mountFromQuery(element, query = location.search, defaults = {}) {
  const split = splitQuery(query, flag(defaults?.lazy, false));
  return mountWith(element, { query: split.query }, split.persist, split.lazy, (glue, canvas) => glue.startFromQuery(canvas, split.query));
}

/**
 * The options of an auto-mounted element: its data-* attributes, as text.
 * HTML spells a two-word key with a hyphen (`data-angle-unit`, which the
 * dataset calls `angleUnit`); the option is `angle_unit`, so capitals become
 * `_` + lower case (`data-angle_unit` works too).
 */
function datasetOptions(element) {
  const options = {};
  for (const [key, value] of Object.entries(element.dataset)) {
    if (key !== "mat4lab") options[key.replace(/[A-Z]/g, (c) => `_${c.toLowerCase()}`)] = value;
  }
  return options;
}

/**
 * Mounts every `[data-mat4lab]` element under `root` that has no widget yet,
 * each when it scrolls near the viewport (`data-lazy="false"`: at once). Every
 * element's size is reserved right away.
 */
export async function autoMount(root = document) {
  const elements = [...root.querySelectorAll("[data-mat4lab]")].filter((el) => !el.mat4lab && !lazyStarts.has(el));
  const results = await Promise.allSettled(
    elements.map((el) => mount(el, { lazy: true, ...datasetOptions(el) })),
  );
  return results.filter((r) => r.status === "fulfilled").map((r) => r.value);
}

/**
 * Resolves with the auto-mounted handles once every `[data-mat4lab]` element
 * of the page has started (or failed); widgets start as they scroll into view.
 */
export const ready = new Promise((resolve) => {
  const go = () => autoMount().then(resolve);
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", go, { once: true });
  else go();
});
