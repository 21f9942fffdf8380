#!/usr/bin/env bash
# The Python package's tests, as .ci/check runs them after the native tests: a venv (made once,
# kept in the target directory), the packages of requirements-ci.txt (quiet when already
# there), one build of the extension into it (maturin develop: a dev build, the core and the
# extension at opt-level 3), then pytest over crates/py/tests, which compares against the CLI
# the native tests built (ROTORPATH_REQUIRE_CLI) and flies RotorPy (ROTORPATH_REQUIRE_ROTORPY):
# neither may be skipped here.
set -euo pipefail
cd "$(dirname "$0")"
repo="$(cd ../.. && pwd)"
target="${CARGO_TARGET_DIR:-$repo/target}"
venv="$target/py-venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r requirements-ci.txt
# maturin and pip talk even when asked to be quiet: their words go to a log, shown on failure.
log="$target/py-build.log"
if ! VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" CARGO_TARGET_DIR="$target" \
  "$venv/bin/maturin" develop --quiet >"$log" 2>&1; then
  cat "$log" >&2
  exit 1
fi
ROTORPATH_REQUIRE_CLI=1 ROTORPATH_REQUIRE_ROTORPY=1 CARGO_TARGET_DIR="$target" \
  "$venv/bin/python" -m pytest -q -p no:cacheprovider tests
