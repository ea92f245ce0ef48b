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
    paint_with(format, Antialiasing::Msaa4)
}

/// [`paint_into`] with a renderer smoothing edges as `antialiasing` says.
fn paint_with(
    format: wgpu::TextureFormat,
    antialiasing: Antialiasing,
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
        &SceneParams::default(),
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
fn software_adapters_get_fxaa_and_gpus_msaa() {
    use wgpu::DeviceType;
    assert_eq!(
        Antialiasing::for_device_type(DeviceType::Cpu),
        Antialiasing::Fxaa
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
    assert_eq!(Antialiasing::Fxaa.sample_count(), 1);
    assert_eq!(Antialiasing::Msaa4.sample_count(), 4);
    // lavapipe (llvmpipe) says it is a CPU: the UI tests draw the FXAA path.
    let headless = common::lavapipe();
    assert_eq!(
        Antialiasing::for_adapter(&headless.adapter_info),
        Antialiasing::Fxaa,
        "{:?}",
        headless.adapter_info
    );
}

/// The offscreen pixel at (x, y), clamped to the image as the blit's sampler clamps.
fn clamped(image: &image::RgbaImage, x: i64, y: i64) -> [u8; 4] {
    let cx = x.clamp(0, i64::from(image.width()) - 1);
    let cy = y.clamp(0, i64::from(image.height()) - 1);
    image
        .get_pixel(
            u32::try_from(cx).expect("clamped"),
            u32::try_from(cy).expect("clamped"),
        )
        .0
}

#[test]
fn fxaa_keeps_flat_areas_exact_and_smooths_edges() {
    let (offscreen, painted) = paint_with(wgpu::TextureFormat::Rgba8Unorm, Antialiasing::Fxaa);
    assert_eq!([offscreen.width(), offscreen.height()], SCENE_SIZE);
    let [ox, oy] = VIEWPORT_ORIGIN;
    let mut smoothed = 0;
    let mut flat = 0;
    for (x, y, pixel) in painted.enumerate_pixels() {
        let inside = (ox..ox + SCENE_SIZE[0]).contains(&x) && (oy..oy + SCENE_SIZE[1]).contains(&y);
        if !inside {
            assert_eq!(
                pixel.0,
                [255, 0, 255, 255],
                "pixel ({x}, {y}) is outside the viewport"
            );
            continue;
        }
        let (sx, sy) = (i64::from(x - ox), i64::from(y - oy));
        let own = clamped(&offscreen, sx, sy);
        // FXAA looks at the pixel and its four diagonal neighbours first: where
        // they are all alike there is no edge, and the pixel is copied exactly.
        let alike = [(-1, -1), (1, -1), (-1, 1), (1, 1)]
            .iter()
            .all(|(dx, dy)| clamped(&offscreen, sx + dx, sy + dy) == own);
        if alike {
            flat += 1;
            assert_eq!(pixel.0, own, "flat pixel ({sx}, {sy}) changed");
        } else if pixel.0 != own {
            smoothed += 1;
        }
    }
    let total = SCENE_SIZE[0] * SCENE_SIZE[1];
    assert!(
        flat > total / 3,
        "{flat} of {total} pixels flat: the scene should have open background"
    );
    assert!(smoothed >= 20, "only {smoothed} edge pixels were smoothed");
}

#[test]
fn one_sample_draws_the_scene_msaa_draws() {
    // Away from edges (where 4 samples blend), a pixel fully inside one
    // surface has the same color with one sample as with four.
    let (msaa, _) = paint_with(wgpu::TextureFormat::Rgba8Unorm, Antialiasing::Msaa4);
    let (single, _) = paint_with(wgpu::TextureFormat::Rgba8Unorm, Antialiasing::Fxaa);
    let total = msaa.pixels().len();
    let same = msaa
        .pixels()
        .zip(single.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0.iter()).all(|(p, q)| p.abs_diff(*q) <= 2))
        .count();
    assert!(
        same * 100 >= total * 85,
        "only {same} of {total} pixels alike with one sample and with four"
    );
    assert!(
        same < total,
        "the one-sample image should differ at some edges"
    );
}
