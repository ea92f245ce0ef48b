//! `cargo xtask notices`: `THIRD-PARTY-NOTICES.html`, the licenses of
//! everything the web widget (wasm and JS) and the desktop app contain,
//! generated from the dependency metadata, and the license allow-list check.
//!
//! cargo-about (pinned to [`CARGO_ABOUT_VERSION`], installed on first use)
//! reads each shipped crate's graph ([`PRODUCTS`]: mat4lab-web for wasm32,
//! mat4lab-desktop natively and for x86_64 Windows; no dev- or
//! build-dependencies, see `about.toml`),
//! finds each crate's license files, and fails when a crate's license is
//! outside `about.toml`'s `accepted` list. It renders one graph per run, so
//! the runs write JSON and [`render`] merges them into one page: each license
//! text once, with the crates under it and what ships them. The fonts in the
//! wasm (the DejaVu subsets) are not crates: their license file is appended
//! verbatim from `crates/mat4lab-ui/fonts/`. npm packages are not read by
//! cargo-about either: the loader imports none (checked: a bare import in
//! `web/src/*.ts` fails the notices), so the JS holds only Mat4 Lab's code and
//! wasm-bindgen's glue.
//!
//! HTML, not text or Markdown: the widget's Settings menu links to it and a
//! browser shows it as a page beside the course page (any browser opens it
//! from `dist-desktop/` too), with an overview linking to each license; it is
//! plain HTML (no script, no style), so a strict CSP serves it as it is.
//!
//! The page is cached under `target/notices/`, keyed on everything it is made
//! from (Cargo.lock, about.toml, the manifests, the font license, the loader's
//! modules, the tool's version, this file), so a build with none of them
//! changed copies it in milliseconds.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::hash::{Hash as _, Hasher as _};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{Context as _, bail};
use serde_json::Value;

use crate::process::{cargo, target_dir, workspace_root};

/// The cargo-about release used; a new one is a new notices file to review
/// (its license detection and JSON change between releases).
pub const CARGO_ABOUT_VERSION: &str = "0.9.3";

/// The file's name, the same in `dist/`, `dist-desktop/` and the packages.
pub const FILE_NAME: &str = "THIRD-PARTY-NOTICES.html";

/// The fonts' license, shipped verbatim (the fonts are in the wasm and the binary).
const FONT_LICENSE: &str = "crates/mat4lab-ui/fonts/LICENSE-DejaVu.txt";

/// One shipped thing, one cargo-about run.
#[derive(Debug, Clone, Copy)]
pub struct Product {
    /// What the page calls it.
    pub label: &'static str,
    /// Its crate's manifest, relative to the workspace root.
    pub manifest: &'static str,
    /// The target it is built for.
    pub target: &'static str,
}

/// What ships: the wasm (mat4lab-web with its default features, the union of
/// the WebGPU and WebGL2 builds), the desktop binary for Linux and its
/// Windows build (whose graph differs: windows-sys, clipboard-win, …).
pub const PRODUCTS: [Product; 3] = [
    Product {
        label: "web",
        manifest: "crates/mat4lab-web/Cargo.toml",
        target: "wasm32-unknown-unknown",
    },
    Product {
        label: "desktop",
        manifest: "crates/mat4lab-desktop/Cargo.toml",
        target: "x86_64-unknown-linux-gnu",
    },
    Product {
        label: "windows",
        manifest: "crates/mat4lab-desktop/Cargo.toml",
        target: crate::dist_desktop::WINDOWS_TARGET,
    },
];

/// `cargo xtask notices [--out FILE]`.
pub fn notices_command(args: &[String]) -> anyhow::Result<std::process::ExitCode> {
    let out = match args {
        [] => None,
        [flag, file] if flag == "--out" => Some(PathBuf::from(file)),
        _ => {
            eprintln!("usage: cargo xtask notices [--out FILE]");
            return Ok(std::process::ExitCode::from(2));
        }
    };
    let page = generate()?;
    if let Some(out) = out {
        std::fs::copy(&page, &out)
            .with_context(|| format!("copying {} to {}", page.display(), out.display()))?;
        println!("wrote {}", out.display());
    } else {
        println!("wrote {}", page.display());
    }
    Ok(std::process::ExitCode::SUCCESS)
}

/// The step of `cargo xtask test`: the allow-list holds for every shipped crate.
pub fn check() -> anyhow::Result<String> {
    let page = generate()?;
    let bytes = std::fs::metadata(&page)?.len();
    Ok(format!(
        "every shipped crate's license is in about.toml's accepted list ({FILE_NAME}: {bytes} B)"
    ))
}

/// The project's own licenses, shipped with the notices.
pub const LICENSES: [&str; 2] = ["LICENSE-MIT", "LICENSE-APACHE"];

/// Copies the licenses and the notices (generated when their inputs changed)
/// into `dir`: what `dist/` and `dist-desktop/` ship.
pub fn ship(dir: &Path) -> anyhow::Result<()> {
    let root = workspace_root();
    for license in LICENSES {
        std::fs::copy(root.join(license), dir.join(license))
            .with_context(|| format!("copying {license} to {}", dir.display()))?;
    }
    let page = generate()?;
    std::fs::copy(&page, dir.join(FILE_NAME))
        .with_context(|| format!("copying {FILE_NAME} to {}", dir.display()))?;
    Ok(())
}

/// The notices page, up to date: from the cache when nothing it is made of
/// changed, else generated (which fails on a license outside the allow-list).
pub fn generate() -> anyhow::Result<PathBuf> {
    let root = workspace_root();
    let cache = target_dir().join("notices");
    let page = cache.join(FILE_NAME);
    let key_file = cache.join("key");
    let key = cache_key(&root)?;
    if page.is_file() && std::fs::read_to_string(&key_file).is_ok_and(|k| k == key) {
        return Ok(page);
    }
    let started = Instant::now();
    ensure_cargo_about()?;
    let config = root.join("about.toml");
    let mut gathered = Vec::new();
    for product in PRODUCTS {
        gathered.push((product, gather(&root, &config, product)?));
    }
    let fonts = std::fs::read_to_string(root.join(FONT_LICENSE))
        .with_context(|| format!("reading {FONT_LICENSE}"))?;
    let modules = loader_modules(&root)?;
    let bundled: Vec<String> = modules
        .iter()
        .flat_map(|(file, text)| {
            npm_imports(text)
                .into_iter()
                .map(move |spec| format!("{spec} (in {file})"))
        })
        .collect();
    if !bundled.is_empty() {
        bail!(
            "the loader imports npm packages, which esbuild would bundle into mat4lab.js: {}; \
             their licenses are not in the notices (cargo-about reads crates only): \
             add them to notices.rs before shipping",
            bundled.join(", ")
        );
    }
    let html = render(&gathered, &fonts, modules.len())?;
    std::fs::create_dir_all(&cache)?;
    // The key last: an interrupted run leaves a page that is not taken as current.
    let _ = std::fs::remove_file(&key_file);
    // Whole or not at all: written beside, then renamed over the old page.
    let fresh = cache.join(format!("{FILE_NAME}.{}.tmp", std::process::id()));
    std::fs::write(&fresh, html).with_context(|| format!("writing {}", fresh.display()))?;
    std::fs::rename(&fresh, &page).with_context(|| format!("writing {}", page.display()))?;
    std::fs::write(&key_file, &key)?;
    println!(
        "xtask notices: {} ({} B) in {:.1} s",
        page.display(),
        std::fs::metadata(&page)?.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(page)
}

/// A hash of everything the page is made from.
fn cache_key(root: &Path) -> anyhow::Result<String> {
    let mut hasher = std::hash::DefaultHasher::new();
    // This file too: a change to how the page is rendered is a new page.
    (include_str!("notices.rs"), CARGO_ABOUT_VERSION).hash(&mut hasher);
    let mut inputs = vec![
        root.join("Cargo.lock"),
        root.join("Cargo.toml"),
        root.join("about.toml"),
        root.join(FONT_LICENSE),
    ];
    // Features and dependencies are in the manifests (a feature change need not touch Cargo.lock).
    for entry in std::fs::read_dir(root.join("crates"))? {
        let manifest = entry?.path().join("Cargo.toml");
        if manifest.is_file() {
            inputs.push(manifest);
        }
    }
    // The loader's modules: the check that they import no npm package.
    inputs.extend(crate::process::files_ending(
        &root.join(crate::loader::SOURCES),
        ".ts",
    )?);
    inputs.sort();
    for input in inputs {
        let bytes =
            std::fs::read(&input).with_context(|| format!("reading {}", input.display()))?;
        input.hash(&mut hasher);
        bytes.hash(&mut hasher);
    }
    Ok(format!("{:016x}", hasher.finish()))
}

/// `cargo about --version` when it is the pinned one.
fn installed_version() -> Option<String> {
    let out = Command::new(cargo())
        .args(["about", "--version"])
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&out.stdout).trim().to_owned();
    out.status.success().then_some(text)
}

/// Installs cargo-about [`CARGO_ABOUT_VERSION`] with `cargo install` when it
/// is missing or another version (a one-time compile of 3 to 4 minutes on 2
/// cores). `--locked` first (its own lock file); if the registry lacks a
/// version that lock names, once more without.
pub fn ensure_cargo_about() -> anyhow::Result<()> {
    let wanted = format!("cargo-about {CARGO_ABOUT_VERSION}");
    if installed_version().as_deref() == Some(wanted.as_str()) {
        return Ok(());
    }
    let started = Instant::now();
    let install = |locked: bool| {
        let mut c = Command::new(cargo());
        c.args(["install", "cargo-about", "--version", CARGO_ABOUT_VERSION])
            // The binary needs its `cli` feature (not a default one).
            .args(["--features", "cli", "--force"]);
        if locked {
            c.arg("--locked");
        }
        println!("xtask notices: {}", describe(&c));
        c.status().is_ok_and(|s| s.success())
    };
    if !install(true) && !install(false) {
        bail!(
            "could not install cargo-about {CARGO_ABOUT_VERSION} \
             (`cargo install cargo-about --version {CARGO_ABOUT_VERSION} --features cli`; \
             it needs the crates.io registry)"
        );
    }
    match installed_version() {
        Some(v) if v == wanted => {
            println!(
                "xtask notices: installed {wanted} in {:.0} s",
                started.elapsed().as_secs_f64()
            );
            Ok(())
        }
        other => bail!(
            "installed cargo-about, but `cargo about --version` says {other:?}, not {wanted} \
             (another cargo-about earlier on PATH?)"
        ),
    }
}

fn describe(c: &Command) -> String {
    let args: Vec<String> = c
        .get_args()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    format!("cargo {}", args.join(" "))
}

/// cargo-about's JSON for `product` under `config`; an error naming the crates
/// whose licenses the config does not accept.
pub fn gather(root: &Path, config: &Path, product: Product) -> anyhow::Result<Value> {
    // cargo-about runs offline (it would otherwise fetch license files from
    // the crates' repositories): the crates must be downloaded first.
    crate::process::cmd(
        Command::new(cargo())
            .current_dir(root)
            .args(["fetch", "--locked"]),
    )
    .context("cargo fetch (the crates cargo-about reads)")?;
    // A name of its own per run: tests gather concurrently in one process.
    static RUNS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let run = RUNS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = format!("{}-{}-{run}.json", product.label, std::process::id());
    let out_file = target_dir().join("notices").join(name);
    std::fs::create_dir_all(out_file.parent().unwrap_or(root))?;
    let output = Command::new(cargo())
        .current_dir(root)
        .args(["about", "--color", "never", "generate"])
        .args(["--format", "json", "--frozen", "--fail"])
        .arg("--manifest-path")
        .arg(root.join(product.manifest))
        .args(["--target", product.target])
        .arg("--config")
        .arg(config)
        .arg("--output-file")
        .arg(&out_file)
        .output()
        .context("running cargo about generate")?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    if !output.status.success() {
        let _ = std::fs::remove_file(&out_file);
        eprint!("{stderr}");
        bail!(
            "cargo-about failed for {} ({}): {}",
            product.manifest,
            product.target,
            rejected_summary(&stderr)
        );
    }
    let text = std::fs::read_to_string(&out_file)
        .with_context(|| format!("reading {}", out_file.display()))?;
    let _ = std::fs::remove_file(&out_file);
    serde_json::from_str(&text).context("parsing cargo-about's JSON")
}

/// The crates cargo-about rejected, from its diagnostics: each
/// `error: failed to satisfy license requirements` points (`┌─ path:line:col`)
/// at the crate's `Cargo.toml` in the registry, whose folder names the crate
/// and version, and quotes its `license = "…"` line. Its last error line when
/// no crate is named.
fn rejected_summary(stderr: &str) -> String {
    let mut named: Vec<String> = Vec::new();
    let mut current: Option<String> = None;
    let mut in_license_error = false;
    for line in stderr.lines() {
        let t = line.trim();
        if t.starts_with("error") {
            in_license_error = t.contains("license requirements");
            current = None;
            continue;
        }
        if !in_license_error {
            continue;
        }
        if let Some(at) = t.strip_prefix("┌─") {
            let path = at.trim().split(':').next().unwrap_or_default();
            current = Path::new(path)
                .parent()
                .and_then(Path::file_name)
                .map(|n| n.to_string_lossy().into_owned());
        } else if let (Some(krate), Some((_, expr))) = (&current, t.split_once("license = ")) {
            named.push(format!("{krate} ({})", expr.trim_matches('"')));
            current = None;
        }
    }
    if let Some(krate) = current {
        named.push(krate);
    }
    if named.is_empty() {
        stderr
            .lines()
            .rev()
            .find(|l| l.contains("error") || l.contains("ERROR"))
            .unwrap_or("no error printed (see above)")
            .trim()
            .to_owned()
    } else {
        format!(
            "a license outside about.toml's accepted list: {}",
            named.join(", ")
        )
    }
}

/// The loader's TypeScript modules (`web/src/*.ts`, not its tests), by name,
/// with their text: what esbuild bundles into `mat4lab.js`.
fn loader_modules(root: &Path) -> anyhow::Result<Vec<(String, String)>> {
    let dir = root.join(crate::loader::SOURCES);
    let mut modules = Vec::new();
    for file in crate::process::files_ending(&dir, ".ts")? {
        let name = file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let text = std::fs::read_to_string(&file)
            .with_context(|| format!("reading {}", file.display()))?;
        modules.push((name, text));
    }
    Ok(modules)
}

/// The bare module specifiers (`"some-package"`, not `"./dom"`) that `text`
/// imports or re-exports: the npm packages a bundler would pull in. Type-only
/// imports leave nothing in the bundle and are skipped.
fn npm_imports(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("//") || t.starts_with("import type") || t.starts_with("export type") {
            continue;
        }
        for marker in ["from ", "import(", "import "] {
            let mut rest = t;
            while let Some(at) = rest.find(marker) {
                rest = &rest[at + marker.len()..];
                let spec = rest.trim_start();
                let Some(quote) = spec.chars().next().filter(|c| matches!(c, '"' | '\'')) else {
                    continue;
                };
                let Some(end) = spec[1..].find(quote) else {
                    continue;
                };
                let name = &spec[1..=end];
                if !name.starts_with('.')
                    && !name.starts_with('/')
                    && !found.iter().any(|f| f == name)
                {
                    found.push(name.to_owned());
                }
            }
        }
    }
    found
}

/// One crate under a license text, and what ships it.
#[derive(Debug, Default)]
struct User {
    repository: Option<String>,
    shipped_in: Vec<&'static str>,
}

/// One license text and the crates under it.
#[derive(Debug)]
struct Text {
    name: String,
    id: String,
    text: String,
    /// `(crate, version)` → its repository and the products that contain it.
    users: BTreeMap<(String, String), User>,
}

/// The page: the overview, each license text once with its crates, the fonts.
pub fn render(
    gathered: &[(Product, Value)],
    font_license: &str,
    loader_modules: usize,
) -> anyhow::Result<String> {
    let mut texts: BTreeMap<(String, String), Text> = BTreeMap::new();
    for (product, json) in gathered {
        let Some(licenses) = json.get("licenses").and_then(Value::as_array) else {
            bail!(
                "cargo-about's JSON for {} has no licenses",
                product.manifest
            );
        };
        for license in licenses {
            let field = |k: &str| {
                license
                    .get(k)
                    .and_then(Value::as_str)
                    .unwrap_or_default()
                    .to_owned()
            };
            let (id, text) = (field("id"), field("text"));
            let entry = texts
                .entry((id.clone(), text.clone()))
                .or_insert_with(|| Text {
                    name: field("name"),
                    id,
                    text,
                    users: BTreeMap::new(),
                });
            for used in license
                .get("used_by")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                let krate = &used["crate"];
                let name = krate["name"].as_str().unwrap_or_default().to_owned();
                let version = krate["version"].as_str().unwrap_or_default().to_owned();
                let user = entry.users.entry((name, version)).or_default();
                user.repository = krate["repository"].as_str().map(str::to_owned);
                if !user.shipped_in.contains(&product.label) {
                    user.shipped_in.push(product.label);
                }
            }
        }
    }
    // Most used first, as cargo-about's own templates order them.
    let mut texts: Vec<Text> = texts
        .into_values()
        .filter(|t| !t.users.is_empty())
        .collect();
    texts.sort_by(|a, b| {
        b.users
            .len()
            .cmp(&a.users.len())
            .then_with(|| a.id.cmp(&b.id))
            .then_with(|| a.users.keys().next().cmp(&b.users.keys().next()))
    });
    // License id → its name and the crates under it; crate → its license ids
    // and the products that contain it.
    type Set<'a> = BTreeSet<&'a str>;
    type Crate<'a> = (&'a str, &'a str);
    let mut per_license: BTreeMap<&str, (&str, BTreeSet<Crate<'_>>)> = BTreeMap::new();
    let mut crates: BTreeMap<Crate<'_>, (Set<'_>, Set<'_>)> = BTreeMap::new();
    for t in &texts {
        let e = per_license
            .entry(&t.id)
            .or_insert((&t.name, BTreeSet::new()));
        for ((name, version), user) in &t.users {
            e.1.insert((name, version));
            let c = crates.entry((name, version)).or_default();
            c.0.insert(&t.id);
            c.1.extend(user.shipped_in.iter().copied());
        }
    }

    let mut h = String::new();
    h.push_str(
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>Mat4 Lab: third-party notices</title>\n</head>\n<body>\n\
         <h1>Mat4 Lab: third-party notices</h1>\n",
    );
    let _ = writeln!(
        h,
        "<p>Mat4 Lab is licensed under MIT OR Apache-2.0 (LICENSE-MIT, LICENSE-APACHE). \
         Its web widget (the wasm files and their JavaScript) and its desktop app contain \
         the works below, under the licenses below. The JavaScript is Mat4 Lab's loader \
         ({loader_modules} TypeScript modules of web/src, which import no npm package) and \
         the glue that wasm-bindgen (listed below) generates.</p>\n\
         <p>Generated by <code>cargo xtask notices</code> with cargo-about {} from Cargo.lock \
         and each crate's own license files: do not edit. \"web\": in the wasm \
         (wasm32-unknown-unknown); \"desktop\": in the desktop binary ({}); \"windows\": \
         in the desktop app for Windows ({}).</p>",
        esc(CARGO_ABOUT_VERSION),
        esc(PRODUCTS[1].target),
        esc(PRODUCTS[2].target)
    );
    h.push_str("<h2>Overview</h2>\n<ul>\n");
    for (id, (name, users)) in &per_license {
        let count = users.len();
        let _ = writeln!(
            h,
            "<li><a href=\"#{}\">{}</a> ({}): {count} crate{}</li>",
            anchor(id, 0),
            esc(name),
            esc(id),
            if count == 1 { "" } else { "s" }
        );
    }
    let _ = writeln!(
        h,
        "<li><a href=\"#fonts\">DejaVu fonts license</a> (Bitstream Vera and Arev fonts licenses): the DejaVu Sans and DejaVu Sans Mono subsets</li>\n</ul>"
    );
    let _ = writeln!(h, "<h2>Crates ({})</h2>\n<ul>", crates.len());
    for ((name, version), (ids, shipped)) in &crates {
        let ids: Vec<&str> = ids.iter().copied().collect();
        let shipped: Vec<&str> = PRODUCTS
            .iter()
            .map(|p| p.label)
            .filter(|l| shipped.contains(l))
            .collect();
        let _ = writeln!(
            h,
            "<li>{} {}: {} ({})</li>",
            esc(name),
            esc(version),
            esc(&ids.join(" AND ")),
            shipped.join(", ")
        );
    }
    h.push_str("</ul>\n<h2>Licenses</h2>\n");
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    for t in &texts {
        let n = seen.entry(&t.id).or_insert(0);
        let _ = writeln!(
            h,
            "<h3 id=\"{}\">{} ({})</h3>\n<p>Used by:</p>\n<ul>",
            anchor(&t.id, *n),
            esc(&t.name),
            esc(&t.id)
        );
        *n += 1;
        for ((name, version), user) in &t.users {
            let shipped = user.shipped_in.join(", ");
            match &user.repository {
                Some(repo) if repo.starts_with("https://") => {
                    let _ = writeln!(
                        h,
                        "<li><a href=\"{}\">{} {}</a> ({shipped})</li>",
                        esc(repo),
                        esc(name),
                        esc(version)
                    );
                }
                _ => {
                    let _ = writeln!(h, "<li>{} {} ({shipped})</li>", esc(name), esc(version));
                }
            }
        }
        let _ = writeln!(h, "</ul>\n<pre>{}</pre>", esc(t.text.trim_end()));
    }
    let _ = writeln!(
        h,
        "<h2 id=\"fonts\">Fonts</h2>\n<p>The wasm and the desktop app draw text with subsets of \
         DejaVu Sans and DejaVu Sans Mono (crates/mat4lab-ui/fonts/), under this license \
         ({FONT_LICENSE}, verbatim):</p>\n<pre>{}</pre>\n</body>\n</html>",
        esc(font_license.trim_end())
    );
    Ok(h)
}

/// The id of the `n`th text of license `id` (`MIT`, `MIT-1`, …).
fn anchor(id: &str, n: usize) -> String {
    let base: String = id
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if n == 0 { base } else { format!("{base}-{n}") }
}

/// HTML-escapes text for element content and attribute values.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn product(label: &'static str) -> Product {
        Product {
            label,
            manifest: "m",
            target: "t",
        }
    }

    /// `(license id, its text, [(crate, version)])`.
    type Fixture<'a> = (&'a str, &'a str, &'a [(&'a str, &'a str)]);

    fn json(licenses: &[Fixture<'_>]) -> Value {
        let licenses: Vec<Value> = licenses
            .iter()
            .map(|(id, text, users)| {
                serde_json::json!({
                    "id": id, "name": format!("{id} License"), "text": text,
                    "used_by": users.iter().map(|(n, v)| serde_json::json!({
                        "crate": {"name": n, "version": v, "repository": "https://example.invalid/<x>"}
                    })).collect::<Vec<_>>()
                })
            })
            .collect();
        serde_json::json!({ "licenses": licenses })
    }

    #[test]
    fn the_two_graphs_merge_into_one_list_with_each_text_once() -> anyhow::Result<()> {
        let web = json(&[(
            "MIT",
            "mit text",
            &[("glam", "0.30.0"), ("js-sys", "0.3.0")],
        )]);
        let desktop = json(&[
            ("MIT", "mit text", &[("glam", "0.30.0")]),
            ("ISC", "isc <text>", &[("libloading", "0.8.0")]),
        ]);
        let html = render(
            &[(product("web"), web), (product("desktop"), desktop)],
            "DejaVu & Bitstream",
            3,
        )?;
        assert_eq!(html.matches("<pre>mit text</pre>").count(), 1, "{html}");
        assert!(html.contains("glam 0.30.0</a> (web, desktop)"), "{html}");
        assert!(html.contains("js-sys 0.3.0</a> (web)"), "{html}");
        assert!(html.contains("libloading 0.8.0</a> (desktop)"), "{html}");
        assert!(html.contains("isc &lt;text&gt;"), "escaped: {html}");
        assert!(html.contains("https://example.invalid/&lt;x&gt;"), "{html}");
        assert!(html.contains("DejaVu &amp; Bitstream"), "the fonts: {html}");
        assert!(html.contains("<h2>Crates (3)</h2>"), "{html}");
        assert!(html.contains("(3 TypeScript modules of web/src"), "{html}");
        Ok(())
    }

    #[test]
    fn a_rejected_crate_is_named_with_its_license() {
        // cargo-about 0.9.3's diagnostics, as it prints them.
        let stderr = "error: failed to satisfy license requirements\n   \
                      ┌─ /r/registry/src/index/unicode-ident-1.0.27/Cargo.toml:36:36\n   \
                      │\n36 │ license = \"(MIT OR Apache-2.0) AND Unicode-3.0\"\n   \
                      │                                    -----------\n\n\
                      error: failed to satisfy license requirements\n   \
                      ┌─ /r/registry/src/index/unicode-properties-0.1.5/Cargo.toml:43:36\n\
                      43 │ license = \"(MIT OR Apache-2.0) AND Unicode-3.0\"\n\
                      [ERROR] encountered 2 errors resolving licenses, unable to generate output\n";
        assert_eq!(
            rejected_summary(stderr),
            "a license outside about.toml's accepted list: \
             unicode-ident-1.0.27 ((MIT OR Apache-2.0) AND Unicode-3.0), \
             unicode-properties-0.1.5 ((MIT OR Apache-2.0) AND Unicode-3.0)"
        );
        assert_eq!(
            rejected_summary("x\n[ERROR] failed to read config\n"),
            "[ERROR] failed to read config"
        );
    }

    #[test]
    fn npm_imports_are_the_bare_specifiers() {
        let ts = "import { a } from \"./dom\";\n\
                  import type { T } from \"typed-only\";\n\
                  import {\n  b,\n} from 'left-pad';\n\
                  export { c } from \"../up\";\n\
                  import \"side-effect\";\n\
                  const m = await import(\"lazy-pkg\"); // import(\"./x\")\n\
                  const g = await import(glueUrl);\n\
                  // import { x } from \"commented\";\n";
        assert_eq!(npm_imports(ts), ["left-pad", "side-effect", "lazy-pkg"]);
    }

    #[test]
    fn the_loader_bundles_no_npm_package() -> anyhow::Result<()> {
        let modules = loader_modules(&workspace_root())?;
        assert!(modules.len() > 3, "{} modules", modules.len());
        for (file, text) in &modules {
            assert_eq!(npm_imports(text), Vec::<String>::new(), "{file}");
        }
        Ok(())
    }

    #[test]
    fn ship_puts_the_licenses_and_the_notices_in_a_folder() -> anyhow::Result<()> {
        let dir = std::env::temp_dir().join(format!("xtask-ship-{}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        ship(&dir)?;
        let notices = std::fs::read_to_string(dir.join(FILE_NAME))?;
        let mit = std::fs::read_to_string(dir.join("LICENSE-MIT"))?;
        let apache = std::fs::metadata(dir.join("LICENSE-APACHE"))?.len();
        std::fs::remove_dir_all(&dir)?;
        assert!(notices.contains("<h2 id=\"fonts\">Fonts</h2>"));
        assert!(notices.contains("wasm-bindgen "), "a crate of the wasm");
        assert!(mit.contains("the Mat4 Lab authors"));
        assert!(apache > 10_000);
        Ok(())
    }

    /// The real check, run with about.toml's list less one license that a
    /// shipped crate needs: cargo-about fails and the error names the crate.
    /// (Needs cargo-about: installed on first use, like `cargo xtask notices`.)
    #[test]
    fn a_license_outside_the_allow_list_fails_the_check_naming_the_crate() -> anyhow::Result<()> {
        ensure_cargo_about()?;
        let root = workspace_root();
        let real = std::fs::read_to_string(root.join("about.toml"))?;
        assert!(
            real.contains("\"Unicode-3.0\","),
            "the test's premise left about.toml"
        );
        let narrowed = real.replace("\"Unicode-3.0\",", "");
        let dir = std::env::temp_dir().join(format!("xtask-about-{}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        let config = dir.join("about.toml");
        std::fs::write(&config, narrowed)?;
        let result = gather(&root, &config, PRODUCTS[0]);
        let _ = std::fs::remove_dir_all(&dir);
        let Err(e) = result else {
            panic!("the check passed without Unicode-3.0 in the accepted list");
        };
        let text = format!("{e:#}");
        assert!(
            text.contains("accepted list: unicode-ident-"),
            "names the crate: {text}"
        );
        Ok(())
    }
}
