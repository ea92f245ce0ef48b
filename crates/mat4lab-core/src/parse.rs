//! Parsing numbers, angles, vectors and matrices as people type them.
//!
//! A small recursive-descent evaluator, written here rather than taken from an
//! expression crate: the grammar needed is tiny (numbers, `+ - * / ^`, parentheses,
//! `pi`, `sqrt`, trig, a unit suffix), every error must say *where* it is in the
//! student's text, and input from web pages must be bounded in length and depth.
//! The crates that fit (meval, evalexpr) either lack positions in their errors,
//! allow variables and assignment we would have to forbid, or are unmaintained.
//!
//! Accepted: `0.5`, `-1e-3`, `1/3`, `2pi`, `pi/6`, `sqrt(2)/2`, `30deg`, `30°`,
//! `0.5rad`; vectors `"0 0 1"`, `"0,0,1"`, `"[0, 0, 1]"`; matrices as rows split
//! by `;`.

use std::fmt;

/// Longest text accepted by any parser, in characters. Longer input is rejected
/// before it is looked at, so a pasted novel cannot stall the widget.
pub const MAX_INPUT_CHARS: usize = 400;

/// Deepest nesting of parentheses and unary signs accepted.
pub const MAX_DEPTH: usize = 48;

/// A rejection of typed text: what was wrong and where.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct ParseError {
    /// What was wrong, and what was expected instead.
    pub message: String,
    /// 0-based character index in the input where the problem was found, when
    /// there is one place to point at.
    pub position: Option<usize>,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.position {
            Some(p) => write!(f, "{} (at character {})", self.message, p + 1),
            None => write!(f, "{}", self.message),
        }
    }
}

impl ParseError {
    fn at(position: usize, message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            position: Some(position),
        }
    }

    fn whole(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            position: None,
        }
    }

    /// Shifts the position by `offset` (used when a part of a longer text was parsed).
    fn shifted(mut self, offset: usize) -> Self {
        if let Some(p) = self.position.as_mut() {
            *p += offset;
        }
        self
    }
}

fn check_length(input: &str) -> Result<(), ParseError> {
    let n = input.chars().count();
    if n > MAX_INPUT_CHARS {
        return Err(ParseError::whole(format!(
            "the text is {n} characters long; at most {MAX_INPUT_CHARS} are accepted"
        )));
    }
    Ok(())
}

struct Parser {
    chars: Vec<char>,
    pos: usize,
    depth: usize,
}

impl Parser {
    fn new(s: &str) -> Self {
        Self {
            chars: s.chars().collect(),
            pos: 0,
            depth: 0,
        }
    }

    fn skip_ws(&mut self) {
        while self.chars.get(self.pos).is_some_and(|c| c.is_whitespace()) {
            self.pos += 1;
        }
    }

    fn peek(&mut self) -> Option<char> {
        self.skip_ws();
        self.chars.get(self.pos).copied()
    }

    fn enter(&mut self) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(ParseError::at(
                self.pos,
                format!("the expression is nested more than {MAX_DEPTH} levels deep"),
            ));
        }
        Ok(())
    }

    fn expr(&mut self) -> Result<f64, ParseError> {
        self.enter()?;
        let mut value = self.term()?;
        loop {
            match self.peek() {
                Some('+') => {
                    self.pos += 1;
                    value += self.term()?;
                }
                Some('-' | '−') => {
                    self.pos += 1;
                    value -= self.term()?;
                }
                _ => break,
            }
        }
        self.depth -= 1;
        Ok(value)
    }

    fn term(&mut self) -> Result<f64, ParseError> {
        let mut value = self.unary()?;
        loop {
            match self.peek() {
                Some('*' | '×' | '·') => {
                    self.pos += 1;
                    value *= self.unary()?;
                }
                Some('/' | '÷') => {
                    let at = self.pos;
                    self.pos += 1;
                    let d = self.unary()?;
                    if d == 0.0 {
                        return Err(ParseError::at(at, "division by zero"));
                    }
                    value /= d;
                }
                // Implicit product: `2pi`, `2(1+1)`, `3 sqrt(2)`.
                Some(c)
                    if c == '(' || c.is_alphabetic() && !is_unit_start(&self.chars, self.pos) =>
                {
                    value *= self.unary()?;
                }
                _ => break,
            }
        }
        Ok(value)
    }

    fn unary(&mut self) -> Result<f64, ParseError> {
        match self.peek() {
            Some('-' | '−') => {
                self.pos += 1;
                self.enter()?;
                let v = -self.unary()?;
                self.depth -= 1;
                Ok(v)
            }
            Some('+') => {
                self.pos += 1;
                self.enter()?;
                let v = self.unary()?;
                self.depth -= 1;
                Ok(v)
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<f64, ParseError> {
        let base = self.primary()?;
        if self.peek() == Some('^') {
            self.pos += 1;
            self.enter()?;
            let exp = self.unary()?;
            self.depth -= 1;
            return Ok(base.powf(exp));
        }
        if self.peek() == Some('²') {
            self.pos += 1;
            return Ok(base * base);
        }
        Ok(base)
    }

    fn primary(&mut self) -> Result<f64, ParseError> {
        let start = self.pos;
        match self.peek() {
            None => Err(ParseError::at(
                start,
                "expected a number here, but the text ended",
            )),
            Some('(') => {
                self.pos += 1;
                let v = self.expr()?;
                if self.peek() != Some(')') {
                    return Err(ParseError::at(self.pos, "expected a closing parenthesis )"));
                }
                self.pos += 1;
                Ok(v)
            }
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(),
            Some('√') => {
                self.pos += 1;
                let v = self.power()?;
                sqrt_checked(v, start)
            }
            Some(c) if c.is_alphabetic() => self.name(),
            Some(c) => Err(ParseError::at(
                self.pos,
                format!("unexpected '{c}'; expected a number, a parenthesis or a name such as pi"),
            )),
        }
    }

    fn number(&mut self) -> Result<f64, ParseError> {
        let start = self.pos;
        let mut end = self.pos;
        let chars = &self.chars;
        while chars
            .get(end)
            .is_some_and(|c| c.is_ascii_digit() || *c == '.')
        {
            end += 1;
        }
        // Exponent: e or E, optional sign, digits. `2e` alone is 2·e (Euler's number)? No: reject as ambiguous below.
        if chars.get(end).is_some_and(|c| *c == 'e' || *c == 'E') {
            let mut k = end + 1;
            if chars.get(k).is_some_and(|c| *c == '+' || *c == '-') {
                k += 1;
            }
            if chars.get(k).is_some_and(|c| c.is_ascii_digit()) {
                while chars.get(k).is_some_and(|c| c.is_ascii_digit()) {
                    k += 1;
                }
                end = k;
            }
        }
        let text: String = chars[start..end].iter().collect();
        self.pos = end;
        let v: f64 = text
            .parse()
            .map_err(|_| ParseError::at(start, format!("'{text}' is not a number")))?;
        if !v.is_finite() {
            return Err(ParseError::at(
                start,
                format!("'{text}' is too large; numbers must be finite"),
            ));
        }
        Ok(v)
    }

    fn name(&mut self) -> Result<f64, ParseError> {
        let start = self.pos;
        let mut end = self.pos;
        while self
            .chars
            .get(end)
            .is_some_and(|c| c.is_alphanumeric() || *c == '_')
        {
            end += 1;
        }
        let name: String = self.chars[start..end].iter().collect();
        self.pos = end;
        let lower = name.to_lowercase();
        let constant = match lower.as_str() {
            "pi" | "π" => Some(std::f64::consts::PI),
            "tau" | "τ" => Some(std::f64::consts::TAU),
            _ => None,
        };
        if let Some(c) = constant {
            return Ok(c);
        }
        type Func = fn(f64) -> f64;
        let func: Option<Func> = match lower.as_str() {
            "sqrt" => Some(f64::sqrt),
            "sin" => Some(f64::sin),
            "cos" => Some(f64::cos),
            "tan" => Some(f64::tan),
            "abs" => Some(f64::abs),
            _ => None,
        };
        let Some(func) = func else {
            return Err(ParseError::at(
                start,
                format!(
                    "unknown name '{name}'; known are pi, tau, sqrt, sin, cos, tan, abs (and the units deg, °, rad at the end)"
                ),
            ));
        };
        if self.peek() != Some('(') {
            return Err(ParseError::at(
                self.pos,
                format!("expected ( after {lower}, as in {lower}(2)"),
            ));
        }
        self.pos += 1;
        let arg = self.expr()?;
        if self.peek() != Some(')') {
            return Err(ParseError::at(self.pos, "expected a closing parenthesis )"));
        }
        self.pos += 1;
        if lower == "sqrt" {
            return sqrt_checked(arg, start);
        }
        Ok(func(arg))
    }
}

fn sqrt_checked(v: f64, at: usize) -> Result<f64, ParseError> {
    if v < 0.0 {
        return Err(ParseError::at(
            at,
            format!("square root of the negative number {v}"),
        ));
    }
    Ok(v.sqrt())
}

fn is_unit_start(chars: &[char], pos: usize) -> bool {
    let rest: String = chars[pos..].iter().collect();
    let rest = rest.trim_end().to_lowercase();
    UNITS.iter().any(|(u, _)| rest == *u)
}

const UNITS: [(&str, f64); 6] = [
    ("degrees", std::f64::consts::PI / 180.0),
    ("degree", std::f64::consts::PI / 180.0),
    ("deg", std::f64::consts::PI / 180.0),
    ("radians", 1.0),
    ("rad", 1.0),
    ("°", std::f64::consts::PI / 180.0),
];

fn evaluate(input: &str) -> Result<f64, ParseError> {
    check_length(input)?;
    if input.trim().is_empty() {
        return Err(ParseError::whole("the field is empty; expected a number"));
    }
    let mut p = Parser::new(input);
    let v = p.expr()?;
    if let Some(c) = p.peek() {
        if is_unit_start(&p.chars, p.pos) {
            let unit: String = p.chars[p.pos..].iter().collect();
            return Err(ParseError::at(
                p.pos,
                format!(
                    "the unit '{}' is only allowed on an angle; expected a plain number",
                    unit.trim()
                ),
            ));
        }
        return Err(ParseError::at(
            p.pos,
            format!("unexpected '{c}' after the number"),
        ));
    }
    if !v.is_finite() {
        return Err(ParseError::whole(format!(
            "'{}' evaluates to {v}; expected a finite number",
            input.trim()
        )));
    }
    Ok(v)
}

/// Parses a number or a small expression: `0.5`, `-1e-3`, `1/3`, `sqrt(2)/2`, `2pi`.
///
/// ```
/// use mat4lab_core::parse::parse_number;
/// assert_eq!(parse_number("-1e-3").unwrap(), -1e-3);
/// assert!((parse_number("sqrt(2)/2").unwrap() - 0.5f64.sqrt()).abs() < 1e-15);
/// let err = parse_number("1 + * 2").unwrap_err();
/// assert_eq!(err.position, Some(4));
/// assert!(parse_number("1/0").is_err());
/// ```
pub fn parse_number(input: &str) -> Result<f64, ParseError> {
    evaluate(input)
}

/// Parses an angle into radians: a plain number is radians (`0.5236`, `pi/6`);
/// `deg`, `degrees`, `°` and `rad` at the end give the unit.
///
/// ```
/// use mat4lab_core::parse::parse_angle;
/// let d = std::f64::consts::PI / 6.0;
/// for text in ["30deg", "30°", "30 degrees", "pi/6", "pi/6 rad"] {
///     assert!((parse_angle(text).unwrap() - d).abs() < 1e-15, "{text}");
/// }
/// assert!((parse_angle("0.5236").unwrap() - 0.5236).abs() < 1e-15);
/// assert!(parse_angle("30 furlongs").is_err());
/// ```
pub fn parse_angle(input: &str) -> Result<f64, ParseError> {
    check_length(input)?;
    let trimmed: Vec<char> = input.trim_end().chars().collect();
    for (unit, factor) in UNITS {
        let unit_chars: Vec<char> = unit.chars().collect();
        // Compare the tail char by char (ASCII case-insensitive), so the head keeps
        // the original text and character positions; `to_lowercase` can change
        // the number of characters (İ becomes two).
        let Some(head_chars) = trimmed.len().checked_sub(unit_chars.len()) else {
            continue;
        };
        let matches = trimmed[head_chars..]
            .iter()
            .zip(&unit_chars)
            .all(|(a, b)| a.to_ascii_lowercase() == *b);
        if matches {
            let original_head: String = trimmed[..head_chars].iter().collect();
            if original_head.trim().is_empty() {
                return Err(ParseError::whole(format!(
                    "'{unit}' needs a number before it, as in 30{unit}"
                )));
            }
            let v = evaluate(&original_head)?;
            let rad = v * factor;
            if !rad.is_finite() {
                return Err(ParseError::whole(
                    "the angle is too large; expected a finite number",
                ));
            }
            return Ok(rad);
        }
    }
    evaluate(input)
}

/// Splits a vector or matrix row into its entries: on commas if there is one
/// outside parentheses, else on whitespace. Returns each part with its character
/// offset in `input`.
fn split_entries(input: &str) -> Vec<(usize, String)> {
    let chars: Vec<char> = input.chars().collect();
    let has_comma = {
        let mut depth = 0i32;
        chars.iter().any(|c| {
            match c {
                '(' => depth += 1,
                ')' => depth -= 1,
                _ => {}
            }
            *c == ',' && depth == 0
        })
    };
    let mut parts = Vec::new();
    let mut current = String::new();
    let mut start = 0;
    let mut depth = 0i32;
    for (i, c) in chars.iter().enumerate() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            _ => {}
        }
        let is_sep = if has_comma {
            *c == ',' && depth == 0
        } else {
            c.is_whitespace() && depth == 0
        };
        if is_sep {
            if has_comma || !current.trim().is_empty() {
                parts.push((start, std::mem::take(&mut current)));
            }
            current.clear();
            start = i + 1;
        } else {
            if current.is_empty() && !has_comma {
                start = i;
            }
            current.push(*c);
        }
    }
    if has_comma || !current.trim().is_empty() {
        parts.push((start, current));
    }
    parts
}

fn strip_brackets(input: &str) -> (usize, &str) {
    let t = input.trim();
    let lead = input.len() - input.trim_start().len();
    let lead_chars = input[..lead].chars().count();
    if let Some(inner) = t.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
        return (lead_chars + 1, inner);
    }
    (0, input)
}

/// Parses `N` numbers separated by commas or spaces, optionally in `[ ]`.
///
/// ```
/// use mat4lab_core::parse::parse_vector;
/// use mat4lab_core::assert_approx_eq;
/// assert_approx_eq!(parse_vector::<3>("0 0 1").unwrap(), [0.0, 0.0, 1.0]);
/// assert_eq!(parse_vector::<3>("0,0,1").unwrap(), [0.0, 0.0, 1.0]);
/// assert_eq!(parse_vector::<3>("[1, sqrt(4), -3]").unwrap(), [1.0, 2.0, -3.0]);
/// assert!(parse_vector::<3>("1 2").unwrap_err().message.contains("expected 3"));
/// ```
pub fn parse_vector<const N: usize>(input: &str) -> Result<[f64; N], ParseError> {
    check_length(input)?;
    let (offset, inner) = strip_brackets(input);
    if inner.trim().is_empty() {
        return Err(ParseError::whole(format!(
            "the field is empty; expected {N} numbers such as {}",
            example_vector(N)
        )));
    }
    let parts = split_entries(inner);
    if parts.len() != N {
        return Err(ParseError::whole(format!(
            "expected {N} numbers separated by spaces or commas (such as {}), found {}",
            example_vector(N),
            parts.len()
        )));
    }
    let mut out = [0.0; N];
    for (k, (start, text)) in parts.iter().enumerate() {
        out[k] = evaluate(text).map_err(|e| {
            let e = e.shifted(start + offset);
            ParseError {
                message: format!("number {} of {N}: {}", k + 1, e.message),
                position: e.position,
            }
        })?;
    }
    Ok(out)
}

fn example_vector(n: usize) -> &'static str {
    match n {
        3 => "0 0 1",
        4 => "1 2 3 1",
        _ => "1 0",
    }
}

/// Parses a 4 × 4 matrix typed as rows split by `;` (entries by spaces or
/// commas), or, when there is no `;`, as one row per line (pasted CSV).
/// Returns rows: `result[i][j]` is `M_ij`.
///
/// ```
/// use mat4lab_core::parse::parse_matrix4;
/// let m = parse_matrix4("1 0 0 2; 0 1 0 0; 0 0 1 0; 0 0 0 1").unwrap();
/// assert_eq!(m[0][3], 2.0);
/// let csv = parse_matrix4("1,0,0,2\n0,1,0,0\n0,0,1,0\n0,0,0,1\n").unwrap();
/// assert_eq!(csv, m);
/// assert!(parse_matrix4("1 0; 0 1").is_err());
/// ```
pub fn parse_matrix4(input: &str) -> Result<[[f64; 4]; 4], ParseError> {
    if input.chars().count() > 4 * MAX_INPUT_CHARS {
        return Err(ParseError::whole(format!(
            "the text is too long; at most {} characters are accepted",
            4 * MAX_INPUT_CHARS
        )));
    }
    let separator = if input.contains(';') { ';' } else { '\n' };
    // Character offsets of each row in `input`, so errors point into the original text.
    let mut rows: Vec<(usize, &str)> = Vec::new();
    let mut offset = 0;
    for row in input.split(separator) {
        rows.push((offset, row));
        offset += row.chars().count() + 1;
    }
    // Empty rows at the ends (a trailing `;` or newline, blank lines) are not rows.
    while rows.last().is_some_and(|(_, r)| r.trim().is_empty()) {
        rows.pop();
    }
    let first = rows
        .iter()
        .position(|(_, r)| !r.trim().is_empty())
        .unwrap_or(0);
    let rows = &rows[first..];
    if rows.len() != 4 {
        let how = if separator == ';' {
            "separated by ';'"
        } else {
            "one per line"
        };
        return Err(ParseError::whole(format!(
            "expected 4 rows {how}, found {}",
            rows.len()
        )));
    }
    let mut out = [[0.0; 4]; 4];
    for (i, (offset, row)) in rows.iter().enumerate() {
        out[i] = parse_vector::<4>(row).map_err(|e| {
            let e = e.shifted(*offset);
            ParseError {
                message: format!("row {i}: {}", e.message),
                position: e.position,
            }
        })?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx_eq;

    #[test]
    fn numbers_people_type() {
        assert_approx_eq!(parse_number("0.5").unwrap(), 0.5);
        assert_approx_eq!(parse_number("-1e-3").unwrap(), -1e-3);
        assert_approx_eq!(parse_number("1/3").unwrap(), 1.0 / 3.0);
        assert_approx_eq!(parse_number("2pi").unwrap(), std::f64::consts::TAU);
        assert_approx_eq!(parse_number("2^3").unwrap(), 8.0);
        assert_approx_eq!(parse_number("-2^2").unwrap(), -4.0);
        assert_approx_eq!(parse_number(" ( 1 + 2 ) * 3 ").unwrap(), 9.0);
        assert_approx_eq!(parse_number("√2").unwrap(), 2f64.sqrt());
        assert_approx_eq!(parse_number("1e308").unwrap(), 1e308);
        assert_approx_eq!(parse_number("−1").unwrap(), -1.0);
    }

    #[test]
    fn rejections_say_what_and_where() {
        let e = parse_number("").unwrap_err();
        assert!(e.message.contains("empty"), "{e}");
        let e = parse_number("1e309").unwrap_err();
        assert!(e.message.contains("finite"), "{e}");
        let e = parse_number("1e308*10").unwrap_err();
        assert!(e.message.contains("finite"), "{e}");
        let e = parse_number("NaN").unwrap_err();
        assert!(e.message.contains("unknown name 'NaN'"), "{e}");
        let e = parse_number("inf").unwrap_err();
        assert!(e.message.contains("unknown name"), "{e}");
        let e = parse_number("sqrt(-1)").unwrap_err();
        assert!(e.message.contains("negative"), "{e}");
        let e = parse_number("(1").unwrap_err();
        assert_eq!(e.position, Some(2));
        let e = parse_number("1 2").unwrap_err();
        assert_eq!(e.position, Some(2));
        let e = parse_number(&"1".repeat(10_000)).unwrap_err();
        assert!(e.message.contains("at most"), "{e}");
        let e = parse_number(&"(".repeat(300)).unwrap_err();
        assert!(e.message.contains("nested"), "{e}");
        let e = parse_number(&"-".repeat(300)).unwrap_err();
        assert!(e.message.contains("nested"), "{e}");
        let e = parse_number("<script>").unwrap_err();
        assert!(e.message.contains("unexpected '<'"), "{e}");
        let e = parse_number("30deg").unwrap_err();
        assert!(e.message.contains("unit"), "{e}");
    }

    #[test]
    fn angles() {
        let d30 = std::f64::consts::PI / 6.0;
        assert_approx_eq!(parse_angle("30deg").unwrap(), d30);
        assert_approx_eq!(parse_angle("30°").unwrap(), d30);
        assert_approx_eq!(parse_angle("30 °").unwrap(), d30);
        assert_approx_eq!(parse_angle("30DEG").unwrap(), d30);
        assert_approx_eq!(parse_angle("pi/6").unwrap(), d30);
        assert_approx_eq!(parse_angle("-90deg").unwrap(), -std::f64::consts::FRAC_PI_2);
        assert_approx_eq!(parse_angle("0.75").unwrap(), 0.75);
        assert!(parse_angle("deg").is_err());
        assert!(parse_angle("1e308deg").is_ok());
        assert!(parse_angle("").is_err());
    }

    #[test]
    fn vectors() {
        assert_approx_eq!(parse_vector::<3>("0 0 1").unwrap(), [0.0, 0.0, 1.0]);
        assert_approx_eq!(parse_vector::<3>("0, 0, 1").unwrap(), [0.0, 0.0, 1.0]);
        assert_approx_eq!(parse_vector::<3>(" 1  -2   3 ").unwrap(), [1.0, -2.0, 3.0]);
        assert_approx_eq!(
            parse_vector::<3>("sqrt(2)/2, sqrt(2)/2, 0").unwrap()[0],
            0.5f64.sqrt()
        );
        let e = parse_vector::<3>("1, 2").unwrap_err();
        assert!(e.message.contains("expected 3"), "{e}");
        let e = parse_vector::<3>("1, x, 2").unwrap_err();
        assert!(e.message.starts_with("number 2 of 3"), "{e}");
        assert_eq!(e.position, Some(3));
        let e = parse_vector::<3>("1,,2").unwrap_err();
        assert!(e.message.contains("number 2 of 3"), "{e}");
    }

    #[test]
    fn matrices() {
        let m = parse_matrix4("1 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1").unwrap();
        assert_approx_eq!(m[3][3], 1.0);
        let e = parse_matrix4("1 0 0 0; 0 1 0 0; 0 0 1; 0 0 0 1").unwrap_err();
        assert!(e.message.starts_with("row 2"), "{e}");
        // Positions point into the original text, leading blanks included.
        let e = parse_matrix4("  1 0 0 0; 0 x 0 0; 0 0 1 0; 0 0 0 1").unwrap_err();
        assert_eq!(e.position, Some(13), "{e}");
        let e = parse_matrix4("1 0 0 0\n0 1 0 0\n0 0 1 0").unwrap_err();
        assert!(e.message.contains("one per line"), "{e}");
    }

    #[test]
    fn unit_suffix_keeps_positions() {
        // İ lowercases to two characters; the head must still be the original text.
        let e = parse_angle("İ30deg").unwrap_err();
        assert_eq!(e.position, Some(0), "{e}");
        let e = parse_angle("1+x deg").unwrap_err();
        assert_eq!(e.position, Some(2), "{e}");
        assert_approx_eq!(parse_angle("90 Deg").unwrap(), std::f64::consts::FRAC_PI_2);
    }
}
