"""rotorpath for Python: the CDC 2009 quadrotor path-following controller (Cabecinhas, Cunha &
Silvestre) and Lee's SE(3) baseline, simulated by rotorpath's Rust core.

>>> import rotorpath
>>> flight = rotorpath.simulate(rotorpath.Scenario.shipped("paper"))
>>> flight.stop_reason
'completed'

The main pieces:

- :class:`Scenario` — a validated scenario (the TOML file's tables), from TOML text, a file, a
  dict or a shipped name, and back; errors raise :class:`ScenarioError` with ``.key``.
- :func:`simulate` — one run; its :class:`Flight` holds the CSV's columns as numpy float64
  arrays (``flight.px``, ``flight["gamma"]``), the same bits as ``rotorpath simulate``.
- :func:`atlas` — the convergence atlas over two axes, in parallel, as ``rotorpath atlas``.
- :func:`sweep` — random starts around a scenario, in parallel, as ``rotorpath sweep``.
- :func:`compare` — one start flown by several controllers, as ``rotorpath compare``.
- :mod:`rotorpath.rotorpy` — the paper's controller and Lee's as RotorPy controllers.

Frames: rotorpath's world is north-east-down (z down, altitude is ``-pz``), its body frame
forward-right-down; SI units throughout. :mod:`rotorpath.rotorpy` converts RotorPy's z-up frames.
"""

from __future__ import annotations

from typing import Any, Callable, Optional, Sequence, Union

from ._rotorpath import (
    CSV_HEADER,
    AtlasResult,
    CompareResult,
    ControlError,
    ControllerCore,
    Flight,
    Scenario,
    ScenarioError,
    SweepResult,
    __version__,
    compare,
    path_derivatives,
    simulate,
)
from ._rotorpath import atlas as _atlas
from ._rotorpath import sweep as _sweep

__all__ = [
    "CSV_HEADER",
    "AtlasResult",
    "CompareResult",
    "ControlError",
    "ControllerCore",
    "Flight",
    "Scenario",
    "ScenarioError",
    "SweepResult",
    "__version__",
    "atlas",
    "compare",
    "path_derivatives",
    "simulate",
    "sweep",
]


def _tqdm_progress(total_hint: str, unit: str = "cell") -> Optional[Callable[[int, int], None]]:
    """A ``progress(done, total)`` callback drawing a tqdm bar, or None without tqdm."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    state: dict[str, Any] = {"bar": None}

    def progress(done: int, total: int) -> None:
        bar = state["bar"]
        if bar is None:
            bar = state["bar"] = tqdm(total=total, desc=total_hint, unit=unit)
        bar.update(done - bar.n)
        if done >= total:
            bar.close()

    return progress


def _progress_callback(
    progress: Union[bool, Callable[[int, int], None], None], desc: str, unit: str
) -> Optional[Callable[[int, int], None]]:
    """None or True: a tqdm bar when tqdm is installed, else quiet; False: quiet; a callable
    as given."""
    if progress is None or progress is True:
        return _tqdm_progress(desc, unit)
    if progress is False:
        return None
    if callable(progress):
        return progress
    raise TypeError("progress: expected None, a bool or a callable(done, total)")


def atlas(
    scenario: Scenario,
    *,
    x: str,
    y: str,
    controller: Union[str, Sequence[str], None] = None,
    tolerance: float = 0.01,
    hold: float = 1.0,
    time_limit: float = 60.0,
    dt: float = 0.005,
    method: Optional[str] = None,
    integrator_tolerance: Optional[float] = None,
    refine: int = 2,
    threads: Optional[int] = None,
    shard: Optional[str] = None,
    progress: Union[bool, Callable[[int, int], None], None] = None,
) -> AtlasResult:
    """The convergence atlas of ``rotorpath atlas``, flown on every core with the GIL released.

    ``x`` and ``y`` are ``"NAME:LO:HI:N"`` axes (``tilt``, ``azimuth``, ``yaw`` in degrees,
    ``distance`` m, ``speed`` m/s, ``rate`` rad/s, the paper's gains ``k1 k2 k3 k4 pmax``, Lee's
    ``kx kv kr komega``); ``controller`` is ``"paper"`` (default), ``"paper-limited"``,
    ``"lee"``, ``"lee-nonnegative"``, a comma-separated string of them or a list. The other
    keywords are the CLI's flags of the same names (``--time-limit`` is ``time_limit``).

    ``progress``: None (default) draws a tqdm bar when tqdm is installed and stays quiet
    otherwise; False is quiet; a callable is called as ``progress(done, total)``.

    The result's ``.text`` is the file ``rotorpath atlas --out`` writes for the same options,
    byte for byte; ``.columns()`` gives the same rows as arrays.
    """
    callback = _progress_callback(progress, "atlas", "cell")
    return _atlas(
        scenario,
        x=x,
        y=y,
        controller=controller,
        tolerance=tolerance,
        hold=hold,
        time_limit=time_limit,
        dt=dt,
        method=method,
        integrator_tolerance=integrator_tolerance,
        refine=refine,
        threads=threads,
        shard=shard,
        progress=callback,
    )


def sweep(
    scenario: Scenario,
    *,
    runs: int = 1000,
    seed: int = 1,
    radius: float = 20.0,
    speed: float = 5.0,
    rate: float = 3.0,
    gamma_span: float = 10.0,
    gamma_dot_max: float = 0.5,
    antipodal_fraction: float = 0.05,
    antipodal_deg: float = 1.0,
    tolerance: float = 0.01,
    hold: float = 1.0,
    time_limit: float = 60.0,
    dt: float = 0.005,
    method: Optional[str] = None,
    integrator_tolerance: Optional[float] = None,
    distances: Optional[Sequence[float]] = None,
    secs_per_metre: float = 0.3,
    refine: int = 2,
    threads: Optional[int] = None,
    shard: Optional[str] = None,
    progress: Union[bool, Callable[[int, int], None], None] = None,
) -> SweepResult:
    """Random starts around a scenario, flown as ``rotorpath sweep`` flies them, on every core
    with the GIL released.

    Starts: positions uniform in a ball of ``radius`` (m) around the scenario's start,
    attitudes uniform over SO(3) (a fraction ``antipodal_fraction`` within ``antipodal_deg``
    of r3 = -r3d(0)), speed (m/s) and rate (rad/s) in balls, γ(0) ± ``gamma_span``, |γ̇(0)| ≤
    ``gamma_dot_max``; with ``distances`` (m) each draw is placed at every distance instead.
    Run ``i`` depends only on ``seed`` and ``i``. Each run is flown until ``‖e1‖`` stays below
    ``tolerance`` (m) for ``hold`` (s), for at most ``time_limit`` (s), with steps of at most
    ``dt`` (s), refined ``refine`` times if the integration fails. The keywords are the CLI's
    flags of the same names (``--gamma-span`` is ``gamma_span``).

    ``progress``: None (default) draws a tqdm bar when tqdm is installed and stays quiet
    otherwise; False is quiet; a callable is called as ``progress(done, total)``.

    The result's ``.text`` is the file ``rotorpath sweep --out`` writes for the same options,
    byte for byte; ``.columns()`` gives the same rows as arrays; ``.scenario(i)`` is run ``i``
    as a scenario of its own.
    """
    return _sweep(
        scenario,
        runs=runs,
        seed=seed,
        radius=radius,
        speed=speed,
        rate=rate,
        gamma_span=gamma_span,
        gamma_dot_max=gamma_dot_max,
        antipodal_fraction=antipodal_fraction,
        antipodal_deg=antipodal_deg,
        tolerance=tolerance,
        hold=hold,
        time_limit=time_limit,
        dt=dt,
        method=method,
        integrator_tolerance=integrator_tolerance,
        distances=None if distances is None else [float(d) for d in distances],
        secs_per_metre=secs_per_metre,
        refine=refine,
        threads=threads,
        shard=shard,
        progress=_progress_callback(progress, "sweep", "run"),
    )
