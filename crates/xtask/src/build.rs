//! `cargo xtask build`: the loader (see [`crate::loader`]), three wasm builds,
//! their bindings, and the static site in `dist/`.
//!
//! The widget ships as wasm files with the same features: a lean one with only
//! wgpu's WebGPU backend, and one with only its WebGL2 backend (wgpu-core, naga
//! and glow: about twice the bytes), both with wasm SIMD, and that WebGL2 one
//! again without SIMD (see [`VARIANTS`]). The loader (`web/src/build.ts`)
//! checks wasm SIMD and asks the browser for a WebGPU adapter once per page,
//! and fetches only the file it needs.
//!
//! A page downloads the loader, one glue module and one wasm: [`page_bytes`]
//! adds them up per path and [`check_budgets`] holds them to [`BUDGETS`].
//!
//! The glue and wasm files carry a hash of their bytes in their names
//! (`mat4lab_web_webgpu.3f9a1c2b.js`, `mat4lab_web_webgpu_bg.5d0e47aa.wasm`:
//! [`hashed_name`]), and the loader is rewritten to name them so
//! ([`name_hashed_files`]): a host can serve them as immutable. The loader
//! `mat4lab.js`, `embed.html` and its files keep their names (the entry points).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{Context as _, bail};

use crate::process::{cargo, target_dir, workspace_root};

const WASM_TARGET: &str = "wasm32-unknown-unknown";
const PROFILE: &str = "wasm-release";

/// One of the wasm builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Variant {
    /// The build's name in its files (`mat4lab_web_<name>.js`) and in the
    /// loader's choice: `webgpu`, `webgl2` or `webgl2_nosimd`.
    pub name: &'static str,
    /// The graphics backend it draws with, as `Widget::backend` spells it.
    pub backend: &'static str,
    /// The Cargo feature of the web crate that selects it.
    pub feature: &'static str,
    /// Extra rustc flags of this build (beyond `.cargo/config.toml`'s).
    pub rustflags: &'static [&'static str],
}

/// The wasm32 rustflags of `.cargo/config.toml`: a `RUSTFLAGS` given to cargo
/// replaces them, so a variant with flags of its own repeats them.
const CONFIG_RUSTFLAGS: [&str; 1] = ["--cfg=web_sys_unstable_apis"];

/// Wasm SIMD. egui's font rasterizer (vello_cpu on fearless_simd) then compiles
/// its SIMD128 code path alone instead of the scalar fallback, which is about
/// 2 MB of wasm, and rasterizes faster.
const SIMD: &[&str] = &["-Ctarget-feature=+simd128"];

/// The WebGPU-only build, then the WebGL2-only build, both with wasm SIMD, then
/// the WebGL2 build without it. The loader takes the first the browser can run:
/// every browser with WebGPU has wasm SIMD (Chrome 113+, Firefox 141+, Safari
/// 26), and so do most without it (Chrome 91+, Firefox 89+, Safari 16.4+); the
/// last build is for the rest, such as the iPads that stay on Safari 15.
pub const VARIANTS: [Variant; 3] = [
    Variant {
        name: "webgpu",
        backend: "webgpu",
        feature: "webgpu",
        rustflags: SIMD,
    },
    Variant {
        name: "webgl2",
        backend: "webgl2",
        feature: "webgl",
        rustflags: SIMD,
    },
    Variant {
        name: "webgl2_nosimd",
        backend: "webgl2",
        feature: "webgl",
        rustflags: &[],
    },
];

/// The graphics backends, once each (the browser tests and the bench run per backend).
pub const BACKENDS: [&str; 2] = ["webgpu", "webgl2"];

/// A wasm crate built the way the site's wasm is.
#[derive(Debug, Clone, Copy)]
pub struct WasmApp {
    /// The Cargo package.
    pub package: &'static str,
    /// The library's file stem (`mat4lab_web`): outputs are `<stem>_<backend>.js`
    /// and `<stem>_<backend>_bg.wasm`.
    pub stem: &'static str,
    /// Where its files go, relative to `dist/` (`""`: `dist/` itself).
    pub subdir: &'static str,
    /// Its own static files (a page, a loader), relative to the workspace root.
    pub web_dir: Option<&'static str>,
    /// Its loader (relative to `dist/<subdir>`) when the glue and wasm files get
    /// hashed names ([`hashed_name`]), which the build writes into the loader's
    /// literal URLs; `None`: they keep the plain names.
    pub hashed_loader: Option<&'static str>,
}

/// The widget.
pub const MAT4LAB: WasmApp = WasmApp {
    package: "mat4lab-web",
    stem: "mat4lab_web",
    subdir: "",
    web_dir: None,
    hashed_loader: Some("mat4lab.js"),
};

/// The bare egui app the benchmarks compare against (built by `cargo xtask bench`).
pub const BARE: WasmApp = WasmApp {
    package: "bare-egui",
    stem: "bare_egui",
    subdir: "bare",
    web_dir: Some("crates/bare-egui/web"),
    hashed_loader: None,
};

/// Gzip byte budgets per build (wasm + JS a page downloads), from issue #7
/// (what a class on school Wi-Fi can fetch for ten widgets without waiting),
/// as issue #30 set them: what each build needs plus room for the coming
/// features, which report the bytes they add.
pub const BUDGETS: [(&str, u64); 3] = [
    ("webgpu", 1_250_000),
    ("webgl2", 1_850_000),
    ("webgl2_nosimd", 2_100_000),
];

/// The budget of the build named `name`, if it has one.
fn budget_of(name: &str) -> Option<u64> {
    BUDGETS.iter().find(|(b, _)| *b == name).map(|&(_, b)| b)
}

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

/// What a page downloads on one build's path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PathBytes {
    /// The build's name (`"webgpu"`, `"webgl2"`, `"webgl2_nosimd"`), or another label.
    pub name: String,
    /// Its graphics backend (`"webgpu"` or `"webgl2"`).
    pub backend: &'static str,
    /// The gzip budget it is held to (its build's, see [`BUDGETS`]); `None`: none.
    pub budget: Option<u64>,
    /// The files counted (relative to `dist/`).
    pub files: Vec<String>,
    /// Their bytes on disk.
    pub raw: u64,
    /// Their bytes gzip-compressed.
    pub gzip: u64,
}

/// Builds the widget (both variants) and the site into `dist/`; returns the
/// sizes of its wasm and JS files.
pub fn build() -> anyhow::Result<Vec<FileSize>> {
    build_into(&workspace_root().join("dist"))
}

/// Builds the widget and the site into `dist` (emptied first).
pub fn build_into(dist: &Path) -> anyhow::Result<Vec<FileSize>> {
    let root = workspace_root();
    let dist = dist.to_path_buf();
    if dist.exists() {
        std::fs::remove_dir_all(&dist).with_context(|| format!("removing {}", dist.display()))?;
    }
    std::fs::create_dir_all(&dist)?;
    // The licenses, and the notices the Settings menu links to (beside the
    // loader). First: a license outside the allow-list fails in seconds (the
    // notices are cached on their inputs, so an unchanged tree takes no time).
    crate::notices::ship(&dist)?;
    // The loader next: a type error shows in seconds, not after the wasm builds.
    crate::loader::build(&root, &dist)?;
    build_app(&MAT4LAB, &dist)?;
    copy_dir(&root.join("web"), &dist, &[crate::loader::SOURCES])?;
    std::fs::copy(root.join("index.html"), dist.join("index.html"))
        .context("copying index.html")?;

    let sizes = sizes(&dist)?;
    print_sizes(&sizes);
    Ok(sizes)
}

/// Builds `app` for both variants into `dist/<subdir>` (with its static files).
pub fn build_app(app: &WasmApp, dist: &Path) -> anyhow::Result<()> {
    ensure_wasm_target()?;
    let out_dir = dist.join(app.subdir);
    std::fs::create_dir_all(&out_dir)?;
    // Profiling only: `MAT4LAB_WASM_NAMES=1` keeps the function names (so a
    // browser profile names Rust functions) and skips wasm-opt, which drops them.
    let keep_names = std::env::var_os("MAT4LAB_WASM_NAMES").is_some();
    remove_stale(app, &out_dir)?;
    let mut renames = Vec::new();
    for variant in VARIANTS {
        let wasm = compile(app, variant)?;
        let started = Instant::now();
        wasm_bindgen_cli_support::Bindgen::new()
            .input_path(&wasm)
            .out_name(&format!("{}_{}", app.stem, variant.name))
            .web(true)?
            .typescript(true)
            // Function names (~1.9 MB) only serve stack traces; the panic message
            // names the problem, and they would be a fifth of the download.
            .remove_name_section(!keep_names)
            .remove_producers_section(true)
            .generate(&out_dir)
            .with_context(|| format!("running wasm-bindgen on {}", wasm.display()))?;
        println!(
            "xtask build: wasm-bindgen ({}, {}) in {:.1} s",
            app.package,
            variant.name,
            started.elapsed().as_secs_f64()
        );
        let name = format!("{}_{}", app.stem, variant.name);
        if keep_names {
            println!("xtask build: MAT4LAB_WASM_NAMES is set: names kept, no wasm-opt");
        } else {
            optimize_wasm(&out_dir.join(format!("{name}_bg.wasm")))?;
        }
        minify_js(&out_dir.join(format!("{name}.js")))?;
        if app.hashed_loader.is_some() {
            for plain in [format!("{name}.js"), format!("{name}_bg.wasm")] {
                let bytes = std::fs::read(out_dir.join(&plain))
                    .with_context(|| format!("reading {plain}"))?;
                let hashed = hashed_name(&plain, &bytes);
                std::fs::rename(out_dir.join(&plain), out_dir.join(&hashed))
                    .with_context(|| format!("renaming {plain} to {hashed}"))?;
                renames.push((plain, hashed));
            }
        }
    }
    if let Some(web) = app.web_dir {
        copy_dir(&workspace_root().join(web), &out_dir, &[])?;
    }
    if let Some(loader) = app.hashed_loader {
        let path = out_dir.join(loader);
        let js = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {} (built first)", path.display()))?;
        std::fs::write(&path, name_hashed_files(&js, &renames)?)?;
        println!(
            "xtask build: {loader} names {}",
            renames
                .iter()
                .map(|(_, h)| h.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}

/// The hex digits of the content hash in a file's name.
pub const HASH_LEN: usize = 8;

/// The content hash of `bytes` as it goes into a file name: CRC-32, 8 lower-case
/// hex digits (tests/cache.test.mjs checks every name against its bytes).
pub fn content_hash(bytes: &[u8]) -> String {
    format!("{:08x}", crc32fast::hash(bytes))
}

/// `plain` (`mat4lab_web_webgpu.js`) with the hash of `bytes` before its
/// extension: `mat4lab_web_webgpu.3f9a1c2b.js`.
pub fn hashed_name(plain: &str, bytes: &[u8]) -> String {
    let (stem, ext) = plain.rsplit_once('.').unwrap_or((plain, ""));
    format!("{stem}.{}.{ext}", content_hash(bytes))
}

/// The plain name and the hash of a hashed name (`a.3f9a1c2b.js` gives
/// `("a.js", "3f9a1c2b")`), or `None` for a name without a hash.
pub fn unhashed_name(name: &str) -> Option<(String, &str)> {
    let (rest, ext) = name.rsplit_once('.')?;
    let (stem, hash) = rest.rsplit_once('.')?;
    let is_hash = hash.len() == HASH_LEN
        && hash
            .bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b));
    (is_hash && !stem.is_empty()).then(|| (format!("{stem}.{ext}"), hash))
}

/// The loader `js` (as esbuild bundled it) with each literal `"./<plain>"` of
/// `renames` (plain, hashed) replaced by `"./<hashed>"`: the URLs stay literal,
/// so a bundler such as Vite still finds and copies the files. Each must occur
/// exactly once (`FILES` in web/src/build.ts), or the loader is left unwritten.
pub fn name_hashed_files(js: &str, renames: &[(String, String)]) -> anyhow::Result<String> {
    let mut out = js.to_owned();
    for (plain, hashed) in renames {
        let literal = format!("\"./{plain}\"");
        let n = out.matches(&literal).count();
        if n != 1 {
            bail!(
                "the loader names {literal} {n} times, not once (web/src/build.ts's FILES \
                 must give each file as a literal new URL(\"./name\", import.meta.url))"
            );
        }
        out = out.replacen(&literal, &format!("\"./{hashed}\""), 1);
    }
    Ok(out)
}

/// Removes `app`'s glue and wasm files from `out_dir`, hashed or not: a rebuild
/// into a folder that has them (`dist/bare/`) leaves no old copy behind.
fn remove_stale(app: &WasmApp, out_dir: &Path) -> anyhow::Result<()> {
    let plain: Vec<String> = VARIANTS
        .iter()
        .flat_map(|v| {
            let name = format!("{}_{}", app.stem, v.name);
            [format!("{name}.js"), format!("{name}_bg.wasm")]
        })
        .collect();
    let mut paths = Vec::new();
    files(out_dir, &mut paths)?;
    for p in paths {
        if p.parent() != Some(out_dir) {
            continue;
        }
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        let stale = plain
            .iter()
            .any(|f| name == f.as_str() || unhashed_name(name).is_some_and(|(u, _)| &u == f));
        if stale {
            std::fs::remove_file(&p).with_context(|| format!("removing {}", p.display()))?;
        }
    }
    Ok(())
}

/// Compiles one variant of `app`; returns its wasm, kept under a name of its own.
fn compile(app: &WasmApp, variant: Variant) -> anyhow::Result<PathBuf> {
    let out = target_dir().join(WASM_TARGET).join(PROFILE);
    let lib = format!("{}.wasm", app.stem);
    // Both variants link to the same file name (a cdylib has no hash in it), so
    // cargo could take the other variant's file as this one's up-to-date output.
    // Without it, cargo relinks; the dependencies of each variant stay cached.
    for stale in [out.join(&lib), out.join("deps").join(&lib)] {
        if stale.exists() {
            std::fs::remove_file(&stale)
                .with_context(|| format!("removing {}", stale.display()))?;
        }
    }
    let started = Instant::now();
    let args = [
        "build",
        "-p",
        app.package,
        "--lib",
        "--target",
        WASM_TARGET,
        "--profile",
        PROFILE,
        "--no-default-features",
        "--features",
        variant.feature,
    ];
    let mut command = Command::new(cargo());
    command.current_dir(workspace_root()).args(args);
    if !variant.rustflags.is_empty() {
        let flags: Vec<&str> = CONFIG_RUSTFLAGS
            .iter()
            .chain(variant.rustflags)
            .copied()
            .collect();
        println!("xtask build: RUSTFLAGS=\"{}\"", flags.join(" "));
        command.env("RUSTFLAGS", flags.join(" "));
    }
    println!("xtask build: cargo {}", args.join(" "));
    crate::process::compile_step(&mut command).with_context(|| {
        format!(
            "cargo build of {} ({}) for {WASM_TARGET}",
            app.package, variant.name
        )
    })?;
    println!(
        "xtask build: {} ({}) compiled in {:.1} s",
        app.package,
        variant.name,
        started.elapsed().as_secs_f64()
    );
    let kept = out.join(format!("{}_{}.wasm", app.stem, variant.name));
    std::fs::copy(out.join(&lib), &kept)
        .with_context(|| format!("copying {lib} to {}", kept.display()))?;
    Ok(kept)
}

/// `wasm-opt -O1` (binaryen 132) in place. -O1 is the level that pays here:
/// -Os and -Oz take minutes on two cores and come out larger once gzipped
/// (measured: BENCHMARKS.md, size levers).
fn optimize_wasm(wasm: &Path) -> anyhow::Result<()> {
    let started = Instant::now();
    let before = std::fs::metadata(wasm)?.len();
    let optimized = wasm.with_extension("opt.wasm");
    let status = Command::new(crate::process::npm_tools()?.join("wasm-opt"))
        .arg("-O1")
        // The features rustc's wasm32 target emits (and SIMD for the WebGPU build).
        .args([
            "--enable-bulk-memory",
            "--enable-nontrapping-float-to-int",
            "--enable-sign-ext",
            "--enable-mutable-globals",
            "--enable-reference-types",
            "--enable-multivalue",
            "--enable-simd",
        ])
        .arg(wasm)
        .arg("-o")
        .arg(&optimized)
        .status()
        .context("running wasm-opt")?;
    if !status.success() {
        bail!("wasm-opt -O1 failed on {} ({status})", wasm.display());
    }
    std::fs::rename(&optimized, wasm)?;
    println!(
        "xtask build: wasm-opt -O1 {}: {before} -> {} B in {:.1} s",
        wasm.display(),
        std::fs::metadata(wasm)?.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Minifies an ES module (wasm-bindgen's glue) in place with esbuild, as the
/// loader is: no bundling, no syntax lowered.
fn minify_js(js: &Path) -> anyhow::Result<()> {
    let before = std::fs::metadata(js)
        .with_context(|| format!("reading {}", js.display()))?
        .len();
    let status = Command::new(crate::process::npm_tools()?.join("esbuild"))
        .arg(js)
        .args([
            "--minify",
            "--format=esm",
            "--charset=utf8",
            "--log-level=warning",
        ])
        .arg("--allow-overwrite")
        .arg(format!("--outfile={}", js.display()))
        .status()
        .context("running esbuild")?;
    if !status.success() {
        bail!("esbuild failed on {} ({status})", js.display());
    }
    println!(
        "xtask build: esbuild --minify {}: {before} -> {} B",
        js.display(),
        std::fs::metadata(js)?.len()
    );
    Ok(())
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

/// Copies the files of `from` (recursively) into `to`, but for the folders
/// `skip` (relative to the workspace root: sources that the build compiles).
fn copy_dir(from: &Path, to: &Path, skip: &[&str]) -> anyhow::Result<()> {
    for entry in std::fs::read_dir(from).with_context(|| format!("reading {}", from.display()))? {
        let entry = entry?;
        let target = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            if skip
                .iter()
                .any(|s| entry.path() == workspace_root().join(s))
            {
                continue;
            }
            std::fs::create_dir_all(&target)?;
            copy_dir(&entry.path(), &target, skip)?;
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

/// Bytes of `data` gzip-compressed at level 9.
pub fn gzip_len(data: &[u8]) -> anyhow::Result<u64> {
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    gz.write_all(data)?;
    Ok(gz.finish()?.len() as u64)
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
        let name = p
            .strip_prefix(dist)
            .unwrap_or(&p)
            .to_string_lossy()
            .replace('\\', "/");
        out.push(FileSize {
            name,
            raw: bytes.len() as u64,
            gzip: gzip_len(&bytes)?,
        });
    }
    Ok(out)
}

/// The files a page downloads on variant `backend`'s path for `app` (the
/// variant's name): the loader (`loader`, relative to `dist/`), then the glue
/// module and the wasm of that variant, under their hashed names where `built`
/// (the files of `dist/`, relative to it) has them so.
pub fn path_files(app: &WasmApp, loader: &str, backend: &str, built: &[FileSize]) -> Vec<String> {
    let prefix = if app.subdir.is_empty() {
        String::new()
    } else {
        format!("{}/", app.subdir)
    };
    let named = |plain: String| {
        built
            .iter()
            .map(|f| f.name.as_str())
            .find(|n| {
                n.strip_prefix(&prefix)
                    .and_then(unhashed_name)
                    .is_some_and(|(u, _)| u == plain)
            })
            .map_or_else(|| format!("{prefix}{plain}"), str::to_owned)
    };
    vec![
        loader.to_owned(),
        named(format!("{}_{backend}.js", app.stem)),
        named(format!("{}_{backend}_bg.wasm", app.stem)),
    ]
}

/// The bytes of the widget's paths (loader `mat4lab.js` + glue + wasm).
pub fn page_bytes(sizes: &[FileSize]) -> anyhow::Result<Vec<PathBytes>> {
    VARIANTS
        .iter()
        .map(|v| {
            let files = path_files(&MAT4LAB, "mat4lab.js", v.name, sizes);
            path_bytes(sizes, files, v)
        })
        .collect()
}

/// Sums the sizes of `files` (every one must have been built).
pub fn path_bytes(
    sizes: &[FileSize],
    files: Vec<String>,
    variant: &Variant,
) -> anyhow::Result<PathBytes> {
    let (mut raw, mut gzip) = (0, 0);
    for f in &files {
        let Some(s) = sizes.iter().find(|s| &s.name == f) else {
            bail!("{f} is missing from dist/ (was the build complete?)");
        };
        raw += s.raw;
        gzip += s.gzip;
    }
    Ok(PathBytes {
        name: variant.name.to_owned(),
        backend: variant.backend,
        budget: budget_of(variant.name),
        files,
        raw,
        gzip,
    })
}

/// Checks every path against its budget; the error lists each one over budget.
/// Every build of [`BUDGETS`] must have a path.
pub fn check_budgets(paths: &[PathBytes]) -> anyhow::Result<String> {
    for (name, _) in BUDGETS {
        if !paths.iter().any(|p| p.name == name && p.budget.is_some()) {
            bail!("no {name} path was measured");
        }
    }
    let mut notes = Vec::new();
    let mut over = Vec::new();
    for p in paths {
        let Some(budget) = p.budget else { continue };
        let line = format!(
            "{}: {} B gzip of {budget} B ({:.0} %)",
            p.name,
            p.gzip,
            100.0 * p.gzip as f64 / budget as f64
        );
        if p.gzip > budget {
            over.push(format!(
                "{line}, over by {} B ({})",
                p.gzip - budget,
                p.files.join(" + ")
            ));
        }
        notes.push(line);
    }
    if !over.is_empty() {
        bail!("over the byte budget: {}", over.join("; "));
    }
    Ok(notes.join(", "))
}

/// Prints a size table (bytes), with the total of each path.
pub fn print_sizes(sizes: &[FileSize]) {
    println!("xtask build: dist/ sizes (bytes)");
    println!("  {:<42} {:>10} {:>10}", "file", "raw", "gzip");
    for s in sizes {
        println!("  {:<42} {:>10} {:>10}", s.name, s.raw, s.gzip);
    }
    if let Ok(paths) = page_bytes(sizes) {
        for p in paths {
            let label = format!("{} path (loader+glue+wasm)", p.name);
            println!("  {label:<42} {:>10} {:>10}", p.raw, p.gzip);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn size(name: &str, gzip: u64) -> FileSize {
        FileSize {
            name: name.to_owned(),
            raw: gzip * 3,
            gzip,
        }
    }

    #[test]
    fn each_path_counts_the_loader_its_glue_and_its_wasm() {
        let sizes = [
            size("mat4lab.js", 3_000),
            size("mat4lab_web_webgpu.0123abcd.js", 20_000),
            size("mat4lab_web_webgpu_bg.4567cdef.wasm", 1_000_000),
            size("mat4lab_web_webgl2.0123abcd.js", 25_000),
            size("mat4lab_web_webgl2_bg.4567cdef.wasm", 1_800_000),
            size("mat4lab_web_webgl2_nosimd.0123abcd.js", 25_000),
            size("mat4lab_web_webgl2_nosimd_bg.4567cdef.wasm", 2_000_000),
            size("demo.js", 500),
        ];
        let paths = page_bytes(&sizes).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(paths[0].gzip, 1_023_000);
        assert_eq!(paths[1].gzip, 1_828_000);
        assert_eq!(paths[2].gzip, 2_028_000);
        assert!(check_budgets(&paths).is_ok());
    }

    #[test]
    fn a_path_over_budget_fails_and_says_by_how_much() {
        let sizes = [
            size("mat4lab.js", 3_000),
            size("mat4lab_web_webgpu.0123abcd.js", 20_000),
            size("mat4lab_web_webgpu_bg.4567cdef.wasm", 1_250_000),
            size("mat4lab_web_webgl2.0123abcd.js", 25_000),
            size("mat4lab_web_webgl2_bg.4567cdef.wasm", 1_800_000),
            size("mat4lab_web_webgl2_nosimd.0123abcd.js", 25_000),
            size("mat4lab_web_webgl2_nosimd_bg.4567cdef.wasm", 2_100_000),
        ];
        let paths = page_bytes(&sizes).unwrap_or_else(|e| panic!("{e}"));
        let err = check_budgets(&paths).err().map(|e| e.to_string());
        assert!(
            err.as_deref().is_some_and(|e| e.contains("webgpu")
                && e.contains("over by 23000 B")
                && e.contains("webgl2_nosimd")
                && e.contains("over by 28000 B")
                && !e.contains("webgl2: ")),
            "{err:?}"
        );
    }

    #[test]
    fn every_build_has_its_budget() {
        let budgeted: Vec<&str> = BUDGETS.iter().map(|(b, _)| *b).collect();
        let builds: Vec<&str> = VARIANTS.iter().map(|v| v.name).collect();
        assert_eq!(budgeted, builds);
        for v in VARIANTS {
            assert!(budget_of(v.name).is_some(), "{} has no budget", v.name);
        }
    }

    #[test]
    fn the_repeated_rustflags_are_those_of_the_cargo_config() {
        let config = std::fs::read_to_string(workspace_root().join(".cargo/config.toml"))
            .unwrap_or_else(|e| panic!("{e}"));
        for flag in CONFIG_RUSTFLAGS {
            assert!(
                config.contains(&format!("\"{flag}\"")),
                "{flag} left .cargo/config.toml"
            );
        }
    }

    #[test]
    fn a_missing_file_is_an_error() {
        assert!(page_bytes(&[size("mat4lab.js", 1)]).is_err());
    }

    #[test]
    fn a_path_counts_the_hashed_files_of_its_own_build() {
        let sizes = [
            size("mat4lab.js", 3_000),
            size("mat4lab_web_webgl2_nosimd.0123abcd.js", 20_000),
            size("mat4lab_web_webgl2.89abcdef.js", 20_000),
            size("mat4lab_web_webgl2_bg.01234567.wasm", 20_000),
        ];
        assert_eq!(
            path_files(&MAT4LAB, "mat4lab.js", "webgl2", &sizes),
            [
                "mat4lab.js",
                "mat4lab_web_webgl2.89abcdef.js",
                "mat4lab_web_webgl2_bg.01234567.wasm"
            ]
        );
        // Without a hashed file the plain name, which path_bytes() finds missing.
        assert_eq!(
            path_files(&MAT4LAB, "mat4lab.js", "webgpu", &sizes)[2],
            "mat4lab_web_webgpu_bg.wasm"
        );
    }

    #[test]
    fn a_hashed_name_carries_the_hash_of_the_bytes() {
        // CRC-32 of "123456789", the check value of the standard.
        assert_eq!(content_hash(b"123456789"), "cbf43926");
        assert_eq!(content_hash(b""), "00000000");
        let name = hashed_name("mat4lab_web_webgpu_bg.wasm", b"123456789");
        assert_eq!(name, "mat4lab_web_webgpu_bg.cbf43926.wasm");
        assert_eq!(
            unhashed_name(&name),
            Some(("mat4lab_web_webgpu_bg.wasm".to_owned(), "cbf43926"))
        );
        for plain in [
            "mat4lab_web_webgpu.js",
            "mat4lab.js",
            "mat4lab_web_webgpu_bg.wasm.d.ts",
            "a.CBF43926.js",
            "a.cbf4392.js",
            ".cbf43926.js",
        ] {
            assert_eq!(unhashed_name(plain), None, "{plain}");
        }
    }

    #[test]
    fn the_loader_is_rewritten_to_name_the_hashed_files() {
        let js = r#"const F={webgpu:{glue:new URL("./mat4lab_web_webgpu.js",import.meta.url),wasm:new URL("./mat4lab_web_webgpu_bg.wasm",import.meta.url)}};"#;
        let renames = [
            (
                "mat4lab_web_webgpu.js".to_owned(),
                "mat4lab_web_webgpu.0123abcd.js".to_owned(),
            ),
            (
                "mat4lab_web_webgpu_bg.wasm".to_owned(),
                "mat4lab_web_webgpu_bg.4567cdef.wasm".to_owned(),
            ),
        ];
        let out = name_hashed_files(js, &renames).unwrap_or_else(|e| panic!("{e:#}"));
        assert!(out.contains(r#"new URL("./mat4lab_web_webgpu.0123abcd.js",import.meta.url)"#));
        assert!(
            out.contains(r#"new URL("./mat4lab_web_webgpu_bg.4567cdef.wasm",import.meta.url)"#)
        );
        assert!(!out.contains("webgpu.js"), "{out}");
        // A name the loader does not give as a literal (or gives twice) is an error.
        let missing = [("mat4lab_web_webgl2.js".to_owned(), "x".to_owned())];
        assert!(name_hashed_files(js, &missing).is_err());
        let twice = format!("{js}{js}");
        assert!(name_hashed_files(&twice, &renames).is_err());
    }

    #[test]
    fn a_rebuild_removes_the_old_glue_and_wasm() {
        let dir = target_dir().join("build-test-stale");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        let stale = [
            "mat4lab_web_webgpu.js",
            "mat4lab_web_webgpu_bg.wasm",
            "mat4lab_web_webgl2_nosimd.0123abcd.js",
            "mat4lab_web_webgl2_bg.4567cdef.wasm",
        ];
        let kept = [
            "mat4lab.js",
            "embed.js",
            "bare_egui_webgpu.js",
            "mat4lab_web_webgpu.d.ts",
        ];
        for f in stale.iter().chain(&kept) {
            std::fs::write(dir.join(f), "x").unwrap_or_else(|e| panic!("{e}"));
        }
        remove_stale(&MAT4LAB, &dir).unwrap_or_else(|e| panic!("{e:#}"));
        for f in stale {
            assert!(!dir.join(f).exists(), "{f} is left");
        }
        for f in kept {
            assert!(dir.join(f).exists(), "{f} is gone");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_bare_app_lives_in_its_own_folder() {
        assert_eq!(
            path_files(&BARE, "bare/bare.js", "webgl2", &[]),
            [
                "bare/bare.js",
                "bare/bare_egui_webgl2.js",
                "bare/bare_egui_webgl2_bg.wasm"
            ]
        );
    }
}
