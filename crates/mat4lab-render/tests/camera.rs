//! The orbit camera and the CPU projection.

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

use glam::{DVec3, Vec4};
use mat4lab_core::assert_approx_eq;
use mat4lab_render::{OrbitCamera, project_to_screen};

#[test]
fn default_view_shows_x_right_y_up_z_toward_the_viewer() {
    let camera = OrbitCamera::default();
    let size = [320, 240];
    let origin = project_to_screen(&camera, size, DVec3::ZERO).expect("origin visible");
    assert_approx_eq!(f64::from(origin[0]), 160.0, 1e-4);
    assert_approx_eq!(f64::from(origin[1]), 120.0, 1e-4);
    let x = project_to_screen(&camera, size, DVec3::X).expect("x visible");
    let y = project_to_screen(&camera, size, DVec3::Y).expect("y visible");
    let z = project_to_screen(&camera, size, DVec3::Z).expect("z visible");
    assert!(x[0] > origin[0] + 20.0, "+x points right: {x:?}");
    assert!(y[1] < origin[1] - 20.0, "+y points up: {y:?}");
    assert!(
        z[0] < origin[0] - 10.0,
        "+z points left-ish, toward the viewer: {z:?}"
    );
    // Seen from above: +z (toward the viewer) goes down the screen.
    assert!(z[1] > origin[1] + 5.0, "{z:?}");
    // All three directions are far apart on screen.
    let dist = |a: [f32; 2], b: [f32; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    assert!(dist(x, y) > 30.0 && dist(y, z) > 30.0 && dist(z, x) > 30.0);
}

#[test]
fn clip_depth_is_zero_to_one_and_right_handed() {
    let camera = OrbitCamera::default();
    let clip_from_world = camera.clip_from_world(4.0 / 3.0);
    let clip = clip_from_world * Vec4::new(0.0, 0.0, 0.0, 1.0);
    let depth = clip.z / clip.w;
    assert!((0.0..1.0).contains(&depth), "{depth}");
    // A point behind the eye has w < 0 and projects to nothing.
    let behind = camera.eye_in_world().as_dvec3() * 2.0;
    assert_eq!(project_to_screen(&camera, [320, 240], behind), None);
}

#[test]
fn orbit_clamps_pitch_and_zoom_clamps_distance() {
    let mut camera = OrbitCamera::default();
    camera.orbit(0.1, 10.0);
    assert!(camera.pitch_rad < std::f32::consts::FRAC_PI_2);
    camera.orbit(0.0, -20.0);
    assert!(camera.pitch_rad > -std::f32::consts::FRAC_PI_2);
    camera.zoom(1e-6);
    assert!(camera.distance >= 1.0);
    camera.zoom(1e6);
    assert!(camera.distance <= 100.0);
    let before = camera;
    camera.zoom(f32::NAN);
    camera.zoom(-2.0);
    camera.orbit(f32::INFINITY, f32::NAN);
    assert_eq!(camera, before);
}

#[test]
fn yaw_turns_about_y() {
    let mut camera = OrbitCamera::default();
    let eye = camera.eye_in_world();
    camera.orbit(std::f32::consts::PI, 0.0);
    let turned = camera.eye_in_world();
    assert_approx_eq!(f64::from(turned.x), f64::from(-eye.x), 1e-5);
    assert_approx_eq!(f64::from(turned.y), f64::from(eye.y), 1e-5);
    assert_approx_eq!(f64::from(turned.z), f64::from(-eye.z), 1e-5);
}

#[test]
fn framing_fits_every_point_and_never_comes_closer() {
    use glam::DVec3;
    let camera = OrbitCamera::default();
    let near = [DVec3::ZERO, DVec3::new(0.5, 0.5, 0.0)];
    for aspect in [0.5_f32, 1.0, 1.6, 3.0] {
        // A small scene: the framing keeps the distance (it only looks at its center).
        let small = camera.framing(&near, aspect);
        assert!((small.distance - camera.distance).abs() < 1e-6);
        assert!(small.sees_all(&near, aspect, 0.0));
        // A far one: everything in view, 10 % to spare.
        let far = [
            DVec3::new(6.0, 1.0, 0.0),
            DVec3::new(-3.0, 2.0, 1.0),
            DVec3::new(0.0, -2.0, 4.0),
        ];
        assert!(!camera.sees_all(&far, aspect, 0.0));
        let framed = camera.framing(&far, aspect);
        assert!(framed.sees_all(&far, aspect, 0.09), "{aspect}: {framed:?}");
        assert_eq!(
            (framed.yaw_rad, framed.pitch_rad),
            (camera.yaw_rad, camera.pitch_rad)
        );
    }
    // Non-finite points are left out; none at all keeps the camera.
    assert_eq!(camera.framing(&[DVec3::NAN], 1.0), camera);
}

#[test]
fn a_pan_moves_what_was_under_the_fingers_with_them() {
    let mut camera = OrbitCamera::default();
    let size = [400, 500];
    let before = project_to_screen(&camera, size, DVec3::ZERO).expect("origin visible");
    camera.pan(60.0, -40.0, 500.0);
    let after = project_to_screen(&camera, size, DVec3::ZERO).expect("origin visible");
    assert_approx_eq!(f64::from(after[0] - before[0]), 60.0, 1e-2);
    assert_approx_eq!(f64::from(after[1] - before[1]), -40.0, 1e-2);
    // Bad input changes nothing; the target stays within reach.
    let kept = camera;
    camera.pan(f32::NAN, 0.0, 500.0);
    camera.pan(10.0, 0.0, 0.0);
    camera.pan(1e9, 0.0, 500.0);
    assert_eq!(camera, kept);
}
