//! Speed of the controller and the simulator (current numbers: docs/performance.md).
//!
//! - `controller/evaluate`: one full evaluation (two AD passes, torque law, yaw law) at the
//!   paper's start.
//! - `controller/lee evaluate`: Lee's SE(3) controller (baseline.md) at the same two states, on
//!   the paper's path with the tangent heading and with a curve heading (one jet pass,
//!   `e_R`, `e_Ω`, `τ`).
//! - `simulate/paper_10s`: the paper's Section V, 10 s at dt = 1 ms (10,000 RK4 steps, 40,000
//!   evaluations), no output.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rotorpath_core::control::lee::{Heading, LeeController, LeeGains, LeeThrust};
use rotorpath_core::{PathSpec, Scenario, Simulation};

fn controller(c: &mut Criterion) {
    let scenario = Scenario::paper();
    let sim = Simulation::new(&scenario).expect("the paper scenario is valid");
    let mut mid = sim.clone();
    for _ in 0..3000 {
        mid.step();
    }
    let input0 = sim.state().control_input();
    let input3 = mid.state().control_input();
    let controller = sim.controller().clone();
    c.bench_function("controller/evaluate (paper start)", |b| {
        b.iter(|| controller.evaluate(black_box(&input0)))
    });
    c.bench_function("controller/evaluate (paper, t = 3 s)", |b| {
        b.iter(|| controller.evaluate(black_box(&input3)))
    });
    let mass = scenario.vehicle.mass;
    let lee = LeeController {
        path: scenario.path.clone(),
        gains: LeeGains::for_mass(mass),
        thrust: LeeThrust::Signed,
        heading: Heading::Tangent,
        cruise: scenario.timing.cruise,
        mass,
        inertia: scenario.vehicle.inertia_body(),
    };
    c.bench_function("controller/lee evaluate (paper start, tangent)", |b| {
        b.iter(|| lee.evaluate(black_box(&input0)))
    });
    c.bench_function("controller/lee evaluate (paper, t = 3 s, tangent)", |b| {
        b.iter(|| lee.evaluate(black_box(&input3)))
    });
    let lee_curve = LeeController {
        heading: Heading::Curve(PathSpec::Circle {
            center: [0.0; 3],
            radius: 1.0,
        }),
        ..lee.clone()
    };
    c.bench_function("controller/lee evaluate (paper, t = 3 s, curve)", |b| {
        b.iter(|| lee_curve.evaluate(black_box(&input3)))
    });
    let mut group = c.benchmark_group("simulate");
    group.sample_size(20);
    group.bench_function("paper_10s_dt_1ms", |b| {
        b.iter(|| {
            let mut sim = Simulation::new(black_box(&scenario)).expect("valid");
            while sim.step().is_none() {}
            sim.time_secs()
        })
    });
    group.finish();
}

criterion_group!(benches, controller);
criterion_main!(benches);
