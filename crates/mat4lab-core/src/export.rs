//! Export of a matrix as the text people paste elsewhere, each form naming its
//! storage order, and the way back ([`import`]) for the forms that allow it.
//!
//! Numbers are written in Rust's shortest round-trip form (`0.1`, `1e-7`), so
//! importing an export gives back the same bits. glam, GLSL, WGSL and three.js's
//! `elements` are column-major; LaTeX, NumPy, three.js's `set`, CSV and the
//! widget's own rows form are row by row.

use glam::DMat4;

use crate::parse::ParseError;

/// Where a format lists the 16 entries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StorageOrder {
    /// Row 0 first: `M_00 M_01 M_02 M_03 M_10 …`.
    RowMajor,
    /// Column 0 first: `M_00 M_10 M_20 M_30 M_01 …` (glam, GLSL, WGSL).
    ColumnMajor,
}

/// A text form of a 4 × 4 matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ExportFormat {
    /// LaTeX `bmatrix`, row by row (for reading; not imported).
    Latex,
    /// NumPy `np.array([[…], …])`, row by row.
    NumPy,
    /// glam `DMat4::from_cols_array(&[…])`, column-major.
    Glam,
    /// GLSL `mat4(…)`, column-major.
    Glsl,
    /// WGSL `mat4x4<f32>(…)`, column-major.
    Wgsl,
    /// three.js `new THREE.Matrix4().set(…)`, row by row (`set` takes rows).
    ThreeSet,
    /// three.js `Matrix4.elements` order (column-major), via `fromArray([…])`.
    ThreeElements,
    /// CSV: four lines of four comma-separated values, row by row.
    Csv,
    /// The widget's own text form, `a b c d; …` by rows, as [`crate::parse::parse_matrix4`] reads.
    Rows,
}

impl ExportFormat {
    /// Every format.
    pub const ALL: [ExportFormat; 9] = [
        ExportFormat::Latex,
        ExportFormat::NumPy,
        ExportFormat::Glam,
        ExportFormat::Glsl,
        ExportFormat::Wgsl,
        ExportFormat::ThreeSet,
        ExportFormat::ThreeElements,
        ExportFormat::Csv,
        ExportFormat::Rows,
    ];

    /// The order in which this format lists the entries.
    pub fn storage_order(self) -> StorageOrder {
        match self {
            ExportFormat::Glam
            | ExportFormat::Glsl
            | ExportFormat::Wgsl
            | ExportFormat::ThreeElements => StorageOrder::ColumnMajor,
            _ => StorageOrder::RowMajor,
        }
    }

    /// A short label for a menu (`"GLSL mat4 (column-major)"`).
    pub fn label(self) -> &'static str {
        match self {
            ExportFormat::Latex => "LaTeX bmatrix (rows)",
            ExportFormat::NumPy => "NumPy array (rows)",
            ExportFormat::Glam => "glam DMat4 (column-major)",
            ExportFormat::Glsl => "GLSL mat4 (column-major)",
            ExportFormat::Wgsl => "WGSL mat4x4<f32> (column-major)",
            ExportFormat::ThreeSet => "three.js Matrix4.set (rows)",
            ExportFormat::ThreeElements => "three.js Matrix4.elements (column-major)",
            ExportFormat::Csv => "CSV (rows)",
            ExportFormat::Rows => "Mat4 Lab rows (rows split by ;)",
        }
    }

    /// True when [`import`] reads this format back.
    pub fn importable(self) -> bool {
        self != ExportFormat::Latex
    }
}

/// Why a matrix could not be exported.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("entry M_{row}{col} is {value}; only finite numbers can be exported")]
pub struct ExportError {
    /// Row of the entry.
    pub row: usize,
    /// Column of the entry.
    pub col: usize,
    /// The value.
    pub value: f64,
}

/// Shortest text that parses back to the same `f64` (`1.0`, `0.1`, `1e-7`).
fn number(x: f64) -> String {
    format!("{x:?}")
}

fn latex_number(x: f64) -> String {
    let s = number(x);
    match s.split_once('e') {
        Some((mantissa, exp)) => format!("{mantissa} \\times 10^{{{exp}}}"),
        None => s,
    }
}

fn ordered(m: &DMat4, order: StorageOrder) -> Vec<f64> {
    match order {
        StorageOrder::RowMajor => crate::rows(m).iter().flatten().copied().collect(),
        StorageOrder::ColumnMajor => m.to_cols_array().to_vec(),
    }
}

fn groups(values: &[f64], f: fn(f64) -> String, sep: &str) -> Vec<String> {
    values
        .chunks(4)
        .map(|c| c.iter().map(|x| f(*x)).collect::<Vec<_>>().join(sep))
        .collect()
}

/// Writes `m` in `format`, with a comment naming the storage order where the
/// language has comments.
///
/// ```
/// use mat4lab_core::export::{export, ExportFormat};
/// use mat4lab_core::{DMat4, DVec3};
/// let t = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0));
/// let glsl = export(&t, ExportFormat::Glsl).unwrap();
/// assert!(glsl.ends_with("1.0, 2.0, 3.0, 1.0\n)")); // the last column, written last
/// let set = export(&t, ExportFormat::ThreeSet).unwrap();
/// assert!(set.contains("1.0, 0.0, 0.0, 1.0,")); // row 0: t_0 at its end
/// ```
pub fn export(m: &DMat4, format: ExportFormat) -> Result<String, ExportError> {
    for (row, r) in crate::rows(m).iter().enumerate() {
        for (col, value) in r.iter().enumerate() {
            if !value.is_finite() {
                return Err(ExportError {
                    row,
                    col,
                    value: *value,
                });
            }
        }
    }
    let values = ordered(m, format.storage_order());
    let g = |sep| groups(&values, number, sep);
    Ok(match format {
        ExportFormat::Latex => format!(
            "% rows: entry (i, j) is M_ij\n\\begin{{bmatrix}}\n{}\n\\end{{bmatrix}}",
            groups(&values, latex_number, " & ")
                .iter()
                .map(|r| format!("  {r}"))
                .collect::<Vec<_>>()
                .join(" \\\\\n")
        ),
        ExportFormat::NumPy => format!(
            "# row-major: a[i][j] is M_ij\nnp.array([\n{}\n])",
            g(", ")
                .iter()
                .map(|r| format!("    [{r}],"))
                .collect::<Vec<_>>()
                .join("\n")
        ),
        ExportFormat::Glam => format!(
            "// column-major: column 0 first\nDMat4::from_cols_array(&[\n{}\n])",
            g(", ")
                .iter()
                .map(|c| format!("    {c},"))
                .collect::<Vec<_>>()
                .join("\n")
        ),
        ExportFormat::Glsl | ExportFormat::Wgsl => {
            let ctor = if format == ExportFormat::Glsl {
                "mat4"
            } else {
                "mat4x4<f32>"
            };
            format!(
                "// column-major: each line is a column\n{ctor}(\n{}\n)",
                g(", ")
                    .iter()
                    .map(|c| format!("    {c}"))
                    .collect::<Vec<_>>()
                    .join(",\n")
            )
        }
        ExportFormat::ThreeSet => format!(
            "// Matrix4.set takes rows: each line is a row\nnew THREE.Matrix4().set(\n{}\n)",
            g(", ")
                .iter()
                .map(|r| format!("    {r}"))
                .collect::<Vec<_>>()
                .join(",\n")
        ),
        ExportFormat::ThreeElements => format!(
            "// Matrix4.elements order, column-major: each line is a column\nnew THREE.Matrix4().fromArray([\n{}\n])",
            g(", ")
                .iter()
                .map(|c| format!("    {c},"))
                .collect::<Vec<_>>()
                .join("\n")
        ),
        ExportFormat::Csv => g(",").join("\n"),
        ExportFormat::Rows => g(" ").join("; "),
    })
}

/// Writes `m` in `format` with every entry rounded to `decimals` places (for
/// figures and slides; [`export`] keeps every bit).
pub fn export_rounded(
    m: &DMat4,
    format: ExportFormat,
    decimals: usize,
) -> Result<String, ExportError> {
    let rounded = DMat4::from_cols_array(&m.to_cols_array().map(|x| round_to(x, decimals)));
    export(&rounded, format)
}

/// `x` rounded to `decimals` places (at most 17), without −0; huge values,
/// where the scaling overflows, stay as they are.
fn round_to(x: f64, decimals: usize) -> f64 {
    let scale = 10f64.powi(decimals.min(17) as i32);
    let r = (x * scale).round() / scale;
    let r = if r.is_finite() { r } else { x };
    if r == 0.0 { 0.0 } else { r }
}

/// Like [`export_rows`], with every entry rounded to `decimals` places (as
/// [`export_rounded`] does for a 4 × 4 matrix).
///
/// ```
/// use mat4lab_core::export::{export_rows_rounded, ExportFormat};
/// let u = [vec![0.8660254037844387, -0.5], vec![-1e-17, 1.0]];
/// assert_eq!(export_rows_rounded(&u, ExportFormat::Rows, 3).unwrap(), "0.866 -0.5; 0.0 1.0");
/// ```
pub fn export_rows_rounded(
    rows: &[Vec<f64>],
    format: ExportFormat,
    decimals: usize,
) -> Result<String, ExportRowsError> {
    let rounded: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| r.iter().map(|x| round_to(*x, decimals)).collect())
        .collect();
    export_rows(&rounded, format)
}

/// True when `format` writes a grid of any shape (row by row: LaTeX, NumPy,
/// CSV and the rows form); the others are 4 × 4 constructors.
pub fn any_shape(format: ExportFormat) -> bool {
    matches!(
        format,
        ExportFormat::Latex | ExportFormat::NumPy | ExportFormat::Csv | ExportFormat::Rows
    )
}

/// Writes a grid of any shape (a 3 × 3 part, a column vector) given by rows,
/// in one of the formats that take any shape ([`any_shape`]); for a 4 × 4
/// grid the text is exactly [`export`]'s.
///
/// ```
/// use mat4lab_core::export::{export_rows, ExportFormat};
/// let u = [vec![0.0, -1.0, 0.0], vec![1.0, 0.0, 0.0], vec![0.0, 0.0, 0.0]];
/// let numpy = export_rows(&u, ExportFormat::NumPy).unwrap();
/// assert!(numpy.contains("[0.0, -1.0, 0.0],"));
/// assert!(export_rows(&[vec![1.0], vec![2.0]], ExportFormat::Csv).unwrap() == "1.0\n2.0");
/// assert!(export_rows(&u, ExportFormat::Glsl).is_err()); // mat4 only
/// ```
pub fn export_rows(rows: &[Vec<f64>], format: ExportFormat) -> Result<String, ExportRowsError> {
    if !any_shape(format) {
        return Err(ExportRowsError::NotAnyShape(format.label()));
    }
    for (row, r) in rows.iter().enumerate() {
        for (col, value) in r.iter().enumerate() {
            if !value.is_finite() {
                return Err(ExportRowsError::NotFinite(ExportError {
                    row,
                    col,
                    value: *value,
                }));
            }
        }
    }
    let line = |r: &Vec<f64>, f: fn(f64) -> String, sep: &str| {
        r.iter().map(|x| f(*x)).collect::<Vec<_>>().join(sep)
    };
    Ok(match format {
        ExportFormat::Latex => format!(
            "% rows: entry (i, j) is M_ij\n\\begin{{bmatrix}}\n{}\n\\end{{bmatrix}}",
            rows.iter()
                .map(|r| format!("  {}", line(r, latex_number, " & ")))
                .collect::<Vec<_>>()
                .join(" \\\\\n")
        ),
        ExportFormat::NumPy => format!(
            "# row-major: a[i][j] is M_ij\nnp.array([\n{}\n])",
            rows.iter()
                .map(|r| format!("    [{}],", line(r, number, ", ")))
                .collect::<Vec<_>>()
                .join("\n")
        ),
        ExportFormat::Csv => rows
            .iter()
            .map(|r| line(r, number, ","))
            .collect::<Vec<_>>()
            .join("\n"),
        _ => rows
            .iter()
            .map(|r| line(r, number, " "))
            .collect::<Vec<_>>()
            .join("; "),
    })
}

/// Why a grid could not be written by [`export_rows`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExportRowsError {
    /// The format is a 4 × 4 constructor.
    #[error("{0} is for 4 × 4 matrices only; use LaTeX, NumPy, CSV or rows")]
    NotAnyShape(&'static str),
    /// An entry is not finite.
    #[error(transparent)]
    NotFinite(#[from] ExportError),
}

/// Longest text [`import`] reads.
pub const MAX_IMPORT_CHARS: usize = 4000;

/// Reads back a matrix written by [`export`] in `format` (not LaTeX): skips
/// comment lines and the constructor's names, reads the 16 numbers, and places
/// them by the format's storage order.
///
/// ```
/// use mat4lab_core::export::{export, import, ExportFormat};
/// use mat4lab_core::{DMat4, DVec3};
/// let m = DMat4::from_translation(DVec3::new(0.1, -2.5, 1e-7));
/// for f in ExportFormat::ALL.into_iter().filter(|f| f.importable()) {
///     assert_eq!(import(&export(&m, f).unwrap(), f).unwrap(), m);
/// }
/// assert!(import("mat4(1, 2)", ExportFormat::Glsl).is_err());
/// ```
pub fn import(text: &str, format: ExportFormat) -> Result<DMat4, ParseError> {
    if !format.importable() {
        return Err(ParseError {
            message: format!(
                "{} cannot be read back; paste the rows instead",
                format.label()
            ),
            position: None,
        });
    }
    let n = text.chars().count();
    if n > MAX_IMPORT_CHARS {
        return Err(ParseError {
            message: format!(
                "the text is {n} characters long; at most {MAX_IMPORT_CHARS} are accepted"
            ),
            position: None,
        });
    }
    let values = scan_numbers(text)?;
    if values.len() != 16 {
        return Err(ParseError {
            message: format!("expected 16 numbers, found {}", values.len()),
            position: values.get(16).map(|(p, _)| *p),
        });
    }
    let mut a = [0.0; 16];
    for (k, (_, v)) in values.iter().enumerate() {
        a[k] = *v;
    }
    Ok(match format.storage_order() {
        StorageOrder::ColumnMajor => DMat4::from_cols_array(&a),
        StorageOrder::RowMajor => DMat4::from_cols_array(&a).transpose(),
    })
}

/// Every number literal in `text` with its character position, skipping
/// comment lines (`//`, `#`, `%`) and identifiers (`mat4x4`, `f32`, `np`).
fn scan_numbers(text: &str) -> Result<Vec<(usize, f64)>, ParseError> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let mut line_start = true;
    while i < chars.len() {
        let c = chars[i];
        if line_start {
            let mut k = i;
            while k < chars.len() && chars[k] != '\n' && chars[k].is_whitespace() {
                k += 1;
            }
            let rest = &chars[k..];
            let is_comment = rest.first() == Some(&'#')
                || rest.first() == Some(&'%')
                || rest.starts_with(&['/', '/']);
            line_start = false;
            if is_comment {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
                continue;
            }
        }
        if c == '\n' {
            line_start = true;
            i += 1;
        } else if c.is_alphabetic() || c == '_' {
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
        } else if c.is_ascii_digit()
            || ((c == '-' || c == '+' || c == '.')
                && chars
                    .get(i + 1)
                    .is_some_and(|d| d.is_ascii_digit() || *d == '.'))
        {
            let start = i;
            i += 1;
            while i < chars.len() {
                let d = chars[i];
                let exp_sign =
                    (d == '-' || d == '+') && matches!(chars.get(i - 1), Some('e' | 'E'));
                if d.is_ascii_digit() || d == '.' || d == 'e' || d == 'E' || exp_sign {
                    i += 1;
                } else {
                    break;
                }
            }
            let literal: String = chars[start..i].iter().collect();
            let value: f64 = literal.parse().map_err(|_| ParseError {
                message: format!("'{literal}' is not a number"),
                position: Some(start),
            })?;
            if !value.is_finite() {
                return Err(ParseError {
                    message: format!("'{literal}' is too large; numbers must be finite"),
                    position: Some(start),
                });
            }
            out.push((start, value));
            if out.len() > 16 {
                break;
            }
        } else {
            i += 1;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::from_rows;

    fn sample() -> DMat4 {
        from_rows([
            [1.0, 2.0, 3.0, 4.0],
            [5.0, 6.0, 7.0, 8.0],
            [9.0, 10.0, 11.0, 12.0],
            [0.0, 0.0, 0.0, 1.0],
        ])
    }

    #[test]
    fn each_format_names_its_order() {
        let m = sample();
        let latex = export(&m, ExportFormat::Latex).unwrap();
        assert!(latex.contains("1.0 & 2.0 & 3.0 & 4.0 \\\\"), "{latex}");
        assert!(latex.contains("\\begin{bmatrix}") && latex.starts_with("% rows"));
        let np = export(&m, ExportFormat::NumPy).unwrap();
        assert!(np.contains("[1.0, 2.0, 3.0, 4.0],"), "{np}");
        let glam_text = export(&m, ExportFormat::Glam).unwrap();
        assert!(glam_text.contains("1.0, 5.0, 9.0, 0.0,"), "{glam_text}");
        assert!(glam_text.contains("column-major"));
        let wgsl = export(&m, ExportFormat::Wgsl).unwrap();
        assert!(
            wgsl.contains("mat4x4<f32>(") && wgsl.contains("4.0, 8.0, 12.0, 1.0\n)"),
            "{wgsl}"
        );
        let set = export(&m, ExportFormat::ThreeSet).unwrap();
        assert!(set.contains("takes rows"), "{set}");
        let el = export(&m, ExportFormat::ThreeElements).unwrap();
        assert!(
            el.contains("fromArray") && el.contains("column-major"),
            "{el}"
        );
        assert_eq!(
            export(&m, ExportFormat::Csv).unwrap(),
            "1.0,2.0,3.0,4.0\n5.0,6.0,7.0,8.0\n9.0,10.0,11.0,12.0\n0.0,0.0,0.0,1.0"
        );
        for f in ExportFormat::ALL {
            assert!(!f.label().is_empty());
        }
    }

    #[test]
    fn grids_of_any_shape_match_the_4x4_forms() {
        let m = sample();
        let rows: Vec<Vec<f64>> = crate::rows(&m).iter().map(|r| r.to_vec()).collect();
        for f in ExportFormat::ALL {
            if any_shape(f) {
                assert_eq!(
                    export_rows(&rows, f).unwrap(),
                    export(&m, f).unwrap(),
                    "{f:?}"
                );
            } else {
                let e = export_rows(&rows, f).unwrap_err();
                assert!(e.to_string().contains("4 × 4 matrices only"), "{e}");
            }
        }
        let column = [vec![1.0], vec![-0.5], vec![1e-7]];
        assert_eq!(
            export_rows(&column, ExportFormat::Latex).unwrap(),
            "% rows: entry (i, j) is M_ij\n\\begin{bmatrix}\n  1.0 \\\\\n  -0.5 \\\\\n  1 \\times 10^{-7}\n\\end{bmatrix}"
        );
        assert_eq!(
            export_rows(&column, ExportFormat::Rows).unwrap(),
            "1.0; -0.5; 1e-7"
        );
        let bad = [vec![0.0, f64::NAN]];
        assert_eq!(
            export_rows(&bad, ExportFormat::Csv)
                .unwrap_err()
                .to_string(),
            "entry M_01 is NaN; only finite numbers can be exported"
        );
    }

    #[test]
    fn latex_writes_powers_of_ten() {
        let m = DMat4::from_scale(glam::DVec3::new(1e-7, 2.5e20, 1.0));
        let latex = export(&m, ExportFormat::Latex).unwrap();
        assert!(latex.contains("1 \\times 10^{-7}"), "{latex}");
        assert!(latex.contains("2.5 \\times 10^{20}"), "{latex}");
    }

    #[test]
    fn rounded_and_non_finite() {
        let m = DMat4::from_rotation_z(std::f64::consts::FRAC_PI_6);
        let text = export_rounded(&m, ExportFormat::Rows, 3).unwrap();
        assert!(text.starts_with("0.866 -0.5 0.0 0.0;"), "{text}");
        let mut bad = DMat4::IDENTITY;
        bad.col_mut(1)[2] = f64::INFINITY;
        let e = export(&bad, ExportFormat::Csv).unwrap_err();
        assert_eq!((e.row, e.col), (2, 1));
    }

    #[test]
    fn import_errors_say_where() {
        let e = import("1,2,3", ExportFormat::Csv).unwrap_err();
        assert!(e.message.contains("found 3"), "{e}");
        let many = vec!["1"; 17].join(",");
        let e = import(&many, ExportFormat::Csv).unwrap_err();
        assert_eq!(e.position, Some(32));
        let e = import("1.2.3", ExportFormat::Csv).unwrap_err();
        assert_eq!(e.position, Some(0));
        assert!(import("x", ExportFormat::Latex).is_err());
    }
}
