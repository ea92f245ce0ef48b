//! # mat4lab-web
//!
//! The wasm-bindgen entry of Mat4 Lab: a thin shell that starts
//! [`mat4lab_ui::Mat4LabApp`] on a canvas with [`eframe::WebRunner`] and hands
//! JavaScript a [`Widget`] handle (`matrix()`, `set()`, `state()`, the change
//! listener, `destroy()`). The loader (`web/src/`, bundled into `mat4lab.js`) wraps these exports in the public
//! `mount()` API and the auto-mount; authors never call this crate directly.
//!
//! Options come in as one JSON value (from `mount()`, or the `data-*` strings the
//! loader collects) or as a query string (`embed.html?…`); both go through
//! [`mat4lab_core::options::Options::lenient`], so every key has one parser.
//!
//! Matrices cross into JS **by rows** (`matrix()[i][j]` is `M_ij`), even though
//! glam stores them column-major.
//!
//! Graphics: wgpu with the WebGPU and the WebGL2 backends (Cargo features
//! `webgpu`, `webgl`; `cargo xtask build` makes one wasm of each). On WebGPU the
//! widgets of a wasm instance draw with one shared device (`shared_gpu`: one
//! adapter and device request, one copy of each pipeline for the browser's GPU
//! process); otherwise egui-wgpu sets up each widget's graphics, WebGPU first
//! (`wgpu::util::new_instance_with_webgpu_detection`) and WebGL2 when there is
//! none. [`Widget::backend`] reports the choice and it is logged to the console.
//!
//! Depends on ui (the app), core (options), eframe (the web runner), wgpu
//! (backend selection) and, on wasm32 only, wasm-bindgen/js-sys/web-sys.

use mat4lab_core::options::{OptionError, Options};
use serde_json::Value;

#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
mod log_once;
#[cfg(target_arch = "wasm32")]
mod notices_url;
#[cfg(target_arch = "wasm32")]
mod png_download;
#[cfg(target_arch = "wasm32")]
mod shared_gpu;
#[cfg(target_arch = "wasm32")]
mod web;

#[cfg(target_arch = "wasm32")]
pub use web::{Widget, set_panic_listener, start, start_from_query};

/// Builds a new widget's options from a JSON value (what `mount()` received):
/// every good option is applied, each bad one keeps its default and is reported.
///
/// `null` (no options) gives the defaults; anything but an object is reported
/// under the key `(options)`.
///
/// ```
/// use mat4lab_web::options_from_value;
/// let (o, bad) = options_from_value(&serde_json::json!({ "angle": "90deg", "axis": [0, 0] }));
/// assert!((o.angle_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// assert_eq!(bad.len(), 1);
/// assert_eq!(bad[0].key, "axis");
/// ```
pub fn options_from_value(value: &Value) -> (Options, Vec<OptionError>) {
    match value {
        Value::Object(map) => Options::lenient(map.iter().map(|(k, v)| (k.as_str(), v))),
        Value::Null => (Options::default(), Vec::new()),
        other => (
            Options::default(),
            vec![OptionError {
                key: "(options)".to_owned(),
                message: format!(
                    "expected an object of options such as {{ lesson: \"axis-angle\", angle: \"30deg\" }}, got {}",
                    kind_of(other)
                ),
            }],
        ),
    }
}

/// Builds a new widget's options from a query string (`?lesson=axis-angle&angle=30deg`),
/// leniently, with the values taken as text (the same parser as `data-*`).
///
/// ```
/// use mat4lab_web::options_from_query;
/// let (o, bad) = options_from_query("?lesson=axis-angle&axis=0,0,1&angle=30deg");
/// assert!(bad.is_empty());
/// assert!((o.angle_rad - std::f64::consts::FRAC_PI_6).abs() < 1e-15);
/// ```
///
/// A share link carries the whole state instead: `?state=<base64url of the
/// state JSON>` (what [`share_query`] writes), read strictly with
/// [`Options::from_json`] so every number comes back bit for bit. `state` cannot
/// be combined with other keys (they would be ambiguous); a bad `state` is
/// reported under the key `state` and the defaults are used.
///
/// ```
/// use mat4lab_web::{options_from_query, share_query};
/// let (o, _) = options_from_query("?lesson=axis-angle&angle=0.1");
/// let (back, bad) = options_from_query(&share_query(&o));
/// assert!(bad.is_empty());
/// assert_eq!(back, o);
/// ```
pub fn options_from_query(query: &str) -> (Options, Vec<OptionError>) {
    let pairs = Options::pairs_from_query(query);
    if let Some((_, state)) = pairs.iter().find(|(k, _)| k == "state") {
        let mut errors = Vec::new();
        let others: Vec<&str> = pairs
            .iter()
            .map(|(k, _)| k.as_str())
            .filter(|k| *k != "state")
            .map(|k| if k.is_empty() { "(empty name)" } else { k })
            .collect();
        if !others.is_empty() {
            errors.push(OptionError {
                // Shortened: a hostile link may carry thousands of keys (issue #8).
                key: mat4lab_core::options::short(&others.join(", "), 80),
                message: "ignored: a share link's state= already holds every option".to_owned(),
            });
        }
        let text = state.as_str().unwrap_or_default();
        let decoded = base64url_decode(text)
            .and_then(|bytes| String::from_utf8(bytes).map_err(|_| "not UTF-8 text".to_owned()));
        let options = match decoded {
            Ok(json) => Options::from_json(&json).map_err(|e| e.to_string()),
            Err(e) => Err(format!("not base64url-encoded state JSON ({e})")),
        };
        return match options {
            Ok(o) => (o, errors),
            Err(message) => {
                errors.push(OptionError {
                    key: "state".to_owned(),
                    message,
                });
                (Options::default(), errors)
            }
        };
    }
    Options::lenient(pairs.iter().map(|(k, v)| (k.as_str(), v)))
}

/// The query string of a share link (`?state=…`): the state JSON of `options`,
/// base64url-encoded without padding; [`options_from_query`] reads it back bit
/// for bit.
pub fn share_query(options: &Options) -> String {
    format!(
        "?state={}",
        base64url_encode(state_json(options).as_bytes())
    )
}

const BASE64URL: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// base64url (RFC 4648 section 5) without padding.
fn base64url_encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk.first().copied().unwrap_or(0),
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..=chunk.len() {
            let index = ((n >> (18 - 6 * k)) & 63) as usize;
            out.push(char::from(BASE64URL[index]));
        }
    }
    out
}

/// Decodes base64url, with or without padding (`+` and `/` are accepted too).
fn base64url_decode(text: &str) -> Result<Vec<u8>, String> {
    let text = text.trim().trim_end_matches('=');
    let mut out = Vec::with_capacity(text.len() * 3 / 4);
    let mut acc: u32 = 0;
    let mut bits = 0;
    for c in text.chars() {
        let value = match c {
            'A'..='Z' => u32::from(c) - u32::from('A'),
            'a'..='z' => u32::from(c) - u32::from('a') + 26,
            '0'..='9' => u32::from(c) - u32::from('0') + 52,
            '-' | '+' => 62,
            '_' | '/' => 63,
            other => return Err(format!("unexpected character {other:?}")),
        };
        acc = (acc << 6) | value;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push(((acc >> bits) & 0xff) as u8);
        }
    }
    if bits >= 6 {
        return Err("truncated".to_owned());
    }
    Ok(out)
}

/// The checks of the accessibility mirror: `(statement, residual)` of each of
/// the lesson's residual checks at rest (the registry's, as the UI shows them),
/// then `("det M", determinant)` of the result. A determinant check of the
/// lesson is left out: the mirror writes det M's value instead.
pub fn mirror_checks(options: &Options) -> Vec<(String, f64)> {
    use mat4lab_core::lessons::{Check, Moment};
    let Some(m) = options.result() else {
        return Vec::new();
    };
    let mut out: Vec<(String, f64)> = options
        .lesson
        .spec()
        .checks(options, &Moment::at_rest(options))
        .into_iter()
        .filter_map(|check| match check {
            Check::Residual {
                statement,
                residual,
                ..
            } if !statement.starts_with("det") => Some((statement.to_owned(), residual)),
            _ => None,
        })
        .collect();
    out.push(("det M".to_owned(), m.determinant()));
    out
}

/// What the accessibility mirror says beside the matrix, as JSON: `text` (the
/// tour step's or author's caption in place of the lesson's "What to look
/// at", and `caption`: whether it is the author's), `tour` (`{step, steps}`
/// or `null`) and `task` (`null`, or `{prompt, mode, part, attempts, solved,
/// message, hints}`: `message` is the last check's, `null` before one), and
/// `results_hidden` (an open entries task: the matrix and checks are not
/// shown, as in the canvas).
/// Plain text throughout: the loader writes it as `textContent`.
pub fn mirror_json(options: &Options) -> Value {
    let caption = options.caption_text();
    let text = caption.unwrap_or_else(|| options.lesson.spec().info().text);
    let tour = (!options.tour.is_empty())
        .then(|| serde_json::json!({ "step": options.tour_step, "steps": options.tour.len() }));
    let task = options.task.as_ref().map(|t| {
        let check = options.last_check.as_ref();
        serde_json::json!({
            "prompt": t.prompt,
            "mode": t.mode.id(),
            "part": t.part_name(options),
            "attempts": options.progress.attempts,
            "solved": options.progress.solved,
            "message": check.map(|c| c.message.as_str()),
            "hints": check.map(|c| c.hints.clone()).unwrap_or_default(),
            "can_reveal": check.is_some_and(|c| c.can_reveal),
        })
    });
    serde_json::json!({
        "text": text,
        "caption": caption.is_some(),
        "tour": tour,
        "task": task,
        "results_hidden": options.hides_results(),
        "locked": options.inputs_locked() || !options.editable,
    })
}

/// A task seed from a uniform random number in [0, 1) (`Math.random()`): a
/// whole number below 2⁵³ (every one of them exact in JS and JSON).
pub fn seed_from_unit(r: f64) -> u64 {
    let max = mat4lab_core::task::MAX_SEED;
    if !r.is_finite() || r <= 0.0 {
        return 0;
    }
    // 2⁵³ · r is exact for r of 53 bits; `as` saturates, the min keeps it in range.
    ((r * (max as f64 + 1.0)).floor() as u64).min(max)
}

/// Gives a task that draws random values without a seed (see
/// [`Options::needs_seed`]) the seed `seed`, so the problem is drawn once and
/// `state()` and share links keep it. Nothing changes for other options.
pub fn ensure_seed(options: &mut Options, seed: u64) -> Result<(), OptionError> {
    if options.needs_seed() {
        options.set("seed", &serde_json::json!(seed))?;
    }
    Ok(())
}

/// The message shown and logged for an option rejected at start.
pub fn rejected_message(error: &OptionError) -> String {
    format!("{error}; using the default instead")
}

/// The state JSON text of `options` (what `state()` returns, parsed by JS).
///
/// Numbers are written in their shortest round-trip form, so the state
/// reproduces the view bit for bit.
pub fn state_json(options: &Options) -> String {
    options.to_json().to_string()
}

fn kind_of(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn data_strings_and_json_values_agree() {
        let (a, bad_a) = options_from_value(&json!({ "axis": "0 0 1", "angle": "30deg" }));
        let (b, bad_b) = options_from_value(&json!({ "axis": [0, 0, 1], "angle": "pi/6" }));
        let (c, bad_c) = options_from_query("axis=0,0,1&angle=30deg");
        assert!(bad_a.is_empty() && bad_b.is_empty() && bad_c.is_empty());
        assert_eq!(a, b);
        assert_eq!(a, c);
    }

    #[test]
    fn bad_options_keep_defaults_and_are_reported() {
        let (o, bad) =
            options_from_value(&json!({ "angle": "45 furlongs", "lesson": "axis-angle" }));
        assert_eq!(
            o.angle_rad.to_bits(),
            Options::default().angle_rad.to_bits()
        );
        assert_eq!(bad.len(), 1);
        assert_eq!(bad[0].key, "angle");
        assert!(rejected_message(&bad[0]).contains("angle"));
    }

    #[test]
    fn share_queries_round_trip_and_bad_ones_are_named() {
        for bytes in [
            &b""[..],
            b"f",
            b"fo",
            b"foo",
            b"foob",
            b"fooba",
            b"foobar\xff",
        ] {
            let text = base64url_encode(bytes);
            assert!(!text.contains('='));
            assert_eq!(base64url_decode(&text).as_deref(), Ok(bytes));
        }
        assert_eq!(base64url_encode(b"foobar"), "Zm9vYmFy");
        let (o, bad) = options_from_value(&json!({
            "lesson": "basis", "u": [0.6, 0.8, 0.0], "v": [-0.8, 0.6, 0.0], "panels": ["matrix"]
        }));
        assert!(bad.is_empty(), "{bad:?}");
        let q = share_query(&o);
        let (back, bad) = options_from_query(&q);
        assert!(bad.is_empty(), "{bad:?}");
        assert_eq!(back, o);
        let (back, bad) = options_from_query(&format!("{q}&angle=1"));
        assert_eq!(back, o);
        assert_eq!(bad[0].key, "angle");
        let (back, bad) = options_from_query("state=%%%");
        assert_eq!(back, Options::default());
        assert_eq!(bad[0].key, "state");
    }

    #[test]
    fn mirror_checks_hold_for_every_lesson() {
        use mat4lab_core::options::Lesson;
        for lesson in Lesson::ALL {
            let (o, bad) = options_from_value(&json!({ "lesson": lesson.id() }));
            assert!(bad.is_empty());
            let checks = mirror_checks(&o);
            assert!(!checks.is_empty());
            for (name, residual) in &checks {
                let expected = if name == "det M" { 1.0 } else { 0.0 };
                assert!(
                    (residual - expected).abs() < 1e-12,
                    "{lesson:?} {name}: {residual}"
                );
            }
        }
    }

    #[test]
    fn a_task_that_draws_gets_a_seed_once_and_keeps_it() {
        let task = json!({"prompt": "Write M.", "mode": "entries",
            "random": {"angle": {"from": "10deg", "to": "80deg", "step": "10deg"}}});
        let (mut o, bad) = options_from_value(&json!({ "lesson": "axis-angle", "task": task }));
        assert!(bad.is_empty(), "{bad:?}");
        assert!(o.needs_seed());
        ensure_seed(&mut o, 12345).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(o.seed, Some(12345));
        assert!(!o.needs_seed());
        let drawn = o.angle_rad;
        // A second call keeps the seed (and so the problem).
        ensure_seed(&mut o, 99).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            (o.seed, o.angle_rad.to_bits()),
            (Some(12345), drawn.to_bits())
        );
        // The share link carries the seed and the drawn values.
        let (back, bad) = options_from_query(&share_query(&o));
        assert!(bad.is_empty(), "{bad:?}");
        assert_eq!(
            (back.seed, back.angle_rad.to_bits()),
            (Some(12345), drawn.to_bits())
        );
        // No task, or one that draws nothing: no seed.
        let (mut plain, _) = options_from_value(&json!({ "lesson": "axis-angle" }));
        ensure_seed(&mut plain, 5).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(plain.seed, None);
    }

    #[test]
    fn seeds_from_math_random_stay_below_two_to_the_53() {
        let max = mat4lab_core::task::MAX_SEED;
        assert_eq!(seed_from_unit(0.0), 0);
        assert_eq!(seed_from_unit(0.5), 1 << 52);
        assert_eq!(seed_from_unit(1.0 - f64::EPSILON / 2.0), max);
        assert_eq!(seed_from_unit(1.0), max);
        assert_eq!(seed_from_unit(f64::NAN), 0);
        assert_eq!(seed_from_unit(-1.0), 0);
    }

    #[test]
    fn the_mirror_has_the_caption_and_the_task() {
        let (mut o, bad) = options_from_value(&json!({
            "lesson": "multiply", "caption": "<b>Look at column 3</b>",
            "task": {"prompt": "Compute M N.", "mode": "entries", "of": "MN", "hints": ["N first."]}
        }));
        assert!(bad.is_empty(), "{bad:?}");
        let m = mirror_json(&o);
        assert_eq!(m["text"], json!("<b>Look at column 3</b>"));
        assert_eq!(
            m["results_hidden"],
            json!(true),
            "an open entries task hides the result"
        );
        assert_eq!(m["caption"], json!(true));
        assert_eq!(m["task"]["prompt"], json!("Compute M N."));
        assert_eq!(m["task"]["mode"], json!("entries"));
        assert_eq!(m["task"]["part"], json!("MN"));
        assert_eq!(m["task"]["message"], Value::Null);
        let c = o.check_task().unwrap_or_else(|e| panic!("{e}"));
        let m = mirror_json(&o);
        assert_eq!(m["task"]["message"], json!(c.message));
        assert_eq!(m["task"]["attempts"], json!(1));
        assert_eq!(m["task"]["hints"], json!(["N first."]));
        // Without a caption, the lesson's own text; without a task, none.
        let (plain, _) = options_from_value(&json!({ "lesson": "inverse" }));
        let m = mirror_json(&plain);
        assert_eq!(m["results_hidden"], json!(false));
        assert_eq!(m["caption"], json!(false));
        assert_eq!(
            m["text"],
            json!(mat4lab_core::options::Lesson::Inverse.spec().info().text)
        );
        assert_eq!(
            (m["task"].clone(), m["tour"].clone()),
            (Value::Null, Value::Null)
        );
    }

    #[test]
    fn non_objects_are_reported() {
        let (o, bad) = options_from_value(&json!([1, 2]));
        assert_eq!(o, Options::default());
        assert_eq!(bad[0].key, "(options)");
        assert!(options_from_value(&Value::Null).1.is_empty());
    }

    #[test]
    fn state_round_trips_bit_exactly() {
        let (o, bad) = options_from_value(
            &json!({ "angle": 0.1_f64 + 0.2, "axis": [1e-300, 1.0 / 3.0, 2.5] }),
        );
        assert!(bad.is_empty(), "{bad:?}");
        let text = state_json(&o);
        let back = Options::from_json(&text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back.angle_rad.to_bits(), o.angle_rad.to_bits());
        for k in 0..3 {
            assert_eq!(back.axis[k].to_bits(), o.axis[k].to_bits());
        }
        assert_eq!(state_json(&back), text);
    }
}
