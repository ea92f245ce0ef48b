//! `cargo xtask package`: the widget as an npm package and as a zip, in
//! `dist-pkg/`, from a complete `dist/`.
//!
//! - `mat4lab-<version>.tgz`, made by `npm pack` from a staged folder
//!   (`target/package/mat4lab/`) holding [`FIXED`] and the builds' glue and
//!   wasm under their hashed names ([`build_files`]), a `README.md` for
//!   authors (the first part of `docs/authoring.md`) and `package.json`
//!   ([`package_json`]);
//! - `mat4lab-<version>.zip`: the same files under `mat4lab/`, for a plain
//!   page's `<script type="module" src="mat4lab/mat4lab.js">`.
//!
//! One version: the workspace's (every crate has `version.workspace = true`).
//! The command refuses, naming the cause, when a crate's version differs, when
//! `CHANGELOG.md`'s first heading names another, when the loader's `version`
//! export names another ([`loader_version`]), when a license or notice file
//! is missing from `dist/`, or when a page path is over its byte budget
//! ([`crate::build::check_budgets`]). Both archives are read back and their
//! file lists and `package.json` checked before it succeeds.

use std::io::{Read as _, Write as _};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use anyhow::{Context as _, anyhow, bail};

use crate::process::{target_dir, workspace_root};

/// Where the archives go, relative to the workspace root.
pub const OUT_DIR: &str = "dist-pkg";

/// The package's name on npm and its top folder in the zip.
pub const NAME: &str = "mat4lab";

/// The licenses and notices: the package is refused without them.
pub const LEGAL: [&str; 3] = ["LICENSE-MIT", "LICENSE-APACHE", "THIRD-PARTY-NOTICES.html"];

/// The files of `dist/` the package ships under fixed names: the loader and
/// its types, `embed.html` with its style, script and icon, and [`LEGAL`]. With
/// them go the three builds (glue and wasm, found beside the loader at run
/// time), whose names carry their hash ([`build_files`]). Not the demo pages.
pub const FIXED: [&str; 9] = [
    "mat4lab.js",
    "mat4lab.d.ts",
    "embed.html",
    "embed.css",
    "embed.js",
    "favicon.svg",
    "LICENSE-MIT",
    "LICENSE-APACHE",
    "THIRD-PARTY-NOTICES.html",
];

/// The files the package adds to the shipped ones.
pub const WRITTEN: [&str; 2] = ["README.md", "package.json"];

/// The line of `docs/authoring.md` that ends the part shipped as the package's
/// `README.md`.
pub const README_END: &str = "<!-- end of the package README -->";

/// What [`package`] made.
#[derive(Debug, Clone)]
pub struct Packaged {
    /// The workspace version, the package's.
    pub version: String,
    /// `dist-pkg/mat4lab-<version>.tgz`.
    pub tgz: PathBuf,
    /// `dist-pkg/mat4lab-<version>.zip`.
    pub zip: PathBuf,
    /// Each file of the package (relative to its root) and its bytes, sorted.
    pub files: Vec<(String, u64)>,
}

/// `cargo xtask package [--no-build]`: builds `dist/` (unless `--no-build`,
/// which takes the `dist/` there is), then packages it.
pub fn package_command(args: &[String]) -> anyhow::Result<ExitCode> {
    let mut build = true;
    for arg in args {
        match arg.as_str() {
            "--no-build" => build = false,
            other => bail!("unknown argument '{other}' (usage: cargo xtask package [--no-build])"),
        }
    }
    let root = workspace_root();
    if build {
        crate::build::build()?;
    }
    let p = package(&root, &root.join("dist"), &root.join(OUT_DIR))?;
    println!("{}", summary(&p)?);
    Ok(ExitCode::SUCCESS)
}

/// A table of the package's files and the archives' sizes.
pub fn summary(p: &Packaged) -> anyhow::Result<String> {
    let mut s = format!("xtask package: mat4lab {} (bytes)\n", p.version);
    for (name, bytes) in &p.files {
        s.push_str(&format!("  {name:<44} {bytes:>10}\n"));
    }
    for archive in [&p.tgz, &p.zip] {
        let bytes = std::fs::metadata(archive)
            .with_context(|| format!("reading {}", archive.display()))?
            .len();
        s.push_str(&format!("  {:<44} {bytes:>10}\n", archive.display()));
    }
    Ok(s)
}

/// Every file of the package, sorted: `shipped` (what [`check_dist`] found)
/// and [`WRITTEN`].
pub fn expected_files(shipped: &[String]) -> Vec<String> {
    let mut files: Vec<String> = shipped
        .iter()
        .cloned()
        .chain(WRITTEN.iter().map(|f| (*f).to_owned()))
        .collect();
    files.sort();
    files
}

/// The glue and wasm of every build in `dist`, under their hashed names
/// (`mat4lab_web_webgpu.3f9a1c2b.js`, see [`crate::build::hashed_name`]): one
/// each, or an error naming the missing ones (and any with two copies).
pub fn build_files(dist: &Path) -> anyhow::Result<Vec<String>> {
    let mut names: Vec<String> = std::fs::read_dir(dist)
        .with_context(|| format!("reading {}", dist.display()))?
        .filter_map(Result::ok)
        .filter_map(|e| e.file_name().to_str().map(str::to_owned))
        .collect();
    names.sort();
    let (mut found, mut missing) = (Vec::new(), Vec::new());
    for v in crate::build::VARIANTS {
        let stem = format!("{}_{}", crate::build::MAT4LAB.stem, v.name);
        for plain in [format!("{stem}.js"), format!("{stem}_bg.wasm")] {
            let copies: Vec<&String> = names
                .iter()
                .filter(|n| crate::build::unhashed_name(n).is_some_and(|(u, _)| u == plain))
                .collect();
            match copies.as_slice() {
                [one] => found.push((*one).clone()),
                [] => missing.push(match plain.rsplit_once('.') {
                    Some((stem, ext)) => format!("{stem}.<hash>.{ext}"),
                    None => plain.clone(),
                }),
                more => bail!(
                    "{} has {} copies of {plain}: {more:?} (cargo xtask build removes old ones)",
                    dist.display(),
                    more.len()
                ),
            }
        }
    }
    if !missing.is_empty() {
        bail!(
            "{} missing from {} (was `cargo xtask build` complete?)",
            missing.join(", "),
            dist.display()
        );
    }
    Ok(found)
}

/// The string the loader's `export const version` is (`web/src/version.ts`,
/// which esbuild's `--define` fills in), read from esbuild's bundle: the name
/// exported `as version`, and the string it is bound to.
pub fn loader_version(js: &str) -> Option<String> {
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '$';
    let at = js.match_indices(" as version").map(|(i, _)| i).find(|&i| {
        js[i + " as version".len()..]
            .chars()
            .next()
            .is_some_and(|c| c == ',' || c == '}')
    })?;
    let before = &js[..at];
    let start = before
        .char_indices()
        .rev()
        .find(|&(_, c)| !ident(c))
        .map_or(0, |(i, c)| i + c.len_utf8());
    let name = &before[start..];
    if name.is_empty() {
        return None;
    }
    let binding = format!("{name}=\"");
    let mut from = 0;
    while let Some(i) = js[from..].find(&binding) {
        let i = from + i;
        let head = js[..i].chars().next_back();
        if !head.is_some_and(ident) {
            let value = &js[i + binding.len()..];
            return value.find('"').map(|end| value[..end].to_owned());
        }
        from = i + binding.len();
    }
    None
}

/// Checks that the loader in `dist` exports `version` and names every file
/// of `builds` (hashed) by a literal URL.
pub fn check_loader(dist: &Path, version: &str, builds: &[String]) -> anyhow::Result<()> {
    let js = std::fs::read_to_string(dist.join("mat4lab.js"))
        .with_context(|| format!("reading {}/mat4lab.js", dist.display()))?;
    match loader_version(&js) {
        Some(v) if v == version => {}
        Some(v) => bail!(
            "versions disagree: the workspace is {version} but the loader's `version` is '{v}' \
             (rebuild: cargo xtask build)"
        ),
        None => bail!("the loader exports no `version` (web/src/version.ts)"),
    }
    let unnamed: Vec<&String> = builds
        .iter()
        .filter(|f| !js.contains(&format!("\"./{f}\"")))
        .collect();
    if !unnamed.is_empty() {
        bail!("the loader does not name {unnamed:?} (rebuild: cargo xtask build)");
    }
    Ok(())
}

/// Packages `dist` into `out` (see the module's docs); `root` is the workspace.
pub fn package(root: &Path, dist: &Path, out: &Path) -> anyhow::Result<Packaged> {
    let version = workspace_version(root)?;
    let changelog = std::fs::read_to_string(root.join("CHANGELOG.md"))
        .context("reading CHANGELOG.md (its first heading names the version)")?;
    check_changelog(&changelog, &version)?;
    let shipped = check_dist(dist)?;
    check_loader(dist, &version, &shipped[FIXED.len()..])?;
    let sizes = crate::build::sizes(dist)?;
    crate::build::check_budgets(&crate::build::page_bytes(&sizes)?)
        .context("refusing to package")?;

    let stage = target_dir().join("package").join(NAME);
    if stage.exists() {
        std::fs::remove_dir_all(&stage).with_context(|| format!("removing {}", stage.display()))?;
    }
    std::fs::create_dir_all(&stage)?;
    for f in &shipped {
        std::fs::copy(dist.join(f), stage.join(f)).with_context(|| format!("staging {f}"))?;
    }
    let authoring = std::fs::read_to_string(root.join("docs/authoring.md"))
        .context("reading docs/authoring.md (its first part is the package's README)")?;
    std::fs::write(stage.join("README.md"), author_readme(&authoring)?)?;
    std::fs::write(
        stage.join("package.json"),
        package_json(&version, &shipped)?,
    )?;

    std::fs::create_dir_all(out)?;
    let tgz = out.join(format!("{NAME}-{version}.tgz"));
    let zip = out.join(format!("{NAME}-{version}.zip"));
    for old in [&tgz, &zip] {
        if old.exists() {
            std::fs::remove_file(old).with_context(|| format!("removing {}", old.display()))?;
        }
    }
    npm_pack(&stage, out, &tgz)?;
    let expected = expected_files(&shipped);
    write_zip(&stage, &expected, &zip)?;

    // Read both back: what an author gets, not what was meant.
    let from_tgz = tgz_files(&std::fs::read(&tgz)?)?;
    let files = check_archive("the tgz", &from_tgz, "package/", &expected, &version)?;
    let from_zip = zip_files(&zip)?;
    let zip_sizes = check_archive(
        "the zip",
        &from_zip,
        &format!("{NAME}/"),
        &expected,
        &version,
    )?;
    if zip_sizes != files {
        bail!("the zip's files differ from the tgz's: {zip_sizes:?} vs {files:?}");
    }
    Ok(Packaged {
        version,
        tgz,
        zip,
        files,
    })
}

/// The version of the workspace's crates: one for all, or an error naming those
/// that differ.
pub fn workspace_version(root: &Path) -> anyhow::Result<String> {
    let out = Command::new(crate::process::cargo())
        .current_dir(root)
        .args([
            "metadata",
            "--no-deps",
            "--format-version",
            "1",
            "--offline",
        ])
        .output()
        .context("running cargo metadata")?;
    if !out.status.success() {
        bail!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let meta: serde_json::Value =
        serde_json::from_slice(&out.stdout).context("reading cargo metadata's JSON")?;
    let crates: Vec<(String, String)> = meta["packages"]
        .as_array()
        .ok_or_else(|| anyhow!("cargo metadata lists no packages"))?
        .iter()
        .map(|p| {
            (
                p["name"].as_str().unwrap_or_default().to_owned(),
                p["version"].as_str().unwrap_or_default().to_owned(),
            )
        })
        .collect();
    one_version(&crates)
}

/// The version of `mat4lab-web` (the crate that ships), if every crate of
/// `crates` (name, version) has it.
pub fn one_version(crates: &[(String, String)]) -> anyhow::Result<String> {
    let Some((_, version)) = crates.iter().find(|(n, _)| n == "mat4lab-web") else {
        bail!("mat4lab-web is not a workspace member");
    };
    let others: Vec<String> = crates
        .iter()
        .filter(|(_, v)| v != version)
        .map(|(n, v)| format!("{n} {v}"))
        .collect();
    if !others.is_empty() {
        bail!(
            "versions disagree: mat4lab-web is {version} but {} (give every crate \
             `version.workspace = true`)",
            others.join(", ")
        );
    }
    Ok(version.clone())
}

/// Checks that the first heading of `changelog` names `version`.
pub fn check_changelog(changelog: &str, version: &str) -> anyhow::Result<()> {
    // The document's title (`# Changelog`) is not a release.
    let Some(heading) = changelog
        .lines()
        .find(|l| l.starts_with("## "))
        .map(str::trim)
    else {
        bail!("CHANGELOG.md has no release heading (`## {version}`)");
    };
    let named = heading
        .trim_start_matches('#')
        .split_whitespace()
        .next()
        .unwrap_or_default()
        .trim_start_matches('v');
    if named != version {
        bail!(
            "versions disagree: the workspace is {version} but CHANGELOG.md's first \
             release heading is '{heading}' (add a `## {version}` section on top)"
        );
    }
    Ok(())
}

/// Checks that `dist` has every file of [`FIXED`], [`LEGAL`] named first, and
/// the builds' files ([`build_files`]); returns the files to ship, [`FIXED`]
/// first.
pub fn check_dist(dist: &Path) -> anyhow::Result<Vec<String>> {
    let legal: Vec<&str> = LEGAL
        .iter()
        .copied()
        .filter(|f| !dist.join(f).is_file())
        .collect();
    if !legal.is_empty() {
        bail!(
            "refusing to package without the licenses and notices: {} missing from {} \
             (cargo xtask build writes them)",
            legal.join(", "),
            dist.display()
        );
    }
    let missing: Vec<&str> = FIXED
        .iter()
        .copied()
        .filter(|f| !dist.join(f).is_file())
        .collect();
    if !missing.is_empty() {
        bail!(
            "{} missing from {} (was `cargo xtask build` complete?)",
            missing.join(", "),
            dist.display()
        );
    }
    let mut shipped: Vec<String> = FIXED.iter().map(|f| (*f).to_owned()).collect();
    shipped.extend(build_files(dist)?);
    Ok(shipped)
}

/// The part of `docs/authoring.md` before [`README_END`].
pub fn author_readme(authoring: &str) -> anyhow::Result<String> {
    let Some((head, _)) = authoring.split_once(README_END) else {
        bail!("docs/authoring.md lacks the line `{README_END}` that ends the package README");
    };
    Ok(format!("{}\n", head.trim_end()))
}

/// The package's `package.json`: ES module, the loader and its types as `.`,
/// `embed.html`, no dependencies; `files` lists what ships. Written by hand:
/// the order of the conditions in `exports` matters (`types` first, for
/// TypeScript), and serde_json's maps are sorted. `shipped`: the files of `dist/`.
pub fn package_json(version: &str, shipped: &[String]) -> anyhow::Result<String> {
    let q = |s: &str| serde_json::to_string(s);
    let mut files: Vec<String> = Vec::new();
    for f in shipped.iter().map(String::as_str).chain(["README.md"]) {
        files.push(format!("    {}", q(f)?));
    }
    Ok(format!(
        r#"{{
  "name": {name},
  "version": {version},
  "description": "An interactive widget that teaches 4x4 transformation matrices (WebAssembly, WebGPU or WebGL2).",
  "license": "MIT OR Apache-2.0",
  "type": "module",
  "types": "./mat4lab.d.ts",
  "exports": {{
    ".": {{
      "types": "./mat4lab.d.ts",
      "default": "./mat4lab.js"
    }},
    "./embed.html": "./embed.html",
    "./package.json": "./package.json"
  }},
  "files": [
{files}
  ]
}}
"#,
        name = q(NAME)?,
        version = q(version)?,
        files = files.join(",\n"),
    ))
}

/// `npm pack` of `stage` into `out`; checks it wrote `tgz`.
fn npm_pack(stage: &Path, out: &Path, tgz: &Path) -> anyhow::Result<()> {
    let output = Command::new("npm")
        .current_dir(stage)
        .args(["pack", "--json", "--pack-destination"])
        .arg(out)
        .output()
        .context("running npm pack (needs node and npm)")?;
    if !output.status.success() {
        bail!(
            "npm pack failed ({}): {}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        );
    }
    if !tgz.is_file() {
        bail!(
            "npm pack did not write {}: {}",
            tgz.display(),
            String::from_utf8_lossy(&output.stdout)
        );
    }
    Ok(())
}

/// Writes `files` of `stage` into `zip` under `mat4lab/`, deflated, dated
/// 1980-01-01 (the same bytes for the same files).
fn write_zip(stage: &Path, files: &[String], zip: &Path) -> anyhow::Result<()> {
    let file = std::fs::File::create(zip).with_context(|| format!("creating {}", zip.display()))?;
    let mut w = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    w.add_directory(format!("{NAME}/"), options.unix_permissions(0o755))?;
    for f in files {
        let bytes = std::fs::read(stage.join(f)).with_context(|| format!("reading {f}"))?;
        w.start_file(format!("{NAME}/{f}"), options)?;
        w.write_all(&bytes)?;
    }
    w.finish()?;
    Ok(())
}

/// The regular files of a zip (name, contents); folders are left out.
pub fn zip_files(zip: &Path) -> anyhow::Result<Vec<(String, Vec<u8>)>> {
    let file = std::fs::File::open(zip).with_context(|| format!("opening {}", zip.display()))?;
    let mut archive = zip::ZipArchive::new(file)?;
    let mut out = Vec::new();
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i)?;
        if entry.is_dir() {
            continue;
        }
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes)?;
        out.push((entry.name()?.into_owned(), bytes));
    }
    Ok(out)
}

/// The regular files of a gzip-compressed tar (name, contents), as `npm pack`
/// writes them (ustar; pax headers skipped).
pub fn tgz_files(tgz: &[u8]) -> anyhow::Result<Vec<(String, Vec<u8>)>> {
    let mut tar = Vec::new();
    flate2::read::GzDecoder::new(tgz)
        .read_to_end(&mut tar)
        .context("gunzipping the tgz")?;
    let field = |h: &[u8], from: usize, to: usize| -> String {
        let raw = &h[from..to];
        let end = raw.iter().position(|&b| b == 0).unwrap_or(raw.len());
        String::from_utf8_lossy(&raw[..end]).trim().to_owned()
    };
    let mut out = Vec::new();
    let mut at = 0;
    while at + 512 <= tar.len() {
        let header = &tar[at..at + 512];
        if header.iter().all(|&b| b == 0) {
            break;
        }
        let size_text = field(header, 124, 136);
        let size = u64::from_str_radix(&size_text, 8)
            .with_context(|| format!("a tar header's size '{size_text}'"))?;
        let size = usize::try_from(size)?;
        let body = at + 512;
        let Some(data) = tar.get(body..body + size) else {
            bail!("the tar ends inside an entry");
        };
        let kind = header[156];
        if kind == b'0' || kind == 0 {
            let prefix = field(header, 345, 500);
            let name = field(header, 0, 100);
            let path = if prefix.is_empty() {
                name
            } else {
                format!("{prefix}/{name}")
            };
            out.push((path, data.to_vec()));
        }
        at = body + size.div_ceil(512) * 512;
    }
    Ok(out)
}

/// Checks that `entries` are exactly `expected` under `prefix`, and the
/// package.json among them; returns the files (without the prefix) and sizes.
pub fn check_archive(
    what: &str,
    entries: &[(String, Vec<u8>)],
    prefix: &str,
    expected: &[String],
    version: &str,
) -> anyhow::Result<Vec<(String, u64)>> {
    let mut files = Vec::new();
    for (name, bytes) in entries {
        let Some(rel) = name.strip_prefix(prefix) else {
            bail!("{what} has {name}, outside {prefix}");
        };
        files.push((rel.to_owned(), bytes.len() as u64));
    }
    files.sort();
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    if names != expected {
        let extra: Vec<&&str> = names
            .iter()
            .filter(|n| !expected.iter().any(|e| e == **n))
            .collect();
        let missing: Vec<&String> = expected
            .iter()
            .filter(|e| !names.contains(&e.as_str()))
            .collect();
        bail!("{what}'s files are not the package's: extra {extra:?}, missing {missing:?}");
    }
    let json = entries
        .iter()
        .find(|(n, _)| n.strip_prefix(prefix) == Some("package.json"))
        .map(|(_, b)| b)
        .ok_or_else(|| anyhow!("{what} has no package.json"))?;
    check_package_json(json, version, expected)
        .with_context(|| format!("{what}'s package.json"))?;
    Ok(files)
}

/// Checks the fields of a package.json against what [`package_json`] promises;
/// `expected`: every file of the package ([`expected_files`]).
pub fn check_package_json(bytes: &[u8], version: &str, expected: &[String]) -> anyhow::Result<()> {
    let json: serde_json::Value = serde_json::from_slice(bytes)?;
    let text = |key: &str| json[key].as_str().unwrap_or_default().to_owned();
    if text("version") != version {
        bail!(
            "versions disagree: package.json has '{}', the workspace {version}",
            text("version")
        );
    }
    for (key, want) in [
        ("name", NAME),
        ("type", "module"),
        ("license", "MIT OR Apache-2.0"),
    ] {
        if text(key) != want {
            bail!("`{key}` is '{}', not '{want}'", text(key));
        }
    }
    // Conditions are tried in order: `types` must come before `default`.
    let raw = String::from_utf8_lossy(bytes);
    let dot = raw.find("\".\"").unwrap_or(0);
    let (types_at, default_at) = (raw[dot..].find("\"types\""), raw[dot..].find("\"default\""));
    if !matches!((types_at, default_at), (Some(t), Some(d)) if t < d) {
        bail!("exports[\".\"] must list `types` before `default`");
    }
    let exports = &json["exports"];
    if exports["."]["types"] != "./mat4lab.d.ts" || exports["."]["default"] != "./mat4lab.js" {
        bail!("exports[\".\"] is {}", exports["."]);
    }
    for sub in ["./embed.html", "./package.json"] {
        if exports[sub] != sub {
            bail!("exports[\"{sub}\"] is {}", exports[sub]);
        }
    }
    for deps in [
        "dependencies",
        "peerDependencies",
        "optionalDependencies",
        "devDependencies",
    ] {
        if !json[deps].is_null() {
            bail!("the package must have no {deps}");
        }
    }
    let mut listed: Vec<&str> = json["files"]
        .as_array()
        .ok_or_else(|| anyhow!("no `files` list"))?
        .iter()
        .filter_map(serde_json::Value::as_str)
        .collect();
    listed.push("package.json");
    listed.sort_unstable();
    if listed != expected {
        bail!("`files` is {listed:?} (with package.json), not the shipped files");
    }
    Ok(())
}

/// The exact Vite the scratch app is built with (its `package.json` pins it).
pub const VITE: &str = "8.4.5";

/// For `cargo xtask test`: packages `dist/`, unpacks the zip under
/// `target/package-test/site/courses/cg/week3/` (beside the page of
/// `tests/plain-page/`), builds the Vite app of `tests/vite-app/` with the
/// packed tgz installed into `target/vite-app/`, then runs
/// `tests/package.test.mjs` on each backend against both.
pub fn test_step(root: &Path) -> anyhow::Result<String> {
    let p = package(root, &root.join("dist"), &root.join(OUT_DIR))?;
    print!("{}", summary(&p)?);
    let site = target_dir().join("package-test").join("site");
    if site.exists() {
        std::fs::remove_dir_all(&site).with_context(|| format!("removing {}", site.display()))?;
    }
    let week = site.join("courses/cg/week3");
    std::fs::create_dir_all(&week)?;
    let file = std::fs::File::open(&p.zip)?;
    zip::ZipArchive::new(file)?
        .extract(&week)
        .context("unpacking the zip")?;
    std::fs::copy(
        root.join("tests/plain-page/index.html"),
        week.join("index.html"),
    )
    .context("copying tests/plain-page/index.html")?;
    let vite_out = vite_build(root, &p.tgz)?;
    for gpu in crate::build::BACKENDS {
        crate::process::cmd(
            Command::new("node")
                .current_dir(root.join("tests"))
                .args(["--test", "--test-reporter=spec", "package.test.mjs"])
                .env("MAT4LAB_GPU", gpu)
                .env("MAT4LAB_PKG", root.join(OUT_DIR))
                .env("MAT4LAB_ZIP_SITE", &site)
                .env("MAT4LAB_VITE_OUT", &vite_out),
        )
        .with_context(|| format!("tests/package.test.mjs ({gpu})"))?;
    }
    let tgz = std::fs::metadata(&p.tgz)?.len();
    let zip = std::fs::metadata(&p.zip)?.len();
    Ok(format!(
        "mat4lab {}: {} files, tgz {tgz} B, zip {zip} B, Vite {VITE}",
        p.version,
        p.files.len()
    ))
}

/// Copies `tests/vite-app/` to `target/vite-app/`, installs its locked Vite
/// (`npm ci`, skipped while the lock file is the one installed) and the packed
/// `tgz` (`npm install --no-save`), runs `vite build`; returns its output folder.
fn vite_build(root: &Path, tgz: &Path) -> anyhow::Result<PathBuf> {
    let app = target_dir().join("vite-app");
    std::fs::create_dir_all(&app)?;
    let src = root.join("tests/vite-app");
    let lock = std::fs::read(src.join("package-lock.json"))
        .context("reading tests/vite-app/package-lock.json")?;
    let installed = app.join("node_modules/.installed-lock.json");
    let fresh = std::fs::read(&installed).is_ok_and(|l| l == lock)
        && app.join("node_modules/.bin/vite").exists();
    for f in [
        "package.json",
        "package-lock.json",
        "index.html",
        "main.js",
        "style.css",
        "vite.config.js",
        "vite.noplugin.config.js",
    ] {
        std::fs::copy(src.join(f), app.join(f)).with_context(|| format!("copying {f}"))?;
    }
    if fresh {
        println!(
            "xtask package: Vite {VITE} already installed in {}",
            app.display()
        );
    } else {
        crate::process::npm_install(&app).context("installing Vite (npm ci)")?;
        std::fs::write(&installed, &lock)?;
    }
    // The same version with new bytes: npm could keep the old copy.
    let installed_pkg = app.join("node_modules").join(NAME);
    if installed_pkg.exists() {
        std::fs::remove_dir_all(&installed_pkg)
            .with_context(|| format!("removing {}", installed_pkg.display()))?;
    }
    crate::process::cmd(
        Command::new("npm")
            .current_dir(&app)
            .args([
                "install",
                "--no-save",
                "--no-audit",
                "--no-fund",
                "--prefer-offline",
            ])
            .arg(tgz),
    )
    .context("installing the packed tgz")?;
    let out = app.join("dist");
    crate::process::cmd(
        Command::new(app.join("node_modules/.bin/vite"))
            .current_dir(&app)
            .args(["build", "--emptyOutDir"]),
    )
    .context("vite build")?;
    crate::process::cmd(
        Command::new(app.join("node_modules/.bin/vite"))
            .current_dir(&app)
            .args([
                "build",
                "--emptyOutDir",
                "--config",
                "vite.noplugin.config.js",
            ]),
    )
    .context("vite build without the plugin")?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn crates(list: &[(&str, &str)]) -> Vec<(String, String)> {
        list.iter()
            .map(|(n, v)| ((*n).to_owned(), (*v).to_owned()))
            .collect()
    }

    #[test]
    fn one_version_for_every_crate() {
        let ok = crates(&[("mat4lab-web", "0.2.0"), ("xtask", "0.2.0")]);
        assert_eq!(one_version(&ok).ok().as_deref(), Some("0.2.0"));
        let bad = crates(&[("mat4lab-web", "0.2.0"), ("mat4lab-core", "0.1.9")]);
        let err = one_version(&bad).err().map(|e| e.to_string());
        assert!(
            err.as_deref().is_some_and(
                |e| e.contains("versions disagree") && e.contains("mat4lab-core 0.1.9")
            ),
            "{err:?}"
        );
    }

    #[test]
    fn the_workspace_has_one_version_and_the_changelog_names_it() {
        let root = workspace_root();
        let version = workspace_version(&root).unwrap_or_else(|e| panic!("{e:#}"));
        assert_eq!(version, env!("CARGO_PKG_VERSION"));
        let changelog =
            std::fs::read_to_string(root.join("CHANGELOG.md")).unwrap_or_else(|e| panic!("{e}"));
        check_changelog(&changelog, &version).unwrap_or_else(|e| panic!("{e:#}"));
    }

    #[test]
    fn a_changelog_on_another_version_is_refused() {
        let text = "# Changelog\n\n## 0.1.0 (2026-12-23)\n\n- first\n";
        assert!(check_changelog(text, "0.1.0").is_ok());
        assert!(check_changelog("# Changelog\n\n## v0.1.0\n", "0.1.0").is_ok());
        let err = check_changelog(text, "0.2.0").err().map(|e| e.to_string());
        assert!(
            err.as_deref()
                .is_some_and(|e| e.contains("versions disagree") && e.contains("## 0.2.0")),
            "{err:?}"
        );
        assert!(check_changelog("# Changelog\n", "0.1.0").is_err());
    }

    /// Each build's glue and wasm under a hashed name, as the build names them.
    fn some_build_files() -> Vec<String> {
        crate::build::VARIANTS
            .iter()
            .flat_map(|v| {
                let stem = format!("mat4lab_web_{}", v.name);
                [
                    crate::build::hashed_name(&format!("{stem}.js"), stem.as_bytes()),
                    crate::build::hashed_name(&format!("{stem}_bg.wasm"), b"x"),
                ]
            })
            .collect()
    }

    /// [`FIXED`] and [`some_build_files`].
    fn some_shipped() -> Vec<String> {
        let mut files: Vec<String> = FIXED.iter().map(|f| (*f).to_owned()).collect();
        files.extend(some_build_files());
        files
    }

    #[test]
    fn a_dist_without_the_notices_is_refused_naming_them() {
        let dir = target_dir().join("package-test-missing-notices");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        for f in some_shipped() {
            if f != "THIRD-PARTY-NOTICES.html" {
                std::fs::write(dir.join(&f), "x").unwrap_or_else(|e| panic!("{e}"));
            }
        }
        let err = check_dist(&dir).err().map(|e| e.to_string());
        assert!(
            err.as_deref()
                .is_some_and(|e| e.contains("THIRD-PARTY-NOTICES.html")
                    && e.contains("licenses and notices")
                    && !e.contains("LICENSE-MIT")),
            "{err:?}"
        );
        std::fs::write(dir.join("THIRD-PARTY-NOTICES.html"), "x").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(check_dist(&dir).ok(), Some(some_shipped()));
        // An old copy of a build beside the new one is refused.
        let old = crate::build::hashed_name("mat4lab_web_webgl2_bg.wasm", b"old");
        std::fs::write(dir.join(&old), "x").unwrap_or_else(|e| panic!("{e}"));
        let err = check_dist(&dir).err().map(|e| e.to_string());
        assert!(
            err.as_deref()
                .is_some_and(|e| e.contains("2 copies") && e.contains(&old)),
            "{err:?}"
        );
        std::fs::remove_file(dir.join(&old)).unwrap_or_else(|e| panic!("{e}"));
        let wasm = crate::build::hashed_name("mat4lab_web_webgl2_bg.wasm", b"x");
        std::fs::remove_file(dir.join(wasm)).unwrap_or_else(|e| panic!("{e}"));
        let err = check_dist(&dir).err().map(|e| e.to_string());
        assert!(
            err.as_deref()
                .is_some_and(|e| e.contains("mat4lab_web_webgl2_bg.<hash>.wasm missing")),
            "{err:?}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_loader_version_is_read_from_the_bundle_and_checked() {
        // esbuild's minified output of web/src/version.ts re-exported by mat4lab.ts.
        let js = r#"var Ab="0.1.0";function x(){return Ab}var Xb=new URL("./mat4lab_web_webgpu.0123abcd.js",import.meta.url);export{Ab as version,x as mount};"#;
        assert_eq!(loader_version(js).as_deref(), Some("0.1.0"));
        let shadowed = r#"var bAb="9";var Ab="1.2.3";export{bAb as versions,Ab as version};"#;
        assert_eq!(loader_version(shadowed).as_deref(), Some("1.2.3"));
        assert_eq!(loader_version("export{x as mount};"), None);

        let dir = target_dir().join("package-test-loader-version");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        std::fs::write(dir.join("mat4lab.js"), js).unwrap_or_else(|e| panic!("{e}"));
        let glue = ["mat4lab_web_webgpu.0123abcd.js".to_owned()];
        assert!(check_loader(&dir, "0.1.0", &glue).is_ok());
        let err = check_loader(&dir, "0.2.0", &glue)
            .err()
            .map(|e| e.to_string());
        assert!(
            err.as_deref()
                .is_some_and(|e| e.contains("versions disagree") && e.contains("'0.1.0'")),
            "{err:?}"
        );
        let other = ["mat4lab_web_webgpu.89abcdef.js".to_owned()];
        assert!(check_loader(&dir, "0.1.0", &other).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_package_ships_every_build_and_no_demo_page() {
        let dir = target_dir().join("package-test-builds");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        let mut present = some_build_files();
        present.extend(["index.html", "demo.js", "mat4lab_web_webgpu.d.ts"].map(str::to_owned));
        for f in &present {
            std::fs::write(dir.join(f), "x").unwrap_or_else(|e| panic!("{e}"));
        }
        assert_eq!(build_files(&dir).ok(), Some(some_build_files()));
        assert_eq!(some_build_files().len(), 2 * crate::build::VARIANTS.len());
        let _ = std::fs::remove_dir_all(&dir);
        for f in LEGAL {
            assert!(FIXED.contains(&f), "{f} is not shipped");
        }
        for demo in ["index.html", "course.html", "sandbox.html", "demo.js"] {
            assert!(!FIXED.contains(&demo), "{demo} is a demo page");
        }
        // embed.html's own files.
        let embed = std::fs::read_to_string(workspace_root().join("web/embed.html"))
            .unwrap_or_else(|e| panic!("{e}"));
        for f in ["embed.css", "embed.js", "favicon.svg"] {
            assert!(embed.contains(f), "embed.html no longer uses {f}");
        }
    }

    #[test]
    fn the_package_json_is_what_it_promises() {
        let shipped = some_shipped();
        let expected = expected_files(&shipped);
        let text = package_json("1.2.3", &shipped).unwrap_or_else(|e| panic!("{e:#}"));
        check_package_json(text.as_bytes(), "1.2.3", &expected).unwrap_or_else(|e| panic!("{e:#}"));
        let err = check_package_json(text.as_bytes(), "1.2.4", &expected)
            .err()
            .map(|e| e.to_string());
        assert!(
            err.as_deref()
                .is_some_and(|e| e.contains("versions disagree")),
            "{err:?}"
        );
        let with_dep = text.replacen(
            "\"files\"",
            "\"dependencies\": {\"x\": \"1\"}, \"files\"",
            1,
        );
        assert!(check_package_json(with_dep.as_bytes(), "1.2.3", &expected).is_err());
        // A list of other (old) hashed files is refused.
        let old =
            package_json("1.2.3", &FIXED.map(str::to_owned)).unwrap_or_else(|e| panic!("{e:#}"));
        assert!(check_package_json(old.as_bytes(), "1.2.3", &expected).is_err());
        let swapped = text.replacen(
            "\"types\": \"./mat4lab.d.ts\",\n      \"default\": \"./mat4lab.js\"",
            "\"default\": \"./mat4lab.js\",\n      \"types\": \"./mat4lab.d.ts\"",
            1,
        );
        assert_ne!(swapped, text);
        let err = check_package_json(swapped.as_bytes(), "1.2.3", &expected)
            .err()
            .map(|e| e.to_string());
        assert!(
            err.as_deref().is_some_and(|e| e.contains("before")),
            "{err:?}"
        );
    }

    #[test]
    fn an_archive_with_a_file_too_many_or_too_few_is_refused() {
        let shipped = some_shipped();
        let expected = expected_files(&shipped);
        let json = package_json("1.0.0", &shipped).unwrap_or_else(|e| panic!("{e:#}"));
        let mut entries: Vec<(String, Vec<u8>)> = expected
            .clone()
            .into_iter()
            .map(|f| {
                let bytes = if f == "package.json" {
                    json.clone().into_bytes()
                } else {
                    vec![1, 2, 3]
                };
                (format!("package/{f}"), bytes)
            })
            .collect();
        let files = check_archive("t", &entries, "package/", &expected, "1.0.0")
            .unwrap_or_else(|e| panic!("{e:#}"));
        assert_eq!(files.len(), shipped.len() + WRITTEN.len());
        entries.push(("package/index.html".to_owned(), vec![]));
        let err = check_archive("t", &entries, "package/", &expected, "1.0.0")
            .err()
            .map(|e| e.to_string());
        assert!(
            err.as_deref().is_some_and(|e| e.contains("index.html")),
            "{err:?}"
        );
        entries.pop();
        entries.retain(|(n, _)| n != "package/LICENSE-MIT");
        let err = check_archive("t", &entries, "package/", &expected, "1.0.0")
            .err()
            .map(|e| e.to_string());
        assert!(
            err.as_deref().is_some_and(|e| e.contains("LICENSE-MIT")),
            "{err:?}"
        );
    }

    #[test]
    fn a_tar_is_read_back() {
        // One ustar entry `package/a.txt` with "hi\n", then the two zero blocks.
        let mut header = [0u8; 512];
        header[..13].copy_from_slice(b"package/a.txt");
        header[124..135].copy_from_slice(b"00000000003");
        header[156] = b'0';
        let mut tar = header.to_vec();
        let mut body = [0u8; 512];
        body[..3].copy_from_slice(b"hi\n");
        tar.extend_from_slice(&body);
        tar.extend_from_slice(&[0u8; 1024]);
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        gz.write_all(&tar).unwrap_or_else(|e| panic!("{e}"));
        let tgz = gz.finish().unwrap_or_else(|e| panic!("{e}"));
        let files = tgz_files(&tgz).unwrap_or_else(|e| panic!("{e:#}"));
        assert_eq!(files, [("package/a.txt".to_owned(), b"hi\n".to_vec())]);
    }

    #[test]
    fn the_guide_shows_the_pages_the_tests_run() {
        let root = workspace_root();
        let guide = std::fs::read_to_string(root.join("docs/authoring.md"))
            .unwrap_or_else(|e| panic!("{e}"));
        for f in [
            "tests/plain-page/index.html",
            "tests/vite-app/main.js",
            "tests/vite-app/vite.config.js",
        ] {
            let text = std::fs::read_to_string(root.join(f)).unwrap_or_else(|e| panic!("{e}"));
            assert!(
                guide.contains(text.trim_end()),
                "docs/authoring.md does not show {f} as it is"
            );
        }
        assert!(guide.contains(&format!("vite@{VITE}")));
        let app = std::fs::read_to_string(root.join("tests/vite-app/package.json"))
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(
            app.contains(&format!("\"vite\": \"{VITE}\"")),
            "tests/vite-app pins another Vite"
        );
    }

    #[test]
    fn the_readme_is_the_first_part_of_the_authoring_guide() {
        let text = std::fs::read_to_string(workspace_root().join("docs/authoring.md"))
            .unwrap_or_else(|e| panic!("{e}"));
        let readme = author_readme(&text).unwrap_or_else(|e| panic!("{e:#}"));
        for part in [
            "mat4lab.js",
            "embed.html",
            "application/wasm",
            "npm install",
        ] {
            assert!(readme.contains(part), "the README does not mention {part}");
        }
        assert!(
            readme.len() < text.len() / 2,
            "the README should be the short part"
        );
        assert!(author_readme("no marker").is_err());
    }
}
