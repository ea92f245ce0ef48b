//! # mat4lab-desktop
//!
//! The native Mat4 Lab: the same [`mat4lab_ui::Mat4LabApp`] as the web, in a window
//! through eframe and wgpu, under a menu bar (open and save state files, export
//! PNGs, copy the matrix in every export format, presentation mode, quit).
//!
//! A thin shell: [`cli`] parses the command line into
//! [`mat4lab_core::options::Options`] (the same keys and parser as the web),
//! [`offscreen`] renders `--screenshot` without a window, [`settings`] keeps
//! settings and the last state between runs, and [`shell`] is the window.
//! Depends on ui (everything on screen), render (the offscreen view), core
//! (options, export), eframe (window), image (PNG), anyhow (errors).

mod cli;
mod crash;
mod offscreen;
mod settings;
mod shell;

use std::path::Path;
use std::process::ExitCode;
use std::sync::{Arc, Mutex};

use anyhow::Context as _;
use mat4lab_core::options::Options;

use crate::cli::{Command, DEFAULT_SIZE_PX, RunArgs};
use crate::settings::{Settings, settings_path};
use crate::shell::{DesktopApp, ShellConfig};

/// Exit status for a bad command line (as `--help` says).
const EXIT_USAGE: u8 = 2;

fn main() -> ExitCode {
    env_logger::init();
    crash::install_hook();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let run_args = match cli::parse_args(&args) {
        Ok(Command::Help) => {
            print!("{}", cli::help());
            return ExitCode::SUCCESS;
        }
        Ok(Command::Run(run_args)) => run_args,
        Err(e) => {
            eprintln!("mat4lab-desktop: {e}");
            return ExitCode::from(EXIT_USAGE);
        }
    };
    match run(*run_args, &args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mat4lab-desktop: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: RunArgs, command_line: &[String]) -> anyhow::Result<()> {
    if let Some(path) = &args.save_state {
        write_state(&args.options, path)?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &args.screenshot {
        let size_px = args.size_px.unwrap_or(DEFAULT_SIZE_PX);
        let device = offscreen::headless_device()?;
        let image = offscreen::render(&device, &args.options, size_px)?;
        offscreen::save_png(&image, path)?;
        println!(
            "wrote {} ({}x{}, rendered on {} ({:?}))",
            path.display(),
            size_px[0],
            size_px[1],
            device.adapter_info.name,
            device.adapter_info.backend
        );
        return Ok(());
    }
    if args.save_state.is_some() && args.window_screenshot.is_none() {
        return Ok(());
    }
    run_window(args, command_line)
}

/// Writes the options as a state file (the JSON of the web's `state()`).
fn write_state(options: &Options, path: &Path) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(&options.to_json())?;
    std::fs::write(path, text + "\n")
        .with_context(|| format!("writing the state file {}", path.display()))
}

fn run_window(args: RunArgs, command_line: &[String]) -> anyhow::Result<()> {
    let settings_path = settings_path();
    let mut notes = Vec::new();
    if std::env::var_os(crash::RESTARTED_VAR).is_some() {
        notes.push(
            "The graphics device was lost and the window restarted; your state was kept".to_owned(),
        );
    }
    let mut settings = match (&settings_path, args.no_restore) {
        (Some(path), false) => {
            let (settings, problem) = Settings::load(path);
            if let Some(problem) = problem {
                eprintln!("mat4lab-desktop: {problem}");
                notes.push(problem);
            }
            settings
        }
        _ => Settings::default(),
    };
    // Said once: the settings written on exit no longer carry it.
    if let Some(report) = settings.last_crash.take() {
        let note =
            format!("Mat4 Lab closed after a bug last time ({report}); your last state was kept");
        eprintln!("mat4lab-desktop: {note}");
        notes.push(note);
    }
    let mut options = args.options;
    if !args.options_given
        && let Some(last) = &settings.last_state
    {
        options = last.clone();
        if let Some(path) = &settings_path {
            eprintln!(
                "mat4lab-desktop: restored the last state (lesson {}) from {}",
                options.lesson.id(),
                path.display()
            );
        }
        notes.push(format!(
            "Restored the last state (lesson {})",
            options.lesson.id()
        ));
    }
    let [width, height] = args.size_px.unwrap_or([1100, 700]).map(|s| s as f32);
    let native_options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("Mat4 Lab")
            .with_inner_size([width, height])
            .with_min_inner_size([600.0_f32.min(width), 400.0_f32.min(height)]),
        wgpu_options: crash::surface_config(),
        ..Default::default()
    };
    let failure = Arc::new(Mutex::new(None));
    let config = ShellConfig {
        settings_path,
        settings,
        notes,
        view_size_px: args.size_px.unwrap_or(DEFAULT_SIZE_PX),
        quit_after_frames: args.quit_after_frames,
        window_screenshot: args.window_screenshot,
        failure: failure.clone(),
        args: command_line.to_vec(),
        panic_at_frame: crash::frame_from_env(crash::PANIC_AT_FRAME_VAR),
        lose_device_at_frame: crash::frame_from_env(crash::LOSE_DEVICE_AT_FRAME_VAR),
        panic_outside_at_frame: crash::frame_from_env(crash::PANIC_OUTSIDE_AT_FRAME_VAR),
    };
    // A panic the shell does not catch (outside the UI pass) ends the run with
    // its report; the shell has written the last state to the settings by then.
    let ran = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        eframe::run_native(
            "Mat4 Lab",
            native_options,
            Box::new(move |cc| {
                let mut inner = mat4lab_ui::Mat4LabApp::new(cc, options, Vec::new());
                inner.set_notices(notices_beside_binary());
                Ok(Box::new(DesktopApp::new(inner, config)))
            }),
        )
    }));
    match ran {
        Ok(result) => result.map_err(|e| anyhow::anyhow!("could not open the window: {e}"))?,
        Err(payload) => {
            anyhow::bail!(
                "Mat4 Lab hit a bug and closed: {}. The last state is in the settings \
                 and opens on the next start",
                crash::report(payload.as_ref())
            )
        }
    }
    let failed = failure
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .take();
    match failed {
        Some(why) => Err(anyhow::anyhow!(why)),
        None => Ok(()),
    }
}

/// The third-party notices shipped beside the binary (`cargo xtask
/// dist-desktop` puts them there), shown by their path in the Settings menu.
fn notices_beside_binary() -> mat4lab_ui::Notices {
    let file = mat4lab_ui::NOTICES_FILE;
    let path = std::env::current_exe()
        .ok()
        .and_then(|exe| exe.parent().map(|dir| dir.join(file)))
        .map_or_else(|| file.to_owned(), |p| p.display().to_string());
    mat4lab_ui::Notices::File(path)
}
