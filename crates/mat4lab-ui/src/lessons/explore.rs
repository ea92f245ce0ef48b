//! Lesson `explore` (all sections): a pipeline of steps S1, S2, …, Sn in time
//! order, each partial product `Sk ⋯ S1`, and the composite `Sn ⋯ S1`.

use egui::{RichText, Ui};
use glam::{DMat4, DVec3};
use mat4lab_core::approx::max_abs_diff4;
use mat4lab_core::inverse::{general_inverse, residual};
use mat4lab_core::options::{Options, Panel, step_to_json};
use mat4lab_core::pipeline::{MAX_STEPS, Step, partial_products, step_matrices};
use mat4lab_core::{parse, rows};
use mat4lab_render::SceneParams;
use serde_json::{Value, json};

use super::{CHECK_TOL, LessonCtx, W4, check_row, format_angle_deg, format_vector};
use crate::fields::{ParsedField, note};
use crate::matrix_ui::{matrix_grid, sub};

/// The fields of one step (only those its kind has are shown).
#[derive(Default)]
struct StepFields {
    axis: ParsedField,
    angle: ParsedField,
    translation: ParsedField,
}

impl StepFields {
    fn of(step: &Step) -> Self {
        let mut f = Self::default();
        match step {
            Step::AxisAngle { axis, angle_rad } => {
                f.axis = ParsedField::new(format_vector(axis.to_array()));
                f.angle = ParsedField::new(format_angle_deg(*angle_rad));
            }
            Step::Translate { translation } => {
                f.translation = ParsedField::new(format_vector(translation.to_array()));
            }
            _ => {}
        }
        f
    }
}

/// What to do to the pipeline after this frame.
enum Edit {
    /// Replace step `k` with this JSON; on failure mark field `field` of step `k`.
    Replace(usize, Value, Field),
    Remove(usize),
    /// Swap steps `k` and `k + 1`.
    SwapDown(usize),
    Add(Step),
}

#[derive(Clone, Copy)]
enum Field {
    Axis,
    Angle,
    Translation,
}

/// The explore lesson's fields and the step the view stops after.
#[derive(Default)]
pub(crate) struct ExploreLesson {
    steps: Vec<StepFields>,
    /// Show the model after this many steps (`None`: all of them).
    shown_steps: Option<usize>,
    /// Seconds into a step-by-step replay, while one runs.
    replay_s: Option<f64>,
}

/// Seconds each stage of a replay is shown.
const REPLAY_STEP_S: f64 = 1.0;

impl ExploreLesson {
    /// Rewrites every field from the options.
    pub fn refresh(&mut self, options: &Options) {
        self.steps = options.steps.iter().map(StepFields::of).collect();
        self.shown_steps = None;
        self.replay_s = None;
    }

    /// The lesson. Returns true when the options changed.
    pub fn ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
        if self.steps.len() != cx.options.steps.len() {
            self.refresh(cx.options);
        }
        let editable = cx.editable();
        let steps = cx.options.steps.clone();
        let n = steps.len();
        let mut edit = None;
        let matrices = step_matrices(&steps).unwrap_or_default();
        let partials = partial_products(&steps).unwrap_or_default();

        if editable {
            ui.horizontal_wrapped(|ui| {
                ui.label("Add a step:");
                let full = n >= MAX_STEPS;
                if ui
                    .add_enabled(!full, egui::Button::new("+ Axis-angle"))
                    .clicked()
                {
                    edit = Some(Edit::Add(Step::AxisAngle {
                        axis: DVec3::Z,
                        angle_rad: std::f64::consts::FRAC_PI_2,
                    }));
                }
                if ui
                    .add_enabled(!full, egui::Button::new("+ Translate"))
                    .clicked()
                {
                    edit = Some(Edit::Add(Step::Translate {
                        translation: DVec3::new(1.0, 0.0, 0.0),
                    }));
                }
                if ui
                    .add_enabled(!full, egui::Button::new("+ Basis"))
                    .clicked()
                {
                    edit = Some(Edit::Add(Step::Basis {
                        u: DVec3::X,
                        v: DVec3::Y,
                        a: DVec3::Y,
                        b: DVec3::Z,
                    }));
                }
                if let Some(last) = steps.last()
                    && ui
                        .add_enabled(!full, egui::Button::new("+ Undo the last step"))
                        .on_hover_text("Adds the inverse of the last step")
                        .clicked()
                {
                    edit = Some(Edit::Add(Step::Inverse {
                        of: Box::new(last.clone()),
                    }));
                }
            });
        }
        if n == 0 {
            note(
                ui,
                "No steps yet: the composite is the identity. Add a step above.",
            );
        }

        for (k, step) in steps.iter().enumerate() {
            ui.separator();
            ui.horizontal_wrapped(|ui| {
                ui.label(RichText::new(format!("S{}: {}", sub(k + 1), describe(step))).strong());
                if editable {
                    if k > 0 && small_labelled(ui, "↑", &format!("Move step {} up", k + 1)) {
                        edit = Some(Edit::SwapDown(k - 1));
                    }
                    if k + 1 < n && small_labelled(ui, "↓", &format!("Move step {} down", k + 1))
                    {
                        edit = Some(Edit::SwapDown(k));
                    }
                    if small_labelled(ui, "✘", &format!("Remove step {}", k + 1)) {
                        edit = Some(Edit::Remove(k));
                    }
                }
            });
            if editable
                && let Some(fields) = self.steps.get_mut(k)
                && let Some(e) = step_fields_ui(ui, k, step, fields)
            {
                edit = Some(e);
            }
            if cx.shows(Panel::Matrix) {
                super::flow(ui, 2.0 * W4, |ui| {
                    if let Some(m) = matrices.get(k) {
                        matrix_grid(
                            ui,
                            &format!("S{}", k + 1),
                            &format!("S{}", sub(k + 1)),
                            &rows(m),
                            None,
                        );
                    }
                    if let Some(p) = partials.get(k) {
                        let caption = (0..=k)
                            .rev()
                            .map(|i| format!("S{}", sub(i + 1)))
                            .collect::<Vec<_>>()
                            .join(" ");
                        matrix_grid(
                            ui,
                            &format!("After step {}", k + 1),
                            &format!("after step {}: {caption}", k + 1),
                            &rows(p),
                            None,
                        );
                    }
                });
            }
        }
        ui.separator();
        let composite = partials.last().copied().unwrap_or(DMat4::IDENTITY);
        if cx.shows(Panel::Matrix) {
            matrix_grid(
                ui,
                "Composite",
                "Composite Sₙ ⋯ S₂ S₁ (S₁ happens first)",
                &rows(&composite),
                None,
            );
        }
        if cx.shows(Panel::View) && n > 0 {
            self.replay_ui(ui, n);
            let mut shown = self.shown_steps.unwrap_or(n).min(n);
            if ui
                .add(egui::Slider::new(&mut shown, 0..=n).text("Show the model after step"))
                .changed()
            {
                self.shown_steps = Some(shown);
            }
        }
        if cx.shows(Panel::Checks) && n > 0 {
            ui.separator();
            checks_ui(ui, &matrices, &partials, &composite);
        }

        let Some(edit) = edit else {
            return false;
        };
        self.apply(cx, &steps, edit)
    }

    fn apply(&mut self, cx: &mut LessonCtx<'_>, steps: &[Step], edit: Edit) -> bool {
        let mut list: Vec<Value> = steps.iter().map(step_to_json).collect();
        let mut failed_field = None;
        match edit {
            Edit::Replace(k, value, field) => {
                if let Some(slot) = list.get_mut(k) {
                    *slot = value;
                    failed_field = Some((k, field));
                }
            }
            Edit::Remove(k) if k < list.len() => {
                list.remove(k);
            }
            Edit::SwapDown(k) if k + 1 < list.len() => list.swap(k, k + 1),
            Edit::Add(step) => list.push(step_to_json(&step)),
            _ => return false,
        }
        match cx.set("steps", Value::Array(list)) {
            Ok(()) => {
                if failed_field.is_none() {
                    // The structure changed: rebuild the fields from the new steps.
                    self.refresh(cx.options);
                }
                true
            }
            Err(e) => {
                if let Some((k, field)) = failed_field
                    && let Some(f) = self.steps.get_mut(k)
                {
                    let target = match field {
                        Field::Axis => &mut f.axis,
                        Field::Angle => &mut f.angle,
                        Field::Translation => &mut f.translation,
                    };
                    target.error = Some(e);
                }
                false
            }
        }
    }

    /// The replay button, and the replay's clock: the model starts at the
    /// identity and takes one step per [`REPLAY_STEP_S`].
    fn replay_ui(&mut self, ui: &mut Ui, n: usize) {
        if let Some(t) = self.replay_s {
            let dt = f64::from(ui.input(|i| i.stable_dt).min(0.1));
            let t = t + dt;
            let stage = (t / REPLAY_STEP_S).floor();
            if stage > n as f64 {
                self.replay_s = None;
                self.shown_steps = None;
            } else {
                self.replay_s = Some(t);
                // `stage` is in 0..=n here, so the cast neither wraps nor truncates.
                self.shown_steps = Some(stage as usize);
                ui.ctx().request_repaint();
            }
        }
        let label = if self.replay_s.is_some() {
            "❚❚ Stop"
        } else {
            "▶ Replay step by step"
        };
        if ui
            .button(label)
            .on_hover_text("Start from the identity and apply one step per second")
            .clicked()
        {
            if self.replay_s.is_some() {
                self.replay_s = None;
            } else {
                self.replay_s = Some(0.0);
                self.shown_steps = Some(0);
            }
        }
    }

    /// The scene: the model after the chosen number of steps.
    pub fn scene(&self, options: &Options, params: &mut SceneParams) {
        let partials = partial_products(&options.steps).unwrap_or_default();
        let n = partials.len();
        let shown = self.shown_steps.unwrap_or(n).min(n);
        params.world_from_model = match shown.checked_sub(1) {
            Some(k) => partials.get(k).copied().unwrap_or(DMat4::IDENTITY),
            None => DMat4::IDENTITY,
        };
    }
}

/// A small button named `label` for screen readers; true when clicked.
fn small_labelled(ui: &mut Ui, text: &str, label: &str) -> bool {
    let response = ui.small_button(text).on_hover_text(label);
    let name = label.to_owned();
    ui.ctx()
        .accesskit_node_builder(response.id, move |node| node.set_label(name));
    response.clicked()
}

fn describe(step: &Step) -> String {
    match step {
        Step::AxisAngle { .. } => "turn about an axis".to_owned(),
        Step::Translate { .. } => "translate".to_owned(),
        Step::Basis { .. } => "basis rotation u, v → a, b".to_owned(),
        Step::Matrix { .. } => "a matrix".to_owned(),
        Step::Inverse { of } => format!("undo ({})", describe(of)),
    }
}

/// The fields of step `k`; an edit to apply when one was accepted by its parser.
fn step_fields_ui(ui: &mut Ui, k: usize, step: &Step, f: &mut StepFields) -> Option<Edit> {
    let mut out = None;
    match step {
        Step::AxisAngle { axis, angle_rad } => {
            ui.horizontal_wrapped(|ui| {
                if let Some(a) = f
                    .axis
                    .ui(ui, &format!("Step {} axis", k + 1), 90.0, true, |t| {
                        parse::parse_vector::<3>(t).map_err(|e| e.to_string())
                    })
                {
                    out = Some(Edit::Replace(
                        k,
                        json!({"kind": "axis-angle", "axis": a, "angle": angle_rad}),
                        Field::Axis,
                    ));
                }
                if let Some(rad) =
                    f.angle
                        .ui(ui, &format!("Step {} angle", k + 1), 70.0, true, |t| {
                            parse::parse_angle(t).map_err(|e| e.to_string())
                        })
                {
                    out = Some(Edit::Replace(
                        k,
                        json!({"kind": "axis-angle", "axis": axis.to_array(), "angle": rad}),
                        Field::Angle,
                    ));
                }
            });
        }
        Step::Translate { .. } => {
            if let Some(t) = f.translation.ui(
                ui,
                &format!("Step {} translation", k + 1),
                110.0,
                true,
                |t| parse::parse_vector::<3>(t).map_err(|e| e.to_string()),
            ) {
                out = Some(Edit::Replace(
                    k,
                    json!({"kind": "translate", "translation": t}),
                    Field::Translation,
                ));
            }
        }
        _ => {}
    }
    out
}

fn checks_ui(ui: &mut Ui, matrices: &[DMat4], partials: &[DMat4], composite: &DMat4) {
    ui.label(RichText::new("Checks").strong());
    // Section 1: each new step multiplies on the left, "N, then M" is MN.
    let mut left = 0.0_f64;
    let mut acc = DMat4::IDENTITY;
    for (m, p) in matrices.iter().zip(partials) {
        acc = *m * acc;
        left = left.max(max_abs_diff4(&acc, p));
    }
    check_row(
        ui,
        "after step k = Sₖ · (after step k − 1): each step multiplies on the left",
        left,
        CHECK_TOL,
    );
    match general_inverse(composite) {
        Ok(inv) => check_row(
            ui,
            "composite · composite⁻¹ = I (the whole pipeline can be undone)",
            residual(composite, &inv),
            CHECK_TOL,
        ),
        Err(e) => super::error_text(ui, &format!("The composite has no inverse: {e}")),
    }
}

/// The lesson text.
pub(crate) fn text_ui(ui: &mut Ui) {
    super::lesson_text(
        ui,
        "Build a transform out of steps that happen one after another: S₁ first, then S₂, \
         and so on. Each new step multiplies on the left, so the composite reads right to \
         left. Next to every step you see where the model is after it. Swap two steps with \
         the arrows and see whether the composite changes; add \"Undo the last step\" and \
         watch the two cancel. Press Replay, or drag the slider, to see the model take one step at a time.",
        "composite = Sₙ ⋯ S₂ S₁",
    );
}
