// Ensemble pipeline: one low-poly body (mesh::ensemble_body, built once in the body frame)
// drawn once per vehicle by a single instanced draw, each instance placed by its model matrix
// and filled in its own colour: colour = instance colour × vertex colour × the Lambert shade
// of mesh.wgsl (ensemble_body's vertices are white, so the instance colour shows, shaded).
// `Uniforms` and `u` come first (uniforms.wgsl); keep `VertexIn` in sync with mesh.wgsl and
// `InstanceIn` with uniforms.rs's `EnsembleInstance` (a test there compares the layouts).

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
    @location(7) color: vec4<f32>,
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
        shade = 0.45 + 0.55 * abs(dot(n, u.light_dir.xyz));
    }
    let color = i.color * v.color;
    out.color = vec4<f32>(color.rgb * shade, color.a);
    return out;
}

@fragment
fn fs_main(v: VertexOut) -> @location(0) vec4<f32> {
    return v.color;
}
