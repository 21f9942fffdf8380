//! The ensemble through the real pipeline (egui_kittest on wgpu; llvmpipe/lavapipe without a
//! GPU): three vehicles in red, green and blue, drawn by the scene's one instanced draw in the
//! main view and in the inset, must show in their colours.
#![cfg(not(target_arch = "wasm32"))]

use std::sync::Arc;

use eframe::egui_wgpu;
use egui_kittest::Harness;
use glam::{Mat4, Vec3};
use rotorpath_app::render::camera::{OrbitCamera, render_from_ned};
use rotorpath_app::render::ensemble::{EnsembleVehicle, ensemble_instances, pick};
use rotorpath_app::render::frame::{self, Floor, Grid};
use rotorpath_app::render::mesh::Geometry;
use rotorpath_app::render::scene::{FrameUpload, INSTANCE_SLOTS, SceneCallback, SceneResources};
use rotorpath_app::render::uniforms::Instance;

const SIZE: egui::Vec2 = egui::vec2(640.0, 480.0);
/// The inset, top left: away from the main view's vehicles.
const INSET: egui::Rect = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(200.0, 170.0));
const ARM_M: f32 = 0.3;
const MODEL_SCALE: f32 = 4.0;

/// Red, green and blue vehicles 4 m apart (north of each other), 10 m up, level, the red
/// one yawed 90° (nose east).
fn vehicles() -> Vec<EnsembleVehicle> {
    let yaw = glam::Quat::from_rotation_z(std::f32::consts::FRAC_PI_2).to_array();
    [
        ([-4.0, 0.0, -10.0], yaw, [1.0, 0.0, 0.0, 1.0]),
        (
            [0.0, 0.0, -10.0],
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0, 1.0],
        ),
        (
            [4.0, 0.0, -10.0],
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0, 1.0],
        ),
    ]
    .map(|(position_ned, world_from_body, color)| EnsembleVehicle {
        position_ned,
        world_from_body,
        color,
    })
    .to_vec()
}

fn render(v: &EnsembleVehicle) -> Vec3 {
    render_from_ned(glam::DVec3::from_array(v.position_ned.map(f64::from)))
}

fn main_camera() -> OrbitCamera {
    OrbitCamera {
        target: render(&vehicles()[1]),
        distance: 18.0,
        ..OrbitCamera::default()
    }
}

/// A page of just the 3D view: the scene's callbacks, the ensemble uploaded every frame, no
/// other batch (the main vehicle's matrix is zero: drawn as nothing).
struct EnsembleView;

impl EnsembleView {
    fn callback(
        view: usize,
        camera: &OrbitCamera,
        size: egui::Vec2,
        upload: Option<FrameUpload>,
    ) -> SceneCallback {
        let floor = Floor {
            height: 0.0,
            ground: false,
        };
        let grid = Grid::around(camera.target, floor, camera.distance);
        SceneCallback {
            view,
            uniforms: frame::uniforms(camera, size, 1.0, &grid, frame::BACKGROUND),
            upload,
        }
    }
}

impl eframe::App for EnsembleView {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let mut instances = [Instance::IDENTITY; INSTANCE_SLOTS];
        instances[1..].fill(Instance {
            world_from_model: [[0.0; 4]; 4],
        });
        let upload = FrameUpload {
            instances,
            ghost: false,
            geometry: Geometry::default(),
            path: None,
            wind: None,
            trails: [None, None],
            ensemble: Some(Arc::new(ensemble_instances(
                &vehicles(),
                ARM_M,
                MODEL_SCALE,
            ))),
        };
        let rect = ui.max_rect();
        let main = main_camera();
        let painter = ui.painter();
        painter.add(egui_wgpu::Callback::new_paint_callback(
            rect,
            Self::callback(0, &main, rect.size(), Some(upload)),
        ));
        let close = frame::inset_camera(&main, render(&vehicles()[0]), ARM_M, MODEL_SCALE);
        painter.add(egui_wgpu::Callback::new_paint_callback(
            INSET,
            Self::callback(1, &close, INSET.size(), None),
        ));
    }
}

/// Pixels inside (or outside) `rect` whose colour is mostly channel `c`.
fn count(image: &image::RgbaImage, c: usize, rect: egui::Rect, inside: bool) -> usize {
    image
        .enumerate_pixels()
        .filter(|(x, y, p)| {
            let here = rect.contains(egui::pos2(*x as f32 + 0.5, *y as f32 + 0.5));
            let others = (0..3).filter(|&k| k != c).map(|k| p[k]).max().unwrap_or(0);
            here == inside && p[c] > 80 && others < 30
        })
        .count()
}

#[test]
fn three_vehicles_show_in_their_colours_in_both_views() {
    let mut h = Harness::builder()
        .with_size(SIZE)
        .with_pixels_per_point(1.0)
        .wgpu()
        .build_eframe(|cc| {
            let rs = cc.wgpu_render_state.as_ref().expect("kittest's wgpu");
            SceneResources::install(rs, None);
            EnsembleView
        });
    h.run_steps(2);
    let image = h.render().expect("kittest renders with wgpu");
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    image
        .save(dir.join("rotorpath-app-ensemble.png"))
        .expect("save render");
    for (c, name) in [(0, "red"), (1, "green"), (2, "blue")] {
        let px = count(&image, c, INSET, false);
        assert!(px > 40, "main view: the {name} vehicle shows in {px} px");
    }
    let red_inset = count(&image, 0, INSET, true);
    assert!(
        red_inset > 300,
        "the inset's close-up of the red vehicle: {red_inset} px"
    );

    // The main view's pick finds the vehicle drawn under each projected centre.
    let clip: Mat4 = main_camera().clip_from_world(SIZE.x / SIZE.y);
    let viewport = egui::Rect::from_min_size(egui::Pos2::ZERO, SIZE);
    let points: Vec<Vec3> = vehicles().iter().map(render).collect();
    for (i, p) in points.iter().enumerate() {
        let c = clip * p.extend(1.0);
        let ndc = c.truncate() / c.w;
        let at = egui::pos2((ndc.x + 1.0) * 0.5 * SIZE.x, (1.0 - ndc.y) * 0.5 * SIZE.y);
        assert_eq!(
            pick(clip, viewport, points.iter().copied(), at, 12.0),
            Some(i),
            "pick at vehicle {i}'s centre {at:?}"
        );
        let pixel = image.get_pixel(at.x as u32, at.y as u32);
        assert!(
            pixel[i] > 80,
            "vehicle {i}'s colour under its centre {at:?}: {pixel:?}"
        );
    }
}
