//! The window: [`DesktopApp`] draws a menu bar (File, Copy matrix, View) and
//! delegates everything else to the shared [`Mat4LabApp`].

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, mpsc};

use egui::{Key, KeyboardShortcut, Modifiers, RichText, Ui, ViewportCommand};
use mat4lab_core::export::{ExportFormat, export};
use mat4lab_core::options::Options;
use mat4lab_render::Headless;
use mat4lab_ui::Mat4LabApp;

use crate::cli::{parse_size, printable, read_state};
use crate::crash::{
    DeviceLoss, LOSE_DEVICE_AT_FRAME_VAR, PANIC_AT_FRAME_VAR, PANIC_OUTSIDE_AT_FRAME_VAR,
    RESTARTED_VAR,
};
use crate::offscreen;
use crate::settings::Settings;

/// Frames a scripted window screenshot waits for the layout (panel sizes,
/// fonts, the first 3D render) to settle.
const SETTLE_FRAMES: u64 = 5;
/// Frames a scripted window screenshot waits for the image before failing.
const SCREENSHOT_PATIENCE_FRAMES: u64 = 600;

/// The text size of presentation mode (the `text_scale` option), for a projector.
const PRESENTATION_TEXT_SCALE: f64 = 2.0;

const OPEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
const SAVE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
const QUIT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Q);
const PRESENT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F5);
const FULLSCREEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F11);

/// How the window was started (from the command line).
#[derive(Debug, Clone, Default)]
pub struct ShellConfig {
    /// Where the settings live (`None`: nowhere, nothing persists).
    pub settings_path: Option<PathBuf>,
    /// The loaded settings.
    pub settings: Settings,
    /// Messages to show once (a corrupt settings file, a restored state).
    pub notes: Vec<String>,
    /// The size of "Export view as PNG", from `--size`.
    pub view_size_px: [u32; 2],
    /// Close after this many frames and print "rendered N frames".
    pub quit_after_frames: Option<u64>,
    /// Save a PNG of the whole window once it has settled, then close.
    pub window_screenshot: Option<PathBuf>,
    /// Set when a scripted run fails (the exit status is then non-zero).
    pub failure: Arc<Mutex<Option<String>>>,
    /// The command line, for the restart after a device loss.
    pub args: Vec<String>,
    /// Test hook: the shared app's UI pass panics in this frame.
    pub panic_at_frame: Option<u64>,
    /// Test hook: the graphics device is destroyed in this frame.
    pub lose_device_at_frame: Option<u64>,
    /// Test hook: eframe's `logic` pass (outside the guarded UI pass) panics in this frame.
    pub panic_outside_at_frame: Option<u64>,
}

/// A panic caught in a frame: shown in the window until the user restarts.
struct Crash {
    report: String,
    /// The options before the frame that panicked.
    last_good: Options,
}

/// What a file dialog is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum DialogKind {
    OpenState,
    SaveState,
    ExportView,
    ExportWindow,
}

impl DialogKind {
    fn title(self) -> &'static str {
        match self {
            DialogKind::OpenState => "Open state",
            DialogKind::SaveState => "Save state as",
            DialogKind::ExportView => "Export view as PNG",
            DialogKind::ExportWindow => "Export window as PNG",
        }
    }

    fn extension(self) -> &'static str {
        match self {
            DialogKind::OpenState | DialogKind::SaveState => "json",
            DialogKind::ExportView | DialogKind::ExportWindow => "png",
        }
    }
}

/// A small file-name dialog (no native dialog dependency): a path, and for the
/// view export a size.
#[derive(Debug, Clone)]
struct FileDialog {
    kind: DialogKind,
    path: String,
    size: String,
    error: Option<String>,
}

/// A line in the menu bar: what just happened, or what went wrong.
#[derive(Debug, Clone)]
struct Status {
    text: String,
    is_error: bool,
}

/// The desktop app: the shared [`Mat4LabApp`] under a menu bar.
pub struct DesktopApp {
    inner: Mat4LabApp,
    settings: Settings,
    settings_path: Option<PathBuf>,
    /// The state file this session opened or saved ("Save state" writes there again).
    current_file: Option<PathBuf>,
    status: Option<Status>,
    dialog: Option<FileDialog>,
    view_size_px: [u32; 2],
    /// The offscreen device of "Export view as PNG", made on first use.
    headless: Option<Headless>,
    /// Window screenshots arrive here from egui's callback.
    screenshots: (
        mpsc::Sender<Arc<egui::ColorImage>>,
        mpsc::Receiver<Arc<egui::ColorImage>>,
    ),
    /// Where the next window screenshot goes.
    pending_window_png: Option<PathBuf>,
    frames: u64,
    quit_after_frames: Option<u64>,
    /// `--window-screenshot`: the file, while it is still to be taken.
    scripted_screenshot: Option<PathBuf>,
    /// A scripted window screenshot was asked for and has not arrived yet.
    scripted_waiting: bool,
    /// Whether the settings are written on exit (not for scripted screenshots).
    persist: bool,
    /// The text size before presentation mode, restored after it.
    text_scale_before: f64,
    failure: Arc<Mutex<Option<String>>>,
    quit_sent: bool,
    started: bool,
    crash: Option<Crash>,
    panic_at_frame: Option<u64>,
    lose_device_at_frame: Option<u64>,
    panic_outside_at_frame: Option<u64>,
    device_loss: DeviceLoss,
    args: Vec<String>,
}

impl DesktopApp {
    /// Wraps the shared app.
    pub fn new(mut inner: Mat4LabApp, config: ShellConfig) -> Self {
        if config.window_screenshot.is_some() {
            // A figure shows the angle as set, not a moment of the animation.
            inner.set_playing(false);
        }
        let status = (!config.notes.is_empty()).then(|| Status {
            text: config.notes.join("; "),
            is_error: false,
        });
        Self {
            inner,
            settings: config.settings,
            settings_path: config.settings_path,
            current_file: None,
            status,
            dialog: None,
            view_size_px: config.view_size_px,
            headless: None,
            screenshots: mpsc::channel(),
            pending_window_png: None,
            frames: 0,
            quit_after_frames: config.quit_after_frames,
            persist: config.window_screenshot.is_none(),
            text_scale_before: 1.0,
            scripted_screenshot: config.window_screenshot,
            scripted_waiting: false,
            failure: config.failure,
            quit_sent: false,
            started: false,
            crash: None,
            panic_at_frame: config.panic_at_frame,
            lose_device_at_frame: config.lose_device_at_frame,
            panic_outside_at_frame: config.panic_outside_at_frame,
            device_loss: DeviceLoss::default(),
            args: config.args,
        }
    }

    fn say(&mut self, text: impl Into<String>) {
        self.status = Some(Status {
            text: text.into(),
            is_error: false,
        });
    }

    fn complain(&mut self, text: impl Into<String>) {
        let text = text.into();
        log::warn!("{text}");
        self.status = Some(Status {
            text,
            is_error: true,
        });
    }

    /// Writes the settings with the current state as the last state; errors go to the status line.
    fn save_settings(&mut self) {
        self.settings.last_state = Some(self.inner.options().clone());
        let Some(path) = self.settings_path.clone() else {
            return;
        };
        if let Err(e) = self.settings.save(&path) {
            self.complain(format!("could not save the settings: {e:#}"));
        }
    }

    /// Writes the settings with `state` as the last state, if the settings persist
    /// and have a file; the fault paths below, which cannot use the status line.
    fn write_last_state(&mut self, state: Options) -> anyhow::Result<()> {
        self.settings.last_state = Some(state);
        match (&self.settings_path, self.persist) {
            (Some(path), true) => self.settings.save(path),
            _ => Ok(()),
        }
    }

    fn set_presentation(&mut self, ctx: &egui::Context, on: bool) {
        // The state's own text size, kept to go back to.
        let scale = if on {
            let now = self.inner.options().text_scale;
            // A state saved in presentation mode keeps its 2: go back to 1 then.
            if !mat4lab_core::approx::approx_eq(now, PRESENTATION_TEXT_SCALE, 1e-12) {
                self.text_scale_before = now;
            }
            PRESENTATION_TEXT_SCALE
        } else {
            self.text_scale_before
        };
        if let Err(e) = self.inner.set(&serde_json::json!({ "text_scale": scale })) {
            self.complain(e.to_string());
        }
        ctx.send_viewport_cmd(ViewportCommand::Fullscreen(on));
        self.settings.presentation = on;
    }

    fn open_dialog(&mut self, kind: DialogKind) {
        let remembered = match kind {
            DialogKind::OpenState | DialogKind::SaveState => self
                .current_file
                .clone()
                .or_else(|| self.settings.last_state_file.clone()),
            DialogKind::ExportView | DialogKind::ExportWindow => {
                self.settings.last_png_file.clone()
            }
        };
        let path = remembered.unwrap_or_else(|| {
            let dir = std::env::current_dir().unwrap_or_default();
            let name = match kind {
                DialogKind::OpenState | DialogKind::SaveState => "mat4lab-state.json",
                DialogKind::ExportView => "mat4lab-view.png",
                DialogKind::ExportWindow => "mat4lab-window.png",
            };
            dir.join(name)
        });
        self.dialog = Some(FileDialog {
            kind,
            path: path.display().to_string(),
            size: format!("{}x{}", self.view_size_px[0], self.view_size_px[1]),
            error: None,
        });
    }

    fn write_state(&mut self, path: &Path) -> Result<(), String> {
        crate::write_state(self.inner.options(), path).map_err(|e| format!("{e:#}"))?;
        self.current_file = Some(path.to_owned());
        self.settings.last_state_file = Some(path.to_owned());
        self.say(format!("Saved the state to {}", path.display()));
        self.save_settings();
        Ok(())
    }

    fn save_state(&mut self) {
        match self.current_file.clone() {
            Some(path) => {
                if let Err(e) = self.write_state(&path) {
                    self.complain(e);
                }
            }
            None => self.open_dialog(DialogKind::SaveState),
        }
    }

    fn open_state(&mut self, path: &Path) -> Result<(), String> {
        let options: Options = read_state(path)?;
        self.inner.replace_options(options);
        self.current_file = Some(path.to_owned());
        self.settings.last_state_file = Some(path.to_owned());
        self.say(format!("Opened {}", path.display()));
        self.save_settings();
        Ok(())
    }

    fn export_view(&mut self, path: &Path, size_px: [u32; 2]) -> Result<(), String> {
        if self.headless.is_none() {
            self.headless = Some(offscreen::headless_device().map_err(|e| format!("{e:#}"))?);
        }
        let Some(device) = self.headless.as_ref() else {
            return Err("no offscreen device".to_owned());
        };
        let image = offscreen::render(device, self.inner.options(), size_px)
            .map_err(|e| format!("{e:#}"))?;
        offscreen::save_png(&image, path).map_err(|e| format!("{e:#}"))?;
        self.view_size_px = size_px;
        self.settings.last_png_file = Some(path.to_owned());
        self.say(format!(
            "Exported the view ({}x{}) to {}",
            size_px[0],
            size_px[1],
            path.display()
        ));
        Ok(())
    }

    fn export_window(&mut self, ctx: &egui::Context, path: &Path) {
        self.pending_window_png = Some(path.to_owned());
        self.settings.last_png_file = Some(path.to_owned());
        let sender = self.screenshots.0.clone();
        let repaint = ctx.clone();
        ctx.request_screenshot(move |image| {
            // The receiver lives as long as the app; if it is gone, so is the window.
            sender.send(image).ok();
            repaint.request_repaint();
        });
    }

    fn receive_screenshots(&mut self, ctx: &egui::Context) {
        while let Ok(image) = self.screenshots.1.try_recv() {
            let Some(path) = self.pending_window_png.take() else {
                continue;
            };
            let [width, height] = image.size;
            let bytes: Vec<u8> = image
                .pixels
                .iter()
                .flat_map(|c| c.to_srgba_unmultiplied())
                .collect();
            let saved = u32::try_from(width)
                .ok()
                .zip(u32::try_from(height).ok())
                .and_then(|(w, h)| image::RgbaImage::from_raw(w, h, bytes))
                .ok_or_else(|| "the screenshot has an impossible size".to_owned())
                .and_then(|png| offscreen::save_png(&png, &path).map_err(|e| format!("{e:#}")));
            let scripted = std::mem::take(&mut self.scripted_waiting);
            match saved {
                Ok(()) if scripted => {
                    println!("wrote {} ({width}x{height})", path.display());
                    self.quit(ctx);
                }
                Ok(()) => self.say(format!(
                    "Exported the window ({width}x{height}) to {}",
                    path.display()
                )),
                Err(e) if scripted => self.fail(ctx, e),
                Err(e) => self.complain(e),
            }
        }
    }

    /// Ends a scripted run with an error (the exit status becomes non-zero).
    fn fail(&mut self, ctx: &egui::Context, why: String) {
        *self
            .failure
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner) = Some(why);
        self.quit(ctx);
    }

    /// `--window-screenshot`: once the layout has settled, asks for the
    /// screenshot; gives up if it never arrives.
    fn script_ui(&mut self, ctx: &egui::Context) {
        if self.frames == SETTLE_FRAMES
            && let Some(path) = self.scripted_screenshot.take()
        {
            self.export_window(ctx, &path);
            self.scripted_waiting = true;
        }
        if self.scripted_waiting && self.frames > SETTLE_FRAMES + SCREENSHOT_PATIENCE_FRAMES {
            self.scripted_waiting = false;
            self.fail(
                ctx,
                format!(
                    "the window screenshot did not arrive within {SCREENSHOT_PATIENCE_FRAMES} frames"
                ),
            );
        }
        if self.scripted_screenshot.is_some() || self.scripted_waiting {
            ctx.request_repaint();
        }
    }

    fn copy_matrix(&mut self, ctx: &egui::Context, format: ExportFormat) {
        let Some(m) = self.inner.options().result() else {
            self.complain("this lesson has no matrix to copy right now");
            return;
        };
        match export(&m, format) {
            Ok(text) => {
                ctx.copy_text(text);
                self.say(format!("Copied the matrix as {}", format.label()));
            }
            Err(e) => self.complain(format!("cannot copy the matrix: {e}")),
        }
    }

    fn quit(&mut self, ctx: &egui::Context) {
        ctx.send_viewport_cmd(ViewportCommand::Close);
        self.quit_sent = true;
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        let pressed = |s: &KeyboardShortcut| ctx.input_mut(|i| i.consume_shortcut(s));
        if pressed(&QUIT) {
            self.quit(ctx);
        }
        if pressed(&OPEN) {
            self.open_dialog(DialogKind::OpenState);
        }
        if pressed(&SAVE) {
            self.save_state();
        }
        if pressed(&PRESENT) {
            let on = !self.settings.presentation;
            self.set_presentation(ctx, on);
        }
        if pressed(&FULLSCREEN) {
            let on = !ctx.input(|i| i.viewport().fullscreen.unwrap_or(false));
            ctx.send_viewport_cmd(ViewportCommand::Fullscreen(on));
        }
    }

    /// The shared app's UI pass, with a panic caught: the frame's half-made
    /// changes are dropped and the last good state is kept for the restart.
    fn guarded_ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        let last_good = self.inner.options().clone();
        let panic_now = self.panic_at_frame == Some(self.frames);
        let inner = &mut self.inner;
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            if panic_now {
                panic!("a test panic, requested with {PANIC_AT_FRAME_VAR}");
            }
            eframe::App::ui(inner, ui, frame);
        }));
        if let Err(payload) = outcome {
            let report = crate::crash::report(payload.as_ref());
            log::error!("Mat4 Lab hit a bug: {report}");
            // If the process dies after this, the next start still has the state.
            if let Err(e) = self.write_last_state(last_good.clone()) {
                log::warn!("could not save the last state: {e:#}");
            }
            self.crash = Some(Crash { report, last_good });
            ui.ctx().request_repaint();
        }
    }

    /// The report of a caught panic, in place of the lesson, with a restart.
    fn crash_ui(&mut self, ui: &mut Ui) {
        let Some(crash) = &self.crash else {
            return;
        };
        let mut restart = false;
        let mut copy = false;
        egui::CentralPanel::default().show(ui, |ui| {
            ui.heading("Mat4 Lab hit a bug");
            ui.label(
                RichText::new(&crash.report)
                    .monospace()
                    .color(ui.visuals().error_fg_color),
            );
            ui.add_space(8.0);
            ui.label(format!(
                "Nothing you entered is lost: the state before the bug (lesson {}) is kept. \
                 Restart to go on from it. The report is also on the console (stderr); \
                 please send it with the state file (File > Save state as…).",
                crash.last_good.lesson.id()
            ));
            ui.horizontal(|ui| {
                restart = ui.button("Restart with my last state").clicked();
                copy = ui.button("Copy report").clicked();
            });
        });
        if copy {
            ui.ctx().copy_text(crash.report.clone());
        }
        if restart && let Some(crash) = self.crash.take() {
            self.inner.restart(crash.last_good);
            self.say("Restarted after a bug; your state was kept");
        }
    }

    /// Registers the device-lost callback once, runs the device-loss test hook,
    /// and restarts the process (with the state) once the device is lost.
    fn watch_device(&mut self, frame: &eframe::Frame) {
        let Some(render_state) = frame.wgpu_render_state() else {
            return;
        };
        if self.frames == 0 {
            self.device_loss.watch(&render_state.device);
            let loss = self.device_loss.clone();
            render_state
                .device
                .on_uncaptured_error(std::sync::Arc::new(move |error| {
                    if loss.lost().is_some() {
                        // Work sent to a lost device fails; the restart follows.
                        log::debug!("after the device loss: {error}");
                    } else {
                        log::error!("graphics error: {error}");
                    }
                }));
        }
        if self.lose_device_at_frame == Some(self.frames) {
            log::warn!("destroying the graphics device ({LOSE_DEVICE_AT_FRAME_VAR})");
            render_state.device.destroy();
            // The callback runs when wgpu next looks at the device.
            render_state.device.poll(eframe::wgpu::PollType::Poll).ok();
        }
        if let Some(why) = self.device_loss.lost() {
            self.restart_after_device_loss(&why);
        }
    }

    /// Writes the state and re-executes the program with `--state` on it: a new
    /// window on a new device, showing the same matrix. Returns only if that
    /// fails (the reason is then reported and the run ends with an error).
    fn restart_after_device_loss(&mut self, why: &str) {
        let state = self.inner.options().clone();
        if let Err(e) = self.write_last_state(state.clone()) {
            log::warn!("could not save the last state: {e:#}");
        }
        let file = crate::crash::restart_state_path();
        let outcome = serde_json::to_string_pretty(&state.to_json())
            .map_err(|e| e.to_string())
            .and_then(|text| std::fs::write(&file, text).map_err(|e| e.to_string()))
            .and_then(|()| {
                let restarts = std::env::var(RESTARTED_VAR)
                    .ok()
                    .and_then(|v| v.parse::<u32>().ok())
                    .unwrap_or(0);
                if restarts >= 3 {
                    return Err(format!(
                        "the graphics device was lost {} times in a row; giving up",
                        restarts + 1
                    ));
                }
                eprintln!(
                    "mat4lab-desktop: the graphics device was lost ({why}); \
                     restarting with the state kept ({})",
                    file.display()
                );
                let exe = std::env::current_exe().map_err(|e| e.to_string())?;
                let mut command = std::process::Command::new(exe);
                command
                    .args(crate::crash::restart_args(&self.args, &file))
                    .env(RESTARTED_VAR, (restarts + 1).to_string())
                    .env_remove(LOSE_DEVICE_AT_FRAME_VAR)
                    .env_remove(PANIC_AT_FRAME_VAR)
                    .env_remove(PANIC_OUTSIDE_AT_FRAME_VAR);
                exec(command)
            });
        if let Err(e) = outcome {
            let why = format!("the graphics device was lost ({why}) and the restart failed: {e}");
            eprintln!("mat4lab-desktop: {why}");
            *self
                .failure
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner) = Some(why);
            std::process::exit(1);
        }
    }

    fn menu_ui(&mut self, ui: &mut Ui) {
        let ctx = ui.ctx().clone();
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui
                    .add(egui::Button::new("Open state…").shortcut_text(ctx.format_shortcut(&OPEN)))
                    .clicked()
                {
                    self.open_dialog(DialogKind::OpenState);
                }
                if ui
                    .add(egui::Button::new("Save state").shortcut_text(ctx.format_shortcut(&SAVE)))
                    .clicked()
                {
                    self.save_state();
                }
                if ui.button("Save state as…").clicked() {
                    self.open_dialog(DialogKind::SaveState);
                }
                ui.separator();
                if ui
                    .button("Export view as PNG…")
                    .on_hover_text("The 3D view alone, rendered offscreen at the default camera, like --screenshot")
                    .clicked()
                {
                    self.open_dialog(DialogKind::ExportView);
                }
                if ui
                    .button("Export window as PNG…")
                    .on_hover_text("Everything in the window, as it is on screen")
                    .clicked()
                {
                    self.open_dialog(DialogKind::ExportWindow);
                }
                ui.separator();
                if ui
                    .add(egui::Button::new("Quit").shortcut_text(ctx.format_shortcut(&QUIT)))
                    .clicked()
                {
                    self.quit(&ctx);
                }
            });
            ui.menu_button("Copy matrix", |ui| {
                ui.label(RichText::new("The lesson's result, every digit").weak());
                for format in ExportFormat::ALL {
                    if ui.button(format.label()).clicked() {
                        self.copy_matrix(&ctx, format);
                    }
                }
            });
            ui.menu_button("View", |ui| {
                let mut presentation = self.settings.presentation;
                if ui
                    .add(
                        egui::Checkbox::new(&mut presentation, "Presentation mode"),
                    )
                    .on_hover_text(format!(
                        "Large fonts and full screen ({})",
                        ctx.format_shortcut(&PRESENT)
                    ))
                    .changed()
                {
                    self.set_presentation(&ctx, presentation);
                }
                let mut fullscreen = ctx.input(|i| i.viewport().fullscreen.unwrap_or(false));
                if ui
                    .checkbox(&mut fullscreen, "Full screen")
                    .on_hover_text(ctx.format_shortcut(&FULLSCREEN))
                    .changed()
                {
                    ctx.send_viewport_cmd(ViewportCommand::Fullscreen(fullscreen));
                }
            });
            if let Some(status) = &self.status {
                ui.separator();
                let text = RichText::new(&status.text);
                let text = if status.is_error {
                    text.color(ui.visuals().error_fg_color)
                } else {
                    text.weak()
                };
                ui.label(text);
                let dismiss = ui.small_button("✕").on_hover_text("Dismiss");
                ui.ctx()
                    .accesskit_node_builder(dismiss.id, |node| node.set_label("Dismiss"));
                if dismiss.clicked() {
                    self.status = None;
                }
            }
        });
    }

    fn dialog_ui(&mut self, ctx: &egui::Context) {
        let Some(mut dialog) = self.dialog.take() else {
            return;
        };
        let mut open = true;
        let mut submit = false;
        egui::Window::new(dialog.kind.title())
            .collapsible(false)
            .resizable(false)
            .open(&mut open)
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    let label = ui.label("File name");
                    let edit = ui
                        .add(egui::TextEdit::singleline(&mut dialog.path).desired_width(420.0))
                        .labelled_by(label.id);
                    if edit.lost_focus() && ui.input(|i| i.key_pressed(Key::Enter)) {
                        submit = true;
                    }
                });
                if dialog.kind == DialogKind::ExportView {
                    ui.horizontal(|ui| {
                        let label = ui.label("Size");
                        ui.add(egui::TextEdit::singleline(&mut dialog.size).desired_width(120.0))
                            .labelled_by(label.id);
                        ui.label(RichText::new("WIDTHxHEIGHT, default camera").weak());
                    });
                }
                if dialog.kind == DialogKind::OpenState {
                    nearby_files_ui(ui, &mut dialog.path, dialog.kind.extension());
                }
                if let Some(e) = &dialog.error {
                    ui.label(RichText::new(e).color(ui.visuals().error_fg_color));
                }
                ui.horizontal(|ui| {
                    let verb = match dialog.kind {
                        DialogKind::OpenState => "Open",
                        DialogKind::SaveState => "Save",
                        DialogKind::ExportView | DialogKind::ExportWindow => "Export",
                    };
                    if ui.button(verb).clicked() {
                        submit = true;
                    }
                });
            });
        if !open {
            return;
        }
        if !submit {
            self.dialog = Some(dialog);
            return;
        }
        let path = PathBuf::from(dialog.path.trim());
        let result = if dialog.path.trim().is_empty() {
            Err("type a file name".to_owned())
        } else {
            match dialog.kind {
                DialogKind::OpenState => self.open_state(&path),
                DialogKind::SaveState => self.write_state(&path),
                DialogKind::ExportView => {
                    parse_size(&dialog.size).and_then(|size_px| self.export_view(&path, size_px))
                }
                DialogKind::ExportWindow => {
                    self.export_window(ctx, &path);
                    Ok(())
                }
            }
        };
        if let Err(e) = result {
            dialog.error = Some(printable(&e));
            self.dialog = Some(dialog);
        }
    }
}

/// Lists up to 12 files with `extension` beside the typed path; a click picks one.
fn nearby_files_ui(ui: &mut Ui, path: &mut String, extension: &str) {
    let typed = PathBuf::from(path.trim());
    let dir = if typed.is_dir() {
        typed
    } else {
        typed
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
    };
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return;
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == extension))
        .collect();
    files.sort();
    if files.is_empty() {
        return;
    }
    ui.label(RichText::new(format!("In {}:", dir.display())).weak());
    for file in files.iter().take(12) {
        let name = file
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        if ui.selectable_label(false, name).clicked() {
            *path = file.display().to_string();
        }
    }
}

/// Replaces this process with `command` (returns only on failure).
#[cfg(unix)]
fn exec(mut command: std::process::Command) -> Result<(), String> {
    use std::os::unix::process::CommandExt as _;
    Err(command.exec().to_string())
}

/// Starts `command` and ends this process.
#[cfg(not(unix))]
fn exec(mut command: std::process::Command) -> Result<(), String> {
    command.spawn().map_err(|e| e.to_string())?;
    std::process::exit(0);
}

impl eframe::App for DesktopApp {
    fn raw_input_hook(&mut self, ctx: &egui::Context, raw_input: &mut egui::RawInput) {
        eframe::App::raw_input_hook(&mut self.inner, ctx, raw_input);
    }

    fn logic(&mut self, ctx: &egui::Context, frame: &mut eframe::Frame) {
        if self.panic_outside_at_frame == Some(self.frames) {
            panic!("a test panic outside the UI pass, requested with {PANIC_OUTSIDE_AT_FRAME_VAR}");
        }
        eframe::App::logic(&mut self.inner, ctx, frame);
    }

    fn ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if !self.started {
            self.started = true;
            if self.settings.presentation {
                self.set_presentation(&ctx, true);
            }
        }
        self.watch_device(frame);
        self.receive_screenshots(&ctx);
        self.shortcuts(&ctx);
        egui::Panel::top("mat4lab_desktop_menu").show(ui, |ui| self.menu_ui(ui));
        self.dialog_ui(&ctx);
        if self.crash.is_some() {
            self.crash_ui(ui);
        } else {
            self.guarded_ui(ui, frame);
        }

        self.frames += 1;
        self.script_ui(&ctx);
        if let Some(n) = self.quit_after_frames
            && !self.quit_sent
        {
            if self.frames >= n {
                println!("rendered {} frames", self.frames);
                self.quit(&ctx);
            } else {
                // Scripted runs keep frames coming without input.
                ctx.request_repaint();
            }
        }
    }

    fn on_exit(&mut self) {
        if self.persist {
            self.save_settings();
        }
    }
}

impl Drop for DesktopApp {
    /// A panic outside the UI pass (a paint callback, the event loop) unwinds out
    /// of `run_native` and drops the app: the last state is written to the
    /// settings first, so the next start restores it.
    fn drop(&mut self) {
        if std::thread::panicking() && self.persist {
            let last = match &self.crash {
                Some(crash) => crash.last_good.clone(),
                None => self.inner.options().clone(),
            };
            // The next start says what happened (a window that vanished explains nothing).
            self.settings.last_crash = Some(crate::crash::peek_report());
            if let Err(e) = self.write_last_state(last) {
                eprintln!("mat4lab-desktop: could not save the last state: {e:#}");
            }
        }
    }
}

#[cfg(test)]
mod tests;
