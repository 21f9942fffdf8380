"""rotorpath.ControllerCore: one evaluation at a given state; a path given by its derivatives
at gamma (LocalPath) gives the controllers the numbers of the path itself."""

from __future__ import annotations

import numpy as np
import pytest

import rotorpath
from paths import paper_derivatives_ned, random_rotation


def lee_on_the_paper_path() -> rotorpath.Scenario:
    d = rotorpath.Scenario.shipped("paper").to_dict()
    d["controller"] = {"kind": "lee"}
    return rotorpath.Scenario.from_dict(d)


@pytest.mark.parametrize("kind", ["paper", "lee"])
def test_a_local_path_gives_the_paths_command(kind):
    s = rotorpath.Scenario.shipped("paper") if kind == "paper" else lee_on_the_paper_path()
    spec = rotorpath.ControllerCore(s)
    local = rotorpath.ControllerCore(s, local_path="binormal_vertical")
    assert spec.kind == local.kind == kind
    rng = np.random.default_rng(7)
    for _ in range(50):
        p = rng.normal(scale=5.0, size=3)
        v = rng.normal(scale=2.0, size=3)
        r = random_rotation(rng)
        w = rng.normal(size=3)
        gamma, gamma_dot = rng.uniform(0, 60), rng.uniform(0, 1)
        want = spec.evaluate(p, v, r, w, gamma, gamma_dot)
        got = local.evaluate(p, v, r, w, gamma, gamma_dot, paper_derivatives_ned(gamma))
        for key in ("thrust_n", "torque_body_frd_nm", "gamma_ddot", "reference_ned", "r3d_ned"):
            np.testing.assert_allclose(got[key], want[key], rtol=1e-9, atol=1e-9, err_msg=key)


def test_hover_on_the_path_needs_the_weight_and_no_torque():
    s = lee_on_the_paper_path()
    c = rotorpath.ControllerCore(s)
    gamma = 1.0
    d = paper_derivatives_ned(gamma)
    out = c.evaluate(d[0], d[1] * c.cruise, np.eye(3), np.zeros(3), gamma, c.cruise)
    # On the trajectory, level: the thrust is m (g - ẍ_d·u3) along the body's up.
    m = s.to_dict()["vehicle"]["mass"]
    expected = m * (9.81 - (d[2] * c.cruise**2)[2])
    assert out["thrust_n"] == pytest.approx(expected, rel=1e-6)


def bad_calls():
    ok = dict(
        position_ned=[0.0, 0.0, -1.0],
        velocity_ned=[0.0, 0.0, 0.0],
        world_from_body_ned=np.eye(3),
        omega_body_frd=[0.0, 0.0, 0.0],
        gamma=0.0,
        gamma_dot=0.0,
    )
    yield "nan position", dict(ok, position_ned=[np.nan, 0, 0]), ValueError, "finite"
    yield "two numbers", dict(ok, velocity_ned=[0.0, 1.0]), ValueError, "3 numbers"
    yield "not a rotation", dict(ok, world_from_body_ned=2 * np.eye(3)), ValueError, "rotation"
    yield "a reflection", dict(ok, world_from_body_ned=-np.eye(3)), ValueError, "rotation"
    yield "2x2", dict(ok, world_from_body_ned=np.eye(2)), ValueError, "3×3"
    yield "inf gamma", dict(ok, gamma=float("inf")), ValueError, "gamma"
    yield "text", dict(ok, omega_body_frd="abc"), (ValueError, TypeError), None
    yield "a path it does not take", dict(ok, path_derivatives_ned=np.zeros((5, 3))), ValueError, "local_path"
    yield "a heading for the paper", dict(ok, b1d_ned=[1.0, 0, 0]), ValueError, "Lee"


@pytest.mark.parametrize("name, kwargs, error, match", list(bad_calls()), ids=lambda x: x if isinstance(x, str) else "")
def test_bad_input_raises_clearly(name, kwargs, error, match):
    c = rotorpath.ControllerCore(rotorpath.Scenario.shipped("paper"))
    with pytest.raises(error, match=match):
        c.evaluate(**kwargs)


def test_a_local_path_must_be_given_and_well_formed():
    c = rotorpath.ControllerCore(rotorpath.Scenario.shipped("paper"), local_path="tangent_vertical")
    args = ([0.0, 0.0, -1.0], [0.0, 0.0, 0.0], np.eye(3), [0.0, 0.0, 0.0], 0.0, 0.0)
    with pytest.raises(ValueError, match="required"):
        c.evaluate(*args)
    with pytest.raises(ValueError, match="5×3"):
        c.evaluate(*args, np.zeros((4, 3)))
    with pytest.raises(ValueError, match="finite"):
        c.evaluate(*args, np.full((5, 3), np.nan))
    with pytest.raises(ValueError, match="timing law"):
        rotorpath.ControllerCore(rotorpath.Scenario.shipped("paper"), local_path="sideways")


def test_where_the_law_is_undefined_a_control_error_says_why():
    # Lee with b1d along the desired thrust direction b3c: the heading is undefined.
    c = rotorpath.ControllerCore(lee_on_the_paper_path())
    d = paper_derivatives_ned(1.0)
    args = (d[0], d[1] * c.cruise, np.eye(3), np.zeros(3), 1.0, c.cruise)
    b3c = c.evaluate(*args)["r3d_ned"]
    with pytest.raises(rotorpath.ControlError) as e:
        c.evaluate(*args, None, b3c)
    assert e.value.reason == "heading_undefined"
    assert isinstance(e.value, RuntimeError)


def test_path_derivatives_are_the_paths():
    s = rotorpath.Scenario.shipped("paper")
    for gamma in (0.0, 1.0, 17.3):
        np.testing.assert_allclose(
            rotorpath.path_derivatives(s, gamma), paper_derivatives_ned(gamma), rtol=1e-12, atol=1e-12
        )
    with pytest.raises(ValueError, match="gamma"):
        rotorpath.path_derivatives(s, float("nan"))
