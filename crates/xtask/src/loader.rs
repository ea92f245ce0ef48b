//! The loader: the TypeScript modules of `web/src/` typechecked with `tsc`,
//! bundled and minified by esbuild into the one ES module `dist/mat4lab.js`,
//! and their public types bundled by dts-bundle-generator into the one
//! `dist/mat4lab.d.ts`; and the loader's unit tests (`node:test`), which need
//! only node and the npm build tools (no wasm, no browser).
//!
//! The tools are the pinned npm packages of `crates/xtask/npm/` (see its
//! package.json), installed on first use by [`crate::process::npm_tools`].

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{Context as _, bail};

use crate::process::cmd;

/// The loader's sources, relative to the workspace root (not copied to `dist/`).
pub const SOURCES: &str = "web/src";
/// The entry module: what `dist/mat4lab.js` exports and `dist/mat4lab.d.ts` declares.
const ENTRY: &str = "web/src/mat4lab.ts";
/// The unit tests' folder, relative to the workspace root (`*.test.ts`).
const TESTS: &str = "web/src/test";
/// A page's use of the API (`use.ts`, `tsconfig.json`), typechecked against the generated d.ts.
const CONSUMER: &str = "web/src/test/consumer";
/// The syntax the shipped loader keeps: what the oldest browser it serves runs
/// (Safari 15, through the WebGL2 build without SIMD), as `tsconfig.json` says.
const TARGET: &str = "--target=es2022";

/// esbuild's `--define` of the loader's version (`web/src/version.ts`): the
/// workspace's, which is this crate's (`version.workspace = true`), as a JS
/// string literal. The unit tests are bundled with it too.
fn version_define() -> String {
    format!(
        "--define:MAT4LAB_VERSION={}",
        serde_json::Value::from(env!("CARGO_PKG_VERSION"))
    )
}

/// Typechecks the loader and writes `dist/mat4lab.js` and `dist/mat4lab.d.ts`.
pub fn build(root: &Path, dist: &Path) -> anyhow::Result<()> {
    let bin = crate::process::npm_tools()?;
    typecheck(root, &bin, &format!("{SOURCES}/tsconfig.json"))?;
    let started = Instant::now();
    let js = dist.join("mat4lab.js");
    cmd(Command::new(bin.join("esbuild"))
        .current_dir(root)
        .arg(ENTRY)
        .args([
            "--bundle",
            "--format=esm",
            TARGET,
            "--minify",
            "--charset=utf8",
        ])
        .arg(version_define())
        .arg("--log-level=warning")
        .arg(format!("--outfile={}", js.display())))
    .context("bundling the loader (esbuild)")?;
    println!(
        "xtask build: esbuild {ENTRY} -> {}: {} B in {:.1} s",
        js.display(),
        std::fs::metadata(&js)?.len(),
        started.elapsed().as_secs_f64()
    );
    types(root, &bin, &dist.join("mat4lab.d.ts"))
}

/// `tsc --noEmit -p <project>` (the strict options are in the project's tsconfig.json).
fn typecheck(root: &Path, bin: &Path, project: &str) -> anyhow::Result<()> {
    let started = Instant::now();
    cmd(Command::new(bin.join("tsc"))
        .current_dir(root)
        .args(["--noEmit", "-p", project]))
    .with_context(|| format!("typechecking {project} (tsc)"))?;
    println!(
        "xtask build: tsc --noEmit -p {project} in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Writes `out`: tsc's declarations of the entry module and of every type it
/// uses from the other modules, in one file with no imports, doc comments kept
/// (dts-bundle-generator, which also checks that the file compiles alone).
fn types(root: &Path, bin: &Path, out: &Path) -> anyhow::Result<()> {
    let started = Instant::now();
    let output = Command::new(bin.join("dts-bundle-generator"))
        .current_dir(root)
        .args(["--project", &format!("{SOURCES}/tsconfig.json")])
        // The global `Element.mat4lab` is part of the API.
        .arg("--inline-declare-global")
        // Only what the entry exports is exported (the rest is declared, unexported).
        .arg("--export-referenced-types=false")
        .arg("-o")
        .arg(out)
        .arg(ENTRY)
        .output()
        .context("starting dts-bundle-generator")?;
    if !output.status.success() {
        bail!(
            "dts-bundle-generator {ENTRY} failed ({}): {}{}",
            output.status,
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        );
    }
    println!(
        "xtask build: dts-bundle-generator {ENTRY} -> {} in {:.1} s",
        out.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The loader's unit tests: typechecks the sources and the tests, bundles each
/// `web/src/test/*.test.ts` with what it imports into a temporary folder
/// (Node 20 runs no TypeScript), writes the d.ts there for the test that reads
/// it (`MAT4LAB_DTS`), typechecks a page's use of the API against that d.ts
/// (`web/src/test/consumer/`), and runs the tests with `node --test`.
pub fn unit_tests(root: &Path) -> anyhow::Result<String> {
    let bin = crate::process::npm_tools()?;
    typecheck(root, &bin, &format!("{SOURCES}/tsconfig.json"))?;
    typecheck(root, &bin, &format!("{TESTS}/tsconfig.json"))?;
    let out = std::env::temp_dir().join(format!("mat4lab-loader-tests-{}", std::process::id()));
    if out.exists() {
        std::fs::remove_dir_all(&out)?;
    }
    std::fs::create_dir_all(&out)?;
    let result = run_unit_tests(root, &bin, &out);
    let _ = std::fs::remove_dir_all(&out);
    result
}

fn run_unit_tests(root: &Path, bin: &Path, out: &Path) -> anyhow::Result<String> {
    let sources = crate::process::files_ending(&root.join(TESTS), ".test.ts")?;
    cmd(Command::new(bin.join("esbuild"))
        .current_dir(root)
        .args(&sources)
        .args([
            "--bundle",
            "--platform=node",
            "--format=esm",
            "--target=node20",
        ])
        .args(["--out-extension:.js=.mjs", "--log-level=warning"])
        .arg(version_define())
        .arg(format!("--outdir={}", out.display())))
    .context("bundling the loader's unit tests (esbuild)")?;
    let dts = out.join("mat4lab.d.ts");
    types(root, bin, &dts)?;
    // The consumer imports "./mat4lab.js": its types are the d.ts beside it.
    let consumer = out.join("consumer");
    std::fs::create_dir_all(&consumer)?;
    for file in ["use.ts", "tsconfig.json"] {
        std::fs::copy(root.join(CONSUMER).join(file), consumer.join(file))
            .with_context(|| format!("copying {CONSUMER}/{file}"))?;
    }
    std::fs::copy(&dts, consumer.join("mat4lab.d.ts"))?;
    typecheck(root, bin, &consumer.to_string_lossy())
        .context("a page's use of the API against the generated mat4lab.d.ts")?;
    let bundles: Vec<PathBuf> = sources
        .iter()
        .map(|s| {
            out.join(s.file_name().unwrap_or_default())
                .with_extension("mjs")
        })
        .collect();
    cmd(Command::new("node")
        .current_dir(root)
        .args(["--test", "--test-reporter=spec"])
        .args(&bundles)
        .env("MAT4LAB_DTS", &dts))
    .context("the loader's unit tests (node --test)")?;
    Ok(format!("{} test files", bundles.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_unit_tests_are_found_and_bundled_under_their_names() {
        let root = crate::process::workspace_root();
        let sources = crate::process::files_ending(&root.join(TESTS), ".test.ts")
            .unwrap_or_else(|e| panic!("{e:#}"));
        assert!(
            sources.iter().any(|s| s.ends_with("options.test.ts")),
            "{sources:?}"
        );
        // esbuild writes `options.test.ts` as `options.test.mjs` (--out-extension).
        let bundle = Path::new("options.test.ts").with_extension("mjs");
        assert_eq!(bundle, Path::new("options.test.mjs"));
    }

    #[test]
    fn the_version_is_defined_as_a_string() {
        assert_eq!(
            version_define(),
            format!("--define:MAT4LAB_VERSION=\"{}\"", env!("CARGO_PKG_VERSION"))
        );
        let source = std::fs::read_to_string(
            crate::process::workspace_root()
                .join(SOURCES)
                .join("version.ts"),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert!(source.contains("export const version: string = MAT4LAB_VERSION;"));
    }

    #[test]
    fn the_entry_and_the_configs_exist() {
        let root = crate::process::workspace_root();
        for path in [
            ENTRY.to_owned(),
            format!("{SOURCES}/tsconfig.json"),
            format!("{TESTS}/tsconfig.json"),
        ] {
            assert!(root.join(&path).is_file(), "{path} is missing");
        }
        // The hand-written loader and types are gone: the build makes both.
        assert!(!root.join("web/mat4lab.js").exists());
        assert!(!root.join("web/mat4lab.d.ts").exists());
    }
}
