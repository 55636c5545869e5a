#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for testing `grainflow sweep --slurm` for real:
# munged, slurmctld and slurmd started directly (no systemd), with a minimal slurm.conf.
#   tools/slurm_local.sh start     # installs slurm-wlm and munge with apt-get if missing
#   export SLURM_CONF=$(tools/slurm_local.sh conf)
#   sbatch / squeue / sinfo ...
#   tools/slurm_local.sh stop
#   tools/slurm_local.sh status    # exit status 0 while it runs
# Everything it writes is under $GRAINFLOW_SLURM_DIR (default /tmp/grainflow-slurm); the
# daemons run as root (SlurmUser=root), which is what a throw-away test cluster needs.
set -euo pipefail
dir=${GRAINFLOW_SLURM_DIR:-/tmp/grainflow-slurm}
conf=$dir/etc/slurm.conf
host=$(hostname -s)

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

install_missing() {
  local missing=()
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "slurm_local: installing ${missing[*]}" >&2
    as_root apt-get update -qq
    DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq "${missing[@]}" >/dev/null
  fi
}

write_conf() {
  mkdir -p "$dir"/{etc,state,spool,log,run}
  local mem
  mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
  cat >"$conf" <<EOF
# written by grainflow tools/slurm_local.sh: one node, this machine
ClusterName=grainflow-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
# a requeued job waits cred_expire seconds before it may start again (default 120)
AuthInfo=cred_expire=10
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# no cgroups in a container: processes tracked by parent id, no task binding
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
# finished jobs stay visible to scontrol for 10 minutes (there is no accounting database)
MinJobAge=600
KillWait=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munge() {
  if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then return; fi  # one is up and answers
  as_root mkdir -p /run/munge /var/lib/munge /var/log/munge /etc/munge
  if [ ! -s /etc/munge/munge.key ]; then
    as_root dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  as_root chown -R munge:munge /run/munge /var/lib/munge /var/log/munge /etc/munge
  as_root chmod 0400 /etc/munge/munge.key
  as_root chmod 0755 /run/munge
  as_root runuser -u munge -- /usr/sbin/munged
  touch "$dir/run/munged.ours"  # stop stops it only if start started it
  for _ in $(seq 50); do
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && return
    sleep 0.2
  done
  echo "slurm_local: munged does not answer (see /var/log/munge/munged.log)" >&2
  exit 1
}

stop_daemon() {  # pid file, name
  if [ -s "$1" ]; then
    local pid
    pid=$(cat "$1")
    if kill "$pid" 2>/dev/null; then
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
      kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
      echo "slurm_local: stopped $2 ($pid)" >&2
    fi
    rm -f "$1"
  fi
}

case ${1:-} in
  start)
    install_missing
    write_conf
    start_munge
    if [ -s "$dir/run/slurmctld.pid" ] && kill -0 "$(cat "$dir/run/slurmctld.pid")" 2>/dev/null; then
      echo "slurm_local: already running (SLURM_CONF=$conf)" >&2
    else
      as_root /usr/sbin/slurmctld -f "$conf" -c -i
      as_root /usr/sbin/slurmd -f "$conf" -c
    fi
    export SLURM_CONF=$conf
    for _ in $(seq 60); do
      state=$(sinfo --noheader --nodes="$host" --format=%t 2>/dev/null || true)
      case $state in idle* | mix* | alloc*) break ;; esac
      sleep 1
    done
    case $state in
      idle* | mix* | alloc*) ;;
      *)
        echo "slurm_local: the node did not come up (state '$state'); logs in $dir/log" >&2
        tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
        exit 1
        ;;
    esac
    echo "slurm_local: node $host is $state; export SLURM_CONF=$conf" >&2
    ;;
  stop)
    stop_daemon "$dir/run/slurmd.pid" slurmd
    stop_daemon "$dir/run/slurmctld.pid" slurmctld
    if [ -e "$dir/run/munged.ours" ]; then
      stop_daemon /run/munge/munged.pid munged
      rm -f "$dir/run/munged.ours"
    fi
    ;;
  status)  # exit status 0 when the controller runs
    [ -s "$dir/run/slurmctld.pid" ] && kill -0 "$(cat "$dir/run/slurmctld.pid")" 2>/dev/null
    ;;
  conf)
    echo "$conf"
    ;;
  *)
    echo "usage: $0 start|stop|status|conf" >&2
    exit 2
    ;;
esac
