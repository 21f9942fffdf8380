//! The ensemble on the CPU side: up to a thousand vehicles as the app hands them over
//! ([`EnsembleVehicle`], world NED), their instances for the one instanced draw
//! ([`ensemble_instances`]: `scene.rs` draws `mesh::ensemble_body` once per instance), and
//! picking one of them under the pointer ([`pick`]).

use glam::{DQuat, DVec3, Mat3, Mat4, Vec3};

use super::camera::{render_from_ned, world_from_body};
use super::mesh::quad_instance;
use super::uniforms::EnsembleInstance;

/// One vehicle of the ensemble as the app hands it to the renderer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnsembleVehicle {
    /// Position, world NED, m (as rotorpath_core samples give it: `render_from_ned` converts).
    pub position_ned: [f32; 3],
    /// world_from_body as a unit quaternion [x, y, z, w] (NED world, FRD body — the same R as
    /// `Sample::world_from_body`).
    pub world_from_body: [f32; 4],
    /// Fill colour (the target's gamma space, like mesh::Rgba).
    pub color: [f32; 4],
}

/// The instances of `vehicles`, in order: each puts `mesh::ensemble_body` (arm 1) at the
/// vehicle with its attitude and an arm of `arm` m × `model_scale`, exactly as
/// [`quad_instance`] places the main vehicle. A vehicle with a non-finite position,
/// attitude or colour, or a zero quaternion, gets a zero matrix: drawn as nothing. The
/// quaternion is normalised first.
#[must_use]
pub fn ensemble_instances(
    vehicles: &[EnsembleVehicle],
    arm: f32,
    model_scale: f32,
) -> Vec<EnsembleInstance> {
    vehicles
        .iter()
        .map(|v| instance(v, arm, model_scale))
        .collect()
}

fn instance(v: &EnsembleVehicle, arm: f32, model_scale: f32) -> EnsembleInstance {
    let nothing = EnsembleInstance {
        world_from_model: [[0.0; 4]; 4],
        color: v.color,
    };
    let Some(body) = body_in_render(v.world_from_body) else {
        return nothing;
    };
    let position = DVec3::from_array(v.position_ned.map(f64::from));
    let finite = position.is_finite() && v.color.iter().all(|c| c.is_finite());
    if !finite {
        return nothing;
    }
    // render_from_ned maps non-finite input to the origin; the input is finite here.
    let m = quad_instance(render_from_ned(position), body, arm, model_scale);
    EnsembleInstance {
        world_from_model: m.world_from_model,
        color: v.color,
    }
}

/// The body axes in render space of the quaternion `[x, y, z, w]` (world NED from body FRD),
/// as `frame.rs` turns `Sample::world_from_body`; `None` if it is not finite or zero.
fn body_in_render([x, y, z, w]: [f32; 4]) -> Option<Mat3> {
    let q = DQuat::from_xyzw(x.into(), y.into(), z.into(), w.into());
    let length = q.length();
    (length.is_finite() && length > 1e-6)
        .then(|| world_from_body(glam::DMat3::from_quat(q / length)))
}

/// The index of the point of `points_render` (render space) whose projection by
/// `clip_from_world` into `viewport` (egui points) lies nearest `cursor`, if within
/// `radius_px` of it (the same units as `viewport` and `cursor`). Points behind the eye (or
/// not finite) are never picked; of two at the same spot on screen, the first.
#[must_use]
pub fn pick(
    clip_from_world: Mat4,
    viewport: egui::Rect,
    points_render: impl IntoIterator<Item = Vec3>,
    cursor: egui::Pos2,
    radius_px: f32,
) -> Option<usize> {
    let mut best: Option<(usize, f32)> = None;
    for (i, p) in points_render.into_iter().enumerate() {
        let Some(screen) = project(clip_from_world, viewport, p) else {
            continue;
        };
        let d = screen.distance(cursor);
        if d <= radius_px && best.is_none_or(|(_, b)| d < b) {
            best = Some((i, d));
        }
    }
    best.map(|(i, _)| i)
}

/// Where `p` (render space) lands in `viewport` (y down, as egui), or `None` behind the eye.
fn project(clip_from_world: Mat4, viewport: egui::Rect, p: Vec3) -> Option<egui::Pos2> {
    let clip = clip_from_world * p.extend(1.0);
    if !(clip.is_finite() && clip.w > 1e-6) {
        return None;
    }
    let ndc = clip.truncate() / clip.w;
    Some(egui::pos2(
        viewport.left() + (ndc.x + 1.0) * 0.5 * viewport.width(),
        viewport.top() + (1.0 - ndc.y) * 0.5 * viewport.height(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::super::camera::OrbitCamera;
    use glam::DMat3;

    const RED: [f32; 4] = [1.0, 0.0, 0.0, 1.0];

    fn vehicle(position_ned: [f32; 3], q: DQuat) -> EnsembleVehicle {
        EnsembleVehicle {
            position_ned,
            world_from_body: q.as_quat().to_array(),
            color: RED,
        }
    }

    fn close(a: [[f32; 4]; 4], b: [[f32; 4]; 4]) -> bool {
        Mat4::from_cols_array_2d(&a).abs_diff_eq(Mat4::from_cols_array_2d(&b), 1e-5)
    }

    /// A quaternion and the rotation matrix it stands for (as `Sample::world_from_body`)
    /// give the main vehicle's model matrix: the same conversion NED → render.
    #[test]
    fn a_quaternion_places_the_body_as_the_main_vehicles_matrix_does() {
        let r = DMat3::from_euler(glam::EulerRot::ZYX, 0.7, -0.3, 0.2);
        let q = DQuat::from_mat3(&r);
        let position = DVec3::new(3.0, -4.0, -10.0);
        let main = quad_instance(render_from_ned(position), world_from_body(r), 0.3, 4.0);
        let out = ensemble_instances(&[vehicle(position.as_vec3().to_array(), q)], 0.3, 4.0);
        assert_eq!(out.len(), 1);
        assert!(
            close(out[0].world_from_model, main.world_from_model),
            "ensemble {:?} vs main vehicle {:?}",
            out[0].world_from_model,
            main.world_from_model
        );
        assert_eq!(out[0].color, RED);
        // The body's nose (x) at yaw 0.7 points north-east-ish in render space (x north,
        // z east), level-ish: not the identity by accident.
        let m = Mat4::from_cols_array_2d(&out[0].world_from_model);
        let nose = m.transform_vector3(Vec3::X).normalize();
        let expected = render_from_ned(r.x_axis).normalize();
        assert!(
            nose.abs_diff_eq(expected, 1e-5),
            "nose {nose} vs {expected}"
        );
        assert!(nose.z > 0.3, "yaw 0.7 rad turns the nose east: {nose}");
    }

    #[test]
    fn a_scaled_quaternion_is_normalised() {
        let q = DQuat::from_rotation_z(1.1);
        let unit = ensemble_instances(&[vehicle([1.0, 2.0, 3.0], q)], 0.3, 4.0);
        let long = ensemble_instances(&[vehicle([1.0, 2.0, 3.0], q * 3.0)], 0.3, 4.0);
        assert!(close(unit[0].world_from_model, long[0].world_from_model));
    }

    #[test]
    fn non_finite_vehicles_draw_nothing_and_keep_their_place() {
        let ok = vehicle([1.0, 2.0, -3.0], DQuat::IDENTITY);
        let mut bad_position = ok;
        bad_position.position_ned[1] = f32::NAN;
        let mut bad_attitude = ok;
        bad_attitude.world_from_body[3] = f32::INFINITY;
        let mut zero_attitude = ok;
        zero_attitude.world_from_body = [0.0; 4];
        let mut bad_color = ok;
        bad_color.color[0] = f32::NAN;
        let out = ensemble_instances(
            &[ok, bad_position, bad_attitude, zero_attitude, bad_color, ok],
            0.3,
            4.0,
        );
        assert_eq!(out.len(), 6, "one instance per vehicle, in order");
        for (i, inst) in out.iter().enumerate() {
            let drawn = inst.world_from_model != [[0.0; 4]; 4];
            assert_eq!(drawn, i == 0 || i == 5, "vehicle {i}: {inst:?}");
        }
        assert!(ensemble_instances(&[], 0.3, 4.0).is_empty());
    }

    fn view() -> (Mat4, egui::Rect, OrbitCamera) {
        let cam = OrbitCamera::default();
        let viewport = egui::Rect::from_min_size(egui::pos2(100.0, 50.0), egui::vec2(800.0, 600.0));
        (cam.clip_from_world(800.0 / 600.0), viewport, cam)
    }

    #[test]
    fn the_point_under_the_cursor_is_picked() {
        let (clip, viewport, cam) = view();
        // The camera's target projects to the viewport's centre.
        let points = [cam.target + Vec3::new(30.0, 0.0, 30.0), cam.target];
        assert_eq!(
            pick(clip, viewport, points, viewport.center(), 4.0),
            Some(1)
        );
        let off = viewport.center() + egui::vec2(3.0, -2.0);
        assert_eq!(
            pick(clip, viewport, points, off, 4.0),
            Some(1),
            "within 4 px"
        );
    }

    #[test]
    fn the_nearer_of_two_on_screen_is_picked() {
        let (clip, viewport, cam) = view();
        let a = cam.target;
        let b = cam.target + Vec3::Y * 0.5;
        let (sa, sb) = (
            project(clip, viewport, a).expect("in front"),
            project(clip, viewport, b).expect("in front"),
        );
        assert!(sa.distance(sb) > 4.0, "{sa:?} {sb:?} apart on screen");
        // Closer to b's projection than to a's, both within the radius.
        let cursor = sa + (sb - sa) * 0.7;
        assert_eq!(pick(clip, viewport, [a, b], cursor, 100.0), Some(1));
        let cursor = sa + (sb - sa) * 0.3;
        assert_eq!(pick(clip, viewport, [a, b], cursor, 100.0), Some(0));
    }

    #[test]
    fn nothing_outside_the_radius_is_picked() {
        let (clip, viewport, cam) = view();
        let cursor = viewport.center() + egui::vec2(10.0, 0.0);
        assert_eq!(pick(clip, viewport, [cam.target], cursor, 9.0), None);
        assert_eq!(pick(clip, viewport, [cam.target], cursor, 11.0), Some(0));
        assert_eq!(pick(clip, viewport, [Vec3::NAN], cursor, 1e6), None);
        assert_eq!(pick(clip, viewport, Vec::new(), cursor, 1e6), None);
    }

    #[test]
    fn points_behind_the_eye_are_never_picked() {
        let (clip, viewport, cam) = view();
        // Mirror the target through the eye: behind it, on the line of sight, so that a
        // careless projection (dividing by a negative w) lands it on the centre too.
        let behind = cam.eye() + (cam.eye() - cam.target);
        let clip_behind = clip * behind.extend(1.0);
        assert!(clip_behind.w < 0.0, "behind the eye: w = {}", clip_behind.w);
        assert_eq!(
            pick(clip, viewport, [behind], viewport.center(), 50.0),
            None
        );
        assert_eq!(
            pick(
                clip,
                viewport,
                [behind, cam.target],
                viewport.center(),
                50.0
            ),
            Some(1)
        );
    }
}
