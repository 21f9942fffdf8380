"""Shared fixtures: the repository, the shipped scenario files, the CLI binary.

The CLI is ``$ROTORPATH`` if set, else ``$CARGO_TARGET_DIR/debug/rotorpath`` (or
``target/debug/rotorpath``), which ``.ci/check``'s ``cargo test --workspace`` builds. Tests
that need it are skipped without it, unless ``ROTORPATH_REQUIRE_CLI=1`` (CI) makes that an
error; likewise RotorPy and ``ROTORPATH_REQUIRE_ROTORPY=1``.
"""

from __future__ import annotations

import os
import pathlib
import threading
import time
from typing import Callable

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
SCENARIOS = sorted((REPO / "assets" / "scenarios").rglob("*.toml"))


def _cli_path() -> pathlib.Path:
    if os.environ.get("ROTORPATH"):
        return pathlib.Path(os.environ["ROTORPATH"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "debug" / "rotorpath"


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    path = _cli_path()
    if not path.is_file():
        message = f"the rotorpath CLI is not built at {path} (cargo build -p rotorpath)"
        if os.environ.get("ROTORPATH_REQUIRE_CLI") == "1":
            pytest.fail(message)
        pytest.skip(message)
    return path


def require_rotorpy() -> None:
    """Skip (or, with ROTORPATH_REQUIRE_ROTORPY=1, fail) when RotorPy is not installed."""
    try:
        import rotorpy  # noqa: F401
    except ImportError:
        message = "RotorPy is not installed (pip install rotorpy): adapter tests skipped"
        if os.environ.get("ROTORPATH_REQUIRE_ROTORPY") == "1":
            pytest.fail(message)
        pytest.skip(message)


def assert_releases_the_gil(fly: Callable[[], object], what: str) -> None:
    """While ``fly()`` runs in one thread, this one runs Python: with the GIL held it could not."""
    started = threading.Event()

    def run() -> None:
        started.set()
        fly()

    worker = threading.Thread(target=run)
    worker.start()
    started.wait()
    time.sleep(0.02)  # into the run
    ticks = 0
    deadline = time.perf_counter() + 0.2
    while time.perf_counter() < deadline:
        ticks += 1
    alive = worker.is_alive()
    worker.join()
    assert alive, f"the {what} finished too early to tell (make it longer)"
    assert ticks > 1000
