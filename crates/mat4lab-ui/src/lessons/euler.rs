//! Lesson `euler`: three angles in one of the 24 conventions, the gimbal
//! they turn, the product of the three turns, and gimbal lock.

use egui::{RichText, Ui};
use mat4lab_core::lessons::euler::{after_turns, factors, lock_text, locked_pair, scene_of};
use mat4lab_core::options::{AngleUnit, Options, Panel};
use mat4lab_core::parse;
use mat4lab_core::rotation::EulerConvention;
use mat4lab_render::SceneParams;
use serde_json::json;

use super::{LessonCtx, LessonView, W3, format_angle};
use crate::fields::{ParsedField, note};
use crate::matrix_ui::{Marks, format_entry, matrix_grid_marked, sub};

/// The Euler lesson's fields, and how many of the three turns the model shows.
pub(crate) struct EulerLesson {
    angles: [ParsedField; 3],
    /// 1, 2 or 3: the model after that many turns, in time order.
    turns: usize,
    /// The entry of M the pointer is over.
    hover: Option<(usize, usize)>,
    /// A running sweep: which angle, and when it started (egui time, s).
    sweep: Option<(usize, f64)>,
    /// The sweep's offset of that angle now, radians (shown, not set).
    sweep_offset: Option<(usize, f64)>,
}

impl Default for EulerLesson {
    fn default() -> Self {
        Self {
            angles: Default::default(),
            turns: 3,
            hover: None,
            sweep: None,
            sweep_offset: None,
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
        let letters = [conv.order.0, conv.order.1, conv.order.2].map(|a| a.letter());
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

impl EulerLesson {
    /// R1, R2, R3, then R1 R2 and M = (R1 R2) R3; hovering an entry of M marks
    /// its row of R1 R2 and its column of R3 and writes out its three products.
    fn product_ui(&mut self, ui: &mut Ui, cx: &LessonCtx<'_>) {
        let conv = cx.options.euler_order;
        let f = factors(conv, cx.options.euler_rad);
        let (row_mark, col_mark) = match self.hover {
            Some((i, j)) => (Marks::row(i), Marks::col(j)),
            None => (Marks::default(), Marks::default()),
        };
        ui.label(format!(
            "M is the product of the three turns, outer ring first ({}):",
            conv.name()
        ));
        super::flow(ui, 3.0 * W3, |ui| {
            for (k, (axis, angle, m)) in f.iter().enumerate() {
                let caption = format!(
                    "R{}: about {} by {}",
                    k + 1,
                    axis.letter(),
                    super::angle_label(*angle, cx.options.angle_unit)
                );
                let marks = if k == 2 { col_mark } else { Marks::default() };
                matrix_grid_marked(
                    ui,
                    &format!("R{}", k + 1),
                    &caption,
                    &mat4lab_core::rows3(m),
                    None,
                    marks,
                );
            }
        });
        let r12 = f[0].2 * f[1].2;
        let m = r12 * f[2].2;
        let mut hover = None;
        super::flow(ui, 2.0 * W3, |ui| {
            matrix_grid_marked(
                ui,
                "R1 R2",
                "R1 R2 (the outer two turns)",
                &mat4lab_core::rows3(&r12),
                None,
                row_mark,
            );
            let cell = self
                .hover
                .map_or(Marks::default(), |(i, j)| Marks::cell(i, j));
            hover = matrix_grid_marked(
                ui,
                "M",
                "M = (R1 R2) R3, homogenized",
                &mat4lab_core::rows(&mat4lab_core::homogenize(&m)),
                None,
                cell,
            );
        });
        if hover != self.hover {
            self.hover = hover;
            ui.ctx().request_repaint();
        }
        let Some((i, j)) = self.hover else {
            note(
                ui,
                "Hover an entry of M: its row of R1 R2 and its column of R3 light up, and its \
                 three products are written out here.",
            );
            return;
        };
        if i == 3 || j == 3 {
            note(
                ui,
                "Row 3 and column 3 come from homogenizing the 3 × 3 product: 0 0 0 1.",
            );
            return;
        }
        let (a, b) = (mat4lab_core::rows3(&r12), mat4lab_core::rows3(&f[2].2));
        let symbolic = (0..3)
            .map(|k| format!("(R1R2){}{} R3{}{}", sub(i), sub(k), sub(k), sub(j)))
            .collect::<Vec<_>>()
            .join(" + ");
        let numeric = (0..3)
            .map(|k| format!("({})·({})", format_entry(a[i][k]), format_entry(b[k][j])))
            .collect::<Vec<_>>()
            .join(" + ");
        let total = mat4lab_core::rows3(&m)[i][j];
        egui::Frame::group(ui.style()).show(ui, |ui| {
            ui.label(
                RichText::new(format!("M{}{} = {symbolic}", sub(i), sub(j)))
                    .monospace()
                    .strong(),
            );
            ui.label(RichText::new(format!("= {numeric} = {}", format_entry(total))).monospace());
        });
    }

    /// In gimbal lock: sweep the outer angle, then the inner one, by ±45°
    /// over two seconds each, to show that both turn the model the same way.
    fn sweep_ui(&mut self, ui: &mut Ui, cx: &LessonCtx<'_>) {
        let conv = cx.options.euler_order;
        let Some((outer, inner, sign)) = locked_pair(conv, cx.options.euler_rad) else {
            self.sweep = None;
            return;
        };
        let names = ["a", "b", "c"];
        let now = ui.input(|i| i.time);
        ui.horizontal_wrapped(|ui| {
            for (k, name) in [(outer, names[outer]), (inner, names[inner])] {
                let r = ui
                    .add_enabled(
                        self.sweep.is_none(),
                        egui::Button::new(format!("Sweep {name}")),
                    )
                    .on_hover_text(format!(
                        "Turn {name} by up to ±45° and back (the set value does not change)"
                    ));
                if r.clicked() {
                    self.sweep = Some((k, now));
                }
            }
        });
        let op = if sign >= 0.0 { "+" } else { "−" };
        note(
            ui,
            &format!(
                "Sweep {} and then {}: the model turns about the same axis both times, since only \
                 {} {op} {} counts now.",
                names[outer], names[inner], names[outer], names[inner]
            ),
        );
        if let Some((k, start)) = self.sweep {
            let t = now - start;
            if t >= SWEEP_S {
                self.sweep = None;
                self.sweep_offset = None;
            } else {
                let offset = (t / SWEEP_S * std::f64::consts::TAU).sin() * 45f64.to_radians();
                self.sweep_offset = Some((k, offset));
                ui.ctx().request_repaint();
            }
        }
    }
}

/// How long one sweep takes, seconds.
const SWEEP_S: f64 = 2.0;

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
            if cx.shows(Panel::View) {
                self.sweep_ui(ui, cx);
            }
        } else {
            self.sweep = None;
            self.sweep_offset = None;
        }
        if cx.shows(Panel::Matrix) {
            self.product_ui(ui, cx);
        }
        super::checks_at_shown_angle_ui(ui, cx);
        changed
    }

    fn adjust_scene(&self, options: &Options, params: &mut SceneParams) {
        if let Some((k, offset)) = self.sweep_offset {
            let mut angles = options.euler_rad;
            angles[k] += offset;
            params.show(&scene_of(options.euler_order, angles));
        } else if self.turns < 3 {
            let angles = after_turns(options.euler_rad, self.turns);
            params.show(&scene_of(options.euler_order, angles));
        }
    }
}
