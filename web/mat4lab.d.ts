// Types of the Mat4 Lab loader (mat4lab.js). See DESIGN.md section 4 for the
// option keys; every key also accepts the text form used in data-* attributes.

/** A 3-vector: `[x, y, z]`, or text `"x y z"` / `"x,y,z"`. */
export type Vec3Option = [number, number, number] | string;
/** A 4x4 matrix by rows: `m[i][j]` is M_ij; or text, rows split by `;`. */
export type Mat4Option = number[][] | string;
/** An angle: a number in radians, or text such as `"30deg"`, `"30°"`, `"pi/6"`, `"0.5236"`. */
export type AngleOption = number | string;
/** A lesson id. */
export type Lesson = "multiply" | "homogeneous" | "inverse" | "basis" | "axis-angle" | "explore";
/** A panel of the widget. */
export type PanelId = "matrix" | "view" | "text" | "checks";

/** One step of the explore lesson, in time order. */
export type Step =
  | { kind: "axis-angle"; axis: Vec3Option; angle: AngleOption }
  | { kind: "translate"; translation: Vec3Option }
  | { kind: "basis"; u: Vec3Option; v: Vec3Option; a: Vec3Option; b: Vec3Option }
  | { kind: "matrix"; m: Mat4Option }
  | { kind: "inverse"; of: Step };

/** The options of a widget: what mount() and set() take, what state() returns. */
export interface Mat4LabOptions {
  lesson?: Lesson;
  axis?: Vec3Option;
  angle?: AngleOption;
  translation?: Vec3Option;
  m?: Mat4Option;
  n?: Mat4Option;
  vector?: [number, number, number, number] | string;
  u?: Vec3Option;
  v?: Vec3Option;
  a?: Vec3Option;
  b?: Vec3Option;
  steps?: Step[] | string;
  theme?: "auto" | "light" | "dark";
  /** The unit angles are shown in; typed angles are read in either. Default "deg". */
  angle_unit?: "deg" | "rad";
  animate?: boolean | "true" | "false";
  editable?: boolean | "true" | "false";
  panels?: PanelId[] | string;
  /**
   * Loader only (not in state()): keep this widget's state in `localStorage`
   * (keyed by page path and element id or index) so it survives a reload.
   * Default true; `data-persist="false"`, `?persist=false` turn it off.
   */
  persist?: boolean | "true" | "false";
  /**
   * Loader only: start when the element scrolls near the viewport. Default true
   * for auto-mounted elements (`data-lazy="false"` starts at once) and for
   * embed.html (`?lazy=false`), false for mount() and mountFromQuery(). In an
   * iframe, "near the viewport" means near the top page's viewport too.
   */
  lazy?: boolean | "true" | "false";
}

/** The state of a widget: JSON options that reproduce its view exactly (numbers bit for bit). */
export type Mat4LabState = Omit<Mat4LabOptions, "persist" | "lazy"> & { lesson: Lesson };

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
   * than the 16 WebGL contexts a browser keeps at once (it lost its context to
   * a newer one). It keeps its state and answers the API; a click on it, or a
   * free context while it is on screen, starts it again.
   */
  paused: boolean;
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
   * Sets options strictly. Throws an `Error` whose message names the key and what
   * was expected (e.g. `option 'angle': …`); on error nothing changes. Does not
   * fire "change".
   */
  set(options: Mat4LabOptions): void;
  /** JSON options that reproduce this view exactly; `mount(el, w.state())` makes a twin. */
  state(): Mat4LabState;
  /**
   * Calls `callback` with the new state after each change the student makes in
   * the widget (not after `set()`). Returns the function that unsubscribes.
   */
  on(event: "change", callback: (state: Mat4LabState) => void): () => void;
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

/**
 * Starts a widget in `element` (or the element a selector finds). Never rejects
 * for a bad option: that option keeps its default, and the widget shows and logs
 * a message naming it. Rejects only when the widget cannot run at all (no WebGPU
 * and no WebGL2, or a crash), after showing a readable message in the element.
 */
export function mount(element: Element | string, options?: Mat4LabOptions): Promise<Mat4LabWidget>;

/**
 * Like `mount()`, with options from a query string (`"?lesson=axis-angle&angle=30deg"`),
 * parsed as text; or a share link's `"?state=…"` (see `shareLink()`), read exactly.
 * Starts at once unless the query says `lazy=true`, or `defaults.lazy` is
 * true and the query says nothing (embed.html passes `{ lazy: true }`).
 */
export function mountFromQuery(element: Element | string, query?: string, defaults?: { lazy?: boolean }): Promise<Mat4LabWidget>;

/**
 * Mounts every `[data-mat4lab]` element under `root` that has no widget yet, each
 * when it scrolls near the viewport (`data-lazy="false"`: at once); every element's
 * size is reserved, with a download progress bar, until its widget starts.
 */
export function autoMount(root?: ParentNode): Promise<Mat4LabWidget[]>;

/**
 * Resolves with the auto-mounted widgets once every `[data-mat4lab]` element of the
 * page has started or failed (widgets start as they scroll into view).
 */
export const ready: Promise<Mat4LabWidget[]>;

declare global {
  interface Element {
    /** The widget of an auto-mounted (or mounted) element. */
    mat4lab?: Mat4LabWidget;
  }
}
