"""rotorpath.sweep: the CLI's file, row for row, in parallel, with progress, replays and errors."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import rotorpath
from conftest import REPO, assert_releases_the_gil

PAPER = REPO / "assets" / "scenarios" / "paper.toml"
# A quarter near-antipodal (within 5°), so the cone's draw is in the comparison too.
OPTIONS = dict(runs=12, seed=7, time_limit=10.0, antipodal_fraction=0.25, antipodal_deg=5.0)
FLAGS = ["--runs", "12", "--seed", "7", "--time-limit", "10", "--antipodal-fraction", "0.25", "--antipodal-deg", "5"]


def cli_sweep(cli, tmp_path, *flags):
    out = tmp_path / "sweep.csv"
    r = subprocess.run(
        [str(cli), "sweep", str(PAPER), *flags, "--out", str(out), "--quiet"], check=True, capture_output=True
    )
    return out.read_text(), r.stdout.decode()


@pytest.fixture(scope="module")
def ours():
    return rotorpath.sweep(rotorpath.Scenario.from_file(PAPER), progress=False, **OPTIONS)


def test_the_sweep_is_the_clis_file(cli, tmp_path, ours):
    text, stdout = cli_sweep(cli, tmp_path, *FLAGS)
    # Byte for byte, header (the same build line: the same core sources) and trailer included.
    assert ours.text == text
    assert len(ours) == 12
    # The summary line is the CLI's but for the speed (time, threads, runs/s) at its end.
    assert ours.summary.split("; 12 runs in")[0] == stdout.strip().split("; 12 runs in")[0]


def test_the_distance_scan_is_the_clis_file(cli, tmp_path):
    s = rotorpath.Scenario.from_file(PAPER)
    ours = rotorpath.sweep(s, progress=False, runs=4, distances=[1, 30], time_limit=5.0, method="rk4")
    text, _ = cli_sweep(cli, tmp_path, "--runs", "4", "--distances", "1,30", "--time-limit", "5", "--method", "rk4")
    assert ours.text == text
    assert "distances [1,30]" in ours.text


def test_the_columns_are_the_files_rows(ours):
    lines = [x for x in ours.text.splitlines() if not x.startswith("#")]
    assert lines[0].split(",") == rotorpath.SweepResult.column_names()
    cols = ours.columns()
    assert set(cols) == set(lines[0].split(","))
    for i, line in enumerate(lines[1:]):
        for name, field in zip(lines[0].split(","), line.split(",")):
            value = cols[name][i]
            if isinstance(value, str):
                assert value == field, name
            elif isinstance(value, (bool, np.bool_)):
                assert str(bool(value)).lower() == field, name
            elif field == "":
                assert np.isnan(value), name
            elif name in ("index", "seed", "accepted_steps", "rejected_steps"):
                assert value == int(field), name
            else:
                assert value == float(field), name
    assert cols["antipodal"].any(), "a quarter of the runs should be near-antipodal"


def test_threads_and_shards_give_the_same_rows(ours):
    s = rotorpath.Scenario.from_file(PAPER)
    one = rotorpath.sweep(s, progress=False, threads=1, **OPTIONS)
    assert one.text == ours.text
    shard = rotorpath.sweep(s, progress=False, shard="1/3", **OPTIONS)
    assert "# shard: 1/3" in shard.text
    rows = [x for x in ours.text.splitlines() if not x.startswith("#")][1:]
    assert [x for x in shard.text.splitlines() if not x.startswith("#")][1:] == rows[1::3]


def test_a_run_is_the_clis_replay_file(cli, tmp_path, ours):
    written = tmp_path / "run.toml"
    r = subprocess.run(
        [str(cli), "sweep", str(PAPER), *FLAGS, "--replay", "5", "--write-scenario", str(written)],
        check=True,
        capture_output=True,
    )
    run = ours.scenario(5)
    assert run.to_toml() == written.read_text()
    # Flying that scenario to the sweep's judgement gives the sweep's row.
    row = [x for x in ours.text.splitlines() if x.startswith("5,")][0]
    assert r.stdout.decode().splitlines()[1] == row
    with pytest.raises(IndexError, match="not a run"):
        ours.scenario(12)


def test_progress_is_reported_and_its_errors_stop_the_sweep():
    s = rotorpath.Scenario.from_file(PAPER)
    calls = []
    rotorpath.sweep(s, progress=lambda done, total: calls.append((done, total)), runs=6, time_limit=5.0)
    assert calls[-1] == (6, 6)
    assert all(d <= t for d, t in calls)

    def stop(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        rotorpath.sweep(s, progress=stop, runs=400)


def test_the_sweep_releases_the_gil():
    s = rotorpath.Scenario.shipped("paper")
    assert_releases_the_gil(lambda: rotorpath.sweep(s, progress=False, runs=40, threads=1), "sweep")


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(runs=0), "runs: must be at least 1"),
        (dict(radius=-1.0), "radius: must be a finite number ≥ 0"),
        (dict(speed=float("nan")), "speed: must be"),
        (dict(antipodal_fraction=1.5), "antipodal_fraction: must be in"),
        (dict(distances=[10.0, -1.0]), "distances: every distance"),
        (dict(tolerance=0.0), "tolerance: must be"),
        (dict(hold=-1.0), "hold: must be"),
        (dict(dt=1.0), "dt: must be at most"),
        (dict(time_limit=float("inf")), "time_limit: must be"),
        (dict(method="euler"), "method"),
        (dict(shard="3/3"), "shard"),
        (dict(threads=0), "threads"),
    ],
)
def test_bad_options_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        rotorpath.sweep(rotorpath.Scenario.shipped("paper"), progress=False, **kwargs)


def test_the_sweep_wants_a_scenario():
    with pytest.raises(TypeError):
        rotorpath.sweep("paper", progress=False)
    with pytest.raises(TypeError):
        rotorpath.sweep(rotorpath.Scenario.shipped("paper"), progress=3)
