#!/usr/bin/env bash
# The long fuzz run of the core's text inputs (crates/core/tests/it/fuzz.rs: scenario TOML,
# expressions, atlas axes, results files for merge/verify): rounds of PROPTEST_CASES cases per
# target, each round from a new seed, until MINUTES have passed (on one test thread, so the
# machine keeps a core). Appends what it ran — rounds, seeds, cases, time, failures — to
# assets/results/fuzz/core.md. A failure stops the run and prints the minimal input, which then
# becomes a named regression test in fuzz.rs.
#
#   tools/fuzz-core-long.sh [MINUTES] [CASES_PER_ROUND]      (defaults: 30, 5000)
#
# (The page's targets have their own long run, tools/fuzz-long.sh.)
set -euo pipefail
cd "$(dirname "$0")/.."
MINUTES="${1:-30}"
CASES="${2:-5000}"
OUT=assets/results/fuzz/core.md
# The test binary, built once and run directly (a cargo build elsewhere meanwhile changes nothing).
BIN=$(cargo test -p rotorpath-core --test it --no-run --message-format=json 2>/dev/null |
  python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "it" and m.get("executable"):
        print(m["executable"])')
RUN=$(mktemp)
cp "$BIN" "$RUN"
chmod +x "$RUN"
trap 'rm -f "$RUN"' EXIT
start=$(date +%s)
rounds=0
first_seed=$((start % 100000))
seed=$first_seed
targets=$("$RUN" fuzz:: --list 2>/dev/null | grep -c ': test$')
while (($(date +%s) - start < MINUTES * 60)); do
  if ! PROPTEST_CASES="$CASES" PROPTEST_RNG_SEED="$seed" \
    "$RUN" fuzz:: --quiet --test-threads=1 >/tmp/fuzz-long.log 2>&1; then
    cat /tmp/fuzz-long.log
    echo "fuzz-long: round with seed $seed failed (above)" >&2
    exit 1
  fi
  rounds=$((rounds + 1))
  seed=$((seed + 1))
done
elapsed=$(($(date +%s) - start))
{
  [[ -s "$OUT" ]] || printf '# The long fuzz run of the core'"'"'s text inputs\n\n`tools/fuzz-core-long.sh MINUTES CASES` (crates/core/tests/it/fuzz.rs, one test thread).\n\n| date (UTC) | machine | targets | rounds × cases per target | seeds | time | failures |\n|---|---|---|---|---|---|---|\n'
  echo "| $(date -u +%Y-%m-%d) | $(uname -m), $(nproc) cores | $targets | $rounds × $CASES ($((rounds * CASES * targets)) inputs) | $first_seed…$((seed - 1)) | $((elapsed / 60)) min $((elapsed % 60)) s | none |"
} >>"$OUT"
tail -n 1 "$OUT"
