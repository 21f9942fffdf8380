// The scene's uniform block, one per view (the main view and the close-up inset), written once:
// `gpu.rs` puts this file in front of mesh.wgsl, ensemble.wgsl, ribbon.wgsl, grid.wgsl and
// backdrop.wgsl (`gpu::MESH_WGSL`, …). Its layout is uniforms.rs's `Uniforms`, member by
// member: a test there compares the two (names, order, offsets, size).

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    light_dir: vec4<f32>,
    eye: vec4<f32>,
    grid: vec4<f32>,
    grid_extent: vec4<f32>,
    backdrop: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

