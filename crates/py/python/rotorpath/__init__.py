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
- :mod:`rotorpath.rotorpy` — the paper's controller and Lee's as RotorPy controllers.

Frames: rotorpath's world is north-east-down (z down, altitude is ``-pz``), its body frame
forward-right-down; SI units throughout. :mod:`rotorpath.rotorpy` converts RotorPy's z-up frames.
"""

from __future__ import annotations

from typing import Any, Callable, Optional, Sequence, Union

from ._rotorpath import (
    CSV_HEADER,
    AtlasResult,
    ControlError,
    ControllerCore,
    Flight,
    Scenario,
    ScenarioError,
    __version__,
    path_derivatives,
    simulate,
)
from ._rotorpath import atlas as _atlas

__all__ = [
    "CSV_HEADER",
    "AtlasResult",
    "ControlError",
    "ControllerCore",
    "Flight",
    "Scenario",
    "ScenarioError",
    "__version__",
    "atlas",
    "path_derivatives",
    "simulate",
]


def _tqdm_progress(total_hint: str) -> Optional[Callable[[int, int], None]]:
    """A ``progress(done, total)`` callback drawing a tqdm bar, or None without tqdm."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    state: dict[str, Any] = {"bar": None}

    def progress(done: int, total: int) -> None:
        bar = state["bar"]
        if bar is None:
            bar = state["bar"] = tqdm(total=total, desc=total_hint, unit="cell")
        bar.update(done - bar.n)
        if done >= total:
            bar.close()

    return progress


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
    if progress is None or progress is True:
        callback = _tqdm_progress("atlas")
    elif progress is False:
        callback = None
    elif callable(progress):
        callback = progress
    else:
        raise TypeError("progress: expected None, a bool or a callable(done, total)")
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
