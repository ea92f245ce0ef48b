//! Lesson `homogeneous` (tutorial section 2): a point gets w = 1, a direction
//! w = 0, a 3 × 3 matrix is homogenized, and `T M = [M t; 0 1]`.

use egui::{RichText, Ui};
use glam::{DMat3, DVec3};
use mat4lab_core::homogeneous::{direction, point, translation, world_from_model};
use mat4lab_core::options::{Options, Panel};
use mat4lab_core::{approx::max_abs_diff4, homogenize, parse, rows, rows3};
use mat4lab_render::SceneParams;

use super::axis_angle::RigidFields;
use super::{CHECK_TOL, LessonCtx, W3, W4, check_row, column, format_vector};
use crate::fields::{ParsedField, note};
use crate::matrix_ui::matrix_grid;

/// The homogeneous lesson's own field: the vector p shown as a point and as a
/// direction (not an option: it only illustrates, it changes no matrix).
pub(crate) struct HomogeneousLesson {
    p_field: ParsedField,
    p: DVec3,
}

impl Default for HomogeneousLesson {
    fn default() -> Self {
        let p = DVec3::new(1.0, 1.0, 0.0);
        Self {
            p_field: ParsedField::new(format_vector(p.to_array())),
            p,
        }
    }
}

impl HomogeneousLesson {
    /// The lesson. Returns true when the options changed.
    pub fn ui(&mut self, rigid: &mut RigidFields, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        let mut changed = false;
        if cx.editable() {
            changed |= rigid.axis_angle_ui(ui, cx);
            changed |= rigid.translation_ui(ui, cx);
            ui.add_space(4.0);
            ui.label(RichText::new("A vector p, as a point and as a direction").strong());
            if let Some(p) = self.p_field.ui(ui, "Vector p", 120.0, true, |t| {
                parse::parse_vector::<3>(t).map_err(|e| e.to_string())
            }) {
                self.p = DVec3::from_array(p);
            }
            ui.separator();
        }
        let Some(r) = cx.options.rodrigues() else {
            super::error_text(ui, "The axis or angle is invalid.");
            return changed;
        };
        let m3 = r.m;
        let t = cx.options.translation;
        let tm = world_from_model(&m3, t);
        let (pt, dir) = (point(self.p), direction(self.p));
        if cx.shows(Panel::Matrix) {
            super::flow(ui, W3 + W4, |ui| {
                matrix_grid(ui, "M3", "M (3 × 3, the rotation)", &rows3(&m3), None);
                matrix_grid(ui, "M", "M homogenized", &rows(&homogenize(&m3)), None);
            });
            ui.add_space(4.0);
            let hl = cx
                .hovered_column
                .map(|_| ui.visuals().selection.stroke.color);
            super::flow(ui, 2.0 * W4, |ui| {
                matrix_grid(
                    ui,
                    "T",
                    "T (translation by t)",
                    &rows(&translation(t)),
                    None,
                );
                matrix_grid(ui, "TM", "TM = [M t; 0 1] (M, then T)", &rows(&tm), hl);
            });
            note(
                ui,
                "The upper-left 3 × 3 block of TM is M, the last column holds t, the last row is 0 0 0 1.",
            );
            ui.add_space(4.0);
            super::flow(ui, 4.0 * 110.0, |ui| {
                matrix_grid(ui, "point p", "point (p, 1)", &column(pt.to_array()), None);
                matrix_grid(
                    ui,
                    "TM point",
                    "TM (p, 1)",
                    &column((tm * pt).to_array()),
                    None,
                );
                matrix_grid(
                    ui,
                    "direction p",
                    "direction (p, 0)",
                    &column(dir.to_array()),
                    None,
                );
                matrix_grid(
                    ui,
                    "TM direction",
                    "TM (p, 0)",
                    &column((tm * dir).to_array()),
                    None,
                );
            });
        }
        if cx.shows(Panel::Checks) {
            ui.separator();
            checks_ui(ui, &m3, t, self.p);
        }
        changed
    }
}

fn checks_ui(ui: &mut Ui, m3: &DMat3, t: DVec3, p: DVec3) {
    ui.label(RichText::new("Checks").strong());
    let tm = world_from_model(m3, t);
    // Section 2: the product T·M equals the block matrix [M t; 0 1].
    let block = max_abs_diff4(&(translation(t) * homogenize(m3)), &tm);
    check_row(ui, "T · M = [M t; 0 1]", block, CHECK_TOL);
    let moved = (translation(t) * point(p) - point(p + t))
        .abs()
        .max_element();
    check_row(
        ui,
        "T (p, 1) = (p + t, 1): points move by t",
        moved,
        CHECK_TOL,
    );
    let still = (translation(t) * direction(p) - direction(p))
        .abs()
        .max_element();
    check_row(
        ui,
        "T (p, 0) = (p, 0): directions do not move",
        still,
        CHECK_TOL,
    );
    let rot = (tm * direction(p) - direction(*m3 * p)).abs().max_element();
    check_row(
        ui,
        "TM (p, 0) = (M p, 0): a direction only turns",
        rot,
        CHECK_TOL,
    );
}

/// The scene: the model under TM, with the rotation axis.
pub(crate) fn scene(options: &Options, params: &mut SceneParams) {
    if let Some(tm) = options.world_from_model() {
        params.world_from_model = tm;
    }
    if let Some(r) = options.rodrigues() {
        params.rotation_axis = Some(r.axis);
        params.arc_angle_rad = Some(r.angle_rad);
    }
}

/// The lesson text.
pub(crate) fn text_ui(ui: &mut Ui) {
    super::lesson_text(
        ui,
        "A 3 × 3 matrix can turn space but never shift it, because it always keeps the \
         origin in place. Adding a fourth coordinate fixes that: a point gets w = 1, a \
         rotation M gets an extra row and column of zeros with a 1 in the corner, and a \
         shift by t becomes the matrix T with t in its last column. Change t and watch \
         TM (p, 1) follow while TM (p, 0) does not: a direction has w = 0, so the shift \
         never reaches it. Change the angle and watch the block M inside TM.",
        "TM = [M t; 0 1],   point (p, 1),   direction (p, 0)",
    );
}
