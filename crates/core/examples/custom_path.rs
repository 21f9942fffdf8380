//! Fly the paper's controller along a path of your own: implement [`Path`] on jets.
//!
//!     cargo run --release -p rotorpath-core --example custom_path
//!
//! The path here is a tilted ellipse, `p_d(γ) = [12 cos(γ/5), 6 sin(γ/5), −10 + 2 sin(γ/5)]`
//! (NED, so 8–12 m up). A path returns `p_d`, `p_d'` and `p_d''` (derivatives in γ) evaluated on
//! a jet of `γ(t)`: the controller gets every time derivative it needs from them by
//! composition, exactly. The vehicle starts upside down at rest, 15 m from the path.

use rotorpath_core::control::AnyController;
use rotorpath_core::glam::DVec3;
use rotorpath_core::jet::{JVec3, Jet};
use rotorpath_core::path::PathJets;
use rotorpath_core::{Controller, DesiredSpeed, Gains, Initial, Path, Simulation, Vehicle};

/// `[a cos(kγ), b sin(kγ), z0 + c sin(kγ)]`.
#[derive(Clone, Copy, Debug)]
struct TiltedEllipse {
    a: f64,
    b: f64,
    c: f64,
    k: f64,
    z0: f64,
}

impl Path for TiltedEllipse {
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        let (s, c) = (gamma * self.k).sin_cos();
        let k = self.k;
        let pd = JVec3::new(c * self.a, s * self.b, s * self.c + self.z0);
        let pd1 = JVec3::new(s * (-self.a * k), c * (self.b * k), c * (self.c * k));
        let pd2 = JVec3::new(
            c * (-self.a * k * k),
            s * (-self.b * k * k),
            s * (-self.c * k * k),
        );
        PathJets { pd, pd1, pd2 }
    }

    /// The tangent frame repeats every 2π/k in γ.
    fn frame_period(&self) -> Option<f64> {
        Some(std::f64::consts::TAU / self.k)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = TiltedEllipse {
        a: 12.0,
        b: 6.0,
        c: 2.0,
        k: 0.2,
        z0: -10.0,
    };
    let vehicle = Vehicle::paper();
    let controller = Controller::new(path, Gains::paper(), DesiredSpeed::paper(), vehicle.mass);
    let conditions = controller.timing_conditions();
    println!("timing law {:?}: {conditions:?}", controller.timing_law());

    // Everything but the path and the controller comes from a scenario: here the paper's
    // vehicle and clock, flown for 20 s from a start of our own.
    let mut scenario = rotorpath_core::Scenario::paper();
    scenario.name = "tilted ellipse".into();
    scenario.duration_secs = 20.0;
    scenario.initial = Initial {
        position: [12.0, -15.0, -10.0],
        velocity_body: [0.0; 3],
        attitude_rpy_deg: [180.0, 0.0, 0.0],
        omega_body: [0.0; 3],
        gamma: 0.0,
        gamma_dot: 0.0,
    };
    let mut sim = Simulation::with_controller(&scenario, AnyController::Paper(controller))?;
    let mut worst_late = 0.0_f64;
    let reason = sim.run(|s| {
        if s.t >= 15.0 {
            worst_late = worst_late.max(s.e1.length());
        }
        if s.t.fract() < 1e-9 || (1.0 - s.t.fract()) < 1e-9 {
            let p: DVec3 = s.position_world;
            println!(
                "t = {:4.1} s  |e1| = {:9.3e} m  T = {:6.2} N  altitude {:5.2} m",
                s.t,
                s.e1.length(),
                s.thrust,
                -p.z
            );
        }
    });
    println!("{reason}; largest |e1| over the last 5 s: {worst_late:.2e} m");
    Ok(())
}
