#!/usr/bin/env bash
# One shard of a rotorpath atlas per Slurm array task.
#
#   sbatch --array=0-$((N-1)) [--cpus-per-task=C] deploy/slurm/atlas.sbatch \
#       OUT_DIR SCENARIO --x AXIS --y AXIS [more `rotorpath atlas` options]
#
# Arguments
#   OUT_DIR    directory for the shards (created if missing); task K writes OUT_DIR/shard-K.csv.
#              It must be on a filesystem that every node and the submitting host share.
#   SCENARIO … `rotorpath atlas` arguments, passed unchanged (no --shard, --out, --threads or
#              --plot: the script sets the first three, and a shard cannot be plotted).
# Environment
#   ROTORPATH  the rotorpath binary, an absolute path on the shared filesystem (default:
#              `rotorpath` on the task's PATH).
# From Slurm
#   K = (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP
#   N = SLURM_ARRAY_TASK_COUNT, so any --array=A-B[:S][%P] works; A throttle (%P) is fine.
#   threads = SLURM_CPUS_PER_TASK (1 when --cpus-per-task was not given).
# deploy/slurm/submit.sh submits this with the right --array and merges the shards.
#SBATCH --job-name=rotorpath-atlas
#SBATCH --cpus-per-task=1
set -euo pipefail

die() { echo "atlas.sbatch: $*" >&2; exit 2; }
[ $# -ge 2 ] || die "usage: sbatch --array=0-(N-1) atlas.sbatch OUT_DIR SCENARIO [atlas options]"
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "not an array task (submit with sbatch --array=0-(N-1))"
out_dir=$1
shift

min=${SLURM_ARRAY_TASK_MIN:-0}
step=${SLURM_ARRAY_TASK_STEP:-1}
n=${SLURM_ARRAY_TASK_COUNT:?}
k=$(( (SLURM_ARRAY_TASK_ID - min) / step ))
(( k >= 0 && k < n )) || die "task id $SLURM_ARRAY_TASK_ID gives shard $k of $n"
threads=${SLURM_CPUS_PER_TASK:-1}
bin=${ROTORPATH:-rotorpath}

mkdir -p "$out_dir"
echo "atlas.sbatch: job ${SLURM_ARRAY_JOB_ID:-?} task $SLURM_ARRAY_TASK_ID on $(hostname -s):" \
  "shard $k/$n, $threads thread(s), -> $out_dir/shard-$k.csv"
start=$SECONDS
# rotorpath writes through shard-K.partial and renames, so shard-K.csv is whole or absent.
"$bin" atlas "$@" --shard "$k/$n" --threads "$threads" --quiet --out "$out_dir/shard-$k.csv"
echo "atlas.sbatch: shard $k/$n done in $(( SECONDS - start )) s"
