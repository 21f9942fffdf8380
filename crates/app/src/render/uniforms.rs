//! GPU-side data layouts: the `#[repr(C)]` mirrors of the WGSL structs. `Uniforms` is
//! `uniforms.wgsl`'s, which every scene shader includes (a test compares the two layouts);
//! keep the vertex structs in sync, field by field, with `mesh.wgsl`'s and `ribbon.wgsl`'s;
//! `EnsembleInstance` is `ensemble.wgsl`'s `InstanceIn` (a test compares those too).

/// `struct Uniforms` of `uniforms.wgsl`, in front of every scene shader: one per view (the
/// main view and the close-up inset).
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

/// One vehicle of the ensemble (`ensemble.wgsl`, `InstanceIn`): the model matrix that places
/// `mesh::ensemble_body` (render space from the body frame, like [`Instance`]) and the
/// vehicle's fill colour. All of them are drawn by one instanced draw.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct EnsembleInstance {
    /// Column major; a zero matrix draws nothing.
    pub world_from_model: [[f32; 4]; 4],
    /// RGBA in the target's (gamma) space; opaque (the ensemble is drawn with the opaque
    /// batches).
    pub color: [f32; 4],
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
const _: () = assert!(size_of::<EnsembleInstance>() == 80);

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The members of `struct name` in the WGSL `source` as naga (wgpu's WGSL front end)
    /// lays them out: (name, offset, size) each, and the struct's size.
    #[cfg(not(target_arch = "wasm32"))]
    fn wgsl_layout(source: &str, name: &str) -> (Vec<(String, usize, usize)>, usize) {
        use eframe::egui_wgpu::wgpu::naga;
        let module = naga::front::wgsl::parse_str(source)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
        let (members, span) = module
            .types
            .iter()
            .find_map(|(_, ty)| match (&ty.name, &ty.inner) {
                (Some(n), naga::TypeInner::Struct { members, span }) if n == name => {
                    Some((members, *span))
                }
                _ => None,
            })
            .unwrap_or_else(|| panic!("no struct {name}"));
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).expect("laid out");
        let wgsl = members
            .iter()
            .map(|m| {
                let member = m.name.clone().unwrap_or_default();
                (member, m.offset as usize, layouter[m.ty].size as usize)
            })
            .collect();
        (wgsl, span as usize)
    }

    /// `uniforms.wgsl`'s `struct Uniforms`, as naga (wgpu's WGSL front end) lays it out,
    /// member by member: its names, order, offsets and sizes, and its size, are this
    /// `Uniforms`'s.
    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn the_wgsl_uniform_block_is_laid_out_as_the_rust_struct() {
        use std::mem::offset_of;
        let (wgsl, span) = wgsl_layout(include_str!("uniforms.wgsl"), "Uniforms");
        let wgsl: Vec<(&str, usize, usize)> =
            wgsl.iter().map(|(n, o, s)| (n.as_str(), *o, *s)).collect();
        let u = <Uniforms as bytemuck::Zeroable>::zeroed();
        let rust = [
            (
                "clip_from_world",
                offset_of!(Uniforms, clip_from_world),
                size_of_val(&u.clip_from_world),
            ),
            (
                "light_dir",
                offset_of!(Uniforms, light_dir),
                size_of_val(&u.light_dir),
            ),
            ("eye", offset_of!(Uniforms, eye), size_of_val(&u.eye)),
            ("grid", offset_of!(Uniforms, grid), size_of_val(&u.grid)),
            (
                "grid_extent",
                offset_of!(Uniforms, grid_extent),
                size_of_val(&u.grid_extent),
            ),
            (
                "backdrop",
                offset_of!(Uniforms, backdrop),
                size_of_val(&u.backdrop),
            ),
        ];
        assert_eq!(
            wgsl, rust,
            "members (name, offset, size): WGSL vs uniforms.rs"
        );
        assert_eq!(span, size_of::<Uniforms>(), "size: WGSL vs uniforms.rs");
    }

    /// `ensemble.wgsl`'s `struct InstanceIn` is `EnsembleInstance`: the matrix's four
    /// columns, then the colour, at the offsets and with the locations (3–7) that `scene.rs`
    /// gives buffer 1's attributes.
    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn the_wgsl_ensemble_instance_is_laid_out_as_the_rust_struct() {
        use super::super::scene::ENSEMBLE_INSTANCE_ATTRIBUTES;
        use std::mem::offset_of;
        let source = super::super::gpu::ENSEMBLE_WGSL;
        let (wgsl, span) = wgsl_layout(source, "InstanceIn");
        let matrix = offset_of!(EnsembleInstance, world_from_model);
        let column = size_of::<[f32; 4]>();
        let rust: Vec<(String, usize, usize)> = (0..4)
            .map(|k| (format!("c{k}"), matrix + k * column, column))
            .chain([(
                "color".to_owned(),
                offset_of!(EnsembleInstance, color),
                column,
            )])
            .collect();
        assert_eq!(
            wgsl, rust,
            "members (name, offset, size): WGSL vs uniforms.rs"
        );
        assert_eq!(
            span,
            size_of::<EnsembleInstance>(),
            "size: WGSL vs uniforms.rs"
        );
        let attributes: Vec<(u32, usize)> = ENSEMBLE_INSTANCE_ATTRIBUTES
            .iter()
            .map(|a| (a.shader_location, a.offset as usize))
            .collect();
        let expected: Vec<(u32, usize)> = (3..).zip(rust.iter().map(|m| m.1)).collect();
        assert_eq!(
            attributes, expected,
            "scene.rs's attributes (location, offset)"
        );
        for (location, (member, _, _)) in (3..).zip(&wgsl) {
            assert!(
                source.contains(&format!("@location({location}) {member}: vec4<f32>")),
                "ensemble.wgsl: {member} must be at @location({location})"
            );
        }
    }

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
