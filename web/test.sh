#!/usr/bin/env bash
# Browser tests: the core's and the app's tests in headless Chromium (wasm-pack), then the
# end-to-end test of the served page in Chromium on WebGL2 and WebGPU and in Firefox ESR (on
# an Xvfb display) on WebGL2 (web/e2e.mjs; ROTORPATH_E2E_BACKENDS and ROTORPATH_E2E_TRIM pass
# through). Installs what it needs first (web/setup.sh --test). Fails if a wasm suite ran no test.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
"$ROOT/web/setup.sh" --test
mkdir -p "$ROOT/out"

export WASM_BINDGEN_TEST_WEBDRIVER_JSON="$ROOT/web/webdriver.json"
export WASM_BINDGEN_TEST_TIMEOUT="${WASM_BINDGEN_TEST_TIMEOUT:-300}"
# Without run_in_browser (or this) wasm-pack skips the suite and still exits 0.
export WASM_BINDGEN_USE_BROWSER=1

# The dev profile (not --release): the core (and its tests) are at opt-level 3 in it too
# (Cargo.toml), the rest compiles fast; the page's optimised build is web/build.sh's.
total=0
for crate in crates/core crates/app; do
  log="$ROOT/out/wasm-test-$(basename "$crate").log"
  echo "test.sh: wasm tests of $crate in headless Chromium" >&2
  status=0
  wasm-pack --log-level warn test --headless --chrome --chromedriver "$(command -v chromedriver)" "$crate" >"$log" 2>&1 || status=$?
  grep -E "^test result:|^running [0-9]+ tests|FAILED|panicked" "$log" || true
  if [[ $status -ne 0 ]]; then
    echo "test.sh: wasm tests of $crate failed (log: $log)" >&2
    tail -n 40 "$log" >&2
    exit 1
  fi
  n=$(grep -Eo "test result: ok\. [0-9]+ passed" "$log" | awk '{s += $4} END {print s + 0}')
  if [[ "$n" -eq 0 ]]; then
    echo "test.sh: no wasm test ran for $crate (log: $log)" >&2
    exit 1
  fi
  total=$((total + n))
done
echo "test.sh: $total wasm tests passed in Chromium" >&2

# The CLI's dev build (built already by .ci/check's native tests; the core is at opt-level 3 in it
# too): floating point is the same IEEE arithmetic in every profile, so it writes the release
# build's bytes, and CI compiles no release CLI for this.
echo "test.sh: native CSV of the paper scenario" >&2
cargo run --quiet -p rotorpath -- simulate assets/scenarios/paper.toml --out "$ROOT/out/paper-native.csv" >/dev/null

# The replays' CSVs (web/e2e.mjs REPLAYS: each opened from its share link after a reload).
echo "test.sh: native CSVs of the replays (circle, lee-case1, turbulence-noise)" >&2
mkdir -p "$ROOT/out/replay"
for f in assets/scenarios/circle.toml assets/scenarios/lee-case1.toml tests/scenarios/turbulence-noise.toml; do
  cargo run --quiet -p rotorpath -- simulate "$f" --out "$ROOT/out/replay/$(basename "$f" .toml).csv" >/dev/null
done

echo "test.sh: native atlas of the paper scenario (4 × 4, paper and lee)" >&2
cargo run --quiet -p rotorpath -- atlas assets/scenarios/paper.toml \
  --x tilt:0:180:4 --y azimuth:0:360:4 --controller paper,lee --quiet --out "$ROOT/out/atlas-native.csv"

echo "test.sh: native sweep of the paper scenario (48 runs, seed 3: the ensemble check's)" >&2
cargo run --quiet -p rotorpath -- sweep assets/scenarios/paper.toml --runs 48 --seed 3 --time-limit 20 \
  --quiet --out "$ROOT/out/ensemble-native.csv"

"$ROOT/web/build.sh"
ROTORPATH_NATIVE_CSV="$ROOT/out/paper-native.csv" ROTORPATH_NATIVE_ATLAS_CSV="$ROOT/out/atlas-native.csv" \
  ROTORPATH_NATIVE_REPLAY_DIR="$ROOT/out/replay" ROTORPATH_NATIVE_ENSEMBLE_CSV="$ROOT/out/ensemble-native.csv" \
  node "$ROOT/web/e2e.mjs"
