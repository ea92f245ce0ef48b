//! Lesson `explore` (all sections): a pipeline of steps S1, S2, …, Sn in time
//! order, each partial product `Sk ⋯ S1`, and the composite `Sn ⋯ S1`.

use egui::{RichText, Ui};
use glam::{DMat4, DVec3};
use mat4lab_core::options::{AngleUnit, Options, Panel, step_to_json};
use mat4lab_core::pipeline::{MAX_STEPS, Step, partial_products, replay_matrix, step_matrices};
use mat4lab_core::{parse, rows};
use mat4lab_render::SceneParams;
use serde_json::{Value, json};

use super::{LessonCtx, LessonView, W4, format_angle, format_number, format_vector};
use crate::fields::{ParsedField, note};
use crate::matrix_ui::{matrix_grid, sub};

/// The fields of one step (only those its kind has are shown).
#[derive(Default)]
struct StepFields {
    axis: ParsedField,
    angle: ParsedField,
    translation: ParsedField,
    /// A matrix step's 16 entries, as rows split by `;`.
    matrix: ParsedField,
    /// A basis step's u, v, a, b.
    basis: [ParsedField; 4],
}

/// The names of a basis step's vectors, in the order of its fields.
const BASIS_NAMES: [&str; 4] = ["u", "v", "a", "b"];

impl StepFields {
    fn of(step: &Step, unit: AngleUnit) -> Self {
        let mut f = Self::default();
        match step {
            Step::AxisAngle { axis, angle_rad } => {
                f.axis = ParsedField::new(format_vector(axis.to_array()));
                f.angle = ParsedField::new(format_angle(*angle_rad, unit));
            }
            Step::Translate { translation } => {
                f.translation = ParsedField::new(format_vector(translation.to_array()));
            }
            Step::Matrix { m } => f.matrix = ParsedField::new(format_rows(m)),
            Step::Basis { u, v, a, b } => {
                f.basis = [u, v, a, b].map(|x| ParsedField::new(format_vector(x.to_array())));
            }
            // The fields of the step it undoes (an edit there is undone too).
            Step::Inverse { of } => f = Self::of(of, unit),
        }
        f
    }
}

/// A matrix as the rows form the parser reads: `1 0 0 0; 0 1 0 0; …`.
fn format_rows(m: &[[f64; 4]; 4]) -> String {
    m.iter()
        .map(|r| r.map(format_number).join(" "))
        .collect::<Vec<_>>()
        .join("; ")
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
    Matrix,
    /// Vector `k` of a basis step (u, v, a, b).
    Basis(usize),
}

/// The explore lesson's fields and the step the view stops after.
#[derive(Default)]
pub(crate) struct ExploreLesson {
    steps: Vec<StepFields>,
    /// Show the model after this many steps (`None`: all of them).
    shown_steps: Option<usize>,
    /// `ctx.input().time` when the running replay started.
    replay_start_s: Option<f64>,
    /// How far the running replay is, in steps (`1.5`: halfway through S₂).
    replay_progress: Option<f64>,
}

/// Seconds each step of a replay takes: it moves for [`REPLAY_MOVE_S`], then
/// holds still for the rest, so the student sees where each step ends.
const REPLAY_STEP_S: f64 = 1.2;
/// See [`REPLAY_STEP_S`].
const REPLAY_MOVE_S: f64 = 0.9;
/// Seconds the model rests at the composite before the replay ends.
const REPLAY_END_HOLD_S: f64 = 0.6;

/// How many steps a replay has done `t` seconds in: whole steps, plus an
/// eased fraction of the step moving now (slow start, slow stop).
fn replay_progress(t: f64) -> f64 {
    let done = (t / REPLAY_STEP_S).floor().max(0.0);
    let x = ((t - done * REPLAY_STEP_S) / REPLAY_MOVE_S).clamp(0.0, 1.0);
    done + x * x * (3.0 - 2.0 * x)
}

impl LessonView for ExploreLesson {
    /// Rewrites every field from the options.
    fn refresh(&mut self, options: &Options) {
        let unit = options.angle_unit;
        self.steps = options
            .steps
            .iter()
            .map(|s| StepFields::of(s, unit))
            .collect();
        self.shown_steps = None;
        self.replay_start_s = None;
        self.replay_progress = None;
    }

    /// The lesson. Returns true when the options changed.
    fn ui(&mut self, ui: &mut Ui, cx: &mut LessonCtx<'_>) -> bool {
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
                if ui
                    .add_enabled(!full, egui::Button::new("+ Matrix"))
                    .on_hover_text("Any 4 × 4 matrix, typed as rows (here a shear)")
                    .clicked()
                {
                    edit = Some(Edit::Add(Step::Matrix {
                        m: [
                            [1.0, 0.5, 0.0, 0.0],
                            [0.0, 1.0, 0.0, 0.0],
                            [0.0, 0.0, 1.0, 0.0],
                            [0.0, 0.0, 0.0, 1.0],
                        ],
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
                ui.label(
                    RichText::new(format!(
                        "S{}: {}",
                        sub(k + 1),
                        describe(step, cx.options.angle_unit)
                    ))
                    .strong(),
                );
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
            if let Some(p) = self.replay_progress
                && cx.shows(Panel::Matrix)
                && let Ok(now) = replay_matrix(&steps, p)
            {
                // The matrix the model is under at this moment of the replay.
                matrix_grid(
                    ui,
                    "Model now",
                    "the model now (during the replay)",
                    &rows(&now),
                    None,
                );
            }
            let mut shown = self.shown_steps.unwrap_or(n).min(n);
            if ui
                .add(egui::Slider::new(&mut shown, 0..=n).text("Show the model after step"))
                .changed()
            {
                self.shown_steps = Some(shown);
                self.replay_start_s = None;
                self.replay_progress = None;
            }
        }
        if cx.shows(Panel::Checks) && n > 0 {
            ui.separator();
            super::lesson_checks_ui(ui, cx.options, &self.moment(cx.options, cx.shown_angle_rad));
        }

        let Some(edit) = edit else {
            return false;
        };
        self.apply(cx, &steps, edit)
    }

    /// The scene: the model during the replay, or after the chosen number of steps.
    fn adjust_scene(&self, options: &Options, params: &mut SceneParams) {
        if let Some(p) = self.replay_progress
            && let Ok(m) = replay_matrix(&options.steps, p)
        {
            params.world_from_model = m;
            return;
        }
        let partials = partial_products(&options.steps).unwrap_or_default();
        let n = partials.len();
        let shown = self.shown_steps.unwrap_or(n).min(n);
        params.world_from_model = match shown.checked_sub(1) {
            Some(k) => partials.get(k).copied().unwrap_or(DMat4::IDENTITY),
            None => DMat4::IDENTITY,
        };
    }
}

impl ExploreLesson {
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
                match failed_field {
                    // The structure changed: rebuild the fields from the new steps.
                    None => self.refresh(cx.options),
                    // The four vectors went in together: a clash marked on
                    // one of them before is resolved now.
                    Some((k, Field::Basis(_))) => {
                        if let Some(f) = self.steps.get_mut(k) {
                            for field in &mut f.basis {
                                field.error = None;
                            }
                        }
                    }
                    Some(_) => {}
                }
                true
            }
            Err(e) => {
                if let Some((k, field)) = failed_field
                    && let Some(f) = self.steps.get_mut(k)
                {
                    let target = match field {
                        Field::Axis => Some(&mut f.axis),
                        Field::Angle => Some(&mut f.angle),
                        Field::Translation => Some(&mut f.translation),
                        Field::Matrix => Some(&mut f.matrix),
                        Field::Basis(i) => f.basis.get_mut(i),
                    };
                    if let Some(target) = target {
                        target.error = Some(e);
                    }
                }
                false
            }
        }
    }

    /// The replay button, and the replay's clock: the model starts at the
    /// identity and each step happens in turn, smoothly (a turn by a growing
    /// angle, a move along a straight line), [`REPLAY_STEP_S`] per step.
    fn replay_ui(&mut self, ui: &mut Ui, n: usize) {
        let now = ui.input(|i| i.time);
        if let Some(start) = self.replay_start_s {
            let t = (now - start).max(0.0);
            if t > n as f64 * REPLAY_STEP_S + REPLAY_END_HOLD_S {
                self.replay_start_s = None;
                self.replay_progress = None;
                self.shown_steps = None;
            } else {
                let p = replay_progress(t).min(n as f64);
                self.replay_progress = Some(p);
                // `p` is in 0..=n here, so the cast neither wraps nor truncates.
                self.shown_steps = Some(p.floor() as usize);
                ui.ctx().request_repaint();
            }
        }
        let label = if self.replay_start_s.is_some() {
            "❚❚ Stop"
        } else {
            "▶ Replay step by step"
        };
        if ui
            .button(label)
            .on_hover_text("Start from the identity and let each step happen in turn")
            .clicked()
        {
            if self.replay_start_s.is_some() {
                self.replay_start_s = None;
                self.replay_progress = None;
            } else {
                self.replay_start_s = Some(now);
                self.replay_progress = Some(0.0);
                self.shown_steps = Some(0);
                ui.ctx().request_repaint();
            }
        }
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

fn describe(step: &Step, unit: AngleUnit) -> String {
    match step {
        Step::AxisAngle { angle_rad, .. } => {
            let angle = match unit {
                AngleUnit::Deg => format_angle(*angle_rad, unit),
                AngleUnit::Rad => format!("{} rad", format_angle(*angle_rad, unit)),
            };
            format!("turn by {angle} about an axis")
        }
        Step::Translate { .. } => "translate".to_owned(),
        Step::Basis { .. } => "basis rotation u, v → a, b".to_owned(),
        Step::Matrix { .. } => "a matrix".to_owned(),
        Step::Inverse { of } => format!("undo ({})", describe(of, unit)),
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
        Step::Matrix { .. } => {
            if let Some(m) = f
                .matrix
                .ui(ui, &format!("Step {} matrix", k + 1), 260.0, true, |t| {
                    parse::parse_matrix4(t).map_err(|e| e.to_string())
                })
            {
                out = Some(Edit::Replace(
                    k,
                    json!({"kind": "matrix", "m": m}),
                    Field::Matrix,
                ));
            }
            note(ui, "Rows split by ;, entries by spaces or commas.");
        }
        Step::Basis { .. } => {
            let mut edited = None;
            ui.horizontal_wrapped(|ui| {
                for (i, name) in BASIS_NAMES.iter().enumerate() {
                    let label = format!("Step {} {name}", k + 1);
                    if let Some(field) = f.basis.get_mut(i)
                        && field
                            .ui(ui, &label, 70.0, true, |t| {
                                parse::parse_vector::<3>(t).map_err(|e| e.to_string())
                            })
                            .is_some()
                    {
                        edited = Some(i);
                    }
                }
            });
            // The four vectors go in together (u ⟂ v and a ⟂ b are checked as
            // pairs), so a pair can be changed one vector at a time: a clash
            // is marked on the vector just typed and clears once its partner fits.
            if let Some(i) = edited {
                let parsed: Vec<[f64; 3]> = f
                    .basis
                    .iter()
                    .filter_map(|field| parse::parse_vector::<3>(&field.text).ok())
                    .collect();
                if let [u, v, a, b] = parsed[..] {
                    out = Some(Edit::Replace(
                        k,
                        json!({"kind": "basis", "u": u, "v": v, "a": a, "b": b}),
                        Field::Basis(i),
                    ));
                }
            }
        }
        Step::Inverse { of } => {
            // Edit the step this one undoes; the edit is wrapped back in the undo.
            if let Some(Edit::Replace(k, inner, field)) = step_fields_ui(ui, k, of, f) {
                out = Some(Edit::Replace(
                    k,
                    json!({"kind": "inverse", "of": inner}),
                    field,
                ));
            }
        }
    }
    out
}
