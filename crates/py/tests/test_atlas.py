"""rotorpath.atlas: the CLI's file, row for row, in parallel, with progress and errors."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import rotorpath
from conftest import REPO

PAPER = REPO / "assets" / "scenarios" / "paper.toml"
OPTIONS = dict(x="tilt:0:180:3", y="speed:0:4:2", controller="paper,lee", time_limit=10.0)
FLAGS = ["--x", "tilt:0:180:3", "--y", "speed:0:4:2", "--controller", "paper,lee", "--time-limit", "10"]


@pytest.fixture(scope="module")
def ours():
    return rotorpath.atlas(rotorpath.Scenario.from_file(PAPER), progress=False, **OPTIONS)


def test_the_atlas_is_the_clis_file(cli, tmp_path, ours):
    out = tmp_path / "atlas.csv"
    subprocess.run([str(cli), "atlas", str(PAPER), *FLAGS, "--out", str(out), "--quiet"], check=True, capture_output=True)
    # Byte for byte, header (the same build line: the same core sources) and trailer included.
    assert out.read_text() == ours.text
    assert len(ours) == 12 and ours.shape == (3, 2) and ours.controllers == ["paper", "lee"]


def test_the_columns_are_the_files_rows(ours):
    lines = [x for x in ours.text.splitlines() if not x.startswith("#")]
    assert lines[0].split(",") == rotorpath.AtlasResult.column_names()
    cols = ours.columns()
    for i, line in enumerate(lines[1:]):
        fields = line.split(",")
        for name, field in zip(lines[0].split(","), fields):
            value = cols[name][i]
            if isinstance(value, str):
                assert value == field, name
            elif field == "":
                assert np.isnan(value) or value == -1, name
            elif name in ("ix", "iy", "accepted_steps", "rejected_steps"):
                assert value == int(field), name
            else:
                assert value == float(field), name


def test_threads_and_shards_give_the_same_rows(ours):
    s = rotorpath.Scenario.from_file(PAPER)
    one = rotorpath.atlas(s, progress=False, threads=1, **OPTIONS)
    assert one.text == ours.text
    shard = rotorpath.atlas(s, progress=False, shard="1/3", **OPTIONS)
    assert "# shard: 1/3" in shard.text
    rows = [x for x in ours.text.splitlines() if not x.startswith("#")][1:]
    assert [x for x in shard.text.splitlines() if not x.startswith("#")][1:] == rows[1::3]


def test_progress_is_reported_and_its_errors_stop_the_atlas():
    s = rotorpath.Scenario.from_file(PAPER)
    calls = []
    rotorpath.atlas(s, progress=lambda done, total: calls.append((done, total)), **OPTIONS)
    assert calls[-1] == (12, 12)
    assert all(d <= t for d, t in calls)
    # An atlas done before the first report still ends with (total, total).
    calls.clear()
    rotorpath.atlas(s, progress=lambda d, t: calls.append((d, t)), x="tilt:0:10:1", y="speed:0:1:1", time_limit=0.5, hold=0.1)
    assert calls and calls[-1] == (1, 1)

    def stop(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        rotorpath.atlas(s, progress=stop, x="tilt:0:180:8", y="speed:0:8:8", time_limit=30.0)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(x="tilt:0:180", y="speed:0:4:2"), "x: axis"),
        (dict(x="tilt:0:180:3", y="warp:0:4:2"), "y: axis"),
        (dict(x="tilt:0:180:3", y="tilt:0:4:2"), "both vary"),
        (dict(x="tilt:0:180:3", y="speed:0:4:2", controller="pid"), "controller"),
        (dict(x="tilt:0:180:3", y="speed:0:4:2", controller=["lee", "lee"]), "twice"),
        (dict(x="tilt:0:180:3", y="speed:0:4:2", shard="3/3"), "shard"),
        (dict(x="tilt:0:180:3", y="speed:0:4:2", threads=0), "threads"),
        (dict(x="tilt:0:180:3", y="speed:0:4:2", tolerance=-1.0), "toleran"),
        (dict(x="tilt:0:180:3", y="speed:0:4:2", dt=1.0), "dt"),
    ],
)
def test_bad_options_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        rotorpath.atlas(rotorpath.Scenario.shipped("paper"), progress=False, **kwargs)


def test_atlas_wants_a_scenario():
    with pytest.raises(TypeError):
        rotorpath.atlas("paper", x="tilt:0:180:3", y="speed:0:4:2", progress=False)
    with pytest.raises(TypeError):
        rotorpath.atlas(rotorpath.Scenario.shipped("paper"), x="tilt:0:180:3", y="speed:0:4:2", progress=3)
