//! What the web loader takes from the core, written as TypeScript:
//! `web/src/generated.ts` holds the lesson ids and titles (from the lesson
//! registry, [`crate::lessons`]) and the option keys with their types (from
//! the option table, [`crate::options::table`]), so that the loader and its
//! `mat4lab.d.ts` never copy them by hand. A test (`tests/generated.rs`)
//! fails while the file differs from [`typescript`], and writes it again with
//! `UPDATE_GENERATED=1`.

use std::fmt::Write as _;

use crate::lessons::Lesson;
use crate::options::table::{HandledBy, OPTION_KEYS, OptionKey, PANELS};

/// The path of the generated file, from the workspace root.
pub const TYPESCRIPT_PATH: &str = "web/src/generated.ts";

/// The types of the option values, which the key types below name.
const VALUE_TYPES: &str = r#"/** A 3-vector: `[x, y, z]`, or text `"x y z"` / `"x,y,z"`. */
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
"#;

/// A key's doc comment in the options interface.
fn key_doc(key: &OptionKey) -> String {
    let lessons = match key.lessons {
        None => "All lessons".to_owned(),
        Some(_) => format!("Lessons: {}", key.lessons_text()),
    };
    let owner = match key.handled_by {
        HandledBy::Core => "",
        HandledBy::Loader => "Loader only (not in state()). ",
        HandledBy::Query => "Query only. ",
    };
    format!(
        "{owner}{}. {lessons}. Default: {}.",
        key.help, key.default_text
    )
}

/// The loader's default of one of its boolean keys: the first word of the
/// key's default text (`"true"`, or `"false for mount() …"`).
fn loader_default(key: &OptionKey) -> bool {
    key.default_text.split_whitespace().next() == Some("true")
}

/// The whole of `web/src/generated.ts`.
pub fn typescript() -> String {
    let mut out = String::new();
    out.push_str(
        "// Generated from the lesson registry and the option table of mat4lab-core\n\
         // (crates/mat4lab-core/src/lessons.rs, crates/mat4lab-core/src/options/table.rs).\n\
         // Do not edit: `UPDATE_GENERATED=1 cargo test -p mat4lab-core --test generated`\n\
         // writes it again, and that test fails while this file is stale.\n\n",
    );
    out.push_str(
        "/** Every lesson, in the tutorial's order: its id (the `lesson` option) and its title. */\n\
         export const LESSONS = [\n",
    );
    for lesson in Lesson::ALL {
        let _ = writeln!(
            out,
            "  {{ id: {}, title: {} }},",
            js_string(lesson.id()),
            js_string(lesson.title())
        );
    }
    out.push_str("] as const;\n\n/** A lesson id. */\nexport type Lesson = (typeof LESSONS)[number][\"id\"];\n\n");
    out.push_str(
        "/** The option keys the core reads, and `state()` reports, in the table's order. */\n\
         export const CORE_KEYS = [\n",
    );
    for key in OPTION_KEYS
        .iter()
        .filter(|k| k.handled_by == HandledBy::Core)
    {
        let _ = writeln!(out, "  {},", js_string(key.name));
    }
    out.push_str("] as const;\n\n");
    out.push_str(
        "/** The option keys the loader handles itself (never in `state()`), with their defaults. */\n\
         export const LOADER_KEYS = {\n",
    );
    for key in OPTION_KEYS
        .iter()
        .filter(|k| k.handled_by == HandledBy::Loader)
    {
        let _ = writeln!(out, "  {}: {},", key.name, loader_default(key));
    }
    out.push_str("} as const;\n\n");
    for key in OPTION_KEYS
        .iter()
        .filter(|k| k.handled_by == HandledBy::Query)
    {
        let _ = writeln!(
            out,
            "/** The key only a query string takes: {}. */\nexport const QUERY_ONLY_KEY = {};\n",
            key.help,
            js_string(key.name)
        );
    }
    controls(&mut out);
    presets(&mut out);
    out.push_str(VALUE_TYPES);
    let panels: Vec<String> = PANELS.iter().map(|p| js_string(p)).collect();
    let _ = writeln!(
        out,
        "/** A panel of the widget. */\nexport type PanelId = {};",
        panels.join(" | ")
    );
    let orders: Vec<String> = crate::options::table::EULER_ORDERS
        .iter()
        .map(|o| js_string(o))
        .collect();
    let _ = writeln!(
        out,
        "/** An Euler convention, as SciPy writes it: upper case intrinsic, lower case extrinsic. */\nexport type EulerOrder = {};",
        orders.join(" | ")
    );
    out.push_str(
        "\n/** The options of a widget: what mount() and set() take (`state()` returns the core's). */\n\
         export interface Mat4LabOptions {\n",
    );
    for key in OPTION_KEYS
        .iter()
        .filter(|k| k.handled_by != HandledBy::Query)
    {
        let _ = writeln!(
            out,
            "  /** {} */\n  {}?: {};",
            key_doc(key),
            key.name,
            key.kind.typescript()
        );
    }
    out.push_str("}\n");
    out
}

/// The accessible twin's controls (`web/src/twin.ts`): every key with a
/// control ([`OptionKey::control`]), with its label, the lessons it applies
/// to and, for a choice or a text size, its names.
fn controls(out: &mut String) {
    out.push_str(
        "/** A control of the accessible twin (twin.ts): its key, label, control, lessons (null: all) and a choice's names. */\n\
         export type Control = readonly [key: string, label: string, control: string, lessons: readonly string[] | null, choices?: readonly string[]];\n\
         /** The accessible twin's controls, in the option table's order. */\n\
         export const CONTROLS: readonly Control[] = [\n",
    );
    for key in OPTION_KEYS {
        let Some(control) = key.control() else {
            continue;
        };
        let lessons = match key.lessons {
            None => "null".to_owned(),
            Some(ls) => format!(
                "[{}]",
                ls.iter()
                    .map(|l| js_string(l.id()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        let choices = match key.kind {
            crate::options::table::ValueKind::Choice(names) => {
                names.iter().map(|n| js_string(n)).collect::<Vec<_>>()
            }
            crate::options::table::ValueKind::TextScale => crate::options::table::TEXT_SCALES
                .iter()
                .map(|s| js_string(&s.to_string()))
                .collect(),
            _ => Vec::new(),
        };
        let choices = if choices.is_empty() {
            String::new()
        } else {
            format!(", [{}]", choices.join(", "))
        };
        let _ = writeln!(
            out,
            "  [{}, {}, {}, {lessons}{choices}],",
            js_string(key.name),
            js_string(key.label),
            js_string(control)
        );
    }
    out.push_str("];\n\n");
}

/// `PRESETS`: the lessons' examples to start from, for the twin's buttons.
fn presets(out: &mut String) {
    out.push_str(
        "/** An example to start a lesson from (the canvas's \"Start from:\"): its lesson, label, hint and the options it sets. */\n\
         export type Preset = readonly [lesson: string, label: string, hint: string, set: Readonly<Record<string, string>>];\n\
         /** Every lesson's examples to start from (mat4lab-core's presets.rs). */\n\
         export const PRESETS: readonly Preset[] = [\n",
    );
    for p in &crate::presets::PRESETS {
        let set = p
            .set
            .iter()
            .map(|(k, v)| format!("{k}: {}", js_string(v)))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            out,
            "  [{}, {}, {}, {{ {set} }}],",
            js_string(p.lesson.id()),
            js_string(p.label),
            js_string(p.hint)
        );
    }
    out.push_str("];\n\n");
}

/// `text` as a JavaScript string literal.
fn js_string(text: &str) -> String {
    serde_json::Value::String(text.to_owned()).to_string()
}
