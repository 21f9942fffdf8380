//! Orbit camera in render space (x north, y up, z east; see [`render_from_ned`]).

use glam::{DVec3, Mat4, Vec3};

/// Map a north-east-down vector of the model to render space (x north, y up, z east).
///
/// (N, U, E) is right-handed like (N, E, D): N × U = E.
#[must_use]
pub fn render_from_ned(v: DVec3) -> Vec3 {
    let v = Vec3::new(v.x as f32, (-v.z) as f32, v.y as f32);
    if v.is_finite() { v } else { Vec3::ZERO }
}

/// Body axes of a sample (`world_from_body`, NED world) in render space: the main vehicle's,
/// the comparison's and the ensemble's.
#[must_use]
pub fn world_from_body(r: glam::DMat3) -> glam::Mat3 {
    glam::Mat3::from_cols(
        render_from_ned(r.x_axis),
        render_from_ned(r.y_axis),
        render_from_ned(r.z_axis),
    )
}

/// A camera that turns around a target point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at, render space.
    pub target: Vec3,
    /// Azimuth around the up axis, radians.
    pub yaw: f32,
    /// Elevation above the horizon, radians (kept within ±89°).
    pub pitch: f32,
    /// Distance from eye to target, metres.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            target: Vec3::ZERO,
            yaw: -2.2,
            pitch: 0.45,
            distance: 55.0,
            fov_y: 45f32.to_radians(),
        }
    }
}

impl OrbitCamera {
    const MAX_PITCH: f32 = 1.55;

    /// Turn by a pointer drag of `delta` points.
    pub fn drag(&mut self, delta: egui::Vec2) {
        self.yaw += delta.x * 0.008;
        self.pitch = (self.pitch + delta.y * 0.008).clamp(-Self::MAX_PITCH, Self::MAX_PITCH);
    }

    /// Zoom by a scroll of `scroll` points (positive: closer).
    pub fn zoom(&mut self, scroll: f32) {
        let factor = (-scroll * 0.002).exp();
        self.distance = (self.distance * factor).clamp(1.0, 2000.0);
    }

    /// Zoom by a pinch (or ctrl-scroll) factor: above 1 comes closer, as the fingers part.
    pub fn pinch(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance / factor).clamp(1.0, 2000.0);
        }
    }

    /// Metres per pixel per metre of distance from the eye, in a viewport `height_px` high:
    /// `2 tan(fov_y / 2) / height_px` (the ribbon shader's `eye.w`).
    #[must_use]
    pub fn metres_per_px_per_metre(&self, height_px: f32) -> f32 {
        let height_px = if height_px.is_finite() && height_px >= 1.0 {
            height_px
        } else {
            1.0
        };
        2.0 * (self.fov_y * 0.5).tan() / height_px
    }

    /// The eye position, render space.
    #[must_use]
    pub fn eye(&self) -> Vec3 {
        let dir = Vec3::new(
            self.pitch.cos() * self.yaw.cos(),
            self.pitch.sin(),
            self.pitch.cos() * self.yaw.sin(),
        );
        self.target + dir * self.distance
    }

    /// Clip-from-world for a viewport of the given aspect ratio (width / height).
    #[must_use]
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 1e-3 {
            aspect
        } else {
            1.0
        };
        let view = glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y);
        let near = (self.distance * 0.01).max(0.05);
        let far = self.distance * 20.0 + 500.0;
        // wgpu's clip space is D3D's: y up, z in 0..1.
        glam::camera::rh::proj::directx::perspective(self.fov_y, aspect, near, far) * view
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn altitude_is_up() {
        let up = render_from_ned(DVec3::new(0.0, 0.0, -10.0));
        assert!(
            (up.y - 10.0).abs() < 1e-6,
            "NED z = -10 must be 10 m up, got {up}"
        );
    }

    #[test]
    fn target_projects_to_centre() {
        let cam = OrbitCamera::default();
        let clip = cam.clip_from_world(1.5) * cam.target.extend(1.0);
        let ndc = clip.truncate() / clip.w;
        assert!(ndc.x.abs() < 1e-4 && ndc.y.abs() < 1e-4, "target at {ndc}");
        assert!((0.0..1.0).contains(&ndc.z), "depth {} out of 0..1", ndc.z);
    }

    #[test]
    fn a_pinch_apart_comes_closer_and_bad_factors_change_nothing() {
        let mut cam = OrbitCamera::default();
        cam.pinch(2.0);
        assert!(
            (cam.distance - 27.5).abs() < 1e-4,
            "distance {}",
            cam.distance
        );
        for bad in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            cam.pinch(bad);
            assert!((cam.distance - 27.5).abs() < 1e-4, "pinch({bad}) moved it");
        }
    }

    /// A ribbon of w px at distance d is w · d · metres_per_px_per_metre metres wide: check
    /// that the projection maps that width back to w pixels.
    #[test]
    fn pixel_widths_project_to_pixels() {
        let cam = OrbitCamera::default();
        let height_px = 500.0;
        let k = cam.metres_per_px_per_metre(height_px);
        let d = cam.distance;
        let up = Vec3::Y * (3.0 * d * k); // 3 px at the target
        let clip = cam.clip_from_world(1.0);
        let ndc = |p: Vec3| {
            let c = clip * p.extend(1.0);
            c.truncate() / c.w
        };
        let px = (ndc(cam.target + up).y - ndc(cam.target).y).abs() * 0.5 * height_px;
        assert!((px - 3.0 * cam.pitch.cos()).abs() < 0.05, "{px} px");
    }

    #[test]
    fn nan_becomes_origin() {
        assert_eq!(render_from_ned(DVec3::NAN), Vec3::ZERO);
    }
}
