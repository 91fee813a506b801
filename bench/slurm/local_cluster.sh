#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for tests/slurm/ and bench/slurm/slurm_bench.sh:
# munged with a key of its own, slurmctld and slurmd with a generated slurm.conf, all under
# a scratch folder. Sourced, not run:
#   source bench/slurm/local_cluster.sh
#   cluster_start WORK || exit 1   # exports SLURM_CONF; prints the daemons' logs on failure
#   ...sbatch, squeue, sinfo...
#   cluster_stop                   # by pid; also called at exit (trap)
# Needs the Debian packages slurm-wlm and munge; runs as root or as any user (SlurmUser is
# the caller).
cluster_pids=()
cluster_run=
cluster_work=

# Safe under `set -e` (the bench): a daemon that is gone already is no error.
cluster_stop() {
  local pid m
  for pid in "${cluster_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${cluster_pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  cluster_pids=()
  # munged runs as a daemon: its pid file names it.
  if [[ -n $cluster_run && -s $cluster_run/munged.pid ]]; then
    m=$(cat "$cluster_run/munged.pid")
    kill "$m" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$m" 2>/dev/null || break; sleep 0.1; done
  fi
  if [[ -n $cluster_run ]]; then rm -rf "$cluster_run"; fi
  cluster_run=
  return 0
}

cluster_logs() {
  local f
  for f in "$cluster_work"/log/*.log; do
    echo "--- $f (last 40 lines)"
    tail -n 40 "$f"
  done
}

cluster_fail() {
  echo "FAIL: $*"
  cluster_logs
  return 1
}

cluster_start() {
  cluster_work=$1
  local work=$1 ctl_port node_port host user conf up pid
  trap cluster_stop EXIT
  mkdir -p "$work"/{state,spool,log}
  # Sockets and pid files in a short folder of their own (a socket path has at most 107 bytes).
  cluster_run=$(mktemp -d /tmp/gp-slurm.XXXXXX)
  chmod 700 "$cluster_run"
  conf=$work/slurm.conf
  export SLURM_CONF=$conf
  # Free TCP ports for the two daemons (another cluster of this kind may hold others).
  read -r ctl_port node_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
  host=$(hostname -s)
  user=$(id -un)
  # munge with a key of this cluster only, on a socket of its own.
  dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
  chmod 400 "$work/munge.key"
  munged --key-file="$work/munge.key" --socket="$cluster_run/munge.sock" --pid-file="$cluster_run/munged.pid" \
    --log-file="$work/log/munged.log" --seed-file="$cluster_run/munged.seed" --force \
    || { cluster_fail "munged did not start"; return 1; }
  cat > "$conf" <<CONF
ClusterName=gptest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$ctl_port
SlurmdPort=$node_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$cluster_run/munge.sock
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$cluster_run/slurmctld.pid
SlurmdPidFile=$cluster_run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
NodeName=gpnode NodeHostname=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=gptest Nodes=gpnode Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -D -f "$conf" >>"$work/log/slurmctld.stdout.log" 2>&1 &
  cluster_pids+=($!)
  slurmd -D -f "$conf" -N gpnode >>"$work/log/slurmd.stdout.log" 2>&1 &
  cluster_pids+=($!)
  up=0
  for _ in $(seq 120); do
    if sinfo -h -N -o '%t' 2>/dev/null | grep -qx 'idle'; then up=1; break; fi
    for pid in "${cluster_pids[@]}"; do
      kill -0 "$pid" 2>/dev/null || { cluster_fail "a Slurm daemon (pid $pid) exited"; return 1; }
    done
    sleep 0.5
  done
  (( up )) || { cluster_fail "the node did not become idle: $(sinfo -N 2>&1 | tr '\n' ' ')"; return 1; }
  echo "cluster up: $(sinfo -h -N -o '%N %t, %c CPUs' 2>&1)"
}
