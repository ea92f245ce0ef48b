//! Shared proptest setup: a fixed seed, so every run checks the same cases,
//! and case counts that `MAT4LAB_FUZZ_CASES` can raise (`cargo xtask fuzz`).

#![allow(dead_code)]

use proptest::test_runner::{Config, RngAlgorithm, RngSeed};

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
