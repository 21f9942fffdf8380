//! Flat rectangles drawn by a pipeline of the page's own instead of egui's: large
//! backgrounds (the plots') that egui would shade pixel by pixel.
//!
//! egui's fragment shader samples its texture and dithers even for a flat colour. On
//! SwiftShader, the software renderer headless Chromium and GPU-less browsers fall back to,
//! a rectangle over the whole 1280×800 canvas cost ~66 ms a frame that way; this pipeline's
//! one-colour shader costs a few (web/MEASUREMENTS.md, "What SwiftShader spent a frame on").
//! Each [`FillSlot`] has its own uniform (the colour), written by the callback's `prepare`.

use std::sync::atomic::{AtomicBool, Ordering};

use eframe::egui_wgpu::{self, wgpu};

/// What a fill is for: one colour each per frame (the last callback's wins).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FillSlot {
    /// The plots' background (egui's `extreme_bg_color`).
    PlotBackground,
}

impl FillSlot {
    const COUNT: usize = 1;

    const fn index(self) -> usize {
        match self {
            Self::PlotBackground => 0,
        }
    }
}

/// GPU resources of the fills, stored in egui's `callback_resources`.
#[derive(Debug)]
pub struct FillResources {
    pipeline: wgpu::RenderPipeline,
    slots: Vec<(wgpu::Buffer, wgpu::BindGroup)>,
}

/// The colour as the pipeline takes it: egui's premultiplied, gamma-encoded components, the
/// values egui's own shader writes to the page's (non-sRGB) target.
fn premultiplied(color: egui::Color32) -> [f32; 4] {
    color.to_array().map(|c| f32::from(c) / 255.0)
}

impl FillResources {
    /// Build the pipeline and the slots' uniforms and store them in the renderer's callback
    /// resources. `depth_format`: the depth attachment of egui's render pass, if any.
    pub fn install(
        render_state: &egui_wgpu::RenderState,
        depth_format: Option<wgpu::TextureFormat>,
    ) {
        let device = &render_state.device;
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("rotorpath fill bind group layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(16),
                },
                count: None,
            }],
        });
        let slots = (0..FillSlot::COUNT)
            .map(|_| {
                let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("rotorpath fill colour"),
                    size: 16,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("rotorpath fill bind group"),
                    layout: &bind_group_layout,
                    entries: &[wgpu::BindGroupEntry {
                        binding: 0,
                        resource: buffer.as_entire_binding(),
                    }],
                });
                (buffer, bind_group)
            })
            .collect();
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("rotorpath fill pipeline layout"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("rotorpath fill.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("fill.wgsl").into()),
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("rotorpath fill pipeline"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            // Over whatever is there, like egui's shapes: no depth test, no depth written.
            depth_stencil: depth_format.map(|format| wgpu::DepthStencilState {
                format,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            }),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: render_state.target_format,
                    blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        render_state
            .renderer
            .write()
            .callback_resources
            .insert(Self { pipeline, slots });
    }
}

/// A rectangle of one colour: the paint callback's rectangle, clipped like any egui shape.
#[derive(Clone, Copy, Debug)]
pub struct FillCallback {
    slot: FillSlot,
    color: [f32; 4],
}

/// The shape that fills `rect` with `color` through `slot`'s pipeline.
pub fn fill(rect: egui::Rect, slot: FillSlot, color: egui::Color32) -> egui::Shape {
    egui::Shape::Callback(egui_wgpu::Callback::new_paint_callback(
        rect,
        FillCallback {
            slot,
            color: premultiplied(color),
        },
    ))
}

static MISSING_LOGGED: AtomicBool = AtomicBool::new(false);

fn log_missing_once() {
    if !MISSING_LOGGED.swap(true, Ordering::Relaxed) {
        log::error!("rotorpath: fill resources missing; backgrounds stay unfilled");
    }
}

impl egui_wgpu::CallbackTrait for FillCallback {
    fn prepare(
        &self,
        _device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen_descriptor: &egui_wgpu::ScreenDescriptor,
        _egui_encoder: &mut wgpu::CommandEncoder,
        callback_resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        match callback_resources.get::<FillResources>() {
            Some(res) => {
                let (buffer, _) = &res.slots[self.slot.index()];
                queue.write_buffer(buffer, 0, bytemuck::cast_slice(&self.color));
            }
            None => log_missing_once(),
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        callback_resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(res) = callback_resources.get::<FillResources>() else {
            return;
        };
        let (_, bind_group) = &res.slots[self.slot.index()];
        render_pass.set_pipeline(&res.pipeline);
        render_pass.set_bind_group(0, bind_group, &[]);
        render_pass.draw(0..3, 0..1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_colour_is_egui_s_premultiplied_gamma_components() {
        let c = egui::Color32::from_rgba_unmultiplied(200, 100, 50, 128);
        let [r, g, b, a] = premultiplied(c);
        assert!((a - 128.0 / 255.0).abs() < 1e-6, "alpha {a}");
        assert!(
            (r - f32::from(c.r()) / 255.0).abs() < 1e-6 && r < 200.0 / 255.0,
            "red is premultiplied: {r}"
        );
        assert!(g < r && b < g, "components kept apart: {r} {g} {b}");
    }
}
