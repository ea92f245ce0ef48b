//! Lesson `homogeneous` (tutorial section 2): a point gets w = 1, a direction
//! w = 0, a 3 × 3 matrix is homogenized, and `T M = [M t; 0 1]`.

use egui::{RichText, Ui};
use glam::DVec3;
use mat4lab_core::homogeneous::{direction, point, translation, world_from_model};
use mat4lab_core::lessons::{DEFAULT_POINT, Moment};
use mat4lab_core::options::{Options, Panel};
use mat4lab_core::{homogenize, parse, rows, rows3};

use super::axis_angle::RigidFields;
use super::{LessonCtx, LessonView, W3, W4, column, format_vector};
use crate::fields::{ParsedField, note};
use crate::matrix_ui::matrix_grid;

/// The homogeneous lesson's own field: the vector p shown as a point and as a
/// direction (not an option: it only illustrates, it changes no matrix).
pub(crate) struct HomogeneousLesson {
    p_field: ParsedField,
    p: DVec3,
    /// The axis, angle and translation fields.
    rigid: RigidFields,
}

impl Default for HomogeneousLesson {
    fn default() -> Self {
        let p = DEFAULT_POINT;
        Self {
            p_field: ParsedField::new(format_vector(p.to_array())),
            p,
            rigid: RigidFields::default(),
        }
    }
}

impl LessonView for HomogeneousLesson {
    fn refresh(&mut self, options: &Options) {
        self.rigid.refresh(options);
    }

    fn moment(&self, _options: &Options, shown_angle_rad: f64) -> Moment {
        Moment {
            angle_rad: shown_angle_rad,
            point: self.p,
        }
    }

    /// The lesson. Returns true when the options changed.
    fn ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        let rigid = &mut self.rigid;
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
            super::lesson_checks_ui(ui, cx.options, &self.moment(cx.options, cx.shown_angle_rad));
        }
        changed
    }
}
