//! [`Mat4LabApp`]: the one app both shells run.

use egui::{RichText, Ui};
use mat4lab_core::options::{Lesson, OptionError, Options, Panel, Theme};
use mat4lab_render::{OrbitCamera, SceneParams};
use serde_json::Value;

use crate::lessons::{
    self, LessonCtx, axis_angle::RigidFields, basis::BasisLesson, explore::ExploreLesson,
    homogeneous::HomogeneousLesson, inverse::InverseLesson, multiply::MultiplyLesson,
};
use crate::view3d::view_ui;

/// Called with the new options whenever the student changes something.
pub type ChangeListener = Box<dyn FnMut(&Options)>;

/// Seconds for one sweep 0 → α → 0 of the animation.
const SWEEP_PERIOD_S: f64 = 4.0;

/// The Mat4 Lab app: options in, lessons on screen.
pub struct Mat4LabApp {
    options: Options,
    /// Axis, angle and translation: shared by axis-angle, homogeneous and inverse.
    rigid: RigidFields,
    multiply: MultiplyLesson,
    homogeneous: HomogeneousLesson,
    inverse: InverseLesson,
    basis: BasisLesson,
    explore: ExploreLesson,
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
    /// False while the widget is off screen or its page hidden: no animation frames.
    visible: bool,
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
        Self::fresh(options, has_gpu, notes)
    }

    /// Starts over from `options` as a newly created app would (every lesson's
    /// fields, the camera, the animation), keeping the renderer and the change
    /// listener. The desktop shell's recovery after a panic inside a frame: the
    /// half-updated state of that frame is dropped, the last good options stay.
    pub fn restart(&mut self, options: Options) {
        let on_change = self.on_change.take();
        let visible = self.visible;
        *self = Self::fresh(options, self.has_gpu, Vec::new());
        self.on_change = on_change;
        self.visible = visible;
    }

    /// The app in its first state for `options` (fonts and renderer are installed
    /// by [`Self::new`]).
    fn fresh(options: Options, has_gpu: bool, notes: Vec<String>) -> Self {
        let mut app = Self {
            rigid: RigidFields::default(),
            multiply: MultiplyLesson::default(),
            homogeneous: HomogeneousLesson::default(),
            inverse: InverseLesson::default(),
            basis: BasisLesson::default(),
            explore: ExploreLesson::default(),
            playing: options.animate,
            anim_time_s: 0.0,
            camera: OrbitCamera::default(),
            has_gpu,
            notes,
            on_change: None,
            hovered_column: None,
            theme_applied: None,
            visible: true,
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
        self.options
            .set_all(map.iter().map(|(k, v)| (k.as_str(), v)))?;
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

    /// Tells the app whether it can be seen; while not, the animation requests
    /// no frames (it resumes where it was).
    pub fn set_visible(&mut self, visible: bool) {
        self.visible = visible;
    }

    /// Starts or stops the animation.
    pub fn set_playing(&mut self, playing: bool) {
        self.playing = playing;
    }

    fn refresh_fields(&mut self) {
        self.rigid.refresh(&self.options);
        self.multiply.refresh(&self.options);
        self.basis.refresh(&self.options);
        self.explore.refresh(&self.options);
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
            ui.label(RichText::new("Mat4 Lab").strong());
            self.lesson_picker_ui(ui);
            if animation_applies(&self.options) {
                let label = if self.playing {
                    "❚❚ Pause"
                } else {
                    "▶ Play"
                };
                if ui
                    .button(label)
                    .on_hover_text("Sweep the angle from 0 to α and back")
                    .clicked()
                {
                    self.playing = !self.playing;
                    self.options.animate = self.playing;
                    self.changed();
                }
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

    fn lesson_picker_ui(&mut self, ui: &mut Ui) {
        let current = self.options.lesson;
        let mut picked = current;
        ui.separator();
        let label = ui.label("Lesson");
        let picker = egui::ComboBox::from_id_salt("mat4lab_lesson")
            .selected_text(current.title())
            .show_ui(ui, |ui| {
                for lesson in Lesson::ALL {
                    ui.selectable_value(&mut picked, lesson, lesson.title());
                }
            });
        // Named "Lesson" for screen readers by the label before it.
        let _ = picker.response.labelled_by(label.id);
        if picked != current {
            // Through the core, so the lesson id is validated in one place.
            match self.options.set("lesson", &Value::from(picked.id())) {
                Ok(()) => {
                    self.refresh_fields();
                    self.changed();
                }
                Err(e) => self.notes.push(e.to_string()),
            }
        }
    }

    fn lesson_text_ui(&self, ui: &mut Ui) {
        match self.options.lesson {
            Lesson::Multiply => lessons::multiply::text_ui(ui),
            Lesson::Homogeneous => lessons::homogeneous::text_ui(ui),
            Lesson::Inverse => lessons::inverse::text_ui(ui),
            Lesson::Basis => lessons::basis::text_ui(ui),
            Lesson::AxisAngle => lessons::axis_angle::text_ui(ui),
            Lesson::Explore => lessons::explore::text_ui(ui),
        }
    }

    fn controls_ui(&mut self, ui: &mut Ui) {
        let panels = self.options.panels.clone();
        if panels.contains(&Panel::Text) {
            // Open by default when there is room; on a small embed it folds away.
            let roomy = ui.ctx().content_rect().height() > 560.0;
            egui::CollapsingHeader::new("What to look at")
                .id_salt(("lesson text", self.options.lesson.id()))
                .default_open(roomy)
                .show(ui, |ui| self.lesson_text_ui(ui));
            ui.separator();
        }
        let shown_angle_rad = self.shown_angle_rad();
        let animating = self.is_animating();
        let lesson = self.options.lesson;
        let mut cx = LessonCtx {
            options: &mut self.options,
            panels,
            hovered_column: self.hovered_column,
            shown_angle_rad,
            animating,
        };
        let changed = match lesson {
            Lesson::AxisAngle => lessons::axis_angle::ui(&mut self.rigid, ui, &mut cx),
            Lesson::Multiply => self.multiply.ui(ui, &mut cx),
            Lesson::Homogeneous => self.homogeneous.ui(&mut self.rigid, ui, &mut cx),
            Lesson::Inverse => self.inverse.ui(&mut self.rigid, ui, &mut cx),
            Lesson::Basis => self.basis.ui(ui, &mut cx),
            Lesson::Explore => self.explore.ui(ui, &mut cx),
        };
        if changed {
            self.changed();
        }
    }

    fn scene_params(&self, ctx: &egui::Context) -> SceneParams {
        let mut params = SceneParams {
            dark_background: ctx.global_style().visuals.dark_mode,
            camera: self.camera,
            highlight_column: self.hovered_column,
            show_ghost: true,
            ..SceneParams::default()
        };
        let o = &self.options;
        match o.lesson {
            Lesson::AxisAngle => lessons::axis_angle::scene(o, self.shown_angle_rad(), &mut params),
            Lesson::Multiply => self.multiply.scene(o, &mut params),
            Lesson::Homogeneous => lessons::homogeneous::scene(o, &mut params),
            Lesson::Inverse => self.inverse.scene(o, &mut params),
            Lesson::Basis => self.basis.scene(o, &mut params),
            Lesson::Explore => self.explore.scene(o, &mut params),
        }
        params
    }
}

/// Whether animating makes sense for this lesson.
fn animation_applies(options: &Options) -> bool {
    matches!(options.lesson, Lesson::AxisAngle)
}

impl eframe::App for Mat4LabApp {
    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.apply_theme(&ctx);
        if self.is_animating() {
            let dt = ctx.input(|i| i.stable_dt).min(0.1);
            self.anim_time_s = (self.anim_time_s + f64::from(dt)) % SWEEP_PERIOD_S;
            if self.visible {
                ctx.request_repaint();
            }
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
