//! Faults the window survives: a panic inside a frame of the shared app, and a
//! lost graphics device.
//!
//! A panic in a frame is caught around [`mat4lab_ui::Mat4LabApp`]'s UI pass (the
//! native build unwinds), reported on stderr by the default hook, and shown in
//! the window with a restart that keeps the last good state. A panic anywhere
//! else (a paint callback, the event loop) unwinds out of `eframe::run_native`;
//! `main` then says so, and the shell has already written the last state to the
//! settings so the next start restores it.
//!
//! A lost device cannot be recovered inside eframe (its painter keeps the one
//! device it made), so the shell writes the state to a file and the process
//! re-executes itself with `--state` on that file: a new window, same matrix.

use std::any::Any;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use eframe::egui_wgpu;

/// Test hook: the UI pass of this frame number panics (`MAT4LAB_TEST_PANIC_AT_FRAME`).
pub const PANIC_AT_FRAME_VAR: &str = "MAT4LAB_TEST_PANIC_AT_FRAME";
/// Test hook: a panic outside the guarded UI pass (in eframe's `logic` pass) at
/// this frame number (`MAT4LAB_TEST_PANIC_OUTSIDE_AT_FRAME`).
pub const PANIC_OUTSIDE_AT_FRAME_VAR: &str = "MAT4LAB_TEST_PANIC_OUTSIDE_AT_FRAME";
/// Test hook: the graphics device is destroyed at this frame number
/// (`MAT4LAB_TEST_LOSE_DEVICE_AT_FRAME`), as a driver reset would lose it.
pub const LOSE_DEVICE_AT_FRAME_VAR: &str = "MAT4LAB_TEST_LOSE_DEVICE_AT_FRAME";
/// Set in the environment of the re-executed process after a device loss, so it
/// says why it started and does not loop if the new device is lost at once.
pub const RESTARTED_VAR: &str = "MAT4LAB_RESTARTED_AFTER_DEVICE_LOSS";

/// Where the last panic happened and what it said, written by the hook that
/// [`install_hook`] installs (a caught payload knows the message, not the place).
static LAST_PANIC: Mutex<Option<String>> = Mutex::new(None);

/// Keeps the default hook (the report on stderr) and also remembers the message
/// with its source location for the window's report.
pub fn install_hook() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let at = info
            .location()
            .map(|l| format!(" (at {}:{})", l.file(), l.line()))
            .unwrap_or_default();
        let text = format!("{}{at}", payload_text(info.payload()));
        *LAST_PANIC.lock().unwrap_or_else(PoisonError::into_inner) = Some(text);
        previous(info);
    }));
}

/// The last panic's report (with its location) without taking it: for the
/// settings written while a panic unwinds.
pub fn peek_report() -> String {
    LAST_PANIC
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .clone()
        .unwrap_or_else(|| "a panic (no report)".to_owned())
}

/// The report of a caught panic: the hook's text with its location if the hook
/// ran, else the payload's message.
pub fn report(payload: &(dyn Any + Send)) -> String {
    LAST_PANIC
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .take()
        .unwrap_or_else(|| payload_text(payload))
}

/// The message of a panic payload (`panic!` makes a `&str` or a `String`).
pub fn payload_text(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_owned()
    }
}

/// A frame number from a test-hook variable (`None` when unset or not a number).
pub fn frame_from_env(var: &str) -> Option<u64> {
    std::env::var(var).ok()?.trim().parse().ok()
}

/// What the device-lost callback reports to the shell (the callback runs on
/// whatever thread wgpu calls it from).
#[derive(Debug, Clone, Default)]
pub struct DeviceLoss(Arc<Mutex<Option<String>>>);

impl DeviceLoss {
    /// Registers the callback on `device`: it records the reason and message.
    pub fn watch(&self, device: &eframe::wgpu::Device) {
        let slot = self.0.clone();
        device.set_device_lost_callback(move |reason, message| {
            let text = format!("{reason:?}: {message}");
            log::error!("the graphics device was lost ({text})");
            *slot.lock().unwrap_or_else(PoisonError::into_inner) = Some(text);
        });
    }

    /// The loss, if the device was lost.
    pub fn lost(&self) -> Option<String> {
        self.0
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone()
    }
}

/// Surface errors met so far (outdated, lost, timeout, validation), for the report.
static SURFACE_ERRORS: AtomicU64 = AtomicU64::new(0);

/// egui-wgpu's surface policy (reconfigure an outdated surface, recreate a lost
/// one, skip a frame otherwise), with each error reported on stderr so a
/// recovered fault is visible in the log.
pub fn surface_config() -> egui_wgpu::WgpuConfiguration {
    egui_wgpu::WgpuConfiguration {
        on_surface_status: Arc::new(|status| surface_action(status).0),
        ..egui_wgpu::WgpuConfiguration::default()
            .with_surface_config(egui_wgpu::SurfaceConfig::LOW_LATENCY)
    }
}

/// What to do about a surface status, and the line reported on stderr (none for
/// an occluded window, which is not an error).
pub fn surface_action(
    status: &eframe::wgpu::CurrentSurfaceTexture,
) -> (egui_wgpu::SurfaceErrorAction, Option<String>) {
    use eframe::wgpu::CurrentSurfaceTexture as S;
    use egui_wgpu::SurfaceErrorAction as A;
    let (action, what) = match status {
        S::Outdated => (A::Reconfigure, "outdated; reconfiguring it"),
        S::Lost => (A::RecreateSurface, "lost; recreating it"),
        S::Occluded => return (A::SkipFrame, None),
        S::Timeout => (A::SkipFrame, "late (timeout); skipping a frame"),
        _ => (A::SkipFrame, "invalid; skipping a frame"),
    };
    let n = SURFACE_ERRORS.fetch_add(1, Ordering::Relaxed) + 1;
    let line = format!("mat4lab-desktop: the window's surface was {what} (surface error {n})");
    eprintln!("{line}");
    (action, Some(line))
}

/// The file the state goes to before a restart after a device loss.
pub fn restart_state_path() -> PathBuf {
    std::env::temp_dir().join(format!("mat4lab-restart-{}.json", std::process::id()))
}

/// The command line of the restarted process: the same arguments with any
/// `--state FILE` and lesson options replaced by `--state state_file` (the state
/// holds every option), so the new window shows the same matrix.
pub fn restart_args(args: &[String], state_file: &Path) -> Vec<String> {
    let mut kept = Vec::new();
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        match arg.as_str() {
            // Flags of the run that are not options: kept with their values.
            "--size" | "--quit-after-frames" | "--window-screenshot" => {
                kept.push(arg.clone());
                if let Some(value) = rest.next() {
                    kept.push(value.clone());
                }
            }
            "--no-restore" => kept.push(arg.clone()),
            // Everything else describes the state, which the state file now holds.
            _ if ["--size=", "--quit-after-frames=", "--window-screenshot="]
                .iter()
                .any(|flag| arg.starts_with(flag)) =>
            {
                kept.push(arg.clone());
            }
            _ => {}
        }
    }
    kept.push("--state".to_owned());
    kept.push(state_file.display().to_string());
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn payload_text_reads_str_and_string_payloads() {
        let a: Box<dyn Any + Send> = Box::new("static text");
        let b: Box<dyn Any + Send> = Box::new(String::from("owned text"));
        let c: Box<dyn Any + Send> = Box::new(42_u8);
        assert_eq!(payload_text(a.as_ref()), "static text");
        assert_eq!(payload_text(b.as_ref()), "owned text");
        assert_eq!(payload_text(c.as_ref()), "a panic without a message");
    }

    #[test]
    fn surface_errors_are_recovered_by_reconfiguring_or_recreating_and_reported() {
        use eframe::wgpu::CurrentSurfaceTexture as S;
        use egui_wgpu::SurfaceErrorAction as A;
        let (action, line) = surface_action(&S::Outdated);
        assert!(matches!(action, A::Reconfigure));
        assert!(line.is_some_and(|l| l.contains("outdated; reconfiguring")));
        let (action, line) = surface_action(&S::Lost);
        assert!(matches!(action, A::RecreateSurface));
        assert!(line.is_some_and(|l| l.contains("lost; recreating")));
        let (action, line) = surface_action(&S::Timeout);
        assert!(matches!(action, A::SkipFrame));
        assert!(line.is_some());
        // A hidden window is not an error: nothing is reported.
        let (action, line) = surface_action(&S::Occluded);
        assert!(matches!(action, A::SkipFrame));
        assert_eq!(line, None);
    }

    #[test]
    fn restart_args_keep_run_flags_and_replace_the_state() {
        let args: Vec<String> = [
            "--lesson",
            "inverse",
            "--size",
            "800x600",
            "--state",
            "old.json",
            "--quit-after-frames=40",
            "--no-restore",
        ]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
        let got = restart_args(&args, Path::new("/tmp/s.json"));
        assert_eq!(
            got,
            [
                "--size",
                "800x600",
                "--quit-after-frames=40",
                "--no-restore",
                "--state",
                "/tmp/s.json"
            ]
        );
    }
}
