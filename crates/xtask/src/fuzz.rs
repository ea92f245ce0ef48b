//! `cargo xtask fuzz [--cases N] [--seed S]`: the long run of the core's fuzz
//! targets (issue #8).
//!
//! The same proptest targets as the bounded run in `cargo xtask test`
//! (`crates/mat4lab-core/tests/fuzz.rs`), built in release and given
//! `MAT4LAB_FUZZ_CASES` inputs each (200 000 by default) from a fixed seed, so
//! a failure reproduces with the same command. Prints the executions per target.

use std::process::{Command, ExitCode, Stdio};

use anyhow::{Context as _, bail};

/// Inputs per target when `--cases` is not given.
const DEFAULT_CASES: u64 = 200_000;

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
    println!("fuzz: {cases} inputs per target (crates/mat4lab-core/tests/fuzz.rs, release)");
    let mut command = Command::new(crate::cargo());
    command
        .current_dir(crate::workspace_root())
        .args([
            "test",
            "-p",
            "mat4lab-core",
            "--test",
            "fuzz",
            "--release",
            "--",
            "--nocapture",
        ])
        .env("MAT4LAB_FUZZ_CASES", cases.to_string())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit());
    if let Some(seed) = seed {
        command.env("MAT4LAB_FUZZ_SEED", seed.to_string());
    }
    let output = command
        .output()
        .context("run cargo test for the fuzz targets")?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    // Everything the tests printed (failures with their shrunk inputs included).
    print!("{stdout}");
    let targets: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("fuzz target "))
        .collect();
    println!("\nfuzz summary ({} targets):", targets.len());
    for t in &targets {
        println!("  {t}");
    }
    if !output.status.success() {
        eprintln!("fuzz: FAILED (see above); add the shrunk input as a regression test");
        return Ok(ExitCode::FAILURE);
    }
    if targets.is_empty() {
        bail!("the fuzz tests printed no 'fuzz target' lines");
    }
    println!("fuzz: ok");
    Ok(ExitCode::SUCCESS)
}
