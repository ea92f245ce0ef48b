//! The widget's options: one vocabulary, one code path for every way in.
//!
//! `data-*` attributes and `embed.html?…` query parameters arrive as strings;
//! `mount()` options and state files arrive as JSON values. Both go through
//! [`Options::set`], which takes a [`serde_json::Value`] (a string is parsed with
//! [`crate::parse`], a number or an array is taken as is), so every key has exactly
//! one parser and one validation.

use glam::{DMat4, DVec3};
use serde_json::{Map, Value, json};

use crate::basis::{BASIS_TOL, BasisError, BasisRotation, check_pair};
use crate::parse::{self, ParseError};
use crate::pipeline::{MAX_STEP_DEPTH, MAX_STEPS, Step};
use crate::rodrigues::{RodriguesParts, UnitAxis};

/// A lesson of the widget, one per section of the tutorial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Lesson {
    /// Section 1: M v and M N.
    Multiply,
    /// Section 2: homogeneous coordinates, T M.
    Homogeneous,
    /// Section 3: (TM)⁻¹ = Mᵀ T⁻¹.
    Inverse,
    /// Section 4: M = S Rᵀ from two orthonormal pairs.
    Basis,
    /// Section 5: Rodrigues' formula.
    #[default]
    AxisAngle,
    /// All sections: a pipeline of steps.
    Explore,
}

impl Lesson {
    /// Every lesson, in the order of the tutorial.
    pub const ALL: [Lesson; 6] = [
        Lesson::Multiply,
        Lesson::Homogeneous,
        Lesson::Inverse,
        Lesson::Basis,
        Lesson::AxisAngle,
        Lesson::Explore,
    ];

    /// The id used in options (`"axis-angle"`).
    pub fn id(self) -> &'static str {
        match self {
            Lesson::Multiply => "multiply",
            Lesson::Homogeneous => "homogeneous",
            Lesson::Inverse => "inverse",
            Lesson::Basis => "basis",
            Lesson::AxisAngle => "axis-angle",
            Lesson::Explore => "explore",
        }
    }

    /// The title shown in the lesson picker.
    pub fn title(self) -> &'static str {
        match self {
            Lesson::Multiply => "Multiplication",
            Lesson::Homogeneous => "Homogeneous coordinates",
            Lesson::Inverse => "Inverses",
            Lesson::Basis => "Orthonormal basis",
            Lesson::AxisAngle => "Angle and axis",
            Lesson::Explore => "Explore",
        }
    }

    /// Parses a lesson id.
    ///
    /// ```
    /// use mat4lab_core::options::Lesson;
    /// assert_eq!(Lesson::from_id("axis-angle"), Some(Lesson::AxisAngle));
    /// assert_eq!(Lesson::from_id("nope"), None);
    /// ```
    pub fn from_id(id: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.id() == id)
    }
}

/// Light, dark, or following the page / system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Theme {
    /// Follow `prefers-color-scheme` (web) or the system (desktop).
    #[default]
    Auto,
    /// Always light.
    Light,
    /// Always dark.
    Dark,
}

impl Theme {
    /// The option value (`"auto"`, `"light"`, `"dark"`).
    pub fn id(self) -> &'static str {
        match self {
            Theme::Auto => "auto",
            Theme::Light => "light",
            Theme::Dark => "dark",
        }
    }
}

/// The unit angles are shown in (typed angles are read in either unit).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AngleUnit {
    /// Degrees: `30°`.
    #[default]
    Deg,
    /// Radians: `0.5236`.
    Rad,
}

impl AngleUnit {
    /// The option value (`"deg"`, `"rad"`).
    pub fn id(self) -> &'static str {
        match self {
            AngleUnit::Deg => "deg",
            AngleUnit::Rad => "rad",
        }
    }

    /// Parses an option value.
    ///
    /// ```
    /// use mat4lab_core::options::AngleUnit;
    /// assert_eq!(AngleUnit::from_id("rad"), Some(AngleUnit::Rad));
    /// assert_eq!(AngleUnit::from_id("grad"), None);
    /// ```
    pub fn from_id(id: &str) -> Option<Self> {
        [AngleUnit::Deg, AngleUnit::Rad]
            .into_iter()
            .find(|u| u.id() == id)
    }
}

/// A part of the widget an author can show or hide.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Panel {
    /// The matrices.
    Matrix,
    /// The 3D view.
    View,
    /// The lesson text.
    Text,
    /// The live checks.
    Checks,
}

impl Panel {
    /// Every panel.
    pub const ALL: [Panel; 4] = [Panel::Matrix, Panel::View, Panel::Text, Panel::Checks];

    /// The option value (`"matrix"`, …).
    pub fn id(self) -> &'static str {
        match self {
            Panel::Matrix => "matrix",
            Panel::View => "view",
            Panel::Text => "text",
            Panel::Checks => "checks",
        }
    }

    fn from_id(id: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.id() == id)
    }
}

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

/// Shortens text for an error message, so a huge pasted value cannot flood the UI.
pub fn short(text: &str, max_chars: usize) -> String {
    if text.chars().count() <= max_chars {
        return text.to_owned();
    }
    let head: String = text.chars().take(max_chars).collect();
    format!("{head}…")
}

/// Every option key, in the order of the design's table.
pub const KEYS: [&str; 17] = [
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
    "theme",
    "angle_unit",
    "animate",
    "editable",
    "panels",
];

/// The lessons a key applies to (`None`: all lessons).
pub fn key_lessons(key: &str) -> Option<&'static [Lesson]> {
    use Lesson::*;
    match key {
        "axis" | "angle" => Some(&[AxisAngle, Homogeneous, Inverse]),
        "translation" => Some(&[Homogeneous, Inverse]),
        "m" | "n" | "vector" => Some(&[Multiply]),
        "u" | "v" | "a" | "b" => Some(&[Basis]),
        "steps" => Some(&[Explore]),
        _ => None,
    }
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
    /// Whether the student may edit values.
    pub editable: bool,
    /// Which panels are shown.
    pub panels: Vec<Panel>,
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
            editable: true,
            panels: Panel::ALL.to_vec(),
        }
    }
}

fn describe(value: &Value) -> String {
    match value {
        Value::Null => "null".to_owned(),
        Value::Bool(b) => format!("the boolean {b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => format!("the text \"{}\"", short(s, 40)),
        Value::Array(a) => format!("a list of {} items", a.len()),
        Value::Object(_) => "an object".to_owned(),
    }
}

fn parse_err(key: &str, e: ParseError) -> OptionError {
    OptionError::new(key, e.to_string())
}

fn json_number(key: &str, value: &Value, what: &str) -> Result<f64, OptionError> {
    match value {
        Value::Number(n) => n
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| OptionError::new(key, format!("{what} must be a finite number"))),
        Value::String(s) => parse::parse_number(s).map_err(|e| parse_err(key, e)),
        other => Err(OptionError::new(
            key,
            format!("expected {what} as a number, got {}", describe(other)),
        )),
    }
}

fn json_vector<const N: usize>(key: &str, value: &Value) -> Result<[f64; N], OptionError> {
    match value {
        Value::String(s) => parse::parse_vector::<N>(s).map_err(|e| parse_err(key, e)),
        Value::Array(items) => {
            if items.len() != N {
                return Err(OptionError::new(
                    key,
                    format!("expected a list of {N} numbers, got {} items", items.len()),
                ));
            }
            let mut out = [0.0; N];
            for (k, item) in items.iter().enumerate() {
                out[k] = json_number(key, item, &format!("item {k}"))?;
            }
            Ok(out)
        }
        other => Err(OptionError::new(
            key,
            format!(
                "expected {N} numbers, as a list [x, y, z] or text \"x y z\", got {}",
                describe(other)
            ),
        )),
    }
}

fn json_matrix(key: &str, value: &Value) -> Result<[[f64; 4]; 4], OptionError> {
    match value {
        Value::String(s) => parse::parse_matrix4(s).map_err(|e| parse_err(key, e)),
        Value::Array(rows) => {
            if rows.len() != 4 {
                return Err(OptionError::new(
                    key,
                    format!("expected 4 rows of 4 numbers, got {} rows", rows.len()),
                ));
            }
            let mut out = [[0.0; 4]; 4];
            for (i, row) in rows.iter().enumerate() {
                out[i] = json_vector::<4>(key, row)
                    .map_err(|e| OptionError::new(key, format!("row {i}: {}", e.message)))?;
            }
            Ok(out)
        }
        other => Err(OptionError::new(
            key,
            format!("expected 4 rows of 4 numbers, got {}", describe(other)),
        )),
    }
}

fn json_bool(key: &str, value: &Value) -> Result<bool, OptionError> {
    match value {
        Value::Bool(b) => Ok(*b),
        Value::String(s) => match s.trim() {
            "true" | "" => Ok(true),
            "false" => Ok(false),
            other => Err(OptionError::new(
                key,
                format!("expected true or false, got \"{}\"", short(other, 40)),
            )),
        },
        other => Err(OptionError::new(
            key,
            format!("expected true or false, got {}", describe(other)),
        )),
    }
}

fn json_text<'a>(key: &str, value: &'a Value, expected: &str) -> Result<&'a str, OptionError> {
    match value {
        Value::String(s) => Ok(s.trim()),
        other => Err(OptionError::new(
            key,
            format!("expected {expected}, got {}", describe(other)),
        )),
    }
}

fn json_angle(key: &str, value: &Value) -> Result<f64, OptionError> {
    match value {
        Value::String(s) => parse::parse_angle(s).map_err(|e| parse_err(key, e)),
        Value::Number(_) => json_number(key, value, "the angle (in radians)"),
        other => Err(OptionError::new(
            key,
            format!(
                "expected an angle: a number in radians or text such as \"30deg\" or \"pi/6\", got {}",
                describe(other)
            ),
        )),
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
        next.set_unvalidated(key, value)?;
        next.validate_basis(&[key])?;
        next.validate_finite(&[key])?;
        *self = next;
        Ok(())
    }

    /// Sets one key, checking its value and lesson but not the basis pairs.
    fn set_unvalidated(&mut self, key: &str, value: &Value) -> Result<(), OptionError> {
        let mut next = self.clone();
        next.set_unchecked(key, value)?;
        if let Some(lessons) = key_lessons(key)
            && !lessons.contains(&next.lesson)
        {
            let names: Vec<&str> = lessons.iter().map(|l| l.id()).collect();
            return Err(OptionError::new(
                key,
                format!(
                    "does not apply to the lesson {}; it is used by {}",
                    next.lesson.id(),
                    names.join(", ")
                ),
            ));
        }
        *self = next;
        Ok(())
    }

    fn set_unchecked(&mut self, key: &str, value: &Value) -> Result<(), OptionError> {
        match key {
            "lesson" => {
                let id = json_text(key, value, "a lesson id")?;
                self.lesson = Lesson::from_id(id).ok_or_else(|| {
                    let ids: Vec<&str> = Lesson::ALL.iter().map(|l| l.id()).collect();
                    OptionError::new(
                        key,
                        format!(
                            "unknown lesson \"{}\"; expected one of {}",
                            short(id, 40),
                            ids.join(", ")
                        ),
                    )
                })?;
            }
            "axis" => {
                let axis = DVec3::from_array(json_vector::<3>(key, value)?);
                UnitAxis::new(axis).map_err(|e| OptionError::new(key, e.to_string()))?;
                self.axis = axis;
            }
            "angle" => self.angle_rad = json_angle(key, value)?,
            "translation" => self.translation = DVec3::from_array(json_vector::<3>(key, value)?),
            "m" => self.m = json_matrix(key, value)?,
            "n" => self.n = json_matrix(key, value)?,
            "vector" => self.vector = json_vector::<4>(key, value)?,
            "u" => self.u = DVec3::from_array(json_vector::<3>(key, value)?),
            "v" => self.v = DVec3::from_array(json_vector::<3>(key, value)?),
            "a" => self.a = DVec3::from_array(json_vector::<3>(key, value)?),
            "b" => self.b = DVec3::from_array(json_vector::<3>(key, value)?),
            "steps" => self.steps = json_steps(key, value)?,
            "theme" => {
                self.theme = match json_text(key, value, "auto, light or dark")? {
                    "auto" => Theme::Auto,
                    "light" => Theme::Light,
                    "dark" => Theme::Dark,
                    other => {
                        return Err(OptionError::new(
                            key,
                            format!("expected auto, light or dark, got \"{}\"", short(other, 40)),
                        ));
                    }
                }
            }
            "angle_unit" => {
                let id = json_text(key, value, "deg or rad")?;
                self.angle_unit = AngleUnit::from_id(id).ok_or_else(|| {
                    OptionError::new(
                        key,
                        format!(
                            "expected deg (degrees) or rad (radians), got \"{}\"",
                            short(id, 40)
                        ),
                    )
                })?;
            }
            "animate" => self.animate = json_bool(key, value)?,
            "editable" => self.editable = json_bool(key, value)?,
            "panels" => {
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
                self.panels = panels;
            }
            other => {
                // Found by the fuzzer: `?=x` or `{"": …}` gave `option '': …`,
                // which names nothing; say that the name is empty.
                let name = if other.is_empty() {
                    "(empty name)"
                } else {
                    other
                };
                return Err(OptionError::new(
                    name,
                    format!("unknown option; known options are {}", KEYS.join(", ")),
                ));
            }
        }
        Ok(())
    }

    /// Applies several options at once, `lesson` first; on any error nothing
    /// changes (used by `set()` in the JS API and by state files).
    pub fn set_all<'a>(
        &mut self,
        pairs: impl IntoIterator<Item = (&'a str, &'a Value)>,
    ) -> Result<(), OptionError> {
        let mut pairs: Vec<(&str, &Value)> = pairs.into_iter().collect();
        pairs.sort_by_key(|(k, _)| *k != "lesson");
        let mut next = self.clone();
        for (key, value) in &pairs {
            next.set_unvalidated(key, value)?;
        }
        // The basis pairs are checked as wholes, so u and v may change together.
        let keys: Vec<&str> = pairs.iter().map(|(k, _)| *k).collect();
        next.validate_basis(&keys)?;
        next.validate_finite(&keys)?;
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
        let finite = match self.lesson {
            Lesson::Multiply => {
                let (m, n) = (crate::from_rows(self.m), crate::from_rows(self.n));
                let v = glam::DVec4::from_array(self.vector);
                let mn = m * n;
                [mn * v, m * v, n * v].iter().all(|x| x.is_finite()) && mn.is_finite()
            }
            _ => self.result().is_none_or(|r| r.is_finite()),
        };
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
        let what = match lesson {
            Lesson::Multiply => "M N, M v or N v",
            Lesson::Explore => "the composite of the steps",
            _ => "the lesson's matrix",
        };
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
        let mut pairs: Vec<(&str, &Value)> = pairs.into_iter().collect();
        pairs.sort_by_key(|(k, _)| *k != "lesson");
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
            match probe.set_unvalidated(key, value) {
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
        map.insert("lesson".into(), json!(self.lesson.id()));
        let lesson = self.lesson;
        let applies = |key: &str| key_lessons(key).is_none_or(|ls| ls.contains(&lesson));
        if applies("axis") {
            map.insert("axis".into(), json!(self.axis.to_array()));
            map.insert("angle".into(), json!(self.angle_rad));
        }
        if applies("translation") {
            map.insert("translation".into(), json!(self.translation.to_array()));
        }
        if applies("m") {
            map.insert("m".into(), json!(self.m));
            map.insert("n".into(), json!(self.n));
            map.insert("vector".into(), json!(self.vector));
        }
        if applies("u") {
            map.insert("u".into(), json!(self.u.to_array()));
            map.insert("v".into(), json!(self.v.to_array()));
            map.insert("a".into(), json!(self.a.to_array()));
            map.insert("b".into(), json!(self.b.to_array()));
        }
        if applies("steps") {
            map.insert(
                "steps".into(),
                Value::Array(self.steps.iter().map(step_to_json).collect()),
            );
        }
        map.insert("theme".into(), json!(self.theme.id()));
        map.insert("angle_unit".into(), json!(self.angle_unit.id()));
        map.insert("animate".into(), json!(self.animate));
        map.insert("editable".into(), json!(self.editable));
        let panels: Vec<&str> = self.panels.iter().map(|p| p.id()).collect();
        map.insert("panels".into(), json!(panels));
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

    /// The lesson's result matrix (DESIGN.md section 4): `multiply` M·N;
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
        match self.lesson {
            // Section 1: MN, "N, then M".
            Lesson::Multiply => Some(crate::multiply::product(
                &crate::from_rows(self.m),
                &crate::from_rows(self.n),
            )),
            Lesson::Homogeneous => self.world_from_model(),
            // Section 3: (TM)⁻¹ = Mᵀ T⁻¹; Rodrigues' M is orthonormal to rounding.
            Lesson::Inverse => {
                let tm = self.world_from_model()?;
                crate::inverse::rigid_inverse(&tm, crate::convert::ROTATION_TOL)
                    .ok()
                    .map(|r| r.inverse)
            }
            Lesson::Basis => self.basis().map(|b| b.m4()),
            Lesson::AxisAngle => self.rodrigues().map(|p| p.m4()),
            Lesson::Explore => crate::pipeline::composite(&self.steps).ok(),
        }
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

/// Parses the `steps` option: a JSON list (or its text) of at most
/// [`MAX_STEPS`] steps, each checked to have a matrix.
fn json_steps(key: &str, value: &Value) -> Result<Vec<Step>, OptionError> {
    let parsed;
    let value = match value {
        Value::String(s) => {
            if s.chars().count() > 64 * parse::MAX_INPUT_CHARS {
                return Err(OptionError::new(key, "the list of steps is too long"));
            }
            parsed = serde_json::from_str::<Value>(s).map_err(|e| {
                OptionError::new(key, format!("expected a JSON list of steps: {e}"))
            })?;
            &parsed
        }
        other => other,
    };
    let Value::Array(items) = value else {
        return Err(OptionError::new(
            key,
            format!("expected a list of steps, got {}", describe(value)),
        ));
    };
    if items.len() > MAX_STEPS {
        return Err(OptionError::new(
            key,
            format!(
                "{} steps given; at most {MAX_STEPS} are allowed",
                items.len()
            ),
        ));
    }
    let n = items.len();
    let mut steps = Vec::with_capacity(n);
    for (index, item) in items.iter().enumerate() {
        let step = step_from_json(item).map_err(|e| {
            OptionError::new(key, format!("step {} of {n}: {}", index + 1, e.message))
        })?;
        if let Err(e) = step.matrix() {
            return Err(OptionError::new(
                key,
                format!("step {} of {n} ({}): {e}", index + 1, step.kind()),
            ));
        }
        steps.push(step);
    }
    Ok(steps)
}

/// Reads one step from its JSON form (DESIGN.md section 4):
/// `{"kind": "axis-angle", "axis": […], "angle": …}`, `{"kind": "translate",
/// "translation": […]}`, `{"kind": "basis", "u": …, "v": …, "a": …, "b": …}`,
/// `{"kind": "matrix", "m": [[…] × 4]}` or `{"kind": "inverse", "of": <step>}`.
/// Values may be text as typed (`"0 0 1"`, `"30deg"`).
///
/// This checks shapes only; [`Step::matrix`] checks the math.
///
/// ```
/// use mat4lab_core::options::{step_from_json, step_to_json};
/// use serde_json::json;
/// let s = step_from_json(&json!({"kind": "axis-angle", "axis": "0 0 1", "angle": "90deg"})).unwrap();
/// assert_eq!(step_to_json(&s)["angle"], json!(std::f64::consts::FRAC_PI_2));
/// assert!(step_from_json(&json!({"kind": "shear"})).is_err());
/// ```
pub fn step_from_json(value: &Value) -> Result<Step, OptionError> {
    step_from_json_at(value, 0)
}

fn step_from_json_at(value: &Value, depth: usize) -> Result<Step, OptionError> {
    if depth > MAX_STEP_DEPTH {
        return Err(OptionError::new(
            "steps",
            format!("inverse steps are nested more than {MAX_STEP_DEPTH} deep"),
        ));
    }
    let Value::Object(map) = value else {
        return Err(OptionError::new(
            "steps",
            format!(
                "expected a step such as {{\"kind\": \"translate\", \"translation\": [1, 0, 0]}}, got {}",
                describe(value)
            ),
        ));
    };
    let kind = match map.get("kind") {
        Some(Value::String(k)) => k.as_str(),
        Some(other) => {
            return Err(OptionError::new(
                "steps",
                format!("\"kind\" must be text, got {}", describe(other)),
            ));
        }
        None => {
            return Err(OptionError::new(
                "steps",
                "a step needs a \"kind\": axis-angle, translate, basis, matrix or inverse",
            ));
        }
    };
    let fields: &[&str] = match kind {
        "axis-angle" => &["axis", "angle"],
        "translate" => &["translation"],
        "basis" => &["u", "v", "a", "b"],
        "matrix" => &["m"],
        "inverse" => &["of"],
        other => {
            return Err(OptionError::new(
                "steps",
                format!(
                    "unknown step kind \"{}\"; expected axis-angle, translate, basis, matrix or inverse",
                    short(other, 40)
                ),
            ));
        }
    };
    for name in map.keys() {
        if name != "kind" && !fields.contains(&name.as_str()) {
            return Err(OptionError::new(
                "steps",
                format!(
                    "a {kind} step has no field \"{}\"; its fields are kind, {}",
                    short(name, 40),
                    fields.join(", ")
                ),
            ));
        }
    }
    let field = |name: &str| {
        map.get(name)
            .ok_or_else(|| OptionError::new("steps", format!("a {kind} step needs \"{name}\"")))
    };
    // Errors from the value parsers name the field as their key; fold it into the message.
    let named =
        |name: &str, e: OptionError| OptionError::new("steps", format!("{name}: {}", e.message));
    let vec3 = |name: &str| -> Result<DVec3, OptionError> {
        json_vector::<3>(name, field(name)?)
            .map(DVec3::from_array)
            .map_err(|e| named(name, e))
    };
    Ok(match kind {
        "axis-angle" => Step::AxisAngle {
            axis: vec3("axis")?,
            angle_rad: json_angle("angle", field("angle")?).map_err(|e| named("angle", e))?,
        },
        "translate" => Step::Translate {
            translation: vec3("translation")?,
        },
        "basis" => Step::Basis {
            u: vec3("u")?,
            v: vec3("v")?,
            a: vec3("a")?,
            b: vec3("b")?,
        },
        "matrix" => Step::Matrix {
            m: json_matrix("m", field("m")?).map_err(|e| named("m", e))?,
        },
        _ => Step::Inverse {
            of: Box::new(
                step_from_json_at(field("of")?, depth + 1)
                    .map_err(|e| OptionError::new("steps", format!("of: {}", e.message)))?,
            ),
        },
    })
}

/// Writes a step in the JSON form [`step_from_json`] reads, so that reading it
/// back gives the same step bit for bit.
pub fn step_to_json(step: &Step) -> Value {
    match step {
        Step::AxisAngle { axis, angle_rad } => {
            json!({"kind": "axis-angle", "axis": axis.to_array(), "angle": angle_rad})
        }
        Step::Translate { translation } => {
            json!({"kind": "translate", "translation": translation.to_array()})
        }
        Step::Basis { u, v, a, b } => json!({
            "kind": "basis",
            "u": u.to_array(),
            "v": v.to_array(),
            "a": a.to_array(),
            "b": b.to_array(),
        }),
        Step::Matrix { m } => json!({"kind": "matrix", "m": m}),
        Step::Inverse { of } => json!({"kind": "inverse", "of": step_to_json(of)}),
    }
}

/// Decodes `%XX` escapes and `+` (as a space) of a URL query component; invalid
/// escapes are kept as typed, so the value's own parser reports them.
pub fn percent_decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' if i + 2 < bytes.len() => {
                let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok();
                match hex.and_then(|h| u8::from_str_radix(h, 16).ok()) {
                    Some(b) => {
                        out.push(b);
                        i += 2;
                    }
                    None => out.push(b'%'),
                }
            }
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx_eq;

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
