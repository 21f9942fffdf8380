"""The measurements of docs/python.md, in one run (release builds of the CLI and the extension).

1. Lee's controller for 10 s at 1 kHz: rotorpath from Python (``simulate``, RK4 at 1 ms)
   against RotorPy's ``SE3Control`` on its own ``Multirotor`` (Crazyflie parameters, a circle,
   ``sim_rate=1000``), one after the other in this process: the ratio of wall times. Also
   rotorpath's Lee through the adapter inside RotorPy's loop, which costs what RotorPy's own
   loop costs.
2. ``rotorpath.simulate`` against ``rotorpath simulate`` (the CLI, CSV to a file): medians of
   repeated runs, so the Python overhead shows.
3. A 64 x 64 atlas from Python against the CLI's, same options, the same text checked.

    python crates/py/examples/benchmark.py --cli target/release/rotorpath
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import subprocess
import tempfile
import time

import numpy as np

import rotorpath

REPO = pathlib.Path(__file__).resolve().parents[3]
SCENARIOS = REPO / "assets" / "scenarios"


def wall(f, repeat=1):
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        result = f()
        times.append(time.perf_counter() - started)
    return statistics.median(times), result


def lee_side_by_side(seconds: float) -> None:
    from rotorpy.controllers.quadrotor_control import SE3Control
    from rotorpy.environments import Environment
    from rotorpy.trajectories.circular_traj import ThreeDCircularTraj
    from rotorpy.vehicles.crazyflie_params import quad_params
    from rotorpy.vehicles.multirotor import Multirotor

    from rotorpath.rotorpy import Lee

    d = rotorpath.Scenario.shipped("lee-case1").to_dict()
    d["integrator"] = {"method": "rk4"}
    d["dt"], d["duration"] = 0.001, seconds
    lee = rotorpath.Scenario.from_dict(d)
    ours_secs, flight = wall(lambda: rotorpath.simulate(lee), repeat=5)

    traj = ThreeDCircularTraj(radius=np.array([1.0, 1.0, 0.0]), freq=np.array([0.2, 0.2, 0.0]))
    x0 = {
        "x": np.array([1.0, 0.0, 0.0]),
        "v": np.zeros(3),
        "q": np.array([0.0, 0.0, 0.0, 1.0]),
        "w": np.zeros(3),
        "wind": np.zeros(3),
        "rotor_speeds": np.full(4, 1788.53),
    }

    def fly(controller):
        vehicle = Multirotor(quad_params, initial_state=dict(x0), control_abstraction="cmd_ctbm")
        env = Environment(vehicle=vehicle, controller=controller, trajectory=traj, sim_rate=1000)
        return env.run(t_final=seconds, plot=False, verbose=False)

    se3_secs, _ = wall(lambda: fly(SE3Control(quad_params)))
    adapter_secs, _ = wall(lambda: fly(Lee(quad_params, traj)))
    steps = flight.step_stats["accepted"]
    print(f"1. Lee, {seconds:g} s at 1 kHz ({steps} RK4 steps):")
    print(f"   rotorpath.simulate (lee-case1, RK4 1 ms): {ours_secs * 1e3:.1f} ms (median of 5)")
    print(f"   RotorPy SE3Control on Multirotor (Crazyflie, circle, 1 kHz): {se3_secs:.1f} s")
    print(f"   ratio RotorPy / rotorpath: {se3_secs / ours_secs:.0f}x")
    print(f"   rotorpath.rotorpy.Lee in RotorPy's loop (same vehicle): {adapter_secs:.1f} s "
          f"({adapter_secs / se3_secs:.2f}x SE3Control's)")


def simulate_overhead(cli: pathlib.Path) -> None:
    print("2. simulate from Python against the CLI (medians of 7):")
    for name, flags, kwargs in [
        ("paper", [], {}),
        ("paper", ["--method", "rk4"], {"method": "rk4"}),
        ("lee-case1", [], {}),
    ]:
        path = SCENARIOS / f"{name}.toml"
        with tempfile.TemporaryDirectory() as tmp:
            out = pathlib.Path(tmp) / "run.csv"
            cli_secs, _ = wall(
                lambda: subprocess.run(
                    [str(cli), "simulate", str(path), "--out", str(out), "--quiet", *flags],
                    check=True,
                ),
                repeat=7,
            )
            s = rotorpath.Scenario.from_file(path)
            py_secs, flight = wall(lambda: rotorpath.simulate(s, **kwargs), repeat=7)
            csv_secs, _ = wall(lambda: rotorpath.simulate(s, **kwargs).to_csv(), repeat=7)
            assert flight.to_csv() == out.read_text().split("\n#")[0].rstrip("\n") + "\n"
        print(f"   {name} {' '.join(flags) or '(dopri5)'}: CLI {cli_secs * 1e3:.1f} ms, "
              f"Python {py_secs * 1e3:.1f} ms ({py_secs / cli_secs:.2f}x), "
              f"Python + to_csv {csv_secs * 1e3:.1f} ms ({len(flight)} rows)")


def atlas_64(cli: pathlib.Path) -> None:
    path = SCENARIOS / "paper.toml"
    flags = ["--x", "tilt:0:180:64", "--y", "speed:0:10:64"]
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "atlas.csv"
        cli_secs, _ = wall(
            lambda: subprocess.run(
                [str(cli), "atlas", str(path), *flags, "--out", str(out), "--quiet"],
                check=True,
                capture_output=True,
            )
        )
        s = rotorpath.Scenario.from_file(path)
        py_secs, result = wall(
            lambda: rotorpath.atlas(s, x="tilt:0:180:64", y="speed:0:10:64", progress=False)
        )
        same = out.read_text().startswith(result.text)
    print(f"3. 64 x 64 atlas (paper, tilt x speed, {os.cpu_count()} threads): "
          f"CLI {cli_secs:.1f} s, Python {py_secs:.1f} s ({py_secs / cli_secs:.2f}x); "
          f"same rows: {same}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cli", default=str(REPO / "target" / "release" / "rotorpath"))
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--skip", default="", help="comma-separated: lee, simulate, atlas")
    args = parser.parse_args()
    cli = pathlib.Path(args.cli)
    skip = set(filter(None, args.skip.split(",")))
    print(f"rotorpath {rotorpath.__version__}, CLI {cli}, load {os.getloadavg()[0]:.1f}")
    if "lee" not in skip:
        lee_side_by_side(args.seconds)
    if "simulate" not in skip:
        simulate_overhead(cli)
    if "atlas" not in skip:
        atlas_64(cli)


if __name__ == "__main__":
    main()
