// Line pipeline: flat-coloured line lists, unlit (the ground grid; the path and the trail are
// ribbons of triangles in mesh.wgsl). `light_dir` is unused here: the uniforms are shared.
// Keep `Uniforms` and `VertexIn` in sync with uniforms.rs.

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    light_dir: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = u.clip_from_world * vec4<f32>(v.position, 1.0);
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(v: VertexOut) -> @location(0) vec4<f32> {
    return v.color;
}
