//! GPU-side data layouts. Keep every struct here in sync, field by field, with the WGSL
//! structs of the same name in `mesh.wgsl`, `ribbon.wgsl`, `grid.wgsl` and `backdrop.wgsl`.

/// `struct Uniforms` in every shader: one per view (the main view and the close-up inset).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Uniforms {
    /// Clip-from-render-space matrix, column major.
    pub clip_from_world: [[f32; 4]; 4],
    /// Direction *towards* the light in render space (xyz), w unused.
    pub light_dir: [f32; 4],
    /// The eye in render space (xyz); w: metres per pixel per metre of distance from the eye
    /// (`2 tan(fov_y / 2) / viewport height in px`), so ribbons keep a width in pixels.
    pub eye: [f32; 4],
    /// The ground grid: centre x, height y, centre z (render space, m), cell size (m).
    pub grid: [f32; 4],
    /// The grid's half extent (x, m); y: 1 to fill the plane in the ground's colours (the
    /// scenario's ground), 0 for lines only. The backdrop's colour is `backdrop` below.
    pub grid_extent: [f32; 4],
    /// Background colour of the view (the inset's backdrop clears to it).
    pub backdrop: [f32; 4],
}

// WGSL uniform buffers are laid out in 16-byte slots.
const _: () = assert!(size_of::<Uniforms>().is_multiple_of(16));

/// One vertex of the mesh pipeline (`mesh.wgsl`, `VertexIn`), in its model's frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct MeshVertex {
    /// Position in the model frame (render space for world-space batches), metres.
    pub position: [f32; 3],
    /// Unit normal, or zero for an unlit (flat-coloured) vertex.
    pub normal: [f32; 3],
    /// RGBA as written to the target.
    pub color: [f32; 4],
}

/// The per-instance model matrix of the mesh pipeline (`mesh.wgsl`, `InstanceIn`):
/// render space from the model's frame (for the quadrotor: translation · world_from_body ·
/// scale).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Instance {
    /// Column major.
    pub world_from_model: [[f32; 4]; 4],
}

impl Instance {
    /// The identity: for batches already in render space.
    pub const IDENTITY: Self = Self {
        world_from_model: [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    };
}

/// One segment of a ribbon (`ribbon.wgsl`, `SegmentIn`): two triangles of `width_px` pixels
/// that face the eye, extruded in the vertex shader. On the GPU each segment is stored
/// [`CORNERS`] times, once per vertex of its triangles, and drawn without instancing:
/// SwiftShader, the software renderer headless Chromium falls back to, runs every instance of
/// an instanced draw as a draw call of its own (~15 µs each: 8,000 instances of a quad took
/// 141 ms a frame on a WebGL2 test page, the same vertices in one plain draw 16.7 ms;
/// web/MEASUREMENTS.md).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Segment {
    /// Start, render space, metres.
    pub a: [f32; 3],
    /// Width on screen, pixels.
    pub width_px: f32,
    /// End, render space, metres.
    pub b: [f32; 3],
    /// Padding (keeps `color` 16-byte aligned; unused by the shader).
    pub pad: f32,
    /// RGBA, unlit.
    pub color: [f32; 4],
}

/// Vertices per ribbon segment: two triangles, corner `vertex_index % 6` (`ribbon.wgsl`).
pub const CORNERS: usize = 6;

/// Each segment repeated [`CORNERS`] times: a ribbon's vertex buffer contents.
#[must_use]
pub fn corners(segments: &[Segment]) -> Vec<Segment> {
    segments
        .iter()
        .flat_map(|s| std::iter::repeat_n(*s, CORNERS))
        .collect()
}

const _: () = assert!(size_of::<MeshVertex>() == 40);
const _: () = assert!(size_of::<Instance>() == 64);
const _: () = assert!(size_of::<Segment>() == 48);

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn each_segment_is_stored_once_per_corner_in_order() {
        let seg = |x: f32| Segment {
            a: [x, 0.0, 0.0],
            width_px: 2.0,
            b: [x + 1.0, 0.0, 0.0],
            pad: 0.0,
            color: [1.0; 4],
        };
        let out = corners(&[seg(0.0), seg(5.0)]);
        assert_eq!(out.len(), 2 * CORNERS, "six vertices a segment");
        assert!(
            out[..CORNERS].iter().all(|s| *s == seg(0.0))
                && out[CORNERS..].iter().all(|s| *s == seg(5.0)),
            "vertex 6k..6k+6 must be segment k (the shader takes its corner from index % 6)"
        );
    }
}
