//! The 3D view rendered without a window: `--screenshot` and "Export view as PNG".

use std::path::Path;

use anyhow::Context as _;
use mat4lab_core::lessons::Moment;
use mat4lab_core::options::{Options, Theme};
use mat4lab_render::{Headless, SceneParams};

/// The scene of the options' lesson as the window first shows it: the lesson's
/// scene at rest from the registry (the model under the result matrix, the
/// rotation axis and its arc where the lesson has one), the ghost at the
/// identity, the default camera, and the theme's background (`auto` is dark,
/// egui's default).
pub fn scene_params(options: &Options) -> SceneParams {
    let mut params = SceneParams {
        show_ghost: true,
        dark_background: options.theme != Theme::Light,
        high_contrast: options.theme == Theme::Contrast,
        ..SceneParams::default()
    };
    params.show(
        &options
            .lesson
            .spec()
            .scene(options, &Moment::at_rest(options)),
    );
    params
}

/// True when the environment asks for Mesa's lavapipe (`WGPU_ADAPTER_NAME`
/// naming llvmpipe, or the Vulkan loader pointed at `lvp_icd`).
fn lavapipe_requested() -> bool {
    let mentions = |var: &str, needle: &str| {
        std::env::var(var).is_ok_and(|v| v.to_lowercase().contains(needle))
    };
    mentions("WGPU_ADAPTER_NAME", "llvmpipe")
        || mentions("WGPU_ADAPTER_NAME", "lavapipe")
        || mentions("VK_DRIVER_FILES", "lvp")
        || mentions("VK_ICD_FILENAMES", "lvp")
}

/// A headless device: lavapipe when the environment asks for it (reproducible
/// renders), any adapter otherwise, and lavapipe again if no other adapter works.
pub fn headless_device() -> anyhow::Result<Headless> {
    if lavapipe_requested() {
        return Headless::lavapipe().context("the environment asks for lavapipe");
    }
    match Headless::any() {
        Ok(device) => Ok(device),
        Err(any_error) => Headless::lavapipe().map_err(|lavapipe_error| {
            anyhow::anyhow!("no GPU for offscreen rendering: {any_error}; {lavapipe_error}")
        }),
    }
}

/// Renders the options' scene at `size_px` on `device`.
pub fn render(
    device: &Headless,
    options: &Options,
    size_px: [u32; 2],
) -> anyhow::Result<image::RgbaImage> {
    device
        .render_image(size_px, &scene_params(options))
        .with_context(|| format!("rendering the view at {}x{}", size_px[0], size_px[1]))
}

/// Writes `image` as a PNG (whatever the file name's extension).
pub fn save_png(image: &image::RgbaImage, path: &Path) -> anyhow::Result<()> {
    image
        .save_with_format(path, image::ImageFormat::Png)
        .with_context(|| format!("writing the PNG {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn scene_follows_the_lesson() {
        let mut o = Options::default();
        o.set_all([("axis", &json!("0 0 2")), ("angle", &json!("90deg"))])
            .expect("valid");
        let p = scene_params(&o);
        mat4lab_core::assert_approx_eq!(p.world_from_model, o.result().expect("a result"));
        mat4lab_core::assert_approx_eq!(p.rotation_axis.expect("an axis"), mat4lab_core::DVec3::Z);
        assert!(p.show_ghost && p.dark_background);
        o.set_all([("lesson", &json!("basis")), ("theme", &json!("light"))])
            .expect("valid");
        let p = scene_params(&o);
        assert!(p.rotation_axis.is_none() && !p.dark_background);
    }
}
