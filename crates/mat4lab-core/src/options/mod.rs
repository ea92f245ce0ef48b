//! The widget's options: one vocabulary, one code path for every way in.
//!
//! `data-*` attributes and `embed.html?…` query parameters arrive as strings;
//! `mount()` options and state files arrive as JSON values. Both go through
//! [`Options::set`], which takes a [`serde_json::Value`] (a string is parsed with
//! [`crate::parse`], a number or an array is taken as is), so every key has exactly
//! one parser and one validation. Each key is declared once, in [`table`]: its
//! name, lessons, value kind, label, help, parser and serializer.
//!
//! - [`table`]: the option keys.
//! - [`values`]: the value parsers the keys share.
//! - [`choices`]: theme, angle unit and panels.
//! - [`steps`]: the explore lesson's steps as JSON.
//! - [`query`]: query strings.

pub mod choices;
pub mod query;
pub mod steps;
pub mod table;
pub mod values;

use glam::{DMat4, DVec3};
use serde_json::{Map, Value};

use crate::basis::{BASIS_TOL, BasisError, BasisRotation, check_pair};
use crate::exercise::Answer;
use crate::pipeline::Step;
use crate::rodrigues::{RodriguesParts, UnitAxis};
use crate::rotation::EulerConvention;
use crate::task::{Progress, TaskCheck, TourStep};
use values::describe;

pub use crate::task::Task;

pub use crate::lessons::Lesson;
pub use choices::{AngleUnit, Panel, Theme};
pub use query::percent_decode;
pub use steps::{step_from_json, step_to_json};
pub use table::{HandledBy, KEYS, OptionKey, ValueKind, key_lessons};

/// A rejected option: which key, and what was wrong and expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("option '{key}': {message}")]
pub struct OptionError {
    /// The key as given (truncated if very long).
    pub key: String,
    /// What was wrong, and what was expected.
    pub message: String,
}

impl OptionError {
    fn new(key: &str, message: impl Into<String>) -> Self {
        Self {
            key: short(key, 40),
            message: message.into(),
        }
    }
}

/// The order keys given together are applied in (a stable sort keeps the
/// given order within a rank): the lesson first, as it decides which keys
/// apply; the Euler order before the angles read in it; a quaternion last, as
/// it overwrites the lesson's inputs.
///
/// A task's seed, then the task (which draws its random values), come before
/// the lesson's inputs, so that values given beside them (a share link's)
/// win over the draws; the answer and progress after the task (which resets
/// them); a tour, then its step, last, as a step applies options of its own.
fn apply_rank(key: &str) -> u8 {
    match key {
        "lesson" => 0,
        "euler_order" => 1,
        "seed" => 2,
        "task" => 3,
        "quaternion" => 5,
        "answer" => 6,
        "progress" => 7,
        "tour" => 8,
        "tour_step" => 9,
        _ => 4,
    }
}

/// Sorts pairs by [`apply_rank`], keeping the given order within a rank.
fn sort_by_rank(pairs: &mut [(&str, &Value)]) {
    pairs.sort_by_key(|(k, _)| apply_rank(k));
}

/// Shortens text for an error message, so a huge pasted value cannot flood the UI.
pub fn short(text: &str, max_chars: usize) -> String {
    if text.chars().count() <= max_chars {
        return text.to_owned();
    }
    let head: String = text.chars().take(max_chars).collect();
    format!("{head}…")
}

/// The options of one widget: what an author sets and what `state()` reports.
///
/// Values are stored as given (the axis is not normalized here, so a state
/// round-trips exactly); derived values come from the core's constructions.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Which lesson is shown.
    pub lesson: Lesson,
    /// The rotation axis as given (non-zero, finite).
    pub axis: DVec3,
    /// The rotation angle in radians (finite).
    pub angle_rad: f64,
    /// The translation `t`.
    pub translation: DVec3,
    /// `M` of the multiply lesson, by rows.
    pub m: [[f64; 4]; 4],
    /// `N` of the multiply lesson, by rows.
    pub n: [[f64; 4]; 4],
    /// `v` of the multiply lesson.
    pub vector: [f64; 4],
    /// `u` of the basis lesson.
    pub u: DVec3,
    /// `v` of the basis lesson.
    pub v: DVec3,
    /// `a` of the basis lesson.
    pub a: DVec3,
    /// `b` of the basis lesson.
    pub b: DVec3,
    /// The explore lesson's steps in time order (each validated when set: it
    /// has a matrix, so an `inverse` is of an invertible step).
    pub steps: Vec<Step>,
    /// Light, dark or auto.
    pub theme: Theme,
    /// The unit angles are shown in (`angle_unit`; typed input takes both).
    pub angle_unit: AngleUnit,
    /// Whether the model animates.
    pub animate: bool,
    /// Whether the web shell shows the inputs and results as text in place
    /// of the 3D widget (`text_view`).
    pub text_view: bool,
    /// Whether the student may edit values.
    pub editable: bool,
    /// Which panels are shown.
    pub panels: Vec<Panel>,
    /// The size of the text, a factor of the normal one (`text_scale`).
    pub text_scale: f64,
    /// The Euler convention angles are read and shown in (`euler_order`).
    pub euler_order: EulerConvention,
    /// The Euler lesson's angles in radians, in the order of `euler_order`.
    pub euler_rad: [f64; 3],
    /// The task the author poses (`task`), if any.
    pub task: Option<Task>,
    /// The student's answer of an entries task (`answer`).
    pub answer: Answer,
    /// The seed of a task's random values (`seed`; none: 0).
    pub seed: Option<u64>,
    /// The student's progress on the task (`progress`).
    pub progress: Progress,
    /// The origin `embed.html` reports checks to (`report_to`).
    pub report_to: Option<String>,
    /// The author's tour (`tour`), empty for none.
    pub tour: Vec<TourStep>,
    /// The tour step shown (`tour_step`).
    pub tour_step: usize,
    /// The options a tour's steps are applied on top of: those when the tour
    /// was set (not in `state()`).
    pub tour_base: Option<Box<Options>>,
    /// The author's text in place of the lesson's (`caption`).
    pub caption: Option<String>,
    /// The last check of the task, for the feedback shown (not in `state()`).
    pub last_check: Option<TaskCheck>,
}

impl Default for Options {
    fn default() -> Self {
        let identity = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        Self {
            lesson: Lesson::AxisAngle,
            axis: DVec3::new(0.0, 0.0, 1.0),
            angle_rad: std::f64::consts::FRAC_PI_6,
            translation: DVec3::new(1.0, 0.5, 0.0),
            m: identity,
            n: identity,
            vector: [1.0, 0.0, 0.0, 1.0],
            u: DVec3::X,
            v: DVec3::Y,
            a: DVec3::Y,
            b: DVec3::Z,
            steps: Vec::new(),
            theme: Theme::Auto,
            angle_unit: AngleUnit::Deg,
            animate: true,
            text_view: false,
            editable: true,
            panels: Panel::ALL.to_vec(),
            text_scale: 1.0,
            euler_order: EulerConvention::default(),
            euler_rad: [30f64.to_radians(), 20f64.to_radians(), 10f64.to_radians()],
            task: None,
            answer: [[None; 4]; 4],
            seed: None,
            progress: Progress::default(),
            report_to: None,
            tour: Vec::new(),
            tour_step: 0,
            tour_base: None,
            caption: None,
            last_check: None,
        }
    }
}

impl Options {
    /// Sets one option from a JSON value (a string is parsed as typed text).
    ///
    /// On error nothing changes. A key that exists but does not apply to the
    /// current lesson is an error too, so a typo in the lesson is not silent.
    ///
    /// ```
    /// use mat4lab_core::options::Options;
    /// use serde_json::json;
    /// let mut o = Options::default();
    /// o.set("angle", &json!("45deg")).unwrap();
    /// assert!((o.angle_rad - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    /// let err = o.set("angle", &json!("45 furlongs")).unwrap_err();
    /// assert_eq!(err.key, "angle");
    /// assert!((o.angle_rad - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    /// ```
    ///
    /// Setting one of `u`, `v`, `a`, `b` checks it against the other vector of
    /// its pair (unit length and perpendicular within [`BASIS_TOL`]); to change
    /// both vectors of a pair, use [`Options::set_all`], which checks the pair
    /// once at the end.
    pub fn set(&mut self, key: &str, value: &Value) -> Result<(), OptionError> {
        let mut next = self.clone();
        next.set_alone(key, value)?;
        next.validate_basis(&[key])?;
        next.validate_finite(&[key])?;
        next.validate_task(&[key])?;
        *self = next;
        Ok(())
    }

    /// Sets one key alone: checks its value and that it applies to the
    /// lesson, but not the checks across keys (the basis pairs, finiteness),
    /// which [`Options::set`] and [`Options::set_all`] make once at the end.
    fn set_alone(&mut self, key: &str, value: &Value) -> Result<(), OptionError> {
        let Some(spec) = table::key(key) else {
            // Found by the fuzzer: `?=x` or `{"": …}` gave `option '': …`,
            // which names nothing; say that the name is empty.
            let name = if key.is_empty() { "(empty name)" } else { key };
            return Err(OptionError::new(
                name,
                format!("unknown option; known options are {}", KEYS.join(", ")),
            ));
        };
        let mut next = self.clone();
        spec.set_value(&mut next, value)?;
        if !spec.applies_to(next.lesson) {
            return Err(OptionError::new(
                key,
                format!(
                    "does not apply to the lesson {}; it is used by {}",
                    next.lesson.id(),
                    spec.lessons_text()
                ),
            ));
        }
        *self = next;
        Ok(())
    }

    /// Applies several options at once, `lesson` first; on any error nothing
    /// changes (used by `set()` in the JS API and by state files).
    pub fn set_all<'a>(
        &mut self,
        pairs: impl IntoIterator<Item = (&'a str, &'a Value)>,
    ) -> Result<(), OptionError> {
        // One body for every caller's iterator: generic, it was a copy
        // (with its own sort) per call site in the wasm.
        self.set_pairs(pairs.into_iter().collect())
    }

    /// [`Options::set_all`] on collected pairs.
    fn set_pairs(&mut self, mut pairs: Vec<(&str, &Value)>) -> Result<(), OptionError> {
        sort_by_rank(&mut pairs);
        let mut next = self.clone();
        for (key, value) in &pairs {
            next.set_alone(key, value)?;
        }
        // The basis pairs are checked as wholes, so u and v may change together.
        let keys: Vec<&str> = pairs.iter().map(|(k, _)| *k).collect();
        next.validate_basis(&keys)?;
        next.validate_finite(&keys)?;
        next.validate_task(&keys)?;
        *self = next;
        Ok(())
    }

    /// Checks that the task (if any) still fits the lesson when the lesson or
    /// the task changed: its part exists, its target can be reached.
    fn validate_task(&self, changed: &[&str]) -> Result<(), OptionError> {
        let Some(task) = &self.task else {
            return Ok(());
        };
        if !changed
            .iter()
            .any(|k| *k == "lesson" || *k == "euler_order")
        {
            return Ok(());
        }
        task.validate("lesson", self).map_err(|e| {
            OptionError::new(
                "lesson",
                format!(
                    "the task does not fit the lesson {}: {}; clear the task (task: null) first",
                    self.lesson.id(),
                    e.message
                ),
            )
        })
    }

    /// Checks the task's answer as the next attempt (the Check button and
    /// `check()`): counts it in `progress`, keeps the result for the
    /// feedback, and returns it. Without a task, an error naming `task`.
    pub fn check_task(&mut self) -> Result<TaskCheck, OptionError> {
        let Some(task) = &self.task else {
            return Err(OptionError::new(
                "task",
                "no task is set: set the option task to pose one",
            ));
        };
        let result = crate::task::check(task, self, &self.progress)
            .map_err(|m| OptionError::new("task", m))?;
        self.progress.attempts = result.attempts;
        if result.correct {
            self.progress.solved = true;
        } else {
            self.progress.wrong = self.progress.wrong.saturating_add(1);
        }
        self.last_check = Some(result.clone());
        Ok(result)
    }

    /// Shows the solution ("Show solution"): an entries task's blanks are
    /// filled in with the expected entries; a pose task's lesson inputs are
    /// set to reach the target. Only where the task allows it (`reveal`)
    /// and after [`crate::task::REVEAL_AFTER`] wrong checks.
    pub fn reveal_solution(&mut self) -> Result<(), OptionError> {
        let Some(task) = self.task.clone() else {
            return Err(OptionError::new("task", "no task is set"));
        };
        if !task.reveal {
            return Err(OptionError::new(
                "task",
                "this task does not offer its solution (reveal is not true)",
            ));
        }
        if self.progress.wrong < crate::task::REVEAL_AFTER {
            return Err(OptionError::new(
                "task",
                format!(
                    "the solution is offered after {} wrong checks; {} so far",
                    crate::task::REVEAL_AFTER,
                    self.progress.wrong
                ),
            ));
        }
        let mut next = self.clone();
        match task.mode {
            crate::task::TaskMode::Entries => {
                let (grid, blanks) =
                    crate::task::solution(&task, self).map_err(|m| OptionError::new("task", m))?;
                for (i, j) in blanks {
                    if let (Some(x), Some(slot)) = (
                        grid.get(i).and_then(|r| r.get(j)),
                        next.answer.get_mut(i).and_then(|r| r.get_mut(j)),
                    ) {
                        *slot = Some(*x);
                    }
                }
            }
            crate::task::TaskMode::Pose => {
                let target = crate::task::target_matrix(&task.target)
                    .map_err(|m| OptionError::new("task", m))?;
                crate::task::solve_pose(&mut next, &target)
                    .map_err(|m| OptionError::new("task", m))?;
            }
        }
        next.progress.revealed = true;
        next.last_check = None;
        *self = next;
        Ok(())
    }

    /// Starts the task again: no attempts, no answer, no feedback.
    pub fn reset_task(&mut self) {
        self.progress = Progress::default();
        self.answer = [[None; 4]; 4];
        self.last_check = None;
    }

    /// The text shown in place of the lesson's: the tour step's caption, else
    /// the author's `caption`.
    pub fn caption_text(&self) -> Option<&str> {
        self.tour
            .get(self.tour_step)
            .map(|s| s.caption.as_str())
            .or(self.caption.as_deref())
    }

    /// Whether the lesson's inputs are fixed: an entries task is open (the
    /// author's values are the problem).
    pub fn inputs_locked(&self) -> bool {
        self.task
            .as_ref()
            .is_some_and(|t| t.mode == crate::task::TaskMode::Entries)
    }

    /// Whether the lesson's results are hidden from the student: an entries
    /// task is open and neither solved nor its solution shown (the matrices
    /// and checks would give the answer away). The UI and the accessible
    /// mirror both hide them then.
    pub fn hides_results(&self) -> bool {
        self.inputs_locked() && !self.progress.solved && !self.progress.revealed
    }

    /// The seed a task draws with (0 when none is set).
    pub fn seed_or_default(&self) -> u64 {
        self.seed.unwrap_or(0)
    }

    /// Whether a task draws random values without a seed: a shell then picks
    /// one (so each student gets a problem of their own, kept in `state()`).
    pub fn needs_seed(&self) -> bool {
        self.seed.is_none() && self.task.as_ref().is_some_and(|t| !t.random.is_empty())
    }

    /// Sets the task's random values from the seed (after `task` or `seed`).
    pub(crate) fn apply_draws(&mut self) -> Result<(), OptionError> {
        let Some(task) = &self.task else {
            return Ok(());
        };
        let seed = self.seed_or_default();
        let draws = task.draws(seed);
        if draws.is_empty() {
            return Ok(());
        }
        self.set_all(draws.iter().map(|(k, v)| (k.as_str(), v)))
            .map_err(|e| {
                OptionError::new(
                    "task",
                    format!("the random values drawn with seed {seed} do not fit: {e}"),
                )
            })
    }

    /// Shows tour step `k`: the options the tour was set on, with the step's
    /// `set` on top (the tour itself kept).
    pub(crate) fn go_to_tour_step(&mut self, key: &str, k: usize) -> Result<(), OptionError> {
        let n = self.tour.len();
        let Some(step) = self.tour.get(k) else {
            return Err(OptionError::new(
                key,
                if n == 0 {
                    "no tour is set: set the option tour first".to_owned()
                } else {
                    format!("expected a step from 0 to {}, got {k}", n - 1)
                },
            ));
        };
        let base = self
            .tour_base
            .clone()
            .unwrap_or_else(|| Box::new(self.clone()));
        let mut next = (*base).clone();
        next.set_all(step.set.iter().map(|(k, v)| (k.as_str(), v)))
            .map_err(|e| OptionError::new(key, format!("step {k}: {e}")))?;
        next.tour = self.tour.clone();
        next.tour_step = k;
        next.tour_base = Some(base);
        *self = next;
        Ok(())
    }

    /// Checks the basis pairs touched by `changed` keys: each vector of length
    /// 1 and the two perpendicular, within [`BASIS_TOL`] (tutorial section 4).
    ///
    /// The error's key is the vector at fault; for a pair that is not
    /// perpendicular, the one vector that changed, or `"u, v"` (`"a, b"`) when
    /// both did.
    fn validate_basis(&self, changed: &[&str]) -> Result<(), OptionError> {
        for (first, second, x, y) in [("u", "v", self.u, self.v), ("a", "b", self.a, self.b)] {
            let (c1, c2) = (changed.contains(&first), changed.contains(&second));
            if !c1 && !c2 {
                continue;
            }
            if let Err(e) = check_pair((first, x), (second, y), BASIS_TOL) {
                let key = match &e {
                    BasisError::NotPerpendicular { .. } if c1 && c2 => format!("{first}, {second}"),
                    BasisError::NotPerpendicular { .. } if c1 => first.to_owned(),
                    BasisError::NotPerpendicular { .. } => second.to_owned(),
                    other => other.names().first().copied().unwrap_or(first).to_owned(),
                };
                return Err(OptionError::new(&key, e.to_string()));
            }
        }
        Ok(())
    }

    /// Checks that the lesson's result (and, for `multiply`, every product the
    /// lesson shows) is finite: each entry may be as large as f64 allows, but
    /// a product of two 1e200 entries is not a number the lesson can show.
    ///
    /// The error names the changed keys of the current lesson, or `lesson`.
    fn validate_finite(&self, changed: &[&str]) -> Result<(), OptionError> {
        let spec = self.lesson.spec();
        let finite = spec.all_finite(self);
        if finite {
            return Ok(());
        }
        let lesson = self.lesson;
        let keys: Vec<&str> = changed
            .iter()
            .copied()
            .filter(|k| key_lessons(k).is_some_and(|ls| ls.contains(&lesson)))
            .collect();
        let key = if keys.is_empty() {
            "lesson".to_owned()
        } else {
            keys.join(", ")
        };
        let what = spec.overflow_subject();
        Err(OptionError::new(
            &key,
            format!(
                "with this value {what} overflows (an entry beyond ±1.8e308, the largest f64); use smaller numbers"
            ),
        ))
    }

    /// Builds options for a new widget: every good option is applied, each bad
    /// one keeps its default and is reported (used by `mount()`, the auto-mount,
    /// `embed.html` and the desktop command line).
    pub fn lenient<'a>(
        pairs: impl IntoIterator<Item = (&'a str, &'a Value)>,
    ) -> (Self, Vec<OptionError>) {
        Self::lenient_pairs(pairs.into_iter().collect())
    }

    /// [`Options::lenient`] on collected pairs (one body for every caller).
    fn lenient_pairs(mut pairs: Vec<(&str, &Value)>) -> (Self, Vec<OptionError>) {
        sort_by_rank(&mut pairs);
        let mut options = Self::default();
        let mut errors = Vec::new();
        let mut basis_pairs = Vec::new();
        for (key, value) in pairs {
            if BASIS_KEYS.contains(&key) {
                basis_pairs.push((key, value));
            } else if let Err(e) = options.set(key, value) {
                errors.push(e);
            }
        }
        // One vector of a pair alone can be invalid until the other arrives, so
        // the basis keys are applied per pair, as a whole: first drop the values
        // that are bad by themselves, then set what is left of each pair at once.
        let mut good = Vec::new();
        for (key, value) in basis_pairs {
            let mut probe = options.clone();
            match probe.set_alone(key, value) {
                Ok(()) => good.push((key, value)),
                Err(e) => errors.push(e),
            }
        }
        for pair in [["u", "v"], ["a", "b"]] {
            let group: Vec<(&str, &Value)> = good
                .iter()
                .filter(|(k, _)| pair.contains(k))
                .copied()
                .collect();
            if !group.is_empty()
                && let Err(e) = options.set_all(group)
            {
                errors.push(e);
            }
        }
        (options, errors)
    }

    /// Parses a JSON object of options strictly (a state file, `set()`).
    pub fn from_json(text: &str) -> Result<Self, OptionError> {
        let value: Value = serde_json::from_str(text)
            .map_err(|e| OptionError::new("(state)", format!("not valid JSON: {e}")))?;
        let Value::Object(map) = value else {
            return Err(OptionError::new(
                "(state)",
                format!(
                    "expected a JSON object of options, got {}",
                    describe(&value)
                ),
            ));
        };
        let mut o = Self::default();
        o.set_all(map.iter().map(|(k, v)| (k.as_str(), v)))?;
        Ok(o)
    }

    /// The options that reproduce this view exactly, as JSON (`state()`).
    ///
    /// Numbers are written so that they parse back to the same bits.
    pub fn to_json(&self) -> Value {
        let mut map = Map::new();
        for key in table::OPTION_KEYS {
            if key.applies_to(self.lesson)
                && let Some(value) = key.value_of(self)
                && !value.is_null()
            {
                map.insert(key.name.into(), value);
            }
        }
        Value::Object(map)
    }

    /// Rodrigues' parts for the current axis and angle.
    pub fn rodrigues(&self) -> Option<RodriguesParts> {
        let axis = UnitAxis::new(self.axis).ok()?;
        RodriguesParts::new(axis, self.angle_rad).ok()
    }

    /// `T M` of the homogeneous and inverse lessons: rotation by the axis and
    /// angle (section 5), then translation (section 2).
    pub fn world_from_model(&self) -> Option<DMat4> {
        let r = self.rodrigues()?;
        Some(crate::homogeneous::world_from_model(&r.m, self.translation))
    }

    /// `M = S Rᵀ` of the basis lesson (section 4).
    pub fn basis(&self) -> Option<BasisRotation> {
        BasisRotation::new(self.u, self.v, self.a, self.b).ok()
    }

    /// The lesson's result matrix ([`crate::lessons::LessonSpec::result`]): `multiply` M·N;
    /// `homogeneous` T·M; `inverse` (TM)⁻¹ of that T·M; `basis` S Rᵀ
    /// homogenized; `axis-angle` Rodrigues' M homogenized; `explore` the
    /// composite Sn ⋯ S1.
    ///
    /// `None` only if the options break their own invariants (they are
    /// validated when set, so this does not happen through [`Options::set`]).
    ///
    /// ```
    /// use mat4lab_core::options::Options;
    /// use mat4lab_core::{assert_approx_eq, DMat4};
    /// use serde_json::json;
    /// let mut o = Options::default();
    /// o.set_all([("lesson", &json!("inverse")), ("translation", &json!("1 2 3"))]).unwrap();
    /// let inv = o.result().unwrap();
    /// assert_approx_eq!(o.world_from_model().unwrap() * inv, DMat4::IDENTITY);
    /// ```
    pub fn result(&self) -> Option<DMat4> {
        self.lesson.spec().result(self)
    }

    /// The rotation block of the lesson's result in every form, Euler angles
    /// in `euler_order` (what `rotation()` reports); `None` without a
    /// result, an error saying what the block does when it is no rotation.
    pub fn rotation_forms(
        &self,
    ) -> Option<Result<crate::rotation::RotationForms, crate::rotation::NotRotation>> {
        self.result()
            .map(|m| crate::rotation::rotation_forms(&m, self.euler_order))
    }

    /// The lesson's result matrix, as `matrix()` reports it (rows: `[i][j]` is
    /// `M_ij`); see [`Options::result`].
    pub fn result_rows(&self) -> Option<[[f64; 4]; 4]> {
        self.result().map(|m| crate::rows(&m))
    }

    /// Parses `key=value` pairs of a query string (`embed.html?…`), decoding
    /// percent-escapes and `+`; the values are then set as text.
    pub fn pairs_from_query(query: &str) -> Vec<(String, Value)> {
        query
            .trim_start_matches('?')
            .split('&')
            .filter(|s| !s.is_empty())
            .map(|pair| {
                let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
                (percent_decode(k), Value::String(percent_decode(v)))
            })
            .collect()
    }
}

/// The basis lesson's keys, validated in pairs (`u, v` and `a, b`).
const BASIS_KEYS: [&str; 4] = ["u", "v", "a", "b"];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx_eq;
    use crate::pipeline::{MAX_STEP_DEPTH, MAX_STEPS};
    use serde_json::json;

    #[test]
    fn text_and_json_take_the_same_path() {
        let mut a = Options::default();
        a.set("axis", &json!("0,0,1")).unwrap();
        let mut b = Options::default();
        b.set("axis", &json!([0, 0, 1])).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn bad_options_name_the_key_and_change_nothing() {
        let mut o = Options::default();
        let before = o.clone();
        for (key, value) in [
            ("axis", json!("0 0 0")),
            ("axis", json!([1, 2])),
            ("axis", json!("NaN 0 1")),
            ("angle", json!("")),
            ("angle", json!(true)),
            ("lesson", json!("trig")),
            ("colour", json!("red")),
            ("theme", json!("<b>x</b>")),
            ("translation", json!("1 2 3")),
        ] {
            let e = o.set(key, &value).unwrap_err();
            assert_eq!(e.key, key, "{e}");
            assert_eq!(o, before);
        }
    }

    #[test]
    fn angle_unit_is_parsed_reported_and_checked() {
        let mut o = Options::default();
        assert_eq!(o.angle_unit, AngleUnit::Deg);
        assert_eq!(o.to_json()["angle_unit"], json!("deg"));
        o.set("angle_unit", &json!("rad")).unwrap();
        assert_eq!(o.angle_unit, AngleUnit::Rad);
        // The display unit changes nothing else, and the state carries it.
        assert_eq!(
            o.angle_rad.to_bits(),
            Options::default().angle_rad.to_bits()
        );
        let back = Options::from_json(&o.to_json().to_string()).unwrap();
        assert_eq!(back.angle_unit, AngleUnit::Rad);
        // Text from data-* or a query string, with stray spaces, works too.
        let pairs = Options::pairs_from_query("angle_unit=+deg+");
        let (q, errors) = Options::lenient(pairs.iter().map(|(k, v)| (k.as_str(), v)));
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(q.angle_unit, AngleUnit::Deg);
        let before = o.clone();
        for bad in [json!("degrees"), json!("°"), json!(1), json!(null)] {
            let e = o.set("angle_unit", &bad).unwrap_err();
            assert_eq!(e.key, "angle_unit");
            assert!(
                e.message.contains("deg") && e.message.contains("rad"),
                "{e}"
            );
            assert_eq!(o, before);
        }
        let e = o.set("angle_unit", &json!("grad")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "option 'angle_unit': expected deg (degrees) or rad (radians), got \"grad\""
        );
        // It applies to every lesson.
        o.set("lesson", &json!("explore")).unwrap();
        o.set("angle_unit", &json!("deg")).unwrap();
        assert!(KEYS.contains(&"angle_unit"));
    }

    #[test]
    fn state_round_trips_bit_for_bit() {
        let mut o = Options::default();
        o.set("axis", &json!([0.1, 0.7, -0.3])).unwrap();
        o.set("angle", &json!("1/3")).unwrap();
        let text = o.to_json().to_string();
        let back = Options::from_json(&text).unwrap();
        assert_eq!(back, o);
        assert_eq!(back.angle_rad.to_bits(), o.angle_rad.to_bits());
    }

    #[test]
    fn query_strings() {
        let pairs = Options::pairs_from_query("?lesson=axis-angle&axis=0,0,1&angle=30deg");
        let (o, errors) = Options::lenient(pairs.iter().map(|(k, v)| (k.as_str(), v)));
        assert!(errors.is_empty(), "{errors:?}");
        assert_approx_eq!(o.angle_rad, std::f64::consts::FRAC_PI_6);
        assert_eq!(percent_decode("30%C2%B0"), "30°");
        assert_eq!(percent_decode("0+0+1"), "0 0 1");
        assert_eq!(percent_decode("%zz%"), "%zz%");
    }

    #[test]
    fn lenient_keeps_defaults_for_bad_options() {
        let bad = json!("zero");
        let good = json!("45deg");
        let (o, errors) = Options::lenient([("axis", &bad), ("angle", &good)]);
        assert_eq!(errors.len(), 1);
        assert_eq!(errors[0].key, "axis");
        assert_eq!(o.axis, Options::default().axis);
        assert_approx_eq!(o.angle_rad, std::f64::consts::FRAC_PI_4);
    }

    fn basis_options() -> Options {
        let mut o = Options::default();
        o.set("lesson", &json!("basis")).unwrap();
        o
    }

    #[test]
    fn basis_pairs_are_checked_as_wholes() {
        let mut o = basis_options();
        // Swapping u and v one key at a time passes through u = v: rejected …
        let e = o.set("u", &json!("0 1 0")).unwrap_err();
        assert_eq!(e.key, "u");
        assert!(
            e.message.contains("not perpendicular") && e.message.contains("1.000e0"),
            "{e}"
        );
        assert_eq!(o, basis_options());
        // … but together in one set_all it is fine.
        let (y, x) = (json!("0 1 0"), json!([1, 0, 0]));
        o.set_all([("u", &y), ("v", &x)]).unwrap();
        assert_eq!((o.u, o.v), (DVec3::Y, DVec3::X));
        // A bad pair set together names both keys.
        let e = o.set_all([("a", &x), ("b", &x)]).unwrap_err();
        assert_eq!(e.key, "a, b");
        let e = o.set("b", &json!("0 0 2")).unwrap_err();
        assert_eq!(e.key, "b");
        assert!(e.message.contains("length 2"), "{e}");
        // Lenient (query strings) also applies a pair as a whole.
        let pairs = Options::pairs_from_query("lesson=basis&u=0,1,0&v=1,0,0&a=0,0,3");
        let (o, errors) = Options::lenient(pairs.iter().map(|(k, v)| (k.as_str(), v)));
        assert_eq!((o.u, o.v), (DVec3::Y, DVec3::X));
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert_eq!(errors[0].key, "a");
        assert_eq!(o.a, Options::default().a);
        assert_approx_eq!(
            o.result().unwrap() * glam::DVec4::Y,
            glam::DVec4::new(0.0, 1.0, 0.0, 0.0)
        );
    }

    #[test]
    fn every_lesson_has_a_result() {
        for lesson in Lesson::ALL {
            let mut o = Options::default();
            o.set("lesson", &json!(lesson.id())).unwrap();
            assert!(o.result_rows().is_some(), "{lesson:?}");
        }
        let mut o = Options::default();
        o.set_all([
            ("lesson", &json!("homogeneous")),
            ("axis", &json!("0 0 1")),
            ("angle", &json!("90deg")),
            ("translation", &json!("1 2 3")),
        ])
        .unwrap();
        let tm = o.result_rows().unwrap();
        assert_approx_eq!(
            tm,
            [
                [0.0, -1.0, 0.0, 1.0],
                [1.0, 0.0, 0.0, 2.0],
                [0.0, 0.0, 1.0, 3.0],
                [0.0, 0.0, 0.0, 1.0]
            ]
        );
        o.set("lesson", &json!("inverse")).unwrap();
        let inv = crate::from_rows(o.result_rows().unwrap());
        assert_approx_eq!(crate::from_rows(tm) * inv, DMat4::IDENTITY);
        let mut o = Options::default();
        let m = json!("1 2 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1");
        let n = json!("1 0 0 0; 3 1 0 0; 0 0 1 0; 0 0 0 1");
        o.set_all([("lesson", &json!("multiply")), ("m", &m), ("n", &n)])
            .unwrap();
        assert_approx_eq!(o.result_rows().unwrap()[0][0], 7.0);
    }

    #[test]
    fn steps_are_typed_validated_and_round_trip() {
        let steps = json!([
            {"kind": "axis-angle", "axis": "0 0 2", "angle": "30deg"},
            {"kind": "translate", "translation": [1, 2, 3]},
            {"kind": "basis", "u": "1 0 0", "v": "0 1 0", "a": "0 1 0", "b": "0 0 1"},
            {"kind": "matrix", "m": "2 0 0 0; 0 2 0 0; 0 0 2 0; 0 0 0 1"},
            {"kind": "inverse", "of": {"kind": "translate", "translation": "0.1 0 0"}}
        ]);
        let mut o = Options::default();
        o.set_all([("lesson", &json!("explore")), ("steps", &steps)])
            .unwrap();
        assert_eq!(o.steps.len(), 5);
        assert!(matches!(o.steps[4], Step::Inverse { .. }));
        let back = Options::from_json(&o.to_json().to_string()).unwrap();
        assert_eq!(back, o);
        assert_eq!(back.to_json(), o.to_json());
        assert_approx_eq!(
            o.result().unwrap(),
            crate::pipeline::composite(&o.steps).unwrap()
        );
        // As text too (data-steps, query strings).
        let mut p = o.clone();
        p.set("steps", &json!(steps.to_string())).unwrap();
        assert_eq!(p, o);

        let before = o.clone();
        for (bad, needle) in [
            (
                json!([{"kind": "inverse", "of": {"kind": "matrix", "m": [[1,1,1,1],[1,1,1,1],[0,0,1,0],[0,0,0,1]]}}]),
                "step 1 of 1 (inverse)",
            ),
            (
                json!([{"kind": "translate", "translation": [0, 0, 0]}, {"kind": "axis-angle", "axis": "0 0 0", "angle": 1}]),
                "step 2 of 2 (axis-angle)",
            ),
            (json!([{"kind": "shear"}]), "unknown step kind"),
            (
                json!([{"kind": "translate", "t": [1, 0, 0]}]),
                "no field \"t\"",
            ),
            (json!([{"kind": "translate"}]), "needs \"translation\""),
            (
                json!([{"kind": "basis", "u": "1 0 0", "v": "1 0 0", "a": "0 1 0", "b": "0 0 1"}]),
                "not perpendicular",
            ),
            (
                json!([{"kind": "axis-angle", "axis": "0 0 1", "angle": "1 furlong"}]),
                "angle:",
            ),
            (json!({"kind": "translate"}), "expected a list"),
            (json!("[1,"), "JSON"),
            (
                Value::Array(vec![
                    json!({"kind": "translate", "translation": [1, 0, 0]});
                    MAX_STEPS + 1
                ]),
                "at most",
            ),
        ] {
            let e = o.set("steps", &bad).unwrap_err();
            assert_eq!(e.key, "steps");
            assert!(e.message.contains(needle), "{needle}: {e}");
            assert_eq!(o, before);
        }
        let mut deep = json!({"kind": "translate", "translation": [1, 0, 0]});
        for _ in 0..=MAX_STEP_DEPTH + 1 {
            deep = json!({"kind": "inverse", "of": deep});
        }
        let e = o.set("steps", &json!([deep])).unwrap_err();
        assert!(e.message.contains("nested"), "{e}");
    }
}
