//! wgpu plumbing the page's pipelines share (`scene.rs`, `fill.rs`): shader modules, a
//! pipeline of one vertex and one fragment entry point, a uniform buffer with its bind group,
//! and a once-only log of missing callback resources.

use std::sync::atomic::{AtomicBool, Ordering};

use eframe::egui_wgpu::wgpu;

/// The scene's shaders as compiled: each is `uniforms.wgsl` (the one `Uniforms` block and its
/// binding) followed by the pipeline's own file.
pub const MESH_WGSL: &str = concat!(include_str!("uniforms.wgsl"), include_str!("mesh.wgsl"));
/// See [`MESH_WGSL`].
pub const ENSEMBLE_WGSL: &str =
    concat!(include_str!("uniforms.wgsl"), include_str!("ensemble.wgsl"));
/// See [`MESH_WGSL`].
pub const RIBBON_WGSL: &str = concat!(include_str!("uniforms.wgsl"), include_str!("ribbon.wgsl"));
/// See [`MESH_WGSL`].
pub const GRID_WGSL: &str = concat!(include_str!("uniforms.wgsl"), include_str!("grid.wgsl"));
/// See [`MESH_WGSL`].
pub const BACKDROP_WGSL: &str =
    concat!(include_str!("uniforms.wgsl"), include_str!("backdrop.wgsl"));

/// A WGSL module.
pub fn shader(device: &wgpu::Device, label: &str, source: &'static str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}

/// What differs between the pipelines (entry points `vs_main`, `fs_main`; triangle lists,
/// no culling).
#[derive(Debug)]
pub struct PipelineSpec<'a> {
    pub label: &'a str,
    pub shader: &'a wgpu::ShaderModule,
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    /// `LessEqual` (the scene's geometry) or `Always` (backdrops and fills).
    pub depth_compare: wgpu::CompareFunction,
    /// Whether the pipeline writes depth (with a depth attachment).
    pub depth_write: bool,
    pub blend: wgpu::BlendState,
}

/// The pipeline `spec` describes, for egui's render pass: its colour `target_format` and its
/// depth attachment's `depth_format`, if any.
pub fn pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    spec: &PipelineSpec<'_>,
    target_format: wgpu::TextureFormat,
    depth_format: Option<wgpu::TextureFormat>,
) -> wgpu::RenderPipeline {
    let shader = spec.shader;
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some("vs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: spec.buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: depth_format.map(|format| wgpu::DepthStencilState {
            format,
            depth_write_enabled: Some(spec.depth_write),
            depth_compare: Some(spec.depth_compare),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some("fs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: target_format,
                blend: Some(spec.blend),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The layout of one uniform buffer of `size` bytes at binding 0, seen by `visibility`.
pub fn uniform_layout(
    device: &wgpu::Device,
    label: &str,
    visibility: wgpu::ShaderStages,
    size: u64,
) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(size),
            },
            count: None,
        }],
    })
}

/// A uniform buffer and the bind group that binds it by `uniform_layout`.
#[derive(Debug)]
pub struct UniformSlot {
    pub buffer: wgpu::Buffer,
    pub bind_group: wgpu::BindGroup,
}

impl UniformSlot {
    /// A buffer of `size` bytes (written by `queue.write_buffer`) bound by `layout`.
    pub fn new(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        label: &str,
        size: u64,
    ) -> Self {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: buffer.as_entire_binding(),
            }],
        });
        Self { buffer, bind_group }
    }
}

/// Log `message` as an error the first time `logged` is seen unset (a paint callback whose
/// resources are missing runs every frame).
pub fn log_once(logged: &AtomicBool, message: &str) {
    if !logged.swap(true, Ordering::Relaxed) {
        log::error!("{message}");
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    /// Every scene shader, as compiled (the uniform block in front), parses and validates
    /// (naga, wgpu's own WGSL front end).
    #[test]
    fn every_scene_shader_parses_and_validates_with_the_uniform_block_in_front() {
        use wgpu::naga;
        for (name, source) in [
            ("mesh", MESH_WGSL),
            ("ensemble", ENSEMBLE_WGSL),
            ("ribbon", RIBBON_WGSL),
            ("grid", GRID_WGSL),
            ("backdrop", BACKDROP_WGSL),
        ] {
            let module = naga::front::wgsl::parse_str(source)
                .unwrap_or_else(|e| panic!("{name}.wgsl: {}", e.emit_to_string(source)));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::empty(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}.wgsl does not validate: {e:?}"));
            assert_eq!(
                source.matches("struct Uniforms").count(),
                1,
                "{name}.wgsl: one Uniforms block, uniforms.wgsl's"
            );
        }
    }
}
