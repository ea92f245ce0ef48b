//! The blit into egui's pass: the widget shows the offscreen image's colors exactly,
//! whether egui's target is sRGB or not, and fills exactly the viewport egui sets.

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

mod common;

use mat4lab_render::{Antialiasing, PaintTarget, SceneParams, SceneRenderer};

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

/// Renders the scene and paints it into a target of `format`, as egui would; returns
/// (the offscreen image, the painted target), both as RGBA8 bytes as stored.
fn paint_into(format: wgpu::TextureFormat) -> (image::RgbaImage, image::RgbaImage) {
    paint_with(format, Antialiasing::Msaa4, false)
}

/// [`paint_into`] with a renderer smoothing edges as `antialiasing` says, of a
/// view that moves (`moving`) or not.
fn paint_with(
    format: wgpu::TextureFormat,
    antialiasing: Antialiasing,
    moving: bool,
) -> (image::RgbaImage, image::RgbaImage) {
    let headless = common::lavapipe();
    let (device, queue) = (&headless.device, &headless.queue);
    let mut renderer =
        SceneRenderer::for_paint_target(device, PaintTarget::color_only(format), antialiasing);
    assert_eq!(renderer.antialiasing(), antialiasing);
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("test paint target"),
        size: wgpu::Extent3d {
            width: TARGET_SIZE[0],
            height: TARGET_SIZE[1],
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let target_view = target.create_view(&wgpu::TextureViewDescriptor::default());
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("test paint encoder"),
    });
    renderer.render(
        device,
        queue,
        &mut encoder,
        SCENE_SIZE,
        &SceneParams {
            moving,
            ..SceneParams::default()
        },
    );
    {
        // egui hands the callback a RenderPass<'static>.
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("test paint pass"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(CLEAR),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            })
            .forget_lifetime();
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
fn a_moving_one_sample_frame_is_painted_as_it_was_drawn() {
    let (offscreen, painted) = paint_with(
        wgpu::TextureFormat::Rgba8Unorm,
        Antialiasing::Msaa4WhenStill,
        true,
    );
    let [ox, oy] = VIEWPORT_ORIGIN;
    for (x, y, pixel) in offscreen.enumerate_pixels() {
        assert_eq!(painted.get_pixel(x + ox, y + oy), pixel, "pixel ({x}, {y})");
    }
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

#[test]
fn resizing_recreates_the_targets() {
    let headless = common::lavapipe();
    let mut renderer = SceneRenderer::new(&headless.device, wgpu::TextureFormat::Rgba8Unorm);
    assert!(renderer.color_texture().is_none());
    for size in [[32, 24], [50, 20], [50, 20]] {
        let mut encoder = headless
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("test resize"),
            });
        renderer.render(
            &headless.device,
            &headless.queue,
            &mut encoder,
            size,
            &SceneParams::default(),
        );
        headless.queue.submit([encoder.finish()]);
        let texture = renderer.color_texture().expect("rendered");
        assert_eq!([texture.width(), texture.height()], size);
        assert_eq!(texture.format(), wgpu::TextureFormat::Rgba8Unorm);
        assert!(texture.usage().contains(wgpu::TextureUsages::COPY_SRC));
    }
}

#[test]
fn software_adapters_draw_one_sample_while_moving_and_gpus_always_four() {
    use wgpu::DeviceType;
    assert_eq!(
        Antialiasing::for_device_type(DeviceType::Cpu),
        Antialiasing::Msaa4WhenStill
    );
    for gpu in [
        DeviceType::DiscreteGpu,
        DeviceType::IntegratedGpu,
        DeviceType::VirtualGpu,
        DeviceType::Other,
    ] {
        assert_eq!(
            Antialiasing::for_device_type(gpu),
            Antialiasing::Msaa4,
            "{gpu:?}"
        );
    }
    assert_eq!(Antialiasing::Msaa4WhenStill.sample_count(true), 1);
    assert_eq!(Antialiasing::Msaa4WhenStill.sample_count(false), 4);
    assert_eq!(Antialiasing::Msaa4.sample_count(true), 4);
    assert_eq!(Antialiasing::Msaa4.sample_count(false), 4);
    // lavapipe (llvmpipe) says it is a CPU: the UI tests draw as a software renderer does.
    let headless = common::lavapipe();
    assert_eq!(
        Antialiasing::for_adapter(&headless.adapter_info),
        Antialiasing::Msaa4WhenStill,
        "{:?}",
        headless.adapter_info
    );
}

/// Renders `params` with `renderer` and reads its offscreen image back.
fn render_offscreen(
    headless: &mat4lab_render::Headless,
    renderer: &mut SceneRenderer,
    params: &SceneParams,
) -> image::RgbaImage {
    let mut encoder = headless
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("test offscreen"),
        });
    renderer.render(
        &headless.device,
        &headless.queue,
        &mut encoder,
        SCENE_SIZE,
        params,
    );
    headless.queue.submit([encoder.finish()]);
    headless
        .read_texture(renderer.color_texture().expect("rendered"))
        .expect("read offscreen")
}

#[test]
fn a_software_renderer_draws_one_sample_while_moving_and_four_when_still() {
    let headless = common::lavapipe();
    let target = PaintTarget::color_only(wgpu::TextureFormat::Rgba8Unorm);
    let still = SceneParams::default();
    let moving = SceneParams {
        moving: true,
        ..SceneParams::default()
    };
    let mut gpu = SceneRenderer::for_paint_target(&headless.device, target, Antialiasing::Msaa4);
    let reference = render_offscreen(headless, &mut gpu, &still);
    // A GPU draws 4 samples whether the view moves or not.
    assert_eq!(render_offscreen(headless, &mut gpu, &moving), reference);

    let mut software =
        SceneRenderer::for_paint_target(&headless.device, target, Antialiasing::Msaa4WhenStill);
    assert_eq!(software.antialiasing(), Antialiasing::Msaa4WhenStill);
    // Still, moving, still again: the targets and pipelines of both sample
    // counts live side by side, and a still frame is the GPU's image exactly.
    assert_eq!(render_offscreen(headless, &mut software, &still), reference);
    let single = render_offscreen(headless, &mut software, &moving);
    assert_eq!(render_offscreen(headless, &mut software, &still), reference);

    // Away from edges (where 4 samples blend), a pixel fully inside one surface
    // has the same color with one sample as with four.
    let total = reference.pixels().len();
    let alike = reference
        .pixels()
        .zip(single.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0.iter()).all(|(p, q)| p.abs_diff(*q) <= 2))
        .count();
    assert!(
        alike * 100 >= total * 85,
        "only {alike} of {total} pixels alike with one sample and with four"
    );
    assert!(
        alike < total,
        "the one-sample image should differ at some edges"
    );
}
