//! [`Mat4LabApp`]: the one app both shells run.

use std::sync::Arc;

use egui::{RichText, Ui};
use mat4lab_core::options::{AngleUnit, Lesson, OptionError, Options, Panel, Theme};
use mat4lab_core::task::TaskCheck;
use mat4lab_render::{OrbitCamera, SceneParams};
use serde_json::Value;

use crate::lessons::{self, LessonCtx, LessonView};
use crate::view3d::view_ui;

/// Called with the new options whenever the student changes something.
pub type ChangeListener = Box<dyn FnMut(&Options)>;

/// Called after every check of the task (the Check button or
/// [`Mat4LabApp::check_task`]), with its result and the options after it.
pub type CheckListener = Box<dyn FnMut(&TaskCheck, &Options)>;

/// Receives the 3D view when the student saves it as PNG: `(width, height,
/// rgba)`, the pixels row by row from the top, 4 bytes each (red, green, blue,
/// alpha, not premultiplied), so `rgba.len()` is `width × height × 4`. The
/// shell encodes and saves them (the browser's canvas on the web).
pub type PngSink = Box<dyn FnMut(u32, u32, Vec<u8>)>;

/// Where the Settings menu's "Third-party notices" points: the licenses of
/// everything the app contains (`THIRD-PARTY-NOTICES.html`, which `cargo
/// xtask build` puts beside the loader and `cargo xtask dist-desktop` beside
/// the binary).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Notices {
    /// A link (the web: the file beside the loader, as an absolute URL).
    Url(String),
    /// A file, shown by its path (the desktop: beside the binary).
    File(String),
}

impl Default for Notices {
    /// The file's name as a relative link.
    fn default() -> Self {
        Self::Url(NOTICES_FILE.to_owned())
    }
}

/// The third-party notices' file name, beside the loader and the binary.
pub const NOTICES_FILE: &str = "THIRD-PARTY-NOTICES.html";

/// Where a "Save view as PNG" is.
enum Shot {
    /// Nothing asked.
    Idle,
    /// Asked: the screenshot is requested next frame, once the menu is closed.
    Queued,
    /// Requested: waiting for the integration to hand over the frame.
    Waiting {
        /// The 3D view, in points, when the screenshot was requested.
        rect: egui::Rect,
        /// Physical pixels per point then.
        pixels_per_point: f32,
        /// Filled by the screenshot callback (which must be `Send`).
        slot: Arc<egui::mutex::Mutex<Option<Arc<egui::ColorImage>>>>,
        /// `ctx.input().time` of the request (the integration may not
        /// support screenshots, so the wait has a limit).
        asked_s: f64,
    },
}

/// Seconds to wait for a screenshot before saying it did not come (a software
/// WebGL2 reads the frame back slowly on a loaded machine).
const SHOT_TIMEOUT_S: f64 = 20.0;

/// Seconds for one sweep 0 → α → 0 of the animation.
const SWEEP_PERIOD_S: f64 = 4.0;

/// The Mat4 Lab app: options in, lessons on screen.
pub struct Mat4LabApp {
    options: Options,
    /// Every lesson's view, in the order of [`Lesson::ALL`].
    views: Vec<Box<dyn LessonView>>,
    /// The "Rotation as …" section under every lesson.
    rotation: crate::rotation_ui::RotationSection,
    /// Whether the animation runs (starts from `options.animate`).
    playing: bool,
    /// Time into the animation, seconds.
    anim_time_s: f64,
    camera: OrbitCamera,
    /// Whether the student has orbited or zoomed since the last reset: then
    /// the camera stays theirs and is not framed.
    camera_moved: bool,
    has_gpu: bool,
    /// Messages about options that were rejected at start (shown until dismissed).
    notes: Vec<String>,
    on_change: Option<ChangeListener>,
    on_check: Option<CheckListener>,
    /// The task panel's fields (the answer blanks as typed).
    task: crate::task_ui::TaskPanel,
    hovered_column: Option<usize>,
    theme_applied: Option<Theme>,
    /// egui's dark visuals, taken before the high-contrast theme replaces them.
    dark_visuals: Option<egui::Visuals>,
    /// Whether the page prefers more contrast (web: set by the loader).
    prefers_contrast: bool,
    /// The text scale the style was last set to, and egui's own text
    /// styles it scales (taken at the first frame).
    text_scale_applied: Option<(
        f64,
        std::collections::BTreeMap<egui::TextStyle, egui::FontId>,
    )>,
    /// False while the widget is off screen or its page hidden: no animation frames.
    visible: bool,
    /// Where saved PNGs of the view go (`None`: no "Save view as PNG").
    png_sink: Option<PngSink>,
    shot: Shot,
    /// The 3D view's rect in the last frame, in points.
    view_rect: Option<egui::Rect>,
    /// Where the About part links the third-party notices.
    notices: Notices,
    /// Whether the shell shows a text view (`text_view`): the web; the
    /// Settings menu then offers it.
    text_view_shown_by_shell: bool,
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
        round_corners_lightly(&cc.egui_ctx);
        cc.egui_ctx.add_plugin(crate::batch::MergeClips);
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
    /// fields, the camera, the animation), keeping the renderer, the change
    /// listener and the PNG sink. The desktop shell's recovery after a panic
    /// inside a frame: the half-updated state of that frame is dropped, the
    /// last good options stay.
    pub fn restart(&mut self, options: Options) {
        let on_change = self.on_change.take();
        let on_check = self.on_check.take();
        let png_sink = self.png_sink.take();
        let notices = std::mem::take(&mut self.notices);
        let visible = self.visible;
        *self = Self::fresh(options, self.has_gpu, Vec::new());
        self.on_change = on_change;
        self.on_check = on_check;
        self.png_sink = png_sink;
        self.notices = notices;
        self.visible = visible;
    }

    /// The app in its first state for `options` (fonts and renderer are installed
    /// by [`Self::new`]).
    fn fresh(options: Options, has_gpu: bool, notes: Vec<String>) -> Self {
        let mut app = Self {
            views: Lesson::ALL.into_iter().map(lessons::view_for).collect(),
            rotation: Default::default(),
            playing: options.animate,
            anim_time_s: 0.0,
            camera: OrbitCamera::default(),
            camera_moved: false,
            has_gpu,
            notes,
            on_change: None,
            on_check: None,
            task: Default::default(),
            hovered_column: None,
            theme_applied: None,
            dark_visuals: None,
            prefers_contrast: false,
            text_scale_applied: None,
            visible: true,
            png_sink: None,
            shot: Shot::Idle,
            view_rect: None,
            notices: Notices::default(),
            text_view_shown_by_shell: false,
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

    /// The rotation block of the lesson's result in every form, as the web's
    /// `rotation()` returns it; `None` (`null`) when the block is no rotation.
    pub fn rotation(&self) -> Option<Value> {
        match self.options.rotation_forms() {
            Some(Ok(forms)) => Some(forms.to_json()),
            _ => None,
        }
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

    /// Registers the listener called after every check of the task.
    pub fn set_on_check(&mut self, listener: CheckListener) {
        self.on_check = Some(listener);
    }

    /// Checks the task's answer, as the Check button does (the web's
    /// `check()`): counts the attempt, shows the feedback, calls the check
    /// listener and then the change listener (the progress is in the state).
    pub fn check_task(&mut self) -> Result<TaskCheck, OptionError> {
        let result = self.options.check_task()?;
        if let Some(listener) = self.on_check.as_mut() {
            listener(&result, &self.options);
        }
        self.task.announce(&result);
        self.changed();
        Ok(result)
    }

    /// Shows the task's solution where it is offered ("Show solution").
    pub fn show_solution(&mut self) -> Result<(), OptionError> {
        self.options.reveal_solution()?;
        self.refresh_fields();
        self.changed();
        Ok(())
    }

    /// Starts the task again: no attempts, an empty answer.
    pub fn reset_task(&mut self) {
        self.options.reset_task();
        self.refresh_fields();
        self.changed();
    }

    /// Installs where "Save view as PNG" sends the view's pixels (see
    /// [`PngSink`]); without a sink the button is not shown.
    pub fn set_png_sink(&mut self, sink: PngSink) {
        self.png_sink = Some(sink);
    }

    /// Sets where the Settings menu's "Third-party notices" points (the
    /// default: the file's name as a relative link).
    pub fn set_notices(&mut self, notices: Notices) {
        self.notices = notices;
    }

    /// True while the animation runs (the app then requests frames continuously).
    pub fn is_animating(&self) -> bool {
        self.playing && animation_applies(&self.options)
    }

    /// Tells the app that its shell shows the `text_view` option (the web's
    /// accessible twin, made visible): the Settings menu then has "Text view".
    pub fn set_text_view_available(&mut self) {
        self.text_view_shown_by_shell = true;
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
        for view in &mut self.views {
            view.refresh(&self.options);
        }
        self.rotation.refresh();
        self.task.refresh(&self.options);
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

    /// The theme shown: the option's, with `auto` taken as high contrast
    /// when the page asks for it ([`Self::set_prefers_contrast`]).
    pub fn effective_theme(&self) -> Theme {
        match self.options.theme {
            Theme::Auto if self.prefers_contrast => Theme::Contrast,
            theme => theme,
        }
    }

    /// Tells the app whether the page prefers more contrast (`prefers-contrast:
    /// more` or `forced-colors: active`): `theme: "auto"` then shows the
    /// high-contrast theme. `state()` keeps `auto`.
    pub fn set_prefers_contrast(&mut self, prefers: bool) {
        self.prefers_contrast = prefers;
    }

    fn apply_theme(&mut self, ctx: &egui::Context) {
        let theme = self.effective_theme();
        if self.theme_applied == Some(theme) {
            return;
        }
        // egui's dark visuals (with the app's corners), kept to restore after contrast.
        let dark = self
            .dark_visuals
            .get_or_insert_with(|| ctx.style_of(egui::Theme::Dark).visuals.clone())
            .clone();
        let contrast = theme == Theme::Contrast;
        ctx.style_mut_of(egui::Theme::Dark, |style| {
            style.visuals = if contrast {
                crate::contrast::visuals(&dark)
            } else {
                dark.clone()
            };
        });
        ctx.set_theme(match theme {
            Theme::Auto => egui::ThemePreference::System,
            Theme::Light => egui::ThemePreference::Light,
            Theme::Dark | Theme::Contrast => egui::ThemePreference::Dark,
        });
        self.theme_applied = Some(theme);
    }

    /// Sets every text style to the `text_scale` factor of egui's own size
    /// (the fields and buttons grow with their text).
    fn apply_text_scale(&mut self, ctx: &egui::Context) {
        use mat4lab_core::approx::approx_eq;
        let scale = self.options.text_scale;
        let base = match &self.text_scale_applied {
            Some((applied, _)) if approx_eq(*applied, scale, 1e-12) => return,
            Some((_, base)) => base.clone(),
            None => ctx.global_style().text_styles.clone(),
        };
        let scaled = base
            .iter()
            .map(|(style, font)| {
                // f32 is egui's unit for sizes; the factors are 1 to 2.
                #[allow(clippy::cast_possible_truncation)]
                let size = font.size * scale as f32;
                (style.clone(), egui::FontId::new(size, font.family.clone()))
            })
            .collect();
        ctx.all_styles_mut(|style| style.text_styles.clone_from(&scaled));
        self.text_scale_applied = Some((scale, base));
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
                self.camera_moved = false;
            }
            // No hover text: after "Save view as PNG" the pointer rests here,
            // and a tooltip could reach into the saved view.
            ui.menu_button("Settings ▾", |ui| self.settings_ui(ui));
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

    /// The settings menu: theme, angle unit, saving the view, and About.
    fn settings_ui(&mut self, ui: &mut Ui) {
        ui.label(RichText::new("Theme").strong());
        let mut theme = self.options.theme;
        ui.horizontal(|ui| {
            ui.radio_value(&mut theme, Theme::Auto, "Auto")
                .on_hover_text("Follow the page or the system");
            ui.radio_value(&mut theme, Theme::Light, "Light");
            ui.radio_value(&mut theme, Theme::Dark, "Dark");
        });
        if theme != self.options.theme {
            self.set_option("theme", theme.id());
        }
        ui.separator();
        ui.label(RichText::new("Show angles in").strong());
        let mut unit = self.options.angle_unit;
        ui.horizontal(|ui| {
            ui.radio_value(&mut unit, AngleUnit::Deg, "Degrees");
            ui.radio_value(&mut unit, AngleUnit::Rad, "Radians");
        });
        if unit != self.options.angle_unit && self.set_option("angle_unit", unit.id()) {
            // Every angle field is rewritten in the new unit.
            self.refresh_fields();
        }
        ui.label(
            RichText::new("Typed angles are read in either: 30deg, 30°, pi/6, 0.5236.")
                .small()
                .weak(),
        );
        if self.can_save_png() {
            ui.separator();
            let busy = !matches!(self.shot, Shot::Idle);
            if ui
                .add_enabled(!busy, egui::Button::new("Save view as PNG"))
                .on_hover_text("Save the 3D view as it is now, at screen resolution")
                .clicked()
            {
                self.shot = Shot::Queued;
                log::info!("Mat4 Lab: saving the 3D view as PNG");
                // A message floating over the view would be in the picture.
                crate::flash::clear(ui.ctx());
                ui.ctx().request_repaint();
                ui.close();
            }
        }
        // After "Save view as PNG": the browser test Tabs to it with fixed counts.
        ui.separator();
        let mut contrast = self.options.theme == Theme::Contrast;
        if ui
            .checkbox(&mut contrast, "High contrast")
            .on_hover_text("White on black, for low vision and projectors")
            .changed()
        {
            let theme = if contrast {
                Theme::Contrast
            } else {
                Theme::Auto
            };
            self.set_option("theme", theme.id());
        }
        ui.label(RichText::new("Text size").strong());
        let mut scale = self.options.text_scale;
        let approx_eq = mat4lab_core::approx::approx_eq;
        ui.horizontal_wrapped(|ui| {
            for s in mat4lab_core::options::table::TEXT_SCALES {
                let label = format!("{:.0} %", s * 100.0);
                if ui.radio(approx_eq(scale, *s, 1e-12), label).clicked() {
                    scale = *s;
                }
            }
        });
        if !approx_eq(scale, self.options.text_scale, 1e-12) {
            match self.options.set("text_scale", &serde_json::json!(scale)) {
                Ok(()) => self.changed(),
                Err(e) => self.notes.push(e.to_string()),
            }
        }
        if self.text_view_shown_by_shell {
            let mut text_view = self.options.text_view;
            if ui
                .checkbox(&mut text_view, "Text view")
                .on_hover_text("The inputs and results as text, in place of the 3D widget")
                .changed()
            {
                self.set_option("text_view", if text_view { "true" } else { "false" });
                ui.close();
            }
        }
        self.about_ui(ui);
    }

    /// The About part of the Settings menu: version, license, the notices.
    fn about_ui(&self, ui: &mut Ui) {
        ui.separator();
        ui.label(RichText::new("About Mat4 Lab").strong());
        ui.label(format!("Version {}", env!("CARGO_PKG_VERSION")));
        ui.label("License: MIT OR Apache-2.0");
        match &self.notices {
            Notices::Url(url) => {
                // In a new tab: the student keeps the course page (or, in an
                // iframe, the widget) where it was.
                ui.add(
                    egui::Hyperlink::from_label_and_url("Third-party notices", url)
                        .open_in_new_tab(true),
                );
            }
            Notices::File(path) => {
                ui.label("Third-party notices:");
                ui.label(RichText::new(path).small().weak());
            }
        }
    }

    /// Sets one option from the top bar through the core and reports the
    /// change; a rejection becomes a note. True when it was set.
    fn set_option(&mut self, key: &str, value: &str) -> bool {
        match self.options.set(key, &Value::from(value)) {
            Ok(()) => {
                self.changed();
                true
            }
            Err(e) => {
                self.notes.push(e.to_string());
                false
            }
        }
    }

    /// Whether a "Save view as PNG" is under way: pressed, and its picture
    /// not yet handed to the sink (nor given up on).
    pub fn saving_view(&self) -> bool {
        !matches!(self.shot, Shot::Idle)
    }

    /// Whether "Save view as PNG" applies: a sink, and a 3D view drawn by the GPU.
    fn can_save_png(&self) -> bool {
        self.png_sink.is_some() && self.has_gpu && self.options.panels.contains(&Panel::View)
    }

    /// Moves a "Save view as PNG" along: requests the screenshot once the
    /// menu is closed, then crops the frame to the 3D view and hands it to the sink.
    fn shot_step(&mut self, ctx: &egui::Context) {
        match &mut self.shot {
            Shot::Idle => {}
            Shot::Queued => {
                let Some(rect) = self.view_rect else {
                    self.shot = Shot::Idle;
                    crate::flash::show(ctx, "⚠ There is no 3D view to save".to_owned());
                    return;
                };
                let slot = Arc::new(egui::mutex::Mutex::new(None));
                let filled = Arc::clone(&slot);
                let repaint = ctx.clone();
                ctx.request_screenshot(move |image| {
                    *filled.lock() = Some(image);
                    repaint.request_repaint();
                });
                self.shot = Shot::Waiting {
                    rect,
                    pixels_per_point: ctx.pixels_per_point(),
                    slot,
                    asked_s: ctx.input(|i| i.time),
                };
            }
            Shot::Waiting {
                rect,
                pixels_per_point,
                slot,
                asked_s,
            } => {
                let image = slot.lock().take();
                let Some(image) = image else {
                    if ctx.input(|i| i.time) - *asked_s > SHOT_TIMEOUT_S {
                        self.shot = Shot::Idle;
                        log::warn!("Mat4 Lab: the screenshot for Save view as PNG did not come");
                        crate::flash::show(ctx, "⚠ The view could not be captured here".to_owned());
                    } else {
                        // Frames keep the GPU readback going; the callback also asks for one.
                        ctx.request_repaint_after(std::time::Duration::from_millis(30));
                    }
                    return;
                };
                let (rect, ppp) = (*rect, *pixels_per_point);
                self.shot = Shot::Idle;
                let Some((w, h, rgba)) = crop_rgba(&image, rect, ppp) else {
                    crate::flash::show(ctx, "⚠ The view was empty; nothing saved".to_owned());
                    return;
                };
                if let Some(sink) = self.png_sink.as_mut() {
                    sink(w, h, rgba);
                    crate::flash::show(ctx, format!("Saved the view as PNG ({w} × {h})"));
                }
            }
        }
    }

    fn lesson_picker_ui(&mut self, ui: &mut Ui) {
        let current = self.options.lesson;
        let mut picked = current;
        ui.separator();
        let label = ui.label("Lesson");
        // A task is about its lesson: the picker waits until it is cleared.
        let free = self.options.task.is_none();
        let picker = ui.add_enabled_ui(free, |ui| {
            egui::ComboBox::from_id_salt("mat4lab_lesson")
                .selected_text(current.title())
                .show_ui(ui, |ui| {
                    for lesson in Lesson::ALL {
                        ui.selectable_value(&mut picked, lesson, lesson.title());
                    }
                })
        });
        let picker = picker.inner;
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

    fn controls_ui(&mut self, ui: &mut Ui) {
        let mut panels = self.options.panels.clone();
        if self.options.hides_results() {
            // The lesson's matrices and checks would give the answer away.
            panels.retain(|p| !matches!(p, Panel::Matrix | Panel::Checks));
        }
        let action = self.task.ui(ui, &mut self.options);
        self.task_action(action);
        if panels.contains(&Panel::Text) {
            // Open by default when there is room; on a small embed, and under
            // the view of the narrow layout, it folds away.
            let content = ui.ctx().content_rect();
            let roomy = content.height() > 560.0 && !is_narrow(content.width());
            egui::CollapsingHeader::new("What to look at")
                .id_salt(("lesson text", self.options.lesson.id()))
                .default_open(roomy)
                .show(ui, |ui| match self.options.caption_text() {
                    // The author's caption is plain text, shown as a label.
                    Some(caption) => {
                        ui.label(caption);
                    }
                    None => lessons::text_ui(ui, self.options.lesson),
                });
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
        let mut changed = self
            .views
            .get_mut(lesson.index())
            .is_some_and(|view| view.ui(ui, &mut cx));
        if cx.shows(Panel::Matrix) {
            ui.separator();
            if self.rotation.ui(ui, &mut cx) {
                changed = true;
                // The lesson's own fields show what the quaternion or order set.
                if let Some(view) = self.views.get_mut(lesson.index()) {
                    view.refresh(cx.options);
                }
            }
        }
        if changed {
            self.changed();
        }
    }

    /// Carries out what the task panel asked for.
    fn task_action(&mut self, action: crate::task_ui::TaskAction) {
        use crate::task_ui::TaskAction;
        match action {
            TaskAction::None => {}
            TaskAction::Check => {
                if let Err(e) = self.check_task() {
                    self.notes.push(e.to_string());
                }
            }
            TaskAction::Reveal => {
                if let Err(e) = self.show_solution() {
                    self.notes.push(e.to_string());
                }
            }
            TaskAction::Reset => self.reset_task(),
            TaskAction::AnswerChanged => self.changed(),
            TaskAction::TourStep(k) => match self.options.set("tour_step", &Value::from(k)) {
                Ok(()) => {
                    self.playing = self.options.animate;
                    self.refresh_fields();
                    self.changed();
                }
                Err(e) => self.notes.push(e.to_string()),
            },
        }
    }

    /// The narrow layout: the 3D view at the full width on top, in a panel
    /// the student can resize by its lower edge, and the controls scrolling
    /// below it.
    fn narrow_ui(&mut self, ui: &mut Ui, ctx: &egui::Context) {
        let height = ui.available_height();
        let mut params = self.scene_params(ctx);
        self.frame_camera(ctx, &mut params);
        egui::Panel::top("mat4lab_view_narrow")
            .resizable(true)
            .default_size(narrow_view_height(ui.available_width(), height))
            .size_range(NARROW_VIEW_MIN..=(height - NARROW_PANEL_MIN).max(NARROW_VIEW_MIN))
            .show(ui, |ui| {
                let before = self.camera;
                let r = view_ui(ui, &mut self.camera, &params, self.has_gpu);
                self.note_camera_input(before);
                self.hovered_column = r.hovered_column;
                self.view_rect = Some(r.rect);
            });
        egui::CentralPanel::default().show(ui, |ui| {
            egui::ScrollArea::vertical()
                .id_salt("mat4lab_controls_narrow")
                .show(ui, |ui| self.controls_ui(ui));
        });
    }

    /// After the view's own input: an orbit or a zoom makes the camera the
    /// student's; a reset (to the default) hands it back to the framing.
    fn note_camera_input(&mut self, before: OrbitCamera) {
        if self.camera != before {
            self.camera_moved = self.camera != OrbitCamera::default();
        }
    }

    /// Frames the scene: while the student has not moved the camera, it
    /// eases to look at the model, its ghost and the gimbal whenever the
    /// default view would cut one of them, and back to the default when
    /// that shows them all.
    ///
    /// Takes the frame's scene and gives it the framed camera, so the scene
    /// is computed once a frame.
    fn frame_camera(&mut self, ctx: &egui::Context, params: &mut SceneParams) {
        const EASE_S: f32 = 0.3;
        if self.camera_moved {
            return;
        }
        let Some(rect) = self.view_rect else {
            return;
        };
        let aspect = rect.width() / rect.height().max(1.0);
        let points = params.points_to_frame();
        let home = OrbitCamera::default();
        let goal = if home.sees_all(&points, aspect, 0.05) {
            home
        } else {
            home.framing(&points, aspect)
        };
        let id = egui::Id::unique("mat4lab_camera_framing");
        let animate = |k: &str, value: f32| ctx.animate_value_with_time(id.with(k), value, EASE_S);
        self.camera.target = glam::Vec3::new(
            animate("x", goal.target.x),
            animate("y", goal.target.y),
            animate("z", goal.target.z),
        );
        self.camera.distance = animate("distance", goal.distance);
        params.camera = self.camera;
    }

    fn scene_params(&self, ctx: &egui::Context) -> SceneParams {
        self.scene_params_on(ctx.global_style().visuals.dark_mode)
    }

    /// The camera the 3D view draws with now (framed, or the student's).
    pub fn camera(&self) -> OrbitCamera {
        self.camera
    }

    /// The world points the view frames now: the model's extreme points, its
    /// ghost's and the gimbal's (see [`SceneParams::points_to_frame`]).
    pub fn scene_points(&self) -> Vec<glam::DVec3> {
        self.scene_params_on(true).points_to_frame()
    }

    fn scene_params_on(&self, dark_background: bool) -> SceneParams {
        let mut params = SceneParams {
            dark_background,
            high_contrast: self.effective_theme() == Theme::Contrast,
            camera: self.camera,
            highlight_column: self.hovered_column,
            show_ghost: true,
            ..SceneParams::default()
        };
        let o = &self.options;
        if let Some(view) = self.views.get(o.lesson.index()) {
            let moment = view.moment(o, self.shown_angle_rad());
            params.show(&o.lesson.spec().scene(o, &moment));
            view.adjust_scene(o, &mut params);
        }
        params.target_pose = o.task.as_ref().and_then(mat4lab_core::task::target_pose);
        params
    }
}

/// The part of `image` (a whole-window screenshot) under `rect` (points), as
/// `(width, height, rgba)` with unmultiplied RGBA bytes; `None` when the rect
/// covers no pixel of the image.
fn crop_rgba(image: &egui::ColorImage, rect: egui::Rect, ppp: f32) -> Option<(u32, u32, Vec<u8>)> {
    let [iw, ih] = image.size;
    // Rounded to whole pixels and clamped to the image; the casts stay in 0..=size.
    let px = |v: f32, max: usize| ((v * ppp).round().max(0.0) as usize).min(max);
    let (x0, x1) = (px(rect.min.x, iw), px(rect.max.x, iw));
    let (y0, y1) = (px(rect.min.y, ih), px(rect.max.y, ih));
    if x1 <= x0 || y1 <= y0 {
        return None;
    }
    let mut rgba = Vec::with_capacity((x1 - x0) * (y1 - y0) * 4);
    for y in y0..y1 {
        let row = image.pixels.get(y * iw + x0..y * iw + x1)?;
        for c in row {
            rgba.extend_from_slice(&c.to_srgba_unmultiplied());
        }
    }
    let w = u32::try_from(x1 - x0).ok()?;
    let h = u32::try_from(y1 - y0).ok()?;
    Some((w, h, rgba))
}

/// Below this width (points) the panel and the 3D view no longer fit side by
/// side: the panel needs about 240 for a 4 × 4 grid, and a view under about
/// 300 wide cuts the model (and the ghost) at its edges. Narrower widgets put
/// the view above the panel instead, at the full width.
pub const NARROW_WIDTH: f32 = 560.0;

/// The narrow layout's smallest 3D view height, points.
const NARROW_VIEW_MIN: f32 = 160.0;

/// The least the narrow layout leaves the panel below the view, points.
const NARROW_PANEL_MIN: f32 = 100.0;

/// Whether a widget `width` points wide takes the narrow layout.
fn is_narrow(width: f32) -> bool {
    width < NARROW_WIDTH
}

/// The narrow layout's first 3D view height for the space under the top bar
/// (`width` × `height` points): 45 % of the height, so the model stays large
/// on a phone and the panel keeps the rest, at least [`NARROW_VIEW_MIN`],
/// and never taller than wide (a taller view only adds empty floor).
fn narrow_view_height(width: f32, height: f32) -> f32 {
    (height * 0.45)
        .min(width)
        .max(NARROW_VIEW_MIN)
        .min((height - NARROW_PANEL_MIN).max(NARROW_VIEW_MIN))
}

/// The corner radius of the widgets (buttons, fields, sliders, menus' buttons),
/// in points: egui's own for its frames, 4.
const WIDGET_CORNER_RADIUS: u8 = 4;

/// Gives the widgets the corner radius of egui's frames ([`WIDGET_CORNER_RADIUS`])
/// in both themes, instead of egui's 6.
///
/// egui draws a corner of a radius over 5 pixels (counting the half pixel of
/// anti-aliasing) with 9 points, and one of 4 with 5: the widgets' corners were
/// about a third of the vertices of an animating frame, all of which are
/// tessellated and uploaded every frame. Pinned by a UI test (the bytes of the
/// animating frame's meshes).
fn round_corners_lightly(ctx: &egui::Context) {
    ctx.all_styles_mut(|style| {
        let radius = egui::CornerRadius::same(WIDGET_CORNER_RADIUS);
        let w = &mut style.visuals.widgets;
        for visuals in [&mut w.inactive, &mut w.hovered, &mut w.active, &mut w.open] {
            visuals.corner_radius = radius;
        }
    });
}

/// Whether animating makes sense for this lesson.
fn animation_applies(options: &Options) -> bool {
    options.lesson.spec().animates()
}

impl eframe::App for Mat4LabApp {
    fn raw_input_hook(&mut self, _ctx: &egui::Context, raw_input: &mut egui::RawInput) {
        crate::fonts::cap_texture_side(raw_input);
    }

    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.apply_theme(&ctx);
        self.apply_text_scale(&ctx);
        self.shot_step(&ctx);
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

        if show_side && show_view && is_narrow(ui.available_width()) {
            self.narrow_ui(ui, &ctx);
            crate::flash::ui(ui);
            return;
        }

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
        if !show_view {
            self.view_rect = None;
        }
        if show_view {
            let mut params = self.scene_params(&ctx);
            self.frame_camera(&ctx, &mut params);
            egui::CentralPanel::default().show(ui, |ui| {
                let before = self.camera;
                let r = view_ui(ui, &mut self.camera, &params, self.has_gpu);
                self.note_camera_input(before);
                self.hovered_column = r.hovered_column;
                self.view_rect = Some(r.rect);
            });
        }
        crate::flash::ui(ui);
    }
}
