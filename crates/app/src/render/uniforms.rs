//! GPU-side data layouts. Keep every struct here in sync, field by field, with the WGSL
//! structs of the same name in `lines.wgsl` and `mesh.wgsl`.

/// `struct Uniforms` in both shaders.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Uniforms {
    /// Clip-from-render-space matrix, column major.
    pub clip_from_world: [[f32; 4]; 4],
    /// Direction *towards* the light in render space (xyz), w unused.
    pub light_dir: [f32; 4],
}

// WGSL uniform buffers are laid out in 16-byte slots.
const _: () = assert!(size_of::<Uniforms>().is_multiple_of(16));

/// One vertex of the line pipeline (`lines.wgsl`, `VertexIn`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LineVertex {
    /// Render-space position (y up), metres.
    pub position: [f32; 3],
    /// RGBA in egui's gamma space, written to the target as it is (no conversion in
    /// `lines.wgsl`).
    pub color: [f32; 4],
}

/// One vertex of the mesh pipeline (`mesh.wgsl`, `VertexIn`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct MeshVertex {
    /// Render-space position (y up), metres.
    pub position: [f32; 3],
    /// Unit normal, or zero for an unlit (flat-coloured) vertex.
    pub normal: [f32; 3],
    /// RGBA as written to the target.
    pub color: [f32; 4],
}

const _: () = assert!(size_of::<LineVertex>() == 28);
const _: () = assert!(size_of::<MeshVertex>() == 40);
