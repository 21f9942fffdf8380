#!/usr/bin/env bash
# End-to-end test of deploy/slurm on this machine alone: installs Debian's slurm-wlm and munge
# (once; quiet when already there), starts munged and a one-node Slurm cluster on 127.0.0.1
# (no systemd, no cgroups), runs a 3-shard atlas array through deploy/slurm/submit.sh, and checks
# that the merge is byte for byte the unsharded `rotorpath atlas`, and that an array whose tasks
# fail makes submit.sh fail with no merged file. Stops the daemons it started.
# Prints one PASS or FAIL line; exits non-zero on failure. Run as root.
#
# Environment
#   ROTORPATH  the binary to test (default: builds `cargo build --release -p rotorpath` and uses
#              ${CARGO_TARGET_DIR:-target}/release/rotorpath)
#   SHARDS     array tasks (default 3)
#   KEEP       set to 1 to keep the temporary directory (config, logs, shards)
#   SLURMCTLD_PORT, SLURMD_PORT  the daemons' ports (default 6817, 6818), if those are taken
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
shards=${SHARDS:-3}
t0=$SECONDS

reported=0 tmp='' pids=()
fail() { echo "FAIL: slurm atlas test: $*"; reported=1; exit 1; }
cleanup() {
  local rc=$? p
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  if [ -n "$tmp" ]; then
    if [ "${KEEP:-0}" = 1 ]; then echo "kept $tmp"; else rm -rf "$tmp"; fi
  fi
  if (( rc != 0 && reported == 0 )); then
    echo "FAIL: slurm atlas test: a step exited $rc (see above)"
  fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM
[ "$(id -u)" -eq 0 ] || fail "run as root (installs packages, starts munged and slurm)"

# --- install (idempotent) ---------------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
  || ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  echo "installing slurm-wlm and munge (Debian packages)"
  if ! apt-cache policy slurm-wlm 2>/dev/null | grep -q 'Candidate: [0-9]'; then
    apt-get update -qq
  fi
  if ! DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge \
    >/tmp/rotorpath-slurm-apt.log 2>&1; then
    tail -n 20 /tmp/rotorpath-slurm-apt.log; fail "apt-get install slurm-wlm munge failed"
  fi
fi
rm -f /tmp/rotorpath-slurm-apt.log
install_secs=$(( SECONDS - t0 ))

# --- the binary -------------------------------------------------------------------------------
if [ -z "${ROTORPATH:-}" ]; then
  (cd "$repo" && cargo build --release -p rotorpath --quiet)
  ROTORPATH=${CARGO_TARGET_DIR:-$repo/target}/release/rotorpath
fi
[[ $ROTORPATH == /* ]] || ROTORPATH="$PWD/$ROTORPATH"
[ -x "$ROTORPATH" ] || fail "no binary at $ROTORPATH"
export ROTORPATH
t1=$SECONDS
build_secs=$(( t1 - t0 - install_secs ))

# --- a private cluster under a temporary directory --------------------------------------------
tmp=$(mktemp -d /tmp/rotorpath-slurm.XXXXXX)
chmod 755 "$tmp"
logs() {
  local f
  for f in "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/munged.log; do
    [ -f "$f" ] && { echo "--- $f (last lines)"; tail -n 15 "$f"; }
  done
  return 0
}

# munge: a key if there is none, and a munged unless one already answers.
if [ ! -s /etc/munge/munge.key ]; then
  mkdir -p /etc/munge
  if command -v mungekey >/dev/null; then mungekey --create --keyfile=/etc/munge/munge.key
  else dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none; fi
fi
chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  setpriv --reuid=munge --regid=munge --init-groups \
    munged --foreground --log-file="$tmp/munged.log" >>"$tmp/munged.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
  munge -n | unmunge >/dev/null 2>&1 || { logs; fail "munged does not answer"; }
fi

node=$(hostname -s)
ctld_port=${SLURMCTLD_PORT:-6817}
slurmd_port=${SLURMD_PORT:-6818}
mkdir -p "$tmp/state" "$tmp/spool"
export SLURM_CONF=$tmp/slurm.conf
cat > "$SLURM_CONF" <<CONF
ClusterName=rotorpath-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld -D -c -f "$SLURM_CONF" >"$tmp/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" >"$tmp/slurmd.out" 2>&1 &
pids+=($!)
state=
for _ in $(seq 120); do
  state=$(sinfo -h -N -n "$node" -o %t 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || { logs; cat "$tmp"/slurm*.out; fail "node $node not idle after 60 s (state: ${state:-none})"; }
up_secs=$(( SECONDS - t1 ))
version=$(sinfo --version)

# --- the atlas: sharded through Slurm, and whole ----------------------------------------------
grid=(--x tilt:0:180:3 --y k1:0.8:1.2:2 --controller 'paper,lee' --time-limit 20)
scenario=$repo/assets/scenarios/paper.toml
t2=$SECONDS
cd "$tmp"
if ! SBATCH_ARGS="--partition=test --time=00:05:00" \
  "$here/submit.sh" "$shards" "$tmp/out" "$scenario" "${grid[@]}" >"$tmp/submit.log" 2>&1; then
  cat "$tmp/submit.log"; logs; fail "submit.sh failed"
fi
array_secs=$(( SECONDS - t2 ))
"$ROTORPATH" atlas "$scenario" "${grid[@]}" --quiet --out "$tmp/whole.csv" 2>/dev/null
n_files=$(find "$tmp/out" -maxdepth 1 -name 'shard-*.csv' | wc -l)
[ "$n_files" -eq "$shards" ] || fail "$n_files shard files, expected $shards"
if ! cmp "$tmp/out/atlas.csv" "$tmp/whole.csv"; then
  diff "$tmp/out/atlas.csv" "$tmp/whole.csv" | head -20
  fail "merged shards differ from the unsharded atlas"
fi
for ((k = 0; k < shards; k++)); do
  grep -q "shard $k/$shards done" "$tmp/out/logs/$k.out" || fail "task $k's log does not say it ran"
done
# A task that fails must fail the submission, loudly, with no merged file.
if "$here/submit.sh" 2 "$tmp/bad" "$scenario" "${grid[@]}" --refine nope >"$tmp/bad.log" 2>&1; then
  cat "$tmp/bad.log"; fail "submit.sh exited 0 although its tasks failed"
fi
grep -q 'submit.sh: FAILED' "$tmp/bad.log" || { cat "$tmp/bad.log"; fail "no FAILED report"; }
[ ! -e "$tmp/bad/atlas.csv" ] || fail "a merged file despite failed tasks"
rows=$(grep -vc '^#' "$tmp/whole.csv")
echo "PASS: slurm atlas test: $shards array tasks on a one-node $version cluster; merged =" \
  "unsharded byte for byte ($((rows - 1)) rows); install ${install_secs} s, binary ${build_secs} s, cluster up" \
  "${up_secs} s, array+merge ${array_secs} s, failing array detected; total $(( SECONDS - t0 )) s"
