//! `cargo xtask test`: every check of the project, in one command, with a summary.
//!
//! Steps run in order; a failing step does not stop the later independent ones,
//! so one run shows everything that is wrong. Steps that need an earlier one
//! (the browser tests need the build) are counted as failed when it failed.

use std::path::Path;
use std::process::{Command, ExitCode};
use std::time::Instant;

use anyhow::bail;

use crate::process::{
    cargo, cmd, compile_step, is_root, npm_install, retried_notes, workspace_root,
};

/// The Debian packages the tests need, and how each is detected.
const SYSTEM_PACKAGES: [(&str, &str); 3] = [
    // Headless Chromium for the browser tests (playwright-core drives it).
    ("chromium", "/usr/bin/chromium"),
    // lavapipe: the Vulkan software driver for the native render tests.
    (
        "mesa-vulkan-drivers",
        "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json",
    ),
    // An X server for tests that need a display.
    ("xvfb", "/usr/bin/Xvfb"),
];

/// The browser test of the package, run by the package step, not with the others.
const PACKAGE_TEST: &str = "package.test.mjs";

struct Outcome {
    name: String,
    ok: bool,
    seconds: f64,
    note: String,
}

/// Runs every step and prints the summary; fails if any step failed.
pub fn test() -> anyhow::Result<ExitCode> {
    let root = workspace_root();
    let all_started = Instant::now();
    let mut outcomes: Vec<Outcome> = Vec::new();
    let mut run = |name: &str, f: &mut dyn FnMut() -> anyhow::Result<String>| -> bool {
        println!("\n==> {name}");
        let started = Instant::now();
        let result = f();
        let seconds = started.elapsed().as_secs_f64();
        let (ok, note) = match result {
            Ok(note) => (true, note),
            Err(e) => (false, format!("{e:#}")),
        };
        println!(
            "<== {name}: {} in {seconds:.1} s",
            if ok { "passed" } else { "FAILED" }
        );
        outcomes.push(Outcome {
            name: name.to_owned(),
            ok,
            seconds,
            note,
        });
        ok
    };

    let have_system = run("system packages", &mut system_packages);
    let have_npm = run("npm ci (tests/)", &mut || npm_install(&root.join("tests")));
    // Needs only node and the npm build tools: before the slow steps.
    run("loader unit tests (node:test)", &mut || {
        crate::loader::unit_tests(&root)
    });
    // Issue #31: every crate of the shipped wasm and desktop binary is under a
    // license of about.toml's allow-list (cargo-about, installed on first use:
    // a one-time compile of 3 to 4 minutes; then about 40 s, or none when
    // Cargo.lock and the manifests are unchanged). Before the native tests,
    // whose xtask test of a narrowed list needs the tool.
    run(
        "license allow-list (cargo-about)",
        &mut crate::notices::check,
    );
    run("cargo fmt --check", &mut || {
        cmd(Command::new(cargo())
            .current_dir(&root)
            .args(["fmt", "--all", "--check"]))
    });
    // Clippy lints the workspace's crates while they are compiled for the tests
    // (clippy-driver as the workspace rustc wrapper, which is what `cargo clippy`
    // does for `cargo check`), so the dependencies are compiled once, not once
    // checked for clippy and again built for the tests: minutes saved on 2 cores.
    let clippy_env = clippy_wrapper_env();
    run("cargo clippy + build tests (native)", &mut || {
        let mut c = Command::new(cargo());
        c.current_dir(&root)
            .args(["test", "--workspace", "--no-run"])
            .envs(clippy_env.iter().cloned());
        compile_step(&mut c)
    });
    run("cargo clippy (mat4lab-web, wasm32)", &mut || {
        compile_step(Command::new(cargo()).current_dir(&root).args([
            "clippy",
            "-p",
            "mat4lab-web",
            "--target",
            "wasm32-unknown-unknown",
            "--",
            "-D",
            "warnings",
        ]))
    });
    run("cargo test --workspace", &mut || {
        let mut c = Command::new(cargo());
        c.current_dir(&root)
            .args(["test", "--workspace"])
            .envs(clippy_env.iter().cloned());
        // The native render tests use lavapipe; no GL or X fallbacks.
        if std::env::var_os("WGPU_BACKEND").is_none() {
            c.env("WGPU_BACKEND", "vulkan");
        }
        cmd(&mut c)
    });
    // Issue #31: the Windows desktop build (mingw-w64, the light
    // windows-smoke profile: about 4.5 min clean), zipped as dist-desktop
    // zips it, run under wine with --help and a bad argument.
    run(
        "desktop for Windows (mingw-w64, wine)",
        &mut crate::dist_desktop::windows_smoke_step,
    );
    let mut sizes = Vec::new();
    let built = run("cargo xtask build", &mut || {
        sizes = crate::build::build()?;
        Ok(String::new())
    });
    // Issue #7: what a page downloads (loader + glue + wasm, gzip) per backend.
    run("byte budgets (gzip, per path)", &mut || {
        if !built {
            bail!("skipped: the build failed");
        }
        crate::build::check_budgets(&crate::build::page_bytes(&sizes)?)
    });

    let output = root.join("tests").join("output");
    let mut url = String::new();
    let served = built
        && run("serve dist/", &mut || {
            url = crate::serve::spawn(root.join("dist"))?;
            Ok(url.clone())
        });
    // Issue #31: the npm package and the zip (read back and checked), a Vite
    // production build of an app importing the packed tgz, and the zip under a
    // course subpath, drawn in Chromium on each backend.
    run("package: tgz, zip, Vite app (browser)", &mut || {
        if !built {
            bail!("skipped: the build failed");
        }
        if !have_system || !have_npm {
            bail!("skipped: chromium or playwright-core is missing (see above)");
        }
        crate::package::test_step(&root)
    });
    for gpu in crate::build::BACKENDS {
        let name = format!("browser tests ({gpu})");
        run(&name, &mut || {
            if !served {
                bail!("skipped: the build or the server failed");
            }
            if !have_system || !have_npm {
                bail!("skipped: chromium or playwright-core is missing (see above)");
            }
            browser_tests(&root, &url, gpu)
        });
    }

    // Summary.
    let total = all_started.elapsed().as_secs_f64();
    println!("\n================ summary ================");
    for o in &outcomes {
        let status = if o.ok { "pass" } else { "FAIL" };
        let note = o.note.lines().next().unwrap_or_default();
        println!("{status}  {:>7.1} s  {:<38} {note}", o.seconds, o.name);
    }
    if !sizes.is_empty() {
        crate::build::print_sizes(&sizes);
    }
    for gpu in crate::build::BACKENDS {
        if let Ok(text) = std::fs::read_to_string(output.join(format!("timings-{gpu}.json"))) {
            println!("first frame ({gpu}): {}", text.trim());
        }
    }
    for note in retried_notes() {
        println!("retried: {note}");
    }
    println!("total wall time: {total:.0} s");
    let passed = outcomes.iter().filter(|o| o.ok).count();
    let failed = outcomes.len() - passed;
    println!("{passed} passed, {failed} failed");
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// Checks the Debian packages; installs the missing ones when running as root.
fn system_packages() -> anyhow::Result<String> {
    let missing: Vec<&str> = SYSTEM_PACKAGES
        .iter()
        .filter(|(_, probe)| !Path::new(probe).exists())
        .map(|(name, _)| *name)
        .collect();
    if missing.is_empty() {
        return Ok("all present".to_owned());
    }
    let list = missing.join(" ");
    if !is_root() {
        bail!(
            "missing system packages: {list}; install them with: \
             sudo apt-get update && sudo apt-get install -y {list}"
        );
    }
    println!("installing {list} (apt-get)");
    cmd(Command::new("apt-get").arg("update"))?;
    cmd(Command::new("apt-get")
        .args(["install", "-y", "--no-install-recommends"])
        .args(&missing)
        .env("DEBIAN_FRONTEND", "noninteractive"))?;
    Ok(format!("installed {list}"))
}

/// The browser tests against `url`, with Chromium's flags for `gpu`.
fn browser_tests(root: &Path, url: &str, gpu: &str) -> anyhow::Result<String> {
    let dir = root.join("tests");
    // package.test.mjs runs in the package step, on what it builds.
    let files: Vec<_> = crate::process::files_ending(&dir, ".test.mjs")?
        .into_iter()
        .filter(|f| !f.ends_with(PACKAGE_TEST))
        .collect();
    let mut c = Command::new("node");
    c.current_dir(&dir)
        .arg("--test")
        .arg("--test-reporter=spec")
        .args(&files)
        .env("MAT4LAB_URL", url)
        .env("MAT4LAB_GPU", gpu);
    cmd(&mut c)?;
    Ok(String::new())
}

/// The environment that makes cargo run clippy-driver on the workspace's crates
/// with `-D warnings` while building them.
fn clippy_wrapper_env() -> Vec<(String, String)> {
    // clippy-driver sits beside the cargo that runs us (rustup's toolchain dir).
    let beside_cargo = Path::new(&cargo()).with_file_name("clippy-driver");
    let driver = if beside_cargo.is_file() {
        beside_cargo.to_string_lossy().into_owned()
    } else {
        "clippy-driver".to_owned()
    };
    vec![
        ("RUSTC_WORKSPACE_WRAPPER".to_owned(), driver),
        // `cargo clippy -- -D warnings` passes its arguments the same way.
        (
            "CLIPPY_ARGS".to_owned(),
            "-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__".to_owned(),
        ),
    ]
}
