#!/usr/bin/env bash
# Starts a one-node Slurm (Debian's slurm-wlm with munge) on this machine, for testing the
# study array job script: `scripts/slurm-local.sh start`, then sbatch as usual, then
# `scripts/slurm-local.sh stop`. Needs root (it installs the packages if they are missing).
set -euo pipefail
state=/tmp/samara-slurm
case "${1:-start}" in
start)
    if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
    fi
    mkdir -p "$state"/{spool,ctld,log} /etc/munge /var/log/munge /run/munge /var/lib/munge
    [ -s /etc/munge/munge.key ] || { dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null; }
    chown -R munge:munge /etc/munge /var/log/munge /run/munge /var/lib/munge 2>/dev/null || true
    chmod 0400 /etc/munge/munge.key
    [ -S /run/munge/munge.socket.2 ] || munged --force
    cpus=$(nproc)
    mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)
    host=$(hostname -s)
    cat > /etc/slurm/slurm.conf <<CONF
ClusterName=samara-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
    slurmctld
    slurmd
    for _ in $(seq 1 60); do
        if sinfo -h -o %T 2>/dev/null | grep -q idle; then
            sinfo
            exit 0
        fi
        sleep 1
    done
    echo "slurm did not come up; logs in $state/log" >&2
    tail -n 20 "$state"/log/*.log >&2 || true
    exit 1
    ;;
stop)
    for pidfile in "$state/slurmd.pid" "$state/slurmctld.pid" /run/munge/munged.pid; do
        [ -s "$pidfile" ] && kill "$(cat "$pidfile")" 2>/dev/null || true
    done
    ;;
*)
    echo "usage: $0 start|stop" >&2
    exit 2
    ;;
esac
