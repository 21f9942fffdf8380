//! The controller's time derivatives, from automatic differentiation, against finite
//! differences of a simulated closed-loop trajectory.
//!
//! Along the closed loop every signal is a smooth function of time. If the jets are right, the
//! `ṙ3d, r̈3d, Ṫd, ė2, γ⃛` the controller reports at step k match central differences of the
//! `r3d, Td, e2, γ̈` it reports at steps k±1, up to the O(h²) truncation error of the difference
//! and the O(h⁴) error of RK4. With h = 1e-4 s both are far below the tolerances used here, while
//! a wrong chain-rule term (a missing γ⃛, a wrong sign) gives errors of order one.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

mod common;

use common::{outputs, rel, shipped};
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
        let d1 = |a: glam::DVec3, b: glam::DVec3| (b - a) / (2.0 * h);
        let d2 = |a: glam::DVec3, m: glam::DVec3, b: glam::DVec3| (a - 2.0 * m + b) / (h * h);

        let fd_r3d = d1(prev.r3d[0], next.r3d[0]);
        let e = rel(mid.r3d[1], fd_r3d, 1e-2);
        assert!(
            e < 1e-5,
            "{stem} t={t}: ṙ3d {:?} vs finite difference {fd_r3d:?} (rel {e:e})",
            mid.r3d[1]
        );

        let fd2_r3d = d2(prev.r3d[0], mid.r3d[0], next.r3d[0]);
        let e = rel(mid.r3d[2], fd2_r3d, 1e-1);
        assert!(
            e < 1e-3,
            "{stem} t={t}: r̈3d {:?} vs finite difference {fd2_r3d:?} (rel {e:e})",
            mid.r3d[2]
        );

        let fd_td = (next.td - prev.td) / (2.0 * h);
        let e = (mid.td_dot - fd_td).abs() / fd_td.abs().max(1e-1);
        assert!(
            e < 1e-5,
            "{stem} t={t}: Ṫd {} vs finite difference {fd_td} (rel {e:e})",
            mid.td_dot
        );

        let fd_e2 = d1(prev.e2[0], next.e2[0]);
        let e = rel(mid.e2[1], fd_e2, 1e-2);
        assert!(
            e < 1e-5,
            "{stem} t={t}: ė2 {:?} vs finite difference {fd_e2:?} (rel {e:e})",
            mid.e2[1]
        );

        let fd_gamma = (next.command.gamma_ddot - prev.command.gamma_ddot) / (2.0 * h);
        let e = (mid.gamma_dddot - fd_gamma).abs() / fd_gamma.abs().max(1e-3);
        assert!(
            e < 1e-4,
            "{stem} t={t}: γ⃛ {} vs finite difference {fd_gamma} (rel {e:e})",
            mid.gamma_dddot
        );

        let fd_t = (next.command.thrust - prev.command.thrust) / (2.0 * h);
        let e = (mid.thrust_dot - fd_t).abs() / fd_t.abs().max(1e-1);
        assert!(
            e < 1e-5,
            "{stem} t={t}: Ṫ {} vs finite difference {fd_t} (rel {e:e})",
            mid.thrust_dot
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
