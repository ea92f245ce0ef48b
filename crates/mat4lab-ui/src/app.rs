//! [`Mat4LabApp`]: the one app both shells run.

use egui::{RichText, Ui};
use mat4lab_core::options::{Lesson, OptionError, Options, Panel, Theme};
use mat4lab_core::parse;
use mat4lab_core::rodrigues::{RodriguesParts, UnitAxis};
use mat4lab_render::{OrbitCamera, SceneParams};
use serde_json::Value;

use crate::fields::{ParsedField, note};
use crate::matrix_ui::matrix_grid;
use crate::view3d::view_ui;

/// Called with the new options whenever the student changes something.
pub type ChangeListener = Box<dyn FnMut(&Options)>;

/// Seconds for one sweep 0 → α → 0 of the animation.
const SWEEP_PERIOD_S: f64 = 4.0;

/// The Mat4 Lab app: options in, lessons on screen.
pub struct Mat4LabApp {
    options: Options,
    axis_fields: [ParsedField; 3],
    angle_field: ParsedField,
    /// Whether the animation runs (starts from `options.animate`).
    playing: bool,
    /// Time into the animation, seconds.
    anim_time_s: f64,
    camera: OrbitCamera,
    has_gpu: bool,
    /// Messages about options that were rejected at start (shown until dismissed).
    notes: Vec<String>,
    on_change: Option<ChangeListener>,
    hovered_column: Option<usize>,
    theme_applied: Option<Theme>,
}

impl Mat4LabApp {
    /// Creates the app from eframe's creation context, the widget's options, and
    /// the options that were rejected while building them (shown to the user).
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        options: Options,
        rejected: Vec<OptionError>,
    ) -> Self {
        crate::fonts::install(&cc.egui_ctx);
        let has_gpu = crate::view3d::install_renderer(cc.wgpu_render_state.as_ref());
        for e in &rejected {
            log::warn!("Mat4 Lab: {e}; using the default instead");
        }
        let notes = rejected
            .iter()
            .map(|e| format!("{e}; using the default instead"))
            .collect();
        let mut app = Self {
            axis_fields: Default::default(),
            angle_field: ParsedField::new(""),
            playing: options.animate,
            anim_time_s: 0.0,
            camera: OrbitCamera::default(),
            has_gpu,
            notes,
            on_change: None,
            hovered_column: None,
            theme_applied: None,
            options,
        };
        app.refresh_fields();
        app
    }

    /// The current options (what `state()` reports).
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// The lesson's result matrix by rows (`[i][j]` is `M_ij`), at the set values
    /// (not the animated ones).
    pub fn matrix_rows(&self) -> Option<[[f64; 4]; 4]> {
        self.options.result_rows()
    }

    /// Sets several options strictly: on any error nothing changes and the error
    /// names the key. `value` must be a JSON object.
    pub fn set(&mut self, value: &Value) -> Result<(), OptionError> {
        let Value::Object(map) = value else {
            return Err(OptionError {
                key: "(set)".to_owned(),
                message: "expected an object of options, such as { angle: \"45deg\" }".to_owned(),
            });
        };
        self.options.set_all(map.iter().map(|(k, v)| (k.as_str(), v)))?;
        if map.contains_key("animate") {
            self.playing = self.options.animate;
        }
        self.refresh_fields();
        Ok(())
    }

    /// Replaces all options (a loaded state file, a reset).
    pub fn replace_options(&mut self, options: Options) {
        self.options = options;
        self.playing = self.options.animate;
        self.refresh_fields();
    }

    /// Registers the listener called after every change made in the UI.
    pub fn set_on_change(&mut self, listener: ChangeListener) {
        self.on_change = Some(listener);
    }

    /// True while the animation runs (the app then requests frames continuously).
    pub fn is_animating(&self) -> bool {
        self.playing && animation_applies(&self.options)
    }

    /// Starts or stops the animation.
    pub fn set_playing(&mut self, playing: bool) {
        self.playing = playing;
    }

    fn refresh_fields(&mut self) {
        let a = self.options.axis.to_array();
        self.axis_fields = std::array::from_fn(|k| ParsedField::new(format_number(a[k])));
        self.angle_field = ParsedField::new(format_angle_deg(self.options.angle_rad));
    }

    fn changed(&mut self) {
        if let Some(listener) = self.on_change.as_mut() {
            listener(&self.options);
        }
    }

    /// The angle shown right now: the set angle, or the animated one.
    pub fn shown_angle_rad(&self) -> f64 {
        if self.is_animating() {
            let phase = (self.anim_time_s / SWEEP_PERIOD_S) * std::f64::consts::TAU;
            self.options.angle_rad * 0.5 * (1.0 - phase.cos())
        } else {
            self.options.angle_rad
        }
    }

    fn apply_theme(&mut self, ctx: &egui::Context) {
        if self.theme_applied == Some(self.options.theme) {
            return;
        }
        ctx.set_theme(match self.options.theme {
            Theme::Auto => egui::ThemePreference::System,
            Theme::Light => egui::ThemePreference::Light,
            Theme::Dark => egui::ThemePreference::Dark,
        });
        self.theme_applied = Some(self.options.theme);
    }

    fn top_bar_ui(&mut self, ui: &mut Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.heading(self.options.lesson.title());
            ui.separator();
            let label = if self.playing { "❚❚ Pause" } else { "▶ Play" };
            if ui
                .button(label)
                .on_hover_text("Sweep the angle from 0 to α and back")
                .clicked()
            {
                self.playing = !self.playing;
                self.options.animate = self.playing;
                self.changed();
            }
            if ui.button("⟲ Reset view").clicked() {
                self.camera = OrbitCamera::default();
            }
        });
        let mut dismiss = false;
        for n in &self.notes {
            ui.horizontal_wrapped(|ui| {
                ui.label(RichText::new(format!("⚠ {n}")).color(ui.visuals().warn_fg_color));
            });
        }
        if !self.notes.is_empty() && ui.small_button("Dismiss").clicked() {
            dismiss = true;
        }
        if dismiss {
            self.notes.clear();
        }
    }

    fn axis_angle_controls_ui(&mut self, ui: &mut Ui) {
        let editable = self.options.editable;
        ui.label(RichText::new("Axis u").strong());
        let mut new_axis = self.options.axis;
        let mut axis_edited = false;
        ui.horizontal_wrapped(|ui| {
            for (k, name) in ["x", "y", "z"].iter().enumerate() {
                let label = format!("Axis {name}");
                if let Some(v) = self.axis_fields[k].ui(ui, &label, 56.0, editable, |t| {
                    parse::parse_number(t).map_err(|e| e.to_string())
                }) {
                    new_axis[k] = v;
                    axis_edited = true;
                }
            }
        });
        if axis_edited {
            match UnitAxis::new(new_axis) {
                Ok(_) => {
                    self.options.axis = new_axis;
                    self.changed();
                }
                Err(e) => {
                    // The whole vector is wrong, not one component: mark every field.
                    for f in &mut self.axis_fields {
                        f.error = Some(e.to_string());
                    }
                }
            }
        }
        if let Ok(unit) = UnitAxis::new(self.options.axis) {
            if unit.was_normalized() {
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
        }
        ui.add_space(4.0);
        ui.label(RichText::new("Angle α").strong());
        if let Some(rad) = self.angle_field.ui(ui, "Angle", 120.0, editable, |t| {
            parse::parse_angle(t).map_err(|e| e.to_string())
        }) {
            self.options.angle_rad = rad;
            self.changed();
        }
        let mut deg = self.options.angle_rad.to_degrees();
        let slider = egui::Slider::new(&mut deg, -360.0..=360.0)
            .suffix("°")
            // Neither snap nor clamp: the slider must never rewrite an angle the
            // student typed (0.5236 rad, or 720°); it only reports real drags.
            .clamping(egui::SliderClamping::Never)
            .text("Angle slider");
        if ui.add_enabled(editable, slider).changed() {
            self.options.angle_rad = deg.to_radians();
            self.angle_field = ParsedField::new(format_angle_deg(self.options.angle_rad));
            self.changed();
        }
        note(ui, "Type 30deg, 30°, pi/6 or 0.5236 (radians).");
    }

    fn axis_angle_matrices_ui(&self, ui: &mut Ui, parts: &RodriguesParts) {
        let alpha = parts.angle_rad;
        ui.label(format!(
            "α = {:.1}° ({:.4} rad){}:   sin α = {:.4},   1 − cos α = {:.4}",
            alpha.to_degrees(),
            alpha,
            if self.is_animating() { " (animated)" } else { "" },
            alpha.sin(),
            1.0 - alpha.cos()
        ));
        ui.horizontal_wrapped(|ui| {
            matrix_grid(ui, "U", "U", &mat4lab_core::rows3(&parts.u), None);
            matrix_grid(ui, "U²", "U²", &mat4lab_core::rows3(&parts.u2), None);
            matrix_grid(ui, "sin α U", "(sin α) U", &mat4lab_core::rows3(&parts.sin_u), None);
            matrix_grid(
                ui,
                "(1 − cos α) U²",
                "(1 − cos α) U²",
                &mat4lab_core::rows3(&parts.one_minus_cos_u2),
                None,
            );
        });
    }

    fn axis_angle_result_ui(&self, ui: &mut Ui, parts: &RodriguesParts) {
        let hl = self.hovered_column.map(|_| ui.visuals().selection.stroke.color);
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

    fn axis_angle_checks_ui(&self, ui: &mut Ui, parts: &RodriguesParts) {
        let m = parts.m;
        let u = parts.axis;
        let tol = 1e-9;
        let r_mu = (m * u - u).length();
        let r_orth = mat4lab_core::approx::max_abs_diff3(&(m.transpose() * m), &glam::DMat3::IDENTITY);
        let r_det = (m.determinant() - 1.0).abs();
        ui.label(RichText::new("Checks").strong());
        check_row(ui, "M u = u (the axis does not move)", r_mu, tol);
        check_row(ui, "Mᵀ M = I (M is orthogonal)", r_orth, tol);
        check_row(ui, "det M = 1 (no mirror)", r_det, tol);
    }

    fn lesson_text_ui(ui: &mut Ui) {
        ui.label(
            "Pick an axis u and an angle α. The matrix U turns a vector x into the cross product \
             u × x; U² is that twice. Rodrigues' formula adds three matrices entry by entry: the \
             identity, U scaled by sin α, and U² scaled by 1 − cos α. Press Play and watch every \
             entry of M follow the turning model. Try α = 0 (M becomes I) and u = 0 0 1 (the \
             familiar rotation about z). Point your right thumb along the axis: for α > 0 the \
             model turns the way your fingers curl.",
        );
        ui.label(RichText::new("M = I + (sin α) U + (1 − cos α) U²").monospace().strong());
    }

    fn controls_ui(&mut self, ui: &mut Ui) {
        let panels = self.options.panels.clone();
        if panels.contains(&Panel::Text) {
            // Open by default when there is room; on a small embed it folds away.
            let roomy = ui.ctx().content_rect().height() > 560.0;
            egui::CollapsingHeader::new("What to look at")
                .default_open(roomy)
                .show(ui, Self::lesson_text_ui);
            ui.separator();
        }
        match self.options.lesson {
            Lesson::AxisAngle => {
                if self.options.editable || panels.contains(&Panel::Matrix) {
                    self.axis_angle_controls_ui(ui);
                    ui.separator();
                }
                let parts = UnitAxis::new(self.options.axis)
                    .ok()
                    .and_then(|u| RodriguesParts::new(u, self.shown_angle_rad()).ok());
                let Some(parts) = parts else {
                    ui.colored_label(ui.visuals().error_fg_color, "The axis or angle is invalid.");
                    return;
                };
                if panels.contains(&Panel::Matrix) {
                    self.axis_angle_matrices_ui(ui, &parts);
                    self.axis_angle_result_ui(ui, &parts);
                }
                if panels.contains(&Panel::Checks) {
                    ui.separator();
                    self.axis_angle_checks_ui(ui, &parts);
                }
            }
            other => {
                ui.label(format!(
                    "The lesson \"{}\" is coming in a later version; showing its options only.",
                    other.title()
                ));
            }
        }
    }

    fn scene_params(&self, ctx: &egui::Context) -> SceneParams {
        let mut params = SceneParams {
            dark_background: ctx.global_style().visuals.dark_mode,
            camera: self.camera,
            highlight_column: self.hovered_column,
            ..SceneParams::default()
        };
        if let Ok(unit) = UnitAxis::new(self.options.axis) {
            let angle = self.shown_angle_rad();
            if let Ok(parts) = RodriguesParts::new(unit, angle) {
                params.world_from_model = parts.m4();
            }
            params.rotation_axis = Some(unit.get());
            params.arc_angle_rad = Some(angle);
            params.show_ghost = true;
        }
        params
    }
}

/// Whether animating makes sense for this lesson.
fn animation_applies(options: &Options) -> bool {
    matches!(options.lesson, Lesson::AxisAngle)
}

fn check_row(ui: &mut Ui, statement: &str, residual: f64, tol: f64) {
    let ok = residual <= tol;
    let (mark, color) = if ok {
        ("✔", egui::Color32::from_rgb(40, 160, 70))
    } else {
        ("✘", ui.visuals().error_fg_color)
    };
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new(mark).color(color).strong());
        ui.label(statement);
        ui.label(
            RichText::new(format!("residual {residual:.1e} (≤ {tol:.0e}: {})", if ok { "passed" } else { "failed" }))
                .small()
                .weak(),
        );
    });
}

/// Formats a number so that typing it back gives (almost) the same value.
fn format_number(v: f64) -> String {
    let s = format!("{v}");
    if s.len() > 12 { format!("{v:.6}") } else { s }
}

/// Formats an angle in degrees for the angle field: `30°`, `22.5°`.
fn format_angle_deg(rad: f64) -> String {
    let deg = rad.to_degrees();
    let rounded = (deg * 1e6).round() / 1e6;
    format!("{rounded}°")
}

impl eframe::App for Mat4LabApp {
    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.apply_theme(&ctx);
        if self.is_animating() {
            let dt = ctx.input(|i| i.stable_dt).min(0.1);
            self.anim_time_s = (self.anim_time_s + f64::from(dt)) % SWEEP_PERIOD_S;
            ctx.request_repaint();
        }

        let panels = self.options.panels.clone();
        let show_view = panels.contains(&Panel::View);
        let show_side = panels.iter().any(|p| *p != Panel::View);

        egui::Panel::top("mat4lab_top").show(ui, |ui| self.top_bar_ui(ui));

        if show_side {
            let width = ui.available_width();
            let panel = if show_view {
                egui::Panel::left("mat4lab_controls")
                    .resizable(true)
                    .default_size((width * 0.5).clamp(240.0, 560.0))
                    .size_range(200.0..=(width * 0.7).max(220.0))
            } else {
                egui::Panel::left("mat4lab_controls").exact_size(width)
            };
            panel.show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls_ui(ui));
            });
        }
        if show_view {
            let params = self.scene_params(&ctx);
            egui::CentralPanel::default().show(ui, |ui| {
                let r = view_ui(ui, &mut self.camera, &params, self.has_gpu);
                self.hovered_column = r.hovered_column;
            });
        }
    }
}
