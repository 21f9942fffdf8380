"""Type stubs of the extension module rotorpath._rotorpath (built from crates/py/src)."""

from __future__ import annotations

import os
from typing import Any, Callable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str
CSV_HEADER: str
"""The CSV's header line without sensors (``t,px,py,pz,...``)."""

class ScenarioError(ValueError):
    """A scenario is invalid."""

    key: Optional[str]
    """The dotted key path (``gains.k1``, ``initial.position``), or None where unknown."""
    message: str
    """What is wrong with it."""

class ControlError(RuntimeError):
    """The controller has no output at this state."""

    reason: str
    """``thrust_undefined``, ``heading_undefined`` or ``non_finite``."""

class Scenario:
    """A validated scenario (the TOML file's tables)."""

    @staticmethod
    def from_toml(text: str) -> Scenario:
        """Parse and validate the text of a scenario file (raises ScenarioError)."""
    @staticmethod
    def from_file(path: Union[str, os.PathLike[str]]) -> Scenario:
        """Read and validate a scenario file (OSError, ScenarioError)."""
    @staticmethod
    def from_dict(d: dict[str, Any]) -> Scenario:
        """A scenario from a dict shaped like the TOML file; None values are left out."""
    @staticmethod
    def shipped(name: str) -> Scenario:
        """A scenario built into the core, by stem (``paper``, ``lee-case1``, ...)."""
    @staticmethod
    def shipped_names() -> list[str]:
        """The stems ``shipped`` knows."""
    def to_toml(self) -> str:
        """The scenario as TOML text."""
    def to_dict(self) -> dict[str, Any]:
        """The scenario as a dict (``from_dict`` reads it back)."""
    @property
    def name(self) -> str: ...
    @property
    def controller(self) -> str:
        """``"paper"`` or ``"lee"``."""
    @property
    def duration_secs(self) -> float: ...

class Flight:
    """A finished run: the CSV's columns as float64 arrays (``flight.px``, ``flight["px"]``).

    A controller column is NaN on a row where the controller could not be evaluated (the row
    where a run stops as thrust- or heading-undefined): the CSV leaves that cell empty. Every
    other value is the one the CSV's cell reads back as."""

    @property
    def columns(self) -> list[str]: ...
    @property
    def stop_reason(self) -> str:
        """``completed``, ``non_finite``, ``diverged``, ``step_too_coarse``,
        ``thrust_undefined``, ``heading_undefined``, ``step_too_small`` or ``crashed``."""
    @property
    def stop_message(self) -> str: ...
    @property
    def end_time_secs(self) -> float: ...
    @property
    def step_stats(self) -> dict[str, Any]:
        """``method``, ``tolerance``, ``accepted``, ``rejected``, ``min_step_secs``,
        ``max_step_secs``, ``error_estimate``."""
    @property
    def warning(self) -> Optional[str]: ...
    @property
    def name(self) -> str: ...
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]: ...
    def __getattr__(self, name: str) -> npt.NDArray[np.float64]: ...
    def __contains__(self, name: str) -> bool: ...
    def __len__(self) -> int: ...
    def to_numpy(self) -> npt.NDArray[np.float64]:
        """All columns, shape ``(rows, columns)``."""
    def to_dict(self) -> dict[str, npt.NDArray[np.float64]]: ...
    def to_csv(self) -> str:
        """The CSV ``rotorpath simulate`` writes, byte for byte."""
    def to_pandas(self) -> Any:
        """A pandas DataFrame (ImportError without pandas)."""

def simulate(
    scenario: Scenario,
    *,
    duration: Optional[float] = None,
    dt: Optional[float] = None,
    method: Optional[str] = None,
    integrator_tolerance: Optional[float] = None,
) -> Flight:
    """Fly a scenario to its end, as ``rotorpath simulate`` with the same options."""

class AtlasResult:
    """A convergence atlas: ``text`` is the CLI's file, ``columns()`` its rows as arrays."""

    @property
    def text(self) -> str: ...
    @property
    def shape(self) -> tuple[int, int]: ...
    @property
    def controllers(self) -> list[str]: ...
    def __len__(self) -> int: ...
    @staticmethod
    def column_names() -> list[str]: ...
    def columns(self) -> dict[str, Any]: ...
    def to_pandas(self) -> Any: ...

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
    progress: Optional[Callable[[int, int], Any]] = None,
) -> AtlasResult: ...

class SweepResult:
    """A sweep: ``text`` is the CLI's file, ``summary`` its summary line, ``columns()`` its rows
    as arrays, ``scenario(i)`` run ``i`` as a scenario."""

    @property
    def text(self) -> str: ...
    @property
    def summary(self) -> str: ...
    def __len__(self) -> int: ...
    @staticmethod
    def column_names() -> list[str]: ...
    def columns(self) -> dict[str, Any]: ...
    def scenario(self, index: int) -> Scenario: ...
    def to_pandas(self) -> Any: ...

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
    progress: Optional[Callable[[int, int], Any]] = None,
) -> SweepResult: ...

class CompareResult:
    """One start flown by several controllers: ``flights[name]`` each contender's Flight (its
    ``to_csv()`` the CLI's ``<name>.csv``), ``summary_text`` the CLI's ``summary.csv``."""

    @property
    def controllers(self) -> list[str]: ...
    @property
    def flights(self) -> dict[str, Flight]: ...
    @property
    def cannot_fly(self) -> dict[str, str]: ...
    @property
    def summary_text(self) -> str: ...
    def __getitem__(self, name: str) -> Flight: ...
    def summary(self) -> dict[str, Any]: ...
    @staticmethod
    def summary_column_names() -> list[str]: ...

def compare(
    scenario: Scenario,
    *,
    controllers: Union[str, Sequence[str], None] = None,
    duration: Optional[float] = None,
    dt: Optional[float] = None,
    tolerance: float = 0.01,
    hold: float = 1.0,
    threads: Optional[int] = None,
) -> CompareResult:
    """One start flown by ``paper``, ``paper-limited``, ``lee`` and ``lee-nonnegative`` (or
    those named), as ``rotorpath compare`` flies it."""

class ControllerCore:
    """One controller of a scenario, evaluated at states the caller gives (NED world, FRD
    body). With ``local_path`` (``"binormal_vertical"`` or ``"tangent_vertical"``) the path is
    given at each call as ``path_derivatives_ned``."""

    def __init__(self, scenario: Scenario, local_path: Optional[str] = None) -> None: ...
    @property
    def kind(self) -> str: ...
    @property
    def mass_kg(self) -> float: ...
    @property
    def inertia_kgm2(self) -> list[float]: ...
    @property
    def cruise(self) -> float: ...
    def evaluate(
        self,
        position_ned: npt.ArrayLike,
        velocity_ned: npt.ArrayLike,
        world_from_body_ned: npt.ArrayLike,
        omega_body_frd: npt.ArrayLike,
        gamma: float,
        gamma_dot: float,
        path_derivatives_ned: Optional[npt.ArrayLike] = None,
        b1d_ned: Optional[npt.ArrayLike] = None,
    ) -> dict[str, Any]:
        """Thrust (N, signed), torque (N m, body FRD), γ̈ and the controller's quantities."""

def path_derivatives(scenario: Scenario, gamma: float) -> npt.NDArray[np.float64]:
    """p_d and its first four derivatives (rows of a 5x3 array, NED) at ``gamma``."""
