//! CPU-side geometry, built so that little is rebuilt per frame:
//!
//! - the quadrotor (and the comparison's ghost) is built once, in its body frame with a unit
//!   arm ([`quadrotor_body`]), uploaded once by `scene.rs`, and placed each frame by one model
//!   matrix ([`quad_instance`]: translation · world_from_body · arm × model scale);
//! - the path and the trails are [`Segment`]s ([`push_polyline`]) that the ribbon shader
//!   extrudes to a width in pixels: the path is uploaded when it changes, the trails go into
//!   ring buffers on the GPU segment by segment (`scene.rs`);
//! - the ground grid is drawn procedurally (`grid.wgsl`), with no geometry at all, and so is
//!   the scenario's ground (the same quad, filled in [`colors::GROUND`]);
//! - the wind arrow is built when the wind changes ([`super::frame::WindArrow::mesh`]) and
//!   placed each frame by a translation;
//! - the ensemble's vehicles share one low-poly body ([`ensemble_body`]), uploaded once and
//!   drawn by one instanced draw, each placed and coloured by its instance
//!   (`super::ensemble::ensemble_instances`);
//! - what is left per frame is a few hundred vertices ([`Geometry`]): the reference markers
//!   and the thrust arrow.
//!
//! Translucency (the comparison's ghost, [`QuadColors::ghost`]) is the mesh pipeline's alpha
//! blending plus order: `scene.rs` draws every opaque batch first and the translucent ones
//! ([`Geometry::translucent`], the ghost) last. No sorting within the ghost: it is one colour
//! family, so its own overlaps hardly show.

use glam::{Mat3, Mat4, Vec3};

use super::uniforms::{Instance, MeshVertex, Segment};

/// RGBA colour in the target's (egui gamma) space.
pub type Rgba = [f32; 4];

/// Build an [`Rgba`] from 8-bit channels.
#[must_use]
pub const fn rgb(r: u8, g: u8, b: u8) -> Rgba {
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, 1.0]
}

/// `color` with opacity `alpha`.
#[must_use]
pub const fn with_alpha(color: Rgba, alpha: f32) -> Rgba {
    [color[0], color[1], color[2], alpha]
}

/// Triangle lists in one frame (render space, or a model frame for [`quadrotor_body`]).
#[derive(Clone, Debug, Default)]
pub struct Geometry {
    /// Opaque triangles.
    pub triangles: Vec<MeshVertex>,
    /// Translucent triangles (alpha < 1): drawn after every opaque batch.
    pub translucent: Vec<MeshVertex>,
}

fn finite(v: Vec3) -> bool {
    v.is_finite()
}

/// Any unit vector perpendicular to `d` (which need not be unit).
fn perpendicular(d: Vec3) -> Vec3 {
    // On the unit vector: a short `d` along x must not pick x itself (that collapsed the
    // cones of short arrows along x, the body x axis's head among them).
    let d = d.normalize_or_zero();
    let other = if d.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    d.cross(other).normalize_or_zero()
}

impl Geometry {
    fn tri(&mut self, a: Vec3, b: Vec3, c: Vec3, normal: Vec3, color: Rgba) {
        if !(finite(a) && finite(b) && finite(c)) {
            return;
        }
        let list = if color[3] < 1.0 {
            &mut self.translucent
        } else {
            &mut self.triangles
        };
        for p in [a, b, c] {
            list.push(MeshVertex {
                position: p.into(),
                normal: normal.into(),
                color,
            });
        }
    }

    /// The quadrilateral `p0 p1 p2 p3` (in order around it) as two triangles.
    fn quad(&mut self, [p0, p1, p2, p3]: [Vec3; 4], normal: Vec3, color: Rgba) {
        self.tri(p0, p1, p2, normal, color);
        self.tri(p0, p2, p3, normal, color);
    }

    /// A box from `a` to `b`, `2 half_width` wide and `2 half_height` high along `up`
    /// (which must not be parallel to `b - a`): six faces, 36 vertices.
    pub fn slab(
        &mut self,
        (a, b): (Vec3, Vec3),
        half_width: f32,
        half_height: f32,
        up: Vec3,
        color: Rgba,
    ) {
        let d = (b - a).normalize_or_zero();
        let side = d.cross(up).normalize_or_zero();
        let up = side.cross(d);
        if d == Vec3::ZERO || side == Vec3::ZERO {
            return;
        }
        let (w, h) = (side * half_width, up * half_height);
        let corner = |end: Vec3, sw: f32, sh: f32| end + w * sw + h * sh;
        for sign in [1.0, -1.0] {
            let top = [(1.0, sign), (-1.0, sign)];
            let flank = [(sign, 1.0), (sign, -1.0)];
            for (n, [(s0, h0), (s1, h1)]) in [(up * sign, top), (side * sign, flank)] {
                self.quad(
                    [
                        corner(a, s0, h0),
                        corner(b, s0, h0),
                        corner(b, s1, h1),
                        corner(a, s1, h1),
                    ],
                    n,
                    color,
                );
            }
        }
        for (end, n) in [(a, -d), (b, d)] {
            self.quad(
                [
                    corner(end, 1.0, 1.0),
                    corner(end, -1.0, 1.0),
                    corner(end, -1.0, -1.0),
                    corner(end, 1.0, -1.0),
                ],
                n,
                color,
            );
        }
    }

    /// The tetrahedron `corners`, each face lit by its outward normal: 12 vertices.
    pub fn tetrahedron(&mut self, corners: [Vec3; 4], color: Rgba) {
        let centroid = corners.iter().copied().sum::<Vec3>() * 0.25;
        for skip in 0..4 {
            let [a, b, c] = [1, 2, 3].map(|k| corners[(skip + k) % 4]);
            let n = (b - a).cross(c - a).normalize_or_zero();
            let outward = if n.dot(a - centroid) < 0.0 { -n } else { n };
            self.tri(a, b, c, outward, color);
        }
    }

    /// A closed prism (tube) of `sides` faces from `a` to `b`.
    pub fn tube(&mut self, a: Vec3, b: Vec3, radius: f32, sides: u32, color: Rgba) {
        let axis = b - a;
        if axis.length_squared() < 1e-12 {
            return;
        }
        let u = perpendicular(axis);
        let v = axis.normalize().cross(u);
        let ring = |i: u32| {
            let t = i as f32 / sides as f32 * std::f32::consts::TAU;
            u * t.cos() + v * t.sin()
        };
        for i in 0..sides {
            let (n0, n1) = (ring(i), ring(i + 1));
            let n = (n0 + n1).normalize_or_zero();
            let (a0, a1, b0, b1) = (
                a + n0 * radius,
                a + n1 * radius,
                b + n0 * radius,
                b + n1 * radius,
            );
            self.tri(a0, b0, b1, n, color);
            self.tri(a0, b1, a1, n, color);
        }
    }

    /// A cone with its base disc centred at `base` and apex at `tip`.
    pub fn cone(&mut self, base: Vec3, tip: Vec3, radius: f32, sides: u32, color: Rgba) {
        let axis = tip - base;
        if axis.length_squared() < 1e-12 {
            return;
        }
        let u = perpendicular(axis);
        let v = axis.normalize().cross(u);
        for i in 0..sides {
            let t0 = i as f32 / sides as f32 * std::f32::consts::TAU;
            let t1 = (i + 1) as f32 / sides as f32 * std::f32::consts::TAU;
            let p0 = base + (u * t0.cos() + v * t0.sin()) * radius;
            let p1 = base + (u * t1.cos() + v * t1.sin()) * radius;
            let side_normal = (p0 + p1 - base * 2.0).normalize_or_zero();
            self.tri(p0, p1, tip, side_normal, color);
            self.tri(p1, p0, base, -axis.normalize(), color);
        }
    }

    /// A flat cylinder (rotor disc) with axis `normal`.
    pub fn disc(&mut self, center: Vec3, normal: Vec3, radius: f32, thickness: f32, color: Rgba) {
        let n = normal.normalize_or_zero();
        if n == Vec3::ZERO {
            return;
        }
        let u = perpendicular(n);
        let v = n.cross(u);
        let (top, bottom) = (center + n * thickness * 0.5, center - n * thickness * 0.5);
        let sides = 20;
        for i in 0..sides {
            let t0 = i as f32 / sides as f32 * std::f32::consts::TAU;
            let t1 = (i + 1) as f32 / sides as f32 * std::f32::consts::TAU;
            let (r0, r1) = (u * t0.cos() + v * t0.sin(), u * t1.cos() + v * t1.sin());
            self.tri(top, top + r0 * radius, top + r1 * radius, n, color);
            self.tri(
                bottom,
                bottom + r1 * radius,
                bottom + r0 * radius,
                -n,
                color,
            );
            let side = (r0 + r1).normalize_or_zero();
            self.tri(
                top + r0 * radius,
                bottom + r0 * radius,
                bottom + r1 * radius,
                side,
                color,
            );
            self.tri(
                top + r0 * radius,
                bottom + r1 * radius,
                top + r1 * radius,
                side,
                color,
            );
        }
    }

    /// An octahedron marker.
    pub fn octahedron(&mut self, center: Vec3, size: f32, color: Rgba) {
        let axes = [Vec3::X, Vec3::Y, Vec3::Z];
        for sx in [-1.0f32, 1.0] {
            for sy in [-1.0f32, 1.0] {
                for sz in [-1.0f32, 1.0] {
                    let a = center + axes[0] * sx * size;
                    let b = center + axes[1] * sy * size;
                    let c = center + axes[2] * sz * size;
                    let n = Vec3::new(sx, sy, sz).normalize();
                    self.tri(a, b, c, n, color);
                }
            }
        }
    }

    /// An arrow from `from` along `vector`.
    pub fn arrow(&mut self, from: Vec3, vector: Vec3, radius: f32, color: Rgba) {
        let len = vector.length();
        if !(len.is_finite() && len > 1e-4) {
            return;
        }
        let head = (radius * 5.0).min(len * 0.5);
        let shaft_end = from + vector * ((len - head) / len);
        self.tube(from, shaft_end, radius, 8, color);
        self.cone(shaft_end, from + vector, radius * 2.5, 12, color);
    }
}

/// Colours of the quadrotor model, also looked for by the end-to-end test's pixel check.
pub mod colors {
    use super::{Rgba, rgb};
    /// Front rotor pair.
    pub const FRONT_ROTOR: Rgba = rgb(255, 110, 20);
    /// Rear rotor pair.
    pub const REAR_ROTOR: Rgba = rgb(70, 80, 100);
    /// Arms and hub.
    pub const BODY: Rgba = rgb(190, 190, 200);
    /// Body x axis (forward).
    pub const AXIS_X: Rgba = rgb(230, 40, 40);
    /// Body y axis (right).
    pub const AXIS_Y: Rgba = rgb(40, 200, 60);
    /// Body z axis (down).
    pub const AXIS_Z: Rgba = rgb(50, 90, 240);
    /// The desired path.
    pub const PATH: Rgba = rgb(255, 215, 0);
    /// The reference point p_d(γ).
    pub const REFERENCE: Rgba = rgb(255, 255, 255);
    /// The trail of past positions.
    pub const TRAIL: Rgba = rgb(0, 200, 255);
    /// The comparison vehicle: its trail (opaque, unlit: the end-to-end test counts it), its
    /// ghost's front rotors and its plot lines.
    pub const COMPARE: Rgba = rgb(255, 90, 170);
    /// The comparison's ghost: arms, hub and rear rotors.
    pub const COMPARE_BODY: Rgba = rgb(220, 200, 215);
    /// Opacity of the comparison's ghost.
    pub const GHOST_ALPHA: f32 = 0.5;
    /// Thrust arrow, T ≥ 0.
    pub const THRUST: Rgba = rgb(120, 255, 160);
    /// Thrust arrow, T < 0.
    pub const THRUST_NEGATIVE: Rgba = rgb(255, 0, 60);
    /// Ground grid.
    pub const GRID: Rgba = [0.32, 0.34, 0.38, 1.0];
    /// Grid axes through the origin.
    pub const GRID_AXIS: Rgba = [0.5, 0.52, 0.58, 1.0];
    /// The scenario's ground: its plane and its grid lines.
    pub const GROUND: Rgba = rgb(70, 58, 42);
    /// See [`GROUND`].
    pub const GROUND_LINE: Rgba = rgb(150, 125, 90);
    /// The air's velocity at the vehicle.
    pub const WIND: Rgba = rgb(235, 235, 255);
}

/// The colours of one quadrotor model.
#[derive(Clone, Copy, Debug)]
pub struct QuadColors {
    /// Front rotor pair.
    pub front: Rgba,
    /// Rear rotor pair.
    pub rear: Rgba,
    /// Arms and hub.
    pub body: Rgba,
    /// Draw the body axes.
    pub axes: bool,
}

impl QuadColors {
    /// The main vehicle.
    pub const MAIN: Self = Self {
        front: colors::FRONT_ROTOR,
        rear: colors::REAR_ROTOR,
        body: colors::BODY,
        axes: true,
    };

    /// A translucent ghost whose front rotors are `front` (the comparison vehicle).
    #[must_use]
    pub const fn ghost(front: Rgba) -> Self {
        Self {
            front: with_alpha(front, colors::GHOST_ALPHA),
            rear: with_alpha(colors::COMPARE_BODY, colors::GHOST_ALPHA),
            body: with_alpha(colors::COMPARE_BODY, colors::GHOST_ALPHA),
            axes: false,
        }
    }
}

/// The quadrotor: X-configuration arms of length `arm`, rotors at ±45° off the nose.
///
/// `world_from_body` maps body axes to render space, `scale` enlarges the model so that it
/// stays visible next to a path tens of metres long.
pub fn quadrotor(g: &mut Geometry, center: Vec3, world_from_body: Mat3, arm: f32, scale: f32) {
    quadrotor_with(g, center, world_from_body, arm, scale, &QuadColors::MAIN);
}

/// [`quadrotor`] in the colours of `style`.
pub fn quadrotor_with(
    g: &mut Geometry,
    center: Vec3,
    world_from_body: Mat3,
    arm: f32,
    scale: f32,
    style: &QuadColors,
) {
    let arm = arm * scale;
    let bx = world_from_body.x_axis;
    let by = world_from_body.y_axis;
    let bz = world_from_body.z_axis; // body z points "down" through the belly
    let up = -bz;
    let hub = arm * 0.22;
    g.tube(
        center - up * hub * 0.3,
        center + up * hub * 0.3,
        hub,
        10,
        style.body,
    );
    let diag = std::f32::consts::FRAC_1_SQRT_2;
    // (forward, right) signs: front-right, rear-right, rear-left, front-left.
    for (sx, sy) in [(1.0f32, 1.0f32), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
        let dir = (bx * sx + by * sy) * diag;
        let tip = center + dir * arm;
        g.tube(center, tip, arm * 0.05, 6, style.body);
        let color = if sx > 0.0 { style.front } else { style.rear };
        g.disc(tip + up * arm * 0.08, up, arm * 0.42, arm * 0.04, color);
    }
    if style.axes {
        let axis_len = arm * 1.5;
        let r = arm * 0.035;
        g.arrow(center, bx * axis_len, r, colors::AXIS_X);
        g.arrow(center, by * axis_len, r, colors::AXIS_Y);
        g.arrow(center, bz * axis_len, r, colors::AXIS_Z);
    }
}

/// Append the segments of the polyline `points` (render space) as one ribbon of `width_px`
/// pixels; segments with a non-finite end are left out.
pub fn push_polyline(out: &mut Vec<Segment>, points: &[Vec3], width_px: f32, color: Rgba) {
    out.extend(
        points
            .windows(2)
            .filter_map(|pair| segment(pair[0], pair[1], width_px, color)),
    );
}

/// One ribbon segment from `a` to `b`, or `None` if either end is not finite.
#[must_use]
pub fn segment(a: Vec3, b: Vec3, width_px: f32, color: Rgba) -> Option<Segment> {
    (finite(a) && finite(b)).then_some(Segment {
        a: a.into(),
        width_px,
        b: b.into(),
        pad: 0.0,
        color,
    })
}

/// The quadrotor in its body frame (x forward, y right, z down through the belly), arm 1:
/// built once and placed by [`quad_instance`].
#[must_use]
pub fn quadrotor_body(style: &QuadColors) -> Geometry {
    let mut g = Geometry::default();
    quadrotor_with(&mut g, Vec3::ZERO, Mat3::IDENTITY, 1.0, 1.0, style);
    g
}

/// The ensemble's vehicle in its body frame (x forward, y right, z down), arm 1, in white
/// (the ensemble shader multiplies by each instance's colour): an X of two thin boxes from
/// rotor to rotor (the rotors at ±45° off the nose, as in [`quadrotor_with`]) and, on top, a
/// wedge pointing forward past the front rotors so that the heading shows. 84 vertices: a
/// thousand of them are drawn by software renderers too.
#[must_use]
pub fn ensemble_body() -> Geometry {
    const WHITE: Rgba = [1.0; 4];
    let mut g = Geometry::default();
    let diag = std::f32::consts::FRAC_1_SQRT_2;
    let up = -Vec3::Z;
    for (x, y) in [(diag, diag), (diag, -diag)] {
        let tip = Vec3::new(x, y, 0.0);
        g.slab((-tip, tip), 0.06, 0.04, up, WHITE);
    }
    g.tetrahedron(
        [
            Vec3::new(0.15, -0.16, -0.04),
            Vec3::new(0.15, 0.16, -0.04),
            Vec3::new(0.15, 0.0, -0.18),
            Vec3::new(0.95, 0.0, -0.06),
        ],
        WHITE,
    );
    g
}

/// The model matrix that puts [`quadrotor_body`] at `center` with attitude `world_from_body`
/// (body axes in render space) and an arm of `arm` metres times `scale`. A non-finite pose
/// gives a zero matrix, which draws nothing.
#[must_use]
pub fn quad_instance(center: Vec3, world_from_body: Mat3, arm: f32, scale: f32) -> Instance {
    let m = Mat4::from_translation(center)
        * Mat4::from_mat3(world_from_body)
        * Mat4::from_scale(Vec3::splat(arm * scale));
    if m.is_finite() {
        Instance {
            world_from_model: m.to_cols_array_2d(),
        }
    } else {
        Instance {
            world_from_model: [[0.0; 4]; 4],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn quad_has_triangles_and_no_nan() {
        let mut g = Geometry::default();
        quadrotor(&mut g, Vec3::ONE, Mat3::IDENTITY, 0.3, 3.0);
        assert!(
            g.triangles.len() > 300,
            "only {} vertices",
            g.triangles.len()
        );
        assert!(
            g.triangles
                .iter()
                .all(|v| v.position.iter().all(|c| c.is_finite()))
        );
    }

    #[test]
    fn the_ghost_is_translucent_throughout() {
        let g = quadrotor_body(&QuadColors::ghost(colors::COMPARE));
        assert!(
            g.triangles.is_empty(),
            "{} ghost vertices in the opaque list",
            g.triangles.len()
        );
        assert!(!g.translucent.is_empty());
        assert!(
            g.translucent
                .iter()
                .all(|v| v.color[3] == colors::GHOST_ALPHA)
        );
    }

    /// The body-frame mesh placed by its model matrix is the mesh built in place: the same
    /// vertex count, and each part (a colour: front and rear rotors, body, the three axes) has
    /// the same centroid and the same spread. (Vertex by vertex they differ: a tube's ring
    /// starts at a perpendicular chosen from its axis in the frame it is built in.)
    #[test]
    fn the_model_matrix_places_the_body_mesh_where_it_was_built() {
        let center = Vec3::new(3.0, -2.0, 7.5);
        let world_from_body = Mat3::from_euler(glam::EulerRot::ZYX, 0.7, -0.4, 2.9);
        let (arm, scale) = (0.3, 4.0);
        let mut in_place = Geometry::default();
        quadrotor(&mut in_place, center, world_from_body, arm, scale);
        let body = quadrotor_body(&QuadColors::MAIN);
        let m = Mat4::from_cols_array_2d(
            &quad_instance(center, world_from_body, arm, scale).world_from_model,
        );
        assert_eq!(body.triangles.len(), in_place.triangles.len());
        let parts = |points: Vec<(Vec3, Rgba)>, color: Rgba| {
            let part: Vec<Vec3> = points
                .iter()
                .filter(|(_, c)| *c == color)
                .map(|(p, _)| *p)
                .collect();
            let centroid = part.iter().copied().sum::<Vec3>() / part.len() as f32;
            let spread = part.iter().map(|p| p.distance(centroid)).sum::<f32>() / part.len() as f32;
            (centroid, spread)
        };
        let placed: Vec<(Vec3, Rgba)> = body
            .triangles
            .iter()
            .map(|v| (m.transform_point3(Vec3::from(v.position)), v.color))
            .collect();
        let built: Vec<(Vec3, Rgba)> = in_place
            .triangles
            .iter()
            .map(|v| (Vec3::from(v.position), v.color))
            .collect();
        for (name, color) in [
            ("front rotors", colors::FRONT_ROTOR),
            ("rear rotors", colors::REAR_ROTOR),
            ("body", colors::BODY),
            ("x axis", colors::AXIS_X),
            ("y axis", colors::AXIS_Y),
            ("z axis", colors::AXIS_Z),
        ] {
            let (c_placed, s_placed) = parts(placed.clone(), color);
            let (c_built, s_built) = parts(built.clone(), color);
            assert!(
                c_placed.distance(c_built) < 1e-4 && (s_placed - s_built).abs() < 1e-4,
                "{name}: placed at {c_placed} (spread {s_placed}), built at {c_built} (spread {s_built})"
            );
        }
    }

    #[test]
    fn the_ensemble_body_is_small_white_opaque_and_shows_its_heading() {
        let g = ensemble_body();
        let n = g.triangles.len();
        assert!(
            n > 0 && n <= 100 && n.is_multiple_of(3),
            "{n} vertices: a thousand bodies are drawn at once"
        );
        assert!(g.translucent.is_empty());
        assert!(g.triangles.iter().all(|v| v.color == [1.0; 4]), "white");
        assert!(
            g.triangles
                .iter()
                .all(|v| (Vec3::from(v.normal).length() - 1.0).abs() < 1e-5),
            "every face is lit"
        );
        let p: Vec<Vec3> = g.triangles.iter().map(|v| Vec3::from(v.position)).collect();
        let max = p.iter().copied().fold(Vec3::MIN, Vec3::max);
        let min = p.iter().copied().fold(Vec3::MAX, Vec3::min);
        // The rotors at unit distance and ±45°: the arms reach ≈ 1/√2 along x and y.
        let diag = std::f32::consts::FRAC_1_SQRT_2;
        assert!(
            (max.y - diag).abs() < 0.06 && (min.y + diag).abs() < 0.06,
            "arms reach y {min} .. {max}"
        );
        assert!(
            (min.x + diag).abs() < 0.06,
            "the rear arms reach x = -1/√2: {min}"
        );
        assert!(
            max.x > 0.9 && max.x > -min.x + 0.15,
            "the nose must stick out forward (+x) past the rotors: x {min} .. {max}"
        );
        assert!(
            min.z < -0.1 && max.z < 0.1,
            "the nose sits on top (−z): {min} .. {max}"
        );
    }

    #[test]
    fn a_slab_spans_its_ends_and_is_closed() {
        let mut g = Geometry::default();
        let (a, b) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(4.0, 2.0, 3.0));
        g.slab((a, b), 0.5, 0.25, Vec3::Y, colors::BODY);
        assert_eq!(g.triangles.len(), 36);
        let p: Vec<Vec3> = g.triangles.iter().map(|v| Vec3::from(v.position)).collect();
        let max = p.iter().copied().fold(Vec3::MIN, Vec3::max);
        let min = p.iter().copied().fold(Vec3::MAX, Vec3::min);
        assert!(
            min.abs_diff_eq(Vec3::new(1.0, 1.75, 2.5), 1e-6)
                && max.abs_diff_eq(Vec3::new(4.0, 2.25, 3.5), 1e-6),
            "box {min} .. {max}"
        );
        // Closed: the area-weighted normals cancel.
        let flux: Vec3 = g
            .triangles
            .chunks(3)
            .map(|t| {
                let [p0, p1, p2] = [0, 1, 2].map(|k| Vec3::from(t[k].position));
                Vec3::from(t[0].normal) * (p1 - p0).cross(p2 - p0).length() * 0.5
            })
            .sum();
        assert!(flux.length() < 1e-5, "open box: net normal {flux}");
    }

    #[test]
    fn short_vectors_along_x_have_a_perpendicular() {
        for d in [
            Vec3::X * 0.2,
            Vec3::X * 5.0,
            Vec3::Y * 0.1,
            Vec3::new(0.3, 0.01, 0.0),
        ] {
            let u = perpendicular(d);
            assert!(
                (u.length() - 1.0).abs() < 1e-5 && u.dot(d).abs() < 1e-5,
                "perpendicular({d}) = {u}"
            );
        }
    }

    #[test]
    fn a_non_finite_pose_draws_nothing() {
        let m = quad_instance(Vec3::NAN, Mat3::IDENTITY, 0.3, 4.0);
        assert_eq!(m.world_from_model, [[0.0; 4]; 4]);
    }

    #[test]
    fn nan_points_are_dropped() {
        let mut g = Geometry::default();
        g.tube(Vec3::ZERO, Vec3::splat(f32::NAN), 0.1, 6, colors::GRID);
        let mut segments = Vec::new();
        push_polyline(
            &mut segments,
            &[Vec3::ZERO, Vec3::NAN, Vec3::ONE, Vec3::X],
            2.0,
            colors::PATH,
        );
        assert!(g.triangles.is_empty() && g.translucent.is_empty());
        assert_eq!(segments.len(), 1, "only ONE→X is finite: {segments:?}");
        assert_eq!(segments[0].a, [1.0, 1.0, 1.0]);
    }

    /// grid.wgsl spells the grid colours out: they must be these.
    #[test]
    fn the_grid_shader_uses_the_grid_colours() {
        let wgsl = include_str!("grid.wgsl");
        for (name, c) in [
            ("GRID", colors::GRID),
            ("GRID_AXIS", colors::GRID_AXIS),
            ("GROUND", colors::GROUND),
            ("GROUND_LINE", colors::GROUND_LINE),
        ] {
            let want = format!(
                "const {name}: vec4<f32> = vec4<f32>({:?}, {:?}, {:?}, {:?});",
                c[0], c[1], c[2], c[3]
            );
            assert!(wgsl.contains(&want), "grid.wgsl lacks `{want}`");
        }
    }
}
