//! The window under Xvfb on lavapipe: it starts, renders frames, quits cleanly
//! from a scripted quit, and keeps its settings and last state between runs.
//!
//! Each test starts its own Xvfb on a free display (Xvfb picks it and reports it
//! through `-displayfd`), and stops it when done. A test that cannot start Xvfb
//! fails with the command that installs it; it never skips.

#![allow(
    clippy::expect_used,
    clippy::unwrap_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

mod common;

use std::io::{BufRead as _, BufReader};
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{assert_failed_saying, scratch_dir, text};
use mat4lab_core::options::Lesson;

/// A running Xvfb, stopped (by its own process id) when dropped.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Self {
        const INSTALL: &str = "install it with `apt-get install xvfb`";
        let mut child = Command::new("Xvfb")
            // Xvfb picks a free display number itself and writes it to fd 1.
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                "1280x1024x24",
                "-nolisten",
                "tcp",
                // A desktop session's X server does not reset when one client leaves;
                // Xvfb does by default, which refuses the window that a device-loss
                // restart re-opens while the old one's connection closes.
                "-noreset",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start Xvfb ({e}); {INSTALL}"));
        let stdout = child.stdout.take().expect("Xvfb's stdout");
        let (sender, receiver) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut line = String::new();
            let read = BufReader::new(stdout).read_line(&mut line);
            sender.send(read.map(|_| line)).ok();
        });
        let line = match receiver.recv_timeout(Duration::from_secs(20)) {
            Ok(Ok(line)) if !line.trim().is_empty() => line,
            other => {
                child.kill().ok();
                child.wait().ok();
                panic!("Xvfb did not report a display ({other:?}); {INSTALL}");
            }
        };
        let number: u32 = line
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("Xvfb reported {line:?} as its display"));
        Self {
            child,
            display: format!(":{number}"),
        }
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        self.child.kill().ok();
        self.child.wait().ok();
    }
}

/// The longest a window run may take before the test kills it and fails.
const TIMEOUT: Duration = Duration::from_secs(60);

/// Runs the windowed app on `xvfb` with settings in `config` and waits for it.
fn run_window(xvfb: &Xvfb, config: &Path, args: &[&str]) -> Output {
    run_window_with(xvfb, config, args, &[])
}

/// [`run_window`] with extra environment variables (the fault hooks).
fn run_window_with(xvfb: &Xvfb, config: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut child = common::command(config)
        .envs(env.iter().copied())
        .env("DISPLAY", &xvfb.display)
        .env("WGPU_BACKEND", "vulkan")
        .env_remove("WAYLAND_DISPLAY")
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start mat4lab-desktop");
    let start = Instant::now();
    loop {
        if child
            .try_wait()
            .expect("wait for mat4lab-desktop")
            .is_some()
        {
            return child.wait_with_output().expect("collect the output");
        }
        if start.elapsed() > TIMEOUT {
            child.kill().ok();
            let output = child.wait_with_output().expect("collect the output");
            panic!(
                "mat4lab-desktop {args:?} did not quit within {TIMEOUT:?}\nstdout: {}\nstderr: {}",
                text(&output.stdout),
                text(&output.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn assert_quit_cleanly(output: &Output, frames: u64) {
    assert_eq!(
        output.status.code(),
        Some(0),
        "stdout: {}\nstderr: {}",
        text(&output.stdout),
        text(&output.stderr)
    );
    let stdout = text(&output.stdout);
    assert!(
        stdout.contains(&format!("rendered {frames} frames")),
        "{stdout}"
    );
}

/// The settings file the app wrote under `config`, as JSON.
fn saved_settings(config: &Path) -> serde_json::Value {
    let path = config.join("mat4lab").join("desktop.json");
    serde_json::from_str(&std::fs::read_to_string(&path).expect("the settings file"))
        .expect("valid JSON")
}

/// The lesson of the last state in the settings file.
fn saved_lesson(config: &Path) -> Lesson {
    let id = saved_settings(config)["last_state"]["lesson"]
        .as_str()
        .map(str::to_owned)
        .expect("a last state with a lesson");
    Lesson::from_id(&id).expect("a known lesson")
}

#[test]
fn window_renders_frames_and_quits_cleanly() {
    let xvfb = Xvfb::start();
    let config = scratch_dir("window");
    let output = run_window(
        &xvfb,
        &config,
        &[
            "--lesson",
            "axis-angle",
            "--axis",
            "0,0,1",
            "--angle",
            "30deg",
            "--quit-after-frames",
            "5",
        ],
    );
    assert_quit_cleanly(&output, 5);
}

#[test]
fn settings_and_the_last_state_persist_and_a_corrupt_file_is_ignored() {
    let xvfb = Xvfb::start();
    let config = scratch_dir("persist");
    let settings = config.join("mat4lab").join("desktop.json");

    // 1. The state on exit is written.
    let output = run_window(
        &xvfb,
        &config,
        &["--lesson", "basis", "--quit-after-frames", "2"],
    );
    assert_quit_cleanly(&output, 2);
    assert_eq!(saved_lesson(&config), Lesson::Basis);

    // 2. With no options, the last state comes back.
    let output = run_window(&xvfb, &config, &["--quit-after-frames", "2"]);
    assert_quit_cleanly(&output, 2);
    let stderr = text(&output.stderr);
    assert!(
        stderr.contains("restored the last state (lesson basis)"),
        "{stderr}"
    );

    // 3. --no-restore starts fresh (the default lesson), and that is saved on exit.
    let output = run_window(
        &xvfb,
        &config,
        &["--no-restore", "--quit-after-frames", "2"],
    );
    assert_quit_cleanly(&output, 2);
    assert!(!text(&output.stderr).contains("restored"));
    assert_eq!(saved_lesson(&config), Lesson::AxisAngle);

    // 4. A corrupt file is reported, ignored, and rewritten whole.
    std::fs::write(&settings, "{\"version\": 1, \"last_state\": {\"lesson\": ").expect("write");
    let output = run_window(
        &xvfb,
        &config,
        &["--lesson", "inverse", "--quit-after-frames", "2"],
    );
    assert_quit_cleanly(&output, 2);
    let stderr = text(&output.stderr);
    assert!(
        stderr.contains("ignoring the settings file") && stderr.contains("not valid JSON"),
        "{stderr}"
    );
    assert_eq!(saved_lesson(&config), Lesson::Inverse);

    // 5. --state opens a saved state (and that is what is saved on exit).
    let state = config.join("multiply.json");
    std::fs::write(
        &state,
        r#"{"lesson": "multiply", "m": "2 0 0 0; 0 1 0 0; 0 0 1 0; 0 0 0 1"}"#,
    )
    .expect("write");
    let output = run_window(
        &xvfb,
        &config,
        &[
            "--state",
            state.to_str().expect("UTF-8"),
            "--quit-after-frames",
            "2",
        ],
    );
    assert_quit_cleanly(&output, 2);
    assert!(!text(&output.stderr).contains("restored"));
    assert_eq!(saved_lesson(&config), Lesson::Multiply);
}

#[test]
fn window_screenshot_saves_the_whole_window_and_exits() {
    let xvfb = Xvfb::start();
    let config = scratch_dir("window-shot");
    let out = config.join("window.png");
    let output = run_window(
        &xvfb,
        &config,
        &[
            "--lesson",
            "axis-angle",
            "--angle",
            "60deg",
            "--size",
            "900x600",
            "--window-screenshot",
            out.to_str().expect("UTF-8"),
        ],
    );
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    assert!(
        text(&output.stdout).contains("(900x600)"),
        "{}",
        text(&output.stdout)
    );
    // Xvfb has 1 pixel per point, so the PNG is the window's size.
    let image = image::open(&out).expect("the PNG").to_rgba8();
    assert_eq!(image.dimensions(), (900, 600));
    // Both the panels (gray text on dark) and the 3D view (a red marker) show.
    let reds = image
        .pixels()
        .filter(|p| mat4lab_test_support::hue(p) == mat4lab_test_support::Hue::Red)
        .count();
    assert!(reds > 100, "{reds} red pixels");
    // A scripted figure does not touch the user's settings.
    assert!(!config.join("mat4lab").exists());

    // An unwritable file fails the run.
    let bad = config.join("no-such-dir").join("x.png");
    let output = run_window(
        &xvfb,
        &config,
        &["--window-screenshot", bad.to_str().expect("UTF-8")],
    );
    assert_failed_saying(&output, "writing the PNG");
}

#[test]
fn a_lost_graphics_device_restarts_the_window_with_the_state_kept() {
    let xvfb = Xvfb::start();
    let config = scratch_dir("device-loss");
    let output = run_window_with(
        &xvfb,
        &config,
        &[
            "--lesson",
            "inverse",
            "--angle",
            "25deg",
            "--quit-after-frames",
            "6",
        ],
        &[("MAT4LAB_TEST_LOSE_DEVICE_AT_FRAME", "3")],
    );
    let stderr = text(&output.stderr);
    assert!(
        stderr.contains("the graphics device was lost")
            && stderr.contains("restarting with the state kept"),
        "{stderr}"
    );
    // The first process was replaced at frame 3; the restarted one ran its 6 frames.
    assert_quit_cleanly(&output, 6);
    assert_eq!(
        text(&output.stdout).matches("rendered").count(),
        1,
        "only the restarted process reached its frame count"
    );
    // The restarted window had the state: its last state on exit is the lesson and angle.
    assert_eq!(saved_lesson(&config), Lesson::Inverse);
    let angle = saved_settings(&config)["last_state"]["angle"]
        .as_f64()
        .expect("an angle in radians");
    assert!(
        mat4lab_core::approx::approx_eq(
            angle,
            25f64.to_radians(),
            mat4lab_core::approx::DEFAULT_TOL
        ),
        "the angle survived the restart: {angle} rad"
    );
}

#[test]
fn a_panic_outside_the_ui_pass_keeps_the_state_and_is_reported_on_the_next_start() {
    let xvfb = Xvfb::start();
    let config = scratch_dir("panic-outside");
    let output = run_window_with(
        &xvfb,
        &config,
        &["--lesson", "basis", "--quit-after-frames", "20"],
        &[("MAT4LAB_TEST_PANIC_OUTSIDE_AT_FRAME", "3")],
    );
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("Mat4 Lab hit a bug and closed")
            && stderr.contains("a test panic outside the UI pass"),
        "{stderr}"
    );
    assert_eq!(
        saved_lesson(&config),
        Lesson::Basis,
        "the state was written"
    );

    // The next start restores it and says what happened, once.
    let output = run_window(&xvfb, &config, &["--quit-after-frames", "2"]);
    assert_quit_cleanly(&output, 2);
    let stderr = text(&output.stderr);
    assert!(
        stderr.contains("closed after a bug last time (a test panic outside the UI pass")
            && stderr.contains("restored the last state (lesson basis)"),
        "{stderr}"
    );
    let output = run_window(&xvfb, &config, &["--quit-after-frames", "2"]);
    assert_quit_cleanly(&output, 2);
    assert!(!text(&output.stderr).contains("closed after a bug"));
}
