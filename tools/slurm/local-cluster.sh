#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for the farm's tests and for
# trying glanz-farm without a real cluster: its own munge key and munged, a
# slurm.conf with its own state, spool, pid and log files under one folder,
# slurmctld and slurmd on free loopback ports, all run as root without
# systemd or cgroups.
#
#   tools/slurm/local-cluster.sh start|stop|status
#
# The folder is ${GLANZ_CLUSTER_DIR:-/tmp/glanz-cluster}. `start` reuses a
# cluster that is already up there and prints the line that points clients
# at it (export SLURM_CONF=...). `stop` ends every process it started, and
# any job still running, by their pids.
set -euo pipefail

dir=$(realpath -m "${GLANZ_CLUSTER_DIR:-/tmp/glanz-cluster}")
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"
# Every daemon carries this in its environment, and so does every
# slurmstepd slurmd spawns: stop finds leftovers by it, not by name.
token="GLANZ_CLUSTER_TOKEN=$dir"

say() { echo "local-cluster: $*" >&2; }

alive() { [ -n "${1:-}" ] && kill -0 "$1" 2>/dev/null; }

pid_of() { cat "$dir/run/$1.pid" 2>/dev/null || true; }

running() {
  local d
  for d in munged slurmctld slurmd; do alive "$(pid_of $d)" || return 1; done
  sinfo -h -o %T >/dev/null 2>&1
}

# Processes of this cluster that are still there: the daemons and steps
# (by the token in their environment) and the jobs' own processes (by the
# SLURM_CONF of this cluster together with a SLURM_JOB_ID).
leftovers() {
  local p envf
  for envf in /proc/[0-9]*/environ; do
    p=${envf#/proc/}; p=${p%/environ}
    [ "$p" = "$$" ] && continue
    tr '\0' '\n' 2>/dev/null < "$envf" | awk -v t="$token" -v c="SLURM_CONF=$conf" '
      $0 == t { found = 1 } $0 == c { conf = 1 } /^SLURM_JOB_ID=/ { job = 1 }
      END { exit !(found || (conf && job)) }' && echo "$p"
  done
  return 0
}

stop_pids() {  # TERM, then KILL whatever is left after $1 seconds
  local wait=$1; shift
  local p t
  [ $# -gt 0 ] || return 0
  kill -TERM "$@" 2>/dev/null || true
  for ((t = 0; t < wait * 10; t++)); do
    local any=0
    for p in "$@"; do alive "$p" && any=1; done
    [ $any -eq 0 ] && return 0
    sleep 0.1
  done
  kill -KILL "$@" 2>/dev/null || true
}

stop() {
  if [ -f "$conf" ] && alive "$(pid_of slurmctld)"; then
    # Cancelled jobs end through their slurmstepd, which cleans up.
    scancel --full --quiet $(squeue -h -o %A 2>/dev/null) 2>/dev/null || true
    for ((t = 0; t < 150; t++)); do
      [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break
      sleep 0.1
    done
  fi
  local d pids=()
  for d in slurmd slurmctld munged; do
    alive "$(pid_of $d)" && pids+=("$(pid_of $d)")
  done
  stop_pids 10 "${pids[@]}"
  mapfile -t pids < <(leftovers)
  [ ${#pids[@]} -gt 0 ] && say "ending leftover processes ${pids[*]}"
  stop_pids 5 "${pids[@]}"
  rm -f "$dir"/run/*.pid
  mapfile -t pids < <(leftovers)
  if [ ${#pids[@]} -gt 0 ]; then
    say "processes of the cluster are still there: ${pids[*]}"
    return 1
  fi
}

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

launch() {  # NAME COMMAND...: in its own session, its pid recorded at once
  local name=$1; shift
  env "$token" setsid "$@" > "$dir/log/$name.out" 2>&1 < /dev/null &
  echo $! > "$dir/run/$name.pid"
}

start() {
  if running; then
    say "reusing the cluster in $dir"
    echo "export SLURM_CONF=$conf"
    return 0
  fi
  stop
  mkdir -p "$dir"/{munge,run,log,state,spool}
  chmod 700 "$dir/munge"

  [ -s "$dir/munge/munge.key" ] ||
    (umask 077; head -c 1024 /dev/urandom > "$dir/munge/munge.key")
  chmod 400 "$dir/munge/munge.key"
  local sock="$dir/munge/munge.socket"
  launch munged munged --foreground --force --socket="$sock" \
    --key-file="$dir/munge/munge.key" --pid-file="$dir/munge/munged.pid" \
    --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
  for ((t = 0; t < 100; t++)); do
    [ -S "$sock" ] && munge -n -S "$sock" 2>/dev/null | unmunge -S "$sock" >/dev/null 2>&1 && break
    alive "$(pid_of munged)" || { say "munged did not start:"; cat "$dir/log/munged.out" >&2; return 1; }
    sleep 0.1
  done
  munge -n -S "$sock" 2>/dev/null | unmunge -S "$sock" >/dev/null 2>&1 ||
    { say "munged does not answer on $sock; its log:"; tail -n 5 "$dir/log/munged.log" >&2; return 1; }

  local host node
  host=$(hostname -s)
  # The node as slurmd itself sees it (CPUs, sockets, cores, memory).
  node=$(slurmd -C | head -n 1 | sed 's/^NodeName=[^ ]* //')
  cat > "$conf" <<CONF
# A single-node cluster for glanz-farm's tests (tools/slurm/local-cluster.sh).
ClusterName=glanz
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.daemon.pid
SlurmdPidFile=$dir/run/slurmd.daemon.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
# Listen on the loopback address only, not on every interface.
CommunicationParameters=NoInAddrAny
ReturnToService=2
MailProg=/bin/true
# Cancelled jobs go at once, and the controller looks at the queue often.
KillWait=2
SchedulerParameters=sched_interval=1
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 $node State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  # A fresh start: no jobs of an earlier run come back from the state.
  rm -rf "${dir:?}/state" "${dir:?}/spool"; mkdir -p "$dir/state" "$dir/spool"
  launch slurmctld slurmctld -D -c -i -f "$conf"
  launch slurmd slurmd -D -f "$conf" -N "$host"
  local state=""
  for ((t = 0; t < 300; t++)); do
    state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
    case $state in
      idle*|mixed*|allocated*) break ;;
      down*|drain*) scontrol update NodeName="$host" State=RESUME 2>/dev/null || true ;;
    esac
    for d in munged slurmctld slurmd; do
      if ! alive "$(pid_of $d)"; then
        say "$d ended during start; its log:"
        tail -n 20 "$dir/log/$d.log" "$dir/log/$d.out" >&2 2>/dev/null || true
        return 1
      fi
    done
    sleep 0.1
  done
  case $state in
    idle*|mixed*|allocated*) ;;
    *) say "node $host did not come up (state '${state:-none}'); logs in $dir/log"; return 1 ;;
  esac
  say "up in $dir (node $host: $node)"
  echo "export SLURM_CONF=$conf"
}

case ${1:-} in
  start) start || { say "start failed; stopping what was started"; stop; exit 1; } ;;
  stop) stop ;;
  status)
    if running; then
      sinfo
      echo "export SLURM_CONF=$conf"
    else
      echo "local-cluster: not running ($dir)"
      exit 3
    fi ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
