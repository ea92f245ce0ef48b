// The scene shader: lit, vertex-colored triangles.
//
// Matrices are column-major (glam and WGSL agree), column vectors: p' = M p.
// Colors are final display (gamma-space) values; the target is Rgba8Unorm and
// stores them unchanged (see blit.wgsl for egui's target).
// WebGL2-compatible: one uniform buffer, no storage buffers.

struct DrawUniforms {
    clip_from_world: mat4x4<f32>,
    world_from_model: mat4x4<f32>,
    // Inverse transpose of world_from_model's 3x3 block, so normals stay
    // perpendicular to surfaces under scales and shears (padded to a mat4).
    normal_from_model: mat4x4<f32>,
    // Unit direction toward the light, in world space (w unused).
    light_dir_in_world: vec4<f32>,
    // x: alpha multiplier, y: saturation (1 = as is, 0 = gray), z: how much
    // of the color is replaced by the gray level w (0 = none).
    style: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: DrawUniforms;

struct VertexInput {
    @location(0) position_in_model: vec3<f32>,
    // xyz: normal in model space; w: how much lighting applies (0 = flat color).
    @location(1) normal_and_shading: vec4<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) normal_in_world: vec3<f32>,
    @location(1) color: vec4<f32>,
    @location(2) shading: f32,
};

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    var out: VertexOutput;
    let position_in_world = u.world_from_model * vec4<f32>(in.position_in_model, 1.0);
    out.clip_position = u.clip_from_world * position_in_world;
    out.normal_in_world = (u.normal_from_model * vec4<f32>(in.normal_and_shading.xyz, 0.0)).xyz;
    out.color = in.color;
    out.shading = in.normal_and_shading.w;
    return out;
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    var n = in.normal_in_world;
    let len = length(n);
    if (len > 1e-6) {
        n = n / len;
    } else {
        n = u.light_dir_in_world.xyz;
    }
    // Ambient plus diffuse from a key light above, left and in front of the
    // camera, so the three visible sides of a box get three brightnesses.
    let diffuse = max(dot(n, u.light_dir_in_world.xyz), 0.0);
    let lit = 0.46 + 0.6 * diffuse;
    let light = mix(1.0, lit, in.shading);
    var rgb = in.color.rgb * light;
    let gray = dot(rgb, vec3<f32>(0.299, 0.587, 0.114));
    rgb = mix(vec3<f32>(gray), rgb, u.style.y);
    rgb = mix(rgb, vec3<f32>(u.style.w), u.style.z);
    return vec4<f32>(clamp(rgb, vec3<f32>(0.0), vec3<f32>(1.0)), in.color.a * u.style.x);
}
