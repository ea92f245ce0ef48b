//! Helpers shared by the desktop's integration tests: running the binary and
//! scratch directories (the pixel classifier and reference images are in
//! `mat4lab-test-support`).

#![allow(
    dead_code,
    reason = "each test binary uses a different part of this module"
)]
#![allow(
    clippy::expect_used,
    clippy::unwrap_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicU32, Ordering};

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_mat4lab-desktop");

/// A fresh, empty scratch directory under the target directory's tmp, unique per
/// test binary and call.
pub fn scratch_dir(name: &str) -> PathBuf {
    static COUNTER: AtomicU32 = AtomicU32::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("mat4lab-desktop-{name}-{}-{n}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).expect("create the scratch directory");
    dir
}

/// The binary with lavapipe requested and its settings in `config_dir` (never the
/// user's own), not yet run.
pub fn command(config_dir: &Path) -> Command {
    let mut command = Command::new(BIN);
    command
        .env("WGPU_ADAPTER_NAME", "llvmpipe")
        .env("XDG_CONFIG_HOME", config_dir)
        .env_remove("RUST_LOG");
    command
}

/// Runs the binary with `args` (settings in a scratch directory) and returns its output.
pub fn run(args: &[&str]) -> Output {
    let config = scratch_dir("config");
    command(&config)
        .args(args)
        .output()
        .expect("run mat4lab-desktop")
}

/// The text of a stream.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Asserts that a run failed with exit code 1 and said `needle` on stderr.
pub fn assert_failed_saying(output: &Output, needle: &str) {
    assert_eq!(output.status.code(), Some(1), "{}", text(&output.stderr));
    assert!(
        text(&output.stderr).contains(needle),
        "{}",
        text(&output.stderr)
    );
}
