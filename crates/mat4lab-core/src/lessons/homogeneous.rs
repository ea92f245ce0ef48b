//! Lesson `homogeneous` (tutorial section 2): a point gets w = 1, a direction
//! w = 0, a 3 × 3 matrix is homogenized, and `T M = [M t; 0 1]`.

use glam::{DMat4, DVec3};

use super::{Check, LessonInfo, LessonScene, LessonSpec, Moment};
use crate::exercise::{Mistake, MistakeKind, Part, grid4};
use crate::homogeneous::{direction, point, translation, world_from_model};
use crate::options::Options;
use crate::{approx::max_abs_diff4, homogenize};

/// The vector p the lesson first shows as a point and as a direction.
pub const DEFAULT_POINT: DVec3 = DVec3::new(1.0, 1.0, 0.0);

/// Homogeneous coordinates: T M.
pub(super) struct Homogeneous;

/// The lesson's id, title, texts and example.
const INFO: LessonInfo = LessonInfo {
    id: "homogeneous",
    title: "Homogeneous coordinates",
    text: "A 3 × 3 matrix can turn space but never shift it, because it always keeps the \
     origin in place. Adding a fourth coordinate fixes that: a point gets w = 1, a \
     rotation M gets an extra row and column of zeros with a 1 in the corner, and a \
     shift by t becomes the matrix T with t in its last column. Change t and watch \
     TM (p, 1) follow while TM (p, 0) does not: a direction has w = 0, so the shift \
     never reaches it. Change the angle and watch the block M inside TM.",
    formula: "TM = [M t; 0 1],   point (p, 1),   direction (p, 0)",
    example: r#"{"lesson": "homogeneous", "axis": "0 1 0", "angle": "45deg", "translation": "1 0.5 0"}"#,
};

impl LessonSpec for Homogeneous {
    fn info(&self) -> &'static LessonInfo {
        &INFO
    }

    fn result(&self, options: &Options) -> Option<DMat4> {
        options.world_from_model()
    }

    fn checks(&self, options: &Options, moment: &Moment) -> Vec<Check> {
        let Some(r) = options.rodrigues() else {
            return vec![Check::Unavailable {
                reason: "The axis or angle is invalid.".to_owned(),
            }];
        };
        let (m3, t, p) = (r.m, options.translation, moment.point);
        let tm = world_from_model(&m3, t);
        // Section 2: the product T·M equals the block matrix [M t; 0 1].
        let block = max_abs_diff4(&(translation(t) * homogenize(&m3)), &tm);
        let moved = (translation(t) * point(p) - point(p + t))
            .abs()
            .max_element();
        let still = (translation(t) * direction(p) - direction(p))
            .abs()
            .max_element();
        let turned = (tm * direction(p) - direction(m3 * p)).abs().max_element();
        vec![
            Check::residual("T · M = [M t; 0 1]", block),
            Check::residual("T (p, 1) = (p + t, 1): points move by t", moved),
            Check::residual("T (p, 0) = (p, 0): directions do not move", still),
            Check::residual("TM (p, 0) = (M p, 0): a direction only turns", turned),
        ]
    }

    fn scene(&self, options: &Options, _moment: &Moment) -> LessonScene {
        let mut scene = LessonScene::default();
        if let Some(tm) = options.world_from_model() {
            scene.world_from_model = tm;
        }
        if let Some(r) = options.rodrigues() {
            scene.rotation_axis = Some(r.axis);
            scene.arc_angle_rad = Some(r.angle_rad);
        }
        scene
    }

    fn parts(&self, options: &Options) -> Vec<Part> {
        let Some(r) = options.rodrigues() else {
            return Vec::new();
        };
        let t = options.translation;
        vec![
            Part {
                name: "TM",
                label: "TM = [M t; 0 1]",
                grid: grid4(&world_from_model(&r.m, t)),
            },
            Part {
                name: "T",
                label: "T, the translation by t",
                grid: grid4(&translation(t)),
            },
        ]
    }

    fn mistakes(&self, options: &Options, part: &str) -> Vec<Mistake> {
        let Some(r) = options.rodrigues() else {
            return Vec::new();
        };
        let t = options.translation;
        match part {
            "TM" => vec![
                Mistake {
                    id: "order",
                    kind: Some(MistakeKind::Order),
                    feedback: "This is M T: the shift comes first and is then turned, so the \
                               last column is M t. T M turns first and then shifts: its last \
                               column is t itself.",
                    grid: grid4(&(homogenize(&r.m) * translation(t))),
                },
                Mistake {
                    id: "translation-in-last-row",
                    kind: Some(MistakeKind::Transposed),
                    feedback: "t belongs in the last column, not the last row: with column \
                               vectors (v′ = M v) the last column is what a point with w = 1 \
                               picks up.",
                    grid: crate::exercise::transposed(&grid4(&world_from_model(&r.m, t))),
                },
            ],
            "T" => vec![Mistake::transposed(&grid4(&translation(t)))],
            _ => Vec::new(),
        }
    }
}
