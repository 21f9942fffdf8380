//! Lee's controller as a scenario file flies it: the shipped published cases through
//! `Simulation`, what the published figures show, the identity Ψ̇ = e_Rᵀ e_Ω along the
//! simulator's own trajectory, and the `[controller]` table's errors.
// Reference values from the platform's own functions, independent of the core's libm.
#![allow(clippy::disallowed_methods)]

use crate::common;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use rotorpath_core::reproduction::Reproduction;
use rotorpath_core::{Sample, Scenario, Simulation, StopReason};

fn samples(s: &Scenario) -> Vec<Sample> {
    let mut sim = Simulation::new(s).unwrap_or_else(|e| panic!("{}: {e}", s.name));
    let mut out = Vec::new();
    let reason = sim.run(|x| out.push(*x));
    assert_eq!(reason, StopReason::Completed, "{} stopped early", s.name);
    out
}

#[test]
fn a_lee_scenario_reads_back_from_its_simulation() {
    for stem in ["lee-case1", "lee-case2"] {
        let s = common::shipped(stem);
        let sim = Simulation::new(&s).expect("valid");
        // The scenario is kept as given, the keys Lee's controller does not read included.
        assert_eq!(
            sim.scenario(),
            &s,
            "{stem}: Simulation::scenario() lost a key"
        );
    }
}

#[test]
fn case_2_rights_itself_from_upside_down_and_holds_the_point() {
    let run = samples(&common::shipped("lee-case2"));
    // Ψ(0) ≈ 2 (Lee's Fig. 2: 178° from the desired attitude), signed f(0) < 0, righted
    // within ~2 s, the point barely left and held: the checks the page shows.
    let checks = Reproduction::Lee2010Case2.checks(&run);
    assert!(
        checks.iter().all(|c| c.verdict.passed()),
        "{}",
        checks
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("; ")
    );
    let last = run.last().expect("samples");
    assert!(
        last.e1.length() < 1e-8 && last.v4 < 1e-12,
        "at {} s: ‖e_x‖ = {}, Ψ = {}: the vehicle should hold the point",
        last.t,
        last.e1.length(),
        last.v4
    );
}

#[test]
fn case_1_tracks_the_published_trajectory() {
    let run = samples(&common::shipped("lee-case1"));
    // From 0.6 m below x_d(0), settling below 1 cm and 1 mm in time, f > 0 throughout,
    // converged at 10 s: the checks the page shows.
    let checks = Reproduction::Lee2010Case1.checks(&run);
    assert!(
        checks.iter().all(|c| c.verdict.passed()),
        "{}",
        checks
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("; ")
    );
    let at = |t: f64| {
        run.iter()
            .find(|x| (x.t - t).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no sample at {t}"))
    };
    // x_d(t) = [0.4 t, 0.4 sin πt, 0.6 cos πt] with s = t.
    let t = 7.3;
    let xd = glam::DVec3::new(
        0.4 * t,
        0.4 * (core::f64::consts::PI * t).sin(),
        0.6 * (core::f64::consts::PI * t).cos(),
    );
    assert!(
        (at(t).reference - xd).length() < 1e-9,
        "x_d(7.3) = {:?}",
        at(t).reference
    );
}

/// Ψ̇ = e_Rᵀ e_Ω (Lee's Proposition 1): the reported `V4_dot` is the derivative of the reported
/// `V4` along the simulator's trajectory (central differences of samples 1 ms apart).
#[test]
fn attitude_error_rate_matches_along_the_simulated_runs() {
    for stem in ["lee-case1", "lee-case2"] {
        let mut s = common::shipped(stem);
        s.duration_secs = 3.0;
        s.output_every_secs = s.dt_secs;
        let run = samples(&s);
        let h = s.dt_secs;
        let mut worst = 0.0f64;
        for w in run.windows(3) {
            let fd = (w[2].v4 - w[0].v4) / (2.0 * h);
            let scale = w[1].v4_dot.abs().max(1e-3);
            worst = worst.max((fd - w[1].v4_dot).abs() / scale);
        }
        assert!(
            worst < 1e-3,
            "{stem}: Ψ̇ vs e_Rᵀe_Ω worst relative gap {worst}"
        );
    }
}

fn error_of(edit: impl FnOnce(&mut String)) -> String {
    let mut text = common::shipped_text("lee-case1").to_string();
    edit(&mut text);
    match Scenario::from_toml_str(&text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_controller_tables_name_the_key() {
    let replace = |from: &'static str, to: &'static str| {
        move |t: &mut String| {
            assert!(t.contains(from), "no {from:?}");
            *t = t.replacen(from, to, 1);
        }
    };
    for (edit, key, what) in [
        (
            replace("kind = \"lee\"", "kind = \"pid\""),
            "controller.kind",
            "unknown variant",
        ),
        (replace("kx = 69.44", "kx = -1.0"), "controller.kx", "> 0"),
        (
            replace("kv = 24.304", "kv = nan"),
            "controller.kv",
            "finite",
        ),
        (replace("kr = 8.81", "kr = 0.0"), "controller.kr", "> 0"),
        (
            replace(
                "b1d = [\"cos(pi*s)\", \"sin(pi*s)\", \"0\"]",
                "b1d = [0.0, 0.0, 0.0]",
            ),
            "controller.b1d",
            "non-zero",
        ),
        (
            replace(
                "b1d = [\"cos(pi*s)\", \"sin(pi*s)\", \"0\"]",
                "b1d = [\"cos(pi*s\", \"0\", \"0\"]",
            ),
            "controller.b1d[0]",
            "position",
        ),
        (
            replace(
                "b1d = [\"cos(pi*s)\", \"sin(pi*s)\", \"0\"]",
                "b1d = \"north\"",
            ),
            "controller.b1d",
            "unknown heading",
        ),
        (
            replace("thrust = \"signed\"", "thrust = \"both\""),
            "controller.thrust",
            "unknown variant",
        ),
        (
            replace("komega = 2.54", "komega = 2.54\nki = 1.0"),
            "controller.ki",
            "unknown field",
        ),
        (
            replace("x = \"0.4*s\"", "x = \"0.4*s)\""),
            "path.x",
            "position",
        ),
    ] {
        let msg = error_of(edit);
        assert!(!msg.contains('\n'), "not one line: {msg:?}");
        assert!(
            msg.contains(key) && msg.contains(what),
            "{msg:?} should name {key:?} and say {what:?}"
        );
    }
    // "tangent" on a vertical climb: the heading is undefined from the start.
    let msg = error_of(|t| {
        *t = t
            .replacen(
                "b1d = [\"cos(pi*s)\", \"sin(pi*s)\", \"0\"]",
                "b1d = \"tangent\"",
                1,
            )
            .replacen("x = \"0.4*s\"", "x = \"0\"", 1)
            .replacen("y = \"0.4*sin(pi*s)\"", "y = \"0\"", 1)
            .replacen("z = \"0.6*cos(pi*s)\"", "z = \"-s\"", 1);
    });
    assert!(
        msg.contains("controller.b1d") && msg.contains("tangent"),
        "{msg}"
    );
    // Lee's keys on the paper's controller.
    let mut paper = common::shipped_text("paper").to_string();
    paper = paper.replacen("[gains]", "[controller]\nkx = 3.0\n[gains]", 1);
    let msg = Scenario::from_toml_str(&paper)
        .expect_err("kx on the paper's controller")
        .to_string();
    assert!(
        msg.contains("controller.kx") && msg.contains("Lee"),
        "{msg}"
    );
    // A fixed point is Lee's hover, not a path the paper's controller can follow.
    let hover = common::shipped_text("lee-case2").replacen("kind = \"lee\"", "kind = \"paper\"", 1);
    let hover = hover
        .lines()
        .filter(|l| {
            !["kx", "kv", "kr", "komega", "b1d", "thrust"]
                .iter()
                .any(|k| l.starts_with(k))
        })
        .collect::<Vec<_>>()
        .join("\n");
    let msg = Scenario::from_toml_str(&hover)
        .expect_err("a point for the paper")
        .to_string();
    assert!(msg.contains("path") && msg.contains("p_d'"), "{msg}");
}
