//! Checks of what the picture means, valid on any rasterizer: markers land where
//! the matrix sends them, both by the CPU projection and by the rendered pixels.

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

use glam::{DMat4, DVec3};
use mat4lab_core::assert_approx_eq;
use mat4lab_core::rodrigues::rotation;
use mat4lab_render::{MODEL_MARKERS, OrbitCamera, SceneParams, project_to_screen};
use mat4lab_test_support::{Hue, hue_around};

const SIZE: [u32; 2] = [320, 240];

fn screen(camera: &OrbitCamera, point_in_world: DVec3) -> [f32; 2] {
    project_to_screen(camera, SIZE, point_in_world).expect("in front of the camera")
}

fn assert_screen_eq(a: [f32; 2], b: [f32; 2]) {
    assert_approx_eq!(f64::from(a[0]), f64::from(b[0]), 1e-3);
    assert_approx_eq!(f64::from(a[1]), f64::from(b[1]), 1e-3);
}

fn rot_z_90() -> DMat4 {
    rotation(DVec3::Z, std::f64::consts::FRAC_PI_2).expect("z is a valid axis")
}

#[test]
fn rotated_x_marker_projects_where_the_y_marker_was() {
    let camera = OrbitCamera::default();
    let rotated_x_tip = rot_z_90().transform_point3(MODEL_MARKERS[0]);
    assert_screen_eq(
        screen(&camera, rotated_x_tip),
        screen(&camera, MODEL_MARKERS[1]),
    );
    // And it really moved: the unrotated +x tip is elsewhere on screen.
    let unrotated = screen(&camera, MODEL_MARKERS[0]);
    let rotated = screen(&camera, rotated_x_tip);
    assert!((unrotated[0] - rotated[0]).abs() + (unrotated[1] - rotated[1]).abs() > 50.0);
}

#[test]
fn rotated_x_marker_shows_red_where_green_y_marker_was() {
    let device = mat4lab_test_support::lavapipe();
    let camera = OrbitCamera::default();
    let place = screen(&camera, MODEL_MARKERS[1]);

    let identity = device
        .render_image(SIZE, &SceneParams::default())
        .expect("render at angle 0");
    assert_eq!(
        hue_around(&identity, place),
        Hue::Green,
        "the +y marker at angle 0"
    );

    let rotated_params = SceneParams {
        world_from_model: rot_z_90(),
        ..SceneParams::default()
    };
    let rotated = device
        .render_image(SIZE, &rotated_params)
        .expect("render at 90deg");
    let rotated_x_tip = screen(&camera, rot_z_90().transform_point3(MODEL_MARKERS[0]));
    assert_eq!(
        hue_around(&rotated, rotated_x_tip),
        Hue::Red,
        "the +x marker after 90deg about z"
    );
}

#[test]
fn each_marker_shows_its_axis_color_at_identity() {
    let image = mat4lab_test_support::lavapipe()
        .render_image(SIZE, &SceneParams::default())
        .expect("render");
    let camera = OrbitCamera::default();
    for (marker, expected) in MODEL_MARKERS.iter().zip([Hue::Red, Hue::Green, Hue::Blue]) {
        assert_eq!(
            hue_around(&image, screen(&camera, *marker)),
            expected,
            "marker {marker}"
        );
    }
}

#[test]
fn markers_follow_a_translation() {
    let t = DVec3::new(0.5, -0.3, 0.2);
    let params = SceneParams {
        world_from_model: DMat4::from_translation(t),
        ..SceneParams::default()
    };
    let image = mat4lab_test_support::lavapipe()
        .render_image(SIZE, &params)
        .expect("render");
    let camera = OrbitCamera::default();
    for (marker, expected) in MODEL_MARKERS.iter().zip([Hue::Red, Hue::Green, Hue::Blue]) {
        let at = screen(&camera, params.world_from_model.transform_point3(*marker));
        assert_eq!(
            hue_around(&image, at),
            expected,
            "marker {marker} translated by {t}"
        );
    }
}
