// Ribbon pipeline: polylines (the path, the trails) as two triangles per segment that face
// the eye and keep a width in pixels at any distance. Each segment is stored six times, once
// per vertex (uniforms.rs `corners`), and its corner is the vertex index modulo 6: no
// instancing, which SwiftShader runs as one draw call per instance. The segments live on the
// GPU: the path is uploaded when it changes, the trails are ring buffers that get only the
// new segments each frame.
// `Uniforms` and `u` come first (uniforms.wgsl); keep `SegmentIn` in sync with uniforms.rs.

struct SegmentIn {
    @location(0) a: vec3<f32>,
    @location(1) width_px: f32,
    @location(2) b: vec3<f32>,
    @location(3) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32, s: SegmentIn) -> VertexOut {
    // Corners (along, side) of the two triangles: (0,-) (0,+) (1,+), (0,-) (1,+) (1,-).
    let corner = index % 6u;
    let along = select(0.0, 1.0, corner == 2u || corner == 4u || corner == 5u);
    let side_sign = select(-1.0, 1.0, corner == 1u || corner == 2u || corner == 4u);
    let p = mix(s.a, s.b, along);
    let to_eye = u.eye.xyz - p;
    let side = cross(s.b - s.a, to_eye);
    let side_len = length(side);
    var offset = vec3<f32>(0.0);
    if (side_len > 1e-12) {
        let half_width = 0.5 * s.width_px * u.eye.w * length(to_eye);
        offset = side * (side_sign * half_width / side_len);
    }
    var out: VertexOut;
    out.clip = u.clip_from_world * vec4<f32>(p + offset, 1.0);
    out.color = s.color;
    return out;
}

@fragment
fn fs_main(v: VertexOut) -> @location(0) vec4<f32> {
    return v.color;
}
