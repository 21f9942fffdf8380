//! Speed of the controller and the simulator (numbers go in the README).
//!
//! - `controller/evaluate`: one full evaluation (three AD passes, torque law, yaw law) at the
//!   paper's start.
//! - `simulate/paper_10s`: the paper's Section V, 10 s at dt = 1 ms (10,000 RK4 steps, 40,000
//!   evaluations), no output.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rotorpath_core::{Scenario, Simulation};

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
