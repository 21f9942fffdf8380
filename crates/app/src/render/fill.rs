//! Flat rectangles drawn by a pipeline of the page's own instead of egui's: large
//! backgrounds (the plots') that egui would shade pixel by pixel.
//!
//! egui's fragment shader samples its texture and dithers even for a flat colour. On
//! SwiftShader, the software renderer headless Chromium and GPU-less browsers fall back to,
//! a rectangle over the whole 1280×800 canvas cost ~66 ms a frame that way; this pipeline's
//! one-colour shader costs a few (web/MEASUREMENTS.md, "What SwiftShader spent a frame on").
//! Each [`FillSlot`] has its own uniform (the colour), written by the callback's `prepare`.

use std::sync::atomic::AtomicBool;

use eframe::egui_wgpu::{self, wgpu};

use super::gpu::{PipelineSpec, UniformSlot, log_once, pipeline, shader, uniform_layout};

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
    slots: Vec<UniformSlot>,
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
        let bind_group_layout = uniform_layout(
            device,
            "rotorpath fill bind group layout",
            wgpu::ShaderStages::FRAGMENT,
            16,
        );
        let slots = (0..FillSlot::COUNT)
            .map(|_| UniformSlot::new(device, &bind_group_layout, "rotorpath fill colour", 16))
            .collect();
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("rotorpath fill pipeline layout"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let shader = shader(device, "rotorpath fill.wgsl", include_str!("fill.wgsl"));
        let spec = PipelineSpec {
            label: "rotorpath fill pipeline",
            shader: &shader,
            buffers: &[],
            // Over whatever is there, like egui's shapes: no depth test, no depth written.
            depth_compare: wgpu::CompareFunction::Always,
            depth_write: false,
            blend: wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING,
        };
        let pipeline = pipeline(
            device,
            &layout,
            &spec,
            render_state.target_format,
            depth_format,
        );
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
    log_once(
        &MISSING_LOGGED,
        "rotorpath: fill resources missing; backgrounds stay unfilled",
    );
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
                let slot = &res.slots[self.slot.index()];
                queue.write_buffer(&slot.buffer, 0, bytemuck::cast_slice(&self.color));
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
        render_pass.set_pipeline(&res.pipeline);
        render_pass.set_bind_group(0, &res.slots[self.slot.index()].bind_group, &[]);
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
