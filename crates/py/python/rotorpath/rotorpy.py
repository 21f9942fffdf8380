"""rotorpath's controllers as RotorPy controllers.

:class:`CDC2009` (Cabecinhas, Cunha & Silvestre's path-following controller) and :class:`Lee`
(Lee, Leok & McClamroch's SE(3) tracking controller, rotorpath's baseline) implement RotorPy's
controller contract, ``update(t, state, flat_output) -> dict``, for a
``rotorpy.vehicles.multirotor.Multirotor`` built with ``control_abstraction="cmd_ctbm"``
(collective thrust ``cmd_thrust`` in N and body moments ``cmd_moment`` in N m). The other keys
RotorPy's controllers return (``cmd_motor_speeds``, ``cmd_motor_thrusts``, ``cmd_q``,
``cmd_w``, ``cmd_v``, ``cmd_acc``) are filled too, from the same command.

Frames
------
RotorPy: world z up, body z up (thrust along +b3), quaternions ``[x, y, z, w]`` (scalar last),
``state["v"]`` in the world frame, ``state["w"]`` in the body frame.
rotorpath: world north-east-down (z down), body forward-right-down (thrust along -r3).
The two are related by the rotation by pi about x, ``F = diag(1, -1, -1)`` (its own inverse):
``p_ned = F p_zup``, ``v_ned = F v_zup``, ``R_ned = F R_zup F`` (world-from-body),
``w_frd = F w_zup``, and back for the torque, ``cmd_moment = F n_frd``. The thrust is the same
number in both (a positive thrust pushes along the body's "up" in both conventions).

Thrust sign
-----------
The paper's controller commands negative thrust where the vehicle is upside down. RotorPy
3.0's ``Multirotor`` computes each rotor's thrust as ``k_eta * speed**2``, so it cannot make
negative thrust: a negative command clipped at ``rotor_speed_min = 0`` gives zero thrust, and a
negative rotor speed (``rotor_speed_min < 0``) would even push the wrong way. ``thrust=
"nonnegative"`` (the default) therefore clips ``cmd_thrust`` at 0; ``thrust="signed"`` passes
the signed thrust on, for a vehicle model whose rotors can reverse (for instance a
``Multirotor`` subclass with ``k_eta * speed * |speed|``, as this package's tests use).

Paths
-----
Either a rotorpath :class:`rotorpath.Scenario` (its ``[path]`` is followed, in NED; its gains,
timing law and the start's ``gamma`` are used) or a RotorPy trajectory object, whose
``update(s)`` gives the flat outputs ``x, x_dot, x_ddot, x_dddot, x_ddddot`` at ``s``: they are
the path and its first four derivatives with respect to the path parameter, which is the
trajectory's time. The controllers evaluate the path only at their own ``gamma`` (the paper's
needs ``p_d`` to ``p_d''`` and two time derivatives of each, Lee's ``x_d`` to its fourth
derivative), so the path handed to the core at each call, the Taylor polynomial of degree 4
at ``gamma`` (``rotorpath_core::path::LocalPath``), gives them the trajectory's exact numbers.
For :class:`CDC2009` the trajectory is evaluated at the timing law's ``gamma``, not at the
simulator's ``t``: a vehicle far from the path makes the reference wait (``gamma_dot_d`` of
(33) goes to 0), which is the point of path following.

The timing law's state
----------------------
:class:`CDC2009` keeps ``gamma`` and ``gamma_dot`` itself. Between two calls, at ``t0`` and
``t1``, it advances them exactly under the ``gamma_ddot`` it computed at ``t0`` held constant
(``gamma += gamma_dot h + gamma_ddot h**2 / 2``, ``gamma_dot += gamma_ddot h``): the same zero-
order hold RotorPy applies to the vehicle's inputs over the step.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Optional

import numpy as np

from ._rotorpath import ControllerCore, Scenario, path_derivatives

__all__ = [
    "CDC2009",
    "Lee",
    "F",
    "ned_from_zup",
    "rotation_from_quaternion_xyzw",
    "quaternion_xyzw_from_rotation",
    "scenario_initial_state",
    "paper_quad_params",
    "ScenarioTrajectory",
    "ideal_multirotor",
]

F = np.diag([1.0, -1.0, -1.0])
"""The rotation by pi about x between RotorPy's z-up frames and rotorpath's NED/FRD frames."""


def ned_from_zup(v: Any) -> np.ndarray:
    """A vector from RotorPy's z-up frame to NED (or back: ``F`` is its own inverse)."""
    return F @ np.asarray(v, dtype=float)


def rotation_from_quaternion_xyzw(q: Any) -> np.ndarray:
    """The rotation matrix of a unit quaternion ``[x, y, z, w]`` (normalised first)."""
    x, y, z, w = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quaternion_xyzw_from_rotation(r: Any) -> np.ndarray:
    """The unit quaternion ``[x, y, z, w]`` (``w >= 0``) of a rotation matrix."""
    m = np.asarray(r, dtype=float)
    t = np.trace(m)
    if t > 0:
        s = 2.0 * math.sqrt(1.0 + t)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4, (m[1, 0] - m[0, 1]) / s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return -q if q[3] < 0 else q


def _world_from_body_rpy_deg(rpy_deg: Any) -> np.ndarray:
    """rotorpath's ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (NED/FRD) of the scenario's degrees."""
    roll, pitch, yaw = np.radians(np.asarray(rpy_deg, dtype=float))
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    return rz @ ry @ rx


def scenario_initial_state(scenario: Scenario, rotor_speeds: Any = (0.0, 0.0, 0.0, 0.0)) -> dict:
    """A scenario's ``[initial]`` start as a RotorPy initial state (z-up world, ``[x, y, z, w]``).

    ``x = F p``, ``v = F R v_body`` (world frame), ``q`` of ``F R F``, ``w = F omega_body``.
    """
    i = scenario.to_dict()["initial"]
    r_ned = _world_from_body_rpy_deg(i["attitude_rpy_deg"])
    v_world_ned = r_ned @ np.asarray(i["velocity_body"], dtype=float)
    return {
        "x": F @ np.asarray(i["position"], dtype=float),
        "v": F @ v_world_ned,
        "q": quaternion_xyzw_from_rotation(F @ r_ned @ F),
        "w": F @ np.asarray(i["omega_body"], dtype=float),
        "wind": np.zeros(3),
        "rotor_speeds": np.asarray(rotor_speeds, dtype=float),
    }


def _require(mapping: Mapping[str, Any], key: str, what: str) -> Any:
    try:
        return mapping[key]
    except (KeyError, TypeError):
        raise ValueError(f"{what}: missing key {key!r}") from None


class _Adapter:
    """What both controllers share: the vehicle's parameters, the frames, the command dict."""

    _kind = ""

    def __init__(
        self,
        quad_params: Mapping[str, Any],
        trajectory: Any,
        scenario: Optional[Scenario],
        thrust: str,
        overrides: Mapping[str, Any],
    ) -> None:
        if thrust not in ("nonnegative", "signed"):
            raise ValueError(f"thrust: expected 'nonnegative' or 'signed' (got {thrust!r})")
        if (trajectory is None) == (scenario is None):
            raise ValueError("give exactly one of trajectory (a RotorPy trajectory) or scenario")
        if trajectory is not None and not callable(getattr(trajectory, "update", None)):
            raise TypeError("trajectory: expected an object with update(t) -> flat outputs")
        if scenario is not None and not isinstance(scenario, Scenario):
            raise TypeError("scenario: expected a rotorpath.Scenario")
        self.thrust = thrust
        self.trajectory = trajectory
        self.mass_kg = float(_require(quad_params, "mass", "quad_params"))
        inertia = [float(_require(quad_params, k, "quad_params")) for k in ("Ixx", "Iyy", "Izz")]
        products = [float(quad_params.get(k, 0.0)) for k in ("Ixy", "Ixz", "Iyz")]
        if any(p != 0.0 for p in products):
            raise ValueError(
                "quad_params: products of inertia (Ixy, Ixz, Iyz) must be 0: rotorpath's model "
                "has a diagonal inertia"
            )
        self.inertia_kgm2 = np.array(inertia)
        self._allocation(quad_params)
        # The scenario the core builds the controller from: the vehicle RotorPy flies.
        d = scenario.to_dict() if scenario is not None else self._default_scenario()
        d["vehicle"]["mass"] = self.mass_kg
        d["vehicle"]["inertia"] = inertia
        d.setdefault("controller", {})
        for table, values in overrides.items():
            if values is None:
                continue
            if not isinstance(values, Mapping):
                raise TypeError(f"{table}: expected a dict of keys (got {type(values).__name__})")
            d.setdefault(table, {}).update(values)
        self.scenario = Scenario.from_dict(d)
        if self.scenario.controller != self._kind:
            raise ValueError(
                f"scenario: its [controller] is {self.scenario.controller!r}, not {self._kind!r}"
            )

    def _default_scenario(self) -> dict:
        # Only the path parameter's speed matters beyond the controller: a trajectory's
        # parameter is its time, followed at one second per second.
        return {
            "name": "RotorPy trajectory",
            "duration": 10.0,
            "dt": 0.001,
            "output_every": 0.01,
            "vehicle": {},
            "controller": {"kind": self._kind},
            "timing": {"cruise": 1.0, "wait_radius": 5.0},
            "path": {"kind": "line", "origin": [0.0, 0.0, 0.0], "direction": [1.0, 0.0, 0.0]},
            "initial": {
                "position": [0.0, 0.0, 0.0],
                "velocity_body": [0.0, 0.0, 0.0],
                "attitude_rpy_deg": [0.0, 0.0, 0.0],
                "omega_body": [0.0, 0.0, 0.0],
                "gamma": 0.0,
                "gamma_dot": 0.0,
            },
        }

    def _allocation(self, p: Mapping[str, Any]) -> None:
        """RotorPy's mixing (as its Multirotor and SE3Control build it), for the motor keys."""
        try:
            k = p["k_m"] / p["k_eta"]
            pos = p["rotor_pos"]
            f_to_tm = np.vstack(
                (
                    np.ones((1, p["num_rotors"])),
                    np.hstack(
                        [np.cross(pos[key], np.array([0, 0, 1])).reshape(-1, 1)[0:2] for key in pos]
                    ),
                    (k * np.asarray(p["rotor_directions"])).reshape(1, -1),
                )
            )
            self._tm_to_f = np.linalg.inv(f_to_tm)
            self._k_eta = float(p["k_eta"])
        except (KeyError, TypeError, ValueError, np.linalg.LinAlgError):
            # Without rotor data only cmd_thrust and cmd_moment (cmd_ctbm) are meaningful.
            self._tm_to_f = None
            self._k_eta = float("nan")

    @staticmethod
    def _ned_state(state: Mapping[str, Any]) -> tuple:
        """RotorPy's state as rotorpath's (NED world, FRD body)."""
        try:
            x, v, q, w = (np.asarray(state[k], dtype=float) for k in ("x", "v", "q", "w"))
        except KeyError as e:
            raise ValueError(f"state: missing key {e.args[0]!r} (expected x, v, q, w)") from None
        for key, a in (("x", x), ("v", v), ("w", w)):
            if a.shape != (3,) or not np.all(np.isfinite(a)):
                raise ValueError(f"state[{key!r}]: expected 3 finite numbers (got {a})")
        if q.shape != (4,) or not np.all(np.isfinite(q)) or np.linalg.norm(q) == 0.0:
            raise ValueError(f"state['q']: expected a non-zero quaternion [x, y, z, w] (got {q})")
        r_zup = rotation_from_quaternion_xyzw(q)
        return F @ x, F @ v, F @ r_zup @ F, F @ w

    def _command(self, out: dict, world_from_desired_ned: np.ndarray, v_ref_ned: np.ndarray) -> dict:
        thrust = float(out["thrust_n"])
        if self.thrust == "nonnegative":
            thrust = max(thrust, 0.0)
        moment = F @ out["torque_body_frd_nm"]
        tm = np.concatenate(([thrust], moment))
        if self._tm_to_f is not None:
            forces = self._tm_to_f @ tm
            speeds = forces / self._k_eta
            speeds = np.sign(speeds) * np.sqrt(np.abs(speeds))
        else:
            forces = speeds = np.full(4, np.nan)
        return {
            "cmd_thrust": thrust,
            "cmd_moment": moment,
            "cmd_motor_thrusts": forces,
            "cmd_motor_speeds": speeds,
            "cmd_q": quaternion_xyzw_from_rotation(F @ world_from_desired_ned @ F),
            # Lee: the desired frame's angular velocity; the paper's controller has none (zeros).
            "cmd_w": F @ (out.get("omega_desired", np.zeros(3))),
            "cmd_v": F @ v_ref_ned,
            # The mass-normalised thrust vector the controller asks for (RotorPy's F_des / m):
            # -Td r3d / m in NED.
            "cmd_acc": F @ (-float(out["thrust_desired_n"]) / self.mass_kg * out["r3d_ned"]),
            # rotorpath's own quantities, for plots (NED).
            "rotorpath": out,
        }

    @staticmethod
    def _path_derivatives(flat: Mapping[str, Any]) -> np.ndarray:
        """``[p_d, p_d', ..., p_d'''']`` in NED from RotorPy's flat outputs."""
        rows = []
        for key in ("x", "x_dot", "x_ddot", "x_dddot", "x_ddddot"):
            value = flat.get(key) if isinstance(flat, Mapping) else None
            if value is None:
                if key == "x":
                    raise ValueError("flat outputs: missing 'x'")
                value = np.zeros(3)
            rows.append(F @ np.asarray(value, dtype=float).reshape(3))
        return np.array(rows)


def _frame_from_thrust_axis(b3_ned_down: np.ndarray, world_from_body_ned: np.ndarray) -> np.ndarray:
    """A world-from-desired frame whose z is ``b3_ned_down`` (r3d), heading as the body's x."""
    z = b3_ned_down / np.linalg.norm(b3_ned_down)
    x = world_from_body_ned[:, 0] - z * (world_from_body_ned[:, 0] @ z)
    if np.linalg.norm(x) < 1e-9:
        x = np.array([1.0, 0.0, 0.0]) - z * z[0]
    x /= np.linalg.norm(x)
    return np.column_stack((x, np.cross(z, x), z))


class CDC2009(_Adapter):
    """The paper's path-following controller (Cabecinhas, Cunha & Silvestre, CDC 2009) as a
    RotorPy controller (``control_abstraction="cmd_ctbm"``).

    Parameters
    ----------
    quad_params:
        RotorPy's vehicle parameters (``mass``, ``Ixx``, ``Iyy``, ``Izz``; rotor data for the
        motor keys): the controller believes this mass and inertia.
    trajectory:
        A RotorPy trajectory to follow as a path (its time is the path parameter), or None
        with ``scenario``.
    scenario:
        A :class:`rotorpath.Scenario` whose path (NED), gains and timing law are used (its
        vehicle is replaced by ``quad_params``'), and whose ``initial.gamma`` and
        ``initial.gamma_dot`` start the timing law.
    gains, timing:
        Overrides of the scenario's ``[gains]`` (``k1 k2 k3 k4 pmax kgamma epsilon ...``) and
        ``[timing]`` (``cruise``, 1/s: for a trajectory 1.0 follows it at its own pace;
        ``wait_radius``, m). Defaults: the paper's gains; for a trajectory ``cruise = 1``,
        ``wait_radius = 5``.
    gamma0, gamma_dot0:
        The timing law's start (default: the scenario's, or 0 and 0 for a trajectory).
    timing_law:
        For a trajectory: ``"binormal_vertical"`` ((28), paths whose binormal never goes
        horizontal, the default) or ``"tangent_vertical"`` ((29), steep unit-speed paths).
    thrust:
        ``"nonnegative"`` (default) or ``"signed"``: see the module's notes.
    """

    _kind = "paper"

    def __init__(
        self,
        quad_params: Mapping[str, Any],
        trajectory: Any = None,
        *,
        scenario: Optional[Scenario] = None,
        gains: Optional[Mapping[str, Any]] = None,
        timing: Optional[Mapping[str, Any]] = None,
        gamma0: Optional[float] = None,
        gamma_dot0: Optional[float] = None,
        timing_law: str = "binormal_vertical",
        thrust: str = "nonnegative",
    ) -> None:
        super().__init__(
            quad_params, trajectory, scenario, thrust, {"gains": gains, "timing": timing}
        )
        self.core = ControllerCore(
            self.scenario, local_path=timing_law if trajectory is not None else None
        )
        initial = self.scenario.to_dict()["initial"]
        self.gamma0 = float(initial["gamma"] if gamma0 is None else gamma0)
        self.gamma_dot0 = float(initial["gamma_dot"] if gamma_dot0 is None else gamma_dot0)
        self.reset()

    def reset(self) -> None:
        """Start the timing law again from ``gamma0``, ``gamma_dot0`` (a new run)."""
        self.gamma = self.gamma0
        self.gamma_dot = self.gamma_dot0
        self.gamma_ddot = 0.0
        self._t: Optional[float] = None

    def _advance(self, t: float) -> None:
        if self._t is not None:
            h = t - self._t
            if h < 0:
                raise ValueError(
                    f"update: time went back from {self._t} to {t} s (call reset() for a new run)"
                )
            self.gamma += self.gamma_dot * h + 0.5 * self.gamma_ddot * h * h
            self.gamma_dot += self.gamma_ddot * h
        self._t = t

    def update(self, t: float, state: Mapping[str, Any], flat_output: Any = None) -> dict:
        """RotorPy's controller call: the command at time ``t`` (s) for ``state`` (RotorPy's
        keys ``x, v, q, w``). ``flat_output`` is not read: the path is the scenario's or the
        trajectory's at the timing law's ``gamma``."""
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"update: t must be finite (got {t})")
        p, v, r, w = self._ned_state(state)
        self._advance(t)
        derivatives = None
        if self.trajectory is not None:
            derivatives = self._path_derivatives(self.trajectory.update(self.gamma))
        out = self.core.evaluate(p, v, r, w, self.gamma, self.gamma_dot, derivatives)
        self.gamma_ddot = float(out["gamma_ddot"])
        out["gamma"], out["gamma_dot"] = self.gamma, self.gamma_dot
        frame = _frame_from_thrust_axis(out["r3d_ned"], r)
        v_ref = (
            derivatives[1] * self.gamma_dot
            if derivatives is not None
            else np.zeros(3)  # the scenario's path: p_d' is not handed out by the core
        )
        return self._command(out, frame, v_ref)


class Lee(_Adapter):
    """Lee, Leok & McClamroch's SE(3) tracking controller (rotorpath's baseline, the same law
    ``rotorpath simulate`` flies for ``[controller] kind = "lee"``) as a RotorPy controller.

    With a ``trajectory`` the reference is RotorPy's flat output at ``t`` (position and its
    four derivatives, in NED) and the heading ``b1d = [cos yaw, sin yaw, 0]`` (z-up) of the
    flat output's ``yaw`` (``yaw_dot`` is not used: ``b1d`` is taken constant over a step);
    with a ``scenario`` it is ``p_d(gamma0 + c t)`` of its path and its ``b1d`` (a scenario of
    the paper's controller may be given too: Lee then tracks its path at ``c = timing.cruise``,
    with Lee's default heading, the path's tangent).

    ``gains``: ``kx`` (N/m), ``kv`` (N s/m), ``kr`` (N m), ``komega`` (N m s). Defaults: Lee's
    gains scaled to this vehicle, ``kx = 16 m``, ``kv = 5.6 m`` and ``kr = 8.81 J/J_lee``,
    ``komega = 2.54 J/J_lee`` with ``J/J_lee`` the ratio of the mean principal moment to
    Lee's vehicle's (0.0847 kg m^2), so that the attitude loop keeps Lee's bandwidth on a
    small vehicle. ``thrust``: ``"nonnegative"`` (default) or ``"signed"``.
    """

    _kind = "lee"

    def __init__(
        self,
        quad_params: Mapping[str, Any],
        trajectory: Any = None,
        *,
        scenario: Optional[Scenario] = None,
        gains: Optional[Mapping[str, float]] = None,
        thrust: str = "nonnegative",
    ) -> None:
        j_ratio = float(
            np.mean([float(_require(quad_params, k, "quad_params")) for k in ("Ixx", "Iyy", "Izz")])
            / np.mean([0.082, 0.0845, 0.1377])
        )
        controller: dict[str, Any] = {
            "kind": "lee",
            "thrust": "signed",  # clipped here, as `thrust` asks
        }
        if scenario is None:
            controller.update({"kr": 8.81 * j_ratio, "komega": 2.54 * j_ratio})
        controller.update(gains or {})
        super().__init__(quad_params, trajectory, scenario, thrust, {"controller": controller})
        self.core = ControllerCore(
            self.scenario, local_path="binormal_vertical" if trajectory is not None else None
        )
        initial = self.scenario.to_dict()["initial"]
        self.gamma0 = float(initial["gamma"])

    def update(self, t: float, state: Mapping[str, Any], flat_output: Any = None) -> dict:
        """RotorPy's controller call: the command at ``t`` (s) for ``state``, tracking
        ``flat_output`` (with a trajectory) or the scenario's ``p_d(gamma0 + c t)``."""
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"update: t must be finite (got {t})")
        p, v, r, w = self._ned_state(state)
        if self.trajectory is not None:
            if not isinstance(flat_output, Mapping):
                raise ValueError("update: flat_output (RotorPy's flat outputs at t) is required")
            derivatives = self._path_derivatives(flat_output)
            yaw = float(flat_output.get("yaw", 0.0))
            b1d = F @ np.array([math.cos(yaw), math.sin(yaw), 0.0])
            out = self.core.evaluate(p, v, r, w, t, 1.0, derivatives, b1d)
            v_ref = derivatives[1]
        else:
            gamma = self.gamma0 + self.core.cruise * t
            out = self.core.evaluate(p, v, r, w, gamma, self.core.cruise)
            v_ref = np.zeros(3)
        return self._command(out, out["world_from_desired_ned"], v_ref)


def paper_quad_params(scenario: Optional[Scenario] = None) -> dict:
    """RotorPy ``quad_params`` for a rotorpath scenario's vehicle (default: the paper's,
    4.76 kg): its mass and principal inertia, rotors in an X at its arm length with the
    scenario's drag-to-thrust ratio, no frame or rotor aerodynamics, no motor noise, and
    rotor speeds limited only far beyond anything flown (``+-1e6`` rad/s), so that
    ``rotor_speed_min < 0`` lets a vehicle with reversible rotors (:func:`ideal_multirotor`)
    make negative thrust."""
    s = scenario if scenario is not None else Scenario.shipped("paper")
    v = s.to_dict()["vehicle"]
    arm = float(v.get("arm", 0.3))
    k_eta = 1e-5
    c = arm / math.sqrt(2.0)
    return {
        "mass": float(v["mass"]),
        "Ixx": float(v["inertia"][0]),
        "Iyy": float(v["inertia"][1]),
        "Izz": float(v["inertia"][2]),
        "Ixy": 0.0,
        "Iyz": 0.0,
        "Ixz": 0.0,
        "num_rotors": 4,
        "rotor_pos": {
            "r1": np.array([c, c, 0.0]),
            "r2": np.array([c, -c, 0.0]),
            "r3": np.array([-c, -c, 0.0]),
            "r4": np.array([-c, c, 0.0]),
        },
        "rotor_directions": np.array([1, -1, 1, -1]),
        "rI": np.zeros(3),
        "c_Dx": 0.0,
        "c_Dy": 0.0,
        "c_Dz": 0.0,
        "k_eta": k_eta,
        "k_m": float(v.get("drag_ratio", 0.05)) * k_eta,
        "k_d": 0.0,
        "k_z": 0.0,
        "k_h": 0.0,
        "k_flap": 0.0,
        "tau_m": 0.005,
        "rotor_speed_min": -1e6,
        "rotor_speed_max": 1e6,
        "motor_noise_std": 0.0,
        "motor_type": "ideal",
    }


def ideal_multirotor(
    quad_params: Mapping[str, Any],
    initial_state: Mapping[str, Any],
    *,
    control_abstraction: str = "cmd_ctbm",
    integrator_kwargs: Optional[Mapping[str, Any]] = None,
) -> Any:
    """RotorPy's ``Multirotor`` with ideal, reversible rotors: what rotorpath's own model is.

    RotorPy's rigid body, quaternion kinematics and integrator (``scipy.integrate.solve_ivp``)
    are kept; the rotors deliver each step's command at once (no motor lag: the rotor speeds are
    set to the command before the step and held over it) and a rotor's thrust is
    ``k_eta * speed * |speed|``, signed, so that negative commanded thrust is negative thrust
    (RotorPy's own ``k_eta * speed**2`` cannot be). No aerodynamics (``aero=False``), no ground.
    ``integrator_kwargs`` default to ``RK45`` at ``rtol = 1e-10``, ``atol = 1e-10``.
    """
    from rotorpy.vehicles.multirotor import Multirotor  # RotorPy is optional

    class IdealMultirotor(Multirotor):  # type: ignore[misc, valid-type]
        """Multirotor with instant, reversible rotors (see ``ideal_multirotor``)."""

        def step(self, state: dict, control: dict, t_step: float) -> dict:
            cmd = np.clip(
                self.get_cmd_motor_speeds(state, control),
                self.rotor_speed_min,
                self.rotor_speed_max,
            )
            state = dict(state)
            state["rotor_speeds"] = np.asarray(cmd, dtype=float)
            return super().step(state, control, t_step)

        def compute_body_wrench(
            self, body_rates: np.ndarray, rotor_speeds: np.ndarray, body_airspeed: np.ndarray
        ) -> tuple:
            signed = rotor_speeds * np.abs(rotor_speeds)
            thrusts = np.zeros((3, self.num_rotors))
            thrusts[2] = self.k_eta * signed
            m_force = -np.einsum("ijk, ik->j", Multirotor.hat_map(self.rotor_geometry), thrusts)
            m_yaw = np.array([0.0, 0.0, float(np.sum(self.rotor_dir * self.k_m * signed))])
            return np.sum(thrusts, axis=1), m_force + m_yaw

    kwargs = dict(integrator_kwargs or {"method": "RK45", "rtol": 1e-10, "atol": 1e-10})
    return IdealMultirotor(
        dict(quad_params),
        initial_state=dict(initial_state),
        control_abstraction=control_abstraction,
        aero=False,
        enable_ground=False,
        integrator_kwargs=kwargs,
    )


class ScenarioTrajectory:
    """A rotorpath scenario's path as a RotorPy trajectory: ``x(t) = F p_d(gamma0 + c t)``
    (z-up world) with its four derivatives, ``c`` the scenario's ``timing.cruise`` unless
    given, ``gamma0`` its ``initial.gamma``, yaw 0: the reference Lee's controller tracks in
    rotorpath, for RotorPy's own controllers (``SE3Control``)."""

    def __init__(self, scenario: Scenario, cruise: Optional[float] = None) -> None:
        d = scenario.to_dict()
        self.scenario = scenario
        self.gamma0 = float(d["initial"]["gamma"])
        self.cruise = float(d["timing"]["cruise"] if cruise is None else cruise)

    def update(self, t: float) -> dict:
        """RotorPy's flat outputs at time ``t``, s."""
        d = path_derivatives(self.scenario, self.gamma0 + self.cruise * float(t))
        keys = ("x", "x_dot", "x_ddot", "x_dddot", "x_ddddot")
        out: dict = {k: F @ (d[i] * self.cruise**i) for i, k in enumerate(keys)}
        out.update(yaw=0.0, yaw_dot=0.0)
        return out
