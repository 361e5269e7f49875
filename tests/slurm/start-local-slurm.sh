#!/usr/bin/env bash
# A one-node SLURM on this machine, for `pytest -m slurm` (tests/test_slurm.py).
#
#   tests/slurm/start-local-slurm.sh          # install what is missing, start what is not running
#   eval "$(tests/slurm/start-local-slurm.sh --env)"   # SLURM_CONF for sbatch/squeue/scancel
#   tests/slurm/start-local-slurm.sh --stop   # stop the daemons it started
#
# Idempotent: packages (Debian's slurmctld, slurmd, slurm-client, munge) are installed only
# where missing (needs root and apt), and each daemon is started only if it is not running.
# Everything lives under $FLEXWING_SLURM_DIR (default /tmp/flexwing-slurm): slurm.conf, state,
# spool, logs and pid files. munged runs with Debian's default key and socket. No cgroups and
# no accounting database: proctrack/linuxproc, and the job table comes from the job-completion
# log ($FLEXWING_SLURM_DIR/jobcomp.log) and `squeue`, not from sacct.
set -euo pipefail

DIR="${FLEXWING_SLURM_DIR:-/tmp/flexwing-slurm}"
CONF="$DIR/slurm.conf"
NODE="$(hostname -s)"

if [[ "${1:-}" == "--env" ]]; then
    echo "export SLURM_CONF=$CONF"
    exit 0
fi

if [[ "${1:-}" == "--stop" ]]; then
    for d in slurmd slurmctld; do
        if [[ -f "$DIR/$d.pid" ]] && kill -0 "$(cat "$DIR/$d.pid")" 2>/dev/null; then
            kill "$(cat "$DIR/$d.pid")" && echo "stopped $d"
        fi
    done
    if [[ -f "$DIR/munged.started" ]]; then
        munged --stop 2>/dev/null && echo "stopped munged" || true
        rm -f "$DIR/munged.started"
    fi
    exit 0
fi

need=()
for cmd in slurmctld slurmd sbatch munged; do
    command -v "$cmd" >/dev/null || need+=("$cmd")
done
if ((${#need[@]})); then
    echo "installing slurmctld slurmd slurm-client munge (missing: ${need[*]})"
    if [[ $(id -u) -ne 0 ]]; then
        echo "not root: install the Debian packages slurmctld slurmd slurm-client munge" >&2
        exit 1
    fi
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
        slurmctld slurmd slurm-client munge >/dev/null
fi

mkdir -p "$DIR/state" "$DIR/spool" "$DIR/log"
CPUS="$(nproc)"
MEM_MB="$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)"
cat >"$CONF" <<EOF
ClusterName=flexwing-local
SlurmctldHost=$NODE
AuthType=auth/munge
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$DIR/jobcomp.log
MinJobAge=600
KillWait=5
NodeName=$NODE CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=local Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF

# job steps (srun inside a batch job, as Snakemake's jobs use) look for the configuration at
# the default path, not at $SLURM_CONF: link it there unless another one exists
if [[ $(id -u) -eq 0 ]]; then
    mkdir -p /etc/slurm
    if [[ ! -e /etc/slurm/slurm.conf || -L /etc/slurm/slurm.conf ]]; then
        ln -sf "$CONF" /etc/slurm/slurm.conf
    fi
fi

if ! pgrep -x munged >/dev/null; then
    mkdir -p /run/munge /var/log/munge /var/lib/munge
    chown munge:munge /run/munge /var/log/munge /var/lib/munge 2>/dev/null || true
    if [[ $(id -u) -eq 0 ]]; then
        su -s /bin/sh munge -c munged 2>/dev/null || munged --force
    else
        munged
    fi
    touch "$DIR/munged.started"
    echo "started munged"
fi
if ! pgrep -x slurmctld >/dev/null; then
    slurmctld -f "$CONF" && echo "started slurmctld"
fi
if ! pgrep -x slurmd >/dev/null; then
    slurmd -f "$CONF" && echo "started slurmd"
fi
export SLURM_CONF="$CONF"
for _ in $(seq 30); do
    if sinfo -h -o %T 2>/dev/null | grep -qE "idle|mix|alloc"; then
        break
    fi
    sleep 1
done
sinfo
echo
echo "SLURM_CONF=$CONF; stop with: $0 --stop"
