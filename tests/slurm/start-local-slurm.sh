#!/usr/bin/env bash
# A one-node SLURM with an accounting database on this machine, for `pytest -m slurm`
# (tests/test_slurm.py).
#
#   tests/slurm/start-local-slurm.sh          # install what is missing, start what is not running
#   eval "$(tests/slurm/start-local-slurm.sh --env)"   # SLURM_CONF for sbatch/squeue/sacct/scancel
#   tests/slurm/start-local-slurm.sh --stop   # stop the daemons it started
#
# Idempotent: packages (Debian's slurmctld, slurmd, slurm-client, slurmdbd, munge,
# mariadb-server) are installed only where missing (needs root and apt), and each daemon is
# started only if it is not running. Everything lives under $FLEXWING_SLURM_DIR (default
# /tmp/flexwing-slurm): slurm.conf, slurmdbd.conf, state, spool, logs, pid files and the MariaDB
# data directory (db/), served on 127.0.0.1:$FLEXWING_SLURM_DB_PORT (default 3307) and the
# socket db/mariadb.sock. munged runs with Debian's default key and socket. No cgroups:
# proctrack/linuxproc and jobacct_gather/linux. Start order: munged, mariadbd, slurmdbd, the
# cluster `flexwing-local` registered with sacctmgr, then slurmctld and slurmd; `sacct` has
# the jobs, and the job-completion log ($FLEXWING_SLURM_DIR/jobcomp.log) too.
set -euo pipefail

DIR="${FLEXWING_SLURM_DIR:-/tmp/flexwing-slurm}"
CONF="$DIR/slurm.conf"
DBDCONF="$DIR/slurmdbd.conf"
DB="$DIR/db"
SOCK="$DB/mariadb.sock"
DB_PORT="${FLEXWING_SLURM_DB_PORT:-3307}"
CLUSTER=flexwing-local
NODE="$(hostname -s)"

if [[ "${1:-}" == "--env" ]]; then
    echo "export SLURM_CONF=$CONF"
    exit 0
fi

# stop the process of a pid file and wait until it has gone
stop_pid() {
    local name="$1" pidfile="$2" pid
    [[ -f "$pidfile" ]] || return 0
    pid="$(cat "$pidfile")"
    if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then
        kill "$pid"
        for _ in $(seq 60); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.5
        done
        echo "stopped $name"
    fi
}

if [[ "${1:-}" == "--stop" ]]; then
    stop_pid slurmd "$DIR/slurmd.pid"
    stop_pid slurmctld "$DIR/slurmctld.pid"
    stop_pid slurmdbd "$DIR/slurmdbd.pid"
    stop_pid mariadbd "$DB/mariadbd.pid"
    if [[ -f "$DIR/munged.started" ]]; then
        munged --stop 2>/dev/null && echo "stopped munged" || true
        rm -f "$DIR/munged.started"
    fi
    exit 0
fi

declare -A pkg=([slurmctld]=slurmctld [slurmd]=slurmd [sbatch]=slurm-client
    [sacct]=slurm-client [sacctmgr]=slurm-client [slurmdbd]=slurmdbd [munged]=munge
    [mariadbd]=mariadb-server [mariadb-install-db]=mariadb-server [mariadb]=mariadb-client)
need=()
for cmd in "${!pkg[@]}"; do
    command -v "$cmd" >/dev/null || need+=("${pkg[$cmd]}")
done
if ((${#need[@]})); then
    mapfile -t need < <(printf '%s\n' "${need[@]}" | sort -u)
    echo "installing ${need[*]}"
    if [[ $(id -u) -ne 0 ]]; then
        echo "not root: install the Debian packages ${need[*]}" >&2
        exit 1
    fi
    # keep the packages' own services (a system MariaDB on /var/lib/mysql) from starting
    policy=""
    if [[ ! -e /usr/sbin/policy-rc.d ]]; then
        policy=/usr/sbin/policy-rc.d
        printf '#!/bin/sh\nexit 101\n' >"$policy" && chmod 755 "$policy"
    fi
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${need[@]}" \
        >/dev/null || { [[ -z "$policy" ]] || rm -f "$policy"; exit 1; }
    [[ -z "$policy" ]] || rm -f "$policy"
fi

mkdir -p "$DIR/state" "$DIR/spool" "$DIR/log" "$DB"
CPUS="$(nproc)"
MEM_MB="$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)"
cat >"$CONF.new" <<EOF
ClusterName=$CLUSTER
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
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=task=5
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=$NODE
AccountingStoreFlags=job_comment
JobCompType=jobcomp/filetxt
JobCompLoc=$DIR/jobcomp.log
MinJobAge=600
KillWait=5
NodeName=$NODE CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=local Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
# a running slurmctld/slurmd of this directory with another configuration (an older version
# of this script) is restarted below
if [[ -f "$CONF" ]] && ! cmp -s "$CONF.new" "$CONF"; then
    stop_pid slurmd "$DIR/slurmd.pid"
    stop_pid slurmctld "$DIR/slurmctld.pid"
fi
mv "$CONF.new" "$CONF"

# job steps (srun inside a batch job, as Snakemake's jobs use) look for the configuration at
# the default path, not at $SLURM_CONF: link it there unless another one exists
if [[ $(id -u) -eq 0 ]]; then
    mkdir -p /etc/slurm
    if [[ ! -e /etc/slurm/slurm.conf || -L /etc/slurm/slurm.conf ]]; then
        ln -sf "$CONF" /etc/slurm/slurm.conf
    fi
fi
export SLURM_CONF="$CONF"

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

# MariaDB: its own data directory, socket and port, run as the mysql user (slurmdbd logs that
# the default innodb_buffer_pool_size, 128 MB, is below its recommendation: harmless here)
if ! { [[ -f "$DB/mariadbd.pid" ]] && kill -0 "$(cat "$DB/mariadbd.pid")" 2>/dev/null; }; then
    if [[ ! -d "$DB/data/mysql" ]]; then
        mkdir -p "$DB/data"
        chown -R mysql:mysql "$DB"
        mariadb-install-db --no-defaults --user=mysql --datadir="$DB/data" --skip-test-db \
            >"$DB/install.log" 2>&1 || { cat "$DB/install.log" >&2; exit 1; }
    fi
    chown -R mysql:mysql "$DB"
    setsid -f mariadbd --no-defaults --user=mysql --datadir="$DB/data" --socket="$SOCK" \
        --port="$DB_PORT" --bind-address=127.0.0.1 --pid-file="$DB/mariadbd.pid" \
        --log-error="$DB/mariadbd.log" --innodb-lock-wait-timeout=900 </dev/null >/dev/null 2>&1
    for _ in $(seq 60); do
        mariadb-admin --no-defaults -S "$SOCK" -u root ping >/dev/null 2>&1 && break
        sleep 0.5
    done
    mariadb-admin --no-defaults -S "$SOCK" -u root ping >/dev/null \
        || { tail -20 "$DB/mariadbd.log" >&2; exit 1; }
    echo "started mariadbd (127.0.0.1:$DB_PORT, $SOCK)"
fi
# the database user of slurmdbd (root reaches the server through the socket, unix_socket auth)
if [[ ! -s "$DB/slurm.pass" ]]; then
    (umask 077 && od -An -tx1 -N12 /dev/urandom | tr -d ' \n' >"$DB/slurm.pass")
fi
PASS="$(cat "$DB/slurm.pass")"
mariadb --no-defaults -S "$SOCK" -u root <<EOF
CREATE USER IF NOT EXISTS 'slurm'@'127.0.0.1';
CREATE USER IF NOT EXISTS 'slurm'@'localhost';
ALTER USER 'slurm'@'127.0.0.1' IDENTIFIED BY '$PASS';
ALTER USER 'slurm'@'localhost' IDENTIFIED BY '$PASS';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost';
EOF

# slurmdbd reads slurmdbd.conf beside $SLURM_CONF; it must be mode 600 and the SlurmUser's
(umask 077 && cat >"$DBDCONF" <<EOF
AuthType=auth/munge
DbdHost=$NODE
SlurmUser=root
PidFile=$DIR/slurmdbd.pid
LogFile=$DIR/log/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$DB_PORT
StorageUser=slurm
StoragePass=$PASS
StorageLoc=slurm_acct_db
EOF
)
chmod 600 "$DBDCONF"
chown root:root "$DBDCONF" 2>/dev/null || true
if ! pgrep -x slurmdbd >/dev/null; then
    slurmdbd && echo "started slurmdbd"
fi
for _ in $(seq 60); do
    sacctmgr -n list cluster format=cluster >/dev/null 2>&1 && break
    sleep 0.5
done
# the cluster (adding it adds the account root and root's association too)
if ! sacctmgr -n -P list cluster format=cluster | grep -qx "$CLUSTER"; then
    sacctmgr -i add cluster "$CLUSTER" >/dev/null && echo "registered cluster $CLUSTER"
fi

if ! pgrep -x slurmctld >/dev/null; then
    slurmctld -f "$CONF" && echo "started slurmctld"
fi
if ! pgrep -x slurmd >/dev/null; then
    slurmd -f "$CONF" && echo "started slurmd"
fi
for _ in $(seq 30); do
    if sinfo -h -o %T 2>/dev/null | grep -qE "idle|mix|alloc"; then
        break
    fi
    sleep 1
done
sinfo
echo
sacctmgr -n -P list association cluster="$CLUSTER" format=cluster,account,user | sed 's/^/association: /'
echo "SLURM_CONF=$CONF; stop with: $0 --stop"
