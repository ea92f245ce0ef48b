// Generated from the lesson registry and the option table of mat4lab-core
// (crates/mat4lab-core/src/lessons.rs, crates/mat4lab-core/src/options/table.rs).
// Do not edit: `UPDATE_GENERATED=1 cargo test -p mat4lab-core --test generated`
// writes it again, and that test fails while this file is stale.

/** Every lesson, in the tutorial's order: its id (the `lesson` option) and its title. */
export const LESSONS = [
  { id: "multiply", title: "Multiplication" },
  { id: "homogeneous", title: "Homogeneous coordinates" },
  { id: "inverse", title: "Inverses" },
  { id: "basis", title: "Orthonormal basis" },
  { id: "axis-angle", title: "Angle and axis" },
  { id: "euler", title: "Euler angles" },
  { id: "explore", title: "Explore" },
] as const;

/** A lesson id. */
export type Lesson = (typeof LESSONS)[number]["id"];

/** The option keys the core reads, and `state()` reports, in the table's order. */
export const CORE_KEYS = [
  "lesson",
  "axis",
  "angle",
  "translation",
  "m",
  "n",
  "vector",
  "u",
  "v",
  "a",
  "b",
  "steps",
  "euler_order",
  "euler",
  "quaternion",
  "theme",
  "angle_unit",
  "text_scale",
  "animate",
  "text_view",
  "editable",
  "panels",
  "task",
  "answer",
  "seed",
  "progress",
  "report_to",
  "tour",
  "tour_step",
  "caption",
] as const;

/** The option keys the loader handles itself (never in `state()`), with their defaults. */
export const LOADER_KEYS = {
  persist: true,
  lazy: false,
} as const;

/** The key only a query string takes: A share link's base64url state JSON, read exactly and alone. */
export const QUERY_ONLY_KEY = "state";

/** A control of the accessible twin (twin.ts): its key, label, control, lessons (null: all) and a choice's names. */
export type Control = readonly [key: string, label: string, control: string, lessons: readonly string[] | null, choices?: readonly string[]];
/** The accessible twin's controls, in the option table's order. */
export const CONTROLS: readonly Control[] = [
  ["lesson", "Lesson", "lesson", null],
  ["axis", "Rotation axis u", "vector3", ["axis-angle", "homogeneous", "inverse"]],
  ["angle", "Angle α", "angle", ["axis-angle", "homogeneous", "inverse"]],
  ["translation", "Translation t", "vector3", ["homogeneous", "inverse"]],
  ["m", "Matrix M", "matrix4", ["multiply"]],
  ["n", "Matrix N", "matrix4", ["multiply"]],
  ["vector", "Vector v", "vector4", ["multiply"]],
  ["u", "Vector u", "vector3", ["basis"]],
  ["v", "Vector v", "vector3", ["basis"]],
  ["a", "Vector a", "vector3", ["basis"]],
  ["b", "Vector b", "vector3", ["basis"]],
  ["steps", "Steps", "steps", ["explore"]],
  ["euler_order", "Euler order", "choice", null, ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ", "xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"]],
  ["euler", "Euler angles", "angles3", ["euler"]],
  ["theme", "Theme", "choice", null, ["auto", "light", "dark", "contrast"]],
  ["angle_unit", "Show angles in", "choice", null, ["deg", "rad"]],
  ["text_scale", "Text size", "text-scale", null, ["1", "1.25", "1.5", "2"]],
  ["animate", "Animate", "boolean", null],
  ["text_view", "Text view", "boolean", null],
];

/** An example to start a lesson from (the canvas's "Start from:"): its lesson, label, hint and the options it sets. */
export type Preset = readonly [lesson: string, label: string, hint: string, set: Readonly<Record<string, string>>];
/** Every lesson's examples to start from (mat4lab-core's presets.rs). */
export const PRESETS: readonly Preset[] = [
  ["multiply", "Turn, then shift", "M shifts along x, N turns 90° about z", { m: "1 0 0 1.5; 0 1 0 0; 0 0 1 0; 0 0 0 1", n: "0 -1 0 0; 1 0 0 0; 0 0 1 0; 0 0 0 1" }],
  ["multiply", "Stretch, then turn", "M turns 90° about z, N stretches x by 2", { m: "0 -1 0 0; 1 0 0 0; 0 0 1 0; 0 0 0 1", n: "2 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1" }],
  ["multiply", "Identity", "M = N = I", { m: "1 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1", n: "1 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1" }],
  ["basis", "x, y → y, z", "", { u: "1 0 0", v: "0 1 0", a: "0 1 0", b: "0 0 1" }],
  ["basis", "x, y → a 45° turn about z", "", { u: "1 0 0", v: "0 1 0", a: "0.7071067811865476 0.7071067811865476 0", b: "-0.7071067811865476 0.7071067811865476 0" }],
  ["basis", "x, y → z, x", "", { u: "1 0 0", v: "0 1 0", a: "0 0 1", b: "1 0 0" }],
];

/** A 3-vector: `[x, y, z]`, or text `"x y z"` / `"x,y,z"`. */
export type Vec3Option = [number, number, number] | string;
/** A 4-vector: `[x, y, z, w]`, or text `"x y z w"`. */
export type Vec4Option = [number, number, number, number] | string;
/** A 4 × 4 matrix by rows: `m[i][j]` is M_ij; or text, rows split by `;`. */
export type Mat4Option = number[][] | string;
/** An angle: a number in radians, or text such as `"30deg"`, `"30°"`, `"pi/6"`, `"0.5236"`. */
export type AngleOption = number | string;
/** Three angles: `[a, b, c]` (each an AngleOption), or text `"30deg 45deg 60deg"` / `"a, b, c"`. */
export type Angles3Option = [AngleOption, AngleOption, AngleOption] | string;
/** A quaternion, **w first**: `[w, x, y, z]` or text `"w x y z"` (glam and three.js store x, y, z, w). */
export type QuaternionOption = [number, number, number, number] | string;
/** A boolean, or its text. */
export type BoolOption = boolean | "true" | "false";

/** A task's random value for one key: a range (numbers, angles or lists of them) or a list of choices. */
export type RandomOption = { from: AngleOption | AngleOption[]; to: AngleOption | AngleOption[]; step: AngleOption } | unknown[];
/** A task for the student (the `task` option); see the README's "Exercises and tours". */
export interface TaskOption {
  prompt: string;
  mode: "pose" | "entries";
  /** Pose mode: the target pose, as steps in time order. */
  target?: Step[];
  /** Entries mode: the lesson's part asked for (default: the lesson's result). */
  of?: string;
  /** Entries mode: the entries the student fills, `[row, column]` from 0 (default: all). */
  blanks?: [number, number][];
  /** How far an entry may be off, per entry (default 1e-3). */
  tolerance?: number;
  /** One more is shown after each wrong check. */
  hints?: string[];
  /** Offer "Show solution" after three wrong checks. */
  reveal?: boolean;
  /** Values for the lesson's keys, drawn with the option `seed`. */
  random?: Record<string, RandomOption>;
}
/** An entries task's answer: 4 rows of 4 entries, `null` where a blank is unfilled. */
export type AnswerOption = (number | string | null)[][];
/** One step of a tour: its caption, and options applied on top of the author's. */
export interface TourStepOption {
  caption: string;
  set?: Record<string, unknown>;
}
/** A student's progress on a task. */
export interface ProgressOption {
  attempts: number;
  wrong: number;
  solved: boolean;
  revealed: boolean;
}
/** The mistakes a check names. */
export type MistakeId = "transposed" | "order" | "opposite-angle" | "translation-not-rotated" | "degrees-as-radians";

/** One step of the explore lesson, in time order. */
export type Step =
  | { kind: "axis-angle"; axis: Vec3Option; angle: AngleOption }
  | { kind: "translate"; translation: Vec3Option }
  | { kind: "basis"; u: Vec3Option; v: Vec3Option; a: Vec3Option; b: Vec3Option }
  | { kind: "matrix"; m: Mat4Option }
  | { kind: "inverse"; of: Step };
/** A panel of the widget. */
export type PanelId = "matrix" | "view" | "text" | "checks";
/** An Euler convention, as SciPy writes it: upper case intrinsic, lower case extrinsic. */
export type EulerOrder = "XYZ" | "XZY" | "YXZ" | "YZX" | "ZXY" | "ZYX" | "XYX" | "XZX" | "YXY" | "YZY" | "ZXZ" | "ZYZ" | "xyz" | "xzy" | "yxz" | "yzx" | "zxy" | "zyx" | "xyx" | "xzx" | "yxy" | "yzy" | "zxz" | "zyz";

/** The options of a widget: what mount() and set() take (`state()` returns the core's). */
export interface Mat4LabOptions {
  /** Which lesson is shown. All lessons. Default: axis-angle. */
  lesson?: Lesson;
  /** The rotation axis, any non-zero length (normalized, with a note). Lessons: axis-angle, homogeneous, inverse. Default: 0 0 1. */
  axis?: Vec3Option;
  /** The rotation angle. Lessons: axis-angle, homogeneous, inverse. Default: 30°. */
  angle?: AngleOption;
  /** The translation t. Lessons: homogeneous, inverse. Default: 1 0.5 0. */
  translation?: Vec3Option;
  /** The matrix M (applied second in MN). Lessons: multiply. Default: identity. */
  m?: Mat4Option;
  /** The matrix N (applied first in MN). Lessons: multiply. Default: identity. */
  n?: Mat4Option;
  /** The vector v of M v. Lessons: multiply. Default: 1 0 0 1. */
  vector?: Vec4Option;
  /** The unit vector u of the first frame (at right angles to v). Lessons: basis. Default: 1 0 0. */
  u?: Vec3Option;
  /** The unit vector v of the first frame (at right angles to u). Lessons: basis. Default: 0 1 0. */
  v?: Vec3Option;
  /** Where u goes: the unit vector a of the second frame (at right angles to b). Lessons: basis. Default: 0 1 0. */
  a?: Vec3Option;
  /** Where v goes: the unit vector b of the second frame (at right angles to a). Lessons: basis. Default: 0 0 1. */
  b?: Vec3Option;
  /** The explore lesson's steps in time order, as a list or its JSON text. Lessons: explore. Default: none. */
  steps?: Step[] | string;
  /** The Euler convention angles are read and shown in: upper case intrinsic (XYZ: M = Rx Ry Rz), lower case extrinsic (xyz: M = Rz Ry Rx). All lessons. Default: ZYX. */
  euler_order?: "XYZ" | "XZY" | "YXZ" | "YZX" | "ZXY" | "ZYX" | "XYX" | "XZX" | "YXY" | "YZY" | "ZXZ" | "ZYZ" | "xyz" | "xzy" | "yxz" | "yzx" | "zxy" | "zyx" | "xyx" | "xzx" | "yxy" | "yzy" | "zxz" | "zyz";
  /** The Euler lesson's three angles, in the order of euler_order. Lessons: euler. Default: 30° 20° 10°. */
  euler?: Angles3Option;
  /** Sets the lesson's rotation from a quaternion w x y z (w first; normalized, with a note); state() reports the lesson's own inputs. Lessons: axis-angle, euler. Default: none. */
  quaternion?: QuaternionOption;
  /** Light, dark, high contrast, or auto (follows the system, and its contrast preference on the web). All lessons. Default: auto. */
  theme?: "auto" | "light" | "dark" | "contrast";
  /** The unit angles are shown in (typed angles are read in either). All lessons. Default: deg. */
  angle_unit?: "deg" | "rad";
  /** The size of the widget's text, as a factor of the normal size (for a projector: 1.5 or 2). All lessons. Default: 1. */
  text_scale?: 1 | "1" | 1.25 | "1.25" | 1.5 | "1.5" | 2 | "2";
  /** Whether a lesson that animates (axis-angle) plays its sweep. All lessons. Default: true (false under prefers-reduced-motion unless set). */
  animate?: BoolOption;
  /** Show the inputs and results as text in place of the 3D widget (the web; for low vision, copy and paste). All lessons. Default: false. */
  text_view?: BoolOption;
  /** Whether the student may edit the values (false: read-only). All lessons. Default: true. */
  editable?: BoolOption;
  /** Which parts are shown. All lessons. Default: all four. */
  panels?: PanelId[] | string;
  /** A task for the student: {prompt, mode: pose | entries, target, of, blanks, tolerance, hints, reveal, random}; null clears it. All lessons. Default: none. */
  task?: TaskOption | string | null;
  /** The student's answer of an entries task: 4 rows of 4, null where a blank is unfilled (entries that are not blanks are ignored). All lessons. Default: none. */
  answer?: AnswerOption | string;
  /** The seed of a task's random values: the same seed gives the same problem (a shell picks one when a task draws without it). All lessons. Default: none (0). */
  seed?: number | string;
  /** The student's progress on the task: {attempts, wrong, solved, revealed} (kept in state()). All lessons. Default: none. */
  progress?: ProgressOption | string;
  /** The origin embed.html posts its ready and check messages to (its parent's, exactly); none: no message is posted. All lessons. Default: none. */
  report_to?: string;
  /** A guided tour: a list of {caption, set}; each step shows its caption and applies its set on top of the author's options; null ends it. All lessons. Default: none. */
  tour?: TourStepOption[] | string | null;
  /** The tour step shown, from 0. All lessons. Default: 0. */
  tour_step?: number | string;
  /** The author's own text in place of the lesson's "What to look at" (plain text, never markup); null: the lesson's. All lessons. Default: none. */
  caption?: string;
  /** Loader only (not in state()). Keep the state in localStorage across reloads (keyed by the page path and the element's id or index). All lessons. Default: true. */
  persist?: BoolOption;
  /** Loader only (not in state()). Start when scrolled near the viewport (in an iframe, near the top page's viewport). All lessons. Default: false for mount() and mountFromQuery(), true for data-* and embed.html. */
  lazy?: BoolOption;
}
