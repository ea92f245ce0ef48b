//! The target pose of a task: a white-ish translucent outline of the F where
//! the student must move the model, one draw more, kept in the framing, and
//! nothing at all for a matrix that is not finite.

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

use glam::{DMat4, DVec3};
use mat4lab_core::approx::{DEFAULT_TOL, approx_eq};
use mat4lab_render::{SceneParams, SceneRenderer, backdrop_color, project_to_screen};

const SIZE: [u32; 2] = [320, 240];

/// Where the target sits: beside the model, off the ground grid.
const TARGET_OFFSET: DVec3 = DVec3::new(2.5, 0.0, 0.0);

/// Points on the F's body in model space, well inside its faces: the middle
/// of the stem's front, of the top bar's front and of the middle bar's front.
const BODY_POINTS: [DVec3; 3] = [
    DVec3::new(-0.26, -0.3, 0.16),
    DVec3::new(0.15, 0.47, 0.16),
    DVec3::new(0.08, 0.08, 0.16),
];

fn target_params(target_pose: Option<DMat4>) -> SceneParams {
    SceneParams {
        target_pose,
        ..SceneParams::default()
    }
}

/// The 5x5 pixels around `at` (in pixels, origin top-left).
fn pixels_around(image: &image::RgbaImage, at: [f32; 2]) -> Vec<[u8; 4]> {
    let (cx, cy) = (at[0].floor() as i64, at[1].floor() as i64);
    let mut pixels = Vec::new();
    for dy in -2..=2 {
        for dx in -2..=2 {
            let pixel = u32::try_from(cx + dx)
                .ok()
                .zip(u32::try_from(cy + dy).ok())
                .and_then(|(x, y)| image.get_pixel_checked(x, y));
            pixels.push(pixel.expect("inside the image").0);
        }
    }
    pixels
}

/// Whether `pixel` shows the backdrop (within a rounding step or two).
fn is_backdrop(pixel: [u8; 4], dark_background: bool) -> bool {
    let backdrop = backdrop_color(dark_background, false);
    pixel
        .iter()
        .zip(backdrop)
        .all(|(&p, b)| approx_eq(f64::from(p), f64::from(b) * 255.0, 2.0))
}

/// Whether `pixel` is gray: its channels within 12 of each other (the F's
/// faces and the ghost differ by 60 and more).
fn is_gray(pixel: [u8; 4]) -> bool {
    let [r, g, b, _] = pixel.map(i32::from);
    r.max(g).max(b) - r.min(g).min(b) <= 12
}

/// With a target translated beside the model (the view framed to show it),
/// the pixels where its body
/// projects are gray and clearly off the backdrop (lighter on the dark
/// background, darker on the light one); without it they are the backdrop.
#[test]
fn a_target_pose_shows_gray_where_it_projects_and_nothing_without_it() {
    let device = mat4lab_test_support::lavapipe();
    let pose = DMat4::from_translation(TARGET_OFFSET);
    for dark_background in [true, false] {
        let mut with = SceneParams {
            dark_background,
            ..target_params(Some(pose))
        };
        // The view framed to keep the target in it, as the widget frames it.
        let aspect = SIZE[0] as f32 / SIZE[1] as f32;
        with.camera = with.camera.framing(&with.points_to_frame(), aspect);
        let without = SceneParams {
            target_pose: None,
            ..with.clone()
        };
        let shown = device
            .render_image(SIZE, &with)
            .expect("render with target");
        let absent = device.render_image(SIZE, &without).expect("render without");
        let backdrop = backdrop_color(dark_background, false).map(|c| f64::from(c) * 255.0);
        for point in BODY_POINTS {
            let at = project_to_screen(&with.camera, SIZE, pose.transform_point3(point))
                .expect("in front of the camera");
            let what = format!("{point} of the target at {at:?}, dark {dark_background}");
            for pixel in pixels_around(&absent, at) {
                assert!(
                    is_backdrop(pixel, dark_background),
                    "{what} without a target: {pixel:?}"
                );
            }
            for pixel in pixels_around(&shown, at) {
                assert!(is_gray(pixel), "{what}: {pixel:?} is not gray");
                let level = f64::from(pixel[1]);
                let contrast = if dark_background {
                    level - backdrop[1]
                } else {
                    backdrop[1] - level
                };
                assert!(
                    contrast >= 25.0,
                    "{what}: {pixel:?} is too near the backdrop"
                );
            }
        }
        // And it is the target that shows there: the model and its ghost
        // (both at the origin) look the same with and without it.
        let model_at =
            project_to_screen(&with.camera, SIZE, BODY_POINTS[1]).expect("in front of the camera");
        assert_eq!(
            pixels_around(&shown, model_at),
            pixels_around(&absent, model_at),
            "the model, dark {dark_background}"
        );
    }
}

/// Renders `params` at `SIZE` and submits.
fn render(headless: &mat4lab_render::Headless, renderer: &mut SceneRenderer, params: &SceneParams) {
    let mut encoder = headless
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("test render"),
        });
    renderer.render(
        &headless.device,
        &headless.queue,
        &mut encoder,
        SIZE,
        params,
    );
    headless.queue.submit([encoder.finish()]);
}

/// A target adds exactly one draw, with the ghost shown or hidden.
#[test]
fn a_target_pose_adds_exactly_one_draw() {
    let headless = mat4lab_test_support::lavapipe();
    let mut renderer = SceneRenderer::new(&headless.device, wgpu::TextureFormat::Rgba8Unorm);
    let pose = DMat4::from_translation(TARGET_OFFSET);
    for show_ghost in [true, false] {
        let plain = SceneParams {
            show_ghost,
            ..SceneParams::default()
        };
        render(headless, &mut renderer, &plain);
        let without = renderer.scene_draws();
        let with = SceneParams {
            target_pose: Some(pose),
            ..plain.clone()
        };
        render(headless, &mut renderer, &with);
        assert_eq!(
            renderer.scene_draws(),
            without + 1,
            "ghost {show_ghost}: the target's draw"
        );
        render(headless, &mut renderer, &plain);
        assert_eq!(
            renderer.scene_draws(),
            without,
            "ghost {show_ghost}: gone with the target"
        );
    }
}

/// Whether `a` and `b` are the same point, within the project's tolerance.
fn same_point(a: DVec3, b: DVec3) -> bool {
    approx_eq((a - b).length(), 0.0, DEFAULT_TOL)
}

/// The framing keeps the target in view: its corners are among the points.
#[test]
fn points_to_frame_include_the_target_corners() {
    let pose = DMat4::from_translation(DVec3::new(4.0, -1.0, 2.0))
        * DMat4::from_rotation_y(0.7)
        * DMat4::from_scale(DVec3::splat(1.5));
    let without = target_params(None).points_to_frame();
    let with = target_params(Some(pose)).points_to_frame();
    let added: Vec<DVec3> = with
        .iter()
        .filter(|p| !without.iter().any(|q| same_point(**p, *q)))
        .copied()
        .collect();
    // The F's outline has 10 corners, front and back.
    assert_eq!(added.len(), 20, "{added:?}");
    // Each is a corner of the F's body (|z| = its half depth) under the pose,
    // and the front and back of the F's bounding box are both there.
    let inverse = pose.inverse();
    let in_model: Vec<DVec3> = added.iter().map(|p| inverse.transform_point3(*p)).collect();
    for corner in &in_model {
        assert!(
            approx_eq(corner.z.abs(), 0.16, DEFAULT_TOL),
            "{corner}: not on the F's front or back"
        );
    }
    let extreme = |f: fn(&DVec3) -> f64, want: f64| {
        in_model.iter().any(|c| approx_eq(f(c), want, DEFAULT_TOL))
    };
    assert!(extreme(|c| c.x, -0.40) && extreme(|c| c.x, 0.45));
    assert!(extreme(|c| c.y, -0.60) && extreme(|c| c.y, 0.60));
    // So the framed camera sees them.
    let framed = SceneParams::default().camera.framing(&with, 1.5);
    assert!(framed.sees_all(&added, 1.5, 0.0), "{framed:?}");
}

/// A pose with a NaN or an infinite entry draws nothing, adds no point to
/// frame, and renders the same image as no target.
#[test]
fn a_non_finite_target_pose_draws_nothing() {
    let headless = mat4lab_test_support::lavapipe();
    let mut renderer = SceneRenderer::new(&headless.device, wgpu::TextureFormat::Rgba8Unorm);
    render(headless, &mut renderer, &target_params(None));
    let draws = renderer.scene_draws();
    let none = headless
        .render_image(SIZE, &target_params(None))
        .expect("render without target");
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut pose = DMat4::from_translation(TARGET_OFFSET);
        pose.w_axis.x = bad;
        let params = target_params(Some(pose));
        render(headless, &mut renderer, &params);
        assert_eq!(renderer.scene_draws(), draws, "{bad}: no draw");
        let points = params.points_to_frame();
        let plain = target_params(None).points_to_frame();
        assert_eq!(points.len(), plain.len(), "{bad}: no points");
        assert!(
            points.iter().zip(&plain).all(|(p, q)| same_point(*p, *q)),
            "{bad}: the same points"
        );
        let image = headless.render_image(SIZE, &params).expect("render");
        assert!(image == none, "{bad}: the image without a target");
    }
}
