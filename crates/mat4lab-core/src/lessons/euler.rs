//! Lesson `euler` (beyond the tutorial, built on section 5's rotations about
//! one axis): Euler angles in any of the 24 conventions, and gimbal lock.

use glam::{DMat3, DMat4, DVec3};

use super::{Check, GimbalRing, GimbalScene, LessonInfo, LessonScene, LessonSpec, Moment};
use crate::convert::{Axis, EulerFrame, axis_rotation};
use crate::exercise::{Mistake, MistakeKind, Part, grid3, grid4};
use crate::options::Options;
use crate::rotation::EulerConvention;

/// Euler angles: three turns about coordinate axes, and the gimbal that locks.
pub(crate) struct Euler;

/// The lesson's id, title, texts and example.
const INFO: LessonInfo = LessonInfo {
    id: "euler",
    title: "Euler angles",
    text: "Three numbers can describe any rotation: turn about one coordinate axis, then \
     another, then a third. The order matters, and so does which axes are meant: upper-case \
     orders (ZYX) turn about the axes as they have moved, lower-case orders (zyx) about the \
     fixed axes of the world. The rings of the gimbal are the three turns, outer first; the \
     model sits in the inner ring. Drag the middle angle to 90° (or, for an order like ZXZ, \
     to 0°): the inner ring then lies in the plane of the outer one, both turn the model \
     about the same axis, and one of the three freedoms is gone. That is gimbal lock: the \
     matrix is still a perfectly good rotation, only its angles stop being unique.",
    formula: "M = R_A(a) R_B(b) R_C(c)  (intrinsic ABC; extrinsic abc is R_C(c) R_B(b) R_A(a))",
    example: r#"{"lesson": "euler", "euler": "30deg 45deg 60deg", "euler_order": "ZYX"}"#,
};

/// The radii of the gimbal's rings, outer first.
pub const RING_RADII: [f64; 3] = [1.6, 1.38, 1.16];

/// The three elementary rotations of `angles_rad` in `convention`, in the
/// order of the product (left to right), each with its axis.
pub fn factors(convention: EulerConvention, angles_rad: [f64; 3]) -> [(Axis, f64, DMat3); 3] {
    convention
        .nesting()
        .map(|(axis, k)| (axis, angles_rad[k], axis_rotation(axis, angles_rad[k])))
}

/// The gimbal of `angles_rad` in `convention`: each ring's frame is the
/// product of the turns outside it and its own.
pub fn gimbal(convention: EulerConvention, angles_rad: [f64; 3]) -> GimbalScene {
    let f = factors(convention, angles_rad);
    let frames = [f[0].2, f[0].2 * f[1].2, f[0].2 * f[1].2 * f[2].2];
    let ring = |k: usize| GimbalRing {
        world_from_ring: crate::homogenize(&frames[k]),
        axis: f[k].0,
        radius: RING_RADII[k],
    };
    GimbalScene {
        rings: [ring(0), ring(1), ring(2)],
        locked: convention.is_locked(angles_rad[1]),
    }
}

/// The angles after the first `turns` turns (1 to 3) in time order, the
/// later ones still at 0: the first angles of the name, whichever the frame
/// (intrinsic turns the outer rings first, extrinsic the inner ones).
pub fn after_turns(angles_rad: [f64; 3], turns: usize) -> [f64; 3] {
    std::array::from_fn(|k| if k < turns { angles_rad[k] } else { 0.0 })
}

/// The scene of `angles_rad` in `convention`: the model in the inner ring.
pub fn scene_of(convention: EulerConvention, angles_rad: [f64; 3]) -> LessonScene {
    let g = gimbal(convention, angles_rad);
    LessonScene {
        world_from_model: g.rings[2].world_from_ring,
        gimbal: Some(g),
        ..LessonScene::default()
    }
}

/// In gimbal lock, what is left: `(outer, inner, +1 or −1)` with the outer
/// and inner angles' indices, and whether the two turn the same way about
/// the shared axis (only `outer + inner` matters) or opposite ways
/// (`outer − inner`). `None` away from the lock.
pub fn locked_pair(
    convention: EulerConvention,
    angles_rad: [f64; 3],
) -> Option<(usize, usize, f64)> {
    let g = gimbal(convention, angles_rad);
    if !g.locked {
        return None;
    }
    let nest = convention.nesting();
    let world_axis = |k: usize| -> DVec3 {
        // The axis a ring turns about is its frame's axis before its own
        // turn, which that turn leaves in place.
        g.rings[k]
            .world_from_ring
            .transform_vector3(g.rings[k].axis.unit())
    };
    let sign = world_axis(0).dot(world_axis(2)).signum();
    Some((nest[0].1, nest[2].1, sign))
}

/// What gimbal lock takes away, in words, for the lesson's note.
pub fn lock_text(convention: EulerConvention, angles_rad: [f64; 3]) -> Option<String> {
    let (outer, inner, sign) = locked_pair(convention, angles_rad)?;
    let names = ["a", "b", "c"];
    let nest = convention.nesting();
    let op = if sign >= 0.0 { "+" } else { "−" };
    Some(format!(
        "Gimbal lock: with b = {:.1}°, the inner ring (about {}) lies in the plane of the outer \
         ring (about {}). Both now turn the model about the same axis, so only {} {op} {} \
         matters: changing {} does what changing {} does, and one freedom is lost. The matrix \
         is still a rotation; its Euler angles are no longer unique.",
        angles_rad[1].to_degrees(),
        nest[2].0.letter(),
        nest[0].0.letter(),
        names[outer],
        names[inner],
        names[inner],
        names[outer],
    ))
}

impl LessonSpec for Euler {
    fn info(&self) -> &'static LessonInfo {
        &INFO
    }

    fn result(&self, options: &Options) -> Option<DMat4> {
        options
            .euler_order
            .to_matrix(options.euler_rad)
            .ok()
            .map(|m| crate::homogenize(&m))
    }

    fn checks(&self, options: &Options, _moment: &Moment) -> Vec<Check> {
        let conv = options.euler_order;
        let Ok(m) = conv.to_matrix(options.euler_rad) else {
            return vec![Check::Unavailable {
                reason: "An Euler angle is not a finite number.".to_owned(),
            }];
        };
        let f = factors(conv, options.euler_rad);
        let product = f[0].2 * f[1].2 * f[2].2;
        let round_trip = conv
            .angles(&m)
            .and_then(|angles| conv.to_matrix(angles))
            .map_or(f64::NAN, |back| crate::approx::max_abs_diff3(&back, &m));
        let mut checks = vec![
            Check::residual(
                "M is the product of the three turns, outer ring first",
                crate::approx::max_abs_diff3(&product, &m),
            ),
            Check::residual("M → Euler angles → M gives M back", round_trip),
            Check::residual(
                "Mᵀ M = I (M is orthogonal)",
                crate::approx::max_abs_diff3(&(m.transpose() * m), &DMat3::IDENTITY),
            ),
            Check::residual("det M = 1 (no mirror)", (m.determinant() - 1.0).abs()),
        ];
        if let Some(text) = lock_text(conv, options.euler_rad) {
            checks.push(Check::Fact {
                statement: "Gimbal lock",
                detail: text,
            });
        }
        checks
    }

    fn scene(&self, options: &Options, _moment: &Moment) -> LessonScene {
        scene_of(options.euler_order, options.euler_rad)
    }

    fn parts(&self, options: &Options) -> Vec<Part> {
        let Some(m) = self.result(options) else {
            return Vec::new();
        };
        let f = factors(options.euler_order, options.euler_rad);
        vec![
            Part {
                name: "M",
                label: "M, homogenized",
                grid: grid4(&m),
            },
            Part {
                name: "R1",
                label: "the first factor of the product (outer ring)",
                grid: grid3(&f[0].2),
            },
            Part {
                name: "R2",
                label: "the second factor (middle ring)",
                grid: grid3(&f[1].2),
            },
            Part {
                name: "R3",
                label: "the third factor (inner ring)",
                grid: grid3(&f[2].2),
            },
        ]
    }

    fn mistakes(&self, options: &Options, part: &str) -> Vec<Mistake> {
        let conv = options.euler_order;
        let angles = options.euler_rad;
        let Some(m) = self.result(options) else {
            return Vec::new();
        };
        let mut out = Vec::new();
        match part {
            "M" => {
                let other = EulerConvention {
                    frame: match conv.frame {
                        EulerFrame::Intrinsic => EulerFrame::Extrinsic,
                        EulerFrame::Extrinsic => EulerFrame::Intrinsic,
                    },
                    ..conv
                };
                if let Ok(grid) = other.to_matrix(angles) {
                    out.push(Mistake {
                        id: "frame-swapped",
                        kind: Some(MistakeKind::Order),
                        feedback: "This multiplies the three turns in the reverse order: it reads \
                                   the order about the fixed axes where the moving ones are meant \
                                   (or the other way). Upper case (XYZ) is intrinsic, \
                                   M = Rx Ry Rz; lower case (xyz) is extrinsic, M = Rz Ry Rx.",
                        grid: grid4(&crate::homogenize(&grid)),
                    });
                }
                if let Ok(grid) = conv.to_matrix([angles[2], angles[1], angles[0]]) {
                    out.push(Mistake {
                        id: "angles-swapped",
                        kind: None,
                        feedback: "The first and last angles are swapped: each angle belongs to \
                                   the axis in the same place of the order.",
                        grid: grid4(&crate::homogenize(&grid)),
                    });
                }
                if let Ok(grid) = conv.to_matrix(angles.map(f64::to_degrees)) {
                    out.push(Mistake {
                        id: "degrees-as-radians",
                        kind: Some(MistakeKind::DegreesAsRadians),
                        feedback: "These are the angles' numbers of degrees read as radians: \
                                   turn degrees into radians (× π/180) before taking sin and cos.",
                        grid: grid4(&crate::homogenize(&grid)),
                    });
                }
                if let Ok(grid) = conv.to_matrix(angles.map(f64::to_radians)) {
                    out.push(Mistake {
                        id: "radians-as-degrees",
                        kind: Some(MistakeKind::DegreesAsRadians),
                        feedback: "These are the angles' numbers of radians read as degrees: the \
                                   angles are in radians already; take sin and cos of them as \
                                   they are.",
                        grid: grid4(&crate::homogenize(&grid)),
                    });
                }
                out.push(Mistake::transposed(&grid4(&m)));
            }
            "R1" | "R2" | "R3" => {
                let k = match part {
                    "R1" => 0,
                    "R2" => 1,
                    _ => 2,
                };
                let f = factors(conv, angles);
                out.push(Mistake {
                    id: "sine-sign",
                    kind: Some(MistakeKind::OppositeAngle),
                    feedback: "The sines have swapped signs: this turns the other way. For a \
                               turn about x, row 1 is (0, cos, −sin) and row 2 is (0, sin, cos).",
                    grid: grid3(&f[k].2.transpose()),
                });
            }
            _ => {}
        }
        out
    }
}
