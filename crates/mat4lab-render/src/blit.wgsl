// Copies the resolved offscreen image (Rgba8Unorm, display values) into egui's
// render pass with one triangle that covers the viewport.
//
// egui sets the viewport to the widget's rect, so clip space -1..1 is the rect.
// If egui's target is an *Srgb format, the GPU encodes what we return from
// linear to sRGB on write; fs_to_srgb_target therefore decodes first, so the
// stored bytes equal the offscreen image either way.

@group(0) @binding(0) var scene_texture: texture_2d<f32>;
@group(0) @binding(1) var scene_sampler: sampler;

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32) -> VertexOutput {
    // Vertices (-1,-1), (3,-1), (-1,3): one triangle over the whole viewport.
    let x = f32(i32(vertex_index & 1u) * 4 - 1);
    let y = f32(i32(vertex_index >> 1u) * 4 - 1);
    var out: VertexOutput;
    out.clip_position = vec4<f32>(x, y, 0.0, 1.0);
    // Texture v grows downward, clip y upward.
    out.uv = vec2<f32>((x + 1.0) * 0.5, (1.0 - y) * 0.5);
    return out;
}

fn scene_color(uv: vec2<f32>) -> vec4<f32> {
    return vec4<f32>(textureSampleLevel(scene_texture, scene_sampler, uv, 0.0).rgb, 1.0);
}

// The sRGB decoding function (IEC 61966-2-1), the inverse of what an *Srgb target applies.
fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(high, low, c <= vec3<f32>(0.04045));
}

// For Rgba8Unorm / Bgra8Unorm targets: the values are written as they are.
@fragment
fn fs_to_unorm_target(in: VertexOutput) -> @location(0) vec4<f32> {
    return scene_color(in.uv);
}

// For *Srgb targets: undo the encoding the target will apply.
@fragment
fn fs_to_srgb_target(in: VertexOutput) -> @location(0) vec4<f32> {
    let c = scene_color(in.uv);
    return vec4<f32>(srgb_to_linear(c.rgb), c.a);
}
