//! The offscreen targets: sized as asked (a zero side counts as 1), recreated
//! only when the size changes, and counted, so that the UI knows when the egui
//! texture showing them must be updated.

#![allow(
    clippy::expect_used,
    reason = "test helpers: a failed expect is a failed test, with its message"
)]

mod common;

use mat4lab_render::{OFFSCREEN_FORMAT, SceneParams, SceneRenderer};

#[test]
fn resizing_recreates_the_targets() {
    let headless = common::lavapipe();
    let mut renderer = SceneRenderer::new(&headless.device);
    assert!(renderer.color_texture().is_none());
    assert!(renderer.color_view().is_none());
    assert_eq!(renderer.targets_generation(), 0);
    // (size asked, generation after it): the same size again keeps the targets.
    for (size, generation) in [([32, 24], 1), ([50, 20], 2), ([50, 20], 2), ([32, 24], 3)] {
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
        assert_eq!(renderer.targets_generation(), generation, "after {size:?}");
        assert_eq!(renderer.size_px(), Some(size));
        let texture = renderer.color_texture().expect("rendered");
        assert_eq!([texture.width(), texture.height()], size);
        assert_eq!(texture.format(), OFFSCREEN_FORMAT);
        assert_eq!(
            OFFSCREEN_FORMAT,
            wgpu::TextureFormat::Rgba8Unorm,
            "what egui shows as is"
        );
        assert!(texture.usage().contains(wgpu::TextureUsages::COPY_SRC));
        assert!(
            texture
                .usage()
                .contains(wgpu::TextureUsages::TEXTURE_BINDING)
        );
    }
}

#[test]
fn ensure_targets_before_a_render_makes_the_view_that_render_draws_into() {
    let headless = common::lavapipe();
    let mut renderer = SceneRenderer::new(&headless.device);
    // A zero side counts as 1.
    renderer.ensure_targets(&headless.device, [0, 0]);
    assert_eq!(renderer.size_px(), Some([1, 1]));
    renderer.ensure_targets(&headless.device, [40, 30]);
    assert_eq!(renderer.targets_generation(), 2);
    assert!(renderer.color_view().is_some());
    let mut encoder = headless
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("test ensure then render"),
        });
    renderer.render(
        &headless.device,
        &headless.queue,
        &mut encoder,
        [40, 30],
        &SceneParams::default(),
    );
    headless.queue.submit([encoder.finish()]);
    // The render drew into the targets made before it: none were made again.
    assert_eq!(renderer.targets_generation(), 2);
    let image = headless
        .read_texture(renderer.color_texture().expect("rendered"))
        .expect("read back");
    assert_eq!(image.dimensions(), (40, 30));
    let [r, g, b] = mat4lab_render::background_color(true).map(|c| (c * 255.0).round() as u8);
    assert_eq!(
        image.get_pixel(0, 0).0,
        [r, g, b, 255],
        "the corner shows the background"
    );
}
