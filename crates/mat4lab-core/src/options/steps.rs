//! The `steps` option of the explore lesson: its JSON form, read and written.

use serde_json::{Value, json};

use glam::DVec3;

use super::values::{describe, json_angle, json_matrix, json_vector};
use super::{OptionError, short};
use crate::parse;
use crate::pipeline::{MAX_STEP_DEPTH, MAX_STEPS, Step};

/// Parses the `steps` option: a JSON list (or its text) of at most
/// [`MAX_STEPS`] steps, each checked to have a matrix.
pub(crate) fn json_steps(key: &str, value: &Value) -> Result<Vec<Step>, OptionError> {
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

/// Reads one step from its JSON form (the README's "Option keys"):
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
