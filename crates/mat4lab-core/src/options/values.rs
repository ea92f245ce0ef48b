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
