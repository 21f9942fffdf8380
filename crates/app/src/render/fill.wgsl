// Fill pipeline (fill.rs): one triangle over the whole viewport, which egui_wgpu sets to the
// paint callback's rectangle (and its scissor to the clip), in one colour: the uniform,
// premultiplied and gamma-encoded like egui's vertex colours.

@group(0) @binding(0) var<uniform> color: vec4<f32>;

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let x = select(-1.0, 3.0, index == 1u);
    let y = select(-1.0, 3.0, index == 2u);
    return vec4<f32>(x, y, 0.0, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return color;
}
