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
            Some(1),
            "{to}: expected exit 1, stderr {err:?}"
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
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read"));
    let out = bin()
        .args(["simulate", "assets/scenarios/paper.toml", "--dt", "nan"])
        .current_dir(repo())
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1), "--dt nan must be refused");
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
