//! One frame of the 3D view, on the CPU side: what changed since the GPU last heard of it
//! ([`FrameUpload`]), the two views' uniforms, and the close-up inset's camera.
//!
//! Per frame this costs three model matrices, a few hundred marker vertices and the trails'
//! new segments (a handful at 100 Hz telemetry); the path is sampled again only when the
//! reference nears the end of the sampled window or the path changes ([`PathCache`]).

use std::sync::Arc;

use glam::{Mat3, Vec3};
use rotorpath_core::PathSpec;

use super::camera::{OrbitCamera, render_from_ned};
use super::mesh::{self, Geometry, colors, quad_instance};
use super::scene::{
    FrameUpload, INSTANCE_GHOST, INSTANCE_SLOTS, INSTANCE_VEHICLE, SharedHeld, held, trail_update,
};
use super::uniforms::{Instance, Segment, Uniforms};
use crate::flight::Flight;

/// Width of the path's ribbon, pixels.
pub const PATH_WIDTH_PX: f32 = 2.5;
/// Width of the trails' ribbons, pixels.
pub const TRAIL_WIDTH_PX: f32 = 2.0;
/// The main view's background.
pub const BACKGROUND: egui::Color32 = egui::Color32::from_rgb(14, 16, 20);
/// The inset's background.
pub const INSET_BACKGROUND: egui::Color32 = egui::Color32::from_rgb(26, 30, 38);
/// The inset's camera distance, in arms × model scale: the whole quadrotor and its body axes
/// fill about two thirds of the inset's height.
pub const INSET_DISTANCE_ARMS: f32 = 5.5;

/// The path's sampled window and its segments.
#[derive(Debug, Default)]
pub struct PathCache {
    spec: Option<PathSpec>,
    /// γ the window was sampled around, and its ends.
    anchor: f64,
    lo: f64,
    hi: f64,
    /// Bumped at every resampling; the GPU's copy is [`super::scene::GpuHeld::path_version`].
    version: u64,
    segments: Arc<Vec<Segment>>,
    /// Lowest point of the sampled path, render y (m).
    min_y: f32,
}

impl PathCache {
    /// Resample if `spec` is another path or `gamma` has moved past half the window on
    /// either side of the anchor; `true` when it did.
    pub fn update(&mut self, spec: &PathSpec, position: impl Fn(f64) -> Vec3, gamma: f64) -> bool {
        let inside =
            gamma >= 0.5 * (self.anchor + self.lo) && gamma <= 0.5 * (self.anchor + self.hi);
        if self.spec.as_ref() == Some(spec) && inside {
            return false;
        }
        let (points, lo, hi) = path_polyline(&position, gamma);
        let mut segments = Vec::with_capacity(points.len());
        mesh::push_polyline(&mut segments, &points, PATH_WIDTH_PX, colors::PATH);
        self.min_y = points.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
        self.spec = Some(spec.clone());
        self.anchor = gamma;
        self.lo = lo;
        self.hi = hi;
        self.version += 1;
        self.segments = Arc::new(segments);
        true
    }

    /// The version of the segments held here.
    #[must_use]
    pub fn version(&self) -> u64 {
        self.version
    }
}

/// The lowest render y of a telemetry, kept up to date from its new samples only.
#[derive(Debug, Default)]
struct LowWater {
    generation: u64,
    pushed: u64,
    min_y: f32,
}

impl LowWater {
    fn update(&mut self, t: &crate::telemetry::Telemetry) -> f32 {
        let fresh = t.generation() != self.generation || t.pushed() < self.pushed;
        let new = if fresh {
            self.min_y = f32::INFINITY;
            t.len()
        } else {
            usize::try_from(t.pushed() - self.pushed).unwrap_or(usize::MAX)
        };
        for s in t.newest(new) {
            self.min_y = self.min_y.min(render_from_ned(s.position_world).y);
        }
        self.generation = t.generation();
        self.pushed = t.pushed();
        self.min_y
    }
}

/// The app's side of the 3D view: what it knows the GPU holds, and the caches.
#[derive(Debug)]
pub struct SceneState {
    held: SharedHeld,
    path: PathCache,
    low: [LowWater; 2],
}

/// The grid of one view: centre, height, cell and half extent (render space, m).
#[derive(Clone, Copy, Debug)]
pub struct Grid {
    /// Centre (x, z used; snapped to the cell).
    pub center: Vec3,
    /// Height (render y) of the ground plane.
    pub height: f32,
    /// Cell size.
    pub cell: f32,
}

impl Grid {
    /// Cells each side of the centre.
    pub const HALF_CELLS: f32 = 24.0;

    /// A grid for a camera `distance` away, around `center`.
    #[must_use]
    pub fn around(center: Vec3, height: f32, distance: f32) -> Self {
        let span = distance.max(10.0);
        let cell = if span > 150.0 {
            20.0
        } else if span > 40.0 {
            5.0
        } else {
            1.0
        };
        Self {
            center,
            height,
            cell,
        }
    }
}

/// The uniforms of a view of `camera` in a viewport of `size` points × `pixels_per_point`.
#[must_use]
pub fn uniforms(
    camera: &OrbitCamera,
    size: egui::Vec2,
    pixels_per_point: f32,
    grid: &Grid,
    backdrop: egui::Color32,
) -> Uniforms {
    let clip_from_world = camera.clip_from_world(size.x / size.y);
    let light = Vec3::new(0.4, 1.0, 0.3).normalize();
    let eye = camera.eye();
    let k = camera.metres_per_px_per_metre(size.y * pixels_per_point.max(0.1));
    let cell = grid.cell;
    let (cx, cz) = (
        (grid.center.x / cell).round() * cell,
        (grid.center.z / cell).round() * cell,
    );
    let height = if grid.height.is_finite() {
        grid.height
    } else {
        0.0
    };
    let rgba = egui::Rgba::from(backdrop);
    Uniforms {
        clip_from_world: clip_from_world.to_cols_array_2d(),
        light_dir: light.extend(0.0).into(),
        eye: [eye.x, eye.y, eye.z, k],
        grid: [cx, height, cz, cell],
        grid_extent: [cell * Grid::HALF_CELLS, 0.0, 0.0, 0.0],
        backdrop: [
            backdrop.r() as f32 / 255.0,
            backdrop.g() as f32 / 255.0,
            backdrop.b() as f32 / 255.0,
            rgba.a(),
        ],
    }
}

/// Body axes of a sample in render space.
fn world_from_body(r: glam::DMat3) -> Mat3 {
    Mat3::from_cols(
        render_from_ned(r.x_axis),
        render_from_ned(r.y_axis),
        render_from_ned(r.z_axis),
    )
}

/// The thrust's sign and size as the scene shows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThrustArrow {
    /// Applied thrust T, N (the force on the body is −T r3: T > 0 lifts along −body z).
    pub thrust: f64,
    /// Arrow direction in render space (unit, or zero when T is zero or not finite).
    pub direction: Vec3,
    /// Arrow length, m (|T| / (m g), at most 4, times half the model scale).
    pub length: f32,
}

impl ThrustArrow {
    /// The arrow of thrust `thrust` for a vehicle of `mass` kg with body axes `world_from_body`.
    #[must_use]
    pub fn new(thrust: f64, mass: f64, world_from_body: Mat3, model_scale: f32) -> Self {
        let weight = mass * 9.81;
        if !(thrust.is_finite() && weight > 0.0) || thrust == 0.0 {
            return Self {
                thrust,
                direction: Vec3::ZERO,
                length: 0.0,
            };
        }
        Self {
            thrust,
            direction: -world_from_body.z_axis * thrust.signum() as f32,
            length: (thrust.abs() / weight).min(4.0) as f32 * model_scale * 0.5,
        }
    }

    /// Red for T < 0, green otherwise.
    #[must_use]
    pub fn color(&self) -> mesh::Rgba {
        if self.thrust < 0.0 {
            colors::THRUST_NEGATIVE
        } else {
            colors::THRUST
        }
    }
}

impl SceneState {
    /// The app's side of the scene whose GPU side reports to `held`.
    #[must_use]
    pub fn new(held: SharedHeld) -> Self {
        Self {
            held,
            path: PathCache::default(),
            low: [LowWater::default(), LowWater::default()],
        }
    }

    /// The path's cache (tests read its version).
    #[must_use]
    pub fn path(&self) -> &PathCache {
        &self.path
    }

    /// What the GPU holds now.
    #[must_use]
    pub fn gpu(&self) -> super::scene::GpuHeld {
        held(&self.held)
    }

    /// The uploads of this frame and the height of the ground (render y).
    pub fn frame(&mut self, flight: &Flight, model_scale: f32) -> (FrameUpload, f32) {
        let gpu = held(&self.held);
        let sim = flight.sim();
        let s = sim.sample();
        let pos = render_from_ned(s.position_world);
        self.path.update(
            sim.controller().path(),
            |gamma| render_from_ned(sim.path_position(gamma)),
            s.gamma,
        );
        let path = (gpu.path_version != self.path.version)
            .then(|| (self.path.version, Arc::clone(&self.path.segments)));

        let to_render = |x: &rotorpath_core::Sample| render_from_ned(x.position_world);
        let second = flight
            .comparison()
            .and_then(crate::flight::Comparison::flight);
        let trails = [
            trail_update(
                &gpu.trails[0],
                Some(flight.telemetry()),
                TRAIL_WIDTH_PX,
                colors::TRAIL,
                to_render,
            ),
            trail_update(
                &gpu.trails[1],
                second.map(Flight::telemetry),
                TRAIL_WIDTH_PX,
                colors::COMPARE,
                to_render,
            ),
        ];
        let mut ground = self
            .path
            .min_y
            .min(pos.y)
            .min(self.low[0].update(flight.telemetry()));
        if let Some(f) = second {
            ground = ground.min(self.low[1].update(f.telemetry()));
        }

        let mut geometry = Geometry::default();
        let marker = 0.15 + 0.06 * model_scale;
        geometry.octahedron(render_from_ned(s.reference), marker, colors::REFERENCE);
        let body = world_from_body(s.world_from_body);
        let arm = sim.vehicle().arm as f32;
        let arrow = ThrustArrow::new(s.thrust, sim.vehicle().mass, body, model_scale);
        geometry.arrow(
            pos,
            arrow.direction * arrow.length,
            arm * model_scale * 0.05,
            arrow.color(),
        );
        let mut instances = [Instance::IDENTITY; INSTANCE_SLOTS];
        instances[INSTANCE_VEHICLE] = quad_instance(pos, body, arm, model_scale);
        if let Some(f) = second {
            let c = f.sim().sample();
            geometry.octahedron(
                render_from_ned(c.reference),
                marker * 0.7,
                mesh::with_alpha(colors::COMPARE, colors::GHOST_ALPHA),
            );
            instances[INSTANCE_GHOST] = quad_instance(
                render_from_ned(c.position_world),
                world_from_body(c.world_from_body),
                f.sim().vehicle().arm as f32,
                model_scale,
            );
        }
        let upload = FrameUpload {
            instances,
            ghost: second.is_some(),
            geometry,
            path,
            trails,
        };
        (upload, ground - 1.0)
    }
}

/// The close-up camera: looking at `target` from the main camera's direction, close enough
/// that a quadrotor of arm `arm` × `model_scale` fills the view.
#[must_use]
pub fn inset_camera(main: &OrbitCamera, target: Vec3, arm: f32, model_scale: f32) -> OrbitCamera {
    let distance = (arm * model_scale * INSET_DISTANCE_ARMS).clamp(0.5, 200.0);
    OrbitCamera {
        target: if target.is_finite() {
            target
        } else {
            Vec3::ZERO
        },
        distance,
        ..*main
    }
}

/// Sample `path` from up to 60 m of length behind `gamma` to up to 220 m ahead of it (at most
/// 300 and 1000 points), with points 0.25–1 m apart: the γ step halves where a step covers
/// more than 1 m and doubles where it covers less than 0.25 m. Returns the points and the γ
/// of the first and the last.
fn path_polyline(path: impl Fn(f64) -> Vec3, gamma: f64) -> (Vec<Vec3>, f64, f64) {
    const STEP_M: f32 = 0.5;
    let walk = |direction: f64, max_len: f32, max_points: usize| {
        let mut out = Vec::new();
        let (mut g, mut dg) = (gamma, 0.05 * direction);
        let mut prev = path(g);
        let mut len = 0.0;
        out.push(prev);
        while out.len() < max_points && len < max_len {
            let next = path(g + dg);
            let d = (next - prev).length();
            if !d.is_finite() {
                break;
            }
            if d > STEP_M * 2.0 && dg.abs() > 1e-6 {
                dg *= 0.5;
                continue;
            }
            g += dg;
            len += d;
            out.push(next);
            prev = next;
            if d < STEP_M * 0.5 && dg.abs() < 1e3 {
                dg *= 2.0;
            }
        }
        (out, g)
    };
    let (mut back, lo) = walk(-1.0, 60.0, 300);
    back.reverse();
    back.pop();
    let (ahead, hi) = walk(1.0, 220.0, 1000);
    back.extend(ahead);
    (back, lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn paper(gamma: f64) -> Vec3 {
        render_from_ned(PathSpec::Paper.position(gamma))
    }

    use rotorpath_core::path::Path as _;

    #[test]
    fn the_path_is_resampled_only_when_it_changes_or_the_reference_nears_the_window_end() {
        let mut cache = PathCache::default();
        assert!(
            cache.update(&PathSpec::Paper, paper, 1.0),
            "first frame samples"
        );
        let v = cache.version();
        let (lo, hi) = (cache.lo, cache.hi);
        assert!(lo < 1.0 && hi > 1.0, "window [{lo}, {hi}] around γ = 1");
        for k in 0..100 {
            let gamma = 1.0 + f64::from(k) * 0.05;
            assert!(
                !cache.update(&PathSpec::Paper, paper, gamma),
                "resampled at γ = {gamma} inside [{lo}, {hi}]"
            );
        }
        assert_eq!(cache.version(), v);
        let far = 0.5 * (1.0 + hi) + 0.1;
        assert!(
            cache.update(&PathSpec::Paper, paper, far),
            "γ = {far} nears the end"
        );
        let circle = PathSpec::Circle {
            center: [0.0, 0.0, -10.0],
            radius: 10.0,
        };
        let circle_at = |g: f64| render_from_ned(circle.position(g));
        assert!(cache.update(&circle, circle_at, far), "another path");
        assert_eq!(cache.version(), v + 2);
    }

    #[test]
    fn the_inset_looks_at_the_vehicle_from_the_main_cameras_side() {
        let main = OrbitCamera::default();
        let target = Vec3::new(5.0, 10.0, -3.0);
        let cam = inset_camera(&main, target, 0.3, 4.0);
        assert_eq!(cam.target, target);
        assert!((cam.distance - 0.3 * 4.0 * INSET_DISTANCE_ARMS).abs() < 1e-5);
        assert_eq!((cam.yaw, cam.pitch), (main.yaw, main.pitch));
        let lost = inset_camera(&main, Vec3::NAN, 0.3, 4.0);
        assert_eq!(lost.target, Vec3::ZERO);
    }

    #[test]
    fn negative_thrust_points_the_arrow_along_body_z_in_red() {
        let body = Mat3::IDENTITY;
        let neg = ThrustArrow::new(-37.0, 4.76, body, 4.0);
        let pos = ThrustArrow::new(39.0, 4.76, body, 4.0);
        assert_eq!(neg.direction, body.z_axis, "T < 0 pushes toward the belly");
        assert_eq!(pos.direction, -body.z_axis, "T > 0 lifts");
        assert_eq!(neg.color(), colors::THRUST_NEGATIVE);
        assert_eq!(pos.color(), colors::THRUST);
        assert!(neg.length > 0.0 && pos.length > neg.length);
        let none = ThrustArrow::new(f64::NAN, 4.76, body, 4.0);
        assert_eq!((none.direction, none.length), (Vec3::ZERO, 0.0));
    }
}
