//! Lesson `axis-angle` (tutorial section 5): Rodrigues' formula.

use glam::{DMat3, DMat4};

use super::{Check, LessonInfo, LessonScene, LessonSpec, Moment};
use crate::exercise::{Mistake, MistakeKind, Part, grid3, grid4};
use crate::options::Options;
use crate::rodrigues::{RodriguesParts, UnitAxis};

/// Rodrigues' formula: M from an axis and an angle.
pub(super) struct AxisAngle;

/// Rodrigues' parts for the options' axis at `angle_rad`.
fn parts(options: &Options, angle_rad: f64) -> Option<RodriguesParts> {
    let axis = UnitAxis::new(options.axis).ok()?;
    RodriguesParts::new(axis, angle_rad).ok()
}

/// The lesson's id, title, texts and example.
const INFO: LessonInfo = LessonInfo {
    id: "axis-angle",
    title: "Angle and axis",
    text: "Pick an axis u and an angle α. The matrix U turns a vector x into the cross product \
     u × x; U² is that twice. Rodrigues' formula adds three matrices entry by entry: the \
     identity, U scaled by sin α, and U² scaled by 1 − cos α. Press Play and watch every \
     entry of M follow the turning model. Try α = 0 (M becomes I) and u = 0 0 1 (the \
     familiar rotation about z). Point your right thumb along the axis: for α > 0 the \
     model turns the way your fingers curl.",
    formula: "M = I + (sin α) U + (1 − cos α) U²",
    example: r#"{"lesson": "axis-angle", "axis": "1 1 1", "angle": "120deg"}"#,
};

impl LessonSpec for AxisAngle {
    fn info(&self) -> &'static LessonInfo {
        &INFO
    }

    fn animates(&self) -> bool {
        true
    }

    fn result(&self, options: &Options) -> Option<DMat4> {
        options.rodrigues().map(|p| p.m4())
    }

    fn checks(&self, options: &Options, moment: &Moment) -> Vec<Check> {
        let Some(parts) = parts(options, moment.angle_rad) else {
            return vec![Check::Unavailable {
                reason: "The axis or angle is invalid.".to_owned(),
            }];
        };
        let (m, u) = (parts.m, parts.axis);
        vec![
            Check::residual("M u = u (the axis does not move)", (m * u - u).length()),
            Check::residual(
                "Mᵀ M = I (M is orthogonal)",
                crate::approx::max_abs_diff3(&(m.transpose() * m), &DMat3::IDENTITY),
            ),
            Check::residual("det M = 1 (no mirror)", (m.determinant() - 1.0).abs()),
        ]
    }

    fn scene(&self, options: &Options, moment: &Moment) -> LessonScene {
        let mut scene = LessonScene::default();
        if let Ok(unit) = UnitAxis::new(options.axis) {
            if let Ok(parts) = RodriguesParts::new(unit, moment.angle_rad) {
                scene.world_from_model = parts.m4();
            }
            scene.rotation_axis = Some(unit.get());
            scene.arc_angle_rad = Some(moment.angle_rad);
        }
        scene
    }

    fn parts(&self, options: &Options) -> Vec<Part> {
        let Some(p) = options.rodrigues() else {
            return Vec::new();
        };
        vec![
            Part {
                name: "M",
                label: "M, homogenized",
                grid: grid4(&p.m4()),
            },
            Part {
                name: "U",
                label: "U, the cross-product matrix of u",
                grid: grid3(&p.u),
            },
            Part {
                name: "U2",
                label: "U²",
                grid: grid3(&p.u2),
            },
        ]
    }

    fn mistakes(&self, options: &Options, part: &str) -> Vec<Mistake> {
        let Some(p) = options.rodrigues() else {
            return Vec::new();
        };
        let at = |angle_rad: f64| parts(options, angle_rad).map(|q| grid4(&q.m4()));
        let mut out = Vec::new();
        match part {
            "M" => {
                if let Some(grid) = at(-p.angle_rad) {
                    out.push(Mistake {
                        id: "opposite-angle",
                        kind: Some(MistakeKind::OppositeAngle),
                        feedback: "This turns the other way: the sign of the angle (or the \
                                   hand of the rule) is flipped. Point your right thumb along u: \
                                   a positive α turns the way your fingers curl.",
                        grid,
                    });
                }
                if let Some(grid) = at(p.angle_rad.to_degrees()) {
                    out.push(Mistake {
                        id: "degrees-as-radians",
                        kind: Some(MistakeKind::DegreesAsRadians),
                        feedback: "This is the rotation by the angle's number of degrees read \
                                   as radians: turn degrees into radians (× π/180) before \
                                   taking sin and cos.",
                        grid,
                    });
                }
                if let Some(grid) = at(p.angle_rad.to_radians()) {
                    out.push(Mistake {
                        id: "radians-as-degrees",
                        kind: Some(MistakeKind::DegreesAsRadians),
                        feedback: "This is the rotation by the angle's number of radians read \
                                   as degrees: the angle is already in radians, so take sin and \
                                   cos of it as it is.",
                        grid,
                    });
                }
                let raw = options.axis;
                let u_raw = crate::rodrigues::cross_matrix(raw);
                let (s, c) = p.angle_rad.sin_cos();
                let m = glam::DMat3::IDENTITY + u_raw * s + u_raw * u_raw * (1.0 - c);
                out.push(Mistake {
                    id: "axis-not-normalized",
                    kind: None,
                    feedback: "The axis was used as given, not normalized: Rodrigues' formula \
                               needs the unit axis u = axis / |axis|.",
                    grid: grid4(&crate::homogenize(&m)),
                });
                out.push(Mistake::transposed(&grid4(&p.m4())));
            }
            "U" => out.push(Mistake {
                id: "cross-order",
                kind: Some(MistakeKind::Transposed),
                feedback: "This is −U (U transposed): it computes x × u instead of u × x. \
                           Row i of U x must give component i of u × x.",
                grid: grid3(&(-p.u)),
            }),
            "U2" => {
                let u = p.axis;
                let outer = glam::DMat3::from_cols(u * u.x, u * u.y, u * u.z);
                out.push(Mistake {
                    id: "outer-product",
                    kind: None,
                    feedback: "This is u uᵀ; for a unit u, U² = u uᵀ − I.",
                    grid: grid3(&outer),
                });
            }
            _ => {}
        }
        out
    }
}
