//! Shared proptest setup: a fixed seed, so every run checks the same cases,
//! and case counts that `MAT4LAB_FUZZ_CASES` can raise (`cargo xtask fuzz`).

#![allow(dead_code)]

use std::cell::Cell;
use std::time::Instant;

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed, TestCaseError, TestRunner};

/// The number of cases: `MAT4LAB_FUZZ_CASES` if set to a number, else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("MAT4LAB_FUZZ_CASES")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(default)
}

/// A deterministic config: fixed seed (`MAT4LAB_FUZZ_SEED` overrides it), no
/// failure files, `cases(default)` cases.
pub fn config(default: u32) -> Config {
    let seed = std::env::var("MAT4LAB_FUZZ_SEED")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(0x4d41_5434_4c41_4221);
    Config {
        cases: cases(default),
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        max_shrink_iters: 2048,
        ..Config::default()
    }
}

/// Runs one fuzz target: `test` on `cases(default)` inputs from `strategy`,
/// with [`config`]'s fixed seed; panics with the shrunk input on failure.
///
/// Prints `fuzz target NAME: N executions in T s` (with `--nocapture`, as
/// `cargo xtask fuzz` runs it), so the count of inputs tried is on record.
pub fn fuzz<S: Strategy>(
    name: &str,
    default: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) {
    let mut runner = TestRunner::new(config(default));
    let executions = Cell::new(0u64);
    let started = Instant::now();
    let result = runner.run(&strategy, |input| {
        executions.set(executions.get() + 1);
        test(input)
    });
    println!(
        "fuzz target {name}: {} executions in {:.1} s",
        executions.get(),
        started.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("fuzz target {name} failed: {e}");
    }
}
