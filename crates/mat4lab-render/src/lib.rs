//! # mat4lab-render
//!
//! The 3D view of Mat4 Lab: a letter "F" model with its own axis arrows moving
//! under the lesson's matrix, the world axes and grid, a translucent ghost of the
//! model at the identity, a task's target pose (a white-ish translucent outline
//! of the F), the rotation axis with its right-hand-rule arc, and the Euler
//! lesson's gimbal (three nested rings, the locked pair highlighted).
//!
//! - [`SceneRenderer`] owns the GPU resources. [`SceneRenderer::render`] draws the
//!   scene into its own 4× multisampled offscreen target (resolved to an
//!   `Rgba8Unorm` texture); [`SceneRenderer::paint`] copies that image into an egui
//!   paint-callback render pass with a full-viewport triangle.
//! - [`OrbitCamera`] and [`project_to_screen`] give the same projection the GPU
//!   uses, so tests and the UI can find things on screen ([`MODEL_MARKERS`]).
//! - [`Headless`] (native only) makes a device without a window for tests and the
//!   desktop `--screenshot`, and reads renders back as images.
//!
//! ## Conventions
//! - Right-handed world, **y up**, column vectors; transforms are named
//!   `a_from_b`. The core's `f64` matrices become `f32` only here, at the GPU.
//! - glam stores matrices column-major, and WGSL's `mat4x4<f32>` is column-major
//!   too, so matrices are uploaded with `to_cols_array_2d` unchanged.
//! - Clip space is wgpu's: depth in `0..1` (`glam::Mat4::perspective_rh`).
//! - Colors in the meshes and shaders are final display (gamma-space) values. The
//!   offscreen target is `Rgba8Unorm`, so they are stored unchanged; the blit
//!   converts them when egui's target is an `*Srgb` format (see `blit.wgsl`).
//! - Everything stays within `wgpu::Limits::downlevel_webgl2_defaults()`: uniform
//!   buffers only, no storage buffers, no compute, so the web build runs on WebGL2.
//!
//! Depends on mat4lab-core (the f64 types), wgpu (GPU), glam, bytemuck (vertex and
//! uniform bytes), thiserror (errors), log; natively also image and pollster for
//! the headless readback.

mod camera;
#[cfg(not(target_arch = "wasm32"))]
mod headless;
mod mesh;
mod scene;

pub use camera::{OrbitCamera, project_to_screen};
#[cfg(not(target_arch = "wasm32"))]
pub use headless::{Headless, find_lavapipe, read_texture};
pub use mesh::{
    ARROW_COLORS, GIMBAL_LOCK_COLOR, MARKER_RADIUS, MODEL_MARKERS, ROTATION_AXIS_COLOR,
    backdrop_color, background_color, grid_line_color,
};
pub use scene::{OFFSCREEN_FORMAT, PaintTarget, SAMPLE_COUNT, SceneParams, SceneRenderer};

/// Errors of the headless device and of reading renders back.
///
/// Each message names what was looked for, so a failing test or CLI run says
/// what to install or fix.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU adapter matched the request.
    #[error("no GPU adapter found: wanted {wanted}; adapters seen: [{found}]")]
    NoAdapter {
        /// What was requested (backend, name).
        wanted: String,
        /// The names of the adapters that were seen, comma separated (may be empty).
        found: String,
    },
    /// No Vulkan adapter whose name contains "llvmpipe" (Mesa's lavapipe).
    #[error(
        "no Vulkan adapter whose name contains \"llvmpipe\" (Mesa lavapipe) was found; \
         Vulkan adapters seen: [{found}]. Install it with `apt-get install mesa-vulkan-drivers` \
         (`vulkaninfo --summary` should then list llvmpipe){extra}"
    )]
    LavapipeNotFound {
        /// The names of the Vulkan adapters that were seen, comma separated.
        found: String,
        /// An additional hint (e.g. the Vulkan backend is not compiled in), or "".
        extra: String,
    },
    /// The adapter refused to create a device.
    #[error("requesting a device from adapter {adapter:?} failed: {source}")]
    RequestDevice {
        /// The adapter's name.
        adapter: String,
        /// wgpu's error.
        #[source]
        source: wgpu::RequestDeviceError,
    },
    /// A render size with a zero (or too large) side.
    #[error("invalid render size {width}x{height}: each side must be between 1 and {max} pixels")]
    InvalidSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// The device's largest texture side.
        max: u32,
    },
    /// wgpu reported a validation or out-of-memory error while rendering.
    #[error("the GPU reported an error while rendering offscreen: {0}")]
    Gpu(String),
    /// Waiting for the GPU or mapping the readback buffer failed.
    #[error("reading the rendered image back from the GPU failed: {0}")]
    Readback(String),
}
