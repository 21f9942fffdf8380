//! `rotorpath sweep` as a user runs it.
//!
//! - 500 random starts of the paper scenario (the budget for the default test run) all
//!   converge to ‖e1‖ < 1 cm, held for 1 s, within 60 s; the CSV has a row per run with every
//!   column, and the plot is written.
//! - `--replay INDEX --write-scenario FILE` writes a scenario that reproduces the run exactly:
//!   the row printed from the re-read file equals the sweep's row for that index, digit for
//!   digit, and the file simulates to the same convergence time with the core directly.
//! - The distance scan places each start at each distance, and peak |T| stays bounded as the
//!   distance grows by 100×.
//! - Bad flags fail with one line naming the flag.

use std::path::Path;
use std::process::Output;

use rotorpath_core::{Scenario, Simulation};

use crate::common::{self, bin, repo, scratch};

fn sweep(args: &[&str]) -> Output {
    bin()
        .args(["sweep", "assets/scenarios/paper.toml", "--quiet"])
        .args(args)
        .current_dir(repo())
        .output()
        .expect("run rotorpath sweep")
}

fn stdout_of(out: &Output) -> String {
    common::stdout_of(out, "sweep")
}

/// The CSV as a header and rows of cells (the `# ` lines — format, build, settings, trailer —
/// left out).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("CSV written");
    let mut lines = text.lines().filter(|l| !l.starts_with("# "));
    let header = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("column {name} missing from {header:?}"))
}

#[test]
fn five_hundred_random_starts_all_converge() {
    let dir = scratch("sweep-500");
    let (csv, png) = (dir.join("runs.csv"), dir.join("runs.png"));
    let out = sweep(&[
        "--runs",
        "500",
        "--seed",
        "4",
        "--dt",
        "0.01",
        "--out",
        csv.to_str().expect("utf-8 path"),
        "--plot",
        png.to_str().expect("utf-8 path"),
    ]);
    let summary = stdout_of(&out);
    assert!(
        summary.starts_with("converged 500/500 (100.00%)"),
        "not every run converged: {summary}"
    );
    assert!(
        summary.contains("failures: none"),
        "summary lists failures: {summary}"
    );
    let (header, rows) = read_csv(&csv);
    for name in [
        "index",
        "seed",
        "tilt_deg",
        "distance_m",
        "speed_mps",
        "rate_radps",
        "convergence_secs",
        "peak_thrust_n",
        "peak_tau_radps2",
        "peak_torque_nm",
        "thrust_went_negative",
        "stop",
    ] {
        col(&header, name);
    }
    assert_eq!(rows.len(), 500, "one row per run");
    let (stop, tilt, conv, anti) = (
        col(&header, "stop"),
        col(&header, "tilt_deg"),
        col(&header, "convergence_secs"),
        col(&header, "antipodal"),
    );
    let mut max_tilt = 0.0f64;
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len(), "row {i} has {} cells", r.len());
        assert_eq!(r[0], i.to_string(), "rows must be in index order");
        assert_eq!(r[stop], "converged", "run {i} did not converge: {r:?}");
        let t: f64 = r[conv].parse().expect("convergence time");
        assert!((0.0..=60.0).contains(&t), "run {i}: convergence time {t}");
        max_tilt = max_tilt.max(r[tilt].parse().expect("tilt"));
    }
    assert!(
        max_tilt > 170.0,
        "uniform attitudes must include nearly inverted starts (max tilt {max_tilt}°)"
    );
    let antipodal = rows.iter().filter(|r| r[anti] == "true").count();
    assert!(
        (10..=45).contains(&antipodal),
        "about 5% of 500 runs should start near-antipodal, got {antipodal}"
    );
    let png_len = std::fs::metadata(&png).map(|m| m.len()).unwrap_or(0);
    assert!(png_len > 10_000, "plot missing or empty ({png_len} bytes)");
}

#[test]
fn replay_writes_a_scenario_that_reproduces_the_run_exactly() {
    let dir = scratch("sweep-replay");
    let csv = dir.join("runs.csv");
    let common = ["--seed", "9", "--antipodal-fraction", "0.3"];
    let out = sweep(
        &[
            &common[..],
            &["--runs", "12", "--out", csv.to_str().expect("utf-8 path")],
        ]
        .concat(),
    );
    stdout_of(&out);
    let (header, rows) = read_csv(&csv);
    let conv = col(&header, "convergence_secs");
    // The slowest run, and an antipodal one if there is one.
    let slowest = rows
        .iter()
        .max_by(|a, b| {
            let t = |r: &Vec<String>| r[conv].parse::<f64>().unwrap_or(f64::INFINITY);
            t(a).total_cmp(&t(b))
        })
        .expect("rows");
    let anti = col(&header, "antipodal");
    let mut picks = vec![slowest.clone()];
    picks.extend(rows.iter().find(|r| r[anti] == "true").cloned());
    for row in picks {
        let index = &row[0];
        let file = dir.join(format!("run-{index}.toml"));
        let replay = sweep(
            &[
                &common[..],
                &[
                    "--replay",
                    index,
                    "--write-scenario",
                    file.to_str().expect("utf-8 path"),
                ],
            ]
            .concat(),
        );
        let text = stdout_of(&replay);
        let replayed = text.lines().nth(1).expect("a row after the header");
        assert_eq!(
            replayed,
            row.join(","),
            "the replayed run {index} differs from the sweep's row"
        );
        // The file alone, simulated by the core, converges at the same instant.
        let scenario = Scenario::from_toml_str(&std::fs::read_to_string(&file).expect("written"))
            .expect("the written scenario parses");
        let mut sim = Simulation::new(&scenario).expect("valid");
        let mut below_since = None;
        let t = loop {
            let e1 = sim.control_output().expect("defined").e1.length();
            if e1 < 0.01 {
                // Simulated time at step ends (dopri5's steps are not dt apart).
                let t = sim.time_secs();
                let since = *below_since.get_or_insert(t);
                if t - since >= 1.0 - 1e-6 * scenario.dt_secs {
                    break since;
                }
            } else {
                below_since = None;
            }
            assert_eq!(sim.step(), None, "run {index} stopped early");
        };
        assert_eq!(
            t.to_string(),
            row[conv],
            "run {index}: the file converges at {t} s, the sweep said {}",
            row[conv]
        );
    }
}

#[test]
fn distance_scan_keeps_peak_thrust_bounded() {
    let dir = scratch("sweep-scan");
    let csv = dir.join("scan.csv");
    let png = dir.join("scan.png");
    let out = sweep(&[
        "--distances",
        "1,10,100",
        "--runs",
        "9",
        "--dt",
        "0.01",
        "--out",
        csv.to_str().expect("utf-8 path"),
        "--plot",
        png.to_str().expect("utf-8 path"),
    ]);
    stdout_of(&out);
    let (header, rows) = read_csv(&csv);
    let (dist, thrust, seed, stop) = (
        col(&header, "distance_m"),
        col(&header, "peak_thrust_n"),
        col(&header, "seed"),
        col(&header, "stop"),
    );
    assert_eq!(rows.len(), 9);
    for draw in rows.chunks(3) {
        assert!(
            draw.iter().all(|r| r[seed] == draw[0][seed]),
            "each draw must be seen at each distance"
        );
        let peaks: Vec<f64> = draw
            .iter()
            .map(|r| r[thrust].parse().expect("peak"))
            .collect();
        for (r, want) in draw.iter().zip([1.0, 10.0, 100.0]) {
            let d: f64 = r[dist].parse().expect("distance");
            assert!((d - want).abs() < 1e-6 * want, "distance {d}, want {want}");
            assert_eq!(r[stop], "converged", "scan run did not converge: {r:?}");
        }
        // Bounded actuation: 100× the distance must not mean much more thrust. (The bound
        // m‖a‖ does not grow with ‖e1‖ since σ saturates; 2× leaves room for the different
        // approach transients.)
        assert!(
            peaks[2] < 2.0 * peaks[0].max(peaks[1]),
            "peak |T| grew with distance: {peaks:?} N at 1, 10, 100 m"
        );
    }
    assert!(png.exists(), "scan plot missing");
}

#[test]
fn bad_flags_fail_with_one_line_naming_the_flag() {
    for (args, flag) in [
        (&["--antipodal-fraction", "2"][..], "--antipodal-fraction"),
        (&["--dt", "0.5"][..], "--dt"),
        (&["--tolerance", "0"][..], "--tolerance"),
        (&["--distances", "1,-3"][..], "--distances"),
        (&["--runs", "0"][..], "--runs"),
    ] {
        let out = sweep(args);
        assert!(!out.status.success(), "{args:?} must fail");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: error is not one line: {err}"
        );
        assert!(
            err.contains(flag),
            "{args:?}: error does not name {flag}: {err}"
        );
    }
}

#[test]
fn a_run_out_of_time_is_reported_as_time_limit() {
    // A time limit too short to converge: the run is reported as such, not as converged.
    let out = sweep(&["--replay", "0", "--time-limit", "0.5"]);
    let text = stdout_of(&out);
    let row = text.lines().nth(1).expect("a row");
    assert!(
        row.contains(",time_limit,"),
        "a 0.5 s run cannot converge: {row}"
    );
}

#[test]
fn a_start_that_spins_up_too_fast_is_refined_not_failed() {
    // Run 26 of seed 1 (tests/regressions/paper-sweep-run26-fast-spin.toml) reaches ≈ 220 rad/s:
    // under RK4 at dt = 5 ms the integration diverges, and --refine re-runs it at 1 ms; dopri5
    // (the default) shrinks its step there and converges at once.
    let stop_and_dt = |args: &[&str]| {
        let out = sweep(&[&["--replay", "26", "--seed", "1"][..], args].concat());
        let text = stdout_of(&out);
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .expect("header")
            .split(',')
            .map(String::from)
            .collect();
        let row: Vec<&str> = lines.next().expect("a row").split(',').collect();
        (
            row[col(&header, "stop")].to_string(),
            row[col(&header, "dt_secs")].to_string(),
        )
    };
    assert_eq!(
        stop_and_dt(&["--refine", "0"]),
        ("converged".to_string(), "0.005".to_string()),
        "dopri5 needs no refinement for run 26"
    );
    assert_eq!(
        stop_and_dt(&["--refine", "0", "--method", "rk4"]),
        ("step_too_coarse".to_string(), "0.005".to_string()),
        "without refinement run 26 should stop as step_too_coarse at dt = 5 ms"
    );
    assert_eq!(
        stop_and_dt(&["--method", "rk4"]),
        ("converged".to_string(), "0.001".to_string()),
        "with refinement run 26 should converge at dt = 1 ms"
    );
}

/// A sample of the sweep at the defaults (dopri5 at 1e-9, largest step 5 ms) against the same
/// runs at tolerance 1e-12 and largest step 1 ms: the same stop, the same convergence time to
/// 0.01 s, and the new columns filled in.
#[test]
fn the_default_sweep_agrees_with_a_tight_tolerance_rerun() {
    let dir = scratch("sweep-tight");
    let (a, b) = (dir.join("default.csv"), dir.join("tight.csv"));
    let sample = ["--runs", "24", "--seed", "7", "--time-limit", "30"];
    stdout_of(&sweep(
        &[&sample[..], &["--out", a.to_str().expect("as written")]].concat(),
    ));
    stdout_of(&sweep(
        &[
            &sample[..],
            &[
                "--integrator-tolerance",
                "1e-12",
                "--dt",
                "0.001",
                "--out",
                b.to_str().expect("as written"),
            ],
        ]
        .concat(),
    ));
    let (ha, ra) = read_csv(&a);
    let (hb, rb) = read_csv(&b);
    assert_eq!(ha, hb);
    let (stop, conv) = (col(&ha, "stop"), col(&ha, "convergence_secs"));
    let (method, accepted, min_step) = (
        col(&ha, "method"),
        col(&ha, "accepted_steps"),
        col(&ha, "min_step_secs"),
    );
    let estimate = col(&ha, "error_estimate");
    assert_eq!(ra.len(), 24);
    for (x, y) in ra.iter().zip(&rb) {
        assert_eq!(x[stop], y[stop], "run {}: stop", x[0]);
        if let (Ok(tx), Ok(ty)) = (x[conv].parse::<f64>(), y[conv].parse::<f64>()) {
            assert!(
                (tx - ty).abs() <= 0.01,
                "run {}: converged at {tx} vs {ty} s",
                x[0]
            );
        } else {
            assert_eq!(x[conv], y[conv], "run {}", x[0]);
        }
        assert_eq!(x[method], "dopri5");
        assert!(x[accepted].parse::<u64>().expect("as written") > 0);
        let h: f64 = x[min_step].parse().expect("as written");
        assert!(h > 0.0 && h <= 0.005, "run {}: smallest step {h}", x[0]);
        let e: f64 = x[estimate].parse().expect("as written");
        assert!(e.is_finite() && e >= 0.0);
    }
}

/// `sweep --shard K/N` for every K, then `merge`: the bytes the unsharded `--out` writes. And
/// merge refuses shards that do not make one sweep, writing nothing.
#[test]
fn sweep_shards_merge_to_the_unsharded_file_byte_for_byte() {
    let dir = scratch("sweep-shards");
    let common = ["--runs", "9", "--seed", "3", "--time-limit", "8"];
    let whole = dir.join("whole.csv");
    stdout_of(&sweep(
        &[&common[..], &["--out", whole.to_str().expect("utf-8 path")]].concat(),
    ));
    let mut shards = Vec::new();
    for k in 0..3 {
        let f = dir.join(format!("shard{k}.csv"));
        let kn = format!("{k}/3");
        let out = stdout_of(&sweep(
            &[
                &common[..],
                &["--shard", &kn, "--out", f.to_str().expect("utf-8 path")],
            ]
            .concat(),
        ));
        assert!(
            out.starts_with(&format!("shard {k}/3 (3 of 9 runs): ")),
            "{out}"
        );
        shards.push(f.to_str().expect("utf-8 path").to_string());
    }
    let merge = |files: &[&str], out: &Path| {
        bin()
            .arg("merge")
            .args(files)
            .arg("--out")
            .arg(out)
            .output()
            .expect("merge runs")
    };
    let merged = dir.join("merged.csv");
    // Any order of the shard files.
    let o = merge(&[&shards[2], &shards[0], &shards[1]], &merged);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(&merged).expect("merged"),
        std::fs::read(&whole).expect("whole"),
        "merged sweep shards differ from the unsharded run"
    );

    // A shard of another sweep (another seed), a shard missing, a shard twice.
    let other = dir.join("other.csv");
    stdout_of(&sweep(&[
        "--runs",
        "9",
        "--seed",
        "4",
        "--time-limit",
        "8",
        "--shard",
        "1/3",
        "--out",
        other.to_str().expect("utf-8 path"),
    ]));
    // A shard whose numbers were changed, one cut short of its trailer, one of another build.
    let text = std::fs::read_to_string(&shards[1]).expect("shard");
    let tampered = dir.join("tampered.csv");
    let row = text
        .lines()
        .find(|l| l.starts_with("1,"))
        .expect("run 1's row");
    let cells: Vec<&str> = row.split(',').collect();
    let changed = row.replacen(cells[3], &format!("{}1", cells[3]), 1);
    std::fs::write(&tampered, text.replacen(row, &changed, 1)).expect("write");
    let cut = dir.join("cut.csv");
    std::fs::write(&cut, &text[..text.rfind("# end: ").expect("a trailer")]).expect("write");
    let rebuilt = dir.join("rebuilt.csv");
    let build = text
        .lines()
        .find(|l| l.starts_with("# build: "))
        .expect("a build line");
    // Another build's shard, whole (its trailer made anew over the other build line).
    let mut other_build = text[..text.rfind("# end: ").expect("a trailer")].replacen(
        build,
        "# build: rotorpath 9.9.9 core 0 cli 0",
        1,
    );
    rotorpath_core::provenance::seal(&mut other_build, 3);
    std::fs::write(&rebuilt, other_build).expect("write");
    let path_of = |p: &Path| p.to_str().expect("utf-8 path").to_string();
    let (tampered, cut, rebuilt) = (path_of(&tampered), path_of(&cut), path_of(&rebuilt));
    for (files, what) in [
        (
            vec![
                shards[0].as_str(),
                other.to_str().expect("utf-8 path"),
                shards[2].as_str(),
            ],
            "another sweep",
        ),
        (
            vec![shards[0].as_str(), tampered.as_str(), shards[2].as_str()],
            "a line was changed",
        ),
        (
            vec![shards[0].as_str(), cut.as_str(), shards[2].as_str()],
            "no trailer",
        ),
        (
            vec![shards[0].as_str(), rebuilt.as_str(), shards[2].as_str()],
            "shards of two builds",
        ),
        (vec![shards[0].as_str(), shards[1].as_str()], "missing"),
        (
            vec![shards[0].as_str(), shards[1].as_str(), shards[1].as_str()],
            "both are shard 1/3",
        ),
    ] {
        let out = dir.join("refused.csv");
        let o = merge(&files, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{files:?} merged: {err}");
        assert!(err.contains(what), "{files:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(!out.exists(), "{files:?}: a merge was written");
    }
    // Knowingly, shards of two builds merge (the first's build line, a warning).
    let o = bin()
        .arg("merge")
        .args([&shards[0], &rebuilt, &shards[2]])
        .arg("--allow-mixed-builds")
        .arg("--out")
        .arg(&merged)
        .output()
        .expect("merge runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("9.9.9"));
    assert_eq!(
        std::fs::read(&merged).expect("merged"),
        std::fs::read(&whole).expect("whole"),
        "the rows are the same ones"
    );
    // verify: the whole file and a shard are whole; the tampered and cut ones are not.
    let o = bin()
        .arg("verify")
        .args([whole.to_str().expect("utf-8"), &shards[0]])
        .output()
        .expect("verify runs");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}");
    assert!(
        out.contains("whole: 9 rows") && out.contains("whole: 3 rows"),
        "{out}"
    );
    for (file, what) in [(&tampered, "a line was changed"), (&cut, "no trailer")] {
        let o = bin().arg("verify").arg(file).output().expect("verify runs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{file}: {err}");
        assert!(
            err.contains(what) && err.lines().count() == 1,
            "{file}: {err}"
        );
    }

    // --shard needs --out, and does not go with --plot.
    for (args, what) in [
        (&["--shard", "0/2"][..], "--shard needs --out"),
        (&["--shard", "2/2", "--out", "/tmp/x.csv"][..], "--shard"),
        (
            &[
                "--shard",
                "0/2",
                "--out",
                "/tmp/x.csv",
                "--plot",
                "/tmp/x.png",
            ][..],
            "--plot",
        ),
    ] {
        let o = sweep(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(common::EXIT_BAD_INPUT),
            "{args:?}: {err}"
        );
        assert!(err.contains(what), "{args:?}: {err}");
    }
}
