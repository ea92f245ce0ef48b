//! The menu, driven through the accessibility tree with egui_kittest on lavapipe.

use std::path::PathBuf;
use std::sync::Arc;

use egui::ViewportCommand;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use mat4lab_core::export::{ExportFormat, export};
use mat4lab_core::options::{Lesson, Options};
use mat4lab_render::Headless;
use mat4lab_test_support::{copied_texts, lavapipe_setup};
use mat4lab_ui::Mat4LabApp;
use serde_json::json;

use super::{DesktopApp, PRESENTATION_TEXT_SCALE, ShellConfig};
use crate::settings::Settings;

fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "mat4lab-desktop-shell-{name}-{}",
        std::process::id()
    ));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).expect("create the scratch directory");
    dir
}

fn options(pairs: serde_json::Value) -> Options {
    let mut o = Options::default();
    let serde_json::Value::Object(map) = pairs else {
        panic!("an object");
    };
    o.set_all(map.iter().map(|(k, v)| (k.as_str(), v)))
        .expect("valid test options");
    o
}

/// The desktop app in a harness, its settings in `dir`.
fn harness(options: Options, dir: &std::path::Path) -> Harness<'static, DesktopApp> {
    let config = ShellConfig {
        settings_path: Some(dir.join("mat4lab").join("desktop.json")),
        settings: Settings::default(),
        notes: Vec::new(),
        view_size_px: [64, 48],
        quit_after_frames: None,
        window_screenshot: None,
        failure: Arc::default(),
        ..ShellConfig::default()
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(1100.0, 700.0))
        .wgpu_setup(lavapipe_setup())
        .build_eframe(move |cc| DesktopApp::new(Mat4LabApp::new(cc, options, Vec::new()), config));
    h.run_ok();
    h
}

fn click_menu(h: &mut Harness<'_, DesktopApp>, menu: &str, item: &str) {
    h.get_by_label(menu).click();
    h.run_ok();
    h.get_by_label_contains(item).click();
    h.step();
}

fn root_commands(h: &Harness<'_, DesktopApp>) -> Vec<ViewportCommand> {
    h.output()
        .viewport_output
        .get(&egui::ViewportId::ROOT)
        .map(|v| v.commands.clone())
        .unwrap_or_default()
}

fn still() -> Options {
    options(json!({"axis": "0 1 0", "angle": "40deg", "animate": false}))
}

#[test]
fn save_state_as_then_open_restores_the_options() {
    let dir = scratch_dir("state");
    let file = dir.join("lesson.json");
    let mut h = harness(still(), &dir);
    click_menu(&mut h, "File", "Save state as…");
    h.run_ok();
    h.state_mut()
        .dialog
        .as_mut()
        .expect("the dialog is open")
        .path = file.display().to_string();
    // One frame for the dialog to lay out the new text before clicking.
    h.run_ok();
    h.get_by_label("Save").click();
    h.run_ok();
    assert!(h.state().dialog.is_none(), "the dialog closed");
    let saved = std::fs::read_to_string(&file).expect("the state file");
    assert_eq!(Options::from_json(&saved), Ok(still()));
    // Saving also wrote the settings, with this state as the last one.
    let (settings, problem) = Settings::load(&dir.join("mat4lab").join("desktop.json"));
    assert_eq!(problem, None);
    assert_eq!(settings.last_state, Some(still()));
    assert_eq!(settings.last_state_file, Some(file.clone()));

    h.state_mut()
        .inner
        .set(&json!({"lesson": "basis"}))
        .expect("a valid change");
    assert_eq!(h.state().inner.options().lesson, Lesson::Basis);
    click_menu(&mut h, "File", "Open state…");
    h.run_ok();
    // The dialog offers the file saved this session.
    assert_eq!(
        h.state().dialog.as_ref().map(|d| d.path.clone()),
        Some(file.display().to_string())
    );
    h.run_ok();
    h.get_by_label("Open").click();
    h.run_ok();
    assert_eq!(h.state().inner.options(), &still());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_bad_state_file_is_reported_in_the_dialog() {
    let dir = scratch_dir("bad-state");
    let file = dir.join("bad.json");
    std::fs::write(&file, r#"{"lesson": "trig"}"#).expect("write");
    let mut h = harness(still(), &dir);
    click_menu(&mut h, "File", "Open state…");
    h.run_ok();
    h.state_mut().dialog.as_mut().expect("open").path = file.display().to_string();
    h.run_ok();
    h.get_by_label("Open").click();
    h.run_ok();
    let error = h
        .state()
        .dialog
        .as_ref()
        .and_then(|d| d.error.clone())
        .expect("an error in the dialog");
    assert!(error.contains("unknown lesson \"trig\""), "{error}");
    assert_eq!(h.state().inner.options(), &still());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn copy_matrix_puts_every_export_format_on_the_clipboard() {
    let dir = scratch_dir("copy");
    let mut h = harness(still(), &dir);
    let m = still().result().expect("a result");
    for format in ExportFormat::ALL {
        click_menu(&mut h, "Copy matrix", format.label());
        let copied = copied_texts(h.output());
        assert_eq!(
            copied,
            vec![export(&m, format).expect("finite")],
            "{format:?}"
        );
        h.run_ok();
    }
}

#[test]
fn presentation_mode_doubles_the_text_and_goes_full_screen() {
    let dir = scratch_dir("present");
    let mut h = harness(still(), &dir);
    click_menu(&mut h, "View", "Presentation mode");
    assert!(
        root_commands(&h).contains(&ViewportCommand::Fullscreen(true)),
        "{:?}",
        root_commands(&h)
    );
    h.run_ok();
    mat4lab_core::assert_approx_eq!(
        h.state().inner.options().text_scale,
        PRESENTATION_TEXT_SCALE
    );
    let body = h
        .ctx
        .global_style()
        .text_styles
        .get(&egui::TextStyle::Body)
        .map_or(0.0, |f| f.size);
    assert!(body >= 2.0 * 12.0, "the body text is {body} points");
    assert!(h.state().settings.presentation);
    click_menu(&mut h, "View", "Presentation mode");
    assert!(root_commands(&h).contains(&ViewportCommand::Fullscreen(false)));
    h.run_ok();
    mat4lab_core::assert_approx_eq!(h.state().inner.options().text_scale, 1.0);
}

#[test]
fn quit_closes_the_window() {
    let dir = scratch_dir("quit");
    let mut h = harness(still(), &dir);
    click_menu(&mut h, "File", "Quit");
    assert!(root_commands(&h).contains(&ViewportCommand::Close));
}

#[test]
fn export_view_and_window_write_pngs() {
    let dir = scratch_dir("export");
    let mut h = harness(still(), &dir);
    h.state_mut().headless = Some(Headless::lavapipe().unwrap_or_else(|e| panic!("{e}")));

    let view = dir.join("view.png");
    click_menu(&mut h, "File", "Export view as PNG…");
    h.run_ok();
    let dialog = h.state_mut().dialog.as_mut().expect("open");
    dialog.path = view.display().to_string();
    dialog.size = "96x64".to_owned();
    h.run_ok();
    h.get_by_label("Export").click();
    h.run_ok();
    let image = image::open(&view).expect("the view PNG").to_rgba8();
    assert_eq!(image.dimensions(), (96, 64));
    // The same pixels as --screenshot of these options.
    let direct = crate::offscreen::render(
        h.state().headless.as_ref().expect("the device"),
        &still(),
        [96, 64],
    )
    .expect("render");
    assert!(image == direct);

    let window = dir.join("window.png");
    click_menu(&mut h, "File", "Export window as PNG…");
    h.run_ok();
    h.state_mut().dialog.as_mut().expect("open").path = window.display().to_string();
    h.run_ok();
    h.get_by_label("Export").click();
    h.run_ok();
    let image = image::open(&window).expect("the window PNG").to_rgba8();
    assert_eq!(image.dimensions(), (1100, 700));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_panic_in_a_frame_is_shown_and_the_restart_keeps_the_last_state() {
    let dir = scratch_dir("panic");
    let mut h = harness(still(), &dir);
    h.state_mut()
        .inner
        .set(&json!({"lesson": "inverse", "angle": "25deg"}))
        .expect("a valid change");
    h.run_ok();
    let before = h.state().inner.options().clone();
    let frame = h.state().frames;
    h.state_mut().panic_at_frame = Some(frame);
    h.run_ok();

    // The report replaces the lesson, with the test panic's message in it.
    h.get_by_label("Mat4 Lab hit a bug");
    // (get_by_* fail the test when the text is not on screen.)
    h.get_by_label_contains("a test panic, requested with MAT4LAB_TEST_PANIC_AT_FRAME");
    assert!(h.state().crash.is_some());
    // The last good state went to the settings at once (the process may die next).
    let (settings, problem) = Settings::load(&dir.join("mat4lab").join("desktop.json"));
    assert_eq!(problem, None);
    assert_eq!(settings.last_state.as_ref(), Some(&before));

    h.get_by_label("Copy report").click();
    h.step();
    let copied = h
        .output()
        .platform_output
        .commands
        .iter()
        .any(|c| matches!(c, egui::OutputCommand::CopyText(t) if t.contains("a test panic")));
    assert!(copied, "Copy report puts the report on the clipboard");

    h.get_by_label("Restart with my last state").click();
    h.run_ok();
    assert!(h.state().crash.is_none(), "the report is gone");
    assert_eq!(
        h.state().inner.options(),
        &before,
        "the state is the last good one"
    );
    assert!(
        h.query_by_label("Mat4 Lab hit a bug").is_none(),
        "the lesson is back"
    );
    // And the app works again: an edit through the API changes the matrix.
    h.state_mut()
        .inner
        .set(&json!({"angle": "50deg"}))
        .expect("a valid change");
    h.run_ok();
    assert_ne!(h.state().inner.options(), &before);
    std::fs::remove_dir_all(&dir).ok();
}
