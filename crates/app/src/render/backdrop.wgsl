// Backdrop pipeline: one triangle over the whole viewport at the far plane, depth test off and
// depth written, so each view starts from its own background and, the close-up inset too, an
// empty depth buffer inside its rectangle (the main view's depth is in the same attachment).
// Not an egui rectangle: egui's shader costs over 10× this one per pixel on SwiftShader (fill.rs).
// `Uniforms` and `u` come first (uniforms.wgsl).

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let x = select(-1.0, 3.0, index == 1u);
    let y = select(-1.0, 3.0, index == 2u);
    // z = w: depth 1, the far plane (wgpu's clip z runs 0..1).
    return vec4<f32>(x, y, 1.0, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return u.backdrop;
}
