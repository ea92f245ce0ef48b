//! `cargo xtask build`: wasm, bindings, and the static site in `dist/`.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{Context as _, bail};

use crate::{cargo, target_dir, workspace_root};

const WASM_TARGET: &str = "wasm32-unknown-unknown";
const PROFILE: &str = "wasm-release";
/// The base name of the wasm-bindgen output (`mat4lab_web.js`, `mat4lab_web_bg.wasm`).
const OUT_NAME: &str = "mat4lab_web";

/// One file of the built site and its sizes.
#[derive(Debug, Clone)]
pub struct FileSize {
    /// Path relative to `dist/`.
    pub name: String,
    /// Bytes on disk.
    pub raw: u64,
    /// Bytes gzip-compressed (level 9), what a server sends.
    pub gzip: u64,
}

/// Builds everything into `dist/` and returns the sizes of the wasm and JS files.
pub fn build() -> anyhow::Result<Vec<FileSize>> {
    let root = workspace_root();
    let dist = root.join("dist");
    ensure_wasm_target()?;

    let started = Instant::now();
    println!("xtask build: cargo build -p mat4lab-web --target {WASM_TARGET} --profile {PROFILE}");
    let status = Command::new(cargo())
        .current_dir(&root)
        .args([
            "build",
            "-p",
            "mat4lab-web",
            "--lib",
            "--target",
            WASM_TARGET,
            "--profile",
            PROFILE,
        ])
        .status()
        .context("running cargo build for wasm32")?;
    if !status.success() {
        bail!("cargo build of mat4lab-web for {WASM_TARGET} failed ({status})");
    }
    println!(
        "xtask build: wasm compiled in {:.1} s",
        started.elapsed().as_secs_f64()
    );

    let wasm = target_dir()
        .join(WASM_TARGET)
        .join(PROFILE)
        .join("mat4lab_web.wasm");
    if dist.exists() {
        std::fs::remove_dir_all(&dist).with_context(|| format!("removing {}", dist.display()))?;
    }
    std::fs::create_dir_all(&dist)?;

    let started = Instant::now();
    wasm_bindgen_cli_support::Bindgen::new()
        .input_path(&wasm)
        .out_name(OUT_NAME)
        .web(true)?
        .typescript(true)
        // Function names (~1.9 MB) only serve stack traces; the panic message
        // names the problem, and they would be a fifth of the download.
        .remove_name_section(true)
        .remove_producers_section(true)
        .generate(&dist)
        .with_context(|| format!("running wasm-bindgen on {}", wasm.display()))?;
    println!(
        "xtask build: wasm-bindgen in {:.1} s",
        started.elapsed().as_secs_f64()
    );

    copy_dir(&root.join("web"), &dist)?;
    std::fs::copy(root.join("index.html"), dist.join("index.html"))
        .context("copying index.html")?;

    let sizes = sizes(&dist)?;
    print_sizes(&sizes);
    Ok(sizes)
}

/// Adds the wasm32 target through rustup when it is missing.
fn ensure_wasm_target() -> anyhow::Result<()> {
    let installed = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output();
    match installed {
        Ok(out)
            if String::from_utf8_lossy(&out.stdout)
                .lines()
                .any(|l| l.trim() == WASM_TARGET) =>
        {
            Ok(())
        }
        Ok(_) => {
            println!("xtask build: rustup target add {WASM_TARGET}");
            let status = Command::new("rustup")
                .args(["target", "add", WASM_TARGET])
                .status()?;
            if !status.success() {
                bail!("`rustup target add {WASM_TARGET}` failed");
            }
            Ok(())
        }
        // Without rustup (a distro toolchain) the build below says what is missing.
        Err(_) => {
            println!(
                "xtask build: rustup not found; assuming the {WASM_TARGET} target is installed"
            );
            Ok(())
        }
    }
}

/// Copies the files of `from` (recursively) into `to`.
fn copy_dir(from: &Path, to: &Path) -> anyhow::Result<()> {
    for entry in std::fs::read_dir(from).with_context(|| format!("reading {}", from.display()))? {
        let entry = entry?;
        let target = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            std::fs::create_dir_all(&target)?;
            copy_dir(&entry.path(), &target)?;
        } else {
            std::fs::copy(entry.path(), &target)
                .with_context(|| format!("copying {}", entry.path().display()))?;
        }
    }
    Ok(())
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        if entry.file_type()?.is_dir() {
            files(&entry.path(), out)?;
        } else {
            out.push(entry.path());
        }
    }
    Ok(())
}

/// Raw and gzip sizes of every `.wasm` and `.js` file in `dist`.
pub fn sizes(dist: &Path) -> anyhow::Result<Vec<FileSize>> {
    let mut paths = Vec::new();
    files(dist, &mut paths)?;
    paths.sort();
    let mut out = Vec::new();
    for p in paths {
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or_default();
        if !matches!(ext, "wasm" | "js") {
            continue;
        }
        let bytes = std::fs::read(&p)?;
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
        gz.write_all(&bytes)?;
        let gzip = gz.finish()?.len() as u64;
        let name = p.strip_prefix(dist).unwrap_or(&p).display().to_string();
        out.push(FileSize {
            name,
            raw: bytes.len() as u64,
            gzip,
        });
    }
    Ok(out)
}

/// Prints a size table (bytes), with totals.
pub fn print_sizes(sizes: &[FileSize]) {
    println!("xtask build: dist/ sizes (bytes)");
    println!("  {:<28} {:>10} {:>10}", "file", "raw", "gzip");
    for s in sizes {
        println!("  {:<28} {:>10} {:>10}", s.name, s.raw, s.gzip);
    }
    let raw: u64 = sizes.iter().map(|s| s.raw).sum();
    let gzip: u64 = sizes.iter().map(|s| s.gzip).sum();
    println!("  {:<28} {:>10} {:>10}", "total (wasm + js)", raw, gzip);
}
