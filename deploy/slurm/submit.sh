#!/usr/bin/env bash
# Run a rotorpath atlas as a Slurm job array and merge the shards into one CSV that is byte for
# byte the unsharded `rotorpath atlas` output.
#
#   deploy/slurm/submit.sh SHARDS OUT_DIR SCENARIO --x AXIS --y AXIS [more atlas options]
#
# Submits deploy/slurm/atlas.sbatch with --array=0-(SHARDS-1) --wait, then runs
# `rotorpath merge OUT_DIR/shard-*.csv --out OUT_DIR/atlas.csv` on this host. Exits non-zero,
# naming the failed tasks and their logs, if any task failed or left no shard.
# OUT_DIR must be on a filesystem shared by the nodes and this host, and must hold no shards of
# an earlier run.
#
# Environment
#   ROTORPATH      rotorpath binary, reachable from every node (default: `rotorpath` on PATH,
#                  resolved to an absolute path here)
#   CPUS_PER_TASK  threads per shard (default 1)
#   SBATCH_ARGS    more sbatch options, split on spaces, e.g. "--partition=short --account=me
#                  --time=01:00:00" (partitions, accounts and limits are site-specific;
#                  sbatch's own SBATCH_PARTITION, SBATCH_ACCOUNT, SBATCH_TIMELIMIT work too)
#   MERGED         merged file (default OUT_DIR/atlas.csv)
# Slurm's task logs go to OUT_DIR/logs/TASK.out.
set -euo pipefail

die() { echo "submit.sh: $*" >&2; exit 1; }
[ $# -ge 3 ] || die "usage: submit.sh SHARDS OUT_DIR SCENARIO --x AXIS --y AXIS [atlas options]"
shards=$1 out_dir=$2
shift 2
[[ $shards =~ ^[1-9][0-9]*$ ]] || die "SHARDS must be a positive integer, not \`$shards\`"

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bin=${ROTORPATH:-rotorpath}
bin=$(command -v "$bin") || die "no rotorpath binary \`${ROTORPATH:-rotorpath}\` (set ROTORPATH)"
[[ $bin == /* ]] || bin="$PWD/$bin"
cpus=${CPUS_PER_TASK:-1}
merged=${MERGED:-$out_dir/atlas.csv}

mkdir -p "$out_dir/logs"
out_dir=$(cd "$out_dir" && pwd)
if compgen -G "$out_dir/shard-*.csv" >/dev/null; then
  die "$out_dir already holds shard files of an earlier run: remove them or pick another OUT_DIR"
fi
# The scenario path is read on the nodes: make a relative one absolute.
scenario=$1
shift
[ -f "$scenario" ] || die "no scenario file \`$scenario\`"
scenario=$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")

read -ra extra <<<"${SBATCH_ARGS:-}"
start=$SECONDS
set +e
sbatch --wait --array="0-$((shards - 1))" --cpus-per-task="$cpus" \
  --output="$out_dir/logs/%a.out" --export="ALL,ROTORPATH=$bin" "${extra[@]}" \
  "$here/atlas.sbatch" "$out_dir" "$scenario" "$@"
status=$?
set -e
echo "submit.sh: the array finished in $(( SECONDS - start )) s (sbatch exit $status)"

missing=()
for ((k = 0; k < shards; k++)); do
  [ -f "$out_dir/shard-$k.csv" ] || missing+=("$k")
done
if (( status != 0 || ${#missing[@]} > 0 )); then
  echo "submit.sh: FAILED: sbatch exit $status; shards without a file: ${missing[*]:-none}" >&2
  for k in "${missing[@]}"; do
    echo "--- task $k log ($out_dir/logs/$k.out), last lines:" >&2
    tail -n 20 "$out_dir/logs/$k.out" >&2 2>/dev/null || echo "(no log)" >&2
  done
  exit 1
fi

"$bin" merge "$out_dir"/shard-*.csv --out "$merged"
echo "submit.sh: merged $shards shards into $merged"
