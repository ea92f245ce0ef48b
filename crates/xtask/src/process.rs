//! Process utilities shared by the commands: where the workspace and cargo
//! are, running a command or a compile step (with its one retry), `npm ci`.
//!
//! `build`, `serve`, `test`, `bench` and the rest depend on this module, not on
//! each other for these.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context as _, bail};

/// The workspace root (two levels above this crate).
///
/// `cargo run` (so `cargo xtask`) sets `CARGO_MANIFEST_DIR` when it runs us, and
/// that is preferred over the directory this binary was compiled in: a target
/// directory copied from another clone would otherwise build and test that
/// clone's sources until xtask itself was rebuilt.
pub(crate) fn workspace_root() -> PathBuf {
    root_from(
        std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from),
        PathBuf::from(env!("CARGO_MANIFEST_DIR")),
    )
}

/// The workspace root from xtask's manifest directory as cargo gave it when it
/// ran us (`run_by_cargo`, used when it is an xtask crate that exists) or else
/// the one it was compiled in.
fn root_from(run_by_cargo: Option<PathBuf>, compiled_in: PathBuf) -> PathBuf {
    let here = run_by_cargo
        .filter(|dir| dir.ends_with("crates/xtask") && dir.join("Cargo.toml").is_file())
        .unwrap_or(compiled_in);
    here.ancestors()
        .nth(2)
        .map_or_else(|| here.clone(), PathBuf::from)
}

/// The cargo that runs us (so `cargo +toolchain xtask` stays on that toolchain).
pub(crate) fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned())
}

/// Cargo's target directory.
pub(crate) fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map_or_else(
            || workspace_root().join("target"),
            |p| {
                if p.is_absolute() {
                    p
                } else {
                    workspace_root().join(p)
                }
            },
        )
}

/// Notes of compile steps that failed once and passed on the second try, for
/// the summary: a pass that needed a retry is shown, not hidden.
static RETRIED: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// Runs a compile (a cargo build, check or clippy) with inherited output; if it
/// fails, runs it once more with cargo's output kept, so that a failure of the
/// machine (a full disk, a killed rustc: CI once failed in a dependency that
/// compiles everywhere else) is told from a compile error. The second attempt
/// recompiles only what failed. An error names the failing command, the first
/// error lines cargo printed and the free disk space; a pass on the second try
/// is noted in the summary with the first try's status.
pub(crate) fn compile_step(command: &mut Command) -> anyhow::Result<String> {
    let what = describe(command);
    let status = command
        .status()
        .with_context(|| format!("starting {what}"))?;
    if status.success() {
        return Ok(String::new());
    }
    let free = free_space();
    println!("xtask: {what} {status}; once more, with its output kept ({free})");
    let output = command
        .output()
        .with_context(|| format!("starting {what}"))?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    print!("{}", String::from_utf8_lossy(&output.stdout));
    eprint!("{stderr}");
    if output.status.success() {
        let note = format!("{what} failed once ({status}, {free}), passed on the second try");
        println!("xtask: {note}");
        if let Ok(mut retried) = RETRIED.lock() {
            retried.push(note.clone());
        }
        return Ok(note);
    }
    bail!(
        "{what} {} twice ({free}); cargo's errors: {}",
        output.status,
        first_errors(&stderr)
    );
}

/// The summary's notes of compile steps that passed on the second try.
pub(crate) fn retried_notes() -> Vec<String> {
    RETRIED.lock().map(|r| r.clone()).unwrap_or_default()
}

/// `` `cargo build -p …` ``: the program's file name and the arguments.
fn describe(command: &Command) -> String {
    let program = command.get_program().to_string_lossy().into_owned();
    let name = Path::new(&program)
        .file_name()
        .map_or(program.clone(), |n| n.to_string_lossy().into_owned());
    let args: Vec<String> = command
        .get_args()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    format!("`{name} {}`", args.join(" "))
}

/// The lines of a compiler's output that say what failed: each `error` line and
/// the `-->` line after it, at most 8, joined with " | ".
fn first_errors(stderr: &str) -> String {
    let mut picked: Vec<&str> = Vec::new();
    let mut after_error = false;
    for line in stderr.lines() {
        let trimmed = line.trim();
        if trimmed.starts_with("error") {
            picked.push(trimmed);
            after_error = true;
        } else if after_error && trimmed.starts_with("-->") {
            picked.push(trimmed);
            after_error = false;
        }
        if picked.len() >= 8 {
            break;
        }
    }
    if picked.is_empty() {
        "none printed (see the output above)".to_owned()
    } else {
        picked.join(" | ")
    }
}

/// The free space of the disk the target dir is on, as `df` reports it.
fn free_space() -> String {
    let target = target_dir();
    let dir = if target.exists() {
        target
    } else {
        workspace_root()
    };
    Command::new("df")
        .args(["-Pk"])
        .arg(&dir)
        .output()
        .ok()
        .and_then(|o| {
            let text = String::from_utf8_lossy(&o.stdout).into_owned();
            // POSIX format: the second line's fourth field is the free KiB.
            let kib: u64 = text
                .lines()
                .nth(1)?
                .split_whitespace()
                .nth(3)?
                .parse()
                .ok()?;
            Some(format!(
                "{:.1} GiB free on the target dir's disk",
                kib as f64 / 1024.0 / 1024.0
            ))
        })
        .unwrap_or_else(|| "free disk space unknown".to_owned())
}

/// Runs a command with inherited output; an error if it fails.
pub(crate) fn cmd(command: &mut Command) -> anyhow::Result<String> {
    let status = command
        .status()
        .with_context(|| format!("starting {}", describe(command)))?;
    if !status.success() {
        bail!("{} {status} (output above)", describe(command));
    }
    Ok(String::new())
}

/// Whether xtask runs as root (then it may install missing system packages).
pub(crate) fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

/// `npm ci` (or `npm install` when there is no lock file yet) in `tests/`.
pub(crate) fn npm_install(dir: &Path) -> anyhow::Result<String> {
    let lock = dir.join("package-lock.json").exists();
    let verb = if lock { "ci" } else { "install" };
    let mut c = Command::new("npm");
    c.current_dir(dir)
        .args([verb, "--no-audit", "--no-fund"])
        // playwright-core downloads no browser; this only makes sure of it.
        .env("PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD", "1");
    cmd(&mut c)?;
    Ok(format!("npm {verb}"))
}

/// The files of `dir` whose names end with `suffix` (`.test.mjs`), sorted; an
/// error if there are none (a test step that finds no tests has not passed).
pub(crate) fn files_ending(dir: &Path, suffix: &str) -> anyhow::Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.to_str().is_some_and(|s| s.ends_with(suffix)))
        .collect();
    files.sort();
    if files.is_empty() {
        bail!("no *{suffix} files in {}", dir.display());
    }
    Ok(files)
}

/// The build tools' npm folder (binaryen's wasm-opt, esbuild, tsc,
/// dts-bundle-generator), installed on first use.
pub(crate) fn npm_tools() -> anyhow::Result<PathBuf> {
    let dir = workspace_root().join("crates/xtask/npm");
    let bin = dir.join("node_modules/.bin");
    let tools = ["wasm-opt", "esbuild", "tsc", "dts-bundle-generator"];
    if !tools.iter().all(|t| bin.join(t).exists()) {
        println!(
            "xtask build: npm ci in {} ({})",
            dir.display(),
            tools.join(", ")
        );
        npm_install(&dir)
            .context("installing the build tools (needs node and npm, and the npm registry)")?;
    }
    Ok(bin)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_compile_that_fails_twice_is_an_error_with_its_errors() {
        let mut c = Command::new("sh");
        c.args(["-c", "echo 'error: no space left on device' >&2; exit 101"]);
        let Err(e) = compile_step(&mut c) else {
            panic!("a command that always fails passed");
        };
        let text = format!("{e:#}");
        assert!(text.contains("`sh -c"), "{text}");
        assert!(text.contains("twice"), "{text}");
        assert!(text.contains("error: no space left on device"), "{text}");
        assert!(text.contains("free"), "{text}");
    }

    #[test]
    fn a_compile_that_fails_once_passes_and_is_noted() {
        let dir = std::env::temp_dir().join(format!("xtask-retry-{}", std::process::id()));
        let _ = std::fs::remove_file(&dir);
        // Fails the first time (creating the marker), passes the second.
        let script = format!(
            "if [ -e '{0}' ]; then exit 0; else touch '{0}'; exit 101; fi",
            dir.display()
        );
        let mut c = Command::new("sh");
        c.args(["-c", &script]);
        let result = compile_step(&mut c);
        let _ = std::fs::remove_file(&dir);
        assert!(result.is_ok(), "the second try passes: {result:?}");
        assert!(
            retried_notes()
                .iter()
                .any(|n| n.contains("failed once") && n.contains(&script)),
            "{:?}",
            retried_notes()
        );
    }

    #[test]
    fn first_errors_keeps_the_error_lines_and_where_they_point() {
        let stderr = "   Compiling futures-util v0.3.34\n\
                      error[E0425]: cannot find value `x` in this scope\n\
                      \x20 --> src/lib.rs:3:5\n\
                      \x20  |\n\
                      3 |     x\n\
                      warning: unused import\n\
                      error: could not compile `futures-util` (lib) due to 1 previous error\n";
        assert_eq!(
            first_errors(stderr),
            "error[E0425]: cannot find value `x` in this scope | --> src/lib.rs:3:5 | \
             error: could not compile `futures-util` (lib) due to 1 previous error"
        );
    }

    #[test]
    fn first_errors_says_when_there_are_none() {
        assert_eq!(
            first_errors("   Compiling a v1\nwarning: b\n"),
            "none printed (see the output above)"
        );
    }

    #[test]
    fn first_errors_stops_at_eight_lines() {
        let stderr = "error: e\n".repeat(20);
        assert_eq!(first_errors(&stderr).matches("error: e").count(), 8);
    }

    #[test]
    fn the_root_is_the_clone_cargo_ran_us_in_not_the_one_we_were_built_in() -> anyhow::Result<()> {
        let clone = std::env::temp_dir().join(format!("xtask-root-{}", std::process::id()));
        let xtask = clone.join("crates/xtask");
        std::fs::create_dir_all(&xtask)?;
        std::fs::write(xtask.join("Cargo.toml"), "")?;
        let built_in = PathBuf::from("/elsewhere/crates/xtask");
        assert_eq!(root_from(Some(xtask.clone()), built_in.clone()), clone);
        // Not an xtask crate, or one that does not exist: the compiled-in one.
        assert_eq!(
            root_from(Some(clone.clone()), built_in.clone()),
            PathBuf::from("/elsewhere")
        );
        assert_eq!(
            root_from(Some(clone.join("nope/crates/xtask")), built_in.clone()),
            PathBuf::from("/elsewhere")
        );
        assert_eq!(root_from(None, built_in), PathBuf::from("/elsewhere"));
        std::fs::remove_dir_all(&clone)?;
        Ok(())
    }
}
