//! Lavapipe renders of the scene at fixed angles, compared with the reference
//! images in `tests/reference/` (`UPDATE_REFERENCES=1` rewrites them).

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

mod common;

use glam::{DMat4, DVec3};
use mat4lab_core::rodrigues::rotation;
use mat4lab_render::SceneParams;

const SIZE: [u32; 2] = [320, 240];

/// The scene of the axis-angle lesson: the model rotated by `angle_deg` about
/// `axis`, the axis and its arc drawn, the ghost at the identity.
fn axis_angle_scene(axis: DVec3, angle_deg: f64) -> SceneParams {
    let angle_rad = angle_deg.to_radians();
    SceneParams {
        world_from_model: rotation(axis, angle_rad).expect("a valid axis"),
        rotation_axis: Some(axis.normalize()),
        arc_angle_rad: Some(angle_rad),
        ..SceneParams::default()
    }
}

fn check(name: &str, params: &SceneParams) {
    let image = mat4lab_test_support::lavapipe()
        .render_image(SIZE, params)
        .expect("render");
    assert_eq!(image.dimensions(), (SIZE[0], SIZE[1]));
    mat4lab_test_support::assert_matches_reference(env!("CARGO_MANIFEST_DIR"), name, &image);
}

#[test]
fn identity_matches_reference() {
    check("identity", &SceneParams::default());
}

#[test]
fn rotation_z_30deg_matches_reference() {
    check("rot_z_30deg", &axis_angle_scene(DVec3::Z, 30.0));
}

#[test]
fn rotation_z_90deg_matches_reference() {
    check("rot_z_90deg", &axis_angle_scene(DVec3::Z, 90.0));
}

#[test]
fn rotation_111_120deg_matches_reference() {
    check("rot_111_120deg", &axis_angle_scene(DVec3::ONE, 120.0));
}

#[test]
fn light_theme_translation_highlight_matches_reference() {
    // A translated, non-uniformly scaled model with column 0 highlighted, on the light background.
    let params = SceneParams {
        world_from_model: DMat4::from_translation(DVec3::new(0.6, 0.2, -0.4))
            * DMat4::from_scale(DVec3::new(1.3, 0.8, 1.0)),
        highlight_column: Some(0),
        dark_background: false,
        ..SceneParams::default()
    };
    check("light_translate_scale_highlight_x", &params);
}

#[test]
fn target_pose_beside_a_turned_model_matches_reference() {
    // The model turned 30° about z (its ghost shows at the identity), the
    // target pose turned -40° about y and moved 2.5 along x, the view framed.
    let mut params = SceneParams {
        world_from_model: rotation(DVec3::Z, 30_f64.to_radians()).expect("a valid axis"),
        target_pose: Some(
            DMat4::from_translation(DVec3::new(2.5, 0.0, 0.0))
                * rotation(DVec3::Y, (-40_f64).to_radians()).expect("a valid axis"),
        ),
        ..SceneParams::default()
    };
    let aspect = SIZE[0] as f32 / SIZE[1] as f32;
    params.camera = params.camera.framing(&params.points_to_frame(), aspect);
    check("target_pose_beside_rot_z_30deg", &params);
}

#[test]
fn gimbal_zyx_30_20_40_matches_reference() {
    check(
        "gimbal_zyx_30_20_40",
        &common::gimbal_scene(common::ZYX, [30.0, 20.0, 40.0]),
    );
}

#[test]
fn locked_gimbal_zyx_30_90_40_matches_reference() {
    check(
        "gimbal_zyx_30_90_40_locked",
        &common::gimbal_scene(common::ZYX, [30.0, 90.0, 40.0]),
    );
}

#[test]
fn render_sizes_are_exact_including_odd_widths() {
    // 61 * 4 bytes is not a multiple of 256: the readback must drop the row padding.
    for size in [[61, 37], [1, 1], [257, 3]] {
        let image = mat4lab_test_support::lavapipe()
            .render_image(size, &SceneParams::default())
            .expect("render");
        assert_eq!(image.dimensions(), (size[0], size[1]));
    }
}

#[test]
fn zero_size_is_an_error() {
    let error = mat4lab_test_support::lavapipe()
        .render_image([0, 10], &SceneParams::default())
        .expect_err("a zero width");
    assert!(error.to_string().contains("0x10"), "{error}");
}

#[test]
fn a_turning_arc_renders_as_a_fresh_renderer_would_at_each_angle() {
    // One renderer through a turn (the arc is rebuilt each frame; its indices
    // are written only when its number of segments changes) against a fresh
    // renderer for each angle: the same image, byte for byte.
    let turning = mat4lab_render::Headless::lavapipe().expect("lavapipe");
    for angle_deg in [30.0, 31.0, 33.5, 90.0, 200.0, 359.0, -60.0, -61.0, 30.0] {
        let params = axis_angle_scene(DVec3::new(0.3, 1.0, 0.2), angle_deg);
        let after_turn = turning.render_image(SIZE, &params).expect("render");
        let fresh = mat4lab_render::Headless::lavapipe()
            .expect("lavapipe")
            .render_image(SIZE, &params)
            .expect("render");
        let differing = after_turn
            .pixels()
            .zip(fresh.pixels())
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            differing, 0,
            "{angle_deg}°: pixels that differ from a fresh render"
        );
    }
}
