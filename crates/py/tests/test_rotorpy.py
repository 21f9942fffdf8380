"""rotorpath.rotorpy: the adapters' contract, their frames, and the ideal vehicle against
rotorpath's own run.

The tolerance of the flights: RotorPy holds each command over its step (zero-order hold at
1 kHz), while rotorpath's integrator evaluates the controller at every stage, so the two
flights differ by a first-order error in the step. Measured (``docs/python.md``): 3.2 mm after
1 s and 4.5 mm after 2 s on the paper's Section V start, 1.6 mm after 1 s at 2 kHz (halving the
step halves it: the hold, not a frame or sign error, which would show at once as metres); Lee's
case 1, 0.5 mm. The bounds below are about twice that.
"""

from __future__ import annotations

import numpy as np
import pytest

import rotorpath
from conftest import require_rotorpy
from paths import PaperTrajectory, random_rotation

pytestmark = pytest.mark.usefixtures("_rotorpy")


@pytest.fixture(scope="module")
def _rotorpy():
    require_rotorpy()


from rotorpath.rotorpy import (  # noqa: E402
    CDC2009,
    F,
    Lee,
    ideal_multirotor,
    paper_quad_params,
    quaternion_xyzw_from_rotation,
    rotation_from_quaternion_xyzw,
    scenario_initial_state,
)

KEYS = {
    "cmd_motor_speeds": (4,),
    "cmd_motor_thrusts": (4,),
    "cmd_moment": (3,),
    "cmd_q": (4,),
    "cmd_w": (3,),
    "cmd_v": (3,),
    "cmd_acc": (3,),
}


def random_state(rng):
    r = random_rotation(rng)
    return {
        "x": rng.normal(scale=3.0, size=3),
        "v": rng.normal(size=3),
        "q": quaternion_xyzw_from_rotation(r),
        "w": rng.normal(size=3),
    }


def test_quaternions_and_frames():
    rng = np.random.default_rng(1)
    for _ in range(20):
        r = random_rotation(rng)
        q = quaternion_xyzw_from_rotation(r)
        np.testing.assert_allclose(rotation_from_quaternion_xyzw(q), r, atol=1e-12)
    # scipy agrees on the scalar-last convention RotorPy uses.
    from scipy.spatial.transform import Rotation

    q = quaternion_xyzw_from_rotation(r)
    np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(), r, atol=1e-12)
    # The paper's upside-down start: in the z-up world the body's up points down.
    x0 = scenario_initial_state(rotorpath.Scenario.shipped("paper"))
    np.testing.assert_allclose(x0["x"], [-2.0, -10.0, 10.0])  # 10 m up
    b3 = rotation_from_quaternion_xyzw(x0["q"]) @ [0, 0, 1]
    np.testing.assert_allclose(b3, [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(x0["v"], [2.0, 0.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("cls", [CDC2009, Lee])
def test_the_update_contract(cls):
    s = rotorpath.Scenario.shipped("paper")
    qp = paper_quad_params(s)
    c = cls(qp, scenario=s) if cls is CDC2009 else cls(qp, PaperTrajectory())
    rng = np.random.default_rng(2)
    traj = PaperTrajectory()
    for k in range(5):
        state = random_state(rng)
        out = c.update(0.01 * k, state, traj.update(0.01 * k))
        assert isinstance(out["cmd_thrust"], float)
        for key, shape in KEYS.items():
            assert np.shape(out[key]) == shape, key
            assert np.all(np.isfinite(out[key])), key
        assert out["cmd_thrust"] >= 0.0  # nonnegative by default
        # The motor commands are RotorPy's mixing of the same thrust and moment.
        f = out["cmd_motor_thrusts"]
        np.testing.assert_allclose(np.sum(f), out["cmd_thrust"], rtol=1e-9, atol=1e-9)


def test_a_hovering_vehicle_gets_its_weight_in_the_z_up_world():
    s = rotorpath.Scenario.shipped("paper")
    qp = paper_quad_params(s)
    c = Lee(qp, HoverAt([1.0, 2.0, 3.0]))
    state = {"x": np.array([1.0, 2.0, 3.0]), "v": np.zeros(3), "q": np.array([0, 0, 0, 1.0]), "w": np.zeros(3)}
    out = c.update(0.0, state, c.trajectory.update(0.0))
    assert out["cmd_thrust"] == pytest.approx(qp["mass"] * 9.81, rel=1e-12)
    np.testing.assert_allclose(out["cmd_moment"], 0.0, atol=1e-12)
    np.testing.assert_allclose(out["cmd_q"], [0, 0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(out["cmd_acc"], [0, 0, 9.81], atol=1e-12)
    # Displaced east (y up in RotorPy's world is y): the force pulls it back west.
    state["x"] = np.array([1.0, 2.5, 3.0])
    out = c.update(0.01, state, c.trajectory.update(0.01))
    assert out["cmd_acc"][1] < 0
    # Below the reference: more thrust.
    state["x"] = np.array([1.0, 2.0, 2.5])
    out = c.update(0.02, state, c.trajectory.update(0.02))
    assert out["cmd_thrust"] > qp["mass"] * 9.81


class HoverAt:
    def __init__(self, x):
        self.x = np.asarray(x, dtype=float)

    def update(self, t):
        z = np.zeros(3)
        return {"x": self.x, "x_dot": z, "x_ddot": z, "x_dddot": z, "x_ddddot": z, "yaw": 0.0, "yaw_dot": 0.0}


def test_a_trajectory_is_the_scenarios_path():
    """The same path given as a trajectory object (flat outputs at gamma) and as the scenario's
    [path]: the same commands, call after call (the LocalPath route is exact)."""
    s = rotorpath.Scenario.shipped("paper")
    qp = paper_quad_params(s)
    by_path = CDC2009(qp, scenario=s, gamma_dot0=0.3, thrust="signed")
    by_traj = CDC2009(qp, PaperTrajectory(), gamma0=1.0, gamma_dot0=0.3, thrust="signed")
    rng = np.random.default_rng(3)
    for k in range(30):
        state = random_state(rng)
        a = by_path.update(0.001 * k, state, None)
        b = by_traj.update(0.001 * k, state, None)
        assert a["cmd_thrust"] == pytest.approx(b["cmd_thrust"], rel=1e-9, abs=1e-9)
        np.testing.assert_allclose(a["cmd_moment"], b["cmd_moment"], rtol=1e-9, atol=1e-9)
        assert by_path.gamma == pytest.approx(by_traj.gamma, rel=1e-12)
    assert by_path.gamma > 1.0  # the timing law moved


def test_a_scenario_trajectory_is_the_paper_trajectory():
    from rotorpath.rotorpy import ScenarioTrajectory

    s = rotorpath.Scenario.shipped("paper")
    ours, hand = ScenarioTrajectory(s), PaperTrajectory(gamma0=1.0, cruise=0.5)
    for t in (0.0, 0.5, 7.0):
        a, b = ours.update(t), hand.update(t)
        for key in ("x", "x_dot", "x_ddot", "x_dddot", "x_ddddot"):
            np.testing.assert_allclose(a[key], b[key], rtol=1e-12, atol=1e-12, err_msg=key)


def test_lee_flies_a_paper_scenarios_path():
    s = rotorpath.Scenario.shipped("paper")
    lee = Lee(paper_quad_params(s), scenario=s)
    assert lee.core.kind == "lee" and lee.scenario.controller == "lee"


def test_lee_tracks_a_trajectory_as_it_tracks_the_scenario():
    d = rotorpath.Scenario.shipped("paper").to_dict()
    d["controller"] = {"kind": "lee", "b1d": [1.0, 0.0, 0.0]}
    d["timing"]["cruise"] = 0.5
    s = rotorpath.Scenario.from_dict(d)
    qp = paper_quad_params(s)
    by_path = Lee(qp, scenario=s, thrust="signed")
    traj = PaperTrajectory(gamma0=1.0, cruise=0.5)
    by_traj = Lee(qp, traj, thrust="signed", gains={"kr": 8.81, "komega": 2.54})
    rng = np.random.default_rng(4)
    for k in range(20):
        t = 0.37 * k
        state = random_state(rng)
        a = by_path.update(t, state, None)
        # The trajectory's time is rotorpath's t: gamma = 1 + 0.5 t on both sides.
        b = by_traj.update(t, state, traj.update(t))
        assert a["cmd_thrust"] == pytest.approx(b["cmd_thrust"], rel=1e-9, abs=1e-9)
        np.testing.assert_allclose(a["cmd_moment"], b["cmd_moment"], rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize(
    "make, error",
    [
        (lambda qp, s: CDC2009(qp), ValueError),
        (lambda qp, s: CDC2009(qp, PaperTrajectory(), scenario=s), ValueError),
        (lambda qp, s: CDC2009(qp, object()), TypeError),
        (lambda qp, s: CDC2009(qp, scenario=s, thrust="maybe"), ValueError),
        (lambda qp, s: CDC2009(dict(qp, Ixy=1e-3), scenario=s), ValueError),
        (lambda qp, s: CDC2009({"mass": 1.0}, scenario=s), ValueError),
        (lambda qp, s: CDC2009(dict(qp, mass=-1.0), scenario=s), rotorpath.ScenarioError),
        (lambda qp, s: CDC2009(qp, scenario=s, gains={"k3": 0.0}), rotorpath.ScenarioError),
        (lambda qp, s: CDC2009(qp, scenario=s, gains=[1, 2]), TypeError),
        (lambda qp, s: CDC2009(qp, scenario=rotorpath.Scenario.shipped("lee-case1")), ValueError),
        (lambda qp, s: CDC2009(qp, scenario="paper.toml"), TypeError),
    ],
)
def test_bad_construction_raises(make, error):
    s = rotorpath.Scenario.shipped("paper")
    with pytest.raises(error):
        make(paper_quad_params(s), s)


def test_bad_calls_raise():
    s = rotorpath.Scenario.shipped("paper")
    c = CDC2009(paper_quad_params(s), scenario=s)
    state = {"x": np.zeros(3), "v": np.zeros(3), "q": np.array([0, 0, 0, 1.0]), "w": np.zeros(3)}
    c.update(1.0, state)
    with pytest.raises(ValueError, match="time went back"):
        c.update(0.5, state)
    c.reset()
    c.update(0.5, state)
    with pytest.raises(ValueError, match="missing key 'w'"):
        c.update(0.6, {k: v for k, v in state.items() if k != "w"})
    with pytest.raises(ValueError, match="quaternion"):
        c.update(0.6, dict(state, q=np.zeros(4)))
    with pytest.raises(ValueError, match="finite"):
        c.update(float("nan"), state)
    with pytest.raises(ValueError, match="finite"):
        c.update(0.7, dict(state, v=np.array([np.inf, 0, 0])))
    lee = Lee(paper_quad_params(s), PaperTrajectory())
    with pytest.raises(ValueError, match="flat_output"):
        lee.update(0.0, state, None)
    with pytest.raises(ValueError, match="'x'"):
        lee.update(0.0, state, {"x_dot": np.zeros(3)})


def fly_in_rotorpy(s, seconds):
    """The scenario's start on RotorPy's ideal vehicle at 1 kHz; positions in NED."""
    from rotorpy.environments import Environment
    from rotorpy.trajectories.hover_traj import HoverTraj

    qp = paper_quad_params(s)
    vehicle = ideal_multirotor(qp, scenario_initial_state(s))
    cls = CDC2009 if s.controller == "paper" else Lee
    controller = cls(qp, scenario=s, thrust="signed")
    env = Environment(vehicle=vehicle, controller=controller, trajectory=HoverTraj(), sim_rate=1000)
    r = env.run(t_final=seconds, plot=False, verbose=False)
    return r["time"], r["state"]["x"] @ F, r


@pytest.mark.parametrize("name, seconds, bound_m", [("paper", 1.5, 0.01), ("lee-case1", 1.0, 0.002)])
def test_the_ideal_vehicle_flies_as_rotorpath_does(name, seconds, bound_m):
    d = rotorpath.Scenario.shipped(name).to_dict()
    d["integrator"] = {"method": "rk4"}  # the same 1 ms step
    d["duration"] = seconds
    s = rotorpath.Scenario.from_dict(d)
    ours = rotorpath.simulate(s)
    t, p_ned, _ = fly_in_rotorpy(s, seconds)
    k = np.minimum(np.searchsorted(t, ours.t - 1e-9), len(t) - 1)
    np.testing.assert_allclose(t[k], ours.t, atol=1e-9)
    deviation = np.linalg.norm(p_ned[k] - np.column_stack([ours.px, ours.py, ours.pz]), axis=1)
    assert deviation.max() < bound_m, f"{name}: {deviation.max()} m"
    if name == "paper":
        assert ours.T.min() < -30.0  # the signed thrust was used, and flown
