"""The paper's Section V start flown in RotorPy's world, beside RotorPy's own SE3Control.

The CDC 2009 paper starts its vehicle (4.76 kg) upside down, 10 m up and 2 m/s off its
path ``[20 cos(0.1 g), 10 sin(0.2 g), 0.1 g]`` (NED). Here three flights of that start:

1. rotorpath's own simulation (ideal rotors, signed thrust): the paper's figure;
2. ``rotorpath.rotorpy.CDC2009`` on RotorPy's ``Multirotor`` (``cmd_ctbm``): real rotors
   whose thrust cannot go negative (``k_eta * speed**2``, speeds clipped at 0) and lag their
   command (``tau_m``), limited to 2.5 g;
3. RotorPy's ``SE3Control`` on the same vehicle, tracking the same path as a trajectory at the
   paper's cruise speed (``rotorpath.rotorpy.ScenarioTrajectory``).

Run from anywhere once ``pip install ./crates/py rotorpy`` is done::

    python crates/py/examples/rotorpy_section_v.py --seconds 10 --out section_v.png

and look at the PNG: the paths in the north-east plane, the altitude, the distance to the path.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import rotorpath
from rotorpath.rotorpy import (
    CDC2009,
    F,
    ScenarioTrajectory,
    paper_quad_params,
    scenario_initial_state,
)


def rotorpy_vehicle(scenario: rotorpath.Scenario) -> tuple:
    """RotorPy parameters for the paper's vehicle with real rotors, and its initial state."""
    qp = paper_quad_params(scenario)
    hover_per_rotor_n = qp["mass"] * 9.81 / 4
    qp.update(
        rotor_speed_min=0.0,  # fixed-pitch rotors: no negative thrust
        rotor_speed_max=float(np.sqrt(2.5 * hover_per_rotor_n / qp["k_eta"])),
        tau_m=0.005,  # 5 ms motor lag
    )
    hover_speed = float(np.sqrt(hover_per_rotor_n / qp["k_eta"]))
    return qp, scenario_initial_state(scenario, rotor_speeds=[hover_speed] * 4)


def fly_rotorpy(scenario, controller, qp, x0, seconds):
    from rotorpy.environments import Environment
    from rotorpy.vehicles.multirotor import Multirotor

    vehicle = Multirotor(qp, initial_state=dict(x0), control_abstraction="cmd_ctbm", aero=False)
    env = Environment(
        vehicle=vehicle,
        controller=controller,
        trajectory=ScenarioTrajectory(scenario),
        sim_rate=1000,
    )
    started = time.perf_counter()
    result = env.run(t_final=seconds, plot=False, verbose=False)
    elapsed = time.perf_counter() - started
    p_ned = result["state"]["x"] @ F  # F is its own inverse
    return result["time"], p_ned, elapsed, result["exit"].value


def distance_to_path(scenario, p_ned):
    """The distance from each point to the path, over a sampling of it every 0.001 in gamma
    (about 2 mm of path: the figure's floor), m."""
    gammas = np.linspace(0.0, 40.0, 40001)
    path = np.array([rotorpath.path_derivatives(scenario, g)[0] for g in gammas])
    return np.array([np.min(np.linalg.norm(path - p, axis=1)) for p in p_ned]), path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="flight time, s")
    parser.add_argument("--out", default="section_v.png", help="the figure (PNG or SVG)")
    parser.add_argument("--show", action="store_true", help="also open a window")
    args = parser.parse_args()

    from rotorpy.controllers.quadrotor_control import SE3Control

    s = rotorpath.Scenario.shipped("paper")
    ours = rotorpath.simulate(s, duration=args.seconds)
    qp, x0 = rotorpy_vehicle(s)
    t_cdc, p_cdc, secs_cdc, exit_cdc = fly_rotorpy(s, CDC2009(qp, scenario=s), qp, x0, args.seconds)
    t_se3, p_se3, secs_se3, exit_se3 = fly_rotorpy(s, SE3Control(qp), qp, x0, args.seconds)
    p_ours = np.column_stack([ours.px, ours.py, ours.pz])

    d_ours, path = distance_to_path(s, p_ours)
    d_cdc, _ = distance_to_path(s, p_cdc[::10])
    d_se3, _ = distance_to_path(s, p_se3[::10])
    print(f"rotorpath (ideal, signed thrust): {ours.stop_reason}, distance to the path at "
          f"{args.seconds} s: {d_ours[-1]:.3f} m, lowest altitude {-ours.pz.max():.2f} m")
    print(f"CDC2009 in RotorPy ({secs_cdc:.1f} s wall): {exit_cdc} at {t_cdc[-1]:.2f} s, "
          f"distance {d_cdc[-1]:.3f} m, lowest altitude {-p_cdc[:, 2].max():.2f} m")
    print(f"SE3Control in RotorPy ({secs_se3:.1f} s wall): {exit_se3} at {t_se3[-1]:.2f} s, "
          f"distance {d_se3[-1]:.3f} m, lowest altitude {-p_se3[:, 2].max():.2f} m")

    import matplotlib

    if not args.show:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_ne, ax_alt, ax_d) = plt.subplots(1, 3, figsize=(15, 4.6))
    ax_ne.plot(path[:, 1], path[:, 0], color="0.75", lw=3, label="path $p_d(\\gamma)$")
    for label, p, style in [
        ("rotorpath (ideal rotors)", p_ours, "k--"),
        ("CDC2009 in RotorPy", p_cdc, "C0"),
        ("SE3Control in RotorPy", p_se3, "C3"),
    ]:
        ax_ne.plot(p[:, 1], p[:, 0], style, label=label)
    ax_ne.plot(p_ours[0, 1], p_ours[0, 0], "ko")
    ax_ne.set(xlabel="east, m", ylabel="north, m", title="Section V start, seen from above")
    ax_ne.axis("equal")
    ax_ne.legend(fontsize=8)
    ax_alt.plot(ours.t, -ours.pz, "k--", label="rotorpath")
    ax_alt.plot(t_cdc, -p_cdc[:, 2], "C0", label="CDC2009 in RotorPy")
    ax_alt.plot(t_se3, -p_se3[:, 2], "C3", label="SE3Control in RotorPy")
    ax_alt.set(xlabel="t, s", ylabel="altitude, m", title="altitude (the start is upside down)")
    ax_alt.legend(fontsize=8)
    ax_d.semilogy(ours.t, np.maximum(d_ours, 1e-4), "k--", label="rotorpath")
    ax_d.semilogy(t_cdc[::10], np.maximum(d_cdc, 1e-4), "C0", label="CDC2009 in RotorPy")
    ax_d.semilogy(t_se3[::10], np.maximum(d_se3, 1e-4), "C3", label="SE3Control in RotorPy")
    ax_d.set(xlabel="t, s", ylabel="distance to the path, m", title="distance to the path")
    ax_d.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    if args.show:
        plt.show()


if __name__ == "__main__":
    main()
