//! Lesson `basis` (tutorial section 4): M = S Rᵀ takes one orthonormal frame
//! onto another.

use glam::{DMat3, DMat4};

use super::{Check, LessonInfo, LessonScene, LessonSpec, Moment};
use crate::exercise::{Mistake, MistakeKind, Part, grid3, grid4};
use crate::options::Options;

/// A rotation from two orthonormal pairs.
pub(super) struct Basis;

/// The lesson's id, title, texts and example.
const INFO: LessonInfo = LessonInfo {
    id: "basis",
    title: "Orthonormal basis",
    text: "Two unit vectors u and v at right angles, together with w = u × v, make a frame; so \
     do a and b with a × b. R holds the first frame as columns and S the second. Rᵀ \
     takes u, v, w back to the x, y, z axes, and S carries the axes onto a, b, a × b, \
     so S Rᵀ takes u to a and v to b. Pick a start, then type your own pairs: the \
     checks confirm M u = a and M v = b, and the model's arrows show the columns of M.",
    formula: "w = u × v,   R = [u v w],   S = [a b a×b],   M = S Rᵀ",
    example: r#"{"lesson": "basis", "u": "0.6 0.8 0", "v": "-0.8 0.6 0", "a": "0 0 1", "b": "1 0 0"}"#,
};

impl LessonSpec for Basis {
    fn info(&self) -> &'static LessonInfo {
        &INFO
    }

    fn result(&self, options: &Options) -> Option<DMat4> {
        options.basis().map(|b| b.m4())
    }

    fn checks(&self, options: &Options, _moment: &Moment) -> Vec<Check> {
        let Some(br) = options.basis() else {
            return vec![Check::Unavailable {
                reason: "The vectors are not two orthonormal pairs.".to_owned(),
            }];
        };
        let w_image = (br.m * br.w - br.a_cross_b).length();
        let orth = crate::approx::max_abs_diff3(&(br.m.transpose() * br.m), &DMat3::IDENTITY);
        vec![
            Check::residual("M u = a", br.mu_error()),
            Check::residual("M v = b", br.mv_error()),
            Check::residual("M (u × v) = a × b", w_image),
            Check::residual("Mᵀ M = I (M is a rotation)", orth),
            Check::residual("det M = 1 (no mirror)", (br.m.determinant() - 1.0).abs()),
        ]
    }

    fn scene(&self, options: &Options, _moment: &Moment) -> LessonScene {
        LessonScene::model_at(self.result(options).unwrap_or(DMat4::IDENTITY))
    }

    fn parts(&self, options: &Options) -> Vec<Part> {
        let Some(br) = options.basis() else {
            return Vec::new();
        };
        vec![
            Part {
                name: "M",
                label: "M = S Rᵀ, homogenized",
                grid: grid4(&br.m4()),
            },
            Part {
                name: "R",
                label: "R = [u v w]",
                grid: grid3(&br.r),
            },
            Part {
                name: "S",
                label: "S = [a b a×b]",
                grid: grid3(&br.s),
            },
        ]
    }

    fn mistakes(&self, options: &Options, part: &str) -> Vec<Mistake> {
        let Some(br) = options.basis() else {
            return Vec::new();
        };
        const COLUMNS: &str = "The vectors go in as columns, not rows: column j of R is \
                               where R takes axis j.";
        match part {
            "M" => vec![
                Mistake {
                    id: "backwards",
                    kind: Some(MistakeKind::Transposed),
                    feedback: "This is R Sᵀ, which takes a and b back to u and v. M = S Rᵀ: \
                               Rᵀ takes u, v, w to the axes first, then S takes the axes to a, \
                               b, a × b.",
                    grid: grid4(&crate::homogenize(&(br.r * br.s.transpose()))),
                },
                Mistake {
                    id: "no-transpose",
                    kind: None,
                    feedback: "R must be transposed: Rᵀ takes u, v, w to the axes, and R would \
                               take the axes to u, v, w.",
                    grid: grid4(&crate::homogenize(&(br.s * br.r))),
                },
            ],
            "R" => vec![Mistake {
                id: "rows-not-columns",
                kind: Some(MistakeKind::Transposed),
                feedback: COLUMNS,
                grid: grid3(&br.r.transpose()),
            }],
            "S" => vec![Mistake {
                id: "rows-not-columns",
                kind: Some(MistakeKind::Transposed),
                feedback: COLUMNS,
                grid: grid3(&br.s.transpose()),
            }],
            _ => Vec::new(),
        }
    }
}
