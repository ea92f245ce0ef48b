//! The blit into egui's pass: the widget shows the offscreen image's colors exactly,
//! whether egui's target is sRGB or not, and fills exactly the viewport egui sets.

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

mod common;

use mat4lab_render::{SceneParams, SceneRenderer};

const SCENE_SIZE: [u32; 2] = [64, 48];
const TARGET_SIZE: [u32; 2] = [100, 80];
/// Where egui would put the widget: (x, y) of its top-left corner in the target.
const VIEWPORT_ORIGIN: [u32; 2] = [20, 10];
/// What the target is cleared to, outside the widget.
const CLEAR: wgpu::Color = wgpu::Color {
    r: 1.0,
    g: 0.0,
    b: 1.0,
    a: 1.0,
};

/// A render target of `size` and `format` that can be read back.
fn target_texture(
    device: &wgpu::Device,
    size: [u32; 2],
    format: wgpu::TextureFormat,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("test paint target"),
        size: wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// egui's pass into `view`, cleared to [`CLEAR`]: egui hands the callback a
/// `RenderPass<'static>`.
fn egui_pass(
    encoder: &mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
) -> wgpu::RenderPass<'static> {
    encoder
        .begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("test paint pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(CLEAR),
                    store: wgpu::StoreOp::Store,
                },
            })],
            ..Default::default()
        })
        .forget_lifetime()
}

/// Renders the scene and paints it into a target of `format`, as egui would; returns
/// (the offscreen image, the painted target), both as RGBA8 bytes as stored.
fn paint_into(format: wgpu::TextureFormat) -> (image::RgbaImage, image::RgbaImage) {
    let headless = mat4lab_test_support::lavapipe();
    let (device, queue) = (&headless.device, &headless.queue);
    let mut renderer = SceneRenderer::new(device, format);
    let target = target_texture(device, TARGET_SIZE, format);
    let target_view = target.create_view(&wgpu::TextureViewDescriptor::default());
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("test paint encoder"),
    });
    renderer.render(
        device,
        queue,
        &mut encoder,
        SCENE_SIZE,
        &SceneParams::default(),
    );
    {
        let mut pass = egui_pass(&mut encoder, &target_view);
        pass.set_viewport(
            VIEWPORT_ORIGIN[0] as f32,
            VIEWPORT_ORIGIN[1] as f32,
            SCENE_SIZE[0] as f32,
            SCENE_SIZE[1] as f32,
            0.0,
            1.0,
        );
        renderer.paint(&mut pass);
    }
    queue.submit([encoder.finish()]);
    let offscreen = headless
        .read_texture(renderer.color_texture().expect("rendered"))
        .expect("read offscreen");
    let painted = headless.read_texture(&target).expect("read target");
    (offscreen, painted)
}

fn assert_painted_equals_offscreen(format: wgpu::TextureFormat) {
    let (offscreen, painted) = paint_into(format);
    let [ox, oy] = VIEWPORT_ORIGIN;
    for (x, y, pixel) in painted.enumerate_pixels() {
        let inside = (ox..ox + SCENE_SIZE[0]).contains(&x) && (oy..oy + SCENE_SIZE[1]).contains(&y);
        if inside {
            let expected = offscreen.get_pixel(x - ox, y - oy);
            // Decoding to linear in f32 and the target's sRGB encoding round-trip an
            // 8-bit value to itself, up to one step of rounding.
            let diff = expected
                .0
                .iter()
                .zip(pixel.0.iter())
                .map(|(a, b)| a.abs_diff(*b))
                .max();
            assert!(
                diff.is_some_and(|d| d <= 1),
                "{format:?}: pixel ({x}, {y}) is {pixel:?}, the offscreen image has {expected:?}"
            );
        } else {
            assert_eq!(
                pixel.0,
                [255, 0, 255, 255],
                "{format:?}: pixel ({x}, {y}) is outside the viewport"
            );
        }
    }
}

#[test]
fn paint_into_rgba8_unorm_shows_the_offscreen_colors() {
    assert_painted_equals_offscreen(wgpu::TextureFormat::Rgba8Unorm);
}

#[test]
fn paint_into_rgba8_srgb_shows_the_offscreen_colors() {
    assert_painted_equals_offscreen(wgpu::TextureFormat::Rgba8UnormSrgb);
}

#[test]
fn paint_into_bgra8_unorm_shows_the_offscreen_colors() {
    assert_painted_equals_offscreen(wgpu::TextureFormat::Bgra8Unorm);
}

#[test]
fn paint_into_bgra8_srgb_shows_the_offscreen_colors() {
    assert_painted_equals_offscreen(wgpu::TextureFormat::Bgra8UnormSrgb);
}

/// Renders `params` at `size` and submits, with no paint (as the headless renderer does).
fn render_only(
    headless: &mat4lab_render::Headless,
    renderer: &mut SceneRenderer,
    size: [u32; 2],
    params: &SceneParams,
) {
    let mut encoder = headless
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("test render"),
        });
    renderer.render(
        &headless.device,
        &headless.queue,
        &mut encoder,
        size,
        params,
    );
    headless.queue.submit([encoder.finish()]);
}

#[test]
fn resizing_recreates_the_targets() {
    let headless = mat4lab_test_support::lavapipe();
    let mut renderer = SceneRenderer::new(&headless.device, wgpu::TextureFormat::Rgba8Unorm);
    assert!(renderer.color_texture().is_none());
    for size in [[32, 24], [50, 20], [50, 20]] {
        render_only(headless, &mut renderer, size, &SceneParams::default());
        let texture = renderer.color_texture().expect("rendered");
        assert_eq!([texture.width(), texture.height()], size);
        assert_eq!(texture.format(), wgpu::TextureFormat::Rgba8Unorm);
        assert!(texture.usage().contains(wgpu::TextureUsages::COPY_SRC));
    }
}

/// One frame as eframe draws it: the scene's `render`, then (when `submit`) the
/// blit into egui's pass and the submission; without `submit` the frame is
/// dropped before its paint, as eframe drops one whose surface gave no texture.
/// Returns the painted target (`None` for a dropped frame).
fn frame(
    headless: &mat4lab_render::Headless,
    renderer: &mut SceneRenderer,
    params: &SceneParams,
    submit: bool,
) -> Option<image::RgbaImage> {
    let (device, queue) = (&headless.device, &headless.queue);
    let target = target_texture(device, SCENE_SIZE, wgpu::TextureFormat::Rgba8Unorm);
    let view = target.create_view(&wgpu::TextureViewDescriptor::default());
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("test frame encoder"),
    });
    renderer.render(device, queue, &mut encoder, SCENE_SIZE, params);
    if !submit {
        return None;
    }
    {
        let mut pass = egui_pass(&mut encoder, &view);
        renderer.paint(&mut pass);
    }
    queue.submit([encoder.finish()]);
    Some(headless.read_texture(&target).expect("read frame target"))
}

#[test]
fn a_frame_that_asks_for_the_same_image_draws_no_scene_pass() {
    let headless = mat4lab_test_support::lavapipe();
    let mut renderer = SceneRenderer::new(&headless.device, wgpu::TextureFormat::Rgba8Unorm);
    let still = SceneParams::default();
    let first = frame(headless, &mut renderer, &still, true).expect("submitted");
    assert_eq!(renderer.scene_passes(), 1);
    // egui's settling passes, a hover, a typed digit: the same scene again.
    for _ in 0..3 {
        let again = frame(headless, &mut renderer, &still, true).expect("submitted");
        assert_eq!(
            renderer.scene_passes(),
            1,
            "no scene pass for the same image"
        );
        assert!(again == first, "the image shown again is the one drawn");
    }

    // A turned camera is a new image.
    let mut turned = still.clone();
    turned.camera.orbit(0.4, 0.1);
    let other = frame(headless, &mut renderer, &turned, true).expect("submitted");
    assert_eq!(renderer.scene_passes(), 2);
    assert!(other != first, "the turned camera shows another image");

    // A frame dropped before its paint (its pass never ran) does not count as
    // drawn: the next frame with the same scene draws it again.
    assert!(frame(headless, &mut renderer, &still, false).is_none());
    assert_eq!(renderer.scene_passes(), 3);
    let back = frame(headless, &mut renderer, &still, true).expect("submitted");
    assert_eq!(
        renderer.scene_passes(),
        4,
        "drawn again after the dropped frame"
    );
    assert!(back == first, "the same scene, the same image");

    // Another size is a new image too.
    render_only(headless, &mut renderer, [40, 30], &still);
    assert_eq!(renderer.scene_passes(), 5);
}

/// The draws of a scene pass: the world, the model and its ghost; the arc when
/// there is one; a gimbal adds one per ring and nothing when absent.
#[test]
fn a_gimbal_adds_a_draw_per_ring_and_only_when_shown() {
    let headless = mat4lab_test_support::lavapipe();
    let mut renderer = SceneRenderer::new(&headless.device, wgpu::TextureFormat::Rgba8Unorm);
    assert_eq!(renderer.scene_draws(), 0, "before the first pass");
    let plain = SceneParams::default();
    render_only(headless, &mut renderer, SCENE_SIZE, &plain);
    assert_eq!(renderer.scene_draws(), 3, "world, model, ghost");
    let turning = SceneParams {
        rotation_axis: Some(glam::DVec3::Z),
        arc_angle_rad: Some(1.0),
        ..SceneParams::default()
    };
    render_only(headless, &mut renderer, SCENE_SIZE, &turning);
    assert_eq!(renderer.scene_draws(), 4, "world, arc, model, ghost");
    for pitch_deg in [20.0, 90.0] {
        let gimbal = common::gimbal_scene(common::ZYX, [30.0, pitch_deg, 40.0]);
        render_only(headless, &mut renderer, SCENE_SIZE, &gimbal);
        assert_eq!(
            renderer.scene_draws(),
            6,
            "pitch {pitch_deg}°: world, 3 rings, model, ghost"
        );
    }
    // Without the gimbal again, its draws are gone.
    render_only(headless, &mut renderer, SCENE_SIZE, &plain);
    assert_eq!(
        renderer.scene_draws(),
        3,
        "world, model, ghost after a gimbal"
    );
}
