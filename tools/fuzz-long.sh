#!/usr/bin/env bash
# The long run of the page's fuzz targets (crates/app/tests/fuzz.rs: share::parse, set,
# load_scenario, atlas): each target for SECS seconds (default 300, i.e. 20 min in all), one
# after the other, in the test profile the normal suite uses. Prints each target's line
# (`fuzz <target>: <cases> cases in <s> s, slowest <ms> ms, peak <MB> MB`) and the verdict, and
# appends them to assets/results/fuzz/page.md with the date, the commit and the command. A
# failure (a crasher) is shrunk by proptest and printed with its input: make it a regression
# test in tests/fuzz.rs (`regressions`), fix it, and run again.
#   tools/fuzz-long.sh [SECS]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
SECS="${1:-300}"
RESULTS="$ROOT/assets/results/fuzz/page.md"
LOG="$(mktemp)"
trap 'rm -f "$LOG"' EXIT
cargo test --quiet -p rotorpath-app --test fuzz --no-run >/dev/null 2>&1 || cargo test -p rotorpath-app --test fuzz --no-run
status=0
start=$(date +%s)
for target in share_link_fragments set_name_value load_scenario_text atlas_options; do
  echo "fuzz-long: $target for $SECS s" >&2
  ROTORPATH_FUZZ_SECS="$SECS" cargo test --quiet -p rotorpath-app --test fuzz -- --exact "$target" --nocapture \
    >>"$LOG" 2>&1 || status=$?
done
secs=$(( $(date +%s) - start ))
grep -E "^fuzz |panicked|minimal failing input|Test failed" "$LOG" || true
verdict="no crasher"
[[ $status -eq 0 ]] || verdict="FAILED (status $status): see the log above"
{
  echo
  echo "## $(date -u +%Y-%m-%d) — $(git rev-parse --short HEAD)$(git diff --quiet || echo '+dirty'): $verdict, $secs s in all"
  echo
  echo "\`tools/fuzz-long.sh $SECS\` ($(nproc) cores, shared; test profile):"
  echo
  grep -E "^fuzz " "$LOG" | sed 's/^/- /'
  grep -E "minimal failing input" "$LOG" | sed 's/^/- crasher: /' || true
} >>"$RESULTS"
echo "fuzz-long: $verdict in $secs s; appended to ${RESULTS#"$ROOT"/}" >&2
exit "$status"
