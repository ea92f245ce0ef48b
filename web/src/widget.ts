// The handle of one widget (Mat4LabWidget in api.ts). It outlives restarts of
// its graphics.
//
// Events: `on("change", cb)` fires after each change the student makes in the
// widget (typing, the slider, Play/Pause), with the new state. It does NOT fire
// for `set()` (nor `check()`, `showSolution()`, `resetTask()`): the caller
// already knows, and two widgets kept in sync through
// `on("change") -> other.set()` cannot loop. `on("check", cb)` fires after every
// check of the task, the widget's Check button and `check()` alike, with the
// result and the state. Listeners run in a microtask, so a listener may call
// `set()` on any widget.

import type { Mat4LabCheck, Mat4LabEvents, Mat4LabFrameStats, Mat4LabRotation, Mat4LabState, Mat4LabWidget } from "./api";
import { KEYBOARD_HINT, box, showCrash, showError, showMessages, showNotice } from "./dom";
import { LOADER_URL } from "./build";
import { FrameOwner } from "./frames";
import type { Mat4LabOptions } from "./generated";
import { InputGuards } from "./guards";
import { type Instance, type RustWidget, loadWasm } from "./instance";
import { visibility } from "./lazy";
import { ON_SCREEN_RANK, type LiveWidget, countedStart, evicted, glContextsHeld, glLimit, live, loseContext, resumePaused, widgetCanvas } from "./live";
import { type MirrorPalette, type MirrorText, announceText, createAnnouncer, createMirror, renderMirror, resultsText, showTextView } from "./mirror";
import { type CoreOptions, lessonTitle } from "./options";
import { PrintView } from "./print";
import { storageGet, storageSet } from "./storage";
import { Twin } from "./twin";

/** The options the author gave a widget: mount()'s (core) options, or a query string. */
export interface Author {
  options?: CoreOptions;
  query?: string;
}

/** How a widget was started (see mountWith() in start.ts). */
export interface WidgetStart {
  author: Author;
  /** Its key in localStorage, or null (`persist: false`). */
  storageKey: string | null;
  canvas: HTMLCanvasElement;
  instance: Instance;
  /** Called once: at the first frame, or when there will be none soon (off screen, destroyed). */
  onFirstFrame?: (() => void) | null;
}

/** The page's contrast preference; `theme: "auto"` follows it (the high-contrast theme). */
const contrastQueries: MediaQueryList[] =
  typeof matchMedia === "function" ? [matchMedia("(prefers-contrast: more)"), matchMedia("(forced-colors: active)")] : [];
const prefersContrast = (): boolean => contrastQueries.some((q) => q.matches);
/** Whether the console was told that widgets are paused past the WebGL context limit (once a page). */
let pauseWarned = false;

/**
 * The shown mirror's colours for `theme`: from the option, not from the last
 * frame's colours (a new theme is drawn a frame later); `auto` as the page prefers.
 */
function paletteOf(theme: unknown): MirrorPalette {
  if (theme === "light" || theme === "dark" || theme === "contrast") return theme;
  if (prefersContrast()) return "contrast";
  return window.matchMedia?.("(prefers-color-scheme: dark)").matches ? "dark" : "light";
}

/** The latest a started widget's twin is built when no frame came first (ms). */
const TWIN_AFTER_MS = 1000;

export class Widget implements Mat4LabWidget, LiveWidget {
  readonly element: Element;
  /** The Rust Widget (null while restarting, after a crash, after destroy()). */
  #w: RustWidget | null = null;
  /** The Instance it runs on. */
  #instance!: Instance;
  /** Its Rust id in that instance. */
  #id = 0;
  #listeners = new Set<(state: Mat4LabState) => void>();
  #checkListeners = new Set<(result: Mat4LabCheck, state: Mat4LabState) => void>();
  /** Set while an API call (check(), showSolution(), resetTask()) runs: its change fires no "change". */
  #apiCall = false;
  /** The status region that announces each check. */
  #announcer: HTMLElement;
  #frames = new FrameOwner();
  #author: Author;
  #storageKey: string | null;
  #messages: string[];
  #mirror: HTMLElement;
  /** The operable controls in the mirror. */
  #twin: Twin;
  /**
   * Whether the twin's controls are built: only after the first frame is
   * painted (or a moment after the start, for a widget that does not paint), so
   * that building them does not delay the first frame on a slow phone.
   */
  #twinBuilt = false;
  /** The pending announcement of the results after a change (see #changedByStudent). */
  #announceTimer: ReturnType<typeof setTimeout> | undefined;
  #print: PrintView;
  #canvas!: HTMLCanvasElement;
  /** eframe's hidden text input (focused while a field is edited), or null. */
  #agent: HTMLInputElement | null = null;
  #resize: ResizeObserver | undefined;
  #guards: InputGuards;
  #backend!: "webgpu" | "webgl2";
  /** The last state JSON (kept on every change, to restart with after a fault). */
  #stateJson: string | null = null;
  /** UI passes run, over all restarts. */
  #frameCount = 0;
  /** Native frame requests of the earlier runners (FrameOwner counts the current one's). */
  #requestsBefore = 0;
  #firstFrameMs: number | undefined;
  #dark = false;
  #restarts = 0;
  #restarting = false;
  /** Why the widget is down for good (its panic message), or null. */
  #down: string | null = null;
  #destroyed = false;
  /** performance.now() of the last input on the widget, or of its start (which to pause first, see live.ts). */
  #used = 0;
  #onInput = (): void => {
    this.#used = performance.now();
    this.#frames.release();
  };
  /** Paused after losing its WebGL context to the browser's limit (see glLimit). */
  #paused = false;
  #onContrastChange = (): void => {
    if (!this.#alive()) return;
    this.#w!.setPrefersContrast(prefersContrast());
    this.#refresh();
    // An idle widget holds its frames: let the one that shows the new theme go.
    this.#frames.release();
  };
  #onContextLost = (): void => {
    if (!this.#alive() || this.#restarting || this.#paused) return;
    // Dropped by the browser for a new context (or, counting this one, more than the limit): pause.
    if (evicted.has(this.#canvas) || glContextsHeld() > glLimit) this._pause();
    else this.#lost("its WebGL2 context was lost");
  };
  #onPausedClick = (): void => this._resume();
  /** Called once: at the first frame, or when there will be none soon (off screen, destroyed). */
  #onFirstFrame: (() => void) | null = null;
  #placeholderGone = false;

  constructor(element: Element, w: RustWidget, { author, storageKey, canvas, instance, onFirstFrame = null }: WidgetStart) {
    this.element = element;
    this.#onFirstFrame = onFirstFrame;
    this.#author = author;
    this.#storageKey = storageKey;
    this.#messages = w.messages();
    this.#twin = new Twin({
      apply: (options) => {
        try {
          this.#api().set(options);
        } catch (e) {
          return e instanceof Error ? e.message : String(e);
        }
        this.#afterChange();
        this.#changedByStudent(this.#stateJson);
        return null;
      },
      act: (action) => {
        // As the canvas's buttons: a check fires "check" (and is announced), the others "change".
        if (action === "check") return void this.check();
        this.#api()[action]();
        this.#afterChange();
      },
      say: (text) => void (this.#announcer.textContent = text),
    });
    this.#mirror = createMirror(element, this.#twin.root);
    this.#announcer = createAnnouncer(element);
    this.#print = new PrintView(this.#mirror, () => this.#canvas, () => this._wake());
    this.#guards = new InputGuards(
      element,
      { canvas: () => this.#canvas, mirror: () => this.#mirror, agent: () => this.#agent },
      this.#onInput,
    );
    this.#guards.attach();
    if (typeof ResizeObserver === "function") {
      this.#resize = new ResizeObserver(() => this.#frames.release());
      this.#resize.observe(element);
    }
    visibility?.observe(element);
    this.#attach(w, instance, canvas);
  }

  /** Connects the Rust Widget `w` (on `instance`, drawing into `canvas`) to this handle. */
  #attach(w: RustWidget, instance: Instance, canvas: HTMLCanvasElement): void {
    const onScreen = this.#frames.onScreen;
    this.#frames = new FrameOwner();
    this.#frames.onScreen = onScreen;
    this.#w = w;
    this.#instance = instance;
    this.#id = w.id();
    this.#canvas = canvas;
    this.#backend = w.backend();
    this.#used = performance.now();
    instance.widgets.set(this.#id, this);
    live.add(this);
    w.setChangeListener((stateJson) => {
      this.#stateJson = stateJson;
      this.#saved(stateJson);
      // The page's own call: like set(), no "change" (the caller refreshes).
      if (this.#apiCall) return;
      queueMicrotask(() => {
        if (!this.#alive()) return;
        this.#refresh();
        this.#changedByStudent(stateJson);
      });
    });
    // Every check, by the widget's Check button or check(): announce it, then the listeners.
    w.setCheckListener((resultJson, stateJson) => {
      queueMicrotask(() => {
        if (!this.#alive()) return;
        const result = JSON.parse(resultJson) as Mat4LabCheck;
        const state = JSON.parse(stateJson) as Mat4LabState;
        this.#refresh();
        this.#announcer.textContent = announceText(result);
        for (const cb of [...this.#checkListeners]) {
          try {
            cb(result, state);
          } catch (e) {
            console.error("Mat4 Lab: a check listener threw", e);
          }
        }
      });
    });
    w.setFrameListener((wantsMore) => {
      this.#frameCount++;
      this.#frames.framePainted(wantsMore);
      this.#print.painted(wantsMore);
      this.#firstFrameDone();
      if (!this.#placeholderGone) this.#removePlaceholder();
      if (!this.#twinBuilt) setTimeout(this.#buildTwin, 0);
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
    // `theme: "auto"` follows the page's contrast preference, as it follows its colour scheme.
    w.setPrefersContrast(prefersContrast());
    for (const q of contrastQueries) q.addEventListener("change", this.#onContrastChange);
    w.requestRepaint();
    // Lost while it started (before the listener above): handled the same way.
    if (this.#backend === "webgl2" && canvas.getContext("webgl2")?.isContextLost()) queueMicrotask(this.#onContextLost);
  }

  /** Tells whoever waits for this widget's first frame (the start turns) that it is drawn, or will not be soon. */
  #firstFrameDone(): void {
    const f = this.#onFirstFrame;
    this.#onFirstFrame = null;
    f?.();
  }

  /** Whether the Rust Widget may be called. */
  #alive(): boolean {
    return this.#w !== null && !this.#instance.dead;
  }

  /** The Rust Widget, or an Error saying why there is none. */
  #api(): RustWidget {
    if (this.#alive()) return this.#w!;
    if (this.#down) throw new Error(this.#down);
    if (this.#destroyed) throw new Error("Mat4 Lab: this widget was destroyed");
    throw new Error("Mat4 Lab: this widget is restarting its graphics; try again in a moment");
  }

  /**
   * Disconnects the Rust Widget: destroys it when its instance is alive; else
   * (after a panic) calls nothing in it and just drops the canvas.
   */
  #detach(): void {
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
    this.#frames.drop();
    this.#requestsBefore += this.#frames.requests;
    this.#frames.requests = 0;
    // Give the WebGL context back now rather than at garbage collection: a page
    // keeps only so many live WebGL contexts (see live.ts). (Rust destroy() destroys a WebGPU device.)
    if (this.#backend === "webgl2") loseContext(canvas);
    // A context is free now: a paused widget on screen may have it (not while this one restarts).
    if (heldGl && !this.#restarting) queueMicrotask(resumePaused);
  }

  /** A lost GPU device or context: restart with the state, on the same instance. */
  #lost(why: string): void {
    if (!this.#alive() || this.#restarting) return;
    console.warn(`Mat4 Lab: ${why}; restarting the widget with its state`);
    void this._restart("gpu");
  }

  /**
   * Starts the widget again in the same element with its last state, on the
   * current instance (a fresh one after a panic): `reason` is "gpu", "panic",
   * or "resume" (a paused widget: no notice).
   */
  async _restart(reason: "gpu" | "panic" | "resume"): Promise<void> {
    if (this.#restarting || this.#destroyed || this.#down) return;
    this.#restarting = true;
    this.#paused = false;
    this.element.querySelector(":scope > .mat4lab-paused")?.remove();
    if (this.#alive()) {
      try {
        this.#stateJson = this.#w!.state();
      } catch {
        // Keep the cached state.
      }
    }
    const hadFocus = this.element.contains(document.activeElement);
    this.#detach();
    try {
      // Counted as holding a context from here (see glContextsHeld()); a
      // widget that had the focus before the restart may take it again.
      const [w, inst, canvas] = await countedStart(
        async () => {
          for (;;) {
            const canvas = widgetCanvas(this.element);
            const inst = await loadWasm();
            inst.starting.add(this.element);
            let w: RustWidget;
            try {
              const options: unknown = this.#stateJson === null ? (this.#author.options ?? {}) : JSON.parse(this.#stateJson);
              w = await inst.glue.start(canvas, options);
            } finally {
              inst.starting.delete(this.element);
            }
            if (!inst.dead) return [w, inst, canvas] as const;
            // The instance panicked meanwhile (in another widget): once more, on a fresh one.
            canvas.remove();
          }
        },
        this.element,
        hadFocus,
      );
      if (this.#destroyed) {
        w.destroy();
        w.free();
        return;
      }
      this.#restarts++;
      this.#attach(w, inst, canvas);
      this.#refresh();
      if (reason === "resume") return;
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
  get _holdsGl(): boolean {
    return this.#backend === "webgl2" && this.#w !== null && !this.#paused;
  }

  /** Whether this widget is paused (see glLimit) and on screen. */
  get _pausedOnScreen(): boolean {
    return this.#paused && this.#frames.onScreen;
  }

  /** Which live WebGL2 widget to pause first (the lowest: off screen, then the least recently used), or -1. */
  get _rank(): number {
    return this._holdsGl && this.#alive() && !this.#restarting ? (this.#frames.onScreen ? ON_SCREEN_RANK : 0) + this.#used : -1;
  }

  /**
   * Past the page's WebGL context limit (its context lost to it, or given back
   * for another widget's): keep the widget (state, API), stop drawing.
   */
  _pause(): void {
    if (!this.#alive() || this.#paused) return;
    this.#paused = true;
    loseContext(this.#canvas);
    // Not now: this may run inside another widget's start (its new context, see live.ts).
    queueMicrotask(() => this.#paused && this.#alive() && this.#w!.setVisible(false));
    if (!pauseWarned) {
      pauseWarned = true;
      console.warn(
        `Mat4 Lab: this page has more widgets than the ${glLimit} WebGL contexts this browser keeps at once; ` +
          "the ones past it are paused, with their state, until clicked or scrolled to",
      );
    }
    const shown = box("mat4lab-paused", "status", {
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
    shown.textContent = "Paused: this page has more 3D widgets than the browser draws at once. Click to resume.";
    shown.addEventListener("click", this.#onPausedClick);
    this.element.append(shown);
  }

  /** Restarts a paused widget (its context was lost: it needs a new canvas). */
  _resume(): void {
    if (!this.#paused) return;
    this.#paused = false;
    this.element.querySelector(":scope > .mat4lab-paused")?.remove();
    void this._restart("resume");
  }

  /** This widget's code panicked: show the message, call nothing in its instance. */
  _crashed(text: string): void {
    this.#down = text;
    this.#paused = false;
    this.element.querySelector(":scope > .mat4lab-paused")?.remove();
    this.#detach();
    showCrash(this.element, text);
  }

  #removePlaceholder(): void {
    this.#placeholderGone = true;
    this.element.querySelector(":scope > .mat4lab-loading")?.remove();
  }

  /** Restores the saved state, if any (a bad one is dropped). */
  _restore(): void {
    if (!this.#storageKey) return;
    const saved = storageGet(this.#storageKey);
    if (saved === null) return;
    let state: unknown;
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

  #replaceWithAuthor(): void {
    const a = this.#author;
    const w = this.#api();
    this.#messages = a.query !== undefined ? w.replaceFromQuery(a.query) : w.replace(a.options);
    showMessages(this.element, this.#messages);
  }

  #saved(stateJson: string | null): void {
    if (this.#storageKey) storageSet(this.#storageKey, stateJson);
  }

  /** Updates the cached state, the mirror and the canvas's label after any change. */
  #refresh(): void {
    if (!this.#alive()) return;
    const w = this.#w!;
    this.#stateJson = w.state();
    const state = JSON.parse(this.#stateJson) as Mat4LabState;
    const title = lessonTitle(state.lesson);
    this.#canvas.setAttribute("aria-label", `Mat4 Lab, ${title} lesson: interactive 4×4 matrix widget. ${KEYBOARD_HINT}`);
    const text = JSON.parse(w.mirror()) as MirrorText;
    renderMirror(this.#mirror, {
      lesson: state.lesson,
      rows: w.matrix(),
      checks: JSON.parse(w.checks()) as [string, number][],
      text,
      shareLink: () => this.shareLink(),
    });
    if (this.#twinBuilt) this.#twin.update(state, text);
    showTextView(this.#mirror, !!state.text_view, Number(state.text_scale ?? 1), paletteOf(state.theme));
  }

  /**
   * A change the student made (in the canvas or the twin): the "change"
   * listeners, and the results said once the changes stop for a moment.
   */
  #changedByStudent(stateJson: string | null): void {
    clearTimeout(this.#announceTimer);
    this.#announceTimer = setTimeout(() => {
      if (!this.#alive()) return;
      const w = this.#w!;
      const hidden = (JSON.parse(w.mirror()) as MirrorText).results_hidden;
      const text = hidden ? "" : resultsText(w.matrix(), JSON.parse(w.checks()) as [string, number][]);
      if (text) this.#announcer.textContent = text;
    }, 700);
    const state = JSON.parse(stateJson ?? "null") as Mat4LabState;
    queueMicrotask(() => {
      for (const cb of [...this.#listeners]) {
        try {
          cb(state);
        } catch (e) {
          console.error("Mat4 Lab: a change listener threw", e);
        }
      }
    });
  }

  /** After set(), reset(): save, mirror, and a frame. */
  #afterChange(): void {
    this.#refresh();
    this.#saved(this.#stateJson);
    this.#frames.release();
  }

  _onScreen(onScreen: boolean): void {
    const changed = onScreen !== this.#frames.onScreen;
    this.#frames.onScreen = onScreen;
    // Off screen, its frames are held: the other widgets need not wait.
    if (!onScreen) this.#firstFrameDone();
    // A paused widget on screen may take the context of one that left it (after
    // the observer's other reports).
    if (changed) queueMicrotask(resumePaused);
    if (this.#paused) return;
    // A widget starts as on screen, so the observer's first report of one that
    // is changes nothing: waking it would cost two more UI passes and paints
    // (egui runs one more after each request) while the page's other widgets start.
    if (changed) this._visibilityChanged();
  }

  _visibilityChanged(): void {
    if (!this.#alive() || this.#paused) return;
    const visible = this.#frames.onScreen && !document.hidden;
    this.#w!.setVisible(visible);
    if (visible) this._wake();
  }

  _wake(): void {
    if (!this.#alive() || this.#paused) return;
    this.#w!.requestRepaint();
    this.#frames.release();
  }

  _started(): void {
    this.#refresh();
    // A widget off-screen or paused paints no first frame for a while: its twin comes anyway.
    setTimeout(this.#buildTwin, this.#frames.onScreen ? TWIN_AFTER_MS : 0);
  }

  /** Builds the twin's controls (once; later refreshes update them). The rest of the mirror is already there. */
  #buildTwin = (): void => {
    if (this.#twinBuilt || !this.#alive()) return;
    this.#twinBuilt = true;
    const w = this.#w!;
    this.#twin.update(JSON.parse(w.state()) as Mat4LabState, JSON.parse(w.mirror()) as MirrorText);
  };

  matrix(): number[][] | null {
    return this.#api().matrix();
  }

  rotation(): Mat4LabRotation | null {
    const text = this.#api().rotation();
    return text == null ? null : (JSON.parse(text) as Mat4LabRotation);
  }

  set(options: Mat4LabOptions): void {
    this.#api().set(options);
    this.#afterChange();
  }

  /**
   * Test only (issue #8): makes the wasm panic in this widget's next frame, as a
   * bug would, to test the panic message. Not part of the API (not in mat4lab.d.ts).
   */
  __testPanic(): void {
    this.#api().__testPanic();
    this.#frames.release();
  }

  state(): Mat4LabState {
    return JSON.parse(this.#api().state()) as Mat4LabState;
  }

  /** Runs `call` of the Rust widget as the page's own call (no "change" for it), then saves and refreshes. */
  #apiAction<T>(call: (w: RustWidget) => T): T {
    const w = this.#api();
    this.#apiCall = true;
    let out: T;
    try {
      out = call(w);
    } finally {
      this.#apiCall = false;
    }
    this.#afterChange();
    return out;
  }

  check(): Mat4LabCheck {
    return JSON.parse(this.#apiAction((w) => w.check())) as Mat4LabCheck;
  }

  showSolution(): void {
    this.#apiAction((w) => w.showSolution());
  }

  resetTask(): void {
    this.#apiAction((w) => w.resetTask());
  }

  reset(): void {
    this.#replaceWithAuthor();
    if (this.#storageKey) storageSet(this.#storageKey, null);
    this.#refresh();
    this.#frames.release();
  }

  shareLink(): string {
    return new URL(`embed.html${this.#api().shareQuery()}`, LOADER_URL).href;
  }

  async copyLink(): Promise<string> {
    const link = this.shareLink();
    await navigator.clipboard.writeText(link);
    return link;
  }

  on<E extends keyof Mat4LabEvents>(event: E, callback: Mat4LabEvents[E]): () => void {
    if (event !== "change" && event !== "check") {
      throw new TypeError(`Mat4 Lab: unknown event "${event as string}"; the events are "change" and "check"`);
    }
    if (typeof callback !== "function") throw new TypeError("Mat4 Lab: on() needs a callback function");
    if (event === "check") {
      const cb = callback as Mat4LabEvents["check"];
      this.#checkListeners.add(cb);
      return () => this.#checkListeners.delete(cb);
    }
    const cb = callback as Mat4LabEvents["change"];
    this.#listeners.add(cb);
    return () => this.#listeners.delete(cb);
  }

  get backend(): "webgpu" | "webgl2" {
    return this.#backend;
  }

  get messages(): string[] {
    return [...this.#messages];
  }

  /** performance.now() of the first rendered frame (of the latest start), or undefined before it. */
  get firstFrameMs(): number | undefined {
    if (this.#alive()) this.#firstFrameMs = this.#w!.firstFrameMs();
    return this.#firstFrameMs;
  }

  get colorScheme(): "light" | "dark" {
    if (this.#alive()) this.#dark = this.#w!.darkMode();
    return this.#dark ? "dark" : "light";
  }

  get stats(): Mat4LabFrameStats {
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
  destroy(): void {
    if (this.#destroyed) return;
    this.#destroyed = true;
    clearTimeout(this.#announceTimer);
    this.#firstFrameDone();
    this.#listeners.clear();
    this.#checkListeners.clear();
    for (const q of contrastQueries) q.removeEventListener("change", this.#onContrastChange);
    this.#guards.detach();
    this.#print.drop();
    this.#resize?.disconnect();
    visibility?.unobserve(this.element);
    this.#detach();
    if (this.element.mat4lab === this) delete this.element.mat4lab;
    this.#paused = false;
    for (const sel of [".mat4lab-messages", ".mat4lab-mirror", ".mat4lab-announce", ".mat4lab-loading", ".mat4lab-notice", ".mat4lab-paused"]) {
      this.element.querySelector(`:scope > ${sel}`)?.remove();
    }
  }
}
