//! The scene renderer: pipelines, buffers, the offscreen target and the blit.

use crate::camera::OrbitCamera;
use crate::mesh::{self, Mesh, Vertex, WorldKey};
use glam::{DMat3, DMat4, DVec3, Vec3};
use mat4lab_core::convert::Axis;
use mat4lab_core::lessons::{GimbalRing, GimbalScene};
use std::sync::atomic::{AtomicBool, Ordering};
use wgpu::util::DeviceExt as _;

/// The format of the offscreen color target (and of [`SceneRenderer::color_texture`]).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Depth format of the offscreen target; `Depth24Plus` multisamples on WebGL2 too.
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;
/// Samples per pixel of the offscreen target (4× MSAA, always supported by these formats).
pub const SAMPLE_COUNT: u32 = 4;

/// How faint the ghost is: its alpha, and how much of its colors' saturation stays.
const GHOST_ALPHA: f32 = 0.38;
const GHOST_SATURATION: f32 = 0.75;
/// The style of an opaque draw: colors as they are.
const PLAIN_STYLE: [f32; 4] = [1.0, 1.0, 0.0, 0.0];
/// The ghost's style: faint, its colors a little muted.
const GHOST_STYLE: [f32; 4] = [GHOST_ALPHA, GHOST_SATURATION, 0.0, 0.0];

/// The target's style ([`mesh::target_mesh`], white-ish already): its alpha
/// multiplier, no saturation; on the light background (where white would not
/// show) its grays are pulled most of the way to a dark gray.
fn target_style(dark_background: bool, high_contrast: bool) -> [f32; 4] {
    const ALPHA: f32 = 0.75;
    if dark_background || high_contrast {
        [ALPHA, 0.0, 0.0, 0.0]
    } else {
        [ALPHA, 0.0, 0.8, 0.15]
    }
}

/// What to draw. All transforms in f64 from the core; converted to f32 here.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneParams {
    /// The model's transform (the lesson's matrix, possibly animated).
    pub world_from_model: DMat4,
    /// Draws a faint, translucent copy of the model (the F, without arrows) at the identity.
    pub show_ghost: bool,
    /// The pose a task asks for: the model's body drawn at this transform as
    /// a distinct translucent outline, white-ish/desaturated (not the colored
    /// faint ghost), so a student tells target, ghost and model apart.
    ///
    /// The F without arrows, its faces a faint light gray and its edges thin
    /// white tubes (dark gray on the light background), drawn after the ghost,
    /// translucent and depth-tested against the opaque scene. `None` (the
    /// default) or a matrix with a non-finite entry draws nothing.
    pub target_pose: Option<DMat4>,
    /// Unit axis drawn as a magenta line through the origin (both directions), with
    /// a head at its + end. It is normalized here; a zero axis draws nothing.
    pub rotation_axis: Option<DVec3>,
    /// When `Some` and `rotation_axis` is `Some`: the right-hand-rule arc of this
    /// angle (radians) around the axis, ending in an arrowhead (at most one turn shown).
    pub arc_angle_rad: Option<f64>,
    /// 0, 1 or 2: emphasizes the image of model axis j (thicker, brighter arrow and
    /// marker). Other values highlight nothing.
    pub highlight_column: Option<usize>,
    /// A gimbal of three nested rings (the Euler lesson), or `None` (the
    /// default). Each ring is a thin torus of its radius perpendicular to its
    /// axis in its frame, colored like that axis ([`crate::ARROW_COLORS`]),
    /// with a knob at the frame's next axis; when `locked`, the outer and the
    /// inner ring are drawn in [`crate::GIMBAL_LOCK_COLOR`] (their knobs keep
    /// the axis color). A ring with a radius that is not finite and positive,
    /// or a frame that is not finite, is not drawn.
    pub gimbal: Option<GimbalScene>,
    /// The camera.
    pub camera: OrbitCamera,
    /// Dark (`true`) or light background, for the dark and light themes.
    pub dark_background: bool,
    /// The high-contrast theme: a black background and bright grid lines.
    pub high_contrast: bool,
}

impl Default for SceneParams {
    /// The model at the identity, ghost on, no target, no rotation axis, no
    /// gimbal, default camera, dark background.
    fn default() -> Self {
        Self {
            world_from_model: DMat4::IDENTITY,
            show_ghost: true,
            target_pose: None,
            rotation_axis: None,
            arc_angle_rad: None,
            highlight_column: None,
            gimbal: None,
            camera: OrbitCamera::default(),
            dark_background: true,
            high_contrast: false,
        }
    }
}

impl SceneParams {
    /// The world points the view must show: the model's extreme points (the
    /// F's corners, its arrows' tips) under its transform, the ghost's at the
    /// identity, the target's (the F's corners) at its pose when it is drawn,
    /// and the gimbal's rings.
    pub fn points_to_frame(&self) -> Vec<DVec3> {
        let corners = crate::mesh::model_extent_points();
        let mut points: Vec<DVec3> = corners
            .iter()
            .map(|c| self.world_from_model.project_point3(*c))
            .collect();
        if self.show_ghost {
            points.extend(corners.iter().copied());
        }
        if let Some(target) = self.drawn_target_pose() {
            points.extend(
                crate::mesh::body_corners()
                    .into_iter()
                    .map(|c| target.project_point3(c)),
            );
        }
        if let Some(g) = &self.gimbal {
            let r = g.rings.iter().map(|ring| ring.radius).fold(0.0, f64::max);
            points.extend(
                [
                    DVec3::X,
                    DVec3::Y,
                    DVec3::Z,
                    -DVec3::X,
                    -DVec3::Y,
                    -DVec3::Z,
                ]
                .map(|d| d * r),
            );
        }
        points
    }

    /// The target pose when it is drawn: `target_pose` if all its entries are finite.
    fn drawn_target_pose(&self) -> Option<DMat4> {
        self.target_pose.filter(DMat4::is_finite)
    }

    /// Shows a lesson's scene (the core's [`mat4lab_core::lessons::LessonScene`]):
    /// the model's transform, the rotation axis and its arc, the gimbal.
    pub fn show(&mut self, scene: &mat4lab_core::lessons::LessonScene) {
        self.world_from_model = scene.world_from_model;
        self.rotation_axis = scene.rotation_axis;
        self.arc_angle_rad = scene.arc_angle_rad;
        self.gimbal = scene.gimbal;
    }
}

/// The render pass [`SceneRenderer::paint`] draws into: its color format, its
/// sample count and its depth format, which the blit pipeline must match.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PaintTarget {
    /// Color format of the pass (egui's `target_format`), sRGB or not.
    pub format: wgpu::TextureFormat,
    /// Samples per pixel of the pass (egui's `msaa_samples`, usually 1).
    pub sample_count: u32,
    /// Depth format of the pass, if it has a depth attachment (egui's `depth_format`).
    pub depth_format: Option<wgpu::TextureFormat>,
}

impl PaintTarget {
    /// A pass with one color attachment of `format`, 1 sample, no depth: eframe's default.
    pub fn color_only(format: wgpu::TextureFormat) -> Self {
        Self {
            format,
            sample_count: 1,
            depth_format: None,
        }
    }
}

/// Per-draw uniforms, as `DrawUniforms` in `scene.wgsl` (column-major matrices).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
struct DrawUniforms {
    clip_from_world: [[f32; 4]; 4],
    world_from_model: [[f32; 4]; 4],
    normal_from_model: [[f32; 4]; 4],
    light_dir_in_world: [f32; 4],
    style: [f32; 4],
}

impl DrawUniforms {
    fn new(
        clip_from_world: glam::Mat4,
        world_from_model: &DMat4,
        light: Vec3,
        style: [f32; 4],
    ) -> Self {
        // Normals transform by the inverse transpose of the 3×3 block; a singular
        // block (a projection onto a plane) keeps the block itself, which is as good
        // as any choice for a flattened model.
        let block = DMat3::from_mat4(*world_from_model);
        let det = block.determinant();
        let normal_block = if det.is_finite() && det.abs() > 1e-12 {
            block.inverse().transpose()
        } else {
            block
        };
        Self {
            clip_from_world: clip_from_world.to_cols_array_2d(),
            world_from_model: world_from_model.as_mat4().to_cols_array_2d(),
            normal_from_model: DMat4::from_mat3(normal_block).as_mat4().to_cols_array_2d(),
            light_dir_in_world: [light.x, light.y, light.z, 0.0],
            style,
        }
    }
}

/// A mesh on the GPU, in buffers that grow when needed and are rewritten in place.
struct GpuMesh {
    label: &'static str,
    vertex_buffer: wgpu::Buffer,
    index_buffer: wgpu::Buffer,
    /// The indices in `index_buffer`. The turning arc is rebuilt every frame,
    /// but its indices only change when its number of segments does (every few
    /// frames), so they are written only then: one `writeBuffer` call less per
    /// frame in the browser.
    indices: Vec<u32>,
}

impl GpuMesh {
    fn new(device: &wgpu::Device, label: &'static str, mesh: &Mesh) -> Self {
        Self::with_capacity(device, label, mesh, [0, 0])
    }

    /// Buffers holding `mesh`, with room for at least `min_bytes` (vertices,
    /// indices): a mesh that grows within that room is written in place.
    fn with_capacity(
        device: &wgpu::Device,
        label: &'static str,
        mesh: &Mesh,
        min_bytes: [u64; 2],
    ) -> Self {
        let buffer = |contents: &[u8], min: u64, usage: wgpu::BufferUsages| {
            // The mesh, then (only when more room is asked for) zeros up to it.
            let room = usize::try_from(min).unwrap_or(0);
            let contents: std::borrow::Cow<'_, [u8]> = if room > contents.len() {
                let mut padded = contents.to_vec();
                padded.resize(room, 0);
                padded.into()
            } else {
                contents.into()
            };
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: &contents,
                usage: usage | wgpu::BufferUsages::COPY_DST,
            })
        };
        Self {
            label,
            vertex_buffer: buffer(
                bytemuck::cast_slice(&mesh.vertices),
                min_bytes[0],
                wgpu::BufferUsages::VERTEX,
            ),
            index_buffer: buffer(
                bytemuck::cast_slice(&mesh.indices),
                min_bytes[1],
                wgpu::BufferUsages::INDEX,
            ),
            indices: mesh.indices.clone(),
        }
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, mesh: &Mesh) {
        let vertices: &[u8] = bytemuck::cast_slice(&mesh.vertices);
        let indices: &[u8] = bytemuck::cast_slice(&mesh.indices);
        let room = [self.vertex_buffer.size(), self.index_buffer.size()];
        if vertices.len() as u64 > room[0] || indices.len() as u64 > room[1] {
            // Twice the room: a mesh that keeps growing makes new buffers rarely.
            *self = Self::with_capacity(device, self.label, mesh, room.map(|r| r * 2));
            return;
        }
        queue.write_buffer(&self.vertex_buffer, 0, vertices);
        if mesh.indices != self.indices {
            queue.write_buffer(&self.index_buffer, 0, indices);
            self.indices.clone_from(&mesh.indices);
        }
    }

    fn index_count(&self) -> u32 {
        self.indices.len() as u32
    }

    /// Sets this mesh's buffers on `pass`, for draws of its index ranges.
    fn bind<'a>(&'a self, pass: &mut wgpu::RenderPass<'a>) {
        pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
        pass.set_index_buffer(self.index_buffer.slice(..), wgpu::IndexFormat::Uint32);
    }

    /// Binds this mesh and draws `indices` of it, if any; returns the draws
    /// recorded (0 or 1).
    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, indices: std::ops::Range<u32>) -> u32 {
        if indices.is_empty() {
            return 0;
        }
        pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
        pass.set_index_buffer(self.index_buffer.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(indices, 0, 0..1);
        1
    }
}

/// The slots of the uniform buffer, one per draw: the world, the model, its
/// ghost, the target pose, the gimbal's rings.
#[derive(Debug, Clone, Copy)]
enum Slot {
    World = 0,
    Model = 1,
    Ghost = 2,
    Target = 3,
    OuterRing = 4,
    MiddleRing = 5,
    InnerRing = 6,
}

impl Slot {
    /// The slots of the gimbal's rings, outer first (as `GimbalScene::rings`).
    const RINGS: [Slot; 3] = [Slot::OuterRing, Slot::MiddleRing, Slot::InnerRing];
}

/// The uniforms of every draw in one buffer, a slot per [`Slot`] at a dynamic
/// offset, written with one `write_buffer` a frame, and only when they changed
/// (from the first changed slot to the last: a scene without a gimbal leaves
/// the ring slots alone, and one without a target too, and writes only the
/// first three).
///
/// On WebGPU each `write_buffer` is a call into JavaScript and a command for
/// the GPU process; three buffers took three a frame.
struct Uniforms {
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// Bytes from one slot to the next: `DrawUniforms` rounded up to the
    /// device's uniform offset alignment.
    stride: usize,
    /// The buffer's bytes as last written (padding included), reused for each
    /// write: a slot is copied in only when it changed, and nothing is written
    /// when none did.
    bytes: Vec<u8>,
}

impl Uniforms {
    const SLOTS: usize = 7;

    fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, offset_alignment: u32) -> Self {
        let size = size_of::<DrawUniforms>();
        let alignment = (offset_alignment as usize).max(1);
        let stride = size.div_ceil(alignment) * alignment;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("mat4lab scene uniforms"),
            size: (stride * Self::SLOTS) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("mat4lab scene uniforms"),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(size as u64),
                }),
            }],
        });
        Self {
            buffer,
            bind_group,
            stride,
            bytes: vec![0; stride * Self::SLOTS],
        }
    }

    /// Writes the slots (in [`Slot`] order; `None` keeps a slot as it is)
    /// unless they equal the last write.
    fn write(&mut self, queue: &wgpu::Queue, slots: &[Option<DrawUniforms>; Self::SLOTS]) {
        let mut changed: Option<(usize, usize)> = None;
        for (i, (chunk, u)) in self
            .bytes
            .chunks_exact_mut(self.stride)
            .zip(slots)
            .enumerate()
        {
            let Some(u) = u else {
                continue;
            };
            let u = bytemuck::bytes_of(u);
            if let Some(head) = chunk.get_mut(..u.len())
                && head != u
            {
                head.copy_from_slice(u);
                changed = Some(changed.map_or((i, i), |(first, _)| (first, i)));
            }
        }
        if let Some((first, last)) = changed
            && let Some(bytes) = self
                .bytes
                .get(first * self.stride..(last + 1) * self.stride)
        {
            queue.write_buffer(&self.buffer, (first * self.stride) as u64, bytes);
        }
    }

    /// Binds `slot`'s uniforms as group 0 of `pass`.
    fn bind(&self, pass: &mut wgpu::RenderPass<'_>, slot: Slot) {
        let offset = (slot as usize * self.stride) as u32;
        pass.set_bind_group(0, &self.bind_group, &[offset]);
    }
}

/// The offscreen targets at one size, and the blit's bind group reading them.
struct Targets {
    size_px: [u32; 2],
    msaa_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    resolved: wgpu::Texture,
    resolved_view: wgpu::TextureView,
    blit_bind_group: wgpu::BindGroup,
}

/// GPU resources of the scene; created once per device.
///
/// Each frame: [`SceneRenderer::render`] (in egui-wgpu's `prepare`) draws into the
/// renderer's own 4× MSAA target, resolved to an `Rgba8Unorm` texture; then
/// [`SceneRenderer::paint`] (in `paint`) copies that texture into egui's pass.
pub struct SceneRenderer {
    blit_layout: wgpu::BindGroupLayout,
    opaque_pipeline: wgpu::RenderPipeline,
    ghost_pipeline: wgpu::RenderPipeline,
    blit_pipeline: wgpu::RenderPipeline,
    sampler: wgpu::Sampler,
    uniforms: Uniforms,
    model_mesh: GpuMesh,
    model_body_index_count: u32,
    model_highlight: Option<usize>,
    world_mesh: GpuMesh,
    /// What `world_mesh` shows (its `arc_angle_rad` is always `None`).
    world_key: WorldKey,
    arc_mesh: GpuMesh,
    arc_key: WorldKey,
    /// The part of the arc that does not move with the angle, for `world_key`.
    arc_start: Mesh,
    /// The gimbal's rings ([`mesh::gimbal_mesh`]) and the index range of each
    /// ring in them (`[axis][locked]`), made at the first scene with a
    /// gimbal: a renderer that never shows one makes no buffers for it.
    gimbal_mesh: Option<(GpuMesh, [[std::ops::Range<u32>; 2]; 3])>,
    /// The target pose's model ([`mesh::target_mesh`]), made at the first
    /// scene with a target.
    target_mesh: Option<GpuMesh>,
    targets: Option<Targets>,
    /// The parameters and size of the last scene pass recorded. A frame that
    /// asks for the same again (a hover, a typed digit, egui's settling passes)
    /// records no pass and shows the image already in `targets.resolved`, once
    /// `shown` confirms that the pass was submitted.
    recorded: Option<(SceneParams, [u32; 2])>,
    /// Set by [`SceneRenderer::paint`] after the pass `recorded` describes:
    /// eframe paints only into a frame it then submits, and drops the whole
    /// frame (our pass too) when the surface gives no texture.
    shown: AtomicBool,
    /// Scene passes recorded so far (see [`SceneRenderer::scene_passes`]).
    scene_passes: u64,
    /// Draw calls of the last scene pass (see [`SceneRenderer::scene_draws`]).
    scene_draws: u32,
    /// The device's largest 2D texture side, read once: on WebGPU each
    /// `device.limits()` reads every limit from JavaScript (tens of calls).
    max_texture_side: u32,
}

impl SceneRenderer {
    /// Creates the pipelines and buffers.
    ///
    /// `output_format`: the format of the render pass that [`SceneRenderer::paint`]
    /// draws into (egui's target format, may be `*Srgb` or not), with 1 sample and
    /// no depth attachment. For other passes use [`SceneRenderer::for_paint_target`].
    pub fn new(device: &wgpu::Device, output_format: wgpu::TextureFormat) -> Self {
        Self::for_paint_target(device, PaintTarget::color_only(output_format))
    }

    /// Like [`SceneRenderer::new`], for a paint pass with any sample count and depth attachment.
    pub fn for_paint_target(device: &wgpu::Device, paint_target: PaintTarget) -> Self {
        let scene_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mat4lab scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("scene.wgsl").into()),
        });
        let blit_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mat4lab blit.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("blit.wgsl").into()),
        });

        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("mat4lab scene uniforms layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    // One buffer for every draw, a slot each (see `Uniforms`).
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(size_of::<DrawUniforms>() as u64),
                },
                count: None,
            }],
        });
        let scene_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("mat4lab scene pipeline layout"),
                bind_group_layouts: &[Some(&scene_layout)],
                immediate_size: 0,
            });
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &Vertex::ATTRIBUTES,
        };
        let scene_pipeline =
            |label: &str, depth_write: bool, blend: Option<wgpu::BlendState>, cull_mode| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(&scene_pipeline_layout),
                    vertex: wgpu::VertexState {
                        module: &scene_shader,
                        entry_point: Some("vs_main"),
                        compilation_options: wgpu::PipelineCompilationOptions::default(),
                        buffers: &[Some(vertex_layout.clone())],
                    },
                    primitive: wgpu::PrimitiveState {
                        topology: wgpu::PrimitiveTopology::TriangleList,
                        front_face: wgpu::FrontFace::Ccw,
                        cull_mode,
                        ..Default::default()
                    },
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: DEPTH_FORMAT,
                        depth_write_enabled: Some(depth_write),
                        depth_compare: Some(wgpu::CompareFunction::Less),
                        stencil: wgpu::StencilState::default(),
                        bias: wgpu::DepthBiasState::default(),
                    }),
                    multisample: wgpu::MultisampleState {
                        count: SAMPLE_COUNT,
                        ..Default::default()
                    },
                    fragment: Some(wgpu::FragmentState {
                        module: &scene_shader,
                        entry_point: Some("fs_main"),
                        compilation_options: wgpu::PipelineCompilationOptions::default(),
                        targets: &[Some(wgpu::ColorTargetState {
                            format: OFFSCREEN_FORMAT,
                            blend,
                            write_mask: wgpu::ColorWrites::ALL,
                        })],
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            };
        // Opaque geometry culls nothing: a matrix with negative determinant (a
        // reflection) turns the winding around, and the model must still show.
        let opaque_pipeline = scene_pipeline("mat4lab scene opaque pipeline", true, None, None);
        // The ghost is always at the identity, so culling back faces is safe, and it
        // keeps the translucent F from showing its far side through its near side.
        // The target pose draws with it too (see `render` for a mirroring pose).
        let ghost_pipeline = scene_pipeline(
            "mat4lab scene ghost pipeline",
            false,
            Some(wgpu::BlendState::ALPHA_BLENDING),
            Some(wgpu::Face::Back),
        );

        let blit_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("mat4lab blit layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let blit_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mat4lab blit pipeline layout"),
            bind_group_layouts: &[Some(&blit_layout)],
            immediate_size: 0,
        });
        // The offscreen image holds display values; an sRGB target would encode
        // them again on write, so its entry point decodes them first.
        let blit_fragment_entry = if paint_target.format.is_srgb() {
            "fs_to_srgb_target"
        } else {
            "fs_to_unorm_target"
        };
        let blit_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("mat4lab blit pipeline"),
            layout: Some(&blit_pipeline_layout),
            vertex: wgpu::VertexState {
                module: &blit_shader,
                entry_point: Some("vs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: paint_target
                .depth_format
                .map(|format| wgpu::DepthStencilState {
                    format,
                    depth_write_enabled: Some(false),
                    depth_compare: Some(wgpu::CompareFunction::Always),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
            multisample: wgpu::MultisampleState {
                count: paint_target.sample_count.max(1),
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &blit_shader,
                entry_point: Some(blit_fragment_entry),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: paint_target.format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("mat4lab blit sampler"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            address_mode_w: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });

        // Read once: on WebGPU each `device.limits()` reads every limit from
        // JavaScript (tens of calls).
        let limits = device.limits();
        let model = mesh::model_mesh(None);
        let world_key = WorldKey {
            rotation_axis: None,
            arc_angle_rad: None,
            dark_background: true,
            high_contrast: false,
        };
        Self {
            uniforms: Uniforms::new(
                device,
                &scene_layout,
                limits.min_uniform_buffer_offset_alignment,
            ),
            model_mesh: GpuMesh::new(device, "mat4lab model mesh", &model.mesh),
            model_body_index_count: model.body_index_count,
            model_highlight: None,
            world_mesh: GpuMesh::new(device, "mat4lab world mesh", &mesh::world_mesh(&world_key)),
            arc_mesh: GpuMesh::with_capacity(
                device,
                "mat4lab arc mesh",
                &mesh::arc_mesh(&world_key),
                arc_capacity(),
            ),
            world_key,
            arc_key: world_key,
            arc_start: mesh::arc_start_mesh(&world_key),
            gimbal_mesh: None,
            target_mesh: None,
            blit_layout,
            opaque_pipeline,
            ghost_pipeline,
            blit_pipeline,
            sampler,
            targets: None,
            recorded: None,
            shown: AtomicBool::new(false),
            scene_passes: 0,
            scene_draws: 0,
            max_texture_side: limits.max_texture_dimension_2d.max(1),
        }
    }

    /// Renders the scene at `size_px` (physical pixels; a zero side counts as 1,
    /// and sides are capped at the device's texture limit) into the renderer's own
    /// 4× multisampled color and depth target, resolved to an `Rgba8Unorm` texture,
    /// recording into `encoder`. Recreates the targets when the size changes.
    ///
    /// Uniforms and changed meshes are written with `queue.write_buffer`, so call
    /// this once per submission of `encoder` (as egui-wgpu's `prepare` does).
    ///
    /// When `params` and the size are those of the last pass, and that pass has
    /// been painted (so it was submitted), nothing is recorded: the resolved
    /// texture still holds the image (see [`SceneRenderer::scene_passes`]).
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        size_px: [u32; 2],
        params: &SceneParams,
    ) {
        let max_side = self.max_texture_side;
        let size_px = size_px.map(|side| side.clamp(1, max_side));
        // (`recorded` is only set with the targets of its size in place.)
        if self.shown.load(Ordering::Relaxed)
            && self
                .recorded
                .as_ref()
                .is_some_and(|(p, size)| *size == size_px && p == params)
        {
            // The resolved texture already holds this frame's image. On a
            // software renderer the 4x pass is most of a still widget's frame.
            return;
        }
        self.ensure_targets(device, size_px);
        self.update_meshes(device, queue, params);

        let [width, height] = size_px;
        let camera = &params.camera;
        let clip_from_world = camera.clip_from_world(width as f32 / height as f32);
        let (right, up, back) = camera.basis_in_world();
        let light = (-0.3 * right + 0.6 * up + 0.7 * back).normalize_or(Vec3::Y);
        let draw = |world_from_model: &DMat4, style| {
            DrawUniforms::new(clip_from_world, world_from_model, light, style)
        };
        // The rings' slots are written only for a scene with a gimbal.
        let ring = |i: usize| {
            let ring = params.gimbal.as_ref()?.rings.get(i)?;
            Some(draw(&ring_transform(ring)?, PLAIN_STYLE))
        };
        // The target's slot too, only for a scene with a (drawn) target.
        let target_pose = params.drawn_target_pose();
        let target_style = target_style(params.dark_background, params.high_contrast);
        self.uniforms.write(
            queue,
            &[
                Some(draw(&DMat4::IDENTITY, PLAIN_STYLE)),
                Some(draw(&params.world_from_model, PLAIN_STYLE)),
                Some(draw(&DMat4::IDENTITY, GHOST_STYLE)),
                target_pose.map(|pose| draw(&pose, target_style)),
                ring(0),
                ring(1),
                ring(2),
            ],
        );

        let Some(targets) = &self.targets else {
            return;
        };
        let [r, g, b] =
            mesh::backdrop_color(params.dark_background, params.high_contrast).map(f64::from);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("mat4lab scene pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &targets.msaa_view,
                depth_slice: None,
                resolve_target: Some(&targets.resolved_view),
                ops: wgpu::Operations {
                    // Rgba8Unorm: the clear color is stored as given, a display value.
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
                    // Only the resolved image is kept.
                    store: wgpu::StoreOp::Discard,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.recorded = Some((params.clone(), size_px));
        self.shown.store(false, Ordering::Relaxed);
        self.scene_passes += 1;
        // Opaque first: the world (grid, axes, rotation axis), the gimbal,
        // then the model.
        let mut draws = 0;
        pass.set_pipeline(&self.opaque_pipeline);
        self.uniforms.bind(&mut pass, Slot::World);
        draws += self
            .world_mesh
            .draw(&mut pass, 0..self.world_mesh.index_count());
        draws += self
            .arc_mesh
            .draw(&mut pass, 0..self.arc_mesh.index_count());
        // The gimbal's rings: one mesh bound once, a draw of its range per ring.
        if let (Some(gimbal), Some((gimbal_mesh, ranges))) = (&params.gimbal, &self.gimbal_mesh) {
            let mut bound = false;
            for (i, (ring, slot)) in gimbal.rings.iter().zip(Slot::RINGS).enumerate() {
                if ring_transform(ring).is_none() {
                    continue;
                }
                // Locked: the outer and inner rings lie in one plane.
                let highlighted = gimbal.locked && i != 1;
                let Some(range) = ranges
                    .get(axis_index(ring.axis))
                    .and_then(|r| r.get(usize::from(highlighted)))
                else {
                    continue;
                };
                if !bound {
                    gimbal_mesh.bind(&mut pass);
                    bound = true;
                }
                self.uniforms.bind(&mut pass, slot);
                pass.draw_indexed(range.clone(), 0, 0..1);
                draws += 1;
            }
        }
        self.uniforms.bind(&mut pass, Slot::Model);
        // The model and its ghost draw from the same buffers, bound once (they
        // stay bound across the pipeline change).
        self.model_mesh.bind(&mut pass);
        if self.model_mesh.index_count() > 0 {
            pass.draw_indexed(0..self.model_mesh.index_count(), 0, 0..1);
            draws += 1;
        }
        // Then the translucent ghost: depth-tested against the opaque scene, not writing depth.
        let mut ghost_pipeline_set = false;
        if params.show_ghost && self.model_body_index_count > 0 {
            pass.set_pipeline(&self.ghost_pipeline);
            ghost_pipeline_set = true;
            self.uniforms.bind(&mut pass, Slot::Ghost);
            pass.draw_indexed(0..self.model_body_index_count, 0, 0..1);
            draws += 1;
        }
        // Then the target pose, with the ghost's pipeline: translucent, tested
        // against the opaque scene's depth. (The pipeline culls back faces; a
        // mirroring pose swaps them, which shows the F's far faces instead of
        // its near ones: the same outline, lit a little differently.)
        if let (Some(_), Some(target_mesh)) = (target_pose, &self.target_mesh)
            && target_mesh.index_count() > 0
        {
            if !ghost_pipeline_set {
                pass.set_pipeline(&self.ghost_pipeline);
            }
            self.uniforms.bind(&mut pass, Slot::Target);
            draws += target_mesh.draw(&mut pass, 0..target_mesh.index_count());
        }
        self.scene_draws = draws;
    }

    /// Draws the last rendered image as a full-viewport triangle into `pass`
    /// (whose target has the output format given to [`SceneRenderer::new`]).
    ///
    /// egui sets the viewport to the widget's rect, so this fills it. The displayed
    /// colors equal the offscreen image's bytes for sRGB and non-sRGB formats alike.
    /// Draws nothing before the first [`SceneRenderer::render`].
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        let Some(targets) = &self.targets else {
            return;
        };
        pass.set_pipeline(&self.blit_pipeline);
        pass.set_bind_group(0, &targets.blit_bind_group, &[]);
        pass.draw(0..3, 0..1);
        self.shown.store(true, Ordering::Relaxed);
    }

    /// The resolved color texture of the last render (`Rgba8Unorm`, `COPY_SRC`,
    /// `TEXTURE_BINDING`), for readback; `None` before the first render.
    pub fn color_texture(&self) -> Option<&wgpu::Texture> {
        self.targets.as_ref().map(|targets| &targets.resolved)
    }

    /// The size in pixels of the last render, if any.
    pub fn size_px(&self) -> Option<[u32; 2]> {
        self.targets.as_ref().map(|targets| targets.size_px)
    }

    /// How many scene passes [`SceneRenderer::render`] has recorded. Once the
    /// last pass has been painted ([`SceneRenderer::paint`]), a render with the
    /// same parameters and size records none: the resolved texture still holds
    /// that image, and `paint` shows it again.
    pub fn scene_passes(&self) -> u64 {
        self.scene_passes
    }

    /// How many draw calls the last scene pass recorded (0 before the first):
    /// one each for the world, the arc (when drawn), the model, its ghost
    /// (when shown) and the target pose (when drawn), and one per drawn ring
    /// of a gimbal.
    pub fn scene_draws(&self) -> u32 {
        self.scene_draws
    }

    fn update_meshes(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, params: &SceneParams) {
        let highlight = params.highlight_column.filter(|&j| j < 3);
        if highlight != self.model_highlight {
            let model = mesh::model_mesh(highlight);
            self.model_mesh.upload(device, queue, &model.mesh);
            self.model_body_index_count = model.body_index_count;
            self.model_highlight = highlight;
        }
        let world_key = WorldKey {
            rotation_axis: params.rotation_axis,
            arc_angle_rad: None,
            dark_background: params.dark_background,
            high_contrast: params.high_contrast,
        };
        if world_key != self.world_key {
            self.world_mesh
                .upload(device, queue, &mesh::world_mesh(&world_key));
            self.arc_start = mesh::arc_start_mesh(&world_key);
            self.world_key = world_key;
        }
        // The arc alone follows the angle: a turning animation rebuilds only it.
        let arc_key = WorldKey {
            arc_angle_rad: params.arc_angle_rad,
            ..world_key
        };
        if arc_key != self.arc_key {
            self.arc_mesh.upload(
                device,
                queue,
                &mesh::arc_mesh_from(&self.arc_start, &arc_key),
            );
            self.arc_key = arc_key;
        }
        if params.gimbal.is_some() && self.gimbal_mesh.is_none() {
            let gimbal = mesh::gimbal_mesh();
            self.gimbal_mesh = Some((
                GpuMesh::new(device, "mat4lab gimbal mesh", &gimbal.mesh),
                gimbal.rings,
            ));
        }
        if params.drawn_target_pose().is_some() && self.target_mesh.is_none() {
            self.target_mesh = Some(GpuMesh::new(
                device,
                "mat4lab target mesh",
                &mesh::target_mesh(),
            ));
        }
    }

    fn ensure_targets(&mut self, device: &wgpu::Device, size_px: [u32; 2]) {
        if self.targets.as_ref().is_some_and(|t| t.size_px == size_px) {
            return;
        }
        let size = wgpu::Extent3d {
            width: size_px[0],
            height: size_px[1],
            depth_or_array_layers: 1,
        };
        let texture = |label: &str, format, sample_count, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let view = |texture: &wgpu::Texture, label: &str| {
            texture.create_view(&wgpu::TextureViewDescriptor {
                label: Some(label),
                ..Default::default()
            })
        };
        let msaa = texture(
            "mat4lab scene msaa color",
            OFFSCREEN_FORMAT,
            SAMPLE_COUNT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let depth = texture(
            "mat4lab scene msaa depth",
            DEPTH_FORMAT,
            SAMPLE_COUNT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let resolved = texture(
            "mat4lab scene resolved color",
            OFFSCREEN_FORMAT,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
        );
        let resolved_view = view(&resolved, "mat4lab scene resolved color view");
        let blit_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("mat4lab blit bind group"),
            layout: &self.blit_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&resolved_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        self.targets = Some(Targets {
            size_px,
            msaa_view: view(&msaa, "mat4lab scene msaa color view"),
            depth_view: view(&depth, "mat4lab scene msaa depth view"),
            resolved,
            resolved_view,
            blit_bind_group,
        });
    }
}

/// Where a ring of radius 1 ([`mesh::gimbal_mesh`]) goes to draw `ring`: its
/// frame, scaled by its radius. `None` (not drawn) for a radius that is not
/// finite and positive or a frame that is not finite.
fn ring_transform(ring: &GimbalRing) -> Option<DMat4> {
    let drawable = ring.radius.is_finite() && ring.radius > 0.0 && ring.world_from_ring.is_finite();
    drawable.then(|| ring.world_from_ring * DMat4::from_scale(DVec3::splat(ring.radius)))
}

/// The index (x 0, y 1, z 2) of `axis`.
fn axis_index(axis: Axis) -> usize {
    match axis {
        Axis::X => 0,
        Axis::Y => 1,
        Axis::Z => 2,
    }
}

/// The bytes (vertices, indices) of the largest arc, a full turn: the arc's
/// buffers are made this large at once, so an animation that sweeps the angle
/// up (a segment more every few frames) writes them in place instead of making
/// new ones each time the arc grows. Built once per process, not per widget.
fn arc_capacity() -> [u64; 2] {
    static CAPACITY: std::sync::OnceLock<[u64; 2]> = std::sync::OnceLock::new();
    *CAPACITY.get_or_init(|| {
        let full_turn = mesh::arc_mesh(&WorldKey {
            rotation_axis: Some(DVec3::Z),
            arc_angle_rad: Some(std::f64::consts::TAU),
            dark_background: true,
            high_contrast: false,
        });
        [
            std::mem::size_of_val(full_turn.vertices.as_slice()) as u64,
            std::mem::size_of_val(full_turn.indices.as_slice()) as u64,
        ]
    })
}

impl std::fmt::Debug for SceneRenderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneRenderer")
            .field("size_px", &self.size_px())
            .field("model_highlight", &self.model_highlight)
            .finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sweeping_arc_keeps_its_buffers() {
        let headless = crate::Headless::lavapipe().unwrap_or_else(|e| panic!("{e}"));
        let (device, queue) = (&headless.device, &headless.queue);
        let mut renderer = SceneRenderer::new(device, OFFSCREEN_FORMAT);
        let mut params = SceneParams {
            rotation_axis: Some(DVec3::new(1.0, 1.0, 1.0)),
            ..SceneParams::default()
        };
        let mut sizes = Vec::new();
        // An animation's sweep from nothing to a full turn (and past it).
        for step in 0..=80 {
            params.arc_angle_rad = Some(f64::from(step) * 0.1);
            let mut encoder = device.create_command_encoder(&Default::default());
            renderer.render(device, queue, &mut encoder, [32, 32], &params);
            queue.submit([encoder.finish()]);
            let arc = &renderer.arc_mesh;
            assert!(
                arc.index_count() == 0 || arc.index_count() as usize > 100,
                "step {step}: the arc has {} indices",
                arc.index_count()
            );
            sizes.push([arc.vertex_buffer.size(), arc.index_buffer.size()]);
        }
        sizes.dedup();
        assert_eq!(
            sizes.len(),
            1,
            "the arc's buffers were made anew: {sizes:?}"
        );
    }
}
