//! The `rotorpath` binary as a user runs it: CSV columns and values, figures, bad input.

use crate::common::{self, bin, repo, scratch};

use rotorpath_core::{Scenario, Simulation};

const REQUIRED: &str = "t,px,py,pz,vx,vy,vz,r3x,r3y,r3z,gamma,gamma_dot,T,Td,e1x,e1y,e1z,e2x,e2y,e2z,e3x,e3y,e3z,e4x,e4y,e4z,V4";

#[test]
fn simulate_writes_the_papers_run_as_csv() {
    let dir = scratch("simulate");
    let out = dir.join("paper.csv");
    let status = bin()
        .args(["simulate", "assets/scenarios/paper.toml", "--out"])
        .arg(&out)
        .current_dir(repo())
        .status()
        .expect("run rotorpath");
    assert!(status.success(), "rotorpath simulate failed: {status}");
    let text = std::fs::read_to_string(&out).expect("CSV written");
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    assert!(
        header.starts_with(REQUIRED),
        "header {header:?} does not start with the required columns"
    );
    for col in ["n1", "n2", "n3", "F1", "F2", "F3", "F4"] {
        assert!(
            header.split(',').any(|c| c == col),
            "column {col} missing from {header:?}"
        );
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().expect("numeric cell"))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 1001, "10 s every 0.01 s is 1001 rows");
    // The same numbers as the core, bit for bit (shortest round-trip formatting).
    let mut sim = Simulation::new(&Scenario::paper()).expect("valid");
    let mut expected = Vec::new();
    sim.run(|s| expected.push((s.t, s.position_world.x, s.thrust, s.v4)));
    for (row, (t, px, thrust, v4)) in rows.iter().zip(&expected) {
        assert_eq!(
            (row[0], row[1], row[12], row[26]),
            (*t, *px, *thrust, *v4),
            "CSV differs from the core at t = {t}"
        );
    }
    assert!((rows[0][12] - -37.0).abs() < 0.05, "T(0) = {}", rows[0][12]);
}

#[test]
fn simulate_overrides_duration_and_dt() {
    let output = bin()
        .args([
            "simulate",
            "assets/scenarios/paper.toml",
            "--duration",
            "0.5",
            "--dt",
            "0.002",
        ])
        .current_dir(repo())
        .output()
        .expect("run rotorpath");
    assert!(output.status.success());
    let text = String::from_utf8(output.stdout).expect("utf-8");
    assert_eq!(
        text.lines().count(),
        1 + 51,
        "0.5 s every 0.01 s plus the header"
    );
}

#[test]
fn bad_input_gives_one_line_and_a_failure_exit() {
    let dir = scratch("bad");
    let cases = [
        ("mass = 4.76", "mass = -4.76", "vehicle.mass"),
        ("k1 = 1.0", "k1 = \"one\"", "gains.k1"),
        ("kind = \"paper\"", "kind = \"spiral\"", "path.kind"),
        ("dt = 0.001", "dt = 0.5", "dt"),
    ];
    let paper =
        std::fs::read_to_string(repo().join("assets/scenarios/paper.toml")).expect("paper.toml");
    for (from, to, key) in cases {
        let file = dir.join("bad.toml");
        std::fs::write(&file, paper.replacen(from, to, 1)).expect("write");
        let out = bin()
            .arg("simulate")
            .arg(&file)
            .output()
            .expect("run rotorpath");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(common::EXIT_BAD_INPUT),
            "{to}: expected exit 2 (bad input), stderr {err:?}"
        );
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{to}: error is not one line: {err:?}"
        );
        assert!(err.contains(key), "{to}: error {err:?} does not name {key}");
        assert!(
            out.stdout.is_empty(),
            "{to}: wrote output despite the error"
        );
    }
    let out = bin()
        .args(["simulate", "/nonexistent.toml"])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(common::EXIT_BAD_INPUT));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read"));
    let out = bin()
        .args(["simulate", "assets/scenarios/paper.toml", "--dt", "nan"])
        .current_dir(repo())
        .output()
        .expect("run");
    assert_eq!(
        out.status.code(),
        Some(common::EXIT_BAD_INPUT),
        "--dt nan must be refused"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("--dt"));
}

/// A write error ends the run with one line and exit 1 (that it stops the simulation at once
/// is `Simulation::run_with`'s contract, tested in the core's live_changes.rs).
#[cfg(target_os = "linux")]
#[test]
fn simulate_reports_a_write_error_in_one_line() {
    let out = bin()
        .args([
            "simulate",
            "assets/scenarios/paper.toml",
            "--out",
            "/dev/full",
        ])
        .current_dir(repo())
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("/dev/full") && err.contains("No space left"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn figures_writes_png_and_svg() {
    let dir = scratch("figures");
    let status = bin()
        .args([
            "figures",
            "assets/scenarios/paper.toml",
            "--duration",
            "2",
            "--out-dir",
        ])
        .arg(&dir)
        .current_dir(repo())
        .status()
        .expect("run rotorpath");
    assert!(status.success());
    for name in ["fig2_errors", "fig3_actuation", "fig4_timing", "v4"] {
        for ext in ["png", "svg"] {
            let f = dir.join(format!("{name}.{ext}"));
            let len = std::fs::metadata(&f).map(|m| m.len()).unwrap_or(0);
            assert!(
                len > 5_000,
                "{} missing or nearly empty ({len} bytes)",
                f.display()
            );
        }
    }
    let svg = std::fs::read_to_string(dir.join("fig3_actuation.svg")).expect("svg");
    assert!(
        svg.contains("Td") && svg.contains("n1"),
        "Fig. 3 lacks its legend"
    );
}

#[test]
fn simulate_refuses_bad_lee_scenarios_naming_the_key() {
    let dir = scratch("bad-lee");
    for (what, toml, key) in common::bad_lee_scenarios() {
        let file = dir.join("bad.toml");
        std::fs::write(&file, toml).expect("write");
        let out = bin()
            .arg("simulate")
            .arg(&file)
            .output()
            .expect("run rotorpath");
        common::assert_refused(&out, key, what);
    }
}

/// The exit status says how the run ended (issue 20, item 2), one case per stop reason: 0
/// completed, 3 for every early stop — with the reason on standard error and the CSV written
/// up to the stop — and the same from `figures` and `compare`.
#[test]
fn the_exit_status_says_how_the_run_ended() {
    use rotorpath_core::control::spec::{ControllerKind, HeadingSpec};
    use rotorpath_core::{Method, PathSpec};
    let dir = scratch("exit-status");
    let paper = Scenario::paper();
    // Upside down 3 m above the ground, rotor forces ≥ 0: a free fall onto it.
    let mut fall = Scenario::from_toml_str(&common::read("crates/core/scenarios/wind/hold.toml"))
        .expect("hold.toml");
    fall.initial.position = [0.0, 0.0, -3.0];
    fall.initial.attitude_rpy_deg = [180.0, 0.0, 0.0];
    fall.vehicle.thrust_limits = Some([0.0, 0.5 * 4.76 * 9.81]);
    fall.environment
        .as_mut()
        .expect("[environment]")
        .ground_altitude = Some(0.0);
    // Upside down under RK4 at dt = 0.05 s: one step throws R off SO(3).
    let mut coarse =
        Scenario::from_toml_str(&common::read("assets/scenarios/inverted.toml")).expect("inverted");
    coarse.integrator.method = Method::Rk4;
    coarse.dt_secs = 0.05;
    coarse.output_every_secs = 0.05;
    // A pole on the path ahead (s = 0.3): dopri5's step collapses before it.
    let mut pole = paper.clone();
    pole.path = PathSpec::expression("s+1/(s-0.3)", "s", "-10").expect("parses");
    pole.initial.gamma = 0.0;
    pole.duration_secs = 5.0;
    // Lee on a path that runs away (a cubic over s − 1): the vehicle diverges.
    let mut runaway = paper.clone();
    runaway.path = PathSpec::expression("s*s*s/(s-1)", "s", "-10").expect("parses");
    runaway.initial.gamma = 0.0;
    runaway.initial.position = [0.0, 10.0, -15.0];
    runaway.controller.kind = ControllerKind::Lee;
    runaway.controller.b1d = Some(HeadingSpec::Fixed([1.0, 0.0, 0.0]));
    runaway.duration_secs = 10.0;
    let mut short = paper.clone();
    short.duration_secs = 0.2;
    for (name, scenario, code, reason) in [
        ("completed", &short, 0, None),
        ("crashed", &fall, 3, Some("hit the ground")),
        ("step-too-coarse", &coarse, 3, Some("dt too coarse")),
        ("step-too-small", &pole, 3, Some("the step fell below")),
        ("diverged", &runaway, 3, Some("diverged")),
    ] {
        let file = dir.join(format!("{name}.toml"));
        let csv = dir.join(format!("{name}.csv"));
        std::fs::write(&file, scenario.to_toml_string().expect("toml")).expect("write");
        let out = bin()
            .arg("simulate")
            .arg(&file)
            .arg("--out")
            .arg(&csv)
            .arg("--quiet")
            .output()
            .expect("run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{name}: stderr {err:?}");
        match reason {
            None => assert!(err.is_empty(), "{name}: {err}"),
            Some(r) => {
                assert!(
                    err.contains(r) && err.contains(" at t = ") && err.lines().count() == 1,
                    "{name}: stderr {err:?} does not give the reason {r:?}"
                );
                let rows = std::fs::read_to_string(&csv).expect("CSV written");
                assert!(
                    rows.lines().count() >= 2,
                    "{name}: the CSV is written up to the stop"
                );
            }
        }
    }
    // figures and compare say the same of the fall.
    let file = dir.join("crashed.toml");
    let out = bin()
        .arg("figures")
        .arg(&file)
        .arg("--out-dir")
        .arg(dir.join("fig"))
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "figures: {err}");
    assert!(err.contains("hit the ground"), "figures: {err}");
    assert!(dir.join("fig").read_dir().expect("figures written").count() > 0);
    let out = bin()
        .arg("compare")
        .arg(&file)
        .args(["--controllers", "paper-limited", "--out-dir"])
        .arg(dir.join("cmp"))
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "compare: {err}");
    assert!(
        err.contains("paper-limited: stopped: the vehicle hit the ground"),
        "compare: {err}"
    );
    assert!(
        dir.join("cmp/summary.csv").exists(),
        "compare wrote its summary"
    );
}

/// Where the controller is undefined at the start (a = 0 of (14) exactly:
/// tests/scenarios/thrust-undefined.toml), the run stops at once: exit 3, and the one row leaves
/// every controller column empty instead of writing zeros that would read as "on the path, no
/// error" (issue 20, item 1).
#[test]
fn a_row_where_the_controller_is_undefined_has_empty_controller_columns() {
    let file = repo().join("tests/scenarios/thrust-undefined.toml");
    let out = bin().arg("simulate").arg(&file).output().expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.contains("thrust") && err.contains("at t = 0 s"),
        "{err}"
    );
    let csv = String::from_utf8_lossy(&out.stdout);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let row: Vec<&str> = lines.next().expect("the row at t = 0").split(',').collect();
    assert_eq!(lines.next(), None, "one row");
    let cell = |name: &str| row[header.iter().position(|c| *c == name).expect(name)];
    for name in ["T", "Td", "e1x", "V4", "n1", "F1", "tau1", "pdx", "r3dz"] {
        assert_eq!(
            cell(name),
            "",
            "column {name} holds {:?}, not computed",
            cell(name)
        );
    }
    assert_eq!(cell("pz"), "3", "the state is written");
}
