//! The 3D view: GPU resources built once from eframe's wgpu render state and stored in egui's
//! `callback_resources`; each frame pushes a [`SceneCallback`] whose `prepare` uploads the
//! frame's geometry and whose `paint` draws it (egui's `custom3d_wgpu` pattern).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use eframe::egui_wgpu::{self, wgpu};

use super::mesh::Geometry;
use super::uniforms::{LineVertex, MeshVertex, Uniforms};

/// The depth format eframe creates for `depth_buffer: 24` (see `egui_wgpu::depth_format_from_bits`).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

/// GPU resources of the scene, one set per render state.
#[derive(Debug)]
pub struct SceneResources {
    line_pipeline: wgpu::RenderPipeline,
    mesh_pipeline: wgpu::RenderPipeline,
    uniform_buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    lines: DynamicBuffer,
    triangles: DynamicBuffer,
}

/// A vertex buffer that grows (by powers of two) when a frame needs more room.
#[derive(Debug)]
struct DynamicBuffer {
    label: &'static str,
    buffer: wgpu::Buffer,
    capacity: u64,
    vertex_count: u32,
}

impl DynamicBuffer {
    fn new(device: &wgpu::Device, label: &'static str, capacity: u64) -> Self {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: capacity,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self {
            label,
            buffer,
            capacity,
            vertex_count: 0,
        }
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8], count: usize) {
        let needed = bytes.len() as u64;
        if needed > self.capacity {
            *self = Self::new(device, self.label, needed.next_power_of_two());
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytes);
        }
        self.vertex_count = u32::try_from(count).unwrap_or(0);
    }
}

/// What differs between the two pipelines.
struct PipelineSpec<'a> {
    label: &'a str,
    shader: &'a wgpu::ShaderModule,
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    topology: wgpu::PrimitiveTopology,
}

fn pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    spec: &PipelineSpec<'_>,
    target_format: wgpu::TextureFormat,
    depth_format: Option<wgpu::TextureFormat>,
) -> wgpu::RenderPipeline {
    let PipelineSpec {
        label,
        shader,
        buffers,
        topology,
    } = *spec;
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some("vs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology,
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: depth_format.map(|format| wgpu::DepthStencilState {
            format,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::LessEqual),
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
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl SceneResources {
    /// Build pipelines and buffers and store them in the renderer's callback resources.
    ///
    /// `depth_format` must be the format of the depth attachment egui's render pass has
    /// (`Some(DEPTH_FORMAT)` with `depth_buffer: 24` in the options), or `None` without one.
    pub fn install(
        render_state: &egui_wgpu::RenderState,
        depth_format: Option<wgpu::TextureFormat>,
    ) {
        let device = &render_state.device;
        let uniform_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("rotorpath scene uniforms"),
            size: size_of::<Uniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("rotorpath scene bind group layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<Uniforms>() as u64),
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("rotorpath scene bind group"),
            layout: &bind_group_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform_buffer.as_entire_binding(),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("rotorpath scene pipeline layout"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let line_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("rotorpath lines.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("lines.wgsl").into()),
        });
        let mesh_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("rotorpath mesh.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("mesh.wgsl").into()),
        });
        let line_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];
        let mesh_attributes =
            wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
        let line_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<LineVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &line_attributes,
        })];
        let mesh_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<MeshVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &mesh_attributes,
        })];
        let line_spec = PipelineSpec {
            label: "rotorpath line pipeline",
            shader: &line_shader,
            buffers: &line_buffers,
            topology: wgpu::PrimitiveTopology::LineList,
        };
        let mesh_spec = PipelineSpec {
            label: "rotorpath mesh pipeline",
            shader: &mesh_shader,
            buffers: &mesh_buffers,
            topology: wgpu::PrimitiveTopology::TriangleList,
        };
        let format = render_state.target_format;
        let line_pipeline = pipeline(device, &layout, &line_spec, format, depth_format);
        let mesh_pipeline = pipeline(device, &layout, &mesh_spec, format, depth_format);
        let resources = Self {
            line_pipeline,
            mesh_pipeline,
            uniform_buffer,
            bind_group,
            lines: DynamicBuffer::new(device, "rotorpath lines", 1 << 16),
            triangles: DynamicBuffer::new(device, "rotorpath triangles", 1 << 20),
        };
        render_state
            .renderer
            .write()
            .callback_resources
            .insert(resources);
    }
}

/// One frame of the scene: what `prepare` uploads and `paint` draws.
#[derive(Debug)]
pub struct SceneCallback {
    /// Camera and light.
    pub uniforms: Uniforms,
    /// The frame's vertices.
    pub geometry: Arc<Geometry>,
}

static MISSING_LOGGED: AtomicBool = AtomicBool::new(false);

fn log_missing_once() {
    if !MISSING_LOGGED.swap(true, Ordering::Relaxed) {
        log::error!("rotorpath: scene resources missing; the 3D view stays empty");
    }
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen_descriptor: &egui_wgpu::ScreenDescriptor,
        _egui_encoder: &mut wgpu::CommandEncoder,
        callback_resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(res) = callback_resources.get_mut::<SceneResources>() else {
            log_missing_once();
            return Vec::new();
        };
        queue.write_buffer(&res.uniform_buffer, 0, bytemuck::bytes_of(&self.uniforms));
        let g = &self.geometry;
        res.lines
            .upload(device, queue, bytemuck::cast_slice(&g.lines), g.lines.len());
        res.triangles.upload(
            device,
            queue,
            bytemuck::cast_slice(&g.triangles),
            g.triangles.len(),
        );
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        callback_resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(res) = callback_resources.get::<SceneResources>() else {
            log_missing_once();
            return;
        };
        render_pass.set_bind_group(0, &res.bind_group, &[]);
        // Lines (the opaque grid) first: the triangle list ends with the translucent ghost,
        // which must blend over everything opaque (mesh.rs).
        if res.lines.vertex_count > 0 {
            render_pass.set_pipeline(&res.line_pipeline);
            render_pass.set_vertex_buffer(0, res.lines.buffer.slice(..));
            render_pass.draw(0..res.lines.vertex_count, 0..1);
        }
        if res.triangles.vertex_count > 0 {
            render_pass.set_pipeline(&res.mesh_pipeline);
            render_pass.set_vertex_buffer(0, res.triangles.buffer.slice(..));
            render_pass.draw(0..res.triangles.vertex_count, 0..1);
        }
    }
}
