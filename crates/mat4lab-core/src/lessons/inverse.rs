//! Lesson `inverse` (tutorial section 3): `(TM)⁻¹ = Mᵀ T⁻¹`, checked against
//! the general inverse.

use glam::DMat4;

use super::{Check, LessonInfo, LessonScene, LessonSpec, Moment};
use crate::approx::max_abs_diff4;
use crate::convert::ROTATION_TOL;
use crate::exercise::{Mistake, MistakeKind, Part, column, grid4};
use crate::inverse::{compare_inverses, orthonormality_error, rigid_inverse};
use crate::options::Options;

/// Inverses of rigid transforms.
pub(super) struct Inverse;

/// The lesson's id, title, texts and example.
const INFO: LessonInfo = LessonInfo {
    id: "inverse",
    title: "Inverses",
    text: "To undo \"turn by M, then shift by t\", shift back by −t first and then turn back. \
     Turning back is cheap: for a rotation, the inverse is the transpose, Mᵀ, the same \
     numbers mirrored across the diagonal. Multiply the two undo steps and the last \
     column becomes −Mᵀ t, spelled out below. Change the angle or t and compare with \
     the general inverse, which knows nothing about rotations: the two agree to within \
     rounding, and the checks show how small that rounding is.",
    formula: "(TM)⁻¹ = M⁻¹ T⁻¹ = Mᵀ T(−t) = [Mᵀ  −Mᵀt; 0 1]",
    example: r#"{"lesson": "inverse", "axis": "0 0 1", "angle": "60deg", "translation": "2 0 0"}"#,
};

impl LessonSpec for Inverse {
    fn info(&self) -> &'static LessonInfo {
        &INFO
    }

    fn result(&self, options: &Options) -> Option<DMat4> {
        // Section 3: (TM)⁻¹ = Mᵀ T⁻¹; Rodrigues' M is orthonormal to rounding.
        let tm = options.world_from_model()?;
        rigid_inverse(&tm, ROTATION_TOL).ok().map(|r| r.inverse)
    }

    fn checks(&self, options: &Options, _moment: &Moment) -> Vec<Check> {
        let Some(tm) = options.world_from_model() else {
            return vec![Check::Unavailable {
                reason: "The axis or angle is invalid.".to_owned(),
            }];
        };
        let cmp = compare_inverses(&tm, ROTATION_TOL);
        let mut out = Vec::new();
        if let Ok(r) = &cmp.rigid {
            out.push(Check::residual(
                "Mᵀ M = I (M is a rotation, so M⁻¹ = Mᵀ)",
                orthonormality_error(&r.m),
            ));
        }
        out.push(match cmp.rigid_residual {
            Some(res) => Check::residual("(TM)(TM)⁻¹ = I with the rigid inverse", res),
            None => Check::Unavailable {
                reason: "The rigid inverse does not apply.".to_owned(),
            },
        });
        if let Some(res) = cmp.general_residual {
            out.push(Check::residual(
                "(TM)(TM)⁻¹ = I with the general inverse",
                res,
            ));
        }
        if let (Ok(r), Ok(g)) = (&cmp.rigid, &cmp.general) {
            out.push(Check::residual(
                "rigid inverse = general inverse",
                max_abs_diff4(&r.inverse, g),
            ));
        }
        if let Ok(r) = &cmp.rigid {
            let back = max_abs_diff4(&(r.inverse * tm), &DMat4::IDENTITY);
            out.push(Check::residual("(TM)⁻¹ (TM) = I too (undo after do)", back));
        }
        out
    }

    fn scene(&self, options: &Options, _moment: &Moment) -> LessonScene {
        LessonScene::model_at(self.result(options).unwrap_or(DMat4::IDENTITY))
    }

    fn parts(&self, options: &Options) -> Vec<Part> {
        let Some(tm) = options.world_from_model() else {
            return Vec::new();
        };
        let Ok(r) = rigid_inverse(&tm, ROTATION_TOL) else {
            return Vec::new();
        };
        vec![
            Part {
                name: "inverse",
                label: "(TM)⁻¹",
                grid: grid4(&r.inverse),
            },
            Part {
                name: "-Mt t",
                label: "−Mᵀ t, the inverse's last column",
                grid: column(&r.last_column.to_array()),
            },
        ]
    }

    fn mistakes(&self, options: &Options, part: &str) -> Vec<Mistake> {
        let Some(tm) = options.world_from_model() else {
            return Vec::new();
        };
        let Ok(r) = rigid_inverse(&tm, ROTATION_TOL) else {
            return Vec::new();
        };
        let (m, mt, t) = (r.m, r.m_transpose, r.t);
        let block = |rot: glam::DMat3, col: glam::DVec3| {
            grid4(&crate::homogeneous::world_from_model(&rot, col))
        };
        let col3 = |v: glam::DVec3| column(&v.to_array());
        const NOT_TURNED: &str = "The last column is −t, but undoing shifts back first and \
                                  then turns back, so the shift is turned too: −Mᵀ t.";
        const NOT_TRANSPOSED: &str = "The rotation is not inverted: for a rotation the \
                                      inverse is the transpose, so the block is Mᵀ and the \
                                      last column −Mᵀ t.";
        const SIGN: &str = "The last column has the wrong sign: shifting back is by −t, \
                            turned by Mᵀ: −Mᵀ t.";
        match part {
            "inverse" => vec![
                Mistake {
                    id: "translation-not-rotated",
                    kind: Some(MistakeKind::TranslationNotRotated),
                    feedback: NOT_TURNED,
                    grid: block(mt, -t),
                },
                Mistake {
                    id: "rotation-not-inverted",
                    kind: None,
                    feedback: NOT_TRANSPOSED,
                    grid: block(m, -t),
                },
                Mistake {
                    id: "rotation-not-inverted",
                    kind: None,
                    feedback: NOT_TRANSPOSED,
                    grid: block(m, -(m * t)),
                },
                Mistake {
                    id: "sign",
                    kind: None,
                    feedback: SIGN,
                    grid: block(mt, mt * t),
                },
                Mistake::transposed(&grid4(&r.inverse)),
            ],
            "-Mt t" => vec![
                Mistake {
                    id: "translation-not-rotated",
                    kind: Some(MistakeKind::TranslationNotRotated),
                    feedback: NOT_TURNED,
                    grid: col3(-t),
                },
                Mistake {
                    id: "rotation-not-inverted",
                    kind: None,
                    feedback: NOT_TRANSPOSED,
                    grid: col3(-(m * t)),
                },
                Mistake {
                    id: "sign",
                    kind: None,
                    feedback: SIGN,
                    grid: col3(mt * t),
                },
            ],
            _ => Vec::new(),
        }
    }
}
