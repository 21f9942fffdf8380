// Mesh pipeline: triangles with a simple Lambert term; a zero normal means unlit
// (camera-facing ribbons of the path and trail).
// Keep `Uniforms` and `VertexIn` in sync with uniforms.rs.

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    light_dir: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = u.clip_from_world * vec4<f32>(v.position, 1.0);
    var shade = 1.0;
    if (dot(v.normal, v.normal) > 0.25) {
        // Two-sided: thin discs are seen from both sides.
        shade = 0.45 + 0.55 * abs(dot(normalize(v.normal), u.light_dir.xyz));
    }
    out.color = vec4<f32>(v.color.rgb * shade, v.color.a);
    return out;
}

@fragment
fn fs_main(v: VertexOut) -> @location(0) vec4<f32> {
    return v.color;
}
