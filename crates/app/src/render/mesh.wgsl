// Mesh pipeline: triangles with a simple Lambert term, each batch placed by a per-instance
// model matrix (the quadrotor is built once in its body frame; world-space batches use the
// identity); a zero normal means unlit.
// `Uniforms` and `u` come first (uniforms.wgsl); keep `VertexIn` and `InstanceIn` in sync
// with uniforms.rs.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct InstanceIn {
    @location(3) c0: vec4<f32>,
    @location(4) c1: vec4<f32>,
    @location(5) c2: vec4<f32>,
    @location(6) c3: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn, i: InstanceIn) -> VertexOut {
    let world_from_model = mat4x4<f32>(i.c0, i.c1, i.c2, i.c3);
    var out: VertexOut;
    out.clip = u.clip_from_world * (world_from_model * vec4<f32>(v.position, 1.0));
    var shade = 1.0;
    if (dot(v.normal, v.normal) > 0.25) {
        // Rotation and uniform scale only: the model matrix turns normals as it turns points.
        let n = normalize((world_from_model * vec4<f32>(v.normal, 0.0)).xyz);
        // Two-sided: thin discs are seen from both sides.
        shade = 0.45 + 0.55 * abs(dot(n, u.light_dir.xyz));
    }
    out.color = vec4<f32>(v.color.rgb * shade, v.color.a);
    return out;
}

@fragment
fn fs_main(v: VertexOut) -> @location(0) vec4<f32> {
    return v.color;
}
