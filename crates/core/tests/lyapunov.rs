//! The Lyapunov identities of controller.md along the paper scenario.
//!
//! The torque law (19) is built so that along the closed loop
//!   ė4 = −k4 e4 − Rᵀ r3d            (first two components; e4's third is 0), and
//!   V̇4 = −k1 e1ᵀσ(e1) + k1 e1ᵀe2 − k1k2‖e2‖² − k3‖r3 × r3d‖² − k4‖e4‖²      (20).
//! Both hold only if every derivative inside (19) is right. We check them with central
//! differences of the simulated e4 and V4, and check that V4 never increases.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

mod common;

use common::shipped;
use glam::DVec3;
use rotorpath_core::Simulation;

#[test]
fn e4_dynamics_and_v4_rate_hold_along_the_paper_run() {
    let mut scenario = shipped("paper");
    let h = 2e-4;
    scenario.dt_secs = h;
    scenario.duration_secs = 8.0;
    let mut sim = Simulation::new(&scenario).expect("valid");
    let gains = scenario.gains;
    let mut window = Vec::new();
    let mut checked = 0;
    let mut worst_e4 = 0.0f64;
    let mut worst_v4 = 0.0f64;
    loop {
        let out = sim.control_output().expect("defined");
        let rt_r3d = sim.state().body.world_from_body.transpose() * out.r3d[0];
        window.push((out, rt_r3d));
        if window.len() == 3 {
            let (a, _) = window[0];
            let (m, m_rt_r3d) = window[1];
            let (b, _) = window[2];
            let fd_e4 = (b.e4 - a.e4) / (2.0 * h);
            let expected = -gains.k4 * m.e4 - m_rt_r3d;
            let expected = DVec3::new(expected.x, expected.y, 0.0);
            let err = (fd_e4 - expected).length() / expected.length().max(1e-3);
            worst_e4 = worst_e4.max(err);
            assert!(
                err < 1e-4,
                "t={}: ė4 {fd_e4:?} vs −k4 e4 − Rᵀr3d {expected:?} (rel {err:e})",
                sim.time_secs() - h
            );
            assert_eq!(m.e4.z, 0.0, "e4's third component must be 0");
            let fd_v4 = (b.v4 - a.v4) / (2.0 * h);
            let err = (fd_v4 - m.v4_dot).abs() / m.v4_dot.abs().max(1e-6);
            worst_v4 = worst_v4.max(err);
            assert!(
                err < 1e-4,
                "t={}: dV4/dt {fd_v4} vs (20) {} (rel {err:e})",
                sim.time_secs() - h,
                m.v4_dot
            );
            assert!(
                m.v4_dot <= 0.0,
                "V̇4 = {} > 0 at t = {}",
                m.v4_dot,
                sim.time_secs() - h
            );
            assert!(
                b.v4 <= m.v4 * (1.0 + 1e-12) + 1e-15,
                "V4 increased from {} to {} at t = {}",
                m.v4,
                b.v4,
                sim.time_secs()
            );
            checked += 1;
            window.remove(0);
        }
        if sim.step().is_some() {
            break;
        }
    }
    assert!(checked > 30_000, "only {checked} instants were checked");
    assert!(worst_e4 < 1e-4 && worst_v4 < 1e-4);
}
