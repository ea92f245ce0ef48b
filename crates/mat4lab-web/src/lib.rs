//! # mat4lab-web
//!
//! The wasm-bindgen entry of Mat4 Lab: a thin shell that starts
//! [`mat4lab_ui::Mat4LabApp`] on a canvas with [`eframe::WebRunner`] and hands
//! JavaScript a [`Widget`] handle (`matrix()`, `set()`, `state()`, the change
//! listener, `destroy()`). `web/mat4lab.js` wraps these exports in the public
//! `mount()` API and the auto-mount; authors never call this crate directly.
//!
//! Options come in as one JSON value (from `mount()`, or the `data-*` strings the
//! loader collects) or as a query string (`embed.html?…`); both go through
//! [`mat4lab_core::options::Options::lenient`], so every key has one parser.
//!
//! Matrices cross into JS **by rows** (`matrix()[i][j]` is `M_ij`), even though
//! glam stores them column-major.
//!
//! Graphics: wgpu with both the WebGPU and the WebGL2 backends compiled in
//! (Cargo features `webgpu`, `webgl`). wgpu asks the browser for a WebGPU adapter
//! first (`wgpu::util::new_instance_with_webgpu_detection`, called by egui-wgpu)
//! and falls back to WebGL2 when there is none; [`Widget::backend`] reports the
//! choice and it is logged to the console.
//!
//! Depends on ui (the app), core (options), eframe (the web runner), wgpu
//! (backend selection) and, on wasm32 only, wasm-bindgen/js-sys/web-sys.

use mat4lab_core::options::{OptionError, Options};
use serde_json::Value;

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
pub fn options_from_query(query: &str) -> (Options, Vec<OptionError>) {
    let pairs = Options::pairs_from_query(query);
    Options::lenient(pairs.iter().map(|(k, v)| (k.as_str(), v)))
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
