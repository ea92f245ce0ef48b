//! # xtask
//!
//! The project's build and test driver: `cargo xtask build | serve | test`.
//!
//! - `build`: the two wasm builds of `mat4lab-web` (WebGPU only, WebGL2 only;
//!   profile `wasm-release`), wasm-bindgen run as a library (target `web`), and
//!   the static site in `dist/`; prints sizes.
//! - `serve [--port N]`: `build`, then serves `dist/` on `http://127.0.0.1:N`.
//! - `fuzz [--cases N] [--seed S]`: the long run of the core's fuzz targets.
//! - `test`: every check of the project (fmt, clippy, native tests, the build, the
//!   byte budgets, the browser tests with WebGPU and with WebGL2), with a summary.
//! - `dist-desktop`: the stripped release binary of the desktop app in `dist-desktop/`.
//! - `bench [--runs N]`: measures bytes, first frames, frame times and memory in
//!   headless Chromium against a bare egui app, and writes `BENCHMARKS.md`.
//!
//! Depends on wasm-bindgen-cli-support (pinned to the workspace's wasm-bindgen),
//! tiny_http (the static server), flate2 (gzip sizes), anyhow (errors).

mod bench;
mod build;
mod dist_desktop;
mod fuzz;
mod serve;
mod test;

use std::path::PathBuf;
use std::process::ExitCode;

const HELP: &str = "\
cargo xtask: build and test Mat4 Lab

USAGE:
    cargo xtask build            build the wasm and the site into dist/
    cargo xtask serve [--port N] build, then serve dist/ on http://127.0.0.1:N (default 8080)
    cargo xtask test             run every test: fmt, clippy, native tests, build, budgets, browser tests
    cargo xtask fuzz [--cases N] [--seed S]
                                 long fuzz run of the core's parsers (default 200000 inputs per target)
    cargo xtask bench [--runs N] [--no-native] [--soak-seconds S] [--soak-only]
                                 measure against a bare egui app and write BENCHMARKS.md (default 5 runs);
                                 the 20-widget soak runs S seconds (default 300, 0 skips it);
                                 --soak-only runs just the soak and rewrites just its section
    cargo xtask dist-desktop     release build of the desktop app into dist-desktop/ (copy it to any Linux)
";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("build") => build::build().map(|_| ExitCode::SUCCESS),
        Some("serve") => serve::serve_command(&args[1..]).map(|()| ExitCode::SUCCESS),
        Some("test") => test::test(),
        Some("fuzz") => fuzz::fuzz_command(&args[1..]),
        Some("bench") => bench::bench_command(&args[1..]).map(|()| ExitCode::SUCCESS),
        Some("dist-desktop") => dist_desktop::dist_desktop(),
        Some("-h" | "--help" | "help") | None => {
            print!("{HELP}");
            Ok(ExitCode::SUCCESS)
        }
        Some(other) => {
            eprint!("unknown command '{other}'\n\n{HELP}");
            Ok(ExitCode::from(2))
        }
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("xtask: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root (two levels above this crate).
///
/// `cargo run` (so `cargo xtask`) sets `CARGO_MANIFEST_DIR` when it runs us, and
/// that is preferred over the directory this binary was compiled in: a target
/// directory copied from another clone would otherwise build and test that
/// clone's sources until xtask itself was rebuilt.
fn workspace_root() -> PathBuf {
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
fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned())
}

/// Cargo's target directory.
fn target_dir() -> PathBuf {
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

#[cfg(test)]
mod tests {
    use super::*;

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
