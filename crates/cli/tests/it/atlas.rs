//! `rotorpath atlas` and `rotorpath merge` as a user runs them: deterministic rows, shards that
//! merge to the unsharded file byte for byte, the cells the core computes, bad input refused.

use std::path::Path;
use std::process::{Command, Output};

use rotorpath_core::atlas::Atlas;
use rotorpath_core::contender::Contender;
use rotorpath_core::outcome::Convergence;

use crate::common::{self, scratch};

/// The binary, run from the repository's root (the grids name `assets/…` files).
fn bin() -> Command {
    let mut c = common::bin();
    c.current_dir(common::repo());
    c
}

/// A small, quick atlas: 3 tilts × 2 values of k1, paper and Lee, 20 s at most per cell.
const GRID: [&str; 10] = [
    "atlas",
    "assets/scenarios/paper.toml",
    "--x",
    "tilt:0:180:3",
    "--y",
    "k1:0.8:1.2:2",
    "--controller",
    "paper,lee",
    "--time-limit",
    "20",
];

fn atlas(extra: &[&str]) -> Output {
    bin()
        .args(GRID)
        .args(["--quiet"])
        .args(extra)
        .output()
        .expect("rotorpath runs")
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "rotorpath failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn shards_merge_to_the_unsharded_file_byte_for_byte() {
    let dir = scratch("atlas-shards");
    let whole = dir.join("whole.csv");
    ok(&atlas(&["--out", whole.to_str().expect("utf-8")]));
    let text = read(&whole);
    assert!(text.starts_with("# rotorpath atlas v2\n"), "{text}");
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), 1 + 3 * 2 * 2, "columns + 12 rows:\n{text}");
    assert!(rows[1].starts_with("paper,0,0,"), "{}", rows[1]);
    assert!(rows[12].starts_with("lee,2,1,"), "{}", rows[12]);

    let mut shards = Vec::new();
    for k in 0..3 {
        let p = dir.join(format!("shard{k}.csv"));
        ok(&atlas(&[
            "--shard",
            &format!("{k}/3"),
            "--out",
            p.to_str().expect("utf-8"),
        ]));
        assert!(read(&p).contains(&format!("# shard: {k}/3\n")));
        shards.push(p);
    }
    let merged = dir.join("merged.csv");
    // Shards in any order.
    let o = bin()
        .args(["merge"])
        .args([&shards[2], &shards[0], &shards[1]])
        .arg("--out")
        .arg(&merged)
        .output()
        .expect("merge runs");
    ok(&o);
    assert_eq!(
        read(&merged),
        text,
        "merged shards differ from the unsharded run"
    );

    // A run is deterministic: the same bytes again, with one thread.
    let again = dir.join("again.csv");
    ok(&atlas(&[
        "--threads",
        "1",
        "--out",
        again.to_str().expect("utf-8"),
    ]));
    assert_eq!(read(&again), text, "a rerun changed the rows");
}

#[test]
fn a_cell_is_the_cores_verdict_for_that_start() {
    let dir = scratch("atlas-core");
    let out = dir.join("a.csv");
    ok(&atlas(&["--out", out.to_str().expect("utf-8")]));
    let text = read(&out);
    let mut scenario = rotorpath_core::Scenario::from_toml_str(&read(
        &common::repo().join("assets/scenarios/paper.toml"),
    ))
    .expect("paper.toml");
    // What `--dt 0.005` sets: RK4's step and dopri5's largest.
    scenario.dt_secs = 0.005;
    scenario.integrator.max_step = Some(0.005);
    scenario.duration_secs = 20.0;
    let a = Atlas {
        scenario,
        x: "tilt:0:180:3".parse().expect("axis"),
        y: "k1:0.8:1.2:2".parse().expect("axis"),
        controllers: vec![Contender::Paper, Contender::Lee],
        convergence: Convergence {
            time_limit_secs: 20.0,
            ..Convergence::default()
        },
        refine: 2,
    };
    let rows: Vec<&str> = text
        .lines()
        .skip_while(|l| l.starts_with('#'))
        .skip(1)
        .filter(|l| !l.starts_with("# end: "))
        .collect();
    assert_eq!(rows.len(), a.len(), "a row per cell");
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(
            *row,
            a.cell(k).row(),
            "row {k} differs from the core's cell"
        );
    }
    assert!(
        text.starts_with(&a.header()),
        "header differs from the core's"
    );
    // The paper's start (tilt 180) converges under the paper's controller.
    assert!(
        rows[4].starts_with("paper,2,0,180,0.8,converged,"),
        "{}",
        rows[4]
    );
}

#[test]
fn merge_refuses_what_does_not_belong() {
    let dir = scratch("atlas-refuse");
    let p = |n: &str| dir.join(n);
    let path = |n: &str| p(n).to_str().expect("utf-8").to_string();
    ok(&atlas(&["--shard", "0/2", "--out", &path("a0.csv")]));
    ok(&atlas(&["--shard", "1/2", "--out", &path("a1.csv")]));
    let other = bin()
        .args(GRID)
        .args([
            "--quiet",
            "--dt",
            "0.004",
            "--shard",
            "1/2",
            "--out",
            &path("b1.csv"),
        ])
        .output()
        .expect("runs");
    ok(&other);
    std::fs::write(
        p("cut.csv"),
        read(&p("a1.csv"))
            .lines()
            .take(9)
            .collect::<Vec<_>>()
            .join("\n")
            + "\n",
    )
    .expect("write");
    // A shard whose numbers were changed, and one of the format before the trailer.
    let a1 = read(&p("a1.csv"));
    let row = a1
        .lines()
        .find(|l| l.starts_with("paper,") || l.starts_with("lee,"))
        .expect("a row");
    std::fs::write(
        p("tampered.csv"),
        a1.replacen(row, &row.replacen(",", ",1", 2), 1),
    )
    .expect("write");
    let v1 = a1
        .replacen("# rotorpath atlas v2\n", "# rotorpath atlas v1\n", 1)
        .lines()
        .filter(|l| !l.starts_with("# build: ") && !l.starts_with("# end: "))
        .collect::<Vec<_>>()
        .join("\n")
        + "\n";
    std::fs::write(p("v1.csv"), v1).expect("write");
    let merge = |files: &[&str]| {
        bin()
            .arg("merge")
            .args(files.iter().map(|f| p(f)))
            .arg("--out")
            .arg(p("m.csv"))
            .output()
            .expect("merge runs")
    };
    for (files, what) in [
        (&["a0.csv", "b1.csv"][..], "another atlas"),
        (&["a0.csv"][..], "missing"),
        (&["a0.csv", "a0.csv"][..], "both are shard 0/2"),
        (&["a0.csv", "cut.csv"][..], "no trailer"),
        (&["a0.csv", "tampered.csv"][..], "a line was changed"),
        (&["a0.csv", "v1.csv"][..], "format v1"),
        (&["a0.csv", "nothing.csv"][..], "cannot read"),
    ] {
        let o = merge(files);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{files:?} merged: {err}");
        assert!(
            err.contains(what) && err.lines().count() == 1,
            "{files:?}: {err}"
        );
        assert!(
            !p("m.csv").exists(),
            "{files:?}: a partial merge was written"
        );
    }
}

#[test]
fn bad_grids_and_shards_get_one_line_and_exit_1() {
    let base = ["atlas", "assets/scenarios/paper.toml", "--quiet"];
    for (args, what) in [
        (
            &["--x", "spin:0:1:4", "--y", "k1:1:2:2"][..],
            "unknown axis",
        ),
        (
            &["--x", "tilt:90:10:4", "--y", "k1:1:2:2"][..],
            "LO must be below HI",
        ),
        (
            &["--x", "tilt:0:180:0", "--y", "k1:1:2:2"][..],
            "N must be within",
        ),
        (
            &["--x", "tilt:0:180:9999", "--y", "k1:1:2:2"][..],
            "N must be within",
        ),
        (
            &["--x", "tilt:0:180:4", "--y", "tilt:0:90:2"][..],
            "both vary",
        ),
        (
            &[
                "--x",
                "tilt:0:180:2",
                "--y",
                "k1:1:2:2",
                "--controller",
                "pid",
            ][..],
            "unknown controller",
        ),
        (
            &[
                "--x",
                "tilt:0:180:2",
                "--y",
                "k1:1:2:2",
                "--shard",
                "2/2",
                "--out",
                "/tmp/x",
            ][..],
            "K/N",
        ),
        (
            &["--x", "tilt:0:180:2", "--y", "k1:1:2:2", "--shard", "0/2"][..],
            "needs --out",
        ),
    ] {
        let o = bin().args(base).args(args).output().expect("runs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(common::EXIT_BAD_INPUT),
            "{args:?} accepted: {err}"
        );
        assert!(
            err.contains(what) && err.lines().count() == 1,
            "{args:?}: {err}"
        );
    }
}

/// The cells at the default integrator (dopri5 at 1e-9, 5 ms largest step) against a much
/// tighter rerun (1e-12, 1 ms): the same stop and the same convergence time to 0.01 s — the
/// accuracy the atlas's columns claim.
#[test]
fn cells_at_defaults_match_a_tight_tolerance_rerun() {
    let dir = scratch("atlas-tight");
    let (loose, tight) = (dir.join("loose.csv"), dir.join("tight.csv"));
    ok(&atlas(&["--out", loose.to_str().expect("utf-8")]));
    ok(&atlas(&[
        "--integrator-tolerance",
        "1e-12",
        "--dt",
        "0.001",
        "--out",
        tight.to_str().expect("utf-8"),
    ]));
    let rows = |p: &Path| -> Vec<Vec<String>> {
        read(p)
            .lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    };
    let (a, b) = (rows(&loose), rows(&tight));
    assert_eq!(a.len(), 12);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(&x[..6], &y[..6], "cell and stop differ: {x:?} vs {y:?}");
        assert_eq!(x[12], "dopri5", "method column: {x:?}");
        let accepted: u64 = x[13].parse().expect("accepted_steps");
        assert!(accepted > 0, "{x:?}");
        if x[5] == "converged" {
            let (t1, t2): (f64, f64) = (
                x[6].parse().expect("convergence_secs"),
                y[6].parse().expect("convergence_secs"),
            );
            assert!(
                (t1 - t2).abs() <= 0.01,
                "{}: {t1} s vs {t2} s at 1e-12",
                x[..3].join(",")
            );
        }
    }
}
