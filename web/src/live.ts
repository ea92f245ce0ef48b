// The page's live widgets (across wasm instances), as the page-wide parts of
// the loader see them, and the WebGL context budget.
//
// WebGL2 contexts: Chromium lets a page hold 16 at once and loses the oldest
// when a 17th is made. Restarting a widget whose context was lost that way
// would take the context of another (which would restart, and so on), so a
// widget that loses its context while the page holds more than the limit is
// paused instead: it keeps its state and answers the API, draws nothing, and
// starts again on a click, or when it is on screen and a context is free.

import { compiled } from "./build";
import { withoutFocusGrab } from "./guards";

/** What the page-wide parts of the loader call on a widget (see Widget in widget.ts). */
export interface LiveWidget {
  /** Whether this widget holds a WebGL context (for the page's count). */
  readonly _holdsGl: boolean;
  /** Whether this widget is paused (see GL_CONTEXT_LIMIT) and on screen. */
  readonly _pausedOnScreen: boolean;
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

export const GL_CONTEXT_LIMIT = 16;
/** Widgets being started (or restarted) on WebGL2 now: each is about to hold a context. */
let glStarting = 0;

/** WebGL contexts the page's widgets hold, or are about to. */
export function glContextsHeld(): number {
  let n = glStarting;
  for (const w of live) if (w._holdsGl) n++;
  return n;
}

/** Restarts paused widgets that are on screen while contexts are free. */
export function resumePaused(): void {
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
export async function countedStart<T>(start: () => Promise<T>, element: Element, mayFocus = false): Promise<T> {
  const gl = compiled?.build.startsWith("webgl2") ?? false;
  if (gl) glStarting++;
  try {
    return await (mayFocus ? start() : withoutFocusGrab(element, start));
  } finally {
    if (gl) glStarting--;
  }
}
