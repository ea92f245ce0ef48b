//! The 3D view on screen is the scene renderer's image, pixel for pixel: the
//! blit copies the renderer's `Rgba8Unorm` texture into egui's pass over the
//! view's rect, one texel per pixel, at an integer and a fractional scale (the
//! render crate's `paint.rs` checks the blit alone, for each target format).

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use mat4lab_render::SceneRenderer;
use mat4lab_ui::Mat4LabApp;

fn shows_the_scene_image(size: [f32; 2], pixels_per_point: f32) {
    let render_state = egui_kittest::wgpu::create_render_state(
        mat4lab_test_support::lavapipe_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let options = common::still([1.0, 1.0, 1.0], "120deg");
    let mut h = Harness::builder()
        .with_size(egui::vec2(size[0], size[1]))
        .with_pixels_per_point(pixels_per_point)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            render_state.clone(),
        ))
        .build_eframe(move |cc| Mat4LabApp::new(cc, options, Vec::new()));
    h.run();
    let screen = h.render().expect("render the harness");
    let view = h.get_by_label_contains("3D view").rect();

    let renderer = render_state.renderer.read();
    let scene = renderer
        .callback_resources
        .get::<SceneRenderer>()
        .expect("the app installed its scene renderer");
    let texture = scene.color_texture().expect("the scene was rendered");
    let image = mat4lab_render::read_texture(&render_state.device, &render_state.queue, texture)
        .expect("read the scene back");

    let ppp = pixels_per_point;
    // The viewport egui-wgpu gives the callback, by egui's own rule.
    let viewport =
        egui::epaint::ViewportInPixels::from_points(&view, ppp, [screen.width(), screen.height()]);
    let px = |v: i32| u32::try_from(v).expect("a viewport inside the screen");
    assert_eq!(
        [image.width(), image.height()],
        [px(viewport.width_px), px(viewport.height_px)],
        "the scene is rendered at the size in pixels of the view's viewport"
    );
    let (x0, y0) = (px(viewport.left_px), px(viewport.top_px));
    let mut worst = 0;
    for (x, y, expected) in image.enumerate_pixels() {
        let shown = screen.get_pixel(x0 + x, y0 + y);
        let diff = expected
            .0
            .iter()
            .zip(shown.0.iter())
            .map(|(a, b)| a.abs_diff(*b))
            .max()
            .unwrap_or(0);
        assert!(
            diff <= 1,
            "{ppp}x: view pixel ({x}, {y}) shows {shown:?}, the scene image has {expected:?}"
        );
        worst = worst.max(diff);
    }
    // The image is not one color: the model and the grid are in it.
    let first = image.get_pixel(0, 0);
    assert!(
        image.pixels().any(|p| p != first),
        "the scene image is uniform: nothing was drawn"
    );
    println!("{ppp}x: largest difference {worst}");
}

#[test]
fn the_view_shows_the_scene_image_pixel_for_pixel() {
    shows_the_scene_image([600.0, 400.0], 1.0);
}

#[test]
fn the_view_shows_the_scene_image_pixel_for_pixel_at_a_fractional_scale() {
    // A projector's 1.5× scale: the view's rect falls between pixels.
    shows_the_scene_image([600.0, 400.0], 1.5);
}
