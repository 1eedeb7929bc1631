#!/usr/bin/env bash
# A real one-node Slurm cluster on 127.0.0.1 for the length of one command, then gone.
#
#   tools/slurm/local_slurm.sh [--install] [--keep-logs DIR] -- COMMAND [ARGS...]
#
# Starts munged, slurmctld and slurmd from Debian's munge and slurm-wlm with a generated key and
# slurm.conf in a fresh temporary directory (nothing under /etc is read or written: SLURM_CONF and
# the munge socket point into that directory), waits until `sinfo` shows the node idle, runs
# COMMAND with SLURM_CONF exported, and on exit (normal, error or signal) cancels every job,
# stops exactly the processes it started and removes the directory. Exit status: COMMAND's; 70
# when the cluster could not be started (the reason and the daemons' logs on stderr); 77 when
# munge or Slurm is not installed and CI is not "true" (under CI=true that is 70 too); 71 when a
# process of the cluster outlived the sweep.
#
# --install  apt-get install munge and slurm-wlm when missing (build.sh lists them too).
# --keep-logs DIR  copy the daemons' logs into DIR before removing the temporary directory.
#
# Configuration: auth/munge, proctrack/linuxproc, task/none, select/cons_tres (CR_CPU), one node
# "localhost" with `nproc` CPUs, one default partition "debug" without a time limit, accounting
# off. Ports are picked free at random, so several clusters can run side by side.
#
# As root (CI and these machines): munged refuses to run as root over root-owned directories
# unless given --force; SlurmUser=root and SlurmdUser=root let slurmctld and slurmd run without
# the "slurm" account the package creates; jobs then run as root too.
set -euo pipefail

install=0
keep_logs=""
while [ $# -gt 0 ]; do
  case "$1" in
    --install) install=1; shift ;;
    --keep-logs) keep_logs=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "local_slurm.sh: unknown option $1 (usage: local_slurm.sh [--install] -- COMMAND...)" >&2
       exit 64 ;;
  esac
done
[ $# -gt 0 ] || { echo "local_slurm.sh: no command (usage: local_slurm.sh [--install] -- COMMAND...)" >&2; exit 64; }

fail() {  # cluster could not be started: one line, then the logs
  echo "local_slurm.sh: $*" >&2
  for f in "$work"/log/*.log; do
    [ -s "$f" ] || continue
    echo "---- $(basename "$f") (last 20 lines)" >&2
    tail -n 20 "$f" >&2
  done
  exit 70
}

need=(munged slurmctld slurmd sbatch squeue sinfo scancel scontrol)
missing=0
for c in "${need[@]}"; do
  command -v "$c" >/dev/null 2>&1 || PATH="$PATH:/usr/sbin:/sbin" command -v "$c" >/dev/null 2>&1 || missing=1
done
if [ $missing -eq 1 ] && [ $install -eq 1 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "local_slurm.sh: installing munge slurm-wlm" >&2
  $sudo apt-get update -q >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends munge slurm-wlm >&2
fi
export PATH="$PATH:/usr/sbin:/sbin"
for c in "${need[@]}"; do
  command -v "$c" >/dev/null 2>&1 || {
    echo "local_slurm.sh: $c not found (apt-get install munge slurm-wlm, or pass --install)" >&2
    # Under CI a missing cluster fails the run; elsewhere it is a skip (ctest SKIP_RETURN_CODE).
    [ "${CI:-}" = "true" ] && exit 70
    exit 77
  }
done

work=$(mktemp -d "${TMPDIR:-/tmp}/penumbra-slurm.XXXXXX")
chmod 700 "$work"
mkdir -p "$work"/{log,state,spool,munge}
pids=()
command_pid=""
# Every daemon carries this marker in its environment, and so does every slurmstepd they fork:
# the sweep at exit finds exactly those (and the jobs whose SLURM_CONF is ours), nothing else.
marker="PENUMBRA_LOCAL_SLURM=$work"

# Processes started by this cluster that outlived their daemon: slurmstepd (marker) and job
# processes (SLURM_CONF naming our slurm.conf).
stragglers() {
  local daemons jobs
  daemons=$(grep -lzxF "$marker" /proc/[0-9]*/environ 2>/dev/null || true)
  # The command we ran carries SLURM_CONF too but is no job: only processes inside a job
  # (SLURM_JOB_ID set) count.
  jobs=$(grep -lzxF "SLURM_CONF=$work/slurm.conf" /proc/[0-9]*/environ 2>/dev/null |
         xargs -r grep -lz '^SLURM_JOB_ID=' 2>/dev/null || true)
  for f in $daemons $jobs; do
    f=${f#/proc/}
    f=${f%/environ}
    [ "$f" != "$$" ] && echo "$f"
  done
}

cleanup() {
  local rc=$?
  trap - EXIT INT TERM HUP
  set +e
  if [ -n "${command_pid:-}" ]; then
    kill -TERM "$command_pid" 2>/dev/null
    for _ in $(seq 1 30); do kill -0 "$command_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$command_pid" 2>/dev/null
    wait "$command_pid" 2>/dev/null
  fi
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$work/slurm.conf" ] && [ ${#pids[@]} -ge 3 ]; then
    # Cancel every job and give slurmd a moment to end its steps cleanly.
    scancel --quiet --full --signal=KILL --user="$(id -un)" 2>/dev/null
    scancel --quiet --user="$(id -un)" 2>/dev/null
    for _ in $(seq 1 50); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.1
    done
  fi
  # The daemons in reverse start order: slurmd, slurmctld, munged.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill -TERM "${pids[$i]}" 2>/dev/null; done
  for _ in $(seq 1 50); do
    alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  for _ in 1 2 3; do
    left=$(stragglers)
    [ -z "$left" ] && break
    # shellcheck disable=SC2086
    kill -KILL $left 2>/dev/null
    sleep 0.2
  done
  left=$(stragglers)
  if [ -n "$left" ]; then
    echo "local_slurm.sh: processes left behind: $left" >&2
    [ $rc -eq 0 ] && rc=71
  fi
  if [ -n "$keep_logs" ]; then mkdir -p "$keep_logs" && cp "$work"/log/*.log "$keep_logs"/ 2>/dev/null; fi
  rm -rf "$work"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
trap 'exit 129' HUP

port_free() { ! ss -Htln "sport = :$1" 2>/dev/null | grep -q .; }
pick_port() {
  local p
  for _ in $(seq 1 100); do
    p=$((20000 + RANDOM % 40000))
    port_free "$p" && port_free $((p + 1)) && { echo "$p"; return 0; }
  done
  return 1
}
ctld_port=$(pick_port) || fail "no free port for slurmctld"
slurmd_port=$((ctld_port + 1))

# munge: a fresh 1024-byte key, the socket in our directory.
head -c 1024 /dev/urandom >"$work/munge/munge.key"
chmod 400 "$work/munge/munge.key"
socket="$work/munge/munge.socket"
env "$marker" munged --foreground --force --socket="$socket" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/munged.seed" \
  --log-file="$work/log/munged.log" >>"$work/log/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 100); do [ -S "$socket" ] && break; sleep 0.05; done
[ -S "$socket" ] || fail "munged did not create its socket"

cpus=$(nproc)
user=$(id -un)
cat >"$work/slurm.conf" <<EOF
ClusterName=penumbra-local
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/state/slurmctld.pid
SlurmdPidFile=$work/spool/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=2
MessageTimeout=10
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
export SLURM_CONF="$work/slurm.conf"

env "$marker" slurmctld -D -i -f "$SLURM_CONF" >>"$work/log/slurmctld.out" 2>&1 &
pids+=($!)
env "$marker" slurmd -D -N localhost -f "$SLURM_CONF" >>"$work/log/slurmd.out" 2>&1 &
pids+=($!)

started=$(date +%s)
state=""
for _ in $(seq 1 600); do
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || fail "a daemon (pid $p) exited while starting"; done
  state=$(sinfo -h -N -o %T 2>/dev/null | head -n1 || true)
  [ "$state" = "idle" ] && break
  sleep 0.1
done
[ "$state" = "idle" ] || fail "the node did not become idle within 60 s (sinfo says '${state:-nothing}')"
echo "local_slurm.sh: one-node cluster up in $(( $(date +%s) - started )) s ($cpus CPUs, SLURM_CONF=$SLURM_CONF)" >&2

export PENUMBRA_LOCAL_SLURM_DIR="$work"
# In the background, so a signal to this script runs the trap at once (bash defers traps while a
# foreground child runs); the trap then ends the command too.
set +e
"$@" &
command_pid=$!
wait "$command_pid"
rc=$?
command_pid=""
set -e
exit $rc
