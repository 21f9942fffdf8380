//! `rotorpath compare` as a user runs it.
//!
//! - On the paper's scenario it writes a CSV per contender, the figure, summary.csv and a table
//!   with a row per contender.
//! - Each CSV is, byte for byte, what `rotorpath simulate` writes for that contender's scenario
//!   (`Contender::scenario`, written to a file).
//! - On the paper's start the paper's controller has T < 0 for a while; paper-limited never.
//! - A contender that cannot fly a scenario is a row with its reason; the others still fly.
//! - Bad input (an unknown name in --controllers, a bad scenario) is one line naming the key,
//!   exit 1, no panic, no files.

use crate::common;

use std::path::Path;
use std::process::Output;

use common::{assert_refused, bin, repo, scratch};
use rotorpath_core::Scenario;
use rotorpath_core::contender::Contender;

const NAMES: [&str; 4] = ["paper", "paper-limited", "lee", "lee-nonnegative"];

fn compare(scenario: &Path, out_dir: &Path, extra: &[&str]) -> Output {
    bin()
        .arg("compare")
        .arg(scenario)
        .arg("--out-dir")
        .arg(out_dir)
        .args(extra)
        .current_dir(repo())
        .output()
        .expect("run rotorpath compare")
}

/// The table of a compare whose contenders all flew (exit 0) or some stopped early or could
/// not fly (exit 3).
fn stdout_of(out: &Output) -> String {
    common::stdout_of_flown(out, "compare")
}

/// summary.csv as (controller, column → cell).
fn summary(dir: &Path) -> Vec<(String, std::collections::HashMap<String, String>)> {
    let text = std::fs::read_to_string(dir.join("summary.csv")).expect("summary.csv written");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    lines
        .map(|l| {
            let cells = split_csv_line(l);
            assert_eq!(cells.len(), header.len(), "row {l:?}");
            (
                cells[0].clone(),
                header.iter().cloned().zip(cells).collect(),
            )
        })
        .collect()
}

/// One CSV line's cells, `"…"` quoting with `""` for a quote.
fn split_csv_line(line: &str) -> Vec<String> {
    let (mut cells, mut cell, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                cell.push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(std::mem::take(&mut cell)),
            _ => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

/// The `T` column of a flight CSV.
fn thrust_column(path: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(path).expect("CSV written");
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    let col = header.split(',').position(|c| c == "T").expect("T column");
    lines
        .map(|l| {
            l.split(',')
                .nth(col)
                .expect("cell")
                .parse()
                .expect("number")
        })
        .collect()
}

#[test]
fn compare_writes_a_csv_each_the_figure_the_summary_and_the_table() {
    let dir = scratch("compare-files");
    let out = compare(Path::new("assets/scenarios/paper.toml"), &dir, &[]);
    let table = stdout_of(&out);
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 2 + 4, "header, rule and a row each: {table}");
    for (line, name) in lines[2..].iter().zip(NAMES) {
        assert!(
            line.starts_with(&format!("| {name} | completed")),
            "row {line:?}"
        );
        let csv = dir.join(format!("{name}.csv"));
        assert_eq!(
            std::fs::read_to_string(&csv)
                .expect("CSV written")
                .lines()
                .count(),
            1 + 1001,
            "{}: header and 10 s every 0.01 s",
            csv.display()
        );
    }
    for f in ["compare.png", "compare.svg"] {
        let len = std::fs::metadata(dir.join(f)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 5_000, "{f} missing or nearly empty ({len} bytes)");
    }
    let svg = std::fs::read_to_string(dir.join("compare.svg")).expect("svg");
    for name in NAMES {
        assert!(svg.contains(name), "the figure's legend lacks {name}");
    }
    assert!(
        svg.contains("r3d"),
        "the attitude panel does not say what it plots"
    );
    let rows = summary(&dir);
    assert_eq!(
        rows.iter().map(|(c, _)| c.as_str()).collect::<Vec<_>>(),
        NAMES
    );
    for (name, row) in &rows {
        assert_eq!(row["stop"], "completed", "{name}");
    }
    assert_eq!(
        rows[0].1["converged"], "true",
        "the paper's controller converges"
    );
}

/// Compare's CSVs of `rel` (shortened to `duration` s) against simulate's for `contenders`.
fn assert_csvs_equal_simulate(name: &str, rel: &str, duration: f64, contenders: &[Contender]) {
    let dir = scratch(name);
    let mut base = Scenario::from_toml_str(&common::read(rel)).expect(rel);
    base.duration_secs = duration;
    let base_file = dir.join("base.toml");
    std::fs::write(&base_file, base.to_toml_string().expect("toml")).expect("write");
    let out_dir = dir.join("out");
    let list = contenders
        .iter()
        .map(|c| c.as_str())
        .collect::<Vec<_>>()
        .join(",");
    stdout_of(&compare(&base_file, &out_dir, &["--controllers", &list]));
    for &c in contenders {
        let file = dir.join(format!("{c}.toml"));
        std::fs::write(&file, c.scenario(&base).to_toml_string().expect("toml")).expect("write");
        let expected = dir.join(format!("{c}-simulate.csv"));
        let status = bin()
            .arg("simulate")
            .arg(&file)
            .arg("--out")
            .arg(&expected)
            .status()
            .expect("run rotorpath simulate");
        assert!(
            status.success() || status.code() == Some(common::EXIT_STOPPED),
            "simulate {c}: {status}"
        );
        let want = std::fs::read(&expected).expect("simulate's CSV");
        let got = std::fs::read(out_dir.join(format!("{c}.csv"))).expect("compare's CSV");
        assert!(
            want.len() > 20_000,
            "{c}: simulate wrote {} bytes",
            want.len()
        );
        assert!(
            got == want,
            "{rel} {c}: compare's CSV differs from simulate's"
        );
    }
}

#[test]
fn each_csv_is_what_simulate_writes_for_the_contenders_scenario() {
    assert_csvs_equal_simulate(
        "compare-bytes",
        "assets/scenarios/paper.toml",
        2.0,
        &Contender::ALL,
    );
    // Lee stops early here (its "tangent" heading meets b3c at 0.33 s): the row at the stop too.
    assert_csvs_equal_simulate(
        "compare-bytes-stop",
        "assets/results/compare/fast.toml",
        0.5,
        &[Contender::Lee],
    );
}

#[test]
fn on_the_paper_start_only_the_unlimited_paper_controller_thrusts_negative() {
    let dir = scratch("compare-negative");
    stdout_of(&compare(
        Path::new("assets/scenarios/paper.toml"),
        &dir,
        &["--controllers", "paper,paper-limited"],
    ));
    let rows = summary(&dir);
    let secs = |i: usize| -> f64 { rows[i].1["negative_thrust_secs"].parse().expect("number") };
    assert_eq!(rows[0].0, "paper");
    assert!(secs(0) > 0.1, "paper: T < 0 for {} s", secs(0));
    assert_eq!(rows[1].0, "paper-limited");
    assert_eq!(secs(1), 0.0, "paper-limited: T < 0 for {} s", secs(1));
    let paper = thrust_column(&dir.join("paper.csv"));
    assert!(paper.iter().any(|&t| t < 0.0), "paper.csv: T never < 0");
    let limited = thrust_column(&dir.join("paper-limited.csv"));
    assert!(
        limited.iter().all(|&t| t >= 0.0),
        "paper-limited.csv: T < 0 in some row"
    );
    assert!(
        !dir.join("lee.csv").exists(),
        "--controllers flew lee anyway"
    );
    // Clipped to non-negative rotor forces, the inverted vehicle's commanded T < 0 leaves no
    // force at all: it falls freely from rest vertically, g t²/2 over the 10 s, and not a
    // millimetre more (dopri5's last step may end past the duration; that state is not judged).
    let lost: f64 = rows[1].1["altitude_lost_m"].parse().expect("number");
    let free_fall = 0.5 * 9.81 * 10.0 * 10.0;
    assert!(
        (lost - free_fall).abs() < 1e-6,
        "paper-limited lost {lost} m in 10 s, free fall is {free_fall} m"
    );
    let end: f64 = rows[1].1["end_secs"].parse().expect("number");
    assert_eq!(end, 10.0, "a completed run ends at its duration");
}

#[test]
fn a_contender_that_cannot_fly_is_a_row_and_the_others_fly() {
    // A fixed point: Lee hovers there, the paper's controller needs p_d' ≠ 0.
    let dir = scratch("compare-cannot-paper");
    let out = compare(
        Path::new("assets/scenarios/lee-case2.toml"),
        &dir,
        &["--duration", "1"],
    );
    assert_eq!(
        out.status.code(),
        Some(common::EXIT_STOPPED),
        "a contender that cannot fly is a run that did not complete"
    );
    let table = stdout_of(&out);
    let row = |name: &str| {
        table
            .lines()
            .find(|l| l.starts_with(&format!("| {name} |")))
            .unwrap_or_else(|| panic!("no row for {name}: {table}"))
            .to_owned()
    };
    for name in ["paper", "paper-limited"] {
        assert!(
            row(name).contains("cannot fly: path:") && row(name).contains("p_d' = 0"),
            "{}",
            row(name)
        );
        assert!(!dir.join(format!("{name}.csv")).exists());
    }
    for name in ["lee", "lee-nonnegative"] {
        assert!(row(name).contains("| completed, 1 s |"), "{}", row(name));
        assert!(dir.join(format!("{name}.csv")).exists());
    }
    // A vertical climb: the paper's controller follows it, Lee's "tangent" heading is undefined.
    let dir = scratch("compare-cannot-lee");
    let table = stdout_of(&compare(
        Path::new("assets/scenarios/climb.toml"),
        &dir,
        &["--duration", "1"],
    ));
    for name in ["lee", "lee-nonnegative"] {
        let line = table
            .lines()
            .find(|l| l.starts_with(&format!("| {name} |")))
            .expect("row");
        assert!(
            line.contains("cannot fly: controller.b1d: \"tangent\""),
            "{line}"
        );
    }
    let rows = summary(&dir);
    assert_eq!(rows[2].1["stop"], "cannot_fly");
    assert!(
        rows[2].1["reason"].contains("controller.b1d"),
        "{:?}",
        rows[2]
    );
    assert_eq!(rows[0].1["stop"], "completed");
}

#[test]
fn bad_input_is_one_line_naming_the_key_and_exit_1() {
    let dir = scratch("compare-bad");
    for (list, key) in [
        ("paper,pid", "--controllers"),
        ("lee,lee", "--controllers"),
        ("", "--controllers"),
    ] {
        let out_dir = dir.join("out");
        let out = compare(
            Path::new("assets/scenarios/paper.toml"),
            &out_dir,
            &["--controllers", list],
        );
        assert_refused(&out, key, &format!("--controllers {list:?}"));
        assert!(!out_dir.exists(), "{list:?}: wrote files despite the error");
    }
    for (what, toml, key) in common::bad_lee_scenarios() {
        let file = dir.join("bad.toml");
        std::fs::write(&file, toml).expect("write");
        let out_dir = dir.join("out");
        let out = compare(&file, &out_dir, &[]);
        assert_refused(&out, key, what);
        assert!(!out_dir.exists(), "{what}: wrote files despite the error");
    }
}
