//! Lesson `multiply` (tutorial section 1): `M v` and `M N`.

use glam::{DMat4, DVec4};

use super::{Check, LessonInfo, LessonScene, LessonSpec, Moment};
use crate::approx::max_abs_diff4;
use crate::exercise::{Mistake, MistakeKind, Part, column4, grid4};
use crate::from_rows;
use crate::multiply::{apply, product, product_column};
use crate::options::Options;

/// Matrix products.
pub(super) struct Multiply;

/// M, N and v of the options.
fn operands(options: &Options) -> (DMat4, DMat4, DVec4) {
    (
        from_rows(options.m),
        from_rows(options.n),
        DVec4::from_array(options.vector),
    )
}

/// The lesson's id, title, texts and example.
const INFO: LessonInfo = LessonInfo {
    id: "multiply",
    title: "Multiplication",
    text: "Each entry of a product is one row of the left matrix met with one column of the \
     right: four products, added. Hover any entry of MN or M v to see which row and \
     column it uses and the four numbers it adds. MN means \"do N first, then M\": start \
     from \"Turn, then shift\", then switch the model between MN and NM and watch the F \
     land in different places. Type into M, N or v to change them.",
    formula: "(MN)_ij = M_i0 N_0j + M_i1 N_1j + M_i2 N_2j + M_i3 N_3j",
    example: r#"{"lesson": "multiply", "m": "2 0 0 0; 0 1 0 1; 0 0 1 0; 0 0 0 1",
        "n": "1 0.5 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1", "vector": "1 1 0 1"}"#,
};

impl LessonSpec for Multiply {
    fn info(&self) -> &'static LessonInfo {
        &INFO
    }

    fn result(&self, options: &Options) -> Option<DMat4> {
        // Section 1: MN, "N, then M".
        let (m, n, _) = operands(options);
        Some(product(&m, &n))
    }

    fn all_finite(&self, options: &Options) -> bool {
        let (m, n, v) = operands(options);
        let mn = m * n;
        [mn * v, m * v, n * v].iter().all(|x| x.is_finite()) && mn.is_finite()
    }

    fn overflow_subject(&self) -> &'static str {
        "M N, M v or N v"
    }

    fn checks(&self, options: &Options, _moment: &Moment) -> Vec<Check> {
        let (m, n, v) = operands(options);
        let mn = product(&m, &n);
        // Section 1: (MN) v = M (N v), the product is associative.
        let assoc = (apply(&mn, v) - apply(&m, apply(&n, v)))
            .abs()
            .max_element();
        // Column j of MN is M times column j of N.
        let cols = (0..4)
            .map(|j| {
                (product_column(&m, &n, j) - apply(&m, n.col(j)))
                    .abs()
                    .max_element()
            })
            .fold(0.0, f64::max);
        let ident = max_abs_diff4(&product(&DMat4::IDENTITY, &m), &m)
            .max(max_abs_diff4(&product(&m, &DMat4::IDENTITY), &m));
        let order = max_abs_diff4(&mn, &product(&n, &m));
        let commute = if order > super::CHECK_TOL {
            Check::Fact {
                statement: "MN ≠ NM: the order matters here",
                detail: format!(
                    "they differ by up to {order:.3}; pick NM under the view to see it"
                ),
            }
        } else {
            Check::Fact {
                statement: "MN = NM for these two: they commute",
                detail: format!("difference {order:.1e}"),
            }
        };
        vec![
            Check::residual("(MN) v = M (N v): multiplying is associative", assoc),
            Check::residual("column j of MN = M · (column j of N)", cols),
            Check::residual("I M = M = M I", ident),
            commute,
        ]
    }

    fn scene(&self, options: &Options, _moment: &Moment) -> LessonScene {
        LessonScene::model_at(self.result(options).unwrap_or(DMat4::IDENTITY))
    }

    fn parts(&self, options: &Options) -> Vec<Part> {
        let (m, n, v) = operands(options);
        vec![
            Part {
                name: "MN",
                label: "M N (N first, then M)",
                grid: grid4(&product(&m, &n)),
            },
            Part {
                name: "NM",
                label: "N M (M first, then N)",
                grid: grid4(&product(&n, &m)),
            },
            Part {
                name: "Mv",
                label: "M v",
                grid: column4(apply(&m, v)),
            },
        ]
    }

    fn mistakes(&self, options: &Options, part: &str) -> Vec<Mistake> {
        let (m, n, v) = operands(options);
        const ORDER: &str = "The factors are the wrong way round: MN means N first, then M, \
                             so M stands on the left and each entry is a row of M times a \
                             column of N.";
        let entrywise = |a: &DMat4, b: &DMat4| {
            DMat4::from_cols(
                a.x_axis * b.x_axis,
                a.y_axis * b.y_axis,
                a.z_axis * b.z_axis,
                a.w_axis * b.w_axis,
            )
        };
        const ENTRYWISE: &str = "You multiplied entry by entry. An entry of a product is a row \
                                 of the left matrix met with a column of the right: four \
                                 products, added.";
        match part {
            "MN" | "NM" => {
                let (a, b) = if part == "MN" { (m, n) } else { (n, m) };
                vec![
                    Mistake {
                        id: "order",
                        kind: Some(MistakeKind::Order),
                        feedback: ORDER,
                        grid: grid4(&product(&b, &a)),
                    },
                    Mistake {
                        id: "entrywise",
                        kind: None,
                        feedback: ENTRYWISE,
                        grid: grid4(&entrywise(&a, &b)),
                    },
                    Mistake::transposed(&grid4(&product(&a, &b))),
                ]
            }
            "Mv" => vec![Mistake {
                id: "columns-not-rows",
                kind: Some(MistakeKind::Transposed),
                feedback: "This is Mᵀ v: each entry of M v is a row of M met with v, not a \
                           column.",
                grid: column4(apply(&m.transpose(), v)),
            }],
            _ => Vec::new(),
        }
    }
}
