#!/usr/bin/env bash
# Starts a one-node Slurm cluster on this machine for the scale tests: Debian's slurm-wlm (22.05)
# and munge, installed if missing (apt-get, as root or through sudo), slurmctld and slurmd on
# localhost (loopback only), node `localhost` with 2 CPUs, no cgroups (proctrack/linuxproc,
# task/none), no accounting database. Everything it writes lives in $EXO_SLURM_DIR (default
# /tmp/exofmu-slurm): slurm.conf, state, spool, logs, pid files. Waits (at most 60 s) until sinfo
# shows the node idle. Stop it with tests/scale/slurm_down.sh. Idempotent: a cluster already up
# from this folder is left as it is.
#
# Use it with:  export SLURM_CONF=$EXO_SLURM_DIR/slurm.conf   (the commands read the config there)
set -euo pipefail
dir="${EXO_SLURM_DIR:-/tmp/exofmu-slurm}"
cpus="${EXO_SLURM_CPUS:-2}"
fail() { echo "slurm_up: $*" >&2; exit 1; }
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
    || ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
    echo "slurm_up: installing slurm-wlm and munge from Debian's packages" >&2
    $SUDO apt-get update -qq || fail "apt-get update failed: cannot install slurm-wlm and munge"
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq slurm-wlm munge >/dev/null \
        || fail "apt-get install slurm-wlm munge failed: Slurm cannot be installed"
fi
for tool in slurmctld slurmd sbatch squeue sinfo scontrol munged munge unmunge; do
    command -v "$tool" >/dev/null || fail "$tool is not on PATH after installing slurm-wlm and munge"
done

mkdir -p "$dir"/{state,spool,log,run}
export SLURM_CONF="$dir/slurm.conf"

# munge: the key and one daemon, ours unless one already answers on the default socket.
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    if [ ! -s /etc/munge/munge.key ]; then
        $SUDO mkdir -p /etc/munge
        $SUDO dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    fi
    $SUDO chown munge:munge /etc/munge/munge.key 2>/dev/null || true
    $SUDO chmod 400 /etc/munge/munge.key
    $SUDO mkdir -p /run/munge /var/log/munge /var/lib/munge
    $SUDO chown munge:munge /run/munge /var/log/munge /var/lib/munge 2>/dev/null || true
    # As the munge user when it exists (munged refuses a key owned by another user).
    if id munge >/dev/null 2>&1; then
        $SUDO runuser -u munge -- munged --pid-file=/run/munge/munged.pid \
            || fail "munged did not start (see /var/log/munge/munged.log)"
    else
        $SUDO munged --force --pid-file=/run/munge/munged.pid \
            || fail "munged did not start (see /var/log/munge/munged.log)"
    fi
    touch "$dir/run/munged.ours"
    for _ in $(seq 1 50); do
        munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
        sleep 0.2
    done
    munge -n | unmunge >/dev/null || fail "munged does not answer on its socket"
fi

# The node's memory as Slurm sees it (90 %, so that slurmd's own check never drains the node).
mem_mib=$(( $(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))
cat >"$SLURM_CONF" <<CONF
# Written by tests/scale/slurm_up.sh: one node, loopback only, no cgroups, no accounting.
ClusterName=exofmu-test
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
ReturnToService=2
MailProg=/bin/true
# Finished jobs stay visible to scontrol for 1 h (the tests and run_1e5.sh read their states).
MinJobAge=3600
SchedulerParameters=sched_interval=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mib State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF

running() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }
if ! running "$dir/run/slurmctld.pid"; then
    slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start (see $dir/log/slurmctld.log)"
fi
if ! running "$dir/run/slurmd.pid"; then
    slurmd -f "$SLURM_CONF" -N localhost || fail "slurmd did not start (see $dir/log/slurmd.log)"
fi

deadline=$((SECONDS + 60))
until sinfo -h -N -o '%t' 2>/dev/null | grep -qx 'idle'; do
    if (( SECONDS > deadline )); then
        sinfo -N -l >&2 || true
        tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
        fail "the node did not become idle within 60 s: Slurm did not start"
    fi
    state=$(sinfo -h -N -o '%t' 2>/dev/null || true)
    # A node left down or drained by an earlier run comes back once its slurmd answers.
    case "$state" in down*|drain*) scontrol update nodename=localhost state=resume 2>/dev/null || true ;; esac
    sleep 1
done
echo "slurm_up: node localhost idle with $cpus CPUs (SLURM_CONF=$SLURM_CONF)"
