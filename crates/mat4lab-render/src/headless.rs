//! A device without a window, for tests and the desktop `--screenshot`, with readback.

use crate::RenderError;
use crate::scene::{OFFSCREEN_FORMAT, SceneParams, SceneRenderer};
use std::sync::Mutex;

/// A headless device for tests and the CLI.
///
/// Its limits are [`wgpu::Limits::downlevel_webgl2_defaults`] (with the adapter's
/// texture size), so whatever renders here also fits the web build's WebGL2.
pub struct Headless {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The adapter it came from (name, backend, driver), for logs and test messages.
    pub adapter_info: wgpu::AdapterInfo,
    /// The renderer for [`Headless::render_image`], created on first use.
    renderer: Mutex<Option<SceneRenderer>>,
}

impl std::fmt::Debug for Headless {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Headless")
            .field("adapter_info", &self.adapter_info)
            .finish_non_exhaustive()
    }
}

fn adapter_names(adapters: &[wgpu::Adapter]) -> String {
    adapters
        .iter()
        .map(|adapter| {
            let info = adapter.get_info();
            format!("{} ({:?})", info.name, info.backend)
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Mesa's software Vulkan driver (lavapipe) among `adapters`: the first whose
/// name contains "llvmpipe". Otherwise [`RenderError::LavapipeNotFound`], naming
/// the adapters seen and saying to `apt-get install mesa-vulkan-drivers`.
///
/// [`Headless::lavapipe`] and the tests' egui setups choose lavapipe with this.
pub fn find_lavapipe(adapters: &[wgpu::Adapter]) -> Result<&wgpu::Adapter, RenderError> {
    let lavapipe = adapters
        .iter()
        .find(|adapter| adapter.get_info().name.to_lowercase().contains("llvmpipe"));
    lavapipe.ok_or_else(|| {
        let extra = if wgpu::Instance::enabled_backend_features().contains(wgpu::Backends::VULKAN) {
            String::new()
        } else {
            ". Also, this build of wgpu has no Vulkan backend: enable wgpu's \"vulkan\" feature"
                .to_owned()
        };
        RenderError::LavapipeNotFound {
            found: adapter_names(adapters),
            extra,
        }
    })
}

impl Headless {
    /// Mesa's software Vulkan driver (lavapipe), for reproducible renders in tests.
    ///
    /// Requests the Vulkan backend and returns [`RenderError::LavapipeNotFound`],
    /// whose message says to `apt-get install mesa-vulkan-drivers`, unless an
    /// adapter whose name contains "llvmpipe" is found. It never falls back to
    /// another adapter.
    pub fn lavapipe() -> Result<Self, RenderError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::VULKAN,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::VULKAN));
        Self::from_adapter(find_lavapipe(&adapters)?)
    }

    /// Any adapter of any compiled-in backend, preferring a discrete GPU (for the
    /// desktop `--screenshot` on real GPUs).
    pub fn any() -> Result<Self, RenderError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
        let request = instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            ..Default::default()
        });
        match pollster::block_on(request) {
            Ok(adapter) => Self::from_adapter(&adapter),
            Err(error) => {
                let adapters =
                    pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
                Err(RenderError::NoAdapter {
                    wanted: format!(
                        "any adapter of the compiled-in backends {:?} ({error})",
                        wgpu::Instance::enabled_backend_features()
                    ),
                    found: adapter_names(&adapters),
                })
            }
        }
    }

    fn from_adapter(adapter: &wgpu::Adapter) -> Result<Self, RenderError> {
        let adapter_info = adapter.get_info();
        let required_limits =
            wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits());
        let request = adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("mat4lab headless device"),
            required_limits,
            ..Default::default()
        });
        let (device, queue) =
            pollster::block_on(request).map_err(|source| RenderError::RequestDevice {
                adapter: adapter_info.name.clone(),
                source,
            })?;
        log::info!(
            "headless device on {} ({:?})",
            adapter_info.name,
            adapter_info.backend
        );
        Ok(Self {
            device,
            queue,
            adapter_info,
            renderer: Mutex::new(None),
        })
    }

    /// Renders `params` offscreen and reads back an RGBA8 image of exactly `size_px`
    /// (see [`Headless::read_texture`] for the row padding).
    ///
    /// GPU validation errors come back as [`RenderError::Gpu`] instead of panicking.
    pub fn render_image(
        &self,
        size_px: [u32; 2],
        params: &SceneParams,
    ) -> Result<image::RgbaImage, RenderError> {
        let [width, height] = size_px;
        let max = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::InvalidSize { width, height, max });
        }
        let error_scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);

        let mut renderer = self
            .renderer
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let renderer =
            renderer.get_or_insert_with(|| SceneRenderer::new(&self.device, OFFSCREEN_FORMAT));
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("mat4lab headless encoder"),
            });
        renderer.render(&self.device, &self.queue, &mut encoder, size_px, params);
        let Some(texture) = renderer.color_texture() else {
            return Err(RenderError::Readback(
                "the renderer produced no color texture".to_owned(),
            ));
        };

        self.queue.submit([encoder.finish()]);
        if let Some(error) = pollster::block_on(error_scope.pop()) {
            return Err(RenderError::Gpu(error.to_string()));
        }
        self.read_texture(texture)
    }

    /// Reads a 2D texture of an 8-bit RGBA or BGRA format (`COPY_SRC` usage) back
    /// as an RGBA8 image of its size, bytes as stored (BGRA is swizzled to RGBA).
    ///
    /// The rows the GPU copies are padded to [`wgpu::COPY_BYTES_PER_ROW_ALIGNMENT`];
    /// the padding is dropped here.
    pub fn read_texture(&self, texture: &wgpu::Texture) -> Result<image::RgbaImage, RenderError> {
        read_texture(&self.device, &self.queue, texture)
    }
}

/// Reads a 2D texture of an 8-bit RGBA or BGRA format (`COPY_SRC` usage) of
/// `device` back as an RGBA8 image of its size, bytes as stored (BGRA is swizzled
/// to RGBA): [`Headless::read_texture`] for any device, such as egui's.
///
/// The rows the GPU copies are padded to [`wgpu::COPY_BYTES_PER_ROW_ALIGNMENT`];
/// the padding is dropped here.
pub fn read_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<image::RgbaImage, RenderError> {
    use wgpu::TextureFormat as F;
    let bgra = match texture.format() {
        F::Rgba8Unorm | F::Rgba8UnormSrgb => false,
        F::Bgra8Unorm | F::Bgra8UnormSrgb => true,
        other => {
            return Err(RenderError::Readback(format!(
                "cannot read back a {other:?} texture, only 8-bit RGBA or BGRA"
            )));
        }
    };
    let (width, height) = (texture.width(), texture.height());
    let error_scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("mat4lab headless readback encoder"),
    });
    let unpadded_bytes_per_row = width * 4;
    let padded_bytes_per_row = unpadded_bytes_per_row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
        * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("mat4lab headless readback buffer"),
        size: u64::from(padded_bytes_per_row) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_bytes_per_row),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    queue.submit([encoder.finish()]);
    if let Some(error) = pollster::block_on(error_scope.pop()) {
        return Err(RenderError::Gpu(error.to_string()));
    }

    let slice = buffer.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |result| {
        // The receiver waits below; if it is gone there is no one to tell.
        sender.send(result).ok();
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|error| RenderError::Readback(format!("waiting for the GPU: {error}")))?;
    receiver
        .recv()
        .map_err(|_| RenderError::Readback("the map callback never ran".to_owned()))?
        .map_err(|error| RenderError::Readback(format!("mapping the buffer: {error}")))?;
    let mut pixels = Vec::with_capacity((unpadded_bytes_per_row * height) as usize);
    {
        let mapped = slice.get_mapped_range().map_err(|error| {
            RenderError::Readback(format!("reading the mapped buffer: {error}"))
        })?;
        for row in mapped.chunks(padded_bytes_per_row as usize) {
            pixels.extend_from_slice(row.get(..unpadded_bytes_per_row as usize).unwrap_or(row));
        }
    }
    buffer.unmap();
    if bgra {
        for pixel in pixels.chunks_exact_mut(4) {
            pixel.swap(0, 2);
        }
    }
    image::RgbaImage::from_raw(width, height, pixels)
        .ok_or_else(|| RenderError::Readback("the buffer is smaller than the image".to_owned()))
}
