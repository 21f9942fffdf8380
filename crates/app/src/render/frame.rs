//! One frame of the 3D view, on the CPU side: what changed since the GPU last heard of it
//! ([`FrameUpload`]), the two views' uniforms, and the close-up inset's camera.
//!
//! Per frame this costs three model matrices, a few hundred marker vertices and the trails'
//! new segments (a handful at 100 Hz telemetry), plus, while an ensemble shows, its instances
//! (80 bytes a vehicle, [`super::ensemble`]); the path is sampled again only when the
//! reference nears the end of the sampled window or the path changes ([`PathCache`]).

use std::sync::Arc;

use glam::{DVec3, Mat3, Vec3};
use rotorpath_core::PathSpec;

use super::camera::{OrbitCamera, render_from_ned, world_from_body};
use super::ensemble::{EnsembleVehicle, ensemble_instances};
use super::mesh::{self, Geometry, colors, quad_instance};
use super::scene::{
    FrameUpload, INSTANCE_GHOST, INSTANCE_SLOTS, INSTANCE_VEHICLE, INSTANCE_WIND, SharedHeld, held,
    trail_update,
};
use super::uniforms::{Instance, MeshVertex, Segment, Uniforms};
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
    wind: WindCache,
    low: [LowWater; 2],
}

/// The floor under the scene: the scenario's ground (`environment.ground_altitude`), drawn as
/// an opaque plane under its grid, or, without one, a grid below everything flown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Floor {
    /// Render y of the floor, m (render y is altitude, −z of NED).
    pub height: f32,
    /// The scenario's ground: drawn as a plane (else only grid lines).
    pub ground: bool,
}

impl Floor {
    /// The scenario's ground at `ground_altitude` (m, altitude = −z) when it has one, else a
    /// grid 1 m below `lowest_y` (the lowest render y of the path and the flights).
    #[must_use]
    pub fn new(ground_altitude: Option<f64>, lowest_y: f32) -> Self {
        match ground_altitude.filter(|g| g.is_finite()) {
            // Altitude is −z in NED; render y is −z too (camera::render_from_ned).
            Some(g) => Self {
                height: render_from_ned(DVec3::new(0.0, 0.0, -g)).y,
                ground: true,
            },
            None => Self {
                height: lowest_y - 1.0,
                ground: false,
            },
        }
    }
}

/// The arrow of the wind's constant part (`environment.wind`): it points downwind and ends
/// just upwind of the vehicle, the air blowing onto it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindArrow {
    /// The wind's speed, m/s (‖wind‖, vertical part included).
    pub speed_mps: f64,
    /// Unit direction the air moves, render space.
    pub direction: Vec3,
    /// Length, m: 0.25 m per m/s times the model scale (at most 20 m/s of it).
    pub length: f32,
}

impl WindArrow {
    /// Metres of arrow per m/s of wind at model scale 1.
    pub const METRES_PER_MPS: f32 = 0.25;
    /// Winds above this (m/s) draw as long as this one.
    pub const MAX_MPS: f64 = 20.0;

    /// The arrow of `wind` (m/s, NED) at `model_scale`, or `None` without wind (or with a
    /// non-finite one).
    #[must_use]
    pub fn new(wind: DVec3, model_scale: f32) -> Option<Self> {
        let speed = wind.length();
        if !(speed.is_finite() && speed > 1e-9) {
            return None;
        }
        Some(Self {
            speed_mps: speed,
            direction: render_from_ned(wind / speed).normalize_or_zero(),
            length: speed.min(Self::MAX_MPS) as f32 * Self::METRES_PER_MPS * model_scale,
        })
    }

    /// The arrow's tail for a vehicle at `position` (render space) whose rotors reach `reach`
    /// m from its centre: a length and a gap upwind.
    #[must_use]
    pub fn tail(&self, position: Vec3, reach: f32) -> Vec3 {
        position - self.direction * (self.length + reach)
    }

    /// The arrow as triangles from the origin (placed by a translation to [`Self::tail`]),
    /// its shaft `radius` m thick.
    #[must_use]
    pub fn mesh(&self, radius: f32) -> Vec<MeshVertex> {
        let mut g = Geometry::default();
        g.arrow(
            Vec3::ZERO,
            self.direction * self.length,
            radius,
            colors::WIND,
        );
        g.triangles
    }
}

/// The wind arrow's mesh, rebuilt only when the wind, the model scale or the arm change.
#[derive(Debug, Default)]
struct WindCache {
    key: Option<([f64; 3], f32, f32)>,
    arrow: Option<WindArrow>,
    /// Bumped at every rebuild; the GPU's copy is [`super::scene::GpuHeld::wind_version`].
    version: u64,
    vertices: Arc<Vec<MeshVertex>>,
}

impl WindCache {
    /// Rebuild for `wind` (NED, m/s) if it, `model_scale` or `arm` changed; `true` when it did.
    fn update(&mut self, wind: DVec3, model_scale: f32, arm: f32) -> bool {
        let key = (wind.to_array(), model_scale, arm);
        if self.key == Some(key) {
            return false;
        }
        self.key = Some(key);
        self.arrow = WindArrow::new(wind, model_scale);
        self.vertices = Arc::new(
            self.arrow
                .map(|a| a.mesh(arm * model_scale * 0.05))
                .unwrap_or_default(),
        );
        self.version += 1;
        true
    }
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
    /// Fill the plane (the scenario's ground) instead of drawing lines only.
    pub ground: bool,
}

impl Grid {
    /// Cells each side of the centre.
    pub const HALF_CELLS: f32 = 24.0;

    /// A grid on `floor` for a camera `distance` away, around `center`.
    #[must_use]
    pub fn around(center: Vec3, floor: Floor, distance: f32) -> Self {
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
            height: floor.height,
            cell,
            ground: floor.ground,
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
        grid_extent: [
            cell * Grid::HALF_CELLS,
            if grid.ground { 1.0 } else { 0.0 },
            0.0,
            0.0,
        ],
        backdrop: [
            backdrop.r() as f32 / 255.0,
            backdrop.g() as f32 / 255.0,
            backdrop.b() as f32 / 255.0,
            rgba.a(),
        ],
    }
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
            wind: WindCache::default(),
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

    /// The wind arrow drawn now (`None` without wind), and its mesh's version.
    #[must_use]
    pub fn wind(&self) -> (Option<WindArrow>, u64) {
        (self.wind.arrow, self.wind.version)
    }

    /// The uploads of this frame and the floor under the scene.
    ///
    /// `ensemble`: the vehicles to draw besides `flight`'s (each with the arm of `flight`'s
    /// vehicle × `model_scale`), sent every frame they are given (they move every frame);
    /// `None` when no ensemble shows: the GPU's instances are emptied once, then nothing is
    /// sent.
    pub fn frame(
        &mut self,
        flight: &Flight,
        model_scale: f32,
        ensemble: Option<&[EnsembleVehicle]>,
    ) -> (FrameUpload, Floor) {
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
        let mut lowest = self
            .path
            .min_y
            .min(pos.y)
            .min(self.low[0].update(flight.telemetry()));
        if let Some(f) = second {
            lowest = lowest.min(self.low[1].update(f.telemetry()));
        }
        let spec = sim
            .environment()
            .map(rotorpath_core::environment::Environment::spec);
        let floor = Floor::new(spec.and_then(|e| e.ground_altitude), lowest);
        let arm = sim.vehicle().arm as f32;
        let wind = spec.map_or(DVec3::ZERO, |e| DVec3::from_array(e.wind));
        self.wind.update(wind, model_scale, arm);
        let wind_mesh = (gpu.wind_version != self.wind.version)
            .then(|| (self.wind.version, Arc::clone(&self.wind.vertices)));

        let mut geometry = Geometry::default();
        let marker = 0.15 + 0.06 * model_scale;
        geometry.octahedron(render_from_ned(s.reference), marker, colors::REFERENCE);
        let body = world_from_body(s.world_from_body);
        let arrow = ThrustArrow::new(s.thrust, sim.vehicle().mass, body, model_scale);
        geometry.arrow(
            pos,
            arrow.direction * arrow.length,
            arm * model_scale * 0.05,
            arrow.color(),
        );
        let mut instances = [Instance::IDENTITY; INSTANCE_SLOTS];
        instances[INSTANCE_VEHICLE] = quad_instance(pos, body, arm, model_scale);
        if let Some(w) = self.wind.arrow {
            // The rotors reach about 1.4 arms from the centre.
            let tail = w.tail(pos, 1.5 * arm * model_scale);
            instances[INSTANCE_WIND] = Instance {
                world_from_model: glam::Mat4::from_translation(tail).to_cols_array_2d(),
            };
        }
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
        let ensemble = match ensemble {
            Some(vehicles) => Some(Arc::new(ensemble_instances(vehicles, arm, model_scale))),
            None => (gpu.ensemble_instances != 0).then(|| Arc::new(Vec::new())),
        };
        let upload = FrameUpload {
            instances,
            ghost: second.is_some(),
            geometry,
            path,
            wind: wind_mesh,
            trails,
            ensemble,
        };
        (upload, floor)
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

    fn flight(toml_tail: &str) -> Flight {
        let mut scenario = rotorpath_core::Scenario::paper();
        let text = format!(
            "{}\n{toml_tail}",
            scenario.to_toml_string().expect("paper as TOML")
        );
        scenario = rotorpath_core::Scenario::from_toml_str(&text).expect("scenario");
        Flight::new(scenario).expect("flight")
    }

    #[test]
    fn the_ground_plane_is_drawn_iff_the_scenario_has_a_ground_at_its_altitude() {
        // The paper's start is at z = −10 (altitude 10 m): a ground at altitude 6 is 4 m below.
        let with = flight("[environment]\nground_altitude = 6.0\n");
        let without = flight("");
        let mut scene = SceneState::new(SharedHeld::default());
        let (_, floor) = scene.frame(&with, 4.0, None);
        assert_eq!(
            floor,
            Floor {
                height: 6.0,
                ground: true
            },
            "altitude 6 m is render y = +6 (NED z = −6)"
        );
        let below = Floor::new(Some(-3.0), 0.0);
        assert_eq!(
            below.height, -3.0,
            "a ground below z = 0 is below the origin"
        );
        let grid = Grid::around(Vec3::ZERO, floor, 30.0);
        let u = uniforms(
            &OrbitCamera::default(),
            egui::vec2(800.0, 600.0),
            1.0,
            &grid,
            BACKGROUND,
        );
        assert_eq!((u.grid[1], u.grid_extent[1]), (6.0, 1.0), "filled at y = 6");

        let mut scene = SceneState::new(SharedHeld::default());
        let (_, floor) = scene.frame(&without, 4.0, None);
        assert!(!floor.ground, "no ground, no plane");
        let lowest = without.sim().sample().position_world.z;
        assert!(
            floor.height < (-lowest) as f32,
            "the grid lies below the start: {} vs altitude {}",
            floor.height,
            -lowest
        );
        let grid = Grid::around(Vec3::ZERO, floor, 30.0);
        let u = uniforms(
            &OrbitCamera::default(),
            egui::vec2(800.0, 600.0),
            1.0,
            &grid,
            BACKGROUND,
        );
        assert_eq!(u.grid_extent[1], 0.0, "lines only");
    }

    /// Given vehicles are sent every frame, as instances in order with the main vehicle's
    /// arm; without them the GPU's instances are emptied once, then nothing is sent.
    #[test]
    fn the_ensemble_is_sent_each_frame_it_shows_and_emptied_once_when_it_goes() {
        let f = flight("");
        let held = SharedHeld::default();
        let mut scene = SceneState::new(Arc::clone(&held));
        let (upload, _) = scene.frame(&f, 4.0, None);
        assert_eq!(upload.ensemble, None, "the GPU holds none at first");
        let vehicles: Vec<EnsembleVehicle> = (0..3u8)
            .map(|k| EnsembleVehicle {
                position_ned: [f32::from(k), 0.0, -10.0],
                world_from_body: [0.0, 0.0, 0.0, 1.0],
                color: [1.0, f32::from(k) / 2.0, 0.0, 1.0],
            })
            .collect();
        let arm = f.sim().vehicle().arm as f32;
        for _ in 0..2 {
            let (upload, _) = scene.frame(&f, 4.0, Some(&vehicles));
            let sent = upload.ensemble.expect("sent every frame it shows");
            assert_eq!(*sent, ensemble_instances(&vehicles, arm, 4.0));
            held.lock().expect("lock").ensemble_instances = sent.len();
        }
        let (upload, _) = scene.frame(&f, 4.0, None);
        let emptied = upload.ensemble.expect("the ensemble went: empty the GPU's");
        assert!(emptied.is_empty());
        held.lock().expect("lock").ensemble_instances = 0;
        let (upload, _) = scene.frame(&f, 4.0, None);
        assert_eq!(upload.ensemble, None, "emptied once only");
        let (upload, _) = scene.frame(&f, 4.0, Some(&[]));
        assert_eq!(
            upload.ensemble.as_deref(),
            Some(&Vec::new()),
            "an empty ensemble"
        );
    }

    #[test]
    fn the_wind_arrow_points_downwind_with_a_length_proportional_to_the_speed() {
        let wind = DVec3::new(3.0, -2.0, 0.0);
        let a = WindArrow::new(wind, 4.0).expect("wind");
        // NED (north, east, down) → render (x north, y up, z east).
        let expected = Vec3::new(3.0, 0.0, -2.0).normalize();
        assert!(
            (a.direction - expected).length() < 1e-6,
            "direction {:?}, expected {expected:?}",
            a.direction
        );
        assert!((a.speed_mps - 13f64.sqrt()).abs() < 1e-12);
        let metres = 13f32.sqrt() * WindArrow::METRES_PER_MPS * 4.0;
        assert!((a.length - metres).abs() < 1e-5, "length {}", a.length);
        let twice = WindArrow::new(wind * 2.0, 4.0).expect("wind");
        assert!((twice.length - 2.0 * a.length).abs() < 1e-5);
        let gale = WindArrow::new(DVec3::new(0.0, 90.0, 0.0), 1.0).expect("wind");
        assert_eq!(gale.length, 20.0 * WindArrow::METRES_PER_MPS, "capped");
        let up = WindArrow::new(DVec3::new(0.0, 0.0, -1.0), 1.0).expect("wind");
        assert_eq!(up.direction, Vec3::Y, "NED −z is up");
        assert_eq!(WindArrow::new(DVec3::ZERO, 4.0), None);
        assert_eq!(WindArrow::new(DVec3::splat(f64::NAN), 4.0), None);
        // The tip ends upwind of the vehicle, and the mesh spans exactly the arrow.
        let pos = Vec3::new(1.0, 10.0, -2.0);
        let tip = a.tail(pos, 1.8) + a.direction * a.length;
        assert!(
            (tip - (pos - a.direction * 1.8)).length() < 1e-5,
            "tip {tip:?}"
        );
        let mesh = a.mesh(0.06);
        let reach = mesh
            .iter()
            .map(|v| Vec3::from(v.position).dot(a.direction))
            .fold(f32::MIN, f32::max);
        assert!((reach - a.length).abs() < 1e-4, "mesh reaches {reach}");
        assert!(mesh.iter().all(|v| v.color == colors::WIND));
    }

    #[test]
    fn the_wind_arrow_is_uploaded_once_and_placed_by_its_model_matrix() {
        let f = flight("[environment]\nwind = [3.0, -2.0, 0.0]\ndrag = 0.4\n");
        let held = SharedHeld::default();
        let mut scene = SceneState::new(Arc::clone(&held));
        let (upload, _) = scene.frame(&f, 4.0, None);
        let (arrow, version) = scene.wind();
        let arrow = arrow.expect("an arrow with wind");
        let (sent, mesh) = upload.wind.expect("the first frame sends the mesh");
        assert_eq!(sent, version);
        assert!(!mesh.is_empty());
        let m = glam::Mat4::from_cols_array_2d(&upload.instances[INSTANCE_WIND].world_from_model);
        let pos = render_from_ned(f.sim().sample().position_world);
        let tail = arrow.tail(pos, 1.5 * f.sim().vehicle().arm as f32 * 4.0);
        assert!(
            (m.w_axis.truncate() - tail).length() < 1e-5,
            "model matrix {m:?} should translate to the tail {tail:?}"
        );
        held.lock().expect("lock").wind_version = sent;
        let (again, _) = scene.frame(&f, 4.0, None);
        assert!(again.wind.is_none(), "the GPU holds it: nothing sent");
        let (bigger, _) = scene.frame(&f, 6.0, None);
        let (v2, _) = bigger.wind.expect("a new model scale rebuilds it");
        assert_eq!(v2, version + 1);

        let calm = flight("");
        let (upload, _) = scene.frame(&calm, 6.0, None);
        let (_, empty) = upload.wind.expect("no wind: the arrow goes");
        assert!(empty.is_empty() && scene.wind().0.is_none());
    }
}
