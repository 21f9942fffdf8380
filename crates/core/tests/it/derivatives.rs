//! The controller's time derivatives, from automatic differentiation, against finite
//! differences of a simulated closed-loop trajectory.
//!
//! Along the closed loop every signal is a smooth function of time. If the jets are right, the
//! `ṙ3d, r̈3d, Ṫd, ė2, γ⃛` the controller reports at step k match central differences of the
//! `r3d, Td, e2, γ̈` it reports at steps k±1, up to the O(h²) truncation error of the difference
//! and the O(h⁴) error of RK4. With h = 1e-4 s both are far below the tolerances used here, while
//! a wrong chain-rule term (a missing γ⃛, a wrong sign) gives errors of order one.

use crate::common;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use common::{outputs, rel, shipped};
use glam::DVec3;
use rotorpath_core::Simulation;

fn check_scenario(stem: &str, times: &[f64]) {
    let mut scenario = shipped(stem);
    let h = 1e-4;
    scenario.dt_secs = h;
    scenario.output_every_secs = h;
    for &t in times {
        let mut s = scenario.clone();
        s.duration_secs = t + 10.0 * h;
        let mut sim = Simulation::new(&s).expect("valid scenario");
        let before = ((t / h).round() as usize).saturating_sub(1);
        for _ in 0..before {
            assert_eq!(sim.step(), None, "{stem}: stopped before t = {t}");
        }
        let o = outputs(&mut sim, 2);
        let (prev, mid, next) = (&o[0].1, &o[1].1, &o[2].1);
        // A vector derivative against the difference of its signal, relative with a floor.
        let vector = |name: &str, ad: DVec3, fd: DVec3, floor: f64, tol: f64| {
            let e = rel(ad, fd, floor);
            assert!(
                e < tol,
                "{stem} t={t}: {name} {ad:?} vs finite difference {fd:?} (rel {e:e})"
            );
        };
        let scalar = |name: &str, ad: f64, fd: f64, floor: f64, tol: f64| {
            let e = (ad - fd).abs() / fd.abs().max(floor);
            assert!(
                e < tol,
                "{stem} t={t}: {name} {ad} vs finite difference {fd} (rel {e:e})"
            );
        };
        let d1 = |a: DVec3, b: DVec3| (b - a) / (2.0 * h);
        let d2 = |a: DVec3, m: DVec3, b: DVec3| (a - 2.0 * m + b) / (h * h);
        let s1 = |a: f64, b: f64| (b - a) / (2.0 * h);

        vector("ṙ3d", mid.r3d[1], d1(prev.r3d[0], next.r3d[0]), 1e-2, 1e-5);
        vector(
            "r̈3d",
            mid.r3d[2],
            d2(prev.r3d[0], mid.r3d[0], next.r3d[0]),
            1e-1,
            1e-3,
        );
        scalar("Ṫd", mid.td_dot, s1(prev.td, next.td), 1e-1, 1e-5);
        vector("ė2", mid.e2[1], d1(prev.e2[0], next.e2[0]), 1e-2, 1e-5);
        let fd_gamma = s1(prev.command.gamma_ddot, next.command.gamma_ddot);
        scalar("γ⃛", mid.gamma_dddot, fd_gamma, 1e-3, 1e-4);
        scalar(
            "Ṫ",
            mid.thrust_dot,
            s1(prev.command.thrust, next.command.thrust),
            1e-1,
            1e-5,
        );
    }
}

#[test]
fn paper_derivatives_match_finite_differences() {
    // The transient (saturated, r3 inverting), the approach, and the reference moving.
    check_scenario("paper", &[0.3, 1.2, 4.8, 6.0]);
}

#[test]
fn timing_law_derivatives_match_on_other_paths() {
    // The helix exercises (28) with a moving tangent frame; the climb exercises (29).
    check_scenario("helix", &[2.0, 5.0]);
    check_scenario("climb", &[1.0, 4.0]);
    check_scenario("lemniscate", &[6.0]);
}
