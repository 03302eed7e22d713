#!/usr/bin/env bash
# A one-node Slurm cluster of its own, under one directory, for the tests (issue 26).
#   bash slurm_cluster.sh start DIR   writes DIR/slurm.conf, starts slurmctld and slurmd on
#                                     ports of their own, returns once the node is idle
#   bash slurm_cluster.sh stop DIR    kills both daemons by their pids and waits for them
# Afterwards, `SLURM_CONF=DIR/slurm.conf sbatch ...` submits to this cluster and no other.
# Everything the daemons write (state, spool, logs, pid files) stays under DIR. On failure it
# prints one line naming what failed, with the tail of that daemon's log, and exits 1; every
# wait has a time limit.
#
# What Debian 12's Slurm (22.05) needs for this, as found on a root shell without systemd:
# - AuthType=auth/none with CredType=cred/none: no munge daemon or key. Client commands
#   (sbatch, sinfo) read the same file through SLURM_CONF and so use auth/none too.
# - ProctrackType=proctrack/linuxproc and TaskPlugin=task/none: no cgroup plugin is loaded,
#   so no cgroup.conf is needed and the host's cgroup layout (v1, v2, none) does not matter.
# - SlurmUser/SlurmdUser=root: the daemons run as the user who starts them; Debian's
#   `slurm` user and /var/lib/slurm are not used.
# - ReturnToService=2: a fresh node comes up idle with any value, but one marked DOWN (its
#   slurmd slow to answer on a loaded machine) would stay so for the rest of the test.
# - the host's name and address: the node is named after the short host name (slurmd finds its
#   NodeName by it) and reached at 127.0.0.1, so a name the resolver does not know still works.
set -u

usage() {
  echo "usage: slurm_cluster.sh start|stop DIR" >&2
  exit 2
}
[ $# -eq 2 ] || usage
action=$1
dir=$2

# Seconds to wait for each step; a daemon that does not come up fails within them.
start_limit=40
stop_limit=20

die() {
  echo "slurm_cluster: $*" >&2
  exit 1
}

# The last lines of a daemon's log on one line, for a one-line failure: its log file, or
# what it printed before it had one.
log_tail() {
  local name=$1 log
  for log in "$dir/log/$name.log" "$dir/log/$name.out"; do
    if [ -s "$log" ]; then
      tail -n 3 "$log" | tr '\n' ' ' | sed 's/ *$//'
      return
    fi
  done
  echo "(no log in $dir/log)"
}

# Something listens on 127.0.0.1:PORT. Bash's /dev/tcp, not ss or netstat: a fresh Debian
# may have neither.
port_in_use() {
  (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
}

# Two adjacent free TCP ports from 20000-29999, starting at a place drawn from this shell's
# pid so that two clusters started together rarely try the same pair.
free_port_pair() {
  local base=$((20000 + ($$ * 7) % 9990)) i p
  for i in $(seq 0 499); do
    p=$((20000 + (base - 20000 + 2 * i) % 9998))
    if ! port_in_use "$p" && ! port_in_use $((p + 1)); then
      echo "$p"
      return 0
    fi
  done
  return 1
}

write_conf() {
  local ctld_port=$1 host cpu_line
  # The short name slurmd finds for itself (gethostname, up to the first dot).
  host=$(uname -n)
  host=${host%%.*}
  # slurmd -C reports this host as a NodeName line: its CPUs, layout and RealMemory.
  cpu_line=$(slurmd -C 2>/dev/null | grep '^NodeName=') || die "slurmd -C reports no node"
  cpu_line="NodeName=$host NodeAddr=127.0.0.1 ${cpu_line#NodeName=* }"
  cat >"$dir/slurm.conf" <<EOF
# Written by tests/study/slurm_cluster.sh: a one-node test cluster, all of it under $dir.
ClusterName=curioustest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$((ctld_port + 1))
AuthType=auth/none
CredType=cred/none
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# Without it slurmctld logs an error at start: there is no mail on a test node.
MailProg=/bin/true
$cpu_line State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

# A daemon that exited stays a zombie where pid 1 does not reap: that counts as gone.
alive() {
  [ -n "$1" ] && kill -0 "$1" 2>/dev/null &&
    [ "$(sed -e 's/^.*) //' "/proc/$1/stat" 2>/dev/null | cut -c1)" != Z ]
}

pid_of() {
  [ -s "$dir/pids/$1" ] && cat "$dir/pids/$1"
}

# Starts one daemon in the foreground mode (-D) in the background, its own session so that
# the caller's signals and terminal do not reach it, and its output away from the caller's
# pipes (ctest waits for those to close).
start_daemon() {
  local name=$1
  setsid "$name" -D -f "$dir/slurm.conf" >"$dir/log/$name.out" 2>&1 </dev/null &
  echo $! >"$dir/pids/$name"
}

node_state() {
  SLURM_CONF="$dir/slurm.conf" timeout 5 sinfo -h -N -o %t 2>/dev/null | head -n 1
}

# Both daemons up and the node idle; on failure, which daemon and its log.
wait_idle() {
  local deadline=$((SECONDS + start_limit)) state='' name
  while [ $SECONDS -lt $deadline ]; do
    for name in slurmctld slurmd; do
      if ! alive "$(pid_of $name)"; then
        echo "$name exited at start: $(log_tail "$name")"
        return 1
      fi
    done
    state=$(node_state)
    [ "$state" = idle ] && return 0
    sleep 0.5
  done
  echo "node not idle after ${start_limit}s (state '${state:-none}'):" \
    "slurmctld: $(log_tail slurmctld) slurmd: $(log_tail slurmd)"
  return 1
}

start() {
  local port why
  for cmd in slurmctld slurmd sinfo squeue scancel; do
    command -v "$cmd" >/dev/null || die "$cmd not found (scripts/install-deps.sh installs slurm-wlm)"
  done
  mkdir -p "$dir" || die "cannot make $dir"
  dir=$(cd "$dir" && pwd)
  if alive "$(pid_of slurmctld)" || alive "$(pid_of slurmd)"; then
    die "a cluster is already running under $dir"
  fi
  # A port found free can be taken before the daemon binds it: then try another pair.
  for _ in 1 2 3; do
    rm -rf "$dir/state" "$dir/spool" "$dir/run" "$dir/log" "$dir/pids"
    mkdir -p "$dir/state" "$dir/spool" "$dir/run" "$dir/log" "$dir/pids"
    port=$(free_port_pair) || die "no two adjacent free ports in 20000-29999"
    write_conf "$port"
    start_daemon slurmctld
    start_daemon slurmd
    if why=$(wait_idle); then
      return 0
    fi
    stop_daemons
    grep -qi "address already in use" "$dir"/log/* 2>/dev/null || break
  done
  die "$why"
}

# Jobs still running (a test that failed or timed out midway) are cancelled first: their
# slurmstepd outlives slurmd, so killing the daemons alone would leave them running.
cancel_jobs() {
  local deadline=$((SECONDS + 10))
  alive "$(pid_of slurmctld)" || return 0
  export SLURM_CONF="$dir/slurm.conf"
  [ -n "$(timeout 5 squeue -h -o %i 2>/dev/null)" ] || return 0
  timeout 5 scancel --full --user="$(id -un)" 2>/dev/null
  while [ -n "$(timeout 5 squeue -h -o %i 2>/dev/null)" ] && [ $SECONDS -lt $deadline ]; do
    sleep 0.5
  done
}

# SIGTERM each daemon, then wait; a daemon still there at the time limit gets SIGKILL.
stop_daemons() {
  local name pid deadline
  cancel_jobs
  for name in slurmd slurmctld; do
    pid=$(pid_of $name) || continue
    alive "$pid" && kill -TERM "$pid" 2>/dev/null
  done
  deadline=$((SECONDS + stop_limit))
  for name in slurmd slurmctld; do
    pid=$(pid_of $name) || continue
    while alive "$pid" && [ $SECONDS -lt $deadline ]; do sleep 0.2; done
    if alive "$pid"; then
      kill -KILL "$pid" 2>/dev/null
      echo "slurm_cluster: $name ($pid) did not stop in ${stop_limit}s: killed" >&2
    fi
    rm -f "$dir/pids/$name"
  done
}

case $action in
  start) start ;;
  stop)
    [ -d "$dir" ] || die "no cluster directory $dir"
    stop_daemons
    ;;
  *) usage ;;
esac
