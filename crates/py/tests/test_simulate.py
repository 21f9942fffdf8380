"""rotorpath.simulate: the CLI's CSV, bit for bit, for every shipped scenario."""

from __future__ import annotations

import re
import subprocess

import numpy as np
import pytest

import rotorpath
from conftest import REPO, SCENARIOS, assert_releases_the_gil


def cli_csv(cli, path, *flags):
    """``rotorpath simulate`` with the summary on stderr: (stdout bytes, stderr text)."""
    r = subprocess.run([str(cli), "simulate", str(path), *flags], capture_output=True, check=True)
    return r.stdout, r.stderr.decode()


def data_part(csv_bytes: bytes) -> bytes:
    """The header and rows (any trailing ``#`` lines a later CLI may add are not data)."""
    lines = csv_bytes.split(b"\n")
    while lines and (lines[-1] == b"" or lines[-1].startswith(b"#")):
        lines.pop()
    return b"\n".join(lines) + b"\n"


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_simulate_is_the_clis_csv_bit_for_bit(cli, path):
    flight = rotorpath.simulate(rotorpath.Scenario.from_file(path))
    out, err = cli_csv(cli, path)
    ours = flight.to_csv().encode()
    assert data_part(out) == ours
    # The arrays hold the very numbers the CSV's cells read back as.
    lines = ours.decode().splitlines()
    assert lines[0].split(",") == flight.columns
    table = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    assert table.shape == (len(flight), len(flight.columns))
    assert np.array_equal(table, flight.to_numpy())
    for j, name in enumerate(flight.columns):
        assert np.array_equal(flight[name], table[:, j])
        assert flight[name].dtype == np.float64
    # The integrator's accounting is the CLI's summary line's.
    stats = flight.step_stats
    if stats["method"] == "dopri5":
        m = re.search(r"(\d+) steps accepted, (\d+) rejected", err)
        assert m, err
        assert (stats["accepted"], stats["rejected"]) == (int(m[1]), int(m[2]))
    else:
        m = re.search(r"rk4: (\d+) steps of", err)
        assert m, err
        assert stats["accepted"] == int(m[1])
    if flight.stop_reason != "completed":
        assert flight.stop_message in err


def test_the_clis_options_as_keywords(cli):
    path = next(p for p in SCENARIOS if p.stem == "paper")
    flags = ["--duration", "2", "--dt", "0.002", "--method", "rk4", "--quiet"]
    out, _ = cli_csv(cli, path, *flags)
    flight = rotorpath.simulate(
        rotorpath.Scenario.from_file(path), duration=2, dt=0.002, method="rk4"
    )
    assert data_part(out) == flight.to_csv().encode()
    assert flight.step_stats["accepted"] == 1000
    out, _ = cli_csv(cli, path, "--integrator-tolerance", "1e-6", "--quiet")
    flight = rotorpath.simulate(rotorpath.Scenario.from_file(path), integrator_tolerance=1e-6)
    assert data_part(out) == flight.to_csv().encode()


def test_columns_by_name_and_attribute():
    f = rotorpath.simulate(rotorpath.Scenario.shipped("paper"), duration=1)
    assert f.columns == rotorpath.CSV_HEADER.split(",")
    assert np.array_equal(f.px, f["px"])
    assert "gamma" in f and "nope" not in f
    assert f.t[0] == 0.0 and f.t[-1] == 1.0
    assert f.stop_reason == "completed"
    assert set(f.step_stats) == {
        "method", "tolerance", "accepted", "rejected", "min_step_secs", "max_step_secs",
        "error_estimate",
    }
    with pytest.raises(KeyError):
        f["nope"]
    with pytest.raises(AttributeError):
        f.nope


def test_to_pandas_when_pandas_is_there():
    pd = pytest.importorskip("pandas")
    f = rotorpath.simulate(rotorpath.Scenario.shipped("paper"), duration=0.5)
    df = f.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == f.columns
    assert np.array_equal(df["pz"].to_numpy(), f.pz)


@pytest.mark.parametrize(
    "kwargs, error, key",
    [
        ({"dt": -1.0}, rotorpath.ScenarioError, "dt"),
        ({"duration": float("nan")}, rotorpath.ScenarioError, "duration"),
        ({"method": "euler"}, ValueError, None),
        ({"integrator_tolerance": 0.0}, rotorpath.ScenarioError, "integrator.tolerance"),
    ],
)
def test_bad_options_raise(kwargs, error, key):
    with pytest.raises(error) as e:
        rotorpath.simulate(rotorpath.Scenario.shipped("paper"), **kwargs)
    if key is not None:
        assert e.value.key == key


def test_simulate_wants_a_scenario():
    with pytest.raises(TypeError, match="rotorpath.Scenario"):
        rotorpath.simulate("assets/scenarios/paper.toml")
    with pytest.raises(TypeError):
        rotorpath.simulate()


def test_simulate_releases_the_gil():
    s = rotorpath.Scenario.shipped("paper")
    assert_releases_the_gil(lambda: rotorpath.simulate(s, duration=120, method="rk4"), "simulation")


def test_a_value_not_computed_is_nan_and_an_empty_cell(cli):
    """Where the controller is undefined at the start (a = 0 of (14) exactly: the downward
    vertical line, kgamma = 20 and the speed error that makes the timing law's acceleration g;
    tests/scenarios/thrust-undefined.toml), the run stops at once and its one row has no
    controller value: NaN in the arrays, an empty cell in to_csv(), as the CLI writes it; the
    state is there."""
    path = REPO / "tests" / "scenarios" / "thrust-undefined.toml"
    scenario = rotorpath.Scenario.from_file(path)
    flight = rotorpath.simulate(scenario)
    assert flight.stop_reason == "thrust_undefined"
    for name in ("T", "Td", "e1x", "V4", "n1", "F1", "tau1", "pdx"):
        assert np.isnan(flight[name][0]), f"{name} = {flight[name][0]}, not computed"
    assert flight["pz"][0] == 3.0
    r = subprocess.run([str(cli), "simulate", str(path)], capture_output=True)
    assert r.returncode == 3, r.stderr
    assert data_part(r.stdout) == flight.to_csv().encode()
    assert ",,," in flight.to_csv()
