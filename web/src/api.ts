// The public types of the loader, beside the option types generated from the
// core (generated.ts). The shipped mat4lab.d.ts is made from these.

import type { EulerOrder, LOADER_KEYS, Lesson, Mat4LabOptions, MistakeId } from "./generated";

/** The state of a widget: JSON options that reproduce its view exactly (numbers bit for bit). */
export type Mat4LabState = Omit<Mat4LabOptions, keyof typeof LOADER_KEYS> & { lesson: Lesson };

/** Frame statistics of a widget (see `Mat4LabWidget.stats`). */
export interface Mat4LabFrameStats {
  /** UI passes run so far (over all restarts). */
  frames: number;
  /** Native `requestAnimationFrame` calls made for this widget so far (over all restarts). */
  frameRequests: number;
  /** Whether the widget is on screen (frames are held while it is not). */
  onScreen: boolean;
  /** Whether its next frame is being held (off screen, or idle). */
  held: boolean;
  /**
   * Times the widget's graphics were started again, with its state, in the same
   * element: after a lost WebGPU device or WebGL context, or after a panic in
   * another widget of the page (which moves it to a fresh wasm instance). The
   * widgets of a page share one WebGPU device, so a lost device restarts them
   * all; a WebGL context is each widget's own.
   */
  restarts: number;
  /** Whether a restart is under way (the methods throw until it is done). */
  restarting: boolean;
  /**
   * WebGL2 only: whether the widget is paused because the page has more widgets
   * than the WebGL contexts the browser keeps at once (16 on a desktop, 8 on
   * Android; the loader learns the limit from the first context the browser
   * drops). It keeps its state and answers the API; a click on it starts it
   * again (pausing the least recently used widget), and so does coming on
   * screen while a context is free or held by a widget off screen.
   */
  paused: boolean;
}

/** A rotation in every form, as `rotation()` returns it. Angles in radians. */
export interface Mat4LabRotation {
  /** The unit axis (`[0, 0, 1]` for no rotation). */
  axis: [number, number, number];
  /** The angle about it, in [0, π]. */
  angle: number;
  /** The unit quaternion, **w first**: `[w, x, y, z]`, with w ≥ 0 (glam and three.js store x, y, z, w). */
  quaternion: [number, number, number, number];
  /** The Euler angles `[a, b, c]` in the widget's `euler_order` (SciPy's names: upper case intrinsic, lower case extrinsic). */
  euler: { order: EulerOrder; angles: [number, number, number] };
  /** Whether that decomposition is within 0.5° of its singularity (Tait–Bryan middle angle ±90°, proper Euler 0° or 180°). */
  gimbal_lock: boolean;
}

/**
 * The result of a check of the widget's task (`check()`, and the widget's own
 * Check button), as `on("check")` and embed.html's `check` message carry it.
 */
export interface Mat4LabCheck {
  /** Whether every checked entry is right (within the task's tolerance). */
  correct: boolean;
  /** 1 when correct, else the fraction of the checked entries that are right. */
  score: number;
  /** The checks of this task so far, this one included (a reset or a new task starts again at 1). */
  attempts: number;
  /** The checked entries off by more than the tolerance (or unfilled), as `[row, column]` from 0. */
  wrong: [number, number][];
  /** The classic mistake the answer equals, or `null`. */
  mistake: MistakeId | null;
  /** The name of the mistake found, also for mistakes outside the five ids (such as `"axis-not-normalized"`), or `null`. */
  cause: string | null;
  /** A sentence for the student. */
  message: string;
  /** The hints shown now (one more after each wrong check). */
  hints: string[];
  /** Whether "Show solution" is offered now (`showSolution()` works). */
  can_reveal: boolean;
}

/** The events of `on()`. */
export interface Mat4LabEvents {
  /** After each change the student makes in the widget (not after `set()`), with the new state. */
  change: (state: Mat4LabState) => void;
  /** After every check of the task (the Check button and `check()`), with its result and the state after it. */
  check: (result: Mat4LabCheck, state: Mat4LabState) => void;
}

/** A running widget. */
export interface Mat4LabWidget {
  /** The element the widget lives in. */
  readonly element: Element;
  /**
   * The lesson's result matrix as 4 rows (`matrix()[i][j]` is M_ij), at the set
   * values (not the animated ones); `null` for a lesson without a result yet.
   */
  matrix(): number[][] | null;
  /**
   * The rotation block (upper-left 3 × 3) of that matrix in every form, angles
   * in radians; `null` when the block is not a rotation (it scales, shears,
   * mirrors or flattens: the widget's "Rotation as …" section says which).
   */
  rotation(): Mat4LabRotation | null;
  /**
   * Sets options strictly. Throws an `Error` whose message names the key and what
   * was expected (e.g. `option 'angle': …`); on error nothing changes. Does not
   * fire "change".
   */
  set(options: Mat4LabOptions): void;
  /** JSON options that reproduce this view exactly; `mount(el, w.state())` makes a twin. */
  state(): Mat4LabState;
  /**
   * `"change"`: calls `callback` with the new state after each change the
   * student makes in the widget (not after `set()`, `check()`,
   * `showSolution()` or `resetTask()`). `"check"`: calls it with the result
   * and the state after every check of the task, by the widget's Check button
   * and by `check()` alike. Returns the function that unsubscribes. Another
   * event name throws a `TypeError` naming the known ones.
   */
  on<E extends keyof Mat4LabEvents>(event: E, callback: Mat4LabEvents[E]): () => void;
  /**
   * Checks the task's answer as the widget's Check button does (an entries
   * task: `answer`; a pose task: `matrix()` against the target), counts the
   * attempt, shows the feedback in the widget and fires `"check"`. Throws an
   * `Error` naming `task` when the widget has no task.
   */
  check(): Mat4LabCheck;
  /**
   * Shows the solution ("Show solution"): fills in an entries task's blanks,
   * or sets a pose task's inputs to the target. Only where the task has
   * `reveal: true` and after three wrong checks; else throws an `Error` naming
   * `task` and changes nothing.
   */
  showSolution(): void;
  /** Starts the task again: no attempts, an empty answer, no feedback. */
  resetTask(): void;
  /** The graphics backend in use. */
  readonly backend: "webgpu" | "webgl2";
  /** Messages about options rejected at start (each names the option; the default was used). */
  readonly messages: string[];
  /** `performance.now()` of the first rendered frame, `undefined` before it. */
  readonly firstFrameMs: number | undefined;
  /**
   * Back to the author's options (those of mount(), data-* or the query string),
   * forgetting the saved state. Does not fire "change".
   */
  reset(): void;
  /**
   * A URL of `embed.html` (beside mat4lab.js) that reproduces this view exactly:
   * `embed.html?state=<base64url of the state JSON>`; numbers round-trip bit for bit.
   */
  shareLink(): string;
  /** Copies `shareLink()` to the clipboard; resolves with the link. */
  copyLink(): Promise<string>;
  /** The colours drawn with now: `theme: "auto"` follows `prefers-color-scheme`. */
  readonly colorScheme: "light" | "dark";
  /** Frame statistics (no frames are requested while off screen or idle). */
  readonly stats: Mat4LabFrameStats;
  /**
   * Stops the widget and frees its canvas and GPU resources; a later mount() on the element works.
   * After it (and after a panic in this widget) the methods throw an Error saying so.
   */
  destroy(): void;
}

declare global {
  interface Element {
    /** The widget of an auto-mounted (or mounted) element. */
    mat4lab?: Mat4LabWidget;
  }
  interface Window {
    /**
     * The page's graphics backend, set before the loader runs; `?mat4lab_backend=`
     * in the page's URL and `data-backend` on the loader's script tag come first.
     */
    MAT4LAB_BACKEND?: "auto" | "webgpu" | "webgl2";
  }
}
