// Grid pipeline: the ground grid drawn procedurally, one quad (six vertices from the vertex
// index, no vertex buffer) whose fragment shader keeps the pixels near a grid line (about
// one pixel wide at any distance, from the screen-space derivatives) and drops the rest —
// or, with `grid_extent.y` = 1 (the scenario's ground), fills them in the ground's colour.
// `Uniforms` and `u` come first (uniforms.wgsl); the colours are render/mesh.rs colors::GRID,
// colors::GRID_AXIS, colors::GROUND and colors::GROUND_LINE.

const GRID: vec4<f32> = vec4<f32>(0.32, 0.34, 0.38, 1.0);
const GRID_AXIS: vec4<f32> = vec4<f32>(0.5, 0.52, 0.58, 1.0);
const GROUND: vec4<f32> = vec4<f32>(0.27450982, 0.22745098, 0.16470589, 1.0);
const GROUND_LINE: vec4<f32> = vec4<f32>(0.5882353, 0.49019608, 0.3529412, 1.0);

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) ground: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOut {
    let x = select(-1.0, 1.0, index == 1u || index == 2u || index == 4u);
    let z = select(-1.0, 1.0, index == 2u || index == 4u || index == 5u);
    let e = u.grid_extent.x;
    let ground = vec2<f32>(u.grid.x + x * e, u.grid.z + z * e);
    var out: VertexOut;
    out.clip = u.clip_from_world * vec4<f32>(ground.x, u.grid.y, ground.y, 1.0);
    out.ground = ground;
    return out;
}

@fragment
fn fs_main(v: VertexOut) -> @location(0) vec4<f32> {
    // Derivatives first, in uniform control flow.
    let cells = v.ground / u.grid.w;
    let per_px = max(fwidth(cells), vec2<f32>(1e-6));
    let metres_per_px = max(fwidth(v.ground), vec2<f32>(1e-6));
    let to_line = abs(fract(cells + 0.5) - 0.5) / per_px;
    let to_axis = abs(v.ground) / metres_per_px;
    // Lines closer than about two pixels apart (far away, grazing) would fill the plane: drop
    // them there, keeping the axes.
    let dense = max(per_px.x, per_px.y) > 0.45;
    let filled = u.grid_extent.y > 0.5;
    let on_axis = min(to_axis.x, to_axis.y) < 0.75;
    let on_line = !dense && min(to_line.x, to_line.y) < 0.6;
    var color = GRID;
    if (filled) {
        color = select(GROUND, GROUND_LINE, on_axis || on_line);
    } else if (on_axis) {
        color = GRID_AXIS;
    } else if (!on_line) {
        discard;
    }
    // WGSL (Tint) wants a return after a discard.
    return color;
}
