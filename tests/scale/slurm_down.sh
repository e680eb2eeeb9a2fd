#!/usr/bin/env bash
# Stops what tests/scale/slurm_up.sh started (slurmd, slurmctld, and munged if it started it),
# by the pids in $EXO_SLURM_DIR/run, waiting (at most 20 s each) until they are gone. Safe to run
# twice, or when nothing is up.
set -uo pipefail
dir="${EXO_SLURM_DIR:-/tmp/exofmu-slurm}"
stop() { # pidfile name
    [ -s "$1" ] || return 0
    local pid; pid=$(cat "$1")
    if kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid" 2>/dev/null
        for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
        if kill -0 "$pid" 2>/dev/null; then
            echo "slurm_down: $2 (pid $pid) ignored SIGTERM for 20 s, killing it" >&2
            kill -KILL "$pid" 2>/dev/null
        fi
    fi
    rm -f "$1"
}
# Jobs first: their processes are children of slurmstepd, which slurmd's stop does not end.
if [ -s "$dir/run/slurmctld.pid" ] && kill -0 "$(cat "$dir/run/slurmctld.pid")" 2>/dev/null; then
    SLURM_CONF="$dir/slurm.conf" scancel --full --quiet --user=root 2>/dev/null || true
    for _ in $(seq 1 50); do
        [ -z "$(SLURM_CONF="$dir/slurm.conf" squeue -h 2>/dev/null)" ] && break
        sleep 0.2
    done
fi
stop "$dir/run/slurmd.pid" slurmd
stop "$dir/run/slurmctld.pid" slurmctld
if [ -e "$dir/run/munged.ours" ]; then
    stop /run/munge/munged.pid munged
    rm -f "$dir/run/munged.ours"
fi
echo "slurm_down: stopped"
