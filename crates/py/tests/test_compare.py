"""rotorpath.compare: each contender's CSV and summary.csv, the CLI's bytes."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import rotorpath
from conftest import REPO

PAPER = REPO / "assets" / "scenarios" / "paper.toml"
NOISY = REPO / "assets" / "results" / "realworld" / "noise-1.toml"


def cli_compare(cli, tmp_path, scenario, *flags):
    out = tmp_path / "compare"
    r = subprocess.run(
        [str(cli), "compare", str(scenario), "--out-dir", str(out), *flags], capture_output=True
    )
    assert r.returncode in (0, 3), r.stderr.decode()
    return out


@pytest.mark.parametrize("scenario", [PAPER, NOISY], ids=["paper", "noise-1"])
def test_the_comparison_is_the_clis_files(cli, tmp_path, scenario):
    out = cli_compare(cli, tmp_path, scenario, "--duration", "4", "--tolerance", "0.05")
    ours = rotorpath.compare(rotorpath.Scenario.from_file(scenario), duration=4, tolerance=0.05)
    assert ours.controllers == ["paper", "paper-limited", "lee", "lee-nonnegative"]
    assert ours.summary_text == (out / "summary.csv").read_text()
    for name in ours.controllers:
        assert ours[name].to_csv() == (out / f"{name}.csv").read_text(), name
    assert set(ours.flights) == set(ours.controllers)
    assert ours.cannot_fly == {}


def test_the_summary_columns_are_the_files_rows():
    ours = rotorpath.compare(rotorpath.Scenario.shipped("paper"), controllers="lee,paper", duration=3)
    lines = ours.summary_text.splitlines()
    assert lines[0].split(",") == rotorpath.CompareResult.summary_column_names()
    cols = ours.summary()
    assert cols["controller"] == ["lee", "paper"]
    for i, line in enumerate(lines[1:]):
        for name, field in zip(lines[0].split(","), line.split(",")):
            value = cols[name][i]
            if isinstance(value, str):
                assert value == field, name
            elif isinstance(value, (bool, np.bool_)):
                assert str(bool(value)).lower() == field, name
            elif field == "":
                assert np.isnan(value), name
            else:
                assert value == float(field), name


def test_a_contender_that_cannot_fly_has_a_reason_and_a_row(cli, tmp_path):
    # Lee's case 2 is a fixed point: Lee hovers there, the paper's controller needs p_d' ≠ 0.
    case2 = REPO / "assets" / "scenarios" / "lee-case2.toml"
    out = cli_compare(cli, tmp_path, case2, "--duration", "1")
    ours = rotorpath.compare(rotorpath.Scenario.from_file(case2), duration=1)
    assert ours.summary_text == (out / "summary.csv").read_text()
    assert set(ours.cannot_fly) == {"paper", "paper-limited"}
    assert "p_d' = 0" in ours.cannot_fly["paper"]
    assert list(ours.flights) == ["lee", "lee-nonnegative"]
    for name in ours.flights:
        assert ours[name].to_csv() == (out / f"{name}.csv").read_text(), name
    assert ours.summary()["stop"][:2] == ["cannot_fly", "cannot_fly"]
    with pytest.raises(KeyError, match="paper cannot fly"):
        ours["paper"]
    with pytest.raises(KeyError, match="not compared"):
        rotorpath.compare(rotorpath.Scenario.from_file(case2), controllers="lee", duration=1)["paper"]


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(controllers="pid"), "unknown controller"),
        (dict(controllers="lee,lee"), "listed twice"),
        (dict(tolerance=-1.0), "tolerance: must be"),
        (dict(hold=float("nan")), "hold: must be"),
        (dict(threads=0), "threads"),
    ],
)
def test_bad_options_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        rotorpath.compare(rotorpath.Scenario.shipped("paper"), duration=1, **kwargs)


def test_bad_overrides_raise_scenario_errors():
    with pytest.raises(rotorpath.ScenarioError) as e:
        rotorpath.compare(rotorpath.Scenario.shipped("paper"), dt=-1.0)
    assert e.value.key == "dt"


def test_compare_wants_a_scenario():
    with pytest.raises(TypeError):
        rotorpath.compare("paper")
