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
  "editable",
  "panels",
] as const;

/** The option keys the loader handles itself (never in `state()`), with their defaults. */
export const LOADER_KEYS = {
  persist: true,
  lazy: false,
} as const;

/** The key only a query string takes: A share link's base64url state JSON, read exactly and alone. */
export const QUERY_ONLY_KEY = "state";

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
  /** Whether the student may edit the values (false: read-only). All lessons. Default: true. */
  editable?: BoolOption;
  /** Which parts are shown. All lessons. Default: all four. */
  panels?: PanelId[] | string;
  /** Loader only (not in state()). Keep the state in localStorage across reloads (keyed by the page path and the element's id or index). All lessons. Default: true. */
  persist?: BoolOption;
  /** Loader only (not in state()). Start when scrolled near the viewport (in an iframe, near the top page's viewport). All lessons. Default: false for mount() and mountFromQuery(), true for data-* and embed.html. */
  lazy?: BoolOption;
}
