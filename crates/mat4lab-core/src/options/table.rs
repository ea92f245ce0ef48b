//! The option keys, each declared once: its name, the lessons it applies to,
//! its value kind, a human label, a one-line help, its default, how it parses
//! and how it serializes.
//!
//! [`Options::set`], [`Options::to_json`], the list of keys in errors, the
//! desktop's `--help`, the loader's own keys and the loader's types
//! (`web/src/generated.ts`, see [`crate::generated`]) all come from
//! [`OPTION_KEYS`]. Adding a key: an entry here, a field of [`Options`] and its
//! use; the README's key table is checked against this list by a test.

use glam::DVec3;
use serde_json::{Value, json};

use super::choices::{AngleUnit, Panel, Theme};
use super::steps::{json_steps, step_to_json};
use super::values::{
    describe, json_angle, json_angles3, json_bool, json_matrix, json_text, json_vec3, json_vector,
};
use super::{OptionError, Options, short};
use crate::lessons::Lesson;
use crate::pipeline::Step;
use crate::rodrigues::UnitAxis;
use crate::rotation::EulerConvention;

/// The kind of value a key takes: what its text looks like, and (for the
/// accessible controls and the loader's types) what control edits it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueKind {
    /// A lesson id.
    Lesson,
    /// Three numbers: `[x, y, z]` or `"x y z"`.
    Vector3,
    /// Four numbers: `[x, y, z, w]` or `"x y z w"`.
    Vector4,
    /// An angle: radians, or `30deg`, `30°`, `pi/6`.
    Angle,
    /// A 4 × 4 matrix by rows, rows split by `;` in text.
    Matrix4,
    /// The explore lesson's list of steps (JSON).
    Steps,
    /// `true` or `false`.
    Boolean,
    /// One of a few names.
    Choice(&'static [&'static str]),
    /// Some of the panels ([`PANELS`]), as a list or space-separated text.
    Panels,
    /// Three angles: `[a, b, c]` or `"30deg 45deg 60deg"`.
    Angles3,
    /// A quaternion `[w, x, y, z]` (w first), non-zero.
    Quaternion,
    /// One of [`TEXT_SCALES`], as a number or its text.
    TextScale,
    /// Text the loader reads itself (a share link's state).
    Text,
    /// A task (an object, or its JSON text).
    Task,
    /// An entries task's answer: 4 rows of 4 entries, `null` for unfilled.
    Answer,
    /// A whole number (a seed, a tour step).
    Integer,
    /// An origin: `https://host[:port]`.
    Origin,
    /// A tour: a list of `{caption, set}` (or its JSON text).
    Tour,
    /// Plain text shown to the student.
    Caption,
    /// A task's progress: `{attempts, wrong, solved, revealed}`.
    Progress,
}

impl ValueKind {
    /// The type of the key in the loader's TypeScript types.
    pub fn typescript(self) -> String {
        match self {
            ValueKind::Lesson => "Lesson".to_owned(),
            ValueKind::Vector3 => "Vec3Option".to_owned(),
            ValueKind::Vector4 => "Vec4Option".to_owned(),
            ValueKind::Angle => "AngleOption".to_owned(),
            ValueKind::Matrix4 => "Mat4Option".to_owned(),
            ValueKind::Steps => "Step[] | string".to_owned(),
            ValueKind::Boolean => "BoolOption".to_owned(),
            ValueKind::Choice(names) => names
                .iter()
                .map(|n| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(" | "),
            ValueKind::Panels => "PanelId[] | string".to_owned(),
            ValueKind::Angles3 => "Angles3Option".to_owned(),
            ValueKind::Quaternion => "QuaternionOption".to_owned(),
            ValueKind::TextScale => TEXT_SCALES
                .iter()
                .flat_map(|s| [format!("{s}"), format!("\"{s}\"")])
                .collect::<Vec<_>>()
                .join(" | "),
            ValueKind::Text | ValueKind::Origin | ValueKind::Caption => "string".to_owned(),
            ValueKind::Task => "TaskOption | string | null".to_owned(),
            ValueKind::Answer => "AnswerOption | string".to_owned(),
            ValueKind::Integer => "number | string".to_owned(),
            ValueKind::Tour => "TourStepOption[] | string | null".to_owned(),
            ValueKind::Progress => "ProgressOption | string".to_owned(),
        }
    }

    /// The control of the accessible twin (`web/src/twin.ts`) that edits a
    /// value of this kind, as `web/src/generated.ts` names it; `None`: the
    /// kind has no control (the author's values: tasks, tours, panels, …).
    pub fn control(self) -> Option<&'static str> {
        match self {
            ValueKind::Lesson => Some("lesson"),
            ValueKind::Vector3 => Some("vector3"),
            ValueKind::Vector4 => Some("vector4"),
            ValueKind::Angle => Some("angle"),
            ValueKind::Matrix4 => Some("matrix4"),
            ValueKind::Steps => Some("steps"),
            ValueKind::Boolean => Some("boolean"),
            ValueKind::Choice(_) => Some("choice"),
            ValueKind::Angles3 => Some("angles3"),
            ValueKind::TextScale => Some("text-scale"),
            _ => None,
        }
    }

    /// The placeholder of the value in the desktop's `--help`.
    pub fn metavar(self) -> &'static str {
        match self {
            ValueKind::Lesson => "ID",
            ValueKind::Vector3 | ValueKind::Vector4 => "V",
            ValueKind::Angle => "A",
            ValueKind::Matrix4 => "ROWS",
            ValueKind::Steps => "JSON",
            ValueKind::Boolean => "B",
            ValueKind::Choice(_) => "NAME",
            ValueKind::Panels => "LIST",
            ValueKind::Angles3 => "A3",
            ValueKind::Quaternion => "Q",
            ValueKind::TextScale => "S",
            ValueKind::Text | ValueKind::Caption => "TEXT",
            ValueKind::Task | ValueKind::Tour | ValueKind::Progress => "JSON",
            ValueKind::Answer => "ROWS",
            ValueKind::Integer => "N",
            ValueKind::Origin => "ORIGIN",
        }
    }
}

/// Who reads a key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HandledBy {
    /// The core: [`Options::set`] takes it and `state()` reports it.
    Core,
    /// The web loader alone (`persist`, `lazy`): never in `state()`; the
    /// core rejects it, so a desktop `--persist` is an error.
    Loader,
    /// A query string alone (`state`): read by the web shell, exactly and alone.
    Query,
}

/// Sets a key's field of the options from a JSON value.
type Setter = fn(&mut Options, &str, &Value) -> Result<(), OptionError>;
/// Reads a key's field of the options as the JSON that sets it again exactly.
type Getter = fn(&Options) -> Value;

/// One option key.
#[derive(Debug, Clone, Copy)]
pub struct OptionKey {
    /// The key, as in `data-*` (with `_` for `-`), `mount()` and the query string.
    pub name: &'static str,
    /// The lessons it applies to (`None`: every lesson).
    pub lessons: Option<&'static [Lesson]>,
    /// What its value looks like.
    pub kind: ValueKind,
    /// A short human label, for a control: `"Rotation axis"`.
    pub label: &'static str,
    /// One line of help.
    pub help: &'static str,
    /// The default, as text.
    pub default_text: &'static str,
    /// Who reads it.
    pub handled_by: HandledBy,
    set: Option<Setter>,
    get: Option<Getter>,
}

impl OptionKey {
    /// The twin's control for this key (see [`ValueKind::control`]): the
    /// core's keys a student changes, not the author's (`editable`).
    pub fn control(&self) -> Option<&'static str> {
        if self.handled_by != HandledBy::Core || AUTHOR_ONLY.contains(&self.name) {
            return None;
        }
        self.kind.control()
    }

    /// Whether the key applies to `lesson`.
    pub fn applies_to(&self, lesson: Lesson) -> bool {
        self.lessons.is_none_or(|ls| ls.contains(&lesson))
    }

    /// The lessons it applies to, as text: `"all"` or `"axis-angle, homogeneous"`.
    pub fn lessons_text(&self) -> String {
        match self.lessons {
            None => "all".to_owned(),
            Some(ls) => ls.iter().map(|l| l.id()).collect::<Vec<_>>().join(", "),
        }
    }

    /// Sets this key's field (the core's keys only; the value is checked, the
    /// lesson and the other keys are not).
    pub(super) fn set_value(
        &self,
        options: &mut Options,
        value: &Value,
    ) -> Result<(), OptionError> {
        match self.set {
            Some(set) => set(options, self.name, value),
            None => Err(OptionError::new(
                self.name,
                match self.handled_by {
                    HandledBy::Query => {
                        "is read from a query string only, alone (a share link's state)"
                    }
                    _ => "is read by the web loader (mat4lab.js) only, not by the widget's core",
                },
            )),
        }
    }

    /// This key's value in `options`, as `state()` writes it (`None` for the
    /// loader's and the query's keys).
    pub fn value_of(&self, options: &Options) -> Option<Value> {
        self.get.map(|get| get(options))
    }
}

use Lesson::{AxisAngle, Basis, Euler, Explore, Homogeneous, Inverse, Multiply};

/// The lessons with an axis and an angle.
const ROTATING: &[Lesson] = &[AxisAngle, Homogeneous, Inverse];

/// A core key: every field given.
#[allow(clippy::too_many_arguments)]
const fn core(
    name: &'static str,
    lessons: Option<&'static [Lesson]>,
    kind: ValueKind,
    label: &'static str,
    help: &'static str,
    default_text: &'static str,
    set: Setter,
    get: Getter,
) -> OptionKey {
    OptionKey {
        name,
        lessons,
        kind,
        label,
        help,
        default_text,
        handled_by: HandledBy::Core,
        set: Some(set),
        get: Some(get),
    }
}

/// A core key that sets other keys' fields and is not reported by
/// `state()` itself (those fields are).
const fn input_only(key: OptionKey) -> OptionKey {
    OptionKey { get: None, ..key }
}

/// A key that only the web reads.
const fn web_only(
    name: &'static str,
    kind: ValueKind,
    label: &'static str,
    help: &'static str,
    default_text: &'static str,
    handled_by: HandledBy,
) -> OptionKey {
    OptionKey {
        name,
        lessons: None,
        kind,
        label,
        help,
        default_text,
        handled_by,
        set: None,
        get: None,
    }
}

/// Core keys whose kind has a control but that the author sets for the
/// student: never a control of the accessible twin.
const AUTHOR_ONLY: &[&str] = &["editable"];

/// The themes' names.
const THEMES: &[&str] = &["auto", "light", "dark", "contrast"];
/// The angle units' names.
const ANGLE_UNITS: &[&str] = &["deg", "rad"];
/// The 24 Euler conventions' names, as SciPy writes them: intrinsic (upper
/// case), then extrinsic; in each the six Tait–Bryan, then the six proper.
pub const EULER_ORDERS: &[&str] = &[
    "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ", "xyz",
    "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz",
];
/// The text sizes, as factors of the normal size (a projector wants 1.5 or 2).
pub const TEXT_SCALES: &[f64] = &[1.0, 1.25, 1.5, 2.0];
/// The panels' names, in order.
pub const PANELS: &[&str] = &["matrix", "view", "text", "checks"];

/// A core key whose value `parse` reads straight into the field `field` of
/// [`Options`], and `to_json` (by default `json!`) writes back.
macro_rules! field_key {
    ($name:literal, $lessons:expr, $kind:expr, $label:literal, $help:literal,
     $default:literal, $field:ident, $parse:expr $(,)?) => {
        field_key!(
            $name,
            $lessons,
            $kind,
            $label,
            $help,
            $default,
            $field,
            $parse,
            |x| json!(x)
        )
    };
    ($name:literal, $lessons:expr, $kind:expr, $label:literal, $help:literal,
     $default:literal, $field:ident, $parse:expr, $to_json:expr $(,)?) => {
        core(
            $name,
            $lessons,
            $kind,
            $label,
            $help,
            $default,
            |o, key, value| {
                o.$field = ($parse)(key, value)?;
                Ok(())
            },
            |o| ($to_json)(&o.$field),
        )
    };
}

/// Every option key, in the order of the README's table.
pub static OPTION_KEYS: &[OptionKey] = &[
    core(
        "lesson",
        None,
        ValueKind::Lesson,
        "Lesson",
        "Which lesson is shown",
        "axis-angle",
        set_lesson,
        |o| json!(o.lesson.id()),
    ),
    core(
        "axis",
        Some(ROTATING),
        ValueKind::Vector3,
        "Rotation axis u",
        "The rotation axis, any non-zero length (normalized, with a note)",
        "0 0 1",
        |o, key, value| {
            let axis = DVec3::from_array(json_vector::<3>(key, value)?);
            UnitAxis::new(axis).map_err(|e| OptionError::new(key, e.to_string()))?;
            o.axis = axis;
            Ok(())
        },
        |o| json!(o.axis.to_array()),
    ),
    field_key!(
        "angle",
        Some(ROTATING),
        ValueKind::Angle,
        "Angle α",
        "The rotation angle",
        "30°",
        angle_rad,
        json_angle,
    ),
    field_key!(
        "translation",
        Some(&[Homogeneous, Inverse]),
        ValueKind::Vector3,
        "Translation t",
        "The translation t",
        "1 0.5 0",
        translation,
        json_vec3,
        |x: &DVec3| json!(x.to_array()),
    ),
    field_key!(
        "m",
        Some(&[Multiply]),
        ValueKind::Matrix4,
        "Matrix M",
        "The matrix M (applied second in MN)",
        "identity",
        m,
        json_matrix,
    ),
    field_key!(
        "n",
        Some(&[Multiply]),
        ValueKind::Matrix4,
        "Matrix N",
        "The matrix N (applied first in MN)",
        "identity",
        n,
        json_matrix,
    ),
    field_key!(
        "vector",
        Some(&[Multiply]),
        ValueKind::Vector4,
        "Vector v",
        "The vector v of M v",
        "1 0 0 1",
        vector,
        json_vector::<4>,
    ),
    field_key!(
        "u",
        Some(&[Basis]),
        ValueKind::Vector3,
        "Vector u",
        "The unit vector u of the first frame (at right angles to v)",
        "1 0 0",
        u,
        json_vec3,
        |x: &DVec3| json!(x.to_array()),
    ),
    field_key!(
        "v",
        Some(&[Basis]),
        ValueKind::Vector3,
        "Vector v",
        "The unit vector v of the first frame (at right angles to u)",
        "0 1 0",
        v,
        json_vec3,
        |x: &DVec3| json!(x.to_array()),
    ),
    field_key!(
        "a",
        Some(&[Basis]),
        ValueKind::Vector3,
        "Vector a",
        "Where u goes: the unit vector a of the second frame (at right angles to b)",
        "0 1 0",
        a,
        json_vec3,
        |x: &DVec3| json!(x.to_array()),
    ),
    field_key!(
        "b",
        Some(&[Basis]),
        ValueKind::Vector3,
        "Vector b",
        "Where v goes: the unit vector b of the second frame (at right angles to a)",
        "0 0 1",
        b,
        json_vec3,
        |x: &DVec3| json!(x.to_array()),
    ),
    field_key!(
        "steps",
        Some(&[Explore]),
        ValueKind::Steps,
        "Steps",
        "The explore lesson's steps in time order, as a list or its JSON text",
        "none",
        steps,
        json_steps,
        |steps: &Vec<Step>| Value::Array(steps.iter().map(step_to_json).collect()),
    ),
    core(
        "euler_order",
        None,
        ValueKind::Choice(EULER_ORDERS),
        "Euler order",
        "The Euler convention angles are read and shown in: upper case intrinsic (XYZ: M = Rx Ry Rz), lower case extrinsic (xyz: M = Rz Ry Rx)",
        "ZYX",
        |o, key, value| {
            let name = json_text(key, value, "an Euler order such as \"ZYX\" or \"xyz\"")?;
            o.euler_order =
                EulerConvention::parse(name).map_err(|message| OptionError::new(key, message))?;
            Ok(())
        },
        |o| json!(o.euler_order.name()),
    ),
    field_key!(
        "euler",
        Some(&[Euler]),
        ValueKind::Angles3,
        "Euler angles",
        "The Euler lesson's three angles, in the order of euler_order",
        "30° 20° 10°",
        euler_rad,
        json_angles3,
    ),
    input_only(core(
        "quaternion",
        Some(&[AxisAngle, Euler]),
        ValueKind::Quaternion,
        "Quaternion (w, x, y, z)",
        "Sets the lesson's rotation from a quaternion w x y z (w first; normalized, with a note); state() reports the lesson's own inputs",
        "none",
        set_quaternion,
        |_| Value::Null,
    )),
    core(
        "theme",
        None,
        ValueKind::Choice(THEMES),
        "Theme",
        "Light, dark, high contrast, or auto (follows the system, and its contrast preference on the web)",
        "auto",
        |o, key, value| {
            o.theme = match json_text(key, value, "auto, light, dark or contrast")? {
                "auto" => Theme::Auto,
                "light" => Theme::Light,
                "dark" => Theme::Dark,
                "contrast" => Theme::Contrast,
                other => {
                    return Err(OptionError::new(
                        key,
                        format!(
                            "expected auto, light, dark or contrast, got \"{}\"",
                            short(other, 40)
                        ),
                    ));
                }
            };
            Ok(())
        },
        |o| json!(o.theme.id()),
    ),
    core(
        "angle_unit",
        None,
        ValueKind::Choice(ANGLE_UNITS),
        "Show angles in",
        "The unit angles are shown in (typed angles are read in either)",
        "deg",
        |o, key, value| {
            let id = json_text(key, value, "deg or rad")?;
            o.angle_unit = AngleUnit::from_id(id).ok_or_else(|| {
                OptionError::new(
                    key,
                    format!(
                        "expected deg (degrees) or rad (radians), got \"{}\"",
                        short(id, 40)
                    ),
                )
            })?;
            Ok(())
        },
        |o| json!(o.angle_unit.id()),
    ),
    core(
        "text_scale",
        None,
        ValueKind::TextScale,
        "Text size",
        "The size of the widget's text, as a factor of the normal size (for a projector: 1.5 or 2)",
        "1",
        |o, key, value| {
            let expected = "1, 1.25, 1.5 or 2";
            let scale = match value {
                Value::Number(_) => super::values::json_number(key, value, "the text size")?,
                Value::String(s) => s.trim().parse::<f64>().map_err(|_| {
                    OptionError::new(
                        key,
                        format!("expected {expected}, got \"{}\"", short(s, 40)),
                    )
                })?,
                other => {
                    return Err(OptionError::new(
                        key,
                        format!("expected {expected}, got {}", describe(other)),
                    ));
                }
            };
            o.text_scale = TEXT_SCALES
                .iter()
                .copied()
                .find(|s| crate::approx::approx_eq(*s, scale, 1e-12))
                .ok_or_else(|| {
                    OptionError::new(key, format!("expected {expected}, got {scale}"))
                })?;
            Ok(())
        },
        |o| json!(o.text_scale),
    ),
    field_key!(
        "animate",
        None,
        ValueKind::Boolean,
        "Animate",
        "Whether a lesson that animates (axis-angle) plays its sweep",
        "true (false under prefers-reduced-motion unless set)",
        animate,
        json_bool,
    ),
    field_key!(
        "text_view",
        None,
        ValueKind::Boolean,
        "Text view",
        "Show the inputs and results as text in place of the 3D widget (the web; for low vision, copy and paste)",
        "false",
        text_view,
        json_bool,
    ),
    field_key!(
        "editable",
        None,
        ValueKind::Boolean,
        "Editable",
        "Whether the student may edit the values (false: read-only)",
        "true",
        editable,
        json_bool,
    ),
    core(
        "panels",
        None,
        ValueKind::Panels,
        "Panels",
        "Which parts are shown",
        "all four",
        set_panels,
        |o| json!(o.panels.iter().map(|p| p.id()).collect::<Vec<_>>()),
    ),
    core(
        "task",
        None,
        ValueKind::Task,
        "Task",
        "A task for the student: {prompt, mode: pose | entries, target, of, blanks, tolerance, hints, reveal, random}; null clears it",
        "none",
        set_task,
        |o| o.task.as_ref().map_or(Value::Null, |t| t.source.clone()),
    ),
    core(
        "answer",
        None,
        ValueKind::Answer,
        "Answer",
        "The student's answer of an entries task: 4 rows of 4, null where a blank is unfilled (entries that are not blanks are ignored)",
        "none",
        |o, key, value| {
            if !o.inputs_locked() {
                return Err(OptionError::new(
                    key,
                    "an answer belongs to a task in entries mode, and none is set",
                ));
            }
            o.answer = crate::task::answer_from_json(key, value)?;
            Ok(())
        },
        |o| {
            if o.inputs_locked() {
                crate::task::answer_to_json(&o.answer)
            } else {
                Value::Null
            }
        },
    ),
    core(
        "seed",
        None,
        ValueKind::Integer,
        "Seed",
        "The seed of a task's random values: the same seed gives the same problem (a shell picks one when a task draws without it)",
        "none (0)",
        |o, key, value| {
            o.seed = Some(crate::task::seed_from_json(key, value)?);
            o.apply_draws()
        },
        |o| o.seed.map_or(Value::Null, |s| json!(s)),
    ),
    core(
        "progress",
        None,
        ValueKind::Progress,
        "Progress",
        "The student's progress on the task: {attempts, wrong, solved, revealed} (kept in state())",
        "none",
        |o, key, value| {
            if o.task.is_none() {
                return Err(OptionError::new(
                    key,
                    "progress belongs to a task, and none is set",
                ));
            }
            o.progress = crate::task::progress_from_json(key, value)?;
            Ok(())
        },
        |o| {
            if o.task.is_some() {
                crate::task::progress_to_json(&o.progress)
            } else {
                Value::Null
            }
        },
    ),
    core(
        "report_to",
        None,
        ValueKind::Origin,
        "Report to",
        "The origin embed.html posts its ready and check messages to (its parent's, exactly); none: no message is posted",
        "none",
        |o, key, value| {
            o.report_to = match value {
                Value::Null => None,
                v => Some(crate::task::origin_from_json(key, v)?),
            };
            Ok(())
        },
        |o| o.report_to.as_ref().map_or(Value::Null, |r| json!(r)),
    ),
    core(
        "tour",
        None,
        ValueKind::Tour,
        "Tour",
        "A guided tour: a list of {caption, set}; each step shows its caption and applies its set on top of the author's options; null ends it",
        "none",
        |o, key, value| {
            if value.is_null() {
                if let Some(base) = o.tour_base.take() {
                    *o = *base;
                }
                o.tour = Vec::new();
                o.tour_step = 0;
                return Ok(());
            }
            let mut base = o.clone();
            base.tour = Vec::new();
            base.tour_step = 0;
            base.tour_base = None;
            let tour = crate::task::tour_from_json(key, value, &base)?;
            if tour.is_empty() {
                return Err(OptionError::new(
                    key,
                    "expected at least one step (null ends a tour)",
                ));
            }
            o.tour = tour;
            o.tour_base = Some(Box::new(base));
            o.go_to_tour_step(key, 0)
        },
        |o| {
            if o.tour.is_empty() {
                Value::Null
            } else {
                crate::task::tour_to_json(&o.tour)
            }
        },
    ),
    core(
        "tour_step",
        None,
        ValueKind::Integer,
        "Tour step",
        "The tour step shown, from 0",
        "0",
        |o, key, value| {
            let k = crate::task::seed_from_json(key, value).map_err(|_| {
                OptionError::new(
                    key,
                    format!("expected a step number from 0, got {}", describe(value)),
                )
            })?;
            o.go_to_tour_step(key, usize::try_from(k).unwrap_or(usize::MAX))
        },
        |o| {
            if o.tour.is_empty() {
                Value::Null
            } else {
                json!(o.tour_step)
            }
        },
    ),
    core(
        "caption",
        None,
        ValueKind::Caption,
        "Caption",
        "The author's own text in place of the lesson's \"What to look at\" (plain text, never markup); null: the lesson's",
        "none",
        |o, key, value| {
            o.caption = match value {
                Value::Null => None,
                v => Some(crate::task::plain_text(key, "the caption", v)?),
            };
            Ok(())
        },
        |o| o.caption.as_ref().map_or(Value::Null, |c| json!(c)),
    ),
    web_only(
        "persist",
        ValueKind::Boolean,
        "Remember the state",
        "Keep the state in localStorage across reloads (keyed by the page path and the element's id or index)",
        "true",
        HandledBy::Loader,
    ),
    web_only(
        "lazy",
        ValueKind::Boolean,
        "Start when near",
        "Start when scrolled near the viewport (in an iframe, near the top page's viewport)",
        "false for mount() and mountFromQuery(), true for data-* and embed.html",
        HandledBy::Loader,
    ),
    web_only(
        "state",
        ValueKind::Text,
        "Shared state",
        "A share link's base64url state JSON, read exactly and alone",
        "none",
        HandledBy::Query,
    ),
];

/// The key named `name`.
pub fn key(name: &str) -> Option<&'static OptionKey> {
    OPTION_KEYS.iter().find(|k| k.name == name)
}

/// The names of the core's keys (those `state()` reports), in order.
pub fn core_key_names() -> impl Iterator<Item = &'static str> {
    OPTION_KEYS
        .iter()
        .filter(|k| k.handled_by == HandledBy::Core)
        .map(|k| k.name)
}

/// Every core key, in the order of the README's table.
pub static KEYS: std::sync::LazyLock<Vec<&'static str>> =
    std::sync::LazyLock::new(|| core_key_names().collect());

/// The lessons a key applies to (`None`: all lessons, or no such key).
pub fn key_lessons(name: &str) -> Option<&'static [Lesson]> {
    key(name).and_then(|k| k.lessons)
}

fn set_lesson(o: &mut Options, key: &str, value: &Value) -> Result<(), OptionError> {
    let id = json_text(key, value, "a lesson id")?;
    o.lesson = Lesson::from_id(id).ok_or_else(|| {
        OptionError::new(
            key,
            format!(
                "unknown lesson \"{}\"; expected one of {}",
                short(id, 40),
                Lesson::ids_joined()
            ),
        )
    })?;
    Ok(())
}

/// `quaternion`: the rotation of a quaternion `[w, x, y, z]`, written into
/// the lesson's own inputs (the axis and angle, or the Euler angles in the
/// current order). Not reported by `state()`: those inputs are.
fn set_quaternion(o: &mut Options, key: &str, value: &Value) -> Result<(), OptionError> {
    let wxyz = json_vector::<4>(key, value)?;
    let (q, _normalized) =
        crate::rotation::unit_quaternion(wxyz).map_err(|message| OptionError::new(key, message))?;
    let m = crate::rotation::quaternion_matrix4(q);
    match o.lesson {
        Lesson::Euler => {
            o.euler_rad = o
                .euler_order
                .angles(&glam::DMat3::from_mat4(m))
                .map_err(|e| OptionError::new(key, e.to_string()))?;
        }
        _ => {
            let aa = crate::convert::matrix_to_axis_angle(&glam::DMat3::from_mat4(m))
                .map_err(|e| OptionError::new(key, e.to_string()))?;
            // No turn has no axis: keep the one set.
            if aa.angle_rad != 0.0 {
                o.axis = aa.axis;
            }
            o.angle_rad = aa.angle_rad;
        }
    }
    Ok(())
}

/// `task`: a new task replaces the old one and starts from no attempts; its
/// random values are drawn with the seed; `null` clears it.
fn set_task(o: &mut Options, key: &str, value: &Value) -> Result<(), OptionError> {
    if value.is_null() {
        o.task = None;
        o.reset_task();
        return Ok(());
    }
    let task = crate::task::Task::from_json(key, value)?;
    task.validate(key, o)?;
    o.task = Some(task);
    o.reset_task();
    o.apply_draws()
}

fn set_panels(o: &mut Options, key: &str, value: &Value) -> Result<(), OptionError> {
    let names: Vec<String> = match value {
        Value::String(s) => s
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
            .map(str::to_owned)
            .collect(),
        Value::Array(items) => items
            .iter()
            .map(|i| json_text(key, i, "a panel name").map(str::to_owned))
            .collect::<Result<_, _>>()?,
        other => {
            return Err(OptionError::new(
                key,
                format!("expected a list of panels, got {}", describe(other)),
            ));
        }
    };
    let mut panels = Vec::new();
    for name in &names {
        let p = Panel::from_id(name).ok_or_else(|| {
            OptionError::new(
                key,
                format!(
                    "unknown panel \"{}\"; expected some of matrix, view, text, checks",
                    short(name, 40)
                ),
            )
        })?;
        if !panels.contains(&p) {
            panels.push(p);
        }
    }
    if panels.is_empty() {
        return Err(OptionError::new(
            key,
            "expected at least one of matrix, view, text, checks",
        ));
    }
    o.panels = panels;
    Ok(())
}

impl ValueKind {
    /// What a value looks like, in words, for `--help`.
    pub fn hint(self) -> String {
        match self {
            ValueKind::Lesson => Lesson::ids_joined(),
            ValueKind::Vector3 => "\"X Y Z\" or X,Y,Z".to_owned(),
            ValueKind::Vector4 => "\"X Y Z W\" or X,Y,Z,W".to_owned(),
            ValueKind::Angle => "30deg, 30°, pi/6 or radians (0.5236)".to_owned(),
            ValueKind::Matrix4 => "4 rows of 4 numbers, rows split by ';'".to_owned(),
            ValueKind::Steps => "a JSON list of steps".to_owned(),
            ValueKind::Boolean => "true or false".to_owned(),
            ValueKind::Choice(names) => names.join(" or "),
            ValueKind::Panels => format!("some of {}", PANELS.join(" ")),
            ValueKind::Angles3 => "\"A B C\" (30deg 45deg 60deg) or A,B,C".to_owned(),
            ValueKind::Quaternion => "\"W X Y Z\" (w first) or W,X,Y,Z".to_owned(),
            ValueKind::TextScale => TEXT_SCALES
                .iter()
                .map(|s| format!("{s}"))
                .collect::<Vec<_>>()
                .join(", "),
            ValueKind::Text | ValueKind::Caption => "text".to_owned(),
            ValueKind::Task => "a JSON task object (see the README's exercises)".to_owned(),
            ValueKind::Answer => "4 rows of 4 entries, null where unfilled (JSON)".to_owned(),
            ValueKind::Integer => "a whole number".to_owned(),
            ValueKind::Origin => "an origin such as https://lms.example.edu".to_owned(),
            ValueKind::Tour => "a JSON list of {caption, set} steps".to_owned(),
            ValueKind::Progress => "{attempts, wrong, solved, revealed} (JSON)".to_owned(),
        }
    }
}

/// The lesson options of the desktop's `--help`, from the table: each core
/// key with its help, what its value looks like and its lessons, wrapped to
/// 80 columns.
pub fn cli_help_lines() -> String {
    const INDENT: usize = 23;
    const WIDTH: usize = 80;
    let mut out = String::new();
    for k in OPTION_KEYS
        .iter()
        .filter(|k| k.handled_by == HandledBy::Core)
    {
        let flag = format!("--{} {}", k.name, k.kind.metavar());
        let lessons = match k.lessons {
            None => String::new(),
            Some(_) => format!(" [{}]", k.lessons_text()),
        };
        let text = format!("{}: {}{lessons}", k.help, k.kind.hint());
        let mut line = format!("    {flag:<18} ");
        if line.chars().count() > INDENT {
            out.push_str(line.trim_end());
            out.push('\n');
            line = " ".repeat(INDENT);
        }
        let mut empty = true;
        for word in text.split(' ') {
            if !empty && line.chars().count() + 1 + word.chars().count() > WIDTH {
                out.push_str(&line);
                out.push('\n');
                line = " ".repeat(INDENT);
                empty = true;
            }
            if !empty {
                line.push(' ');
            }
            line.push_str(word);
            empty = false;
        }
        out.push_str(&line);
        out.push('\n');
    }
    out
}
