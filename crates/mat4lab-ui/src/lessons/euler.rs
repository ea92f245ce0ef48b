//! Lesson `euler`: three angles in one of the 24 conventions, the gimbal
//! they turn, the product of the three turns, and gimbal lock.

use egui::{RichText, Ui};
use mat4lab_core::lessons::euler::{factors, lock_text, scene_of};
use mat4lab_core::options::{AngleUnit, Options, Panel};
use mat4lab_core::parse;
use mat4lab_core::rotation::{EulerConvention, letter};
use mat4lab_render::SceneParams;
use serde_json::json;

use super::{LessonCtx, LessonView, W3, format_angle};
use crate::fields::{ParsedField, note};
use crate::matrix_ui::matrix_grid;

/// The Euler lesson's fields, and how many of the three turns the model shows.
pub(crate) struct EulerLesson {
    angles: [ParsedField; 3],
    /// 1, 2 or 3: the model after that many turns, in time order.
    turns: usize,
}

impl Default for EulerLesson {
    fn default() -> Self {
        Self {
            angles: Default::default(),
            turns: 3,
        }
    }
}

/// The picker of the 24 Euler conventions; true when the order changed.
pub(crate) fn order_picker_ui(ui: &mut Ui, cx: &mut LessonCtx<'_>, id: &str) -> bool {
    let current = cx.options.euler_order;
    let mut chosen = None;
    ui.add_enabled_ui(cx.editable(), |ui| {
        ui.horizontal(|ui| {
            let label = ui.label("Euler order");
            egui::ComboBox::from_id_salt(("euler order", id))
                .selected_text(current.name())
                .show_ui(ui, |ui| {
                    for conv in EulerConvention::all() {
                        let r = ui
                            .selectable_label(conv == current, conv.name())
                            .on_hover_text(conv.describe());
                        if r.clicked() {
                            chosen = Some(conv);
                        }
                    }
                })
                .response
                .labelled_by(label.id)
                .on_hover_text(current.describe());
        });
    });
    let Some(conv) = chosen.filter(|c| *c != current) else {
        return false;
    };
    cx.set("euler_order", json!(conv.name())).is_ok()
}

impl EulerLesson {
    fn angles_ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        let conv = cx.options.euler_order;
        let unit = cx.options.angle_unit;
        let editable = cx.editable();
        let names = ["a", "b", "c"];
        let letters = [conv.order.0, conv.order.1, conv.order.2].map(letter);
        let mut changed = false;
        for k in 0..3 {
            let label = format!("Angle {} (about {})", names[k], letters[k]);
            let mut angles = cx.options.euler_rad;
            if let Some(rad) = self.angles[k].ui(ui, &label, 110.0, editable, |t| {
                parse::parse_angle(t).map_err(|e| e.to_string())
            }) {
                angles[k] = rad;
                match cx.set("euler", json!(angles)) {
                    Ok(()) => changed = true,
                    Err(e) => self.angles[k].error = Some(e),
                }
            }
            // A slider per angle, in the unit angles are shown in: dragging
            // the outer and inner ones in gimbal lock shows them doing the same.
            let (mut shown, range, suffix) = match unit {
                AngleUnit::Deg => (cx.options.euler_rad[k].to_degrees(), 180.0, "°"),
                AngleUnit::Rad => (cx.options.euler_rad[k], std::f64::consts::PI, " rad"),
            };
            let slider = egui::Slider::new(&mut shown, -range..=range)
                .suffix(suffix)
                .clamping(egui::SliderClamping::Never)
                .text(format!("{} slider", names[k]));
            if ui.add_enabled(editable, slider).changed() {
                let mut angles = cx.options.euler_rad;
                angles[k] = match unit {
                    AngleUnit::Deg => shown.to_radians(),
                    AngleUnit::Rad => shown,
                };
                if cx.set("euler", json!(angles)).is_ok() {
                    self.angles[k] = ParsedField::new(format_angle(angles[k], unit));
                    changed = true;
                }
            }
        }
        let lock_at = if conv.is_proper() { 0.0 } else { 90.0 };
        let go = ui
            .add_enabled(
                editable,
                egui::Button::new(format!("Go to gimbal lock (b = {lock_at}°)")),
            )
            .on_hover_text("Set the middle angle where the outer and inner rings line up");
        if go.clicked() {
            let mut angles = cx.options.euler_rad;
            angles[1] = f64::to_radians(lock_at);
            if cx.set("euler", json!(angles)).is_ok() {
                self.angles[1] = ParsedField::new(format_angle(angles[1], unit));
                changed = true;
            }
        }
        note(ui, "Type 30deg, 30°, pi/6 or 0.5236 (radians).");
        changed
    }
}

impl LessonView for EulerLesson {
    fn refresh(&mut self, options: &Options) {
        let a = options.euler_rad;
        self.angles =
            std::array::from_fn(|k| ParsedField::new(format_angle(a[k], options.angle_unit)));
    }

    fn ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        let mut changed = false;
        if cx.editable() || cx.shows(Panel::Matrix) {
            if order_picker_ui(ui, cx, "lesson") {
                changed = true;
            }
            ui.label(
                RichText::new(cx.options.euler_order.describe())
                    .small()
                    .weak(),
            );
            changed |= self.angles_ui(ui, cx);
            ui.horizontal_wrapped(|ui| {
                ui.label("The model after");
                for (n, text) in [(1, "turn 1"), (2, "turns 1–2"), (3, "all three turns")] {
                    ui.radio_value(&mut self.turns, n, text);
                }
            });
            ui.separator();
        }
        let conv = cx.options.euler_order;
        let angles = cx.options.euler_rad;
        if let Some(text) = lock_text(conv, angles) {
            ui.colored_label(ui.visuals().warn_fg_color, format!("⚠ {text}"));
        }
        if cx.shows(Panel::Matrix) {
            let f = factors(conv, angles);
            ui.label(format!(
                "M is the product of the three turns, outer ring first ({}):",
                conv.name()
            ));
            super::flow(ui, 3.0 * W3, |ui| {
                for (k, (axis, angle, m)) in f.iter().enumerate() {
                    let name = format!("R{}", k + 1);
                    let caption = format!(
                        "R{}: about {} by {}",
                        k + 1,
                        letter(*axis),
                        super::angle_label(*angle, cx.options.angle_unit)
                    );
                    matrix_grid(ui, &name, &caption, &mat4lab_core::rows3(m), None);
                }
            });
            if let Some(m) = cx.options.result() {
                matrix_grid(
                    ui,
                    "M",
                    "M = R1 R2 R3, homogenized",
                    &mat4lab_core::rows(&m),
                    None,
                );
            }
        }
        super::checks_at_shown_angle_ui(ui, cx);
        changed
    }

    fn adjust_scene(&self, options: &Options, params: &mut SceneParams) {
        if self.turns < 3 {
            let conv = options.euler_order;
            let mut angles = [0.0; 3];
            // The first `turns` in time order: the outer rings for intrinsic,
            // the inner ones (the first angles) for extrinsic; either way the
            // first angles of the name.
            for (k, a) in angles.iter_mut().enumerate().take(self.turns) {
                *a = options.euler_rad[k];
            }
            params.show(&scene_of(conv, angles));
        }
    }
}
