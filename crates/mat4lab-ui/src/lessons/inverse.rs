//! Lesson `inverse` (tutorial section 3): `(TM)⁻¹ = Mᵀ T⁻¹`, its last column
//! `−Mᵀ t` spelled out, checked against the general inverse.

use egui::{RichText, Ui};
use mat4lab_core::convert::ROTATION_TOL;
use mat4lab_core::inverse::{
    InverseComparison, RigidInverse, compare_inverses, orthonormality_error,
};
use mat4lab_core::options::{Options, Panel};
use mat4lab_core::{approx::max_abs_diff4, rows, rows3};
use mat4lab_render::SceneParams;

use super::axis_angle::RigidFields;
use super::{CHECK_TOL, LessonCtx, W1, W3, W4, check_row, column};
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
}

impl InverseLesson {
    /// The lesson. Returns true when the options changed.
    pub fn ui(&mut self, rigid: &mut RigidFields, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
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
            checks_ui(ui, &cmp, cx.options);
        }
        changed
    }

    /// The scene: the model under (TM)⁻¹ (or TM, or both in turn).
    pub fn scene(&self, options: &Options, params: &mut SceneParams) {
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

fn checks_ui(ui: &mut Ui, cmp: &InverseComparison, options: &Options) {
    ui.label(RichText::new("Checks").strong());
    if let Ok(r) = &cmp.rigid {
        check_row(
            ui,
            "Mᵀ M = I (M is a rotation, so M⁻¹ = Mᵀ)",
            orthonormality_error(&r.m),
            CHECK_TOL,
        );
    }
    match cmp.rigid_residual {
        Some(res) => check_row(ui, "(TM)(TM)⁻¹ = I with the rigid inverse", res, CHECK_TOL),
        None => super::error_text(ui, "The rigid inverse does not apply."),
    }
    if let Some(res) = cmp.general_residual {
        check_row(
            ui,
            "(TM)(TM)⁻¹ = I with the general inverse",
            res,
            CHECK_TOL,
        );
    }
    if let (Ok(r), Ok(g)) = (&cmp.rigid, &cmp.general) {
        check_row(
            ui,
            "rigid inverse = general inverse",
            max_abs_diff4(&r.inverse, g),
            CHECK_TOL,
        );
    }
    if let (Ok(r), Some(tm)) = (&cmp.rigid, options.world_from_model()) {
        let back = max_abs_diff4(&(r.inverse * tm), &glam::DMat4::IDENTITY);
        check_row(ui, "(TM)⁻¹ (TM) = I too (undo after do)", back, CHECK_TOL);
    }
}

/// The lesson text.
pub(crate) fn text_ui(ui: &mut Ui) {
    super::lesson_text(
        ui,
        "To undo \"turn by M, then shift by t\", shift back by −t first and then turn back. \
         Turning back is cheap: for a rotation, the inverse is the transpose, Mᵀ, the same \
         numbers mirrored across the diagonal. Multiply the two undo steps and the last \
         column becomes −Mᵀ t, spelled out below. Change the angle or t and compare with \
         the general inverse, which knows nothing about rotations: the two agree to within \
         rounding, and the checks show how small that rounding is.",
        "(TM)⁻¹ = M⁻¹ T⁻¹ = Mᵀ T(−t) = [Mᵀ  −Mᵀt; 0 1]",
    );
}
