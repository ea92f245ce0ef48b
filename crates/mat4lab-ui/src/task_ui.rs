//! The task panel: the author's prompt, the answer grid of an entries task,
//! Check, the feedback with the wrong entries marked, the hints, the
//! attempts and "Show solution"; and a tour's Back and Next.

use egui::{Color32, RichText, Ui};
use mat4lab_core::options::Options;
use mat4lab_core::task::{self, TaskCheck, TaskMode};
use serde_json::Value;

use crate::fields::ParsedField;

/// What the student asked the panel to do this frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskAction {
    /// Nothing.
    None,
    /// Check the answer.
    Check,
    /// Show the solution.
    Reveal,
    /// Start the task again.
    Reset,
    /// An answer blank changed (the answer is in the options already).
    AnswerChanged,
    /// Show tour step k.
    TourStep(usize),
}

/// The panel's own state: the blanks as typed, and what to announce.
#[derive(Debug, Default)]
pub struct TaskPanel {
    /// The answer's fields as typed, by row and column.
    pub fields: [[ParsedField; 4]; 4],
    /// The last check's message, for the accessible announcement.
    pub announced: Option<String>,
}

/// The width of one answer field, points.
const CELL_WIDTH: f32 = 52.0;

impl TaskPanel {
    /// Rewrites the fields from the options' answer (a new task, a state).
    pub fn refresh(&mut self, options: &Options) {
        for (i, row) in options.answer.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                self.fields[i][j] = ParsedField::new(x.map_or_else(String::new, |v| v.to_string()));
            }
        }
    }

    /// Keeps a check's message to announce.
    pub fn announce(&mut self, check: &TaskCheck) {
        self.announced = Some(check.message.clone());
    }

    /// The panel at the top of the lesson: a tour's step with Back and Next,
    /// and the task. Returns what the student asked for.
    pub fn ui(&mut self, ui: &mut Ui, options: &mut Options) -> TaskAction {
        let mut action = TaskAction::None;
        if !options.tour.is_empty() {
            action = tour_ui(ui, options);
            ui.separator();
        }
        if let Some(task) = options.task.clone() {
            egui::Frame::group(ui.style()).show(ui, |ui| {
                ui.label(RichText::new("Task").strong());
                ui.label(task.prompt.as_str());
                let a = match task.mode {
                    TaskMode::Pose => {
                        ui.label(
                            RichText::new(
                                "Change the lesson's values until the model sits on the \
                                 white outline (the target), then press Check.",
                            )
                            .small()
                            .weak(),
                        );
                        TaskAction::None
                    }
                    TaskMode::Entries => {
                        given_ui(ui, options);
                        self.answer_ui(ui, options, &task)
                    }
                };
                if a != TaskAction::None {
                    action = a;
                }
                let a = feedback_ui(ui, options, &task);
                if a != TaskAction::None {
                    action = a;
                }
            });
            ui.separator();
        }
        action
    }

    /// The answer grid: the part's entries, blanks as fields (marked when
    /// the last check found them wrong), the rest shown filled in.
    fn answer_ui(&mut self, ui: &mut Ui, options: &mut Options, task: &task::Task) -> TaskAction {
        let Ok((expected, blanks)) = task::solution(task, options) else {
            ui.label("The task's part is not available for these values.");
            return TaskAction::None;
        };
        let name = task.part_name(options);
        let label = options
            .lesson
            .spec()
            .parts(options)
            .into_iter()
            .find(|p| p.name == name)
            .map_or(name.clone(), |p| p.label.to_owned());
        ui.label(format!("Your answer: {label}"));
        let wrong: Vec<(usize, usize)> = options
            .last_check
            .as_ref()
            .map(|c| c.wrong.clone())
            .unwrap_or_default();
        let editable = options.editable;
        let mut changed = false;
        egui::Grid::new(("mat4lab_task_answer", name.as_str()))
            .spacing([4.0, 4.0])
            .show(ui, |ui| {
                for (i, row) in expected.iter().enumerate() {
                    for (j, x) in row.iter().enumerate() {
                        if blanks.contains(&(i, j)) {
                            let cell = format!("Answer {name}, row {i}, column {j}");
                            let field = &mut self.fields[i][j];
                            let response = field.cell_ui(ui, &cell, CELL_WIDTH, editable);
                            if wrong.contains(&(i, j)) && field.error.is_none() {
                                mark_wrong(ui, response.rect);
                            }
                            if response.changed() {
                                match parse_entry(&field.text) {
                                    Ok(v) => {
                                        field.error = None;
                                        options.answer[i][j] = v;
                                        changed = true;
                                    }
                                    Err(e) => field.error = Some(e),
                                }
                            }
                        } else {
                            ui.label(RichText::new(crate::format_entry(*x)).monospace().weak());
                        }
                    }
                    ui.end_row();
                }
            });
        let first_error = self.fields.iter().enumerate().find_map(|(i, row)| {
            row.iter().enumerate().find_map(|(j, f)| {
                f.error
                    .as_ref()
                    .filter(|_| blanks.contains(&(i, j)))
                    .map(|e| format!("row {i}, column {j}: {e}"))
            })
        });
        if let Some(e) = first_error {
            ui.label(
                RichText::new(format!("⚠ {e}"))
                    .color(ui.visuals().error_fg_color)
                    .small(),
            );
        }
        if changed {
            TaskAction::AnswerChanged
        } else {
            TaskAction::None
        }
    }
}

/// The lesson's inputs of an entries task, as text: "Given: Angle α = 90°, …".
fn given_ui(ui: &mut Ui, options: &Options) {
    use mat4lab_core::options::ValueKind;
    use mat4lab_core::options::table::OPTION_KEYS;
    let deg = |rad: f64| format!("{}°", short_number(rad.to_degrees()));
    let mut lines = Vec::new();
    for key in OPTION_KEYS {
        let specific = key.lessons.is_some()
            || (key.name == "euler_order"
                && options.lesson == mat4lab_core::options::Lesson::Euler);
        if !specific || !key.applies_to(options.lesson) {
            continue;
        }
        let Some(value) = key.value_of(options).filter(|v| !v.is_null()) else {
            continue;
        };
        let numbers = |v: &Value| -> Vec<f64> {
            v.as_array()
                .map(|xs| xs.iter().filter_map(Value::as_f64).collect())
                .unwrap_or_default()
        };
        let text = match key.kind {
            ValueKind::Angle => value.as_f64().map_or_else(|| value.to_string(), deg),
            ValueKind::Angles3 => numbers(&value)
                .into_iter()
                .map(deg)
                .collect::<Vec<_>>()
                .join(", "),
            ValueKind::Vector3 | ValueKind::Vector4 => numbers(&value)
                .into_iter()
                .map(short_number)
                .collect::<Vec<_>>()
                .join(" "),
            ValueKind::Matrix4 => value
                .as_array()
                .map(|rows| {
                    rows.iter()
                        .map(|r| {
                            numbers(r)
                                .into_iter()
                                .map(short_number)
                                .collect::<Vec<_>>()
                                .join(" ")
                        })
                        .collect::<Vec<_>>()
                        .join("; ")
                })
                .unwrap_or_default(),
            _ => match &value {
                Value::String(s) => s.clone(),
                other => other.to_string(),
            },
        };
        lines.push(format!("{} = {text}", key.label));
    }
    if !lines.is_empty() {
        ui.label(format!("Given: {}", lines.join("; ")));
    }
}

/// A number in at most 4 decimals, without trailing zeros (`30`, `0.7071`).
fn short_number(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// Parses an answer entry: empty is unfilled.
fn parse_entry(text: &str) -> Result<Option<f64>, String> {
    if text.trim().is_empty() {
        return Ok(None);
    }
    mat4lab_core::parse::parse_number(text)
        .map(Some)
        .map_err(|e| e.to_string())
}

/// The colour of wrong entries and of a wrong check: the theme's error red.
fn wrong_color(ui: &Ui) -> Color32 {
    ui.visuals().error_fg_color
}

/// Outlines a wrong entry in red.
fn mark_wrong(ui: &Ui, rect: egui::Rect) {
    ui.painter().rect_stroke(
        rect.expand(2.0),
        2.0,
        egui::Stroke::new(2.0, wrong_color(ui)),
        egui::StrokeKind::Outside,
    );
}

/// Check, the feedback, the hints, the attempts, Show solution and Start again.
fn feedback_ui(ui: &mut Ui, options: &Options, task: &task::Task) -> TaskAction {
    let mut action = TaskAction::None;
    let last = options.last_check.as_ref();
    ui.horizontal_wrapped(|ui| {
        if ui
            .add_enabled(options.editable, egui::Button::new("Check"))
            .on_hover_text("Check your answer")
            .clicked()
        {
            action = TaskAction::Check;
        }
        let can_reveal =
            task.reveal && !options.progress.solved && options.progress.wrong >= task::REVEAL_AFTER;
        if can_reveal && ui.button("Show solution").clicked() {
            action = TaskAction::Reveal;
        }
        if options.progress.attempts > 0 && ui.button("Start again").clicked() {
            action = TaskAction::Reset;
        }
        let attempts = options.progress.attempts;
        if attempts > 0 {
            ui.label(
                RichText::new(format!(
                    "{attempts} {}",
                    if attempts == 1 { "attempt" } else { "attempts" }
                ))
                .small()
                .weak(),
            );
        }
    });
    if let Some(check) = last {
        let (mark, color) = if check.correct {
            ("✔", crate::fields::note_color(ui.visuals()))
        } else {
            ("✘", wrong_color(ui))
        };
        ui.label(RichText::new(format!("{mark} {}", check.message)).color(color));
    }
    if options.progress.revealed {
        ui.label(RichText::new("The solution is shown.").small().weak());
    }
    let shown = (options.progress.wrong as usize).min(task.hints.len());
    for (k, hint) in task.hints.iter().take(shown).enumerate() {
        ui.label(format!("Hint {}: {hint}", k + 1));
    }
    action
}

/// A tour's step: "Step k of n", Back and Next (the caption replaces the
/// lesson's text below).
fn tour_ui(ui: &mut Ui, options: &Options) -> TaskAction {
    let n = options.tour.len();
    let k = options.tour_step.min(n.saturating_sub(1));
    let mut action = TaskAction::None;
    ui.horizontal(|ui| {
        ui.label(RichText::new(format!("Tour: step {} of {n}", k + 1)).strong());
        if ui.add_enabled(k > 0, egui::Button::new("◀ Back")).clicked() {
            action = TaskAction::TourStep(k - 1);
        }
        if ui
            .add_enabled(k + 1 < n, egui::Button::new("Next ▶"))
            .clicked()
        {
            action = TaskAction::TourStep(k + 1);
        }
    });
    action
}
