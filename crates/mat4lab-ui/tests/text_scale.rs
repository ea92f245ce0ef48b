//! Text size (#34): the `text_scale` option scales every text style, the
//! Settings menu sets it, `state()` keeps it; a snapshot at 150 % on lavapipe.

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

mod common;

use common::{harness, lesson};
use egui_kittest::kittest::Queryable as _;
use mat4lab_core::assert_approx_eq;
use serde_json::json;

/// The body text's size in points.
fn body_size(h: &egui_kittest::Harness<'_, mat4lab_ui::Mat4LabApp>) -> f64 {
    let style = h.ctx.global_style();
    let size = style
        .text_styles
        .get(&egui::TextStyle::Body)
        .map_or(0.0, |f| f.size);
    f64::from(size)
}

#[test]
fn text_scale_scales_every_text_style_and_goes_back() {
    let mut h = harness(lesson("inverse", json!({})), [1100.0, 720.0]);
    h.run();
    let normal = body_size(&h);
    assert!(normal > 0.0);
    h.state_mut()
        .set(&json!({ "text_scale": 2 }))
        .unwrap_or_else(|e| panic!("{e}"));
    h.run();
    assert_approx_eq!(body_size(&h), 2.0 * normal, 1e-4);
    // Back to 1 gives egui's own size, not a product of scalings.
    h.state_mut()
        .set(&json!({ "text_scale": "1" }))
        .unwrap_or_else(|e| panic!("{e}"));
    h.run();
    assert_approx_eq!(body_size(&h), normal, 1e-6);
    // A bad value is named and changes nothing.
    let err = h
        .state_mut()
        .set(&json!({ "text_scale": 3 }))
        .expect_err("3 is no text size");
    assert!(err.to_string().contains("text_scale"), "{err}");
    assert_approx_eq!(h.state().options().text_scale, 1.0, 0.0);
}

#[test]
fn the_settings_menu_sets_the_text_size_and_state_keeps_it() {
    let mut h = harness(
        lesson("axis-angle", json!({ "animate": false })),
        [1100.0, 720.0],
    );
    h.run();
    let normal = body_size(&h);
    h.get_by_label("Settings ▾").click();
    h.run();
    h.get_by_label("150 %").click();
    h.run();
    assert_approx_eq!(h.state().options().text_scale, 1.5, 0.0);
    assert_approx_eq!(body_size(&h), 1.5 * normal, 1e-4);
    let state = h.state().options().to_json();
    assert_eq!(state["text_scale"], json!(1.5));
}

#[test]
fn snapshot_text_scale_150() {
    let mut h = harness(
        lesson("inverse", json!({ "text_scale": 1.5 })),
        [1100.0, 720.0],
    );
    h.run();
    h.get_by_label_contains("3D view");
    h.snapshot("text_scale_150_inverse");
}
