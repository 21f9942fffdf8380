#!/usr/bin/env bash
# The long fuzz run of the core's text inputs (crates/core/tests/it/fuzz.rs: scenario TOML,
# expressions, atlas axes, results files for merge/verify): rounds of PROPTEST_CASES cases per
# target, each round from a new seed, until MINUTES have passed (on one test thread, so the
# machine keeps a core). Appends what it ran — rounds, seeds, cases, time, failures — to
# assets/results/fuzz/core.md. A failure stops the run and prints the minimal input, which then
# becomes a named regression test in fuzz.rs.
#
#   tools/fuzz-long.sh [MINUTES] [CASES_PER_ROUND]      (defaults: 30, 5000)
set -euo pipefail
cd "$(dirname "$0")/.."
MINUTES="${1:-30}"
CASES="${2:-5000}"
OUT=assets/results/fuzz/core.md
cargo test -p rotorpath-core --test it --no-run --quiet 2>/dev/null
start=$(date +%s)
rounds=0
first_seed=$((start % 100000))
seed=$first_seed
targets=$(cargo test -p rotorpath-core --test it fuzz:: --quiet -- --list 2>/dev/null | grep -c ': test$')
while (($(date +%s) - start < MINUTES * 60)); do
  if ! PROPTEST_CASES="$CASES" PROPTEST_RNG_SEED="$seed" \
    cargo test -p rotorpath-core --test it fuzz:: --quiet -- --test-threads=1 >/tmp/fuzz-long.log 2>&1; then
    cat /tmp/fuzz-long.log
    echo "fuzz-long: round with seed $seed failed (above)" >&2
    exit 1
  fi
  rounds=$((rounds + 1))
  seed=$((seed + 1))
done
elapsed=$(($(date +%s) - start))
{
  [[ -s "$OUT" ]] || printf '# The long fuzz run of the core'"'"'s text inputs\n\n`tools/fuzz-long.sh MINUTES CASES` (crates/core/tests/it/fuzz.rs, one test thread).\n\n| date (UTC) | machine | targets | rounds × cases per target | seeds | time | failures |\n|---|---|---|---|---|---|---|\n'
  echo "| $(date -u +%Y-%m-%d) | $(uname -m), $(nproc) cores | $targets | $rounds × $CASES ($((rounds * CASES * targets)) inputs) | $first_seed…$((seed - 1)) | $((elapsed / 60)) min $((elapsed % 60)) s | none |"
} >>"$OUT"
tail -n 1 "$OUT"
