#!/usr/bin/env bash
# A long flight from the CLI streams in constant memory (issue 20, item 5): `rotorpath
# simulate` of the paper's scenario for 1 h and 24 h of simulated time, its CSV to
# /dev/null, each run's peak resident set (GNU time's "Maximum resident set size") and wall
# time. Writes the table to assets/results/bounded/long-flight.md.
#
#   tools/long-flight.sh [ROTORPATH]      (default: target/release/rotorpath, built if missing)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${1:-target/release/rotorpath}"
[[ -x "$BIN" ]] || cargo build --release -p rotorpath --quiet
OUT=assets/results/bounded/long-flight.md
mkdir -p "$(dirname "$OUT")"
{
  echo "# A long flight streams in constant memory"
  echo
  echo "\`tools/long-flight.sh\` on $(uname -m), $(nproc) cores, $(date -u +%Y-%m-%d): \`rotorpath simulate"
  echo "assets/scenarios/paper.toml --duration D --out /dev/null\` (dopri5, a row every 10 ms)."
  echo
  echo "| simulated | rows | peak resident set | wall time |"
  echo "|---|---|---|---|"
} >"$OUT.tmp"
for hours in 1 24; do
  secs=$((hours * 3600))
  log=$(mktemp)
  /usr/bin/time -v "$BIN" simulate assets/scenarios/paper.toml --duration "$secs" --quiet \
    --out /dev/null 2>"$log"
  rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$log")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$log")
  echo "| ${hours} h | $((secs * 100 + 1)) | ${rss} KiB | ${wall} |" >>"$OUT.tmp"
  rm -f "$log"
done
mv "$OUT.tmp" "$OUT"
cat "$OUT"
