//! The value parsers of the option keys: each takes a JSON value (a string is
//! parsed as typed text with [`crate::parse`]) and names the key in its error.

use serde_json::Value;

use super::{OptionError, short};
use crate::parse::{self, ParseError};

pub(crate) fn describe(value: &Value) -> String {
    match value {
        Value::Null => "null".to_owned(),
        Value::Bool(b) => format!("the boolean {b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => format!("the text \"{}\"", short(s, 40)),
        Value::Array(a) => format!("a list of {} items", a.len()),
        Value::Object(_) => "an object".to_owned(),
    }
}

pub(crate) fn parse_err(key: &str, e: ParseError) -> OptionError {
    OptionError::new(key, e.to_string())
}

pub(crate) fn json_number(key: &str, value: &Value, what: &str) -> Result<f64, OptionError> {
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

pub(crate) fn json_vector<const N: usize>(
    key: &str,
    value: &Value,
) -> Result<[f64; N], OptionError> {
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

/// Three numbers as a vector (see [`json_vector`]).
pub(crate) fn json_vec3(key: &str, value: &Value) -> Result<glam::DVec3, OptionError> {
    json_vector::<3>(key, value).map(glam::DVec3::from_array)
}

pub(crate) fn json_matrix(key: &str, value: &Value) -> Result<[[f64; 4]; 4], OptionError> {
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

pub(crate) fn json_bool(key: &str, value: &Value) -> Result<bool, OptionError> {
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

pub(crate) fn json_text<'a>(
    key: &str,
    value: &'a Value,
    expected: &str,
) -> Result<&'a str, OptionError> {
    match value {
        Value::String(s) => Ok(s.trim()),
        other => Err(OptionError::new(
            key,
            format!("expected {expected}, got {}", describe(other)),
        )),
    }
}

pub(crate) fn json_angle(key: &str, value: &Value) -> Result<f64, OptionError> {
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

/// Three angles: a list of three (numbers in radians, or angle text each), or
/// one text of three angles split by commas or spaces (`"30deg 45deg 60deg"`).
pub(crate) fn json_angles3(key: &str, value: &Value) -> Result<[f64; 3], OptionError> {
    let expected = "three angles, as a list [a, b, c] or text such as \"30deg 45deg 60deg\" \
                    or \"pi/6, 0, 1.2\"";
    match value {
        Value::String(s) => {
            let has_comma = s.contains(',');
            let parts: Vec<&str> = if has_comma {
                s.split(',').map(str::trim).collect()
            } else {
                s.split_whitespace().collect()
            };
            if parts.len() != 3 {
                let hint = if has_comma {
                    ""
                } else {
                    " (write a unit without a space, as in 30deg, or split the angles by commas)"
                };
                return Err(OptionError::new(
                    key,
                    format!("expected {expected}, found {} parts{hint}", parts.len()),
                ));
            }
            let mut out = [0.0; 3];
            for (k, part) in parts.iter().enumerate() {
                out[k] = parse::parse_angle(part)
                    .map_err(|e| OptionError::new(key, format!("angle {} of 3: {e}", k + 1)))?;
            }
            Ok(out)
        }
        Value::Array(items) if items.len() == 3 => {
            let mut out = [0.0; 3];
            for (k, item) in items.iter().enumerate() {
                out[k] = json_angle(key, item).map_err(|e| {
                    OptionError::new(key, format!("angle {} of 3: {}", k + 1, e.message))
                })?;
            }
            Ok(out)
        }
        Value::Array(items) => Err(OptionError::new(
            key,
            format!("expected {expected}, got {} items", items.len()),
        )),
        other => Err(OptionError::new(
            key,
            format!("expected {expected}, got {}", describe(other)),
        )),
    }
}
