//! Touch in the 3D view (issue #34, item 3): one finger orbits, two fingers
//! pinch to zoom and slide to pan, without orbiting.

mod common;

use common::{harness, lesson};
use egui::{Event, TouchDeviceId, TouchId, TouchPhase};
use serde_json::json;

/// Sends one touch event to the harness.
fn touch(
    h: &mut egui_kittest::Harness<'_, mat4lab_ui::Mat4LabApp>,
    id: u64,
    phase: TouchPhase,
    at: egui::Pos2,
) {
    h.input_mut().events.push(Event::Touch {
        device_id: TouchDeviceId(1),
        id: TouchId(id),
        phase,
        pos: at,
        force: None,
    });
}

/// The center of the 3D view, in points.
fn view_center(h: &egui_kittest::Harness<'_, mat4lab_ui::Mat4LabApp>) -> egui::Pos2 {
    use egui_kittest::kittest::Queryable as _;
    h.get_by_label_contains("3D view").rect().center()
}

#[test]
fn one_finger_orbits() {
    let mut h = harness(lesson("axis-angle", json!({})), [1100.0, 720.0]);
    h.run();
    let c = view_center(&h);
    let before = h.state().camera();
    touch(&mut h, 1, TouchPhase::Start, c);
    h.input_mut().events.push(Event::PointerMoved(c));
    h.input_mut().events.push(Event::PointerButton {
        pos: c,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    h.step();
    for k in 1..=8 {
        let p = c + egui::vec2(12.0 * k as f32, 0.0);
        touch(&mut h, 1, TouchPhase::Move, p);
        h.input_mut().events.push(Event::PointerMoved(p));
        h.step();
    }
    let end = c + egui::vec2(96.0, 0.0);
    touch(&mut h, 1, TouchPhase::End, end);
    h.input_mut().events.push(Event::PointerButton {
        pos: end,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    h.step();
    let after = h.state().camera();
    assert!(
        (after.yaw_rad - before.yaw_rad).abs() > 0.3,
        "one finger orbits: yaw {} → {}",
        before.yaw_rad,
        after.yaw_rad
    );
    assert!(mat4lab_core::approx::approx_eq(
        f64::from(after.distance),
        f64::from(before.distance),
        1e-6
    ));
}

#[test]
fn two_fingers_pinch_to_zoom_and_slide_to_pan_without_orbiting() {
    let mut h = harness(lesson("axis-angle", json!({})), [1100.0, 720.0]);
    h.run();
    let c = view_center(&h);
    let before = h.state().camera();
    // Spread apart: zoom in. (egui starts a gesture where the pointer is;
    // the browser moves it with the first finger.)
    h.input_mut()
        .events
        .push(Event::PointerMoved(c - egui::vec2(40.0, 0.0)));
    touch(&mut h, 1, TouchPhase::Start, c - egui::vec2(40.0, 0.0));
    touch(&mut h, 2, TouchPhase::Start, c + egui::vec2(40.0, 0.0));
    h.step();
    for k in 1..=6 {
        let d = 40.0 + 15.0 * k as f32;
        touch(&mut h, 1, TouchPhase::Move, c - egui::vec2(d, 0.0));
        touch(&mut h, 2, TouchPhase::Move, c + egui::vec2(d, 0.0));
        h.step();
    }
    let zoomed = h.state().camera();
    assert!(
        zoomed.distance < before.distance * 0.8,
        "pinch out zooms in: {} → {}",
        before.distance,
        zoomed.distance
    );
    assert!(
        mat4lab_core::approx::approx_eq(f64::from(zoomed.yaw_rad), f64::from(before.yaw_rad), 1e-4),
        "a pinch does not orbit"
    );
    // Both fingers slide down together: pan.
    for k in 1..=6 {
        let dy = 10.0 * k as f32;
        touch(&mut h, 1, TouchPhase::Move, c + egui::vec2(-130.0, dy));
        touch(&mut h, 2, TouchPhase::Move, c + egui::vec2(130.0, dy));
        h.step();
    }
    touch(&mut h, 1, TouchPhase::End, c + egui::vec2(-130.0, 60.0));
    touch(&mut h, 2, TouchPhase::End, c + egui::vec2(130.0, 60.0));
    h.step();
    let panned = h.state().camera();
    assert!(
        panned.target.length() > 0.05,
        "two fingers slide the view: target {:?}",
        panned.target
    );
    assert!(
        mat4lab_core::approx::approx_eq(f64::from(panned.yaw_rad), f64::from(before.yaw_rad), 1e-4),
        "a pan does not orbit"
    );
}
