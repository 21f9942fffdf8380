//! The 3D view: GPU resources built once from eframe's wgpu render state and stored in egui's
//! `callback_resources`; each frame pushes one [`SceneCallback`] per view (the main view, then
//! the close-up inset) whose `prepare` writes that view's uniforms and, for the main view, the
//! frame's few changes ([`FrameUpload`]), and whose `paint` draws (egui's `custom3d_wgpu`
//! pattern).
//!
//! What lives on the GPU and when it changes:
//!
//! | buffer | written |
//! |---|---|
//! | the quadrotor and the ghost, body frame | once, at [`SceneResources::install`] |
//! | four model matrices (identity, vehicle, ghost, wind arrow) | each frame, 256 bytes |
//! | the path's segments | when the path or its window moves ([`FrameUpload::path`]) |
//! | the trails' segments, two rings | the new segments only ([`TrailUpdate`]) |
//! | markers and the thrust arrow | each frame, a few hundred vertices |
//! | the ensemble's body, body frame | once, at [`SceneResources::install`] |
//! | the ensemble's instances (model matrix and colour each) | each frame the ensemble shows ([`FrameUpload::ensemble`]); emptied once when it goes |
//! | the wind arrow | when the wind or the model scale changes ([`FrameUpload::wind`]); placed by its model matrix |
//! | the grid, and the scenario's ground plane | never: procedural (`grid.wgsl`, filled when the scenario has a ground) |
//!
//! What the GPU holds is written back to a [`GpuHeld`] shared with the app, so the app sends
//! exactly what is missing even when frames are laid out without being drawn (egui_kittest).

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex, PoisonError};

use eframe::egui_wgpu::{self, wgpu};
use glam::Vec3;

use super::gpu::{self, PipelineSpec, UniformSlot, log_once, pipeline, shader, uniform_layout};
use super::mesh::{Geometry, QuadColors, colors, ensemble_body, quadrotor_body};
use super::uniforms::{
    CORNERS, EnsembleInstance, Instance, MeshVertex, Segment, Uniforms, corners,
};
use crate::telemetry::Telemetry;

/// The depth format eframe creates for `depth_buffer: 24` (see `egui_wgpu::depth_format_from_bits`).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

/// Views drawn per frame: the main one and the close-up inset.
pub const VIEWS: usize = 2;
/// Segments each trail ring holds: the telemetry's whole history, one segment per sample.
pub const TRAIL_CAPACITY: usize = Telemetry::DEFAULT_CAPACITY;
/// Slots of the model-matrix buffer: [`INSTANCE_IDENTITY`], [`INSTANCE_VEHICLE`],
/// [`INSTANCE_GHOST`], [`INSTANCE_WIND`].
pub const INSTANCE_SLOTS: usize = 4;
/// Slot of the identity (world-space batches).
pub const INSTANCE_IDENTITY: usize = 0;
/// Slot of the main vehicle's model matrix.
pub const INSTANCE_VEHICLE: usize = 1;
/// Slot of the comparison's ghost.
pub const INSTANCE_GHOST: usize = 2;
/// Slot of the wind arrow (a translation to its tail).
pub const INSTANCE_WIND: usize = 3;
/// Ensemble instances the GPU has room for at first; the buffer grows by powers of two.
pub const ENSEMBLE_INITIAL_CAPACITY: usize = 256;
/// The vertex attributes of an [`EnsembleInstance`] (`ensemble.wgsl`'s `InstanceIn`, buffer
/// 1, one per instance): the model matrix's four columns, then the colour.
pub const ENSEMBLE_INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4, 7 => Float32x4
];

/// What one trail ring holds on the GPU.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RingHeld {
    /// The telemetry generation ([`Telemetry::generation`]) its segments come from; 0: empty.
    pub generation: u64,
    /// Samples of that generation taken in ([`Telemetry::pushed`]).
    pub pushed: u64,
    /// The newest point taken in: the start of the next segment.
    pub last: Option<Vec3>,
}

/// What the GPU holds, written by `prepare`, read by the app to send only what is missing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GpuHeld {
    /// Version of the path's segments on the GPU (0: none yet).
    pub path_version: u64,
    /// Version of the wind arrow's mesh on the GPU (0: none yet).
    pub wind_version: u64,
    /// The two trails: the main vehicle's and the comparison's.
    pub trails: [RingHeld; 2],
    /// Ensemble instances on the GPU (drawn every frame; 0: none).
    pub ensemble_instances: usize,
}

/// [`GpuHeld`] shared between the app and the render resources.
pub type SharedHeld = Arc<Mutex<GpuHeld>>;

/// Read the shared state (a poisoned lock still holds valid data: plain numbers).
#[must_use]
pub fn held(shared: &SharedHeld) -> GpuHeld {
    *shared.lock().unwrap_or_else(PoisonError::into_inner)
}

/// New segments for a trail ring.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrailUpdate {
    /// Empty the ring first (a new flight, or more new samples than it holds).
    pub reset: bool,
    /// Without `reset`: applies only to a ring holding `(generation, base_pushed)`.
    pub base_pushed: u64,
    /// The generation after the update (0 with no segments: the trail is gone).
    pub generation: u64,
    /// Samples taken in after the update.
    pub pushed: u64,
    /// The segments to append, oldest first.
    pub segments: Vec<Segment>,
    /// The newest point after the update.
    pub last: Option<Vec3>,
}

/// The update that brings a ring holding `held` to the newest samples of `telemetry` (`None`
/// when it is already there). Without a telemetry (no comparison), an update that empties it.
#[must_use]
pub fn trail_update(
    held: &RingHeld,
    telemetry: Option<&Telemetry>,
    width_px: f32,
    color: super::mesh::Rgba,
    to_render: impl Fn(&rotorpath_core::Sample) -> Vec3,
) -> Option<TrailUpdate> {
    let Some(telemetry) = telemetry else {
        return (held.generation != 0).then(|| TrailUpdate {
            reset: true,
            ..TrailUpdate::default()
        });
    };
    let (generation, pushed) = (telemetry.generation(), telemetry.pushed());
    if held.generation == generation && held.pushed == pushed {
        return None;
    }
    let continues = held.generation == generation
        && pushed > held.pushed
        && held.last.is_some()
        && usize::try_from(pushed - held.pushed).is_ok_and(|n| n < telemetry.len());
    let (reset, mut prev, new) = if continues {
        let n = usize::try_from(pushed - held.pushed).unwrap_or(0);
        (false, held.last, n)
    } else {
        // The whole history, at most one ring of it (plus the point it starts from).
        (true, None, telemetry.len().min(TRAIL_CAPACITY + 1))
    };
    let mut segments = Vec::with_capacity(new);
    for s in telemetry.newest(new) {
        let p = to_render(s);
        if let Some(a) = prev
            && let Some(seg) = super::mesh::segment(a, p, width_px, color)
        {
            segments.push(seg);
        }
        prev = Some(p);
    }
    Some(TrailUpdate {
        reset,
        base_pushed: held.pushed,
        generation,
        pushed,
        segments,
        last: prev,
    })
}

/// The main view's uploads of one frame.
#[derive(Debug)]
pub struct FrameUpload {
    /// Model matrices, by slot.
    pub instances: [Instance; INSTANCE_SLOTS],
    /// Draw the comparison's ghost.
    pub ghost: bool,
    /// Markers and the thrust arrow, render space.
    pub geometry: Geometry,
    /// The path's segments and their version, when the GPU holds another version.
    pub path: Option<(u64, Arc<Vec<Segment>>)>,
    /// The wind arrow's triangles (empty without wind) and their version, when the GPU holds
    /// another version.
    pub wind: Option<(u64, Arc<Vec<MeshVertex>>)>,
    /// The trails' new segments (main, comparison).
    pub trails: [Option<TrailUpdate>; 2],
    /// The ensemble's instances, replacing what the GPU holds (`Some(empty)`: draw none);
    /// `None` keeps what it holds.
    pub ensemble: Option<Arc<Vec<EnsembleInstance>>>,
}

/// A vertex buffer that grows (by powers of two) when a frame needs more room.
#[derive(Debug)]
struct DynamicBuffer {
    label: &'static str,
    buffer: wgpu::Buffer,
    capacity: u64,
    count: u32,
}

fn vertex_buffer(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

impl DynamicBuffer {
    fn new(device: &wgpu::Device, label: &'static str, capacity: u64) -> Self {
        Self {
            label,
            buffer: vertex_buffer(device, label, capacity),
            capacity,
            count: 0,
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
        self.count = u32::try_from(count).unwrap_or(0);
    }
}

/// A ring of [`Segment`]s on the GPU, each stored [`CORNERS`] times (one per vertex): appends
/// overwrite the oldest; drawn whole (the trail is opaque, so the order of its segments does
/// not matter).
#[derive(Debug)]
struct SegmentRing {
    buffer: wgpu::Buffer,
    capacity: usize,
    head: usize,
    filled: usize,
}

impl SegmentRing {
    fn new(device: &wgpu::Device, label: &str, capacity: usize) -> Self {
        Self {
            buffer: vertex_buffer(
                device,
                label,
                (capacity * CORNERS * size_of::<Segment>()) as u64,
            ),
            capacity,
            head: 0,
            filled: 0,
        }
    }

    fn reset(&mut self) {
        self.head = 0;
        self.filled = 0;
    }

    fn append(&mut self, queue: &wgpu::Queue, segments: &[Segment]) {
        let stride = (CORNERS * size_of::<Segment>()) as u64;
        let writes = ring_writes(self.head, self.capacity, segments.len());
        for w in writes.iter().filter(|w| !w.segments.is_empty()) {
            queue.write_buffer(
                &self.buffer,
                w.slot as u64 * stride,
                bytemuck::cast_slice(&corners(&segments[w.segments.clone()])),
            );
        }
        self.head = writes[1].next_head;
        self.filled = (self.filled + segments.len()).min(self.capacity);
    }
}

/// One contiguous write into a ring: `segments` (indices into the appended slice) go to
/// slots from `slot` on; `next_head` is the ring's head after the whole append.
#[derive(Clone, Debug, PartialEq, Eq)]
struct RingWrite {
    slot: usize,
    segments: std::ops::Range<usize>,
    next_head: usize,
}

/// The (at most two) writes that append `n` segments to a ring of `capacity` whose next free
/// slot is `head`: only the newest `capacity` of them, the part that fits before the end,
/// then the rest from slot 0.
fn ring_writes(head: usize, capacity: usize, n: usize) -> [RingWrite; 2] {
    let skip = n.saturating_sub(capacity);
    let kept = n - skip;
    let first = kept.min(capacity - head);
    let next_head = (head + kept) % capacity.max(1);
    [
        RingWrite {
            slot: head,
            segments: skip..skip + first,
            next_head,
        },
        RingWrite {
            slot: 0,
            segments: skip + first..n,
            next_head,
        },
    ]
}

/// A mesh uploaded once.
#[derive(Debug)]
struct StaticMesh {
    buffer: wgpu::Buffer,
    count: u32,
}

impl StaticMesh {
    fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        label: &str,
        vertices: &[MeshVertex],
    ) -> Self {
        let bytes: &[u8] = bytemuck::cast_slice(vertices);
        let buffer = vertex_buffer(device, label, (bytes.len() as u64).max(64));
        queue.write_buffer(&buffer, 0, bytes);
        Self {
            buffer,
            count: u32::try_from(vertices.len()).unwrap_or(0),
        }
    }
}

/// GPU resources of the scene, one set per render state.
#[derive(Debug)]
pub struct SceneResources {
    mesh_pipeline: wgpu::RenderPipeline,
    ensemble_pipeline: wgpu::RenderPipeline,
    ribbon_pipeline: wgpu::RenderPipeline,
    grid_pipeline: wgpu::RenderPipeline,
    backdrop_pipeline: wgpu::RenderPipeline,
    /// One view's uniforms each (the main view, the inset).
    views: Vec<UniformSlot>,
    instances: wgpu::Buffer,
    quad: StaticMesh,
    ghost_quad: StaticMesh,
    ghost: bool,
    ensemble_body: StaticMesh,
    /// [`EnsembleInstance`]s; `count` of them drawn.
    ensemble: DynamicBuffer,
    opaque: DynamicBuffer,
    translucent: DynamicBuffer,
    path: DynamicBuffer,
    wind: DynamicBuffer,
    trails: [SegmentRing; 2],
    held: SharedHeld,
}

impl SceneResources {
    /// Build pipelines and buffers (the quadrotor meshes included) and store them in the
    /// renderer's callback resources; the returned handle tells the app what the GPU holds.
    ///
    /// `depth_format` must be the format of the depth attachment egui's render pass has
    /// (`Some(DEPTH_FORMAT)` with `depth_buffer: 24` in the options), or `None` without one.
    pub fn install(
        render_state: &egui_wgpu::RenderState,
        depth_format: Option<wgpu::TextureFormat>,
    ) -> SharedHeld {
        let device = &render_state.device;
        let queue = &render_state.queue;
        let uniform_bytes = size_of::<Uniforms>() as u64;
        let bind_group_layout = uniform_layout(
            device,
            "rotorpath scene bind group layout",
            wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
            uniform_bytes,
        );
        let views = (0..VIEWS)
            .map(|_| {
                UniformSlot::new(
                    device,
                    &bind_group_layout,
                    "rotorpath scene uniforms",
                    uniform_bytes,
                )
            })
            .collect();
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("rotorpath scene pipeline layout"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let mesh_shader = shader(device, "rotorpath mesh.wgsl", gpu::MESH_WGSL);
        let ensemble_shader = shader(device, "rotorpath ensemble.wgsl", gpu::ENSEMBLE_WGSL);
        let ribbon_shader = shader(device, "rotorpath ribbon.wgsl", gpu::RIBBON_WGSL);
        let grid_shader = shader(device, "rotorpath grid.wgsl", gpu::GRID_WGSL);
        let backdrop_shader = shader(device, "rotorpath backdrop.wgsl", gpu::BACKDROP_WGSL);
        let mesh_attributes =
            wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
        let instance_attributes = wgpu::vertex_attr_array![
            3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4
        ];
        let segment_attributes = wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32, 2 => Float32x3, 3 => Float32x4
        ];
        // `pad` (bytes 28..32 of a Segment) is skipped by the attribute offsets.
        let segment_attributes = [
            segment_attributes[0],
            segment_attributes[1],
            wgpu::VertexAttribute {
                offset: 16,
                ..segment_attributes[2]
            },
            wgpu::VertexAttribute {
                offset: 32,
                ..segment_attributes[3]
            },
        ];
        let mesh_buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &mesh_attributes,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<Instance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &instance_attributes,
            }),
        ];
        let ensemble_buffers = [
            mesh_buffers[0].clone(),
            Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<EnsembleInstance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &ENSEMBLE_INSTANCE_ATTRIBUTES,
            }),
        ];
        let segment_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<Segment>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &segment_attributes,
        })];
        let format = render_state.target_format;
        let depth_test = wgpu::CompareFunction::LessEqual;
        let make = |label, shader, buffers, depth_compare| {
            let spec = PipelineSpec {
                label,
                shader,
                buffers,
                depth_compare,
                depth_write: true,
                blend: wgpu::BlendState::ALPHA_BLENDING,
            };
            pipeline(device, &layout, &spec, format, depth_format)
        };
        let mesh_pipeline = make(
            "rotorpath mesh pipeline",
            &mesh_shader,
            &mesh_buffers,
            depth_test,
        );
        let ensemble_pipeline = make(
            "rotorpath ensemble pipeline",
            &ensemble_shader,
            &ensemble_buffers,
            depth_test,
        );
        let ribbon_pipeline = make(
            "rotorpath ribbon pipeline",
            &ribbon_shader,
            &segment_buffers,
            depth_test,
        );
        let grid_pipeline = make("rotorpath grid pipeline", &grid_shader, &[], depth_test);
        let backdrop_pipeline = make(
            "rotorpath backdrop pipeline",
            &backdrop_shader,
            &[],
            wgpu::CompareFunction::Always,
        );
        let quad = quadrotor_body(&QuadColors::MAIN);
        let ghost = quadrotor_body(&QuadColors::ghost(colors::COMPARE));
        let ensemble = ensemble_body();
        let instance_bytes = (INSTANCE_SLOTS * size_of::<Instance>()) as u64;
        let held = SharedHeld::default();
        let resources = Self {
            mesh_pipeline,
            ensemble_pipeline,
            ribbon_pipeline,
            grid_pipeline,
            backdrop_pipeline,
            views,
            instances: vertex_buffer(device, "rotorpath model matrices", instance_bytes),
            quad: StaticMesh::new(device, queue, "rotorpath quadrotor", &quad.triangles),
            ghost_quad: StaticMesh::new(device, queue, "rotorpath ghost", &ghost.translucent),
            ghost: false,
            ensemble_body: StaticMesh::new(
                device,
                queue,
                "rotorpath ensemble body",
                &ensemble.triangles,
            ),
            ensemble: DynamicBuffer::new(
                device,
                "rotorpath ensemble instances",
                (ENSEMBLE_INITIAL_CAPACITY * size_of::<EnsembleInstance>()) as u64,
            ),
            opaque: DynamicBuffer::new(device, "rotorpath markers", 1 << 14),
            translucent: DynamicBuffer::new(device, "rotorpath translucent markers", 1 << 12),
            path: DynamicBuffer::new(device, "rotorpath path", 1 << 16),
            wind: DynamicBuffer::new(device, "rotorpath wind arrow", 1 << 13),
            trails: [
                SegmentRing::new(device, "rotorpath trail", TRAIL_CAPACITY),
                SegmentRing::new(device, "rotorpath comparison trail", TRAIL_CAPACITY),
            ],
            held: Arc::clone(&held),
        };
        render_state
            .renderer
            .write()
            .callback_resources
            .insert(resources);
        held
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, frame: &FrameUpload) {
        queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(&frame.instances));
        self.ghost = frame.ghost;
        let g = &frame.geometry;
        self.opaque.upload(
            device,
            queue,
            bytemuck::cast_slice(&g.triangles),
            g.triangles.len(),
        );
        self.translucent.upload(
            device,
            queue,
            bytemuck::cast_slice(&g.translucent),
            g.translucent.len(),
        );
        let mut held = self.held.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some((version, segments)) = &frame.path {
            self.path.upload(
                device,
                queue,
                bytemuck::cast_slice(&corners(segments)),
                segments.len() * CORNERS,
            );
            held.path_version = *version;
        }
        if let Some(instances) = &frame.ensemble {
            self.ensemble.upload(
                device,
                queue,
                bytemuck::cast_slice(instances),
                instances.len(),
            );
            held.ensemble_instances = instances.len();
        }
        if let Some((version, vertices)) = &frame.wind {
            self.wind.upload(
                device,
                queue,
                bytemuck::cast_slice(vertices),
                vertices.len(),
            );
            held.wind_version = *version;
        }
        for ((ring, held), update) in self
            .trails
            .iter_mut()
            .zip(held.trails.iter_mut())
            .zip(&frame.trails)
        {
            let Some(u) = update else { continue };
            if u.reset {
                ring.reset();
            } else if held.generation != u.generation || held.pushed != u.base_pushed {
                // Made for another state of the ring: the next frame sends the right one.
                continue;
            }
            ring.append(queue, &u.segments);
            *held = RingHeld {
                generation: u.generation,
                pushed: u.pushed,
                last: u.last,
            };
        }
    }
}

/// One view of one frame: what `prepare` uploads and `paint` draws.
#[derive(Debug)]
pub struct SceneCallback {
    /// 0: the main view; 1: the close-up inset. Each is drawn over its own backdrop.
    pub view: usize,
    /// Camera, light, grid.
    pub uniforms: Uniforms,
    /// The frame's uploads (the main view's callback carries them; the inset draws the same
    /// buffers with its own camera).
    pub upload: Option<FrameUpload>,
}

static MISSING_LOGGED: AtomicBool = AtomicBool::new(false);

fn log_missing_once() {
    log_once(
        &MISSING_LOGGED,
        "rotorpath: scene resources missing; the 3D view stays empty",
    );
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
        let Some(view) = res.views.get(self.view) else {
            return Vec::new();
        };
        queue.write_buffer(&view.buffer, 0, bytemuck::bytes_of(&self.uniforms));
        if let Some(frame) = &self.upload {
            res.upload(device, queue, frame);
        }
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
        let Some(view) = res.views.get(self.view) else {
            return;
        };
        render_pass.set_bind_group(0, &view.bind_group, &[]);
        // The view's background (and, for the inset, an empty depth buffer in its rectangle).
        render_pass.set_pipeline(&res.backdrop_pipeline);
        render_pass.draw(0..3, 0..1);
        render_pass.set_pipeline(&res.grid_pipeline);
        render_pass.draw(0..6, 0..1);

        render_pass.set_pipeline(&res.ribbon_pipeline);
        let path_vertices = res.path.count;
        if path_vertices > 0 {
            render_pass.set_vertex_buffer(0, res.path.buffer.slice(..));
            render_pass.draw(0..path_vertices, 0..1);
        }
        for ring in &res.trails {
            if ring.filled > 0 {
                render_pass.set_vertex_buffer(0, ring.buffer.slice(..));
                let vertices = u32::try_from(ring.filled * CORNERS).unwrap_or(0);
                render_pass.draw(0..vertices, 0..1);
            }
        }

        // Opaque meshes, the ensemble, then the translucent ones over them (mesh.rs).
        render_pass.set_pipeline(&res.mesh_pipeline);
        res.draw_meshes(
            render_pass,
            &[
                (&res.opaque.buffer, res.opaque.count, INSTANCE_IDENTITY),
                (&res.quad.buffer, res.quad.count, INSTANCE_VEHICLE),
                (&res.wind.buffer, res.wind.count, INSTANCE_WIND),
            ],
        );
        if res.draw_ensemble(render_pass) {
            render_pass.set_pipeline(&res.mesh_pipeline);
        }
        res.draw_meshes(
            render_pass,
            &[
                (
                    &res.translucent.buffer,
                    res.translucent.count,
                    INSTANCE_IDENTITY,
                ),
                (
                    &res.ghost_quad.buffer,
                    if res.ghost { res.ghost_quad.count } else { 0 },
                    INSTANCE_GHOST,
                ),
            ],
        );
    }
}

impl SceneResources {
    /// Draw each `(vertices, count, model-matrix slot)` batch with the mesh pipeline (set by
    /// the caller). A batch's model matrix is its slot of the instance buffer, bound at that
    /// offset (WebGL2 has no base instance).
    fn draw_meshes(
        &self,
        render_pass: &mut wgpu::RenderPass<'static>,
        batches: &[(&wgpu::Buffer, u32, usize)],
    ) {
        for &(buffer, count, slot) in batches {
            if count > 0 {
                let matrix = (slot * size_of::<Instance>()) as u64;
                render_pass.set_vertex_buffer(0, buffer.slice(..));
                render_pass.set_vertex_buffer(1, self.instances.slice(matrix..));
                render_pass.draw(0..count, 0..1);
            }
        }
    }

    /// Every ensemble instance in one instanced draw of the ensemble body, with the ensemble
    /// pipeline (the instance buffer bound at offset 0: WebGL2 has no base instance). `true`
    /// when it drew, and so changed the pipeline.
    fn draw_ensemble(&self, render_pass: &mut wgpu::RenderPass<'static>) -> bool {
        let (vertices, instances) = (self.ensemble_body.count, self.ensemble.count);
        if vertices == 0 || instances == 0 {
            return false;
        }
        render_pass.set_pipeline(&self.ensemble_pipeline);
        render_pass.set_vertex_buffer(0, self.ensemble_body.buffer.slice(..));
        render_pass.set_vertex_buffer(1, self.ensemble.buffer.slice(..));
        render_pass.draw(0..vertices, 0..instances);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use rotorpath_core::{Scenario, Simulation};

    /// A ring of `capacity` slots fed by `ring_writes`, on the CPU: slot → segment number.
    fn feed(capacity: usize, appends: &[usize]) -> (Vec<Option<usize>>, usize) {
        let (mut slots, mut head, mut next) = (vec![None; capacity], 0, 0);
        for &n in appends {
            let batch: Vec<usize> = (next..next + n).collect();
            next += n;
            let writes = ring_writes(head, capacity, n);
            for w in &writes {
                for (k, i) in w.segments.clone().enumerate() {
                    slots[w.slot + k] = Some(batch[i]);
                }
            }
            head = writes[1].next_head;
        }
        (slots, head)
    }

    #[test]
    fn the_ring_keeps_the_newest_segments_across_the_wrap() {
        let (slots, head) = feed(5, &[3, 4]);
        // Segments 0..7 into 5 slots: 5, 6 overwrote 0, 1.
        assert_eq!(
            slots,
            [Some(5), Some(6), Some(2), Some(3), Some(4)],
            "head {head}"
        );
        assert_eq!(head, 2);
        // More than the ring holds in one go: only the newest five land.
        let (slots, head) = feed(5, &[2, 12]);
        let mut held: Vec<usize> = slots.into_iter().flatten().collect();
        held.sort_unstable();
        assert_eq!(held, [9, 10, 11, 12, 13], "head {head}");
    }

    fn telemetry(n: usize) -> Telemetry {
        let mut sim = Simulation::new(&Scenario::paper()).expect("paper scenario");
        let mut t = Telemetry::new(50);
        t.push(sim.sample());
        while t.pushed() < n as u64 {
            sim.step_sampled(|s| t.push(*s));
        }
        t
    }

    fn apply(held: &mut RingHeld, u: &TrailUpdate) {
        *held = RingHeld {
            generation: u.generation,
            pushed: u.pushed,
            last: u.last,
        };
    }

    fn to_render(s: &rotorpath_core::Sample) -> Vec3 {
        super::super::camera::render_from_ned(s.position_world)
    }

    #[test]
    fn a_trail_gets_its_history_once_then_only_the_new_segments() {
        let mut t = telemetry(10);
        let mut held = RingHeld::default();
        let first = trail_update(&held, Some(&t), 2.0, colors::TRAIL, to_render).expect("new");
        assert!(first.reset, "a new flight starts the ring over");
        assert_eq!(first.segments.len(), 9, "10 samples make 9 segments");
        apply(&mut held, &first);
        assert_eq!(
            trail_update(&held, Some(&t), 2.0, colors::TRAIL, to_render),
            None,
            "nothing new, nothing sent"
        );
        let sim = Simulation::new(&Scenario::paper()).expect("paper");
        for _ in 0..3 {
            t.push(sim.sample());
        }
        let more = trail_update(&held, Some(&t), 2.0, colors::TRAIL, to_render).expect("more");
        assert!(
            !more.reset && more.segments.len() == 3,
            "reset {}, {} segments",
            more.reset,
            more.segments.len()
        );
        assert_eq!(
            more.segments[0].a,
            first.last.expect("last point").to_array(),
            "the new segments continue from the last point held"
        );
        assert_eq!(more.base_pushed, 10);
        apply(&mut held, &more);

        t.clear();
        t.push(sim.sample());
        let restart = trail_update(&held, Some(&t), 2.0, colors::TRAIL, to_render).expect("clear");
        assert!(
            restart.reset && restart.segments.is_empty(),
            "reset {}, {} segments",
            restart.reset,
            restart.segments.len()
        );
        apply(&mut held, &restart);

        let gone = trail_update(&held, None, 2.0, colors::TRAIL, to_render).expect("gone");
        assert!(gone.reset && gone.generation == 0 && gone.segments.is_empty());
        apply(&mut held, &gone);
        assert_eq!(
            trail_update(&held, None, 2.0, colors::TRAIL, to_render),
            None
        );
    }

    #[test]
    fn more_new_samples_than_the_history_holds_start_the_ring_over() {
        let t = telemetry(120);
        assert_eq!((t.len(), t.pushed()), (50, 120));
        // The ring last saw this flight 60 samples ago: those points are gone from the history.
        let held = RingHeld {
            generation: t.generation(),
            pushed: t.pushed() - 60,
            last: Some(Vec3::ZERO),
        };
        let u = trail_update(&held, Some(&t), 2.0, colors::TRAIL, to_render).expect("update");
        assert!(
            u.reset,
            "a chord across the lost samples would be drawn otherwise"
        );
        assert_eq!(u.segments.len(), 49);
    }
}
