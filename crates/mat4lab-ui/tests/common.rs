//! Shared setup for the UI tests: a kittest harness rendering on lavapipe.

#![allow(dead_code)]

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use mat4lab_core::options::Options;
use mat4lab_test_support::lavapipe_setup;
use mat4lab_ui::Mat4LabApp;

/// A harness running the whole app at `size` with the given options.
pub fn harness(options: Options, size: [f32; 2]) -> Harness<'static, Mat4LabApp> {
    Harness::builder()
        .with_size(egui::vec2(size[0], size[1]))
        .wgpu_setup(lavapipe_setup())
        .build_eframe(move |cc| Mat4LabApp::new(cc, options, Vec::new()))
}

/// Options for the axis-angle lesson, not animating.
pub fn still(axis: [f64; 3], angle: &str) -> Options {
    let mut o = Options::default();
    o.set_all([
        ("axis", &serde_json::json!(axis)),
        ("angle", &serde_json::json!(angle)),
        ("animate", &serde_json::json!(false)),
    ])
    .unwrap_or_else(|e| panic!("bad test options: {e}"));
    o
}

/// Reads the displayed entry `(i, j)` of the matrix called `name`.
///
/// Only labels that start with `"<name> row i column j: "` count, so `M` does
/// not pick up the entries of `TM` or `NM`.
pub fn shown_entry(h: &Harness<'_, Mat4LabApp>, name: &str, i: usize, j: usize) -> f64 {
    let prefix = format!("{name} row {i} column {j}: ");
    // AccessKit keeps a Label's text in its value.
    let values: Vec<String> = h
        .get_all_by_label_contains(&prefix)
        .filter_map(|node| node.accesskit_node().value())
        .filter(|v| v.starts_with(&prefix))
        .collect();
    assert_eq!(
        values.len(),
        1,
        "expected one entry {prefix:?}, found {values:?}"
    );
    let text = values[0].strip_prefix(&prefix).unwrap_or_default();
    text.parse()
        .unwrap_or_else(|e| panic!("entry {name}_{i}{j} shows {text:?}: {e}"))
}

/// Options for `lesson` with the given extra options, not animating.
pub fn lesson(id: &str, extra: serde_json::Value) -> Options {
    let mut o = Options::default();
    o.set_all([
        ("lesson", &serde_json::json!(id)),
        ("animate", &serde_json::json!(false)),
    ])
    .unwrap_or_else(|e| panic!("bad lesson: {e}"));
    if let serde_json::Value::Object(map) = extra {
        o.set_all(map.iter().map(|(k, v)| (k.as_str(), v)))
            .unwrap_or_else(|e| panic!("bad test options: {e}"));
    }
    o
}
