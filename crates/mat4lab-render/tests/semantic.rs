//! Checks of what the picture means, valid on any rasterizer: markers land where
//! the matrix sends them, both by the CPU projection and by the rendered pixels.

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

mod common;

use glam::{DMat4, DVec3};
use mat4lab_core::assert_approx_eq;
use mat4lab_core::rodrigues::rotation;
use mat4lab_render::{MODEL_MARKERS, OrbitCamera, SceneParams, project_to_screen};
use mat4lab_test_support::{Hue, hue, hue_around};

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

/// Whether a pixel shows the gimbal lock's amber ([`mat4lab_render::GIMBAL_LOCK_COLOR`],
/// lit): red and about two thirds as much green, and next to no blue, which
/// every other color of the scene has (the F's orange front included).
fn is_lock_amber(pixel: &image::Rgba<u8>) -> bool {
    let [r, g, b, _] = pixel.0.map(u32::from);
    r >= 100 && b * 10 <= r && g * 100 >= r * 45 && g * 100 <= r * 85
}

/// The image's pixels that show the lock's amber.
fn amber_pixels(image: &image::RgbaImage) -> usize {
    image.pixels().filter(|p| is_lock_amber(p)).count()
}

/// Of 120 points along the centre line of ring `i` of `params`' gimbal, the
/// fraction whose pixel shows the axis color `axis_hue` (and is not amber),
/// and the fraction that shows the lock's amber.
fn ring_colors(
    image: &image::RgbaImage,
    params: &SceneParams,
    i: usize,
    axis_hue: Hue,
) -> [f64; 2] {
    let ring = params.gimbal.expect("a gimbal").rings[i];
    let (u, v) = match ring.axis {
        mat4lab_core::convert::Axis::X => (DVec3::Y, DVec3::Z),
        mat4lab_core::convert::Axis::Y => (DVec3::Z, DVec3::X),
        mat4lab_core::convert::Axis::Z => (DVec3::X, DVec3::Y),
    };
    const SAMPLES: u32 = 120;
    let (mut axis_colored, mut amber) = (0, 0);
    for k in 0..SAMPLES {
        let t = std::f64::consts::TAU * f64::from(k) / f64::from(SAMPLES);
        let point = ring
            .world_from_ring
            .transform_point3((u * t.cos() + v * t.sin()) * ring.radius);
        let [x, y] = screen(&params.camera, point);
        let pixel = image.get_pixel(x.floor() as u32, y.floor() as u32);
        // (The classifier would call amber red: amber is looked for first.)
        if is_lock_amber(pixel) {
            amber += 1;
        } else if hue(pixel) == axis_hue {
            axis_colored += 1;
        }
    }
    [axis_colored, amber].map(|n| f64::from(n) / f64::from(SAMPLES))
}

/// The gimbal of intrinsic ZYX at (30°, 20°, 40°) and, locked, at (30°, 90°,
/// 40°): every ring shows along its line in its axis color (z blue, y green,
/// x red), except that the locked gimbal's outer and inner rings show amber
/// instead; the unlocked gimbal shows no amber anywhere, on both backgrounds.
#[test]
fn a_locked_gimbal_shows_its_outer_and_inner_rings_in_amber() {
    let device = mat4lab_test_support::lavapipe();
    let axis_hues = [Hue::Blue, Hue::Green, Hue::Red];
    for dark_background in [true, false] {
        for (pitch_deg, locked) in [(20.0, false), (90.0, true)] {
            let params = SceneParams {
                dark_background,
                ..common::gimbal_scene(common::ZYX, [30.0, pitch_deg, 40.0])
            };
            assert_eq!(params.gimbal.expect("a gimbal").locked, locked);
            let image = device.render_image(SIZE, &params).expect("render");
            let what = format!("pitch {pitch_deg}°, dark background {dark_background}");
            let amber = amber_pixels(&image);
            if locked {
                assert!(amber > 500, "{what}: {amber} amber pixels");
            } else {
                assert_eq!(amber, 0, "{what}: amber pixels");
            }
            for (i, axis_hue) in axis_hues.into_iter().enumerate() {
                let [axis_colored, amber] = ring_colors(&image, &params, i, axis_hue);
                let highlighted = locked && i != 1;
                let (shown, hidden) = if highlighted {
                    (amber, axis_colored)
                } else {
                    (axis_colored, amber)
                };
                assert!(
                    shown >= 0.6 && hidden <= 0.1,
                    "{what}: ring {i} ({axis_hue:?}, highlighted {highlighted}): \
                     {axis_colored:.2} of its line in the axis color, {amber:.2} amber"
                );
            }
        }
    }
}
