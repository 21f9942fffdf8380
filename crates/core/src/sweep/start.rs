//! Drawing a run's start around a scenario, as a scenario of its own.
//!
//! Every run *is* a [`Scenario`]: the sweep simulates exactly the scenario that
//! `--replay INDEX --write-scenario FILE` writes, so a replayed file reproduces the run bit for
//! bit (TOML keeps f64 values exactly).
//!
//! The random numbers of a run are drawn from `SplitMix64::new(run_seed)` in a fixed order,
//! whatever the flags: the same seed gives the same position offset, velocity, rate, attitude
//! and path parameter, with only the flags' bounds scaling them. So a distance scan compares
//! the same starts at different distances, and turning the antipodal fraction up or down does
//! not reshuffle the other runs.

use glam::{DMat3, DQuat, DVec3};

use super::options::Options;
use crate::math::{SplitMix64, U3, acos, rpy_from_world_from_body, sin_cos, world_from_body_rpy};
use crate::path::Path;
use crate::scenario::Scenario;
use crate::sim::Simulation;

/// One drawn start.
#[derive(Clone, Debug)]
pub struct Start {
    /// The run's index in the sweep.
    pub index: u64,
    /// The seed its random numbers came from (the draw's seed in scan mode).
    pub seed: u64,
    /// Whether it was drawn near-antipodal.
    pub antipodal: bool,
    /// The run as a scenario.
    pub scenario: Scenario,
}

/// The seed of run (or draw) `index` of a sweep with `seed`: one SplitMix64 output of a state
/// that is a bijection of `index`, so distinct indices get distinct, decorrelated seeds.
pub fn run_seed(seed: u64, index: u64) -> u64 {
    SplitMix64::new(seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03)).next_u64()
}

/// Draw run `index` of the sweep `options` (its seed and bounds) around `base`, to be flown with
/// the step `dt_secs` (the options' dt, or finer after a refinement).
pub fn draw(base: &Scenario, options: &Options, dt_secs: f64, index: u64) -> Result<Start, String> {
    let seed = options.seed;
    let (draw_index, distance) = options.draw_and_distance(index);
    let run_seed = run_seed(seed, draw_index);
    let mut rng = SplitMix64::new(run_seed);

    // Fixed order of draws (see the module doc).
    let gamma = base.initial.gamma + options.gamma_span * rng.range(-1.0, 1.0);
    let gamma_dot = options.gamma_dot_max * rng.range(-1.0, 1.0);
    let offset = rng.in_ball(1.0);
    let direction = rng.unit_vector();
    let velocity_world = rng.in_ball(1.0) * options.speed_mps;
    let omega_body = rng.in_ball(1.0) * options.rate_radps;
    let uniform_attitude = rng.rotation();
    let antipodal = rng.uniform() < options.antipodal_fraction;
    let cone_axis = rng.unit_vector();
    let cone_u = rng.uniform();
    let cone_yaw = rng.range(0.0, core::f64::consts::TAU);

    let position_world = match distance {
        None => DVec3::from_array(base.initial.position) + offset * options.radius_m,
        Some(d) => base.path.position(gamma) + direction * d,
    };

    let mut scenario = base.clone();
    scenario.name = format!("{}: sweep run {index} (seed {seed})", base.name);
    scenario.set_step(dt_secs);
    scenario.duration_secs =
        options.time_limit_secs + distance.unwrap_or(0.0) * options.secs_per_metre;
    scenario.initial.position = position_world.to_array();
    scenario.initial.gamma = gamma;
    scenario.initial.gamma_dot = gamma_dot;
    scenario.initial.omega_body = omega_body.to_array();
    // Each run its own sensor noise (the run's scenario file carries the seed, so a replay
    // draws the same).
    if let Some(sensors) = &mut scenario.sensors {
        sensors.seed = sensors.seed.wrapping_add(seed);
    }

    let world_from_body = if antipodal {
        // r3d(0) does not depend on R once the inertial velocity is fixed (a of (14) reads ṗ,
        // not v), so evaluate it at R = I.
        set_attitude(&mut scenario, DMat3::IDENTITY, velocity_world);
        let sim = Simulation::new(&scenario).map_err(|e| format!("run {index}: {e}"))?;
        match sim.control_output() {
            Ok(out) => near(-out.r3d[0], cone_axis, cone_u, cone_yaw, options),
            // No r3d to oppose (a = 0 at the start): keep the uniform attitude.
            Err(_) => uniform_attitude,
        }
    } else {
        uniform_attitude
    };
    set_attitude(&mut scenario, world_from_body, velocity_world);
    scenario
        .validate()
        .map_err(|e| format!("run {index}: drawn scenario is invalid: {e}"))?;
    Ok(Start {
        index,
        seed: run_seed,
        antipodal,
        scenario,
    })
}

/// A rotation whose `r3` lies within the antipodal cone around `target`, uniform in the cap's
/// area, with a random yaw about `r3`.
fn near(target: DVec3, axis_draw: DVec3, u: f64, yaw: f64, options: &Options) -> DMat3 {
    let target = target.normalize();
    // A random axis perpendicular to the target (fall back if the draw is parallel to it).
    let mut axis = axis_draw - target * axis_draw.dot(target);
    if axis.length() < 1e-9 {
        axis = target.any_orthonormal_vector();
    }
    let axis = axis.normalize();
    let max = options.antipodal_cone_rad();
    // Uniform on the cap: 1 − cos(angle) uniform in [0, 1 − cos(max)].
    let angle = acos((1.0 - u * (1.0 - sin_cos(max).1)).clamp(-1.0, 1.0));
    let r3 = DQuat::from_axis_angle(axis, angle) * target;
    DMat3::from_quat(DQuat::from_rotation_arc(U3, r3.normalize())) * DMat3::from_rotation_z(yaw)
}

/// Write `world_from_body` as the scenario's roll–pitch–yaw and the inertial velocity as the
/// body velocity of the attitude the scenario will actually start with.
fn set_attitude(scenario: &mut Scenario, world_from_body: DMat3, velocity_world: DVec3) {
    let (roll, pitch, yaw) = rpy_from_world_from_body(world_from_body);
    let rpy_deg = [roll.to_degrees(), pitch.to_degrees(), yaw.to_degrees()];
    let [r, p, y] = rpy_deg.map(f64::to_radians);
    let actual = world_from_body_rpy(r, p, y);
    scenario.initial.attitude_rpy_deg = rpy_deg;
    scenario.initial.velocity_body = (actual.transpose() * velocity_world).to_array();
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.005;

    /// The CLI's defaults, with no antipodal starts, of `seed`.
    fn options(seed: u64) -> Options {
        Options {
            antipodal_fraction: 0.0,
            seed,
            ..Options::default()
        }
    }

    #[test]
    fn run_seeds_differ_and_repeat() {
        let seeds: std::collections::HashSet<u64> = (0..10_000).map(|i| run_seed(7, i)).collect();
        assert_eq!(
            seeds.len(),
            10_000,
            "run seeds of one sweep must be distinct"
        );
        assert_eq!(
            run_seed(7, 42),
            run_seed(7, 42),
            "run seeds must be deterministic"
        );
        assert_ne!(
            run_seed(7, 42),
            run_seed(8, 42),
            "the sweep seed must change the runs"
        );
    }

    #[test]
    fn starts_stay_within_their_bounds_and_repeat() {
        let base = Scenario::paper();
        let b = options(3);
        for i in 0..200 {
            let s = draw(&base, &b, DT, i).expect("paper scenario starts are valid");
            let again = draw(&base, &b, DT, i).expect("valid");
            assert_eq!(s.scenario, again.scenario, "run {i} must be reproducible");
            let x = &s.scenario.initial;
            let offset = DVec3::from_array(x.position) - DVec3::from_array(base.initial.position);
            assert!(offset.length() <= b.radius_m, "run {i}: offset {offset}");
            assert!(DVec3::from_array(x.velocity_body).length() <= b.speed_mps + 1e-9);
            assert!(DVec3::from_array(x.omega_body).length() <= b.rate_radps);
            assert!((x.gamma - base.initial.gamma).abs() <= b.gamma_span);
            assert!(x.gamma_dot.abs() <= b.gamma_dot_max);
            assert_eq!(s.scenario.dt_secs, DT);
            assert_eq!(s.scenario.duration_secs, b.time_limit_secs);
        }
    }

    #[test]
    fn uniform_attitudes_cover_every_tilt() {
        // Uniform over SO(3) makes cos(tilt) = r3·u3 uniform on [−1, 1]: each quarter of that
        // interval should hold about a quarter of 2000 draws.
        let base = Scenario::paper();
        let mut quarters = [0usize; 4];
        for i in 0..2000 {
            let s = draw(&base, &options(11), DT, i).expect("valid");
            let [r, p, y] = s.scenario.initial.attitude_rpy_deg.map(f64::to_radians);
            let c = world_from_body_rpy(r, p, y).z_axis.z;
            quarters[(((c + 1.0) * 2.0) as usize).min(3)] += 1;
        }
        for q in quarters {
            assert!(
                (400..600).contains(&q),
                "cos(tilt) not uniform: {quarters:?}"
            );
        }
    }

    #[test]
    fn antipodal_starts_point_r3_against_r3d() {
        let base = Scenario::paper();
        let b = Options {
            antipodal_fraction: 1.0,
            ..options(5)
        };
        for i in 0..50 {
            let s = draw(&base, &b, DT, i).expect("valid");
            assert!(s.antipodal, "fraction 1 makes every run antipodal");
            let sim = Simulation::new(&s.scenario).expect("valid");
            let out = sim
                .control_output()
                .expect("controller defined at the start");
            let angle = (-sim.state().body.r3()).angle_between(out.r3d[0]);
            assert!(
                angle <= b.antipodal_cone_rad() + 1e-9,
                "run {i}: r3 is {}° from −r3d, cone is {}°",
                angle.to_degrees(),
                b.antipodal_deg
            );
        }
    }

    #[test]
    fn scan_mode_places_each_draw_at_every_distance() {
        let base = Scenario::paper();
        let b = Options {
            distances_m: vec![1.0, 100.0, 10_000.0],
            ..options(9)
        };
        for i in 0..9 {
            let s = draw(&base, &b, DT, i).expect("valid");
            let x = &s.scenario.initial;
            let d = (DVec3::from_array(x.position) - base.path.position(x.gamma)).length();
            let want = b.distances_m[(i % 3) as usize];
            assert!(
                (d - want).abs() < 1e-9 * want.max(1.0),
                "run {i}: distance {d}, want {want}"
            );
            let first = draw(&base, &b, DT, i - i % 3).expect("valid");
            assert_eq!(
                s.scenario.initial.attitude_rpy_deg, first.scenario.initial.attitude_rpy_deg,
                "run {i} must share its draw's attitude"
            );
            assert_eq!(s.seed, first.seed, "run {i} must share its draw's seed");
        }
    }
}
