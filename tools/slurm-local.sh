#!/bin/sh
# A real single-node Slurm cluster on this machine, for the sweep's Slurm backend and its tests
# (docs/sweeps.md): Debian's slurm-wlm and munge, slurmctld and slurmd on localhost, state
# under $RLNAV_SLURM_DIR (default /tmp/rlnav-slurm). Needs root (munge runs as its user).
#   sh tools/slurm-local.sh start   installs what is missing, writes slurm.conf, starts the daemons, waits for the node
#   sh tools/slurm-local.sh stop    stops them
#   sh tools/slurm-local.sh env     prints the SLURM_CONF line to eval
set -eu
D=${RLNAV_SLURM_DIR:-/tmp/rlnav-slurm}
CONF=$D/slurm.conf
cmd=${1:-start}
case "$cmd" in
env)
  echo "export SLURM_CONF=$CONF"
  ;;
stop)
  for p in slurmd slurmctld; do
    [ -f "$D/$p.pid" ] && kill "$(cat "$D/$p.pid")" 2>/dev/null || true
  done
  [ -f "$D/munged.pid" ] && kill "$(cat "$D/munged.pid")" 2>/dev/null || true
  sleep 1
  ;;
start)
  if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends slurm-wlm munge
  fi
  mkdir -p "$D/state" "$D/spool" "$D/log" /run/munge
  chown munge:munge /run/munge
  chmod 0755 /run/munge
  [ -f /etc/munge/munge.key ] || { dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null; chown munge:munge /etc/munge/munge.key; chmod 0400 /etc/munge/munge.key; }
  if ! munge -n >/dev/null 2>&1; then
    runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/munged.pid
    cp /run/munge/munged.pid "$D/munged.pid" 2>/dev/null || true
  fi
  host=$(hostname -s)
  cpus=$(nproc)
  mem=$(awk '/MemTotal/ {print int($2 / 1024) - 512}' /proc/meminfo)
  cat > "$CONF" <<CONF
ClusterName=rlnav
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=10
MinJobAge=600
DefMemPerCPU=$((mem / cpus))
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=rlnav Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$CONF"
  [ -f "$D/slurmctld.pid" ] && kill "$(cat "$D/slurmctld.pid")" 2>/dev/null || true
  [ -f "$D/slurmd.pid" ] && kill "$(cat "$D/slurmd.pid")" 2>/dev/null || true
  sleep 1
  /usr/sbin/slurmctld -f "$CONF" -i
  /usr/sbin/slurmd -f "$CONF"
  # Bounded wait for the node to be usable.
  i=0
  while [ $i -lt 60 ]; do
    state=$(sinfo -h -o %T 2>/dev/null || true)
    case "$state" in
      idle*|mixed*|allocated*) echo "slurm-local: up ($host, $cpus CPUs); $(echo "export SLURM_CONF=$CONF")"; exit 0 ;;
    esac
    sleep 1
    i=$((i + 1))
  done
  echo "slurm-local: the node did not come up in 60 s; logs in $D/log" >&2
  exit 1
  ;;
*)
  echo "usage: $0 start|stop|env" >&2
  exit 2
  ;;
esac
