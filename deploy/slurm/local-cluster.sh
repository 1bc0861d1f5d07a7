#!/usr/bin/env bash
# A one-node Slurm cluster on loopback, for the tests and demos of the Slurm executor.
#   deploy/slurm/local-cluster.sh up      install Slurm and MUNGE if missing, start munged,
#                                         slurmctld and slurmd; wait until the node is idle
#   deploy/slurm/local-cluster.sh down    cancel every job, stop the daemons
#   deploy/slurm/local-cluster.sh status  "up" (exit 0) or "down" (exit 1)
#   deploy/slurm/local-cluster.sh env     the environment Slurm's clients need, as shell exports
# Needs root (it runs the daemons as root with no systemd and no cgroups). Everything lives under
# WHEELWEAR_SLURM_ROOT (default /tmp/wheelwear-slurm): slurm.conf, state, spool, logs, pids.
# See README.md here for this one-node cluster on loopback, and for a real cluster.
set -euo pipefail

root=${WHEELWEAR_SLURM_ROOT:-/tmp/wheelwear-slurm}
conf=$root/slurm.conf
ctld_port=${WHEELWEAR_SLURMCTLD_PORT:-6817}
slurmd_port=${WHEELWEAR_SLURMD_PORT:-6818}

say() { echo "local-cluster: $*" >&2; }

# PID from a pid file, if that process is alive (a zombie is not: PID 1 here reaps late).
alive() {
  local pid
  pid=$(cat "$1" 2>/dev/null) || return 1
  [ -n "$pid" ] && [ -r "/proc/$pid/stat" ] || return 1
  local state
  state=$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null) || return 1
  [ "$state" != Z ]
}

install_packages() {
  if command -v slurmctld >/dev/null && command -v slurmd >/dev/null &&
     command -v sbatch >/dev/null && command -v munged >/dev/null; then
    return
  fi
  if [ "$(id -u)" -ne 0 ]; then
    say "Slurm is not installed and installing it needs root"; exit 1
  fi
  say "installing munge and slurm (slurmctld, slurmd, slurm-client)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >/dev/null
  apt-get install -y -qq --no-install-recommends munge slurmctld slurmd slurm-client >/dev/null
}

write_conf() {
  mkdir -p "$root"/{state,spool,log,run}
  local cpus mem_mb
  cpus=$(nproc)
  # Declaring more memory than the machine has takes the node out of service.
  mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512 ))
  cat > "$conf" <<CONF
ClusterName=wheelwear-local
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$root/log/jobcomp.txt
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=batch_sched_delay=0
SchedulerType=sched/backfill
ReturnToService=2
MinJobAge=600
KillWait=5
StateSaveLocation=$root/state
SlurmdSpoolDir=$root/spool
SlurmctldPidFile=$root/run/slurmctld.pid
SlurmdPidFile=$root/run/slurmd.pid
SlurmctldLogFile=$root/log/slurmctld.log
SlurmdLogFile=$root/log/slurmd.log
MpiDefault=none
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE DefaultTime=01:00:00 State=UP
CONF
}

start_munge() {
  if timeout 5 munge -n 2>/dev/null | timeout 5 unmunge >/dev/null 2>&1; then return; fi
  [ -f /etc/munge/munge.key ] || mungekey --create >/dev/null
  install -d -o munge -g munge -m 0755 /run/munge
  runuser -u munge -- /usr/sbin/munged
  for _ in $(seq 50); do
    timeout 5 munge -n 2>/dev/null | timeout 5 unmunge >/dev/null 2>&1 && return
    sleep 0.1
  done
  say "munged did not start"; exit 1
}

# The node serves jobs: idle, partly or fully allocated, or still completing the last job (a
# test that starts right after another's job may find it "comp" for a moment).
node_idle() {
  case "$(timeout 5 sinfo -h -N -n localhost -o %t 2>/dev/null)" in
    idle | mix | alloc | comp) return 0 ;;
    *) return 1 ;;
  esac
}

up() {
  install_packages
  export SLURM_CONF=$conf
  if alive "$root/run/slurmctld.pid" && alive "$root/run/slurmd.pid" && node_idle; then
    say "already up"; return
  fi
  write_conf
  start_munge
  if ! alive "$root/run/slurmctld.pid"; then
    slurmctld -c -f "$conf"
  fi
  for _ in $(seq 100); do timeout 5 scontrol ping >/dev/null 2>&1 && break; sleep 0.1; done
  if ! alive "$root/run/slurmd.pid"; then
    slurmd -N localhost -f "$conf"
  fi
  for _ in $(seq 200); do
    if node_idle; then say "up (SLURM_CONF=$conf)"; return; fi
    sleep 0.1
  done
  say "the node did not come up; see $root/log"; exit 1
}

down() {
  export SLURM_CONF=$conf
  if [ -f "$conf" ] && alive "$root/run/slurmctld.pid"; then
    timeout 10 scancel --full --quiet --user=root 2>/dev/null || true
    sleep 0.5
  fi
  for d in slurmd slurmctld; do
    if alive "$root/run/$d.pid"; then
      local pid; pid=$(cat "$root/run/$d.pid")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do
        [ -r "/proc/$pid/stat" ] && [ "$(awk '{print $3}' "/proc/$pid/stat")" != Z ] || break
        sleep 0.1
      done
    fi
  done
  say "down"
}

status() {
  export SLURM_CONF=$conf
  if [ -f "$conf" ] && alive "$root/run/slurmctld.pid" && alive "$root/run/slurmd.pid" &&
     node_idle; then
    echo up
  else
    echo down; return 1
  fi
}

case "${1:-}" in
  up) up ;;
  down) down ;;
  status) status ;;
  env) echo "export SLURM_CONF=$conf" ;;
  *) echo "usage: deploy/slurm/local-cluster.sh up|down|status|env" >&2; exit 2 ;;
esac
