//! `cargo xtask bench [--runs N] [--phone-runs N] [--no-native] [--soak-seconds S] [--soak-only]`: measures the
//! widget on this machine against a bare egui app built the same way, and writes
//! `BENCHMARKS.md` (issue #7); and the soak of issue #8: 20 animating widgets on one
//! page for S seconds (default 300), memory after the first minute and at the end.
//!
//! Steps: build the site (the three wasm builds) and the bare app (`bare/`), write
//! the benchmark pages (`bench/`), all into `target/bench-site/`, serve it, then run
//! `tests/bench.mjs` in headless Chromium once per backend (the tests' flags:
//! SwiftShader WebGPU, and no WebGPU so WebGL2). Each browser figure is measured
//! in `N` runs (default 5), each in a fresh browser, and reported as
//! min / median / max. The first frames on an emulated phone (`tests/phone.mjs`;
//! issue 34, item 9) are measured in `--phone-runs` runs (default 3) of their own.
//! Bytes are exact and the same in every run.

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use anyhow::{Context as _, anyhow, bail};
use serde_json::Value;

use crate::build::{self, BACKENDS, BARE, PathBytes, VARIANTS};
use crate::process::workspace_root;

/// BENCHMARKS.md's title.
const TITLE: &str = "# Benchmarks";
/// The section headings of one run's report, in order.
const BYTES_SECTION: &str = "## Bytes a page downloads (loader + glue JS + wasm)";
const BROWSER_SECTION: &str = "## In the browser (min / median / max)";
const NATIVE_SECTION: &str =
    "## Native: egui's frame CPU time, animating (ms per frame, min / median / max)";
const TARGETS_SECTION: &str = "## Targets (medians)";
/// The heading of the soak's section (replaced alone by `--soak-only`).
const SOAK_SECTION: &str = "## Soak: 20 animating widgets (issue #8)";
/// Every heading the bench writes. BENCHMARKS.md holds the latest run and
/// nothing else: a heading not in this list, and all that follows it, is
/// dropped at the next run (conclusions go to docs/performance.md, which
/// outlives the runs; the measurements behind them go in commit bodies).
const HEADINGS: [&str; 6] = [
    TITLE,
    BYTES_SECTION,
    BROWSER_SECTION,
    NATIVE_SECTION,
    TARGETS_SECTION,
    SOAK_SECTION,
];
/// The most BENCHMARKS.md may hold (bytes): a newcomer reads it in minutes.
const MAX_BYTES: usize = 15_000;
/// The soak's bound: each memory figure at the end within this many percent of its value after the first minute.
const SOAK_BOUND_PCT: f64 = 10.0;
const USAGE: &str = "usage: cargo xtask bench [--runs N] [--phone-runs N] [--no-native] [--soak-seconds S] [--soak-only]";

/// The benchmark pages, written to `dist/bench/` (no inline script or style: the
/// server sends the same strict CSP as for the demo).
const PAGES: [(&str, &str); 6] = [
    ("bench.css", BENCH_CSS),
    ("one.html", ONE_HTML),
    ("heavy.html", HEAVY_HTML),
    ("idle.html", IDLE_HTML),
    ("offscreen.html", OFFSCREEN_HTML),
    ("ten.html", ""),
];

// Two columns of 600 × 400 widgets: the ten-widget page fits the benchmark's
// 1240 × 2200 viewport, so every widget starts (the loader starts widgets as
// they come near the viewport).
const BENCH_CSS: &str = "body { margin: 0; font: 16px system-ui, sans-serif; }\n\
main { padding: 8px; display: grid; grid-template-columns: repeat(2, 600px); gap: 4px; align-items: start; }\n\
.w { width: 600px; height: 400px; }\n\
.big { grid-column: span 2; width: 960px; height: 540px; }\n\
.spacer { grid-column: span 2; height: 6000px; }\n";

const ONE_HTML: &str = r#"<div class="w" data-mat4lab data-lesson="axis-angle"></div>"#;
// The animating lesson: axis-angle is the one that animates continuously (its
// sweep redraws the matrices, the checks and the 3D view every frame); explore
// only animates while a replay runs.
const HEAVY_HTML: &str =
    r#"<div class="w big" data-mat4lab data-lesson="axis-angle" data-animate="true"></div>"#;
const IDLE_HTML: &str =
    r#"<div class="w" data-mat4lab data-lesson="axis-angle" data-animate="false"></div>"#;
const OFFSCREEN_HTML: &str = r#"<div class="w" data-mat4lab data-lesson="axis-angle" data-animate="true"></div>
<div class="spacer"></div>"#;

/// The lessons of the ten-widget page, in order.
const TEN_LESSONS: [&str; 10] = [
    "axis-angle",
    "multiply",
    "homogeneous",
    "inverse",
    "basis",
    "explore",
    "axis-angle",
    "multiply",
    "homogeneous",
    "basis",
];

fn page(title: &str, body: &str) -> String {
    format!(
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{title}</title>\n<link rel=\"icon\" href=\"../favicon.svg\" type=\"image/svg+xml\">\n\
         <link rel=\"stylesheet\" href=\"bench.css\">\n\
         <script type=\"module\" src=\"../mat4lab.js\"></script>\n</head>\n\
         <body>\n<main>\n{body}\n</main>\n</body>\n</html>\n"
    )
}

/// `text` with the one occurrence of `from` replaced by `to`; an error naming
/// `what` when `from` is not there exactly once (the page changed under the bench).
fn replace_once(text: &str, from: &str, to: &str, what: &str) -> anyhow::Result<String> {
    match text.matches(from).count() {
        1 => Ok(text.replacen(from, to, 1)),
        n => bail!("the demo page's floor: expected {what} (`{from}`) once, found it {n} times"),
    }
}

/// The floor of the demo page's first frame: the demo page (`index_html`, its
/// text, code blocks, boxes and iframe, on the same stylesheet) with the bare app
/// in the first widget's box instead of the widgets. Written at the site's root as
/// `bare-demo.html`, beside `index.html`. Its iframe shows [`floor_embed_page`]:
/// the demo page's iframe holds an off-screen widget that does not start before
/// the first frame, so its floor is the same document without the loader.
///
/// The demo page's excess over the bare app's page is then split in two: what
/// the page itself costs the browser (its layout, and on this machine
/// SwiftShader compiling the pipelines that draw its text and borders, in the
/// GPU process that also starts WebGPU), and what the widgets cost.
fn floor_demo_page(index_html: &str) -> anyhow::Result<String> {
    let mut s = replace_once(
        index_html,
        r#"<script type="module" src="mat4lab.js"></script>"#,
        r#"<script type="module" src="bare/bare.js"></script>"#,
        "the loader's script tag",
    )?;
    s = replace_once(
        &s,
        r#"<script type="module" src="demo.js"></script>"#,
        "",
        "the demo script's tag",
    )?;
    s = replace_once(
        &s,
        r#"<link rel="stylesheet" href="demo.css">"#,
        r#"<link rel="stylesheet" href="demo.css"><link rel="stylesheet" href="bench/floor.css">"#,
        "the demo stylesheet's link",
    )?;
    // The iframe element (the code blocks show one too, as text: `&lt;iframe`).
    let tag = s
        .find("<iframe ")
        .and_then(|at| s[at..].find('>').map(|end| at..at + end))
        .ok_or_else(|| {
            anyhow!("the demo page's floor: expected an <iframe> element, found none")
        })?;
    let iframe = replace_once(
        &s[tag.clone()],
        r#"src="embed.html?"#,
        r#"src="bench/embed-floor.html?"#,
        "the iframe's embed.html",
    )?;
    s.replace_range(tag, &iframe);
    // The widgets' boxes stay (the same layout), as plain boxes.
    let widget = r#"class="widget" data-mat4lab"#;
    if !s.contains(widget) {
        bail!("the demo page's floor: expected data-mat4lab widgets (`{widget}`), found none");
    }
    s = s.replace(widget, r#"class="widget""#);
    // The bare app goes into the first box.
    let first = s
        .find(r#"class="widget""#)
        .and_then(|at| s[at..].find("></div>").map(|end| at + end + 1))
        .ok_or_else(|| {
            anyhow!("the demo page's floor: no empty widget box (`class=\"widget\" …></div>`)")
        })?;
    s.insert_str(first, r#"<div id="app"></div>"#);
    Ok(s)
}

/// The floor page's iframe document: `embed.html` (`embed_html`) without its
/// script and the loader's preload, from `bench/` (see [`floor_demo_page`]).
fn floor_embed_page(embed_html: &str) -> anyhow::Result<String> {
    let s = replace_once(
        embed_html,
        r#"<script type="module" src="embed.js"></script>"#,
        "",
        "embed.html's script tag",
    )?;
    let s = replace_once(
        &s,
        r#"<link rel="modulepreload" href="mat4lab.js">"#,
        "",
        "embed.html's preload of the loader",
    )?;
    let s = replace_once(
        &s,
        r#"href="embed.css""#,
        r#"href="../embed.css""#,
        "embed.html's stylesheet",
    )?;
    replace_once(
        &s,
        r#"href="favicon.svg""#,
        r#"href="../favicon.svg""#,
        "embed.html's icon",
    )
}

/// The bare app fills its box on the floor page, as a widget's canvas does.
const FLOOR_CSS: &str = "#app, #app canvas { display: block; width: 100%; height: 100%; }\n";

/// Writes the demo page's floor (`bare-demo.html`, `bench/embed-floor.html`,
/// `bench/floor.css`) into the site `dist` from its `index.html` and `embed.html`.
fn write_floor_pages(dist: &Path) -> anyhow::Result<()> {
    let read = |name: &str| {
        std::fs::read_to_string(dist.join(name))
            .with_context(|| format!("reading {name} of the site"))
    };
    let pages = [
        ("bare-demo.html", floor_demo_page(&read("index.html")?)?),
        (
            "bench/embed-floor.html",
            floor_embed_page(&read("embed.html")?)?,
        ),
        ("bench/floor.css", FLOOR_CSS.to_owned()),
    ];
    for (name, text) in pages {
        std::fs::write(dist.join(name), text).with_context(|| format!("writing {name}"))?;
    }
    Ok(())
}

fn write_pages(dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    for (name, body) in PAGES {
        let text = match name {
            "bench.css" => body.to_owned(),
            "ten.html" => {
                let widgets: Vec<String> = TEN_LESSONS
                    .iter()
                    .map(|l| format!(r#"<div class="w" data-mat4lab data-lesson="{l}"></div>"#))
                    .collect();
                page("Mat4 Lab bench: ten widgets", &widgets.join("\n"))
            }
            _ => page(&format!("Mat4 Lab bench: {name}"), body),
        };
        std::fs::write(dir.join(name), text).with_context(|| format!("writing {name}"))?;
    }
    Ok(())
}

/// `cargo xtask bench [--runs N] [--phone-runs N] [--no-native] [--soak-seconds S] [--soak-only]`.
///
/// `--soak-only` runs just the soak and replaces only its section of BENCHMARKS.md.
pub fn bench_command(args: &[String]) -> anyhow::Result<()> {
    let mut runs: u32 = 5;
    let mut phone_runs: u32 = 3;
    let mut native = true;
    let mut soak_seconds: u32 = 300;
    let mut soak_only = false;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            // The native step builds the widget natively in release (minutes).
            "--no-native" => native = false,
            "--runs" => {
                let v = it.next().ok_or_else(|| anyhow!("--runs needs a number"))?;
                runs = v
                    .parse()
                    .with_context(|| format!("--runs expects a number, got '{v}'"))?;
            }
            "--phone-runs" => {
                let v = it
                    .next()
                    .ok_or_else(|| anyhow!("--phone-runs needs a number"))?;
                phone_runs = v
                    .parse()
                    .with_context(|| format!("--phone-runs expects a number, got '{v}'"))?;
            }
            "--soak-seconds" => {
                let v = it
                    .next()
                    .ok_or_else(|| anyhow!("--soak-seconds needs a number"))?;
                soak_seconds = v
                    .parse()
                    .with_context(|| format!("--soak-seconds expects a number, got '{v}'"))?;
            }
            "--soak-only" => soak_only = true,
            other => bail!("unknown argument '{other}' ({USAGE})"),
        }
    }
    if runs == 0 {
        bail!("--runs must be at least 1");
    }
    if soak_only {
        if soak_seconds < 2 {
            bail!("--soak-only needs --soak-seconds of at least 2");
        }
        return soak_only_command(soak_seconds);
    }
    let root = workspace_root();
    // A site of its own: `cargo xtask build` or `test` run meanwhile rebuild dist/.
    let dist = crate::process::target_dir().join("bench-site");
    build::build_into(&dist)?;
    build::build_app(&BARE, &dist)?;
    write_pages(&dist.join("bench"))?;
    write_floor_pages(&dist)?;
    let sizes = build::sizes(&dist)?;
    let mut paths = build::page_bytes(&sizes)?;
    for v in &VARIANTS {
        let files = build::path_files(&BARE, "bare/bare.js", v.name, &sizes);
        let mut p = build::path_bytes(&sizes, files, v)?;
        p.name = format!("bare {}", v.name);
        p.budget = None;
        paths.push(p);
    }

    crate::process::npm_install(&root.join("tests"))?;
    let url = crate::serve::spawn(dist)?;
    let browser = run_bench_mjs(&url, runs, phone_runs, soak_seconds)?;
    let native = if native {
        println!("\n==> native frame CPU (cargo run --release -p bare-egui --example frame_cpu)");
        native_frame_cpu(runs).unwrap_or_else(|e| {
            eprintln!("xtask bench: native frame CPU not measured: {e:#}");
            serde_json::json!({ "error": format!("{e:#}") })
        })
    } else {
        serde_json::json!({ "error": "skipped (--no-native)" })
    };
    // Every run's figures, for checking a table or a verdict against them.
    let raw = crate::process::target_dir().join("bench-runs.json");
    let runs_json = serde_json::json!({ "browser": &browser, "native": &native });
    std::fs::write(&raw, serde_json::to_string_pretty(&runs_json)?)
        .with_context(|| format!("writing {}", raw.display()))?;
    let file = root.join("BENCHMARKS.md");
    let old = std::fs::read_to_string(&file).unwrap_or_default();
    // Without a soak this run (`--soak-seconds 0`), the last measured one stays.
    let soak = if soak_seconds == 0 && section_range(&old, SOAK_SECTION).is_some() {
        None
    } else {
        Some(soak_section(&browser, &soak_stamp("cargo xtask bench"))?)
    };
    let report = assemble(
        report(runs, &paths, &browser, &native)?,
        &old,
        soak.as_deref(),
    );
    warn_if_too_long(&report);
    std::fs::write(&file, &report).with_context(|| format!("writing {}", file.display()))?;
    println!("\n{report}");
    println!("xtask bench: wrote {}", file.display());
    Ok(())
}

/// Runs `tests/bench.mjs` for each backend against `url` and returns its JSON.
fn run_bench_mjs(
    url: &str,
    runs: u32,
    phone_runs: u32,
    soak_seconds: u32,
) -> anyhow::Result<Vec<Value>> {
    let root = workspace_root();
    let mut out_values = Vec::new();
    for backend in BACKENDS {
        println!(
            "\n==> bench in Chromium ({}), {runs} runs, {phone_runs} on a phone, soak {soak_seconds} s",
            backend
        );
        let out = Command::new("node")
            .current_dir(root.join("tests"))
            .arg("bench.mjs")
            .env("MAT4LAB_URL", url)
            .env("MAT4LAB_GPU", backend)
            .env("BENCH_RUNS", runs.to_string())
            .env("BENCH_PHONE_RUNS", phone_runs.to_string())
            .env("BENCH_SOAK_S", soak_seconds.to_string())
            .output()
            .context("running node tests/bench.mjs")?;
        eprint!("{}", String::from_utf8_lossy(&out.stderr));
        if !out.status.success() {
            bail!("tests/bench.mjs ({}) failed ({})", backend, out.status);
        }
        let text = String::from_utf8_lossy(&out.stdout);
        let last = text.lines().last().unwrap_or_default();
        let value: Value = serde_json::from_str(last)
            .with_context(|| format!("tests/bench.mjs printed no JSON: {text}"))?;
        out_values.push(value);
    }
    Ok(out_values)
}

/// `--soak-only`: builds the site, runs the soak on each backend and replaces the
/// soak's section of BENCHMARKS.md (the rest of the last run's report is kept;
/// anything the bench does not write is dropped).
fn soak_only_command(soak_seconds: u32) -> anyhow::Result<()> {
    let root = workspace_root();
    let dist = crate::process::target_dir().join("bench-site");
    build::build_into(&dist)?;
    crate::process::npm_install(&root.join("tests"))?;
    let url = crate::serve::spawn(dist)?;
    let browser = run_bench_mjs(&url, 0, 0, soak_seconds)?;
    let section = soak_section(&browser, &soak_stamp("cargo xtask bench --soak-only"))?;
    let file = root.join("BENCHMARKS.md");
    let old = std::fs::read_to_string(&file).unwrap_or_default();
    let text = splice_section(generated_only(&old), SOAK_SECTION, &section);
    warn_if_too_long(&text);
    std::fs::write(&file, &text).with_context(|| format!("writing {}", file.display()))?;
    println!("\n{section}");
    println!("xtask bench: wrote the soak section of {}", file.display());
    Ok(())
}

/// The short hash of the checked-out commit ("unknown" without git).
fn head_commit() -> String {
    command_text("git", &["rev-parse", "--short", "HEAD"])
}

/// The date and time now, as BENCHMARKS.md writes it: `2026-12-18 18:18 UTC`.
fn utc_now() -> String {
    command_text("date", &["-u", "+%Y-%m-%d %H:%M UTC"])
}

/// What the soak's section says of its run: when, on which commit, by `command`.
fn soak_stamp(command: &str) -> String {
    format!("{}, commit {}, by `{command}`", utc_now(), head_commit())
}

/// Where the section that starts at `heading` is in `text`: up to the next `## `
/// heading, or the end.
fn section_range(text: &str, heading: &str) -> Option<std::ops::Range<usize>> {
    let at = text.find(heading)?;
    let rest = &text[at + heading.len()..];
    let end = rest
        .find("\n## ")
        .map_or(text.len(), |i| at + heading.len() + i + 1);
    Some(at..end)
}

/// The part of `text` (BENCHMARKS.md as it was) that the bench wrote: up to the
/// first heading not in [`HEADINGS`], such as a notes section added by hand.
fn generated_only(text: &str) -> &str {
    let mut at = 0;
    for line in text.split_inclusive('\n') {
        if line.starts_with('#') && !HEADINGS.contains(&line.trim_end()) {
            return &text[..at];
        }
        at += line.len();
    }
    text
}

/// Says so when BENCHMARKS.md would exceed [`MAX_BYTES`] (it is still written).
fn warn_if_too_long(text: &str) {
    if text.len() > MAX_BYTES {
        eprintln!(
            "xtask bench: BENCHMARKS.md is {} bytes, over its {MAX_BYTES}: trim the report's rows",
            text.len()
        );
    }
}

/// BENCHMARKS.md from this run's `report` and the file as it was (`old`): then
/// the soak's section, this run's (`soak`) or else the last measured one from
/// `old`. Nothing else of `old` is kept (see [`HEADINGS`]). One blank line
/// between sections.
fn assemble(mut report: String, old: &str, soak: Option<&str>) -> String {
    let mut add = |section: &str| {
        report.truncate(report.trim_end().len());
        report.push_str("\n\n");
        report.push_str(section.trim_end());
        report.push('\n');
    };
    let old = generated_only(old);
    let last_soak = section_range(old, SOAK_SECTION).map(|range| &old[range]);
    if let Some(section) = soak.or(last_soak) {
        add(section);
    }
    report
}

/// `text` with the section that starts at `heading` (see [`section_range`])
/// replaced by `section`; without one, `section` goes at the end.
fn splice_section(text: &str, heading: &str, section: &str) -> String {
    if let Some(range) = section_range(text, heading) {
        return format!("{}{section}{}", &text[..range.start], &text[range.end..]);
    }
    format!("{text}\n{section}")
}

fn soak_number(soak: &Value, key: &str) -> Option<f64> {
    soak.get(key).and_then(Value::as_f64)
}

/// The soak's section of BENCHMARKS.md, from each backend's `soak` figures;
/// `stamp` says when, on which commit and by which command it was measured.
fn soak_section(browser: &[Value], stamp: &str) -> anyhow::Result<String> {
    let mut s = String::new();
    writeln!(s, "{SOAK_SECTION}\n")?;
    let soaks: Vec<(&str, &Value)> = browser
        .iter()
        .filter_map(|b| Some((b.get("backend")?.as_str()?, b.get("soak")?)))
        .collect();
    let Some((_, any)) = soaks.first() else {
        writeln!(s, "Not measured (`--soak-seconds 0`).\n")?;
        return Ok(s);
    };
    let widgets = soak_number(any, "widgets").unwrap_or(0.0);
    writeln!(
        s,
        "{widgets:.0} axis-angle widgets (the lesson that animates), all playing, on one page \
         (`tests/soak.mjs`: a grid of 310 × 235 px widgets in a 1600 × 1000 viewport, so every \
         widget is on screen: the loader holds the frames of off-screen widgets); one run per \
         backend of {:.0} s, first sample at {:.0} s. Memory after a forced garbage collection: \
         the JS heap (CDP `Runtime.getHeapUsage`) and the wasm memory of the widgets' instance \
         (it never shrinks, so a leak in the Rust heap shows as growth). On WebGL2 a browser \
         keeps 16 WebGL contexts per page, so the loader pauses the widgets beyond that (state \
         and API kept, no drawing, a click resumes one); they still answer `matrix()`.",
        soak_number(any, "seconds").unwrap_or(0.0),
        soak_number(any, "first_at_s").unwrap_or(0.0),
    )?;
    // A run without a soak keeps this section: the stamp says which run it is.
    writeln!(s, "\nMeasured {stamp}.")?;
    writeln!(s)?;
    let mut header = "| figure |".to_owned();
    let mut rule = "|---|".to_owned();
    for (name, _) in &soaks {
        write!(header, " {name} |")?;
        rule.push_str("---:|");
    }
    writeln!(s, "{header}\n{rule}")?;
    let rows: [(&str, &str, f64, usize); 11] = [
        (
            "JS heap after the first minute (MB)",
            "js_heap_first_bytes",
            1e-6,
            2,
        ),
        ("JS heap at the end (MB)", "js_heap_end_bytes", 1e-6, 2),
        ("JS heap change (%)", "js_heap_change_pct", 1.0, 1),
        (
            "wasm memory after the first minute (MB)",
            "wasm_first_bytes",
            1e-6,
            1,
        ),
        ("wasm memory at the end (MB)", "wasm_end_bytes", 1e-6, 1),
        ("wasm memory change (%)", "wasm_change_pct", 1.0, 1),
        (
            "widgets answering matrix() at the end",
            "answered_matrix",
            1.0,
            0,
        ),
        (
            "widgets that drew after the first sample",
            "drew_after_first_sample",
            1.0,
            0,
        ),
        ("widgets paused (WebGL context limit)", "paused", 1.0, 0),
        ("restarts", "restarts", 1.0, 0),
        (
            "frames per widget after the first sample",
            "frames_per_widget",
            1.0,
            0,
        ),
    ];
    for (label, key, scale, digits) in rows {
        let mut line = format!("| {label} |");
        for (_, soak) in &soaks {
            let cell = soak_number(soak, key)
                .map_or("n/a".to_owned(), |x| format!("{:.digits$}", x * scale));
            write!(line, " {cell} |")?;
        }
        writeln!(s, "{line}")?;
    }
    writeln!(s, "\n| target | backend | measured | |\n|---|---|---:|---|")?;
    for (name, soak) in &soaks {
        let heap = soak_number(soak, "js_heap_change_pct");
        let wasm = soak_number(soak, "wasm_change_pct");
        let within = heap
            .zip(wasm)
            .map(|(h, w)| h.abs() <= SOAK_BOUND_PCT && w.abs() <= SOAK_BOUND_PCT);
        let fmt = |x: Option<f64>| x.map_or("n/a".to_owned(), |x| format!("{x:+.1}%"));
        writeln!(
            s,
            "| memory within {SOAK_BOUND_PCT:.0}% of its value after the first minute | {name} | heap {}, wasm {} | {} |",
            fmt(heap),
            fmt(wasm),
            verdict(within)
        )?;
        let answered = soak_number(soak, "answered_matrix");
        writeln!(
            s,
            "| every widget answers matrix() at the end | {name} | {}/{widgets:.0} | {} |",
            answered.map_or("n/a".to_owned(), |a| format!("{a:.0}")),
            verdict(answered.map(|a| (a - widgets).abs() < 0.5))
        )?;
    }
    writeln!(s)?;
    Ok(s)
}

/// egui's frame CPU time natively, the animating axis-angle lesson against the bare app
/// (`crates/bare-egui/examples/frame_cpu.rs`, release profile, lavapipe).
fn native_frame_cpu(runs: u32) -> anyhow::Result<Value> {
    let out = Command::new(crate::process::cargo())
        .current_dir(workspace_root())
        .args([
            "run",
            "--release",
            "-p",
            "bare-egui",
            "--example",
            "frame_cpu",
            "--",
            &runs.to_string(),
            "300",
        ])
        .env("WGPU_BACKEND", "vulkan")
        .stderr(std::process::Stdio::inherit())
        .output()
        .context("running the frame_cpu example")?;
    if !out.status.success() {
        bail!("the frame_cpu example failed ({})", out.status);
    }
    let text = String::from_utf8_lossy(&out.stdout);
    serde_json::from_str(text.lines().last().unwrap_or_default())
        .with_context(|| format!("the frame_cpu example printed no JSON: {text}"))
}

/// Min, median and max of `values`.
fn stats(values: &[f64]) -> Option<(f64, f64, f64)> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let median = if n % 2 == 1 {
        v[n / 2]
    } else {
        f64::midpoint(v[n / 2 - 1], v[n / 2])
    };
    Some((v[0], median, v[n - 1]))
}

fn numbers(run: &Value, key: &str) -> Vec<f64> {
    run.get(key)
        .and_then(Value::as_array)
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default()
}

fn median(run: &Value, key: &str) -> Option<f64> {
    stats(&numbers(run, key)).map(|(_, m, _)| m)
}

/// The ratios `a / b` run by run, as min / median / max; `None` unless both
/// have a figure for every run. A floor that drifts from run to run cancels out
/// here; noise of each single load does not (docs/performance.md).
fn paired_ratios(run: &Value, a: &str, b: &str) -> Option<(f64, f64, f64)> {
    let (a, b) = (numbers(run, a), numbers(run, b));
    if a.len() != b.len() || b.iter().any(|&x| x <= 0.0) {
        return None;
    }
    let ratios: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x / y).collect();
    stats(&ratios)
}

/// A "run by run" cell: the per-run ratios' min / median / max, or "n/a".
fn run_by_run(ratios: Option<(f64, f64, f64)>) -> String {
    ratios.map_or("n/a".to_owned(), |(lo, mid, hi)| {
        format!("{lo:.2} / {mid:.2} / {hi:.2} ×")
    })
}

fn cell(run: &Value, key: &str, scale: f64, digits: usize) -> String {
    match stats(&numbers(run, key)) {
        Some((lo, mid, hi)) => format!(
            "{:.digits$} / {:.digits$} / {:.digits$}",
            lo * scale,
            mid * scale,
            hi * scale
        ),
        None => "n/a".to_owned(),
    }
}

fn command_text(program: &str, args: &[&str]) -> String {
    Command::new(program)
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
        .unwrap_or_else(|| "unknown".to_owned())
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".to_owned());
    let cores = std::thread::available_parallelism().map_or(0, std::num::NonZero::get);
    let mem = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("MemTotal"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map_or_else(
            || "?".to_owned(),
            |kb| format!("{:.1} GiB", kb / 1024.0 / 1024.0),
        );
    format!(
        "{cpu}, {cores} cores, {mem} RAM; {}; {}",
        command_text("/usr/bin/chromium", &["--version"]),
        command_text("rustc", &["--version"])
    )
}

fn verdict(ok: Option<bool>) -> &'static str {
    match ok {
        Some(true) => "met",
        Some(false) => "NOT met",
        None => "not measured",
    }
}

/// A row of the targets table: target, measured, run by run, verdict.
type Line = (&'static str, String, String, String);

/// The verdict of a target that issue #30 retired: the figure stays in the
/// table, and what it would have said is kept in brackets.
fn retired(verdict: &str) -> String {
    format!("retired, figure only ({verdict})")
}

/// The verdict on a ratio target (`ratio ≤ limit`) from the ratio of the
/// medians and the median of the run-by-run ratios: "met" when both are
/// within it, "NOT met" when neither is, "unsettled" when they disagree (then
/// this machine's noise decides, and a rerun can flip it). Without run-by-run
/// ratios, the ratio of the medians decides alone.
fn ratio_verdict(ratio: Option<f64>, by_run: Option<(f64, f64, f64)>, limit: f64) -> &'static str {
    let Some(ratio) = ratio else {
        return verdict(None);
    };
    match by_run.map(|(_, mid, _)| mid <= limit) {
        Some(by_run_ok) if by_run_ok != (ratio <= limit) => "unsettled",
        _ => verdict(Some(ratio <= limit)),
    }
}

/// The BENCHMARKS.md text.
fn report(
    runs: u32,
    paths: &[PathBytes],
    browser: &[Value],
    native: &Value,
) -> anyhow::Result<String> {
    let mut s = String::new();
    let commit = head_commit();
    let dirty = command_text("git", &["status", "--porcelain", "--untracked-files=no"]);
    let date = utc_now();
    let phone_runs = browser
        .iter()
        .filter_map(|b| b.get("phone_runs")?.as_u64())
        .max()
        .unwrap_or(0);
    writeln!(s, "{TITLE}\n")?;
    writeln!(
        s,
        "Written by `cargo xtask bench` (issue #7); rerun it to refresh. Browser figures are \
         min / median / max over {runs} runs in headless Chromium with the browser tests' flags: \
         SwiftShader WebGPU, and no WebGPU (so WebGL2, on SwiftShader GL). Each first-frame page \
         (demo, one widget, bare, bare on the demo page, ten widgets) is the only page of a fresh browser (empty \
         profile, no cache), in alternating order; the per-frame and frame-request figures share \
         one fresh browser per run and are taken after 5 s of warm-up (V8's optimizing tier). \
         \"bare\" is `crates/bare-egui`, a heading, a label and a slider on the same eframe, \
         wgpu, profile and wasm-bindgen steps: the floor of any egui app here. \
         \"bare on the demo page\" (`bare-demo.html`) is the demo page itself, its text, \
         code, boxes and iframe, with the bare app in the first widget's box and no widget: \
         the floor of that page, which the issue's demo-page target does not use (it compares \
         with the bare app's page, which has no text). \
         \"Main thread per frame\" is measured twice, over the same window (CDP's \
         `Performance.getMetrics`): task time, the wall-clock time of the main thread's tasks, \
         which includes the time the thread was descheduled inside them (on 2 shared cores, \
         often while the GPU process draws), and CPU time (`ThreadTime`), what the main thread \
         actually ran. \"On a phone\": a mid-range phone emulated (`tests/phone.mjs`), a \
         390 × 844 viewport, the page's CPU 4 × slower (CDP `Emulation.setCPUThrottlingRate`) \
         and 10 Mbit/s each way with 40 ms latency (`Network.emulateNetworkConditions`), each \
         page the only one of a fresh browser, alternating, in {phone_runs} runs of their own.\n"
    )?;
    writeln!(s, "- Machine: {}", machine())?;
    writeln!(s, "- Date: {date}")?;
    writeln!(
        s,
        "- Commit: {commit}{}\n",
        if dirty.is_empty() || dirty == "unknown" {
            ""
        } else {
            " (with uncommitted changes)"
        }
    )?;

    writeln!(s, "{BYTES_SECTION}\n")?;
    writeln!(s, "| path | raw | gzip | budget (gzip) |")?;
    writeln!(s, "|---|---:|---:|---:|")?;
    for p in paths {
        let budget = p.budget.map_or_else(String::new, |b| b.to_string());
        writeln!(s, "| {} | {} | {} | {budget} |", p.name, p.raw, p.gzip)?;
    }
    writeln!(s)?;

    writeln!(s, "{BROWSER_SECTION}\n")?;
    let mut header = "| figure |".to_owned();
    let mut rule = "|---|".to_owned();
    for b in browser {
        let name = b.get("backend").and_then(Value::as_str).unwrap_or("?");
        write!(header, " {name} |")?;
        rule.push_str("---|");
    }
    writeln!(s, "{header}\n{rule}")?;
    let rows: [(&str, &str, f64, usize); 19] = [
        (
            "first frame, demo page (ms from navigation)",
            "demo_first_frame_ms",
            1.0,
            0,
        ),
        (
            "first frame, one-widget page (ms)",
            "one_first_frame_ms",
            1.0,
            0,
        ),
        ("first frame, bare app (ms)", "bare_first_frame_ms", 1.0, 0),
        (
            "first frame on a phone, `embed.html?lesson=axis-angle` (ms; see above)",
            "phone_embed_first_frame_ms",
            1.0,
            0,
        ),
        (
            "first frame on a phone, bare app (ms)",
            "phone_bare_first_frame_ms",
            1.0,
            0,
        ),
        (
            "first frame, bare app on the demo page's text, boxes and iframe (ms; `bare-demo.html`)",
            "bare_demo_first_frame_ms",
            1.0,
            0,
        ),
        (
            "main thread per frame, axis-angle animating (ms)",
            "heavy_main_thread_ms_per_frame",
            1.0,
            2,
        ),
        (
            "main thread CPU per frame, axis-angle animating (ms; thread time)",
            "heavy_main_thread_cpu_ms_per_frame",
            1.0,
            2,
        ),
        (
            "frames per second, axis-angle animating",
            "heavy_fps",
            1.0,
            1,
        ),
        (
            "main thread per frame, bare animating (ms)",
            "bare_main_thread_ms_per_frame",
            1.0,
            2,
        ),
        (
            "main thread CPU per frame, bare animating (ms; thread time)",
            "bare_main_thread_cpu_ms_per_frame",
            1.0,
            2,
        ),
        ("frames per second, bare animating", "bare_fps", 1.0, 1),
        (
            "frames requested per second, idle widget",
            "idle_raf_per_s",
            1.0,
            1,
        ),
        (
            "frames requested per second, off-screen animating widget",
            "offscreen_raf_per_s",
            1.0,
            1,
        ),
        (
            "ten-widget page: all drawn (ms from navigation)",
            "ten_all_drawn_ms",
            1.0,
            0,
        ),
        (
            "ten-widget page: JS heap (MB)",
            "ten_js_heap_bytes",
            1e-6,
            1,
        ),
        (
            "ten-widget page: wasm memory (MB)",
            "ten_wasm_memory_bytes",
            1e-6,
            1,
        ),
        ("widgets on the ten-widget page", "ten_widgets", 1.0, 0),
        (
            "ten-widget page: GPU process main thread busy, until 1 s after all drawn (ms; a traced load of its own)",
            "ten_gpu_main_busy_ms",
            1.0,
            0,
        ),
    ];
    for (label, key, scale, digits) in &rows {
        let mut line = format!("| {label} |");
        for b in browser {
            write!(line, " {} |", cell(b, key, *scale, *digits))?;
        }
        writeln!(s, "{line}")?;
    }
    writeln!(s)?;

    writeln!(s, "{NATIVE_SECTION}\n")?;
    if let Some(e) = native.get("error").and_then(Value::as_str) {
        writeln!(s, "Not measured: {e}\n")?;
    } else {
        writeln!(
            s,
            "UI pass + tessellation, no GPU paint, in an egui_kittest harness (which builds \
             the AccessKit tree each frame, for both apps), release profile; each run is the \
             mean of {} frames.\n",
            native
                .get("frames_per_run")
                .and_then(Value::as_u64)
                .unwrap_or(0)
        )?;
        writeln!(s, "| app | ms per frame |\n|---|---|")?;
        writeln!(
            s,
            "| axis-angle lesson | {} |",
            cell(native, "heavy_ms_per_frame", 1.0, 3)
        )?;
        writeln!(
            s,
            "| bare app | {} |\n",
            cell(native, "bare_ms_per_frame", 1.0, 3)
        )?;
    }

    writeln!(s, "{TARGETS_SECTION}\n")?;
    writeln!(
        s,
        "\"Measured\" is the ratio of the medians. \"Run by run\" is the same \
         ratio taken within each run (min / median / max), whose pages load \
         seconds apart: it cancels a floor that drifts between runs, not the \
         noise of each load. A ratio target is met when both the ratio of the \
         medians and the median run-by-run ratio are within it, NOT met when \
         neither is, and unsettled when they disagree: then this machine's \
         noise decides, and a rerun can flip it.\n"
    )?;
    writeln!(s, "| target | backend | measured | run by run | |")?;
    writeln!(s, "|---|---|---:|---:|---|")?;
    let heavy = median(native, "heavy_ms_per_frame");
    let bare = median(native, "bare_ms_per_frame");
    let native_ratio = heavy.zip(bare).map(|(h, b)| h / b);
    let native_by_run = paired_ratios(native, "heavy_ms_per_frame", "bare_ms_per_frame");
    writeln!(
        s,
        "| (figure) native frame CPU ≤ 1.5 × bare | native | {} | {} | {} |",
        native_ratio.map_or("n/a".to_owned(), |r| format!("{r:.2} ×")),
        run_by_run(native_by_run),
        retired(ratio_verdict(native_ratio, native_by_run, 1.5))
    )?;
    writeln!(
        s,
        "| native frame CPU < 2 ms | native | {} | | {} |",
        heavy.map_or("n/a".to_owned(), |h| format!("{h:.3} ms")),
        verdict(heavy.map(|h| h < 2.0))
    )?;
    for b in browser {
        let name = b.get("backend").and_then(Value::as_str).unwrap_or("?");
        let ratio = |a: &str, bare: &str| Some(median(b, a)? / median(b, bare)?);
        let first = ratio("demo_first_frame_ms", "bare_first_frame_ms");
        let first_one = ratio("one_first_frame_ms", "bare_first_frame_ms");
        let phone = ratio("phone_embed_first_frame_ms", "phone_bare_first_frame_ms");
        let first_same_page = ratio("demo_first_frame_ms", "bare_demo_first_frame_ms");
        let frame = ratio(
            "heavy_main_thread_ms_per_frame",
            "bare_main_thread_ms_per_frame",
        );
        let frame_cpu = ratio(
            "heavy_main_thread_cpu_ms_per_frame",
            "bare_main_thread_cpu_ms_per_frame",
        );
        let ten = ratio("ten_all_drawn_ms", "one_first_frame_ms");
        let idle = median(b, "idle_raf_per_s");
        let off = median(b, "offscreen_raf_per_s");
        let fmt =
            |x: Option<f64>, unit: &str| x.map_or("n/a".to_owned(), |x| format!("{x:.2}{unit}"));
        // Issue #30 retired some targets: kept as figures, their verdict says so.
        let figure = |(target, measured, by_run, verdict): Line| {
            (target, measured, by_run, retired(&verdict))
        };
        let retired_on = |backend: &str, line: Line| {
            if name == backend { figure(line) } else { line }
        };
        // (target, measured, run by run, verdict)
        let ratio_line =
            |target: &'static str, ratio: Option<f64>, a: &str, floor: &str, limit: f64| {
                let by_run = paired_ratios(b, a, floor);
                (
                    target,
                    fmt(ratio, " ×"),
                    run_by_run(by_run),
                    ratio_verdict(ratio, by_run, limit).to_owned(),
                )
            };
        let lines = [
            ratio_line(
                "first frame ≤ 1.25 × the bare app on the same page (demo page)",
                first_same_page,
                "demo_first_frame_ms",
                "bare_demo_first_frame_ms",
                1.25,
            ),
            figure(ratio_line(
                "(figure) first frame ≤ 1.25 × bare on its own page (demo page)",
                first,
                "demo_first_frame_ms",
                "bare_first_frame_ms",
                1.25,
            )),
            ratio_line(
                "first frame ≤ 1.25 × bare (one-widget page)",
                first_one,
                "one_first_frame_ms",
                "bare_first_frame_ms",
                1.25,
            ),
            ratio_line(
                "throttled first frame ≤ 1.25 × bare (phone, `embed.html`)",
                phone,
                "phone_embed_first_frame_ms",
                "phone_bare_first_frame_ms",
                1.25,
            ),
            retired_on(
                "webgpu",
                ratio_line(
                    "main thread per frame ≤ 1.5 × bare (task time)",
                    frame,
                    "heavy_main_thread_ms_per_frame",
                    "bare_main_thread_ms_per_frame",
                    1.5,
                ),
            ),
            retired_on(
                "webgpu",
                ratio_line(
                    "main thread per frame ≤ 1.5 × bare (CPU time)",
                    frame_cpu,
                    "heavy_main_thread_cpu_ms_per_frame",
                    "bare_main_thread_cpu_ms_per_frame",
                    1.5,
                ),
            ),
            (
                "zero frames requested by an idle widget",
                fmt(idle, " /s"),
                String::new(),
                verdict(idle.map(|x| x == 0.0)).to_owned(),
            ),
            (
                "zero frames requested by an off-screen widget",
                fmt(off, " /s"),
                String::new(),
                verdict(off.map(|x| x == 0.0)).to_owned(),
            ),
            retired_on(
                "webgl2",
                ratio_line(
                    "ten-widget page ready ≤ 2 × one widget",
                    ten,
                    "ten_all_drawn_ms",
                    "one_first_frame_ms",
                    2.0,
                ),
            ),
        ];
        for (target, measured, by_run, verdict) in lines {
            writeln!(
                s,
                "| {target} | {name} | {measured} | {by_run} | {verdict} |"
            )?;
        }
    }
    let errors: Vec<&str> = browser
        .iter()
        .filter_map(|b| b.get("errors").and_then(Value::as_array))
        .flatten()
        .filter_map(Value::as_str)
        .collect();
    if !errors.is_empty() {
        writeln!(s, "\nConsole errors during the runs:\n")?;
        for e in errors {
            writeln!(s, "- `{e}`")?;
        }
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_demo_floor_is_the_demo_page_with_the_bare_app_in_the_first_box() -> anyhow::Result<()> {
        let demo = include_str!("../../../index.html");
        let floor = floor_demo_page(demo)?;
        // No widget, no loader, no demo script: the bare app alone.
        assert!(!floor.contains(r#"class="widget" data-mat4lab"#), "{floor}");
        assert!(
            !floor.contains(r#"<script type="module" src="mat4lab.js">"#)
                && !floor.contains(r#"<script type="module" src="demo.js">"#)
        );
        assert_eq!(floor.matches(r#"src="bare/bare.js""#).count(), 1);
        assert_eq!(floor.matches(r#"<div id="app"></div>"#).count(), 1);
        // In the first widget's box, which keeps its id and options (the same layout).
        let first_box = floor
            .find(r#"id="widget-z" class="widget""#)
            .ok_or_else(|| anyhow!("no first box"))?;
        let app = floor
            .find(r#"<div id="app">"#)
            .ok_or_else(|| anyhow!("no app"))?;
        assert!(
            first_box < app && !floor[first_box..app].contains("</div>"),
            "{floor}"
        );
        assert!(floor.contains(r#"src="bench/embed-floor.html?lesson="#));
        // The page's text is untouched: the same text as the demo page, outside the tags changed.
        let text = |html: &str| {
            html.split('<')
                .filter_map(|t| t.split_once('>').map(|(_, after)| after.to_owned()))
                .collect::<String>()
        };
        assert_eq!(text(&floor), text(demo));
        Ok(())
    }

    #[test]
    fn the_embed_floor_is_embed_html_without_its_script() -> anyhow::Result<()> {
        let floor = floor_embed_page(include_str!("../../../web/embed.html"))?;
        assert!(!floor.contains("<script"), "{floor}");
        assert!(!floor.contains("mat4lab.js"), "{floor}");
        assert!(
            floor.contains(r#"href="../embed.css""#) && floor.contains(r#"href="../favicon.svg""#)
        );
        Ok(())
    }

    #[test]
    fn a_demo_page_without_what_the_floor_replaces_is_an_error_naming_it() {
        let message =
            |r: anyhow::Result<String>| r.err().map(|e| e.to_string()).unwrap_or_default();
        let no_loader = message(floor_demo_page("<html><body></body></html>"));
        assert!(
            no_loader.contains("the loader's script tag") && no_loader.contains("found it 0 times"),
            "{no_loader}"
        );
        let demo = include_str!("../../../index.html")
            .replace(r#"class="widget" data-mat4lab"#, r#"class="box""#);
        let no_widget = message(floor_demo_page(&demo));
        assert!(no_widget.contains("found none"), "{no_widget}");
    }

    #[test]
    fn a_measured_soak_says_when_and_on_which_commit() -> anyhow::Result<()> {
        let browser = [serde_json::json!({
            "backend": "webgpu",
            "soak": { "widgets": 20, "seconds": 300, "first_at_s": 60, "js_heap_change_pct": 0.5 },
        })];
        let section = soak_section(&browser, "2026-12-18 18:18 UTC, commit abc1234, by `x`")?;
        assert!(section.starts_with(SOAK_SECTION));
        assert!(section.contains("\nMeasured 2026-12-18 18:18 UTC, commit abc1234, by `x`.\n"));
        // Not measured: no stamp, and it says so.
        let none = soak_section(&[serde_json::json!({ "backend": "webgpu" })], "unused")?;
        assert!(none.contains("Not measured") && !none.contains("unused"));
        Ok(())
    }

    #[test]
    fn assemble_keeps_one_blank_line_between_sections() {
        let old = format!("{TITLE}\n\nold run\n\n{SOAK_SECTION}\nold soak\n");
        // A measured soak (its section ends with a blank line) replaces the old one.
        assert_eq!(
            assemble(
                format!("{TITLE}\n\nnew run\n"),
                &old,
                Some(&format!("{SOAK_SECTION}\nnew soak\n\n"))
            ),
            format!("{TITLE}\n\nnew run\n\n{SOAK_SECTION}\nnew soak\n")
        );
        // Without one, the old soak stays; rerunning changes nothing.
        let once = assemble(format!("{TITLE}\n\nnew run\n\n"), &old, None);
        assert_eq!(
            once,
            format!("{TITLE}\n\nnew run\n\n{SOAK_SECTION}\nold soak\n")
        );
        assert_eq!(assemble(format!("{TITLE}\n\nnew run\n"), &once, None), once);
        // A first run: no file yet.
        assert_eq!(
            assemble(format!("{TITLE}\n"), "", None),
            format!("{TITLE}\n")
        );
    }

    /// A BENCHMARKS.md as it used to grow: the last report, its soak, notes
    /// under the soak, then a table kept by hand and dated notes.
    fn old_file_with_notes() -> String {
        format!(
            "{TITLE}\n\nold run\n\n{TARGETS_SECTION}\n\n| old | table |\n\n\
             {SOAK_SECTION}\n\nold soak\n\n### Notes on the soak\n\nkept forever\n\n\
             ## Size levers\n\n| lever | saved |\n\n\
             ### Notes on the 01:10 run (2026-12-22)\n\nnotes\n"
        )
    }

    #[test]
    fn a_rerun_keeps_nothing_the_bench_did_not_write() {
        let old = old_file_with_notes();
        assert_eq!(
            assemble(format!("{TITLE}\n\nnew run\n"), &old, None),
            format!("{TITLE}\n\nnew run\n\n{SOAK_SECTION}\n\nold soak\n"),
            "the last soak stays; the notes and the table kept by hand go"
        );
        // --soak-only: the last report stays, the notes go.
        let soak_only = splice_section(
            generated_only(&old),
            SOAK_SECTION,
            &format!("{SOAK_SECTION}\n\nnew soak\n\n"),
        );
        assert_eq!(
            soak_only,
            format!(
                "{TITLE}\n\nold run\n\n{TARGETS_SECTION}\n\n| old | table |\n\n\
                 {SOAK_SECTION}\n\nnew soak\n\n"
            )
        );
        assert_eq!(generated_only("# Notes\nx\n"), "");
    }

    #[test]
    fn a_realistic_run_fits_in_15_kb_with_only_generated_headings() -> anyhow::Result<()> {
        // Every figure the report reads, 9 runs each, for both backends.
        let keys = [
            "demo_first_frame_ms",
            "one_first_frame_ms",
            "bare_first_frame_ms",
            "bare_demo_first_frame_ms",
            "heavy_main_thread_ms_per_frame",
            "heavy_main_thread_cpu_ms_per_frame",
            "heavy_fps",
            "bare_main_thread_ms_per_frame",
            "bare_main_thread_cpu_ms_per_frame",
            "bare_fps",
            "idle_raf_per_s",
            "offscreen_raf_per_s",
            "ten_all_drawn_ms",
            "ten_js_heap_bytes",
            "ten_wasm_memory_bytes",
            "ten_widgets",
            "ten_gpu_main_busy_ms",
        ];
        let runs =
            |base: f64| -> Value { (0..9).map(|i| base * (1.0 + f64::from(i) / 7.0)).collect() };
        let soak = serde_json::json!({
            "widgets": 20, "seconds": 300, "first_at_s": 60,
            "js_heap_first_bytes": 2.73e6, "js_heap_end_bytes": 2.72e6, "js_heap_change_pct": -0.1,
            "wasm_first_bytes": 27.6e6, "wasm_end_bytes": 27.6e6, "wasm_change_pct": 0.0,
            "answered_matrix": 20, "drew_after_first_sample": 16, "paused": 4,
            "restarts": 0, "frames_per_widget": 879,
        });
        let browser: Vec<Value> = ["webgpu", "webgl2"]
            .iter()
            .map(|backend| {
                let mut run = serde_json::Map::new();
                run.insert("backend".to_owned(), Value::from(*backend));
                for (base, key) in (1_u32..).zip(keys) {
                    run.insert(key.to_owned(), runs(1234.5678 * f64::from(base)));
                }
                run.insert("soak".to_owned(), soak.clone());
                Value::Object(run)
            })
            .collect();
        let native = serde_json::json!({
            "frames_per_run": 300,
            "heavy_ms_per_frame": runs(0.338),
            "bare_ms_per_frame": runs(0.034),
        });
        let path = |name: &str, raw: u64, gzip: u64, budget: Option<u64>| PathBytes {
            name: name.to_owned(),
            backend: "webgpu",
            budget,
            files: Vec::new(),
            raw,
            gzip,
        };
        let paths = [
            path("webgpu", 3_341_826, 1_172_109, Some(1_250_000)),
            path("webgl2", 5_018_187, 1_768_500, Some(1_850_000)),
            path("webgl2_nosimd", 7_041_084, 2_024_968, Some(2_100_000)),
            path("bare webgpu", 2_743_866, 928_442, None),
            path("bare webgl2", 4_490_668, 1_548_830, None),
            path("bare webgl2_nosimd", 6_492_006, 1_801_359, None),
        ];
        let soak = soak_section(&browser, "2026-12-20 13:44 UTC, commit 2c8447f, by `x`")?;
        let text = assemble(
            report(9, &paths, &browser, &native)?,
            &old_file_with_notes(),
            Some(&soak),
        );
        assert!(
            text.len() <= MAX_BYTES,
            "{} bytes, over {MAX_BYTES}",
            text.len()
        );
        let headings: Vec<&str> = text.lines().filter(|l| l.starts_with('#')).collect();
        assert_eq!(headings, HEADINGS, "{text}");
        assert!(!text.contains("kept forever") && !text.contains("Size levers"));
        Ok(())
    }

    #[test]
    fn splice_replaces_only_its_section() {
        let text = "# B\n\n## A\nx\n\n## Soak\nold\n\n## C\nkept\n";
        assert_eq!(
            splice_section(text, "## Soak", "## Soak\nnew\n\n"),
            "# B\n\n## A\nx\n\n## Soak\nnew\n\n## C\nkept\n"
        );
        // Without one: at the end.
        assert_eq!(
            splice_section("# B\n", "## Soak", "## Soak\n"),
            "# B\n\n## Soak\n"
        );
    }

    #[test]
    fn stats_are_min_median_max() {
        assert_eq!(stats(&[3.0, 1.0, 2.0]), Some((1.0, 2.0, 3.0)));
        assert_eq!(stats(&[4.0, 1.0, 2.0, 3.0]), Some((1.0, 2.5, 4.0)));
        assert_eq!(stats(&[f64::NAN]), None);
    }

    #[test]
    fn a_ratio_target_is_unsettled_when_medians_and_runs_disagree() {
        let runs = |mid| Some((0.5, mid, 3.0));
        assert_eq!(ratio_verdict(Some(1.2), runs(1.1), 1.25), "met");
        assert_eq!(
            ratio_verdict(Some(1.25), runs(1.25), 1.25),
            "met",
            "the limit is within"
        );
        assert_eq!(ratio_verdict(Some(1.3), runs(1.4), 1.25), "NOT met");
        // A frame at 1.48 × on the medians but 1.73 × run by run: noise decides.
        assert_eq!(ratio_verdict(Some(1.48), runs(1.73), 1.5), "unsettled");
        assert_eq!(ratio_verdict(Some(1.6), runs(1.4), 1.5), "unsettled");
        assert_eq!(
            ratio_verdict(Some(1.6), None, 1.5),
            "NOT met",
            "medians alone"
        );
        assert_eq!(ratio_verdict(Some(1.4), None, 1.5), "met");
        assert_eq!(ratio_verdict(None, runs(1.0), 1.5), "not measured");
    }

    #[test]
    fn paired_ratios_divide_run_by_run() {
        let run = serde_json::json!({ "a": [2.0, 6.0, 3.0], "b": [1.0, 2.0, 3.0], "short": [1.0] });
        // 2/1, 6/2, 3/3: not the ratio of the medians (3 / 2).
        assert_eq!(paired_ratios(&run, "a", "b"), Some((1.0, 2.0, 3.0)));
        assert_eq!(
            paired_ratios(&run, "a", "short"),
            None,
            "a run without its pair"
        );
        assert_eq!(paired_ratios(&run, "a", "missing"), None);
        assert_eq!(run_by_run(Some((1.0, 2.0, 3.0))), "1.00 / 2.00 / 3.00 ×");
        assert_eq!(run_by_run(None), "n/a");
    }
}
