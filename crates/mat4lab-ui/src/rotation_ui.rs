//! "Rotation as …": the rotation block of every lesson's result as an axis
//! and angle, a quaternion (w first) and Euler angles in the chosen order,
//! each with a Copy menu, the quaternion editable where the lesson takes one,
//! and the round-trip residual as a check.

use egui::{RichText, Ui};
use mat4lab_core::lessons::{CHECK_TOL, Lesson};
use mat4lab_core::options::table::key;
use mat4lab_core::rotation::{
    Form, RotationForms, euler_quaternion, exports, parse_axis_angle_quaternion,
    parse_euler_angles, unit_quaternion,
};
use serde_json::json;

use crate::fields::{ParsedField, note};
use crate::lessons::{LessonCtx, angle_label, check_row, error_text};

/// The section's own state: the quaternion field.
#[derive(Default)]
pub(crate) struct RotationSection {
    quaternion: ParsedField,
    /// "x y z; angle", in a lesson whose own inputs are not an axis and angle.
    axis_angle: ParsedField,
    /// Three Euler angles in the order shown, where the lesson's inputs are not Euler angles.
    euler: ParsedField,
    /// The length of the last quaternion typed, when it was not 1.
    normalized_from: Option<f64>,
}

impl RotationSection {
    /// Rewrites the field from the options.
    pub fn refresh(&mut self) {
        self.quaternion = ParsedField::default();
        self.axis_angle = ParsedField::default();
        self.euler = ParsedField::default();
        self.normalized_from = None;
    }

    /// The section, folded by default. True when the options changed.
    pub fn ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        let mut changed = false;
        let lesson = cx.options.lesson;
        egui::CollapsingHeader::new("Rotation as …")
            .id_salt(("rotation forms", lesson.id()))
            .default_open(lesson == Lesson::Euler)
            .show(ui, |ui| changed = self.body_ui(ui, cx));
        changed
    }

    fn body_ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        let mut changed = false;
        match cx.options.rotation_forms() {
            None => error_text(ui, "The lesson has no matrix to read a rotation from."),
            Some(Err(why)) => {
                error_text(
                    ui,
                    &format!("The matrix's 3 × 3 block is not a rotation: {why}."),
                );
            }
            Some(Ok(forms)) => forms_ui(ui, cx, &forms),
        }
        if cx.options.lesson != Lesson::Euler {
            changed |= crate::lessons::euler::order_picker_ui(ui, cx, "rotation forms");
        }
        let takes_quaternion = key("quaternion").is_some_and(|k| k.applies_to(cx.options.lesson));
        if takes_quaternion && cx.editable() {
            let typed =
                self.quaternion
                    .ui(ui, "Type a quaternion (w x y z)", 180.0, true, |text| {
                        let wxyz = mat4lab_core::parse::parse_vector::<4>(text)
                            .map_err(|e| e.to_string())?;
                        unit_quaternion(wxyz).map(|_| wxyz)
                    });
            if let Some(wxyz) = typed {
                match cx.set("quaternion", json!(wxyz)) {
                    Ok(()) => {
                        let length = wxyz.iter().map(|v| v * v).sum::<f64>().sqrt();
                        self.normalized_from = ((length - 1.0).abs() > 1e-12).then_some(length);
                        changed = true;
                    }
                    Err(e) => self.quaternion.error = Some(e),
                }
            }
            // The other forms, typed, set the same inputs through the quaternion.
            let typed = if cx.options.lesson == Lesson::Euler {
                self.axis_angle.ui(
                    ui,
                    "Type an axis and angle (x y z; angle)",
                    180.0,
                    true,
                    parse_axis_angle_quaternion,
                )
            } else {
                let conv = cx.options.euler_order;
                self.euler.ui(
                    ui,
                    &format!("Type Euler angles in {} (a b c)", conv.name()),
                    180.0,
                    true,
                    |t| parse_euler_angles(t).and_then(|angles| euler_quaternion(conv, angles)),
                )
            };
            if let Some(wxyz) = typed {
                match cx.set("quaternion", json!(wxyz)) {
                    Ok(()) => changed = true,
                    Err(e) if cx.options.lesson == Lesson::Euler => self.axis_angle.error = Some(e),
                    Err(e) => self.euler.error = Some(e),
                }
            }
            if let Some(length) = self.normalized_from {
                note(
                    ui,
                    &format!("The quaternion has length {length:.4}, so it is normalized."),
                );
            }
            note(
                ui,
                match cx.options.lesson {
                    Lesson::Euler => "Each sets the three angles to the same rotation.",
                    _ => "Each sets the axis and the angle to the same rotation.",
                },
            );
        }
        changed
    }
}

/// The three forms, each with its Copy menu, and the round-trip check.
fn forms_ui(ui: &mut Ui, cx: &LessonCtx<'_>, forms: &RotationForms) {
    let unit = cx.options.angle_unit;
    let a = forms.axis;
    form_row(
        ui,
        "Axis and angle",
        &format!(
            "u = ({:.4}, {:.4}, {:.4}), α = {}",
            a.x,
            a.y,
            a.z,
            angle_label(forms.angle_rad, unit)
        ),
        forms,
        Form::AxisAngle,
    );
    let q = forms.quaternion;
    form_row(
        ui,
        "Quaternion",
        &format!(
            "(w, x, y, z) = ({:.4}, {:.4}, {:.4}, {:.4})",
            q.w, q.x, q.y, q.z
        ),
        forms,
        Form::Quaternion,
    );
    note(
        ui,
        "Written w first, as here; glam and three.js store (x, y, z, w).",
    );
    let conv = forms.convention;
    let letters = [conv.order.0, conv.order.1, conv.order.2].map(|a| a.letter());
    let e = forms.euler_rad;
    form_row(
        ui,
        &format!("Euler angles ({})", conv.name()),
        &format!(
            "a = {} about {}, b = {} about {}, c = {} about {}",
            angle_label(e[0], unit),
            letters[0],
            angle_label(e[1], unit),
            letters[1],
            angle_label(e[2], unit),
            letters[2]
        ),
        forms,
        Form::Euler,
    );
    if forms.gimbal_lock {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            format!(
                "⚠ Gimbal lock in {}: the middle angle is at its singularity, so only a \
                 combination of a and c is defined (here c is chosen so the matrix comes back).",
                conv.name()
            ),
        );
    }
    check_row(
        ui,
        "Each form gives the matrix's block back",
        forms.round_trip_residual,
        CHECK_TOL,
    );
}

/// One form: its name, its value, and a Copy menu of its export formats.
fn form_row(ui: &mut Ui, name: &str, value: &str, forms: &RotationForms, form: Form) {
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new(name).strong());
        ui.label(RichText::new(value).monospace());
        let menu = ui.menu_button(RichText::new("Copy ▾").small(), |ui| {
            ui.label(RichText::new(format!("Copy the {} as", name.to_lowercase())).weak());
            for (label, text) in exports(forms, form) {
                if ui.button(label).clicked() {
                    ui.ctx().copy_text(text);
                    crate::flash::show(ui.ctx(), format!("Copied the {name} as {label}"));
                    ui.close();
                }
            }
        });
        let label = format!("Copy {name}");
        ui.ctx()
            .accesskit_node_builder(menu.response.id, move |node| node.set_label(label));
    });
}
