#!/usr/bin/env bash
# The "rotor lag, noisy sensors, fixed pitch" numbers of docs/real-world.md: sweeps of 400
# random starts around the paper's scenario under each effect, and `compare` on the paper's upside-down start with rotor
# limits. Run from the repository root with the rotorpath binary built:
#   assets/results/realworld/run.sh target/debug/rotorpath   # the core is optimised in dev too
set -euo pipefail
bin=${1:-target/release/rotorpath}
dir=assets/results/realworld
out=$dir/out
mkdir -p "$out"
for s in paper lag-20ms lag-50ms lag-100ms sampled-50hz noise-0.25 noise-1 noise-4 lag-50ms-noise-1 bidirectional fixed-pitch; do
  f=$dir/$s.toml
  [ "$s" = paper ] && f=assets/scenarios/paper.toml
  printf '%s: ' "$s"
  "$bin" sweep "$f" --runs 400 --tolerance 0.05 --out "$out/sweep-$s.csv" 2>/dev/null | tail -n 1
done
for s in bidirectional fixed-pitch lag-100ms noise-4; do
  ctl=paper; case $s in bidirectional|fixed-pitch) ctl=paper-limited;; esac  # paper drops the limits
  "$bin" compare "$dir/$s.toml" --controllers "$ctl" --out-dir "$out/compare-$s" >/dev/null 2>&1
  printf "%s (compare %s, the paper start): " "$s" "$ctl"
  tail -n 1 "$out/compare-$s/summary.csv"
done
