//! Lesson `inverse` (tutorial section 3): `(TM)⁻¹ = Mᵀ T⁻¹`, its last column
//! `−Mᵀ t` spelled out, checked against the general inverse.

use egui::{RichText, Ui};
use mat4lab_core::convert::ROTATION_TOL;
use mat4lab_core::inverse::{RigidInverse, compare_inverses};
use mat4lab_core::options::{Options, Panel};
use mat4lab_core::{rows, rows3};
use mat4lab_render::SceneParams;

use super::axis_angle::RigidFields;
use super::{LessonCtx, LessonView, W1, W3, W4, column};
use crate::matrix_ui::{format_entry, matrix_grid, sub};

/// What the 3D view puts the model under.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
enum ViewOf {
    /// `(TM)⁻¹`, the lesson's matrix.
    #[default]
    Inverse,
    /// `TM`.
    Forward,
    /// `(TM)⁻¹ (TM)`: back where it started.
    Both,
}

/// The inverse lesson's view choice.
#[derive(Default)]
pub(crate) struct InverseLesson {
    view_of: ViewOf,
    /// The axis, angle and translation fields.
    rigid: RigidFields,
}

impl LessonView for InverseLesson {
    fn refresh(&mut self, options: &Options) {
        self.rigid.refresh(options);
    }

    /// The lesson. Returns true when the options changed.
    fn ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        let rigid = &mut self.rigid;
        let mut changed = false;
        if cx.editable() {
            changed |= rigid.axis_angle_ui(ui, cx);
            changed |= rigid.translation_ui(ui, cx);
            ui.separator();
        }
        let Some(tm) = cx.options.world_from_model() else {
            super::error_text(ui, "The axis or angle is invalid.");
            return changed;
        };
        let cmp = compare_inverses(&tm, ROTATION_TOL);
        if cx.shows(Panel::Matrix) {
            ui.label(RichText::new("TM: rotate by M, then translate by t").strong());
            super::flow(ui, 2.0 * W4, |ui| {
                matrix_grid(ui, "TM", "TM", &rows(&tm), None);
                if let Ok(r) = &cmp.rigid {
                    matrix_grid(
                        ui,
                        "T⁻¹",
                        "T⁻¹ (translate by −t)",
                        &rows(&r.t_inverse),
                        None,
                    );
                }
            });
            match &cmp.rigid {
                Ok(r) => rigid_ui(ui, r),
                Err(e) => super::error_text(ui, &format!("No rigid inverse: {e}")),
            }
            match &cmp.general {
                Ok(g) => {
                    ui.add_space(4.0);
                    matrix_grid(
                        ui,
                        "general inverse",
                        "The general inverse (by cofactors), to compare",
                        &rows(g),
                        None,
                    );
                }
                Err(e) => super::error_text(ui, &format!("No general inverse: {e}")),
            }
        }
        if cx.shows(Panel::View) {
            ui.horizontal_wrapped(|ui| {
                ui.label("The model shows:");
                ui.selectable_value(&mut self.view_of, ViewOf::Inverse, "(TM)⁻¹");
                ui.selectable_value(&mut self.view_of, ViewOf::Forward, "TM");
                ui.selectable_value(&mut self.view_of, ViewOf::Both, "TM, then (TM)⁻¹");
            });
        }
        if cx.shows(Panel::Checks) {
            ui.separator();
            super::lesson_checks_ui(ui, cx.options, &self.moment(cx.options, cx.shown_angle_rad));
        }
        changed
    }

    /// The scene: the model under (TM)⁻¹ (or TM, or both in turn).
    fn adjust_scene(&self, options: &Options, params: &mut SceneParams) {
        let Some(tm) = options.world_from_model() else {
            return;
        };
        let inverse = options.result().unwrap_or(glam::DMat4::IDENTITY);
        params.world_from_model = match self.view_of {
            ViewOf::Inverse => inverse,
            ViewOf::Forward => tm,
            ViewOf::Both => inverse * tm,
        };
    }
}

fn rigid_ui(ui: &mut Ui, r: &RigidInverse) {
    ui.add_space(4.0);
    super::flow(ui, 2.0 * W3 + 40.0, |ui| {
        matrix_grid(ui, "M", "M (upper-left block)", &rows3(&r.m), None);
        matrix_grid(
            ui,
            "Mᵀ",
            "Mᵀ (rows become columns)",
            &rows3(&r.m_transpose),
            None,
        );
    });
    ui.add_space(4.0);
    ui.label(RichText::new("The last column, −Mᵀ t, entry by entry:").strong());
    let m = rows3(&r.m);
    let t = r.t.to_array();
    for (i, value) in r.last_column.to_array().iter().enumerate() {
        let symbolic = (0..3)
            .map(|k| format!("M{}{} t{}", sub(k), sub(i), sub(k)))
            .collect::<Vec<_>>()
            .join(" − ");
        let numeric = (0..3)
            .map(|k| format!("({})·({})", format_entry(m[k][i]), format_entry(t[k])))
            .collect::<Vec<_>>()
            .join(" − ");
        ui.label(
            RichText::new(format!(
                "(−Mᵀ t){} = −{symbolic} = −{numeric} = {}",
                sub(i),
                format_entry(*value)
            ))
            .monospace()
            .small(),
        );
    }
    ui.add_space(4.0);
    super::flow(ui, W1 + W4, |ui| {
        matrix_grid(ui, "−Mᵀt", "−Mᵀ t", &column(r.last_column.to_array()), None);
        matrix_grid(ui, "(TM)⁻¹", "(TM)⁻¹ = Mᵀ T⁻¹", &rows(&r.inverse), None);
    });
}
