// The page's live widgets (across wasm instances), as the page-wide parts of
// the loader see them, and the WebGL context budget.
//
// WebGL2 contexts: a browser keeps only so many at once (Chromium 16 on a
// desktop, 8 on Android, `--max-active-webgl-contexts`) and loses the oldest
// when one more is made. Restarting a widget whose context was lost that way
// would take the context of another (which would restart, and so on). So the
// loader watches the contexts made on its canvases (watchContexts()): one the
// browser drops for a new one teaches it the page's limit, and its widget is
// paused: it keeps its state and answers the API, draws nothing, and starts
// again on a click, or when it is on screen and a context is free or held by a
// widget off screen. Past the limit, a widget that takes a context first pauses
// another itself: off-screen ones first, then the least recently used.

import { compiled } from "./build";
import { newCanvas } from "./dom";
import { withoutFocusGrab } from "./guards";

/** What the page-wide parts of the loader call on a widget (see Widget in widget.ts). */
export interface LiveWidget {
  /** Whether this widget holds a WebGL context (for the page's count). */
  readonly _holdsGl: boolean;
  /** Whether this widget is paused (see glLimit) and on screen. */
  readonly _pausedOnScreen: boolean;
  /** Which live WebGL2 widget to pause first (the lowest), or -1 for one that cannot be paused. */
  readonly _rank: number;
  /** Pauses the widget, giving its WebGL context back. */
  _pause(): void;
  /** Restarts a paused widget. */
  _resume(): void;
  /** Starts the widget again with its last state: `reason` is "gpu" or "panic". */
  _restart(reason: "gpu" | "panic"): Promise<void>;
  /** This widget's code panicked: show the message, call nothing in its instance. */
  _crashed(text: string): void;
  /** The page's visibility changed. */
  _visibilityChanged(): void;
  /** Something may have changed what it draws (input, the theme): a frame. */
  _wake(): void;
  /** The widget came on screen or left it. */
  _onScreen(onScreen: boolean): void;
}

/** Live widgets, across instances (visibility, theme and drag events wake them). */
export const live = new Set<LiveWidget>();

/** The page's WebGL context limit, learned from the browser's first eviction (none known before). */
export let glLimit = Infinity;
/** A rank (see _rank) above that of every widget off screen. */
export const ON_SCREEN_RANK = 2 ** 50;
/** The WebGL contexts made on the widgets' canvases, live or not yet seen lost. */
const contexts = new Map<HTMLCanvasElement, WebGL2RenderingContext>();
/** Canvases that have made their WebGL context. */
const made = new WeakSet<HTMLCanvasElement>();
/** Canvases whose context the browser dropped to make a new one (the page's limit). */
export const evicted = new WeakSet<HTMLCanvasElement>();

/** The widgets' live WebGL contexts (forgets the lost ones). */
function liveContexts(): number {
  for (const [c, x] of contexts) if (x.isContextLost()) contexts.delete(c);
  return contexts.size;
}

/** Gives the WebGL2 context of `canvas` back now (not at garbage collection), unless it is lost already. */
export function loseContext(canvas: HTMLCanvasElement): void {
  const gl = canvas.getContext("webgl2");
  if (gl && !gl.isContextLost()) gl.getExtension("WEBGL_lose_context")?.loseContext();
}

/** Pauses the first live WebGL2 widget by rank (only off screen with `offScreen`): whether there was one. */
function pauseOne(offScreen: boolean): boolean {
  let best: LiveWidget | undefined;
  for (const w of live) if (w._rank >= 0 && (!offScreen || w._rank < ON_SCREEN_RANK) && (!best || w._rank < best._rank)) best = w;
  best?._pause();
  return !!best;
}

/**
 * A new canvas for a widget in `element` (newCanvas()), its WebGL context
 * watched: at the page's limit another widget is paused before it is made; a
 * context the browser drops meanwhile (it does so as the new one is made) is
 * noted in `evicted`, and sets glLimit.
 */
export function widgetCanvas(element: Element): HTMLCanvasElement {
  const canvas = newCanvas(element);
  const get = canvas.getContext.bind(canvas) as (type: string, options?: unknown) => RenderingContext | null;
  canvas.getContext = ((type: string, options?: unknown) => {
    if (!type.startsWith("webgl") || made.has(canvas)) return get(type, options);
    made.add(canvas);
    while (liveContexts() >= glLimit && pauseOne(false));
    const gl = get(type, options) as WebGL2RenderingContext | null;
    let dropped = false;
    for (const [c, x] of contexts) {
      if (x.isContextLost()) {
        evicted.add(c);
        dropped = true;
      }
    }
    if (gl) contexts.set(canvas, gl);
    if (dropped) glLimit = liveContexts();
    return gl;
  }) as typeof canvas.getContext;
  return canvas;
}

/** Widgets being started (or restarted) on WebGL2 now: each is about to hold a context. */
let glStarting = 0;

/** WebGL contexts the page's widgets hold, or are about to. */
export function glContextsHeld(): number {
  let n = glStarting;
  for (const w of live) if (w._holdsGl) n++;
  return n;
}

/** Restarts paused widgets that are on screen while a context is free, or held by a widget off screen. */
export function resumePaused(): void {
  for (const w of live) {
    if (!w._pausedOnScreen) continue;
    if (glContextsHeld() >= glLimit && !pauseOne(true)) return;
    w._resume();
  }
}

/**
 * Runs `start`, the start of the widget in `element`: counted in glStarting
 * when the page uses a WebGL2 build, and unable to take the keyboard focus
 * (see withoutFocusGrab()) unless `mayFocus`.
 */
export async function countedStart<T>(start: () => Promise<T>, element: Element, mayFocus = false): Promise<T> {
  const gl = compiled?.build.startsWith("webgl2") ?? false;
  if (gl) glStarting++;
  try {
    return await (mayFocus ? start() : withoutFocusGrab(element, start));
  } finally {
    if (gl) glStarting--;
  }
}
