"""rotorpath.Scenario: every way in and out, and its errors."""

from __future__ import annotations

import pytest

import rotorpath
from conftest import SCENARIOS


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_every_shipped_file_reads_and_round_trips(path):
    s = rotorpath.Scenario.from_file(path)
    assert rotorpath.Scenario.from_toml(path.read_text()) == s
    assert rotorpath.Scenario.from_toml(s.to_toml()) == s
    assert rotorpath.Scenario.from_dict(s.to_dict()) == s


def test_shipped_names_match_the_files():
    names = set(rotorpath.Scenario.shipped_names())
    for path in SCENARIOS:
        if path.parent.name == "scenarios":
            assert path.stem in names
            assert rotorpath.Scenario.shipped(path.stem) == rotorpath.Scenario.from_file(path)


def test_a_dict_with_numpy_values_and_none_reads():
    np = pytest.importorskip("numpy")
    d = rotorpath.Scenario.shipped("paper").to_dict()
    d["initial"]["position"] = np.array([-2.0, 10.0, -10.0])
    d["vehicle"]["mass"] = np.float64(4.76)
    d["sensors"] = None  # left out: the default
    assert rotorpath.Scenario.from_dict(d) == rotorpath.Scenario.shipped("paper")


def test_errors_carry_the_key_path_and_message():
    d = rotorpath.Scenario.shipped("paper").to_dict()
    d["gains"]["k1"] = -1.0
    with pytest.raises(rotorpath.ScenarioError) as e:
        rotorpath.Scenario.from_dict(d)
    assert e.value.key == "gains.k1"
    assert "must be > 0" in e.value.message
    assert str(e.value).startswith("gains.k1: ")
    assert isinstance(e.value, ValueError)


def test_an_unknown_key_is_named():
    d = rotorpath.Scenario.shipped("paper").to_dict()
    d["vehicle"]["wings"] = 2
    with pytest.raises(rotorpath.ScenarioError) as e:
        rotorpath.Scenario.from_dict(d)
    assert "wings" in str(e.value)
    assert e.value.key is not None and e.value.key.startswith("vehicle")


def test_bad_toml_and_files():
    with pytest.raises(rotorpath.ScenarioError) as e:
        rotorpath.Scenario.from_toml("this is = not [ toml")
    assert e.value.message
    with pytest.raises(OSError):
        rotorpath.Scenario.from_file("/nonexistent/scenario.toml")
    with pytest.raises(ValueError, match="no shipped scenario"):
        rotorpath.Scenario.shipped("nope")


def test_from_file_names_the_file(tmp_path):
    path = tmp_path / "bad.toml"
    text = rotorpath.Scenario.shipped("paper").to_toml().replace("k1 = 1.0", "k1 = 0.0")
    path.write_text(text)
    with pytest.raises(rotorpath.ScenarioError) as e:
        rotorpath.Scenario.from_file(path)
    assert str(path) in str(e.value)
    assert e.value.key == "gains.k1"


@pytest.mark.parametrize(
    "bad, error",
    [
        ({"vehicle": object()}, TypeError),
        ({1: "x"}, TypeError),
        ({"duration": 10**30}, ValueError),
    ],
)
def test_values_that_cannot_be_toml_raise(bad, error):
    d = rotorpath.Scenario.shipped("paper").to_dict()
    d.update(bad)
    with pytest.raises(error):
        rotorpath.Scenario.from_dict(d)


def test_from_dict_rejects_a_non_dict():
    with pytest.raises(TypeError):
        rotorpath.Scenario.from_dict([("name", "x")])


def test_a_panic_becomes_a_runtime_error():
    with pytest.raises(RuntimeError, match="internal error in _test_panic"):
        rotorpath._rotorpath._test_panic()
