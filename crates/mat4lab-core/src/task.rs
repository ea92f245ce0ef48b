//! Exercises and tours: a task an author poses, the student's answer checked
//! against the lesson's math, and the mistake it shows named.
//!
//! A [`Task`] is the `task` option: a prompt, a mode (`pose`: move the model
//! to a target; `entries`: type a part of the lesson as matrix entries), the
//! blanks, a tolerance, hints, whether the solution may be shown, and values
//! for the lesson's keys drawn from ranges or choices with the option `seed`.
//! [`check`] compares the answer with the expected matrix and with each
//! classic mistake (see [`crate::exercise`]). A [`TourStep`] is one step of the
//! `tour` option: a caption and options applied on top of the author's.

use glam::{DMat3, DMat4, DVec3};
use rand_core::{Rng, SeedableRng};
use serde_json::{Map, Value, json};

use crate::exercise::{self, Answer, Grid, Mistake, MistakeKind, Verdict, grid4};
use crate::lessons::Lesson;
use crate::options::values::{describe, json_angle, json_number};
use crate::options::{OptionError, Options, ValueKind, short, table};
use crate::pipeline::Step;

/// The longest prompt, hint or caption, in characters.
pub const MAX_TEXT_CHARS: usize = 2000;
/// The most hints a task may give.
pub const MAX_HINTS: usize = 12;
/// The most steps a tour may have.
pub const MAX_TOUR_STEPS: usize = 40;
/// The most keys a task may draw at random.
pub const MAX_RANDOM_KEYS: usize = 16;
/// The most choices of one random key, and the most values of one range.
pub const MAX_CHOICES: usize = 100;
/// The most values one range may hold (from, from + step, …, to).
pub const MAX_RANGE_VALUES: u64 = 1_000_000;
/// The tolerance per entry when a task gives none.
pub const DEFAULT_TOLERANCE: f64 = 1e-3;
/// After this many wrong checks, a task with `reveal` offers the solution.
pub const REVEAL_AFTER: u32 = 3;
/// The largest seed: JSON numbers are exact up to 2⁵³.
pub const MAX_SEED: u64 = (1 << 53) - 1;

/// How the student answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskMode {
    /// The student changes the lesson's inputs until its result is the target.
    Pose,
    /// The student types a part of the lesson as matrix entries.
    Entries,
}

impl TaskMode {
    /// The mode's name in a task: `"pose"` or `"entries"`.
    pub fn id(self) -> &'static str {
        match self {
            TaskMode::Pose => "pose",
            TaskMode::Entries => "entries",
        }
    }
}

/// Where a random key's value comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Draw {
    /// Numbers `from + k step` up to `to`, per component (one component for an
    /// angle); written as a number or a list.
    Range {
        /// The lowest value of each component.
        from: Vec<f64>,
        /// How many steps each component may take (0 ..= count).
        counts: Vec<u64>,
        /// The step.
        step: f64,
        /// Whether the value is one number (an angle) rather than a list.
        scalar: bool,
    },
    /// One of these values, each as the key takes it.
    Choices(Vec<Value>),
}

/// The `task` option: what the author asks.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// What the student is asked, as plain text.
    pub prompt: String,
    /// How the student answers.
    pub mode: TaskMode,
    /// Pose mode: the target, as steps in time order (their composite).
    pub target: Vec<Step>,
    /// Entries mode: the part asked for (`None`: the lesson's result).
    pub of: Option<String>,
    /// The entries the student fills (row, column); empty: all of them.
    pub blanks: Vec<(usize, usize)>,
    /// How far an entry may be off and still count, per entry.
    pub tolerance: f64,
    /// One more is shown after each wrong check.
    pub hints: Vec<String>,
    /// Whether "Show solution" is offered after [`REVEAL_AFTER`] wrong checks.
    pub reveal: bool,
    /// The keys drawn at random, in order, and where each comes from.
    pub random: Vec<(String, Draw)>,
    /// The task as given (an object), for `state()`.
    pub source: Value,
}

/// A student's progress on the task, kept in `state()` as `progress`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Progress {
    /// Checks made so far.
    pub attempts: u32,
    /// Checks that were not right.
    pub wrong: u32,
    /// Whether a check was right.
    pub solved: bool,
    /// Whether the solution was shown.
    pub revealed: bool,
}

/// What a check found: the result of `check()`.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskCheck {
    /// Whether every checked entry is right.
    pub correct: bool,
    /// 1 when right, else the fraction of the checked entries that are right.
    pub score: f64,
    /// The checks of this task so far, this one included.
    pub attempts: u32,
    /// The checked entries that are off by more than the tolerance (or unfilled).
    pub wrong: Vec<(usize, usize)>,
    /// The contract's mistake id, if the answer is what that mistake gives.
    pub mistake: Option<&'static str>,
    /// The mistake's own name, also for mistakes outside the contract's five.
    pub cause: Option<&'static str>,
    /// A sentence for the student.
    pub message: String,
    /// The hints shown after this check (one more per wrong check).
    pub hints: Vec<String>,
    /// Whether "Show solution" is now offered.
    pub can_reveal: bool,
}

impl TaskCheck {
    /// The check as `check()` returns it: `{correct, score, attempts, wrong,
    /// mistake, message}`, and `cause`, `hints` and `can_reveal`.
    pub fn to_json(&self) -> Value {
        json!({
            "correct": self.correct,
            "score": self.score,
            "attempts": self.attempts,
            "wrong": self.wrong.iter().map(|&(i, j)| [i, j]).collect::<Vec<_>>(),
            "mistake": self.mistake,
            "cause": self.cause,
            "message": self.message,
            "hints": self.hints,
            "can_reveal": self.can_reveal,
        })
    }
}

/// One step of a tour.
#[derive(Debug, Clone, PartialEq)]
pub struct TourStep {
    /// Shown in place of the lesson's text.
    pub caption: String,
    /// Options applied on top of the author's when the step is shown.
    pub set: Map<String, Value>,
}

fn err(key: &str, message: impl Into<String>) -> OptionError {
    OptionError {
        key: key.to_owned(),
        message: message.into(),
    }
}

/// A JSON value given as text (`data-*`, a query string) is parsed first.
fn json_of(key: &str, value: &Value, what: &str) -> Result<Value, OptionError> {
    match value {
        Value::String(s) => {
            if s.chars().count() > 64 * MAX_TEXT_CHARS {
                return Err(err(key, format!("the {what} is too long")));
            }
            serde_json::from_str(s)
                .map_err(|e| err(key, format!("expected {what} as JSON text: {e}")))
        }
        other => Ok(other.clone()),
    }
}

/// Plain text of at most [`MAX_TEXT_CHARS`] characters.
pub(crate) fn plain_text(key: &str, what: &str, value: &Value) -> Result<String, OptionError> {
    let Value::String(s) = value else {
        return Err(err(
            key,
            format!("{what} must be text, got {}", describe(value)),
        ));
    };
    let n = s.chars().count();
    if n > MAX_TEXT_CHARS {
        return Err(err(
            key,
            format!("{what} is {n} characters long; at most {MAX_TEXT_CHARS} are allowed"),
        ));
    }
    Ok(s.clone())
}

/// "`what` must be `expected`, got …": the one message of a wrong field.
fn must(key: &str, what: &str, expected: &str, got: &Value) -> OptionError {
    err(
        key,
        format!("{what} must be {expected}, got {}", describe(got)),
    )
}

/// `value` as an object with only the `fields` named (`what` and `example`
/// for the message).
fn object_of<'a>(
    key: &str,
    what: &str,
    example: &str,
    fields: &[&str],
    value: &'a Value,
) -> Result<&'a Map<String, Value>, OptionError> {
    let Value::Object(map) = value else {
        return Err(err(
            key,
            format!(
                "expected {what}, an object such as {example}, got {}",
                describe(value)
            ),
        ));
    };
    if let Some(name) = map.keys().find(|n| !fields.contains(&n.as_str())) {
        return Err(err(
            key,
            format!(
                "unknown field \"{}\"; {what} has {}",
                short(name, 40),
                fields.join(", ")
            ),
        ));
    }
    Ok(map)
}

/// The field `name` of `map`, which must be there.
fn required<'a>(
    key: &str,
    map: &'a Map<String, Value>,
    name: &str,
    hint: &str,
) -> Result<&'a Value, OptionError> {
    map.get(name)
        .ok_or_else(|| err(key, format!("it needs a \"{name}\" {hint}")))
}

/// The fields a task may have.
const TASK_FIELDS: &[&str] = &[
    "prompt",
    "mode",
    "target",
    "of",
    "blanks",
    "tolerance",
    "hints",
    "reveal",
    "random",
];

/// The keys a task may not draw (they are not the lesson's inputs).
const NOT_DRAWN: &[&str] = &[
    "lesson",
    "task",
    "answer",
    "seed",
    "progress",
    "report_to",
    "tour",
    "tour_step",
    "caption",
    "theme",
    "angle_unit",
    "text_scale",
    "animate",
    "editable",
    "panels",
    "quaternion",
];

impl Task {
    /// Reads the `task` option for `options`' lesson (a JSON object, or its
    /// text), checking every field; the part, the target and the random keys
    /// are checked against the lesson by [`Task::validate`].
    pub fn from_json(key: &str, value: &Value) -> Result<Self, OptionError> {
        let value = json_of(key, value, "task (an object)")?;
        let map = object_of(
            key,
            "a task",
            "{\"prompt\": \"…\", \"mode\": \"entries\"}",
            TASK_FIELDS,
            &value,
        )?;
        let prompt = plain_text(
            key,
            "the prompt",
            required(key, map, "prompt", "(text for the student)")?,
        )?;
        let mode = match required(key, map, "mode", "(\"pose\" or \"entries\")")?.as_str() {
            Some("pose") => TaskMode::Pose,
            Some("entries") => TaskMode::Entries,
            _ => return Err(err(key, "unknown mode; expected \"pose\" or \"entries\"")),
        };
        let pose = mode == TaskMode::Pose;
        // Fields of the other mode are refused, so a misplaced one is not silent.
        let only = |name: &str, for_pose: bool| -> Result<(), OptionError> {
            if map.contains_key(name) && pose != for_pose {
                return Err(err(key, format!("a {} task has no \"{name}\"", mode.id())));
            }
            Ok(())
        };
        only("target", true)?;
        only("of", false)?;
        only("blanks", false)?;
        let target = match map.get("target") {
            Some(t) => crate::options::steps::json_steps("target", t)
                .map_err(|e| err(key, format!("target: {}", e.message)))?,
            None if pose => {
                return Err(err(
                    key,
                    "a pose task needs a \"target\": a list of steps, such as \
                     [{\"kind\": \"axis-angle\", \"axis\": \"0 0 1\", \"angle\": \"90deg\"}]",
                ));
            }
            None => Vec::new(),
        };
        if pose && target.is_empty() {
            return Err(err(key, "target: expected at least one step"));
        }
        let of = match map.get("of") {
            None => None,
            Some(Value::String(s)) => Some(short(s, 40)),
            Some(other) => return Err(must(key, "\"of\"", "the name of a part", other)),
        };
        let blanks = match map.get("blanks") {
            None => Vec::new(),
            Some(b) => blanks_of(key, b)?,
        };
        let tolerance = match map.get("tolerance") {
            None => DEFAULT_TOLERANCE,
            Some(v) => v
                .as_f64()
                .filter(|t| t.is_finite() && *t > 0.0)
                .ok_or_else(|| must(key, "tolerance", "a positive number", v))?,
        };
        let hints = match map.get("hints") {
            None => Vec::new(),
            Some(Value::Array(items)) if items.len() <= MAX_HINTS => items
                .iter()
                .map(|h| plain_text(key, "a hint", h))
                .collect::<Result<_, _>>()?,
            Some(other) => return Err(must(key, "hints", "a list of texts (at most 12)", other)),
        };
        let reveal = match map.get("reveal") {
            None => false,
            Some(v) => v
                .as_bool()
                .ok_or_else(|| must(key, "reveal", "true or false", v))?,
        };
        let random = match map.get("random") {
            None => Vec::new(),
            Some(r) => random_of(key, r)?,
        };
        Ok(Task {
            prompt,
            mode,
            target,
            of,
            blanks,
            tolerance,
            hints,
            reveal,
            random,
            source: value,
        })
    }

    /// Checks the task against `options`' lesson: the part exists (and the
    /// blanks lie in it), the target can be reached, the random keys are the
    /// lesson's inputs and every choice is a value they take.
    pub fn validate(&self, key: &str, options: &Options) -> Result<(), OptionError> {
        let lesson = options.lesson;
        match self.mode {
            TaskMode::Entries => {
                let parts = lesson.spec().parts(options);
                let names: Vec<&str> = parts.iter().map(|p| p.name).collect();
                let name = self.part_name(options);
                let Some(part) = parts.iter().find(|p| p.name == name) else {
                    return Err(err(
                        key,
                        format!(
                            "the lesson {} has no part \"{}\"; its parts are {}",
                            lesson.id(),
                            name,
                            names.join(", ")
                        ),
                    ));
                };
                for &(i, j) in &self.blanks {
                    let rows = part.grid.len();
                    let cols = part.grid.first().map_or(0, Vec::len);
                    if i >= rows || j >= cols {
                        return Err(err(
                            key,
                            format!(
                                "blank [{i}, {j}] is outside {} ({rows} × {cols}: rows 0 to {}, columns 0 to {})",
                                part.name,
                                rows.saturating_sub(1),
                                cols.saturating_sub(1)
                            ),
                        ));
                    }
                }
            }
            TaskMode::Pose => {
                let target = target_matrix(&self.target).map_err(|e| err(key, e))?;
                let mut probe = options.clone();
                solve_pose(&mut probe, &target).map_err(|why| {
                    err(
                        key,
                        format!(
                            "the target cannot be reached in the lesson {}: {why}",
                            lesson.id()
                        ),
                    )
                })?;
            }
        }
        for (name, draw) in &self.random {
            let Some(spec) = table::key(name) else {
                return Err(err(
                    key,
                    format!("random: unknown option \"{}\"", short(name, 40)),
                ));
            };
            if NOT_DRAWN.contains(&name.as_str()) || spec.handled_by != table::HandledBy::Core {
                return Err(err(
                    key,
                    format!("random: \"{name}\" cannot be drawn; draw the lesson's inputs"),
                ));
            }
            if !spec.applies_to(lesson) {
                return Err(err(
                    key,
                    format!(
                        "random: \"{name}\" does not apply to the lesson {}; it is used by {}",
                        lesson.id(),
                        spec.lessons_text()
                    ),
                ));
            }
            if let Draw::Choices(values) = draw {
                for (k, v) in values.iter().enumerate() {
                    let mut probe = options.clone();
                    probe.set(name, v).map_err(|e| {
                        err(
                            key,
                            format!("random: \"{name}\", choice {}: {}", k + 1, e.message),
                        )
                    })?;
                }
            }
            if let Draw::Range { scalar, .. } = draw {
                let ok = match spec.kind {
                    ValueKind::Angle => *scalar,
                    ValueKind::Vector3 | ValueKind::Vector4 | ValueKind::Angles3 => !*scalar,
                    _ => false,
                };
                if !ok {
                    return Err(err(
                        key,
                        format!(
                            "random: \"{name}\" takes {}; a range's from and to must be that \
                             (a number or angle for an angle, a list for a vector), or give \
                             a list of choices",
                            spec.kind.hint()
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The name of the part an entries task asks for (the lesson's result,
    /// its first part, when `of` is not given).
    pub fn part_name(&self, options: &Options) -> String {
        match &self.of {
            Some(of) => of.clone(),
            None => options
                .lesson
                .spec()
                .parts(options)
                .first()
                .map_or_else(String::new, |p| p.name.to_owned()),
        }
    }

    /// The values the task draws with `seed`, key by key, in order.
    pub fn draws(&self, seed: u64) -> Vec<(String, Value)> {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
        // Lemire's multiply: an index below n from 64 random bits.
        let mut below = |n: u64| ((u128::from(rng.next_u64()) * u128::from(n)) >> 64) as u64;
        self.random
            .iter()
            .map(|(name, draw)| {
                let value = match draw {
                    Draw::Choices(values) => values
                        .get(below(values.len() as u64) as usize)
                        .cloned()
                        .unwrap_or(Value::Null),
                    Draw::Range {
                        from,
                        counts,
                        step,
                        scalar,
                    } => {
                        let xs: Vec<f64> = from
                            .iter()
                            .zip(counts)
                            .map(|(f, c)| f + below(c + 1) as f64 * step)
                            .collect();
                        if *scalar {
                            json!(xs.first().copied().unwrap_or(0.0))
                        } else {
                            json!(xs)
                        }
                    }
                };
                (name.clone(), value)
            })
            .collect()
    }
}

/// `blanks`: a list of `[row, column]`, 0-based, each at most 3.
fn blanks_of(key: &str, value: &Value) -> Result<Vec<(usize, usize)>, OptionError> {
    let expected = "a list of at most 16 [row, column] pairs, each 0 to 3";
    let items = match value {
        Value::Array(items) if items.len() <= 16 => items,
        other => return Err(must(key, "blanks", expected, other)),
    };
    let mut out = Vec::new();
    for item in items {
        let index = |v: &Value| v.as_u64().filter(|i| *i < 4).map(|i| i as usize);
        let pair = match item.as_array().map(Vec::as_slice) {
            Some([i, j]) => (index(i), index(j)),
            _ => (None, None),
        };
        let (Some(i), Some(j)) = pair else {
            return Err(must(
                key,
                "a blank (out of range or not [row, column])",
                expected,
                item,
            ));
        };
        if !out.contains(&(i, j)) {
            out.push((i, j));
        }
    }
    Ok(out)
}

/// `random`: an object of key → `{from, to, step}` or a list of choices.
fn random_of(key: &str, value: &Value) -> Result<Vec<(String, Draw)>, OptionError> {
    let map = match value {
        Value::Object(map) if map.len() <= MAX_RANDOM_KEYS => map,
        other => {
            return Err(must(
                key,
                "random",
                "an object of at most 16 option keys, such as {\"angle\": {\"from\": \"10deg\", \"to\": \"80deg\", \"step\": \"10deg\"}}",
                other,
            ));
        }
    };
    let mut out = Vec::new();
    for (name, spec) in map {
        let at = |m: String| err(key, format!("random: \"{}\": {m}", short(name, 40)));
        let draw = match spec {
            Value::Array(values) if values.is_empty() => {
                return Err(at("the list of choices is empty".into()));
            }
            Value::Array(values) if values.len() <= MAX_CHOICES => Draw::Choices(values.clone()),
            Value::Object(range) => range_of(range).map_err(at)?,
            other => {
                return Err(at(format!(
                    "expected {{\"from\": …, \"to\": …, \"step\": …}} or a list of at most 100 choices, got {}",
                    describe(other)
                )));
            }
        };
        out.push((name.clone(), draw));
    }
    Ok(out)
}

/// A range `{from, to, step}`: numbers or angles (text such as `"10deg"`), or
/// lists of them of one length; `step` a positive number or angle.
fn range_of(range: &Map<String, Value>) -> Result<Draw, String> {
    for name in range.keys() {
        if !["from", "to", "step"].contains(&name.as_str()) {
            return Err(format!(
                "a range has no field \"{}\"; its fields are from, to, step",
                short(name, 40)
            ));
        }
    }
    let field = |n: &str| range.get(n).ok_or_else(|| format!("a range needs \"{n}\""));
    let numbers = |n: &str| -> Result<(Vec<f64>, bool), String> {
        let v = field(n)?;
        match v {
            Value::Array(items) => {
                if items.is_empty() || items.len() > 4 {
                    return Err(format!("{n}: expected 1 to 4 numbers"));
                }
                items
                    .iter()
                    .map(|x| json_angle(n, x).map_err(|e| format!("{n}: {}", e.message)))
                    .collect::<Result<Vec<_>, _>>()
                    .map(|xs| (xs, false))
            }
            other => json_angle(n, other)
                .map(|x| (vec![x], true))
                .map_err(|e| format!("{n}: {}", e.message)),
        }
    };
    let (from, scalar) = numbers("from")?;
    let (to, to_scalar) = numbers("to")?;
    if scalar != to_scalar || from.len() != to.len() {
        return Err(
            "from and to must have the same shape (two numbers, or two lists of one length)".into(),
        );
    }
    let step = json_angle("step", field("step")?).map_err(|e| format!("step: {}", e.message))?;
    if step <= 0.0 || !step.is_finite() {
        return Err(format!("step must be positive, got {step}"));
    }
    let mut counts = Vec::new();
    let mut total: u64 = 1;
    for (f, t) in from.iter().zip(&to) {
        if t < f {
            return Err(format!("the range is empty: from ({f}) is above to ({t})"));
        }
        // A hair of slack so that 10°..80° by 10° reaches 80° despite rounding.
        let n = ((t - f) / step + 1e-9).floor();
        if !n.is_finite() || n >= MAX_RANGE_VALUES as f64 {
            return Err(format!(
                "the range holds too many values; at most {MAX_RANGE_VALUES} per component"
            ));
        }
        let n = n as u64;
        total = total.saturating_mul(n + 1);
        counts.push(n);
    }
    if total == 1 && from.iter().zip(&to).any(|(f, t)| t > f) {
        return Err("step is larger than the range: only from can be drawn".into());
    }
    Ok(Draw::Range {
        from,
        counts,
        step,
        scalar,
    })
}

/// The composite of a pose task's target steps.
pub fn target_matrix(steps: &[Step]) -> Result<DMat4, String> {
    crate::pipeline::composite(steps).map_err(|e| format!("target: {e}"))
}

/// The rotation block and translation of `m` when it is a rigid motion
/// (a rotation, then a shift); else why not.
fn rigid_parts(m: &DMat4) -> Result<(DMat3, DVec3), String> {
    let r = crate::rows(m);
    let bottom = [0.0, 0.0, 0.0, 1.0];
    if r[3]
        .iter()
        .zip(bottom)
        .any(|(a, b)| !crate::approx::approx_eq(*a, b, 1e-9))
    {
        return Err("its last row is not 0 0 0 1".into());
    }
    let block = DMat3::from_mat4(*m);
    crate::convert::matrix_to_axis_angle(&block).map_err(|e| format!("its 3 × 3 block: {e}"))?;
    Ok((block, m.w_axis.truncate()))
}

/// Sets the lesson's inputs so that its result is `target`, where it can
/// be: the solution of a pose task (and the check that a target can be
/// reached). Errors say what about the target the lesson cannot make.
pub fn solve_pose(options: &mut Options, target: &DMat4) -> Result<(), String> {
    if !target.is_finite() {
        return Err("it is not finite".into());
    }
    let rotation_only = |m: &DMat4| -> Result<DMat3, String> {
        let (block, t) = rigid_parts(m)?;
        if t.length() > 1e-9 {
            return Err(format!(
                "it shifts by ({:.3}, {:.3}, {:.3}); this lesson makes rotations only",
                t.x, t.y, t.z
            ));
        }
        Ok(block)
    };
    let set_axis_angle = |o: &mut Options, block: &DMat3| -> Result<(), String> {
        let aa = crate::convert::matrix_to_axis_angle(block).map_err(|e| e.to_string())?;
        if aa.angle_rad != 0.0 {
            o.axis = aa.axis;
        }
        o.angle_rad = aa.angle_rad;
        Ok(())
    };
    match options.lesson {
        Lesson::AxisAngle => set_axis_angle(options, &rotation_only(target)?)?,
        Lesson::Euler => {
            let block = rotation_only(target)?;
            options.euler_rad = options
                .euler_order
                .angles(&block)
                .map_err(|e| e.to_string())?;
        }
        Lesson::Basis => {
            let block = rotation_only(target)?;
            options.a = block * options.u;
            options.b = block * options.v;
        }
        Lesson::Homogeneous => {
            let (block, t) = rigid_parts(target)?;
            set_axis_angle(options, &block)?;
            options.translation = t;
        }
        Lesson::Inverse => {
            // The lesson shows (TM)⁻¹; TM is the target's inverse.
            let (block, c) = rigid_parts(target)?;
            let mt = block.transpose();
            set_axis_angle(options, &mt)?;
            options.translation = -(mt * c);
        }
        Lesson::Multiply => {
            options.m = crate::rows(target);
            options.n = crate::rows(&DMat4::IDENTITY);
        }
        Lesson::Explore => {
            options.steps = vec![Step::Matrix {
                m: crate::rows(target),
            }];
        }
    }
    let got = options
        .result()
        .ok_or_else(|| "the lesson has no result".to_owned())?;
    if crate::approx::max_abs_diff4(&got, target) > 1e-6 {
        return Err("the lesson's inputs cannot make it".into());
    }
    Ok(())
}

/// The classic mistakes of a pose task: what the lesson's result would be
/// for a student who made each, from the target's steps.
pub fn pose_mistakes(steps: &[Step], lesson: Lesson) -> Vec<Mistake> {
    let Ok(target) = target_matrix(steps) else {
        return Vec::new();
    };
    let grid = grid4(&target);
    let mut out = Vec::new();
    let composite = |s: &[Step]| crate::pipeline::composite(s).ok().map(|m| grid4(&m));
    if steps.len() > 1 {
        let reversed: Vec<Step> = steps.iter().rev().cloned().collect();
        if let Some(g) = composite(&reversed) {
            out.push(Mistake {
                id: "order",
                kind: Some(MistakeKind::Order),
                feedback: "This is the steps composed the other way round. A step made later \
                           multiplies on the left: the composite of S₁ then S₂ is S₂ S₁.",
                grid: g,
            });
        }
    }
    let with_angles = |f: &dyn Fn(f64) -> f64| -> Vec<Step> {
        steps
            .iter()
            .map(|s| match s {
                Step::AxisAngle { axis, angle_rad } => Step::AxisAngle {
                    axis: *axis,
                    angle_rad: f(*angle_rad),
                },
                other => other.clone(),
            })
            .collect()
    };
    if let Some(g) = composite(&with_angles(&|a| -a)) {
        out.push(Mistake {
            id: "opposite-angle",
            kind: Some(MistakeKind::OppositeAngle),
            feedback: "The model turns the other way: the angle's sign is flipped. Point your \
                       right thumb along the axis: a positive angle turns the way your \
                       fingers curl.",
            grid: g,
        });
    }
    for f in [f64::to_degrees, f64::to_radians] {
        if let Some(g) = composite(&with_angles(&f)) {
            out.push(Mistake {
                id: "degrees-as-radians",
                kind: Some(MistakeKind::DegreesAsRadians),
                feedback: "The angle's number was read in the wrong unit: degrees taken as \
                           radians (or radians as degrees). Write the unit: 90deg or pi/2.",
                grid: g,
            });
        }
    }
    if let Ok((block, c)) = rigid_parts(&target)
        && c.length() > 1e-9
    {
        let shifted = |t: DVec3| grid4(&crate::homogeneous::world_from_model(&block, t));
        let turned = match lesson {
            Lesson::Inverse => block * c,
            _ => block.transpose() * c,
        };
        out.push(Mistake {
            id: "translation-not-rotated",
            kind: Some(MistakeKind::TranslationNotRotated),
            feedback: "The shift was not turned with the rotation: undoing TM shifts back \
                       first and then turns back, so its last column is −Mᵀ t, not −t.",
            grid: shifted(turned),
        });
    }
    out.push(Mistake::transposed(&grid));
    out.extend(Mistake::block_transposed(&grid));
    exercise::distinct(&grid, out, 1e-9)
}

/// The mistakes of an entries task on `part`: the lesson's own, then the
/// transposes every 4 × 4 part may show.
pub fn entries_mistakes(options: &Options, part: &exercise::Part) -> Vec<Mistake> {
    let mut out = options.lesson.spec().mistakes(options, part.name);
    out.push(Mistake::transposed(&part.grid));
    out.extend(Mistake::block_transposed(&part.grid));
    exercise::distinct(&part.grid, out, 1e-9)
}

/// What a check compares: the expected grid, its label, the answer, the
/// blanks and the mistakes.
struct Compared {
    expected: Grid,
    label: String,
    answer: Answer,
    blanks: Vec<(usize, usize)>,
    mistakes: Vec<Mistake>,
}

fn compared(task: &Task, options: &Options) -> Result<Compared, String> {
    match task.mode {
        TaskMode::Pose => {
            let target = target_matrix(&task.target)?;
            let result = options
                .result()
                .ok_or_else(|| "the lesson has no result".to_owned())?;
            Ok(Compared {
                expected: grid4(&target),
                label: "the model's matrix".into(),
                answer: exercise::answer_of(&grid4(&result)),
                blanks: Vec::new(),
                mistakes: pose_mistakes(&task.target, options.lesson),
            })
        }
        TaskMode::Entries => {
            let name = task.part_name(options);
            let part = options
                .lesson
                .spec()
                .parts(options)
                .into_iter()
                .find(|p| p.name == name)
                .ok_or_else(|| format!("the lesson has no part \"{name}\""))?;
            Ok(Compared {
                mistakes: entries_mistakes(options, &part),
                expected: part.grid,
                label: part.label.to_owned(),
                answer: options.answer,
                blanks: task.blanks.clone(),
            })
        }
    }
}

/// The entries a check looks at: the blanks, or every entry of the grid.
fn checked_entries(expected: &Grid, blanks: &[(usize, usize)]) -> Vec<(usize, usize)> {
    if blanks.is_empty() {
        expected
            .iter()
            .enumerate()
            .flat_map(|(i, row)| (0..row.len()).map(move |j| (i, j)))
            .collect()
    } else {
        blanks.to_vec()
    }
}

/// Entries as words: `row 0, column 3; row 1, column 3`.
pub fn entries_text(entries: &[(usize, usize)]) -> String {
    let mut parts: Vec<String> = entries
        .iter()
        .take(6)
        .map(|(i, j)| format!("row {i}, column {j}"))
        .collect();
    if entries.len() > 6 {
        parts.push(format!("and {} more", entries.len() - 6));
    }
    parts.join("; ")
}

/// Checks the task's answer (pose: the lesson's result; entries: the
/// `answer`) as the next attempt after `progress`, without changing anything.
pub fn check(task: &Task, options: &Options, progress: &Progress) -> Result<TaskCheck, String> {
    let c = compared(task, options)?;
    let checked = checked_entries(&c.expected, &c.blanks);
    let verdict = exercise::check(
        &exercise::Part {
            name: "answer",
            label: "answer",
            grid: c.expected.clone(),
        },
        &c.mistakes,
        &c.answer,
        &c.blanks,
        task.tolerance,
    );
    let attempts = progress.attempts.saturating_add(1);
    let total = checked.len().max(1);
    let (correct, wrong, mistake, cause, message) = match verdict {
        Verdict::Correct => {
            let what = match task.mode {
                TaskMode::Pose => "Right: the model is in the target pose.".to_owned(),
                TaskMode::Entries => format!("Right: that is {}.", c.label),
            };
            (true, Vec::new(), None, None, what)
        }
        Verdict::Incomplete { unfilled } => {
            let off = exercise::check(
                &exercise::Part {
                    name: "answer",
                    label: "answer",
                    grid: c.expected.clone(),
                },
                &[],
                &filled_with_nan(&c.answer, &unfilled),
                &c.blanks,
                task.tolerance,
            );
            let wrong = match off {
                Verdict::Wrong { wrong } => wrong,
                _ => unfilled.clone(),
            };
            let message = format!(
                "Fill in every blank: {} {} empty ({}).",
                unfilled.len(),
                if unfilled.len() == 1 { "is" } else { "are" },
                entries_text(&unfilled)
            );
            (false, wrong, None, Some("incomplete"), message)
        }
        Verdict::Mistake {
            id,
            kind,
            feedback,
            wrong,
        } => (
            false,
            wrong,
            kind.map(MistakeKind::id),
            Some(id),
            feedback.to_owned(),
        ),
        Verdict::Wrong { wrong } => {
            let message = match task.mode {
                TaskMode::Pose => format!(
                    "Not yet: the model's matrix differs from the target in {} of 16 entries \
                     ({}).",
                    wrong.len(),
                    entries_text(&wrong)
                ),
                TaskMode::Entries => format!(
                    "Not yet: {} of {} entries {} off by more than {} ({}).",
                    wrong.len(),
                    total,
                    if wrong.len() == 1 { "is" } else { "are" },
                    task.tolerance,
                    entries_text(&wrong)
                ),
            };
            (false, wrong, None, None, message)
        }
    };
    let wrong_checks = progress.wrong + u32::from(!correct);
    let shown = (wrong_checks as usize).min(task.hints.len());
    let score = if correct {
        1.0
    } else {
        (total - wrong.len().min(total)) as f64 / total as f64
    };
    Ok(TaskCheck {
        correct,
        score,
        attempts,
        wrong,
        mistake,
        cause,
        message,
        hints: task.hints.iter().take(shown).cloned().collect(),
        can_reveal: task.reveal && !correct && wrong_checks >= REVEAL_AFTER,
    })
}

/// The answer with NaN in the unfilled blanks (so they count as wrong).
fn filled_with_nan(answer: &Answer, unfilled: &[(usize, usize)]) -> Answer {
    let mut out = *answer;
    for &(i, j) in unfilled {
        if let Some(x) = out.get_mut(i).and_then(|r| r.get_mut(j)) {
            *x = Some(f64::NAN);
        }
    }
    out
}

/// The expected entries of an entries task (its solution), and the blanks
/// they fill.
pub fn solution(task: &Task, options: &Options) -> Result<(Grid, Vec<(usize, usize)>), String> {
    let c = compared(task, options)?;
    let blanks = checked_entries(&c.expected, &c.blanks);
    Ok((c.expected, blanks))
}

/// The pose a pose task asks for, for the 3D view's target outline.
pub fn target_pose(task: &Task) -> Option<DMat4> {
    match task.mode {
        TaskMode::Pose => target_matrix(&task.target).ok(),
        TaskMode::Entries => None,
    }
}

/// Reads the `answer` option: 4 rows of 4 entries, each a number, numeric
/// text (`"1/2"`, `"-sqrt(2)/2"`) or `null` for an unfilled blank; rows may
/// be shorter (a 3 × 3 or 3 × 1 part), the rest is unfilled.
pub fn answer_from_json(key: &str, value: &Value) -> Result<Answer, OptionError> {
    let expected = "at most 4 rows of at most 4 entries (numbers, or null where unfilled)";
    let value = json_of(key, value, "answer (4 rows of 4 entries)")?;
    let rows = match &value {
        Value::Array(rows) if rows.len() <= 4 => rows,
        other => return Err(must(key, "the answer", expected, other)),
    };
    let mut out: Answer = [[None; 4]; 4];
    for (i, row) in rows.iter().enumerate() {
        let items = match row {
            Value::Array(items) if items.len() <= 4 => items,
            other => return Err(must(key, "a row of the answer", expected, other)),
        };
        for (j, item) in items.iter().enumerate() {
            out[i][j] = match item {
                Value::Null => None,
                Value::String(s) if s.trim().is_empty() => None,
                other => Some(
                    json_number(key, other, "an entry")
                        .map_err(|e| err(key, format!("row {i}, column {j}: {}", e.message)))?,
                ),
            };
        }
    }
    Ok(out)
}

/// The `answer` as `state()` writes it: 4 rows of 4, `null` where unfilled.
pub fn answer_to_json(answer: &Answer) -> Value {
    json!(answer)
}

/// Reads the `progress` option (`{attempts, wrong, solved, revealed}`).
pub fn progress_from_json(key: &str, value: &Value) -> Result<Progress, OptionError> {
    let value = json_of(key, value, "progress (an object)")?;
    let map = object_of(
        key,
        "progress",
        "{\"attempts\": 1, \"wrong\": 1, \"solved\": false, \"revealed\": false}",
        &["attempts", "wrong", "solved", "revealed"],
        &value,
    )?;
    let count = |name: &str| -> Result<u32, OptionError> {
        map.get(name).map_or(Ok(0), |v| {
            v.as_u64()
                .and_then(|n| u32::try_from(n).ok())
                .ok_or_else(|| must(key, name, "a whole number ≥ 0", v))
        })
    };
    let flag = |name: &str| -> Result<bool, OptionError> {
        map.get(name).map_or(Ok(false), |v| {
            v.as_bool()
                .ok_or_else(|| must(key, name, "true or false", v))
        })
    };
    let p = Progress {
        attempts: count("attempts")?,
        wrong: count("wrong")?,
        solved: flag("solved")?,
        revealed: flag("revealed")?,
    };
    if p.wrong > p.attempts {
        return Err(err(key, "wrong cannot be more than attempts"));
    }
    Ok(p)
}

/// `progress` as `state()` writes it.
pub fn progress_to_json(p: &Progress) -> Value {
    json!({"attempts": p.attempts, "wrong": p.wrong, "solved": p.solved, "revealed": p.revealed})
}

/// Reads the `seed` option: a whole number from 0 to 2⁵³ − 1.
pub fn seed_from_json(key: &str, value: &Value) -> Result<u64, OptionError> {
    let bad = || {
        err(
            key,
            format!(
                "expected a whole number from 0 to {MAX_SEED}, got {}",
                describe(value)
            ),
        )
    };
    let n = match value {
        Value::Number(n) => n.as_u64().ok_or_else(bad)?,
        Value::String(s) => s.trim().parse::<u64>().map_err(|_| bad())?,
        _ => return Err(bad()),
    };
    if n > MAX_SEED {
        return Err(bad());
    }
    Ok(n)
}

/// Reads the `report_to` option: an origin, `scheme://host[:port]` with an
/// http or https scheme and nothing after it (a single `/` is dropped).
pub fn origin_from_json(key: &str, value: &Value) -> Result<String, OptionError> {
    let text = value.as_str().map(str::trim).unwrap_or_default();
    let rest = text
        .strip_prefix("https://")
        .or_else(|| text.strip_prefix("http://"))
        .unwrap_or_default();
    let host_port = rest.strip_suffix('/').unwrap_or(rest);
    // host or [v6], then an optional :port of digits.
    let (host, port) = match host_port.rfind(':') {
        Some(i) if !host_port[i..].contains(']') => (&host_port[..i], Some(&host_port[i + 1..])),
        _ => (host_port, None),
    };
    let host_ok = (host.starts_with('[') && host.ends_with(']') && host.len() > 2)
        || (!host.is_empty()
            && host
                .bytes()
                .all(|c| c.is_ascii_alphanumeric() || c == b'.' || c == b'-'));
    let port_ok = port.is_none_or(|p| p.parse::<u16>().is_ok());
    if !host_ok || !port_ok || text.len() > 300 {
        return Err(must(
            key,
            "report_to",
            "an origin such as https://lms.example.edu (http or https, a host, an optional \
             port; no path, query or *); this is not an origin",
            value,
        ));
    }
    let scheme_len = text.len() - rest.len();
    Ok(format!("{}{}", &text[..scheme_len], host_port).to_ascii_lowercase())
}

/// The keys a tour step's `set` may not hold.
const NOT_IN_TOUR: &[&str] = &["tour", "tour_step", "progress", "answer", "state"];

/// Reads the `tour` option: a list of `{caption, set}` (its text too); each
/// step's `set` is checked by applying it to `base`.
pub fn tour_from_json(
    key: &str,
    value: &Value,
    base: &Options,
) -> Result<Vec<TourStep>, OptionError> {
    let value = json_of(key, value, "tour (a list of steps)")?;
    let items = match &value {
        Value::Array(items) if items.len() <= MAX_TOUR_STEPS => items,
        other => {
            return Err(must(
                key,
                "a tour",
                "a list of at most 40 steps such as [{\"caption\": \"…\", \"set\": {\"angle\": \"90deg\"}}]",
                other,
            ));
        }
    };
    let n = items.len();
    let mut out = Vec::new();
    for (k, item) in items.iter().enumerate() {
        let at = |e: OptionError| err(key, format!("step {} of {n}: {}", k + 1, e.message));
        let map = object_of(
            key,
            "a step",
            "{\"caption\": …, \"set\": {…}}",
            &["caption", "set"],
            item,
        )
        .map_err(at)?;
        let caption = required(key, map, "caption", "(text)")
            .and_then(|c| plain_text(key, "the caption", c))
            .map_err(at)?;
        let set = match map.get("set") {
            None => Map::new(),
            Some(Value::Object(s)) => s.clone(),
            Some(other) => return Err(at(must(key, "\"set\"", "an object of options", other))),
        };
        if let Some(name) = set.keys().find(|n| NOT_IN_TOUR.contains(&n.as_str())) {
            return Err(at(err(
                key,
                format!("\"{name}\" cannot be set by a tour step"),
            )));
        }
        let mut probe = base.clone();
        probe
            .set_all(set.iter().map(|(k, v)| (k.as_str(), v)))
            .map_err(|e| at(err(key, e.to_string())))?;
        out.push(TourStep { caption, set });
    }
    Ok(out)
}

/// The tour as `state()` writes it.
pub fn tour_to_json(tour: &[TourStep]) -> Value {
    Value::Array(
        tour.iter()
            .map(|s| json!({"caption": s.caption, "set": Value::Object(s.set.clone())}))
            .collect(),
    )
}
