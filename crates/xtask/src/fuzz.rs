//! `cargo xtask fuzz [--cases N] [--seed S]`: the long run of the core's fuzz
//! targets (issue #8).
//!
//! The same targets as the bounded run in `cargo xtask test` (the core's
//! proptest targets in `crates/mat4lab-core/tests/fuzz.rs`, and the share-link
//! decoder in `crates/mat4lab-web/tests/share_link_fuzz.rs`), given
//! `MAT4LAB_FUZZ_CASES` inputs each (200 000 by default) from a fixed seed, so
//! a failure reproduces with the same command. Prints the executions per target.

use std::process::{Command, ExitCode, Stdio};

use anyhow::{Context as _, bail};

/// Inputs per target when `--cases` is not given.
const DEFAULT_CASES: u64 = 200_000;

/// The fuzz test binaries: the core's targets in release (they are the bulk),
/// and the share-link decoder of the web crate, in the dev profile the other
/// native tests already built (a release build of the GPU stack would take
/// far longer than the run).
const RUNS: [(&str, &[&str]); 2] = [
    (
        "core: parsers, options, steps, state files (crates/mat4lab-core/tests/fuzz.rs, release)",
        &["test", "-p", "mat4lab-core", "--test", "fuzz", "--release"],
    ),
    (
        "web: the share-link decoder (crates/mat4lab-web/tests/share_link_fuzz.rs)",
        &["test", "-p", "mat4lab-web", "--test", "share_link_fuzz"],
    ),
];

/// Runs the fuzz targets with the arguments after `fuzz`.
pub fn fuzz_command(args: &[String]) -> anyhow::Result<ExitCode> {
    let mut cases = DEFAULT_CASES;
    let mut seed = None;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--cases" => {
                let value = it.next().context("--cases needs a number")?;
                cases = value.parse().ok().filter(|n| *n >= 1).with_context(|| {
                    format!("--cases expects a whole number ≥ 1, got {value:?}")
                })?;
            }
            "--seed" => {
                let value = it.next().context("--seed needs a number")?;
                let n: u64 = value
                    .parse()
                    .with_context(|| format!("--seed expects a whole number, got {value:?}"))?;
                seed = Some(n);
            }
            other => bail!("unknown argument {other:?} for fuzz; use --cases N and --seed S"),
        }
    }
    println!("fuzz: {cases} inputs per target");
    let mut stdout = String::new();
    let mut failed = Vec::new();
    for (what, args) in RUNS {
        println!("fuzz: {what}");
        let mut command = Command::new(crate::process::cargo());
        command
            .current_dir(crate::process::workspace_root())
            .args(args.iter().copied())
            .args(["--", "--nocapture"])
            .env("MAT4LAB_FUZZ_CASES", cases.to_string())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit());
        if let Some(seed) = seed {
            command.env("MAT4LAB_FUZZ_SEED", seed.to_string());
        }
        let output = command
            .output()
            .with_context(|| format!("run cargo test for {what}"))?;
        let text = String::from_utf8_lossy(&output.stdout);
        // Everything the tests printed (failures with their shrunk inputs included).
        print!("{text}");
        stdout.push_str(&text);
        if !output.status.success() {
            failed.push(what);
        }
    }
    let targets: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("fuzz target "))
        .collect();
    println!("\nfuzz summary ({} targets):", targets.len());
    for t in &targets {
        println!("  {t}");
    }
    if !failed.is_empty() {
        eprintln!(
            "fuzz: FAILED in {} (see above); add the shrunk input as a regression test",
            failed.join(", ")
        );
        return Ok(ExitCode::FAILURE);
    }
    if targets.is_empty() {
        bail!("the fuzz tests printed no 'fuzz target' lines");
    }
    println!("fuzz: ok");
    Ok(ExitCode::SUCCESS)
}
