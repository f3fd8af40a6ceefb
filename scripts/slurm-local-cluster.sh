#!/usr/bin/env bash
# A throwaway Slurm cluster on this machine, for trying `srt slurm` and for its test
# (scripts/test-slurm.sh): munge, one slurmctld and four slurmd (nodes n1..n4, partition
# "srt") on loopback ports, everything under one directory, no systemd, no cgroups, no
# accounting. Starts in about a second. Needs root (the daemons run jobs as root) and
# Debian's packages slurmctld, slurmd, slurm-client and munge, which it installs with apt-get
# when they are missing and it may.
#
#   scripts/slurm-local-cluster.sh run CMD [ARG...]   start, run CMD with SLURM_CONF set, stop
#   scripts/slurm-local-cluster.sh start              start and leave running; prints SLURM_CONF
#   scripts/slurm-local-cluster.sh stop               stop the daemons that `start` left
#   source scripts/slurm-local-cluster.sh             defines srt_slurm_up, srt_slurm_down,
#                                                     srt_slurm_available (for scripts)
#
# Settings (environment): SRT_SLURM_DIR (default ${TMPDIR:-/tmp}/srt-slurm), the directory
# that holds the configuration, keys, state, logs and PID files; SRT_SLURM_PORT (17200), the
# controller's port, the nodes taking the next four; SRT_SLURM_NODES (4).
# The daemons are stopped by the PIDs they wrote, never by name: other Slurm clusters on the
# machine are left alone. `run` stops them on exit, on Ctrl-C and on failure.

export SRT_SLURM_DIR=${SRT_SLURM_DIR:-${TMPDIR:-/tmp}/srt-slurm}
SRT_SLURM_PORT=${SRT_SLURM_PORT:-17200}
SRT_SLURM_NODES=${SRT_SLURM_NODES:-4}

# Succeeds when the daemons are installed or could be installed; otherwise prints why not
# (the reason a test gives when it skips) and fails.
srt_slurm_available() {
  local missing=() cmd PATH=$PATH:/usr/sbin:/sbin
  for cmd in slurmctld slurmd sbatch squeue scontrol sinfo munged mungekey; do
    command -v "$cmd" >/dev/null 2>&1 || missing+=("$cmd")
  done
  if [ "$(id -u)" != 0 ]; then
    echo "not root: this throwaway cluster runs its daemons and jobs as root"
    return 1
  fi
  if [ ${#missing[@]} -gt 0 ] && ! command -v apt-get >/dev/null 2>&1; then
    echo "no ${missing[*]} and no apt-get to install slurmctld slurmd slurm-client munge"
    return 1
  fi
  return 0
}

# Installs the packages when a command is missing (root with apt-get only).
srt_slurm_install() {
  export PATH=$PATH:/usr/sbin:/sbin
  if command -v slurmctld >/dev/null && command -v slurmd >/dev/null &&
    command -v sbatch >/dev/null && command -v munged >/dev/null; then
    return 0
  fi
  echo "installing slurmctld slurmd slurm-client munge (apt-get)" >&2
  apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      slurmctld slurmd slurm-client munge >/dev/null
}

# Stops the daemons of $SRT_SLURM_DIR by the PIDs they wrote (slurmd and slurmctld through
# `scontrol shutdown` first, then by signal if they linger), then munged.
srt_slurm_down() {
  local r=$SRT_SLURM_DIR pids p
  [ -d "$r/run" ] || return 0
  pids=$(cat "$r"/run/slurm*.pid 2>/dev/null || true)
  if [ -f "$r/slurm.conf" ]; then
    SLURM_CONF=$r/slurm.conf timeout 10 scontrol shutdown >/dev/null 2>&1 || true
  fi
  for p in $pids; do
    timeout 10 tail --pid="$p" -f /dev/null 2>/dev/null || kill "$p" 2>/dev/null || true
  done
  if [ -S "$r/sock/munge.socket" ]; then
    munged -s --socket="$r/sock/munge.socket" >/dev/null 2>&1 || true
  fi
  p=$(cat "$r/run/munged.pid" 2>/dev/null || true)
  if [ -n "$p" ]; then
    timeout 5 tail --pid="$p" -f /dev/null 2>/dev/null || kill "$p" 2>/dev/null || true
  fi
  rm -f "$r"/run/*.pid
}

# Starts munged, slurmctld and the slurmd nodes with a fresh configuration in $SRT_SLURM_DIR
# (whatever was there is stopped and removed), exports SLURM_CONF, and waits until every node
# is idle (30 s at most).
srt_slurm_up() {
  local r=$SRT_SLURM_DIR n=$SRT_SLURM_NODES port=$SRT_SLURM_PORT host i t0 p why
  if ! why=$(srt_slurm_available); then
    echo "cannot start the local Slurm cluster: $why" >&2
    return 1
  fi
  srt_slurm_install || return 1
  srt_slurm_down
  host=$(hostname -s)
  rm -rf "$r"
  mkdir -p "$r"/{key,sock,state,spool,log,run}
  # munged wants every folder above its socket searchable by all.
  p=$r
  while [ "$p" != / ] && [ -n "$p" ]; do
    chmod a+x "$p" 2>/dev/null || true
    p=$(dirname "$p")
  done
  chmod 755 "$r" "$r/sock"
  chmod 700 "$r/key" # munged insists on these modes
  mungekey -c -k "$r/key/munge.key" || return 1
  munged --key-file="$r/key/munge.key" --socket="$r/sock/munge.socket" \
    --pid-file="$r/run/munged.pid" --log-file="$r/log/munged.log" \
    --seed-file="$r/key/munged.seed" || return 1
  cat >"$r/slurm.conf" <<EOF
# Written by scripts/slurm-local-cluster.sh: a throwaway cluster on loopback.
ClusterName=srt
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$r/sock/munge.socket
StateSaveLocation=$r/state
SlurmdSpoolDir=$r/spool/%n
SlurmctldPidFile=$r/run/slurmctld.pid
SlurmdPidFile=$r/run/slurmd.%n.pid
SlurmctldLogFile=$r/log/slurmctld.log
SlurmdLogFile=$r/log/slurmd.%n.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=600
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
SlurmdParameters=config_overrides
NodeName=n[1-$n] NodeHostname=$host NodeAddr=127.0.0.1 Port=[$((port + 1))-$((port + n))] CPUs=2 RealMemory=1000
PartitionName=srt Nodes=n[1-$n] Default=YES MaxTime=60 State=UP
EOF
  export SLURM_CONF=$r/slurm.conf
  t0=$SECONDS
  slurmctld || return 1
  for i in $(seq 1 "$n"); do slurmd -N "n$i" || return 1; done
  until [ "$(timeout 5 sinfo -h -N -o %T 2>/dev/null | grep -c '^idle$')" = "$n" ]; do
    if [ $((SECONDS - t0)) -ge 30 ]; then
      echo "slurm nodes not idle after 30 s:" >&2
      sinfo -N >&2 || true
      return 1
    fi
    sleep 0.2
  done
  echo "slurm up in $((SECONDS - t0)) s: $n nodes, SLURM_CONF=$SLURM_CONF" >&2
}

# Executed rather than sourced: the commands.
if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  set -euo pipefail
  case "${1:-}" in
  run)
    shift
    [ $# -gt 0 ] || set -- sinfo
    trap srt_slurm_down EXIT
    trap 'exit 130' INT
    trap 'exit 143' TERM
    srt_slurm_up
    "$@"
    ;;
  start)
    trap 'srt_slurm_down' ERR
    srt_slurm_up
    trap - ERR
    echo "export SLURM_CONF=$SLURM_CONF   # then sbatch, squeue, srt slurm; stop with: $0 stop"
    ;;
  stop)
    srt_slurm_down
    ;;
  *)
    echo "usage: $0 run CMD [ARG...] | start | stop" >&2
    exit 2
    ;;
  esac
fi
