// Copies the resolved offscreen image (Rgba8Unorm, display values) into egui's
// render pass with one triangle that covers the viewport.
//
// egui sets the viewport to the widget's rect, so clip space -1..1 is the rect.
// If egui's target is an *Srgb format, the GPU encodes what we return from
// linear to sRGB on write; fs_to_srgb_target therefore decodes first, so the
// stored bytes equal the offscreen image either way.
//
// The fs_fxaa_* entry points (for a one-sample offscreen image, see
// Antialiasing::Fxaa) smooth its edges on the way: FXAA, after Timothy
// Lottes's "FXAA 3.11" console variant (5 taps to find an edge and its
// direction, 4 more along it).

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

fn scene_rgb_at(uv: vec2<f32>) -> vec3<f32> {
    return textureSampleLevel(scene_texture, scene_sampler, uv, 0.0).rgb;
}

fn luma(rgb: vec3<f32>) -> f32 {
    return dot(rgb, vec3<f32>(0.299, 0.587, 0.114));
}

// Below this local contrast nothing is blended (flat areas stay exact).
const FXAA_REDUCE_MIN: f32 = 1.0 / 128.0;
const FXAA_REDUCE_MUL: f32 = 1.0 / 8.0;
// The farthest (in texels) the filter looks along an edge.
const FXAA_SPAN_MAX: f32 = 8.0;

// The offscreen image at `uv` (a texel center: the viewport and the image are
// the same size), blended along the edge through it if there is one.
fn fxaa_color(uv: vec2<f32>) -> vec4<f32> {
    let texel = 1.0 / vec2<f32>(textureDimensions(scene_texture));
    let rgb_m = scene_rgb_at(uv);
    let luma_nw = luma(scene_rgb_at(uv + vec2<f32>(-1.0, -1.0) * texel));
    let luma_ne = luma(scene_rgb_at(uv + vec2<f32>(1.0, -1.0) * texel));
    let luma_sw = luma(scene_rgb_at(uv + vec2<f32>(-1.0, 1.0) * texel));
    let luma_se = luma(scene_rgb_at(uv + vec2<f32>(1.0, 1.0) * texel));
    let luma_m = luma(rgb_m);
    let luma_min = min(luma_m, min(min(luma_nw, luma_ne), min(luma_sw, luma_se)));
    let luma_max = max(luma_m, max(max(luma_nw, luma_ne), max(luma_sw, luma_se)));
    // The gradient's normal: the direction along the edge.
    var dir = vec2<f32>(
        -((luma_nw + luma_ne) - (luma_sw + luma_se)),
        (luma_nw + luma_sw) - (luma_ne + luma_se),
    );
    let dir_reduce = max(
        (luma_nw + luma_ne + luma_sw + luma_se) * (0.25 * FXAA_REDUCE_MUL),
        FXAA_REDUCE_MIN,
    );
    let rcp_dir_min = 1.0 / (min(abs(dir.x), abs(dir.y)) + dir_reduce);
    dir = clamp(dir * rcp_dir_min, vec2<f32>(-FXAA_SPAN_MAX), vec2<f32>(FXAA_SPAN_MAX)) * texel;
    let rgb_a = 0.5 * (scene_rgb_at(uv + dir * (1.0 / 3.0 - 0.5)) + scene_rgb_at(uv + dir * (2.0 / 3.0 - 0.5)));
    let rgb_b = rgb_a * 0.5 + 0.25 * (scene_rgb_at(uv - dir * 0.5) + scene_rgb_at(uv + dir * 0.5));
    let luma_b = luma(rgb_b);
    // The wider blend, unless it reached past the local range (another edge).
    let rgb = select(rgb_b, rgb_a, luma_b < luma_min || luma_b > luma_max);
    // A flat neighbourhood keeps its exact color.
    return vec4<f32>(select(rgb, rgb_m, luma_max - luma_min < FXAA_REDUCE_MIN), 1.0);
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

// For Rgba8Unorm / Bgra8Unorm targets, through FXAA.
@fragment
fn fs_fxaa_to_unorm_target(in: VertexOutput) -> @location(0) vec4<f32> {
    return fxaa_color(in.uv);
}

// For *Srgb targets, through FXAA.
@fragment
fn fs_fxaa_to_srgb_target(in: VertexOutput) -> @location(0) vec4<f32> {
    let c = fxaa_color(in.uv);
    return vec4<f32>(srgb_to_linear(c.rgb), c.a);
}
