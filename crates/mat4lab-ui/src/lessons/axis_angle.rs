//! Lesson `axis-angle` (tutorial section 5): Rodrigues' formula, and the axis,
//! angle and translation fields the homogeneous and inverse lessons share.

use egui::{RichText, Ui};
use mat4lab_core::options::{AngleUnit, Options, Panel};
use mat4lab_core::parse;
use mat4lab_core::rodrigues::{RodriguesParts, UnitAxis};
use serde_json::json;

use super::{LessonCtx, LessonView, W3, angle_label, format_angle, format_number};
use crate::fields::{ParsedField, note};
use crate::matrix_ui::live_label;
use crate::matrix_ui::matrix_grid;

/// The fields of the options `axis`, `angle` and `translation`, shared by the
/// axis-angle, homogeneous and inverse lessons (the same keys).
#[derive(Default)]
pub(crate) struct RigidFields {
    axis: [ParsedField; 3],
    angle: ParsedField,
    translation: [ParsedField; 3],
}

impl RigidFields {
    /// Rewrites every field from the options (after a `set` or a reset).
    pub fn refresh(&mut self, options: &Options) {
        let a = options.axis.to_array();
        self.axis = std::array::from_fn(|k| ParsedField::new(format_number(a[k])));
        self.angle = ParsedField::new(format_angle(options.angle_rad, options.angle_unit));
        let t = options.translation.to_array();
        self.translation = std::array::from_fn(|k| ParsedField::new(format_number(t[k])));
    }

    /// The axis u (three fields) and the angle α (a field and a slider).
    /// Returns true when the options changed.
    pub fn axis_angle_ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        let editable = cx.editable();
        let mut changed = false;
        ui.label(RichText::new("Axis u").strong());
        let mut new_axis = cx.options.axis;
        let mut axis_edited = false;
        // Three labelled fields side by side when they fit, else one per line.
        super::flow(ui, 3.0 * 115.0, |ui| {
            for (k, name) in ["x", "y", "z"].iter().enumerate() {
                let label = format!("Axis {name}");
                if let Some(v) = self.axis[k].ui(ui, &label, 56.0, editable, |t| {
                    parse::parse_number(t).map_err(|e| e.to_string())
                }) {
                    new_axis[k] = v;
                    axis_edited = true;
                }
            }
        });
        if axis_edited {
            match cx.set("axis", json!(new_axis.to_array())) {
                Ok(()) => changed = true,
                Err(e) => {
                    // The whole vector is wrong, not one component: mark every field.
                    for f in &mut self.axis {
                        f.error = Some(e.clone());
                    }
                }
            }
        }
        if let Ok(unit) = UnitAxis::new(cx.options.axis)
            && unit.was_normalized()
        {
            let u = unit.get();
            note(
                ui,
                &format!(
                    "The axis has length {:.4}, so it is normalized to u = ({:.3}, {:.3}, {:.3}).",
                    unit.given_length(),
                    u.x,
                    u.y,
                    u.z
                ),
            );
        }
        ui.add_space(4.0);
        ui.label(RichText::new("Angle α").strong());
        if let Some(rad) = self.angle.ui(ui, "Angle", 120.0, editable, |t| {
            parse::parse_angle(t).map_err(|e| e.to_string())
        }) {
            match cx.set("angle", json!(rad)) {
                Ok(()) => changed = true,
                Err(e) => self.angle.error = Some(e),
            }
        }
        let unit = cx.options.angle_unit;
        // The slider works in the unit angles are shown in.
        let (mut shown, range, suffix) = match unit {
            AngleUnit::Deg => (cx.options.angle_rad.to_degrees(), 360.0, "°"),
            AngleUnit::Rad => (cx.options.angle_rad, std::f64::consts::TAU, " rad"),
        };
        let slider = egui::Slider::new(&mut shown, -range..=range)
            .suffix(suffix)
            // Neither snap nor clamp: the slider must never rewrite an angle the
            // student typed (0.5236 rad, or 720°); it only reports real drags.
            .clamping(egui::SliderClamping::Never)
            .text("Angle slider");
        let dragged = ui.add_enabled(editable, slider).changed();
        let rad = match unit {
            AngleUnit::Deg => shown.to_radians(),
            AngleUnit::Rad => shown,
        };
        if dragged && cx.set("angle", json!(rad)).is_ok() {
            self.angle = ParsedField::new(format_angle(cx.options.angle_rad, unit));
            changed = true;
        }
        note(ui, "Type 30deg, 30°, pi/6 or 0.5236 (radians).");
        changed
    }

    /// The translation t (three fields). Returns true when the options changed.
    pub fn translation_ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        let editable = cx.editable();
        ui.label(RichText::new("Translation t").strong());
        let mut t = cx.options.translation.to_array();
        let mut edited = None;
        super::flow(ui, 3.0 * 160.0, |ui| {
            for (k, name) in ["x", "y", "z"].iter().enumerate() {
                let label = format!("Translation {name}");
                if let Some(v) = self.translation[k].ui(ui, &label, 56.0, editable, |t| {
                    parse::parse_number(t).map_err(|e| e.to_string())
                }) {
                    t[k] = v;
                    edited = Some(k);
                }
            }
        });
        let Some(k) = edited else {
            return false;
        };
        match cx.set("translation", json!(t)) {
            Ok(()) => true,
            Err(e) => {
                if let Some(f) = self.translation.get_mut(k) {
                    f.error = Some(e);
                }
                false
            }
        }
    }
}

/// The axis-angle lesson: its fields (the only state it has of its own).
#[derive(Default)]
pub(crate) struct AxisAngleLesson {
    rigid: RigidFields,
}

impl LessonView for AxisAngleLesson {
    fn refresh(&mut self, options: &Options) {
        self.rigid.refresh(options);
    }

    fn ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        lesson_ui(&mut self.rigid, ui, cx)
    }
}

/// The lesson: fields, the four parts, their sum M, and the checks.
fn lesson_ui(fields: &mut RigidFields, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
    let mut changed = false;
    if cx.editable() || cx.shows(Panel::Matrix) {
        changed |= fields.axis_angle_ui(ui, cx);
        ui.separator();
    }
    let parts = UnitAxis::new(cx.options.axis)
        .ok()
        .and_then(|u| RodriguesParts::new(u, cx.shown_angle_rad).ok());
    let Some(parts) = parts else {
        super::error_text(ui, "The axis or angle is invalid.");
        return changed;
    };
    if cx.shows(Panel::Matrix) {
        matrices_ui(ui, cx, &parts);
        let hl = cx
            .hovered_column
            .map(|_| ui.visuals().selection.stroke.color);
        ui.add_space(4.0);
        ui.label("Their sum, with I, homogenized to 4 × 4:");
        matrix_grid(
            ui,
            "M",
            "M = I + (sin α) U + (1 − cos α) U²",
            &mat4lab_core::rows(&parts.m4()),
            hl,
        );
    }
    super::checks_at_shown_angle_ui(ui, cx);
    changed
}

fn matrices_ui(ui: &mut Ui, cx: &LessonCtx<'_>, parts: &RodriguesParts) {
    let alpha = parts.angle_rad;
    // Every number here changes with every frame of the animation: live labels,
    // one per phrase, so that a narrow widget still wraps between them.
    ui.scope(|ui| {
        // Wrapped lines as close as a label's own: no button-high rows.
        ui.spacing_mut().interact_size.y = 0.0;
        ui.spacing_mut().item_spacing = egui::vec2(12.0, 0.0);
        ui.horizontal_wrapped(|ui| phrases_ui(ui, cx, alpha));
    });
    super::flow(ui, 2.0 * W3, |ui| {
        matrix_grid(ui, "U", "U", &mat4lab_core::rows3(&parts.u), None);
        matrix_grid(ui, "U²", "U²", &mat4lab_core::rows3(&parts.u2), None);
    });
    super::flow(ui, 2.0 * W3, |ui| {
        matrix_grid(
            ui,
            "sin α U",
            "(sin α) U",
            &mat4lab_core::rows3(&parts.sin_u),
            None,
        );
        matrix_grid(
            ui,
            "(1 − cos α) U²",
            "(1 − cos α) U²",
            &mat4lab_core::rows3(&parts.one_minus_cos_u2),
            None,
        );
    });
}

/// The angle, its sine and one minus its cosine: a live label each.
fn phrases_ui(ui: &mut Ui, cx: &LessonCtx<'_>, alpha: f64) {
    live_label(
        ui,
        format!(
            "α = {}{}:",
            angle_label(alpha, cx.options.angle_unit),
            if cx.animating { " (animated)" } else { "" }
        ),
    );
    live_label(ui, format!("sin α = {:.4},", alpha.sin()));
    live_label(ui, format!("1 − cos α = {:.4}", 1.0 - alpha.cos()));
}
