//! The camera frames what matters (#34): a result that moves the model away
//! is still seen whole, a student's orbit is left alone, Reset view frames
//! again.

mod common;

use common::{harness, lesson};
use egui_kittest::kittest::Queryable as _;
use mat4lab_render::OrbitCamera;
use serde_json::json;

const SIZE: [f32; 2] = [1100.0, 720.0];

/// The 3D view's aspect in the harness (its node's rectangle).
fn view_aspect(h: &egui_kittest::Harness<'_, mat4lab_ui::Mat4LabApp>) -> f32 {
    let rect = h.get_by_label_contains("3D view").rect();
    rect.width() / rect.height()
}

#[test]
fn a_far_translation_is_framed_and_the_default_is_kept_otherwise() {
    // At the origin the default camera shows everything: no framing.
    let mut h = harness(lesson("axis-angle", json!({ "animate": false })), SIZE);
    h.run();
    assert_eq!(h.state().camera(), OrbitCamera::default());
    // Moved 4 units away, the default would cut the model off: framed.
    let mut h = harness(
        lesson(
            "homogeneous",
            json!({ "translation": "4 1 0", "angle": "30deg" }),
        ),
        SIZE,
    );
    h.run();
    let aspect = view_aspect(&h);
    let points = h.state().scene_points();
    assert!(
        !OrbitCamera::default().sees_all(&points, aspect, 0.0),
        "the default view cuts the model"
    );
    let camera = h.state().camera();
    assert!(camera.sees_all(&points, aspect, 0.0), "{camera:?}");
    // An API set() that brings it back returns to the default.
    h.state_mut()
        .set(&json!({ "translation": [0, 0, 0] }))
        .unwrap_or_else(|e| panic!("{e}"));
    h.run();
    let back = h.state().camera();
    assert!(
        back.target.length() < 1e-3
            && (back.distance - OrbitCamera::default().distance).abs() < 1e-3,
        "{back:?}"
    );
}

#[test]
fn a_multiply_preset_that_moves_the_model_keeps_it_in_view() {
    let mut h = harness(lesson("multiply", json!({})), SIZE);
    h.run();
    h.get_by_label("Turn, then shift").click();
    h.run();
    let points = h.state().scene_points();
    assert!(h.state().camera().sees_all(&points, view_aspect(&h), 0.0));
}

#[test]
fn the_students_camera_is_left_alone_until_reset_view() {
    let mut h = harness(
        lesson("homogeneous", json!({ "translation": "4 1 0" })),
        SIZE,
    );
    h.run();
    let framed = h.state().camera();
    assert_ne!(framed, OrbitCamera::default());
    // The student zooms in with the keyboard: the camera is theirs.
    let view = h.get_by_label_contains("3D view");
    view.focus();
    h.run();
    h.key_press(egui::Key::Plus);
    h.run();
    let theirs = h.state().camera();
    assert!(theirs.distance < framed.distance, "{theirs:?}");
    h.state_mut()
        .set(&json!({ "translation": "5 1 0" }))
        .unwrap_or_else(|e| panic!("{e}"));
    h.run();
    assert_eq!(
        h.state().camera(),
        theirs,
        "not reframed while it is theirs"
    );
    // Reset view hands it back to the framing.
    h.get_by_label("⟲ Reset view").click();
    h.run();
    let points = h.state().scene_points();
    assert!(h.state().camera().sees_all(&points, view_aspect(&h), 0.0));
}
