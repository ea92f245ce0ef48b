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

const SIZE: [u32; 2] = [320, 240];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Hue {
    Red,
    Green,
    Blue,
    Other,
}

/// The dominant hue of a pixel, with a clear margin (lighting only scales colors).
fn hue(pixel: &image::Rgba<u8>) -> Hue {
    let [r, g, b, _] = pixel.0.map(i32::from);
    if r > g + 60 && r > b + 60 {
        Hue::Red
    } else if g > r + 50 && g > b + 40 {
        Hue::Green
    } else if b > r + 50 && b > g + 30 {
        Hue::Blue
    } else {
        Hue::Other
    }
}

/// The hue most of the 5x5 pixels around `at` (in pixels, origin top-left) share,
/// asserting at least 20 of the 25 agree.
fn hue_around(image: &image::RgbaImage, at: [f32; 2]) -> Hue {
    let (cx, cy) = (at[0].floor() as i64, at[1].floor() as i64);
    let mut hues = Vec::new();
    for dy in -2..=2 {
        for dx in -2..=2 {
            let (x, y) = (cx + dx, cy + dy);
            let x = u32::try_from(x).expect("inside the image");
            let y = u32::try_from(y).expect("inside the image");
            hues.push(hue(image.get_pixel(x, y)));
        }
    }
    let counted = [Hue::Red, Hue::Green, Hue::Blue, Hue::Other]
        .map(|h| (h, hues.iter().filter(|&&x| x == h).count()));
    let (best, count) = counted
        .into_iter()
        .max_by_key(|&(_, n)| n)
        .expect("four hues");
    assert!(count >= 20, "no clear hue around {at:?}: {counted:?}");
    best
}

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
    let device = common::lavapipe();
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
    let image = common::lavapipe()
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
    let image = common::lavapipe()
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
