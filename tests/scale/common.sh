# What the scale scripts share; each sources it from the repository root after its `cd`.
# The local Slurm of slurm_up.sh: its folder, and the config the Slurm commands read.
export EXO_SLURM_DIR="${EXO_SLURM_DIR:-/tmp/exofmu-slurm}"
export SLURM_CONF="$EXO_SLURM_DIR/slurm.conf"
fail() { echo "scale: FAILED: $*" >&2; exit 1; }
# Waits until the jobs (comma-separated ids) have left the queue: at most $2 seconds, polling
# every $3 seconds (1 if not given).
wait_jobs() {
    local deadline=$((SECONDS + $2))
    while squeue -h -j "$1" 2>/dev/null | grep -q .; do
        (( SECONDS < deadline )) || { squeue >&2; fail "jobs $1 still queued after $2 s"; }
        sleep "${3:-1}"
    done
}
# Fails unless the job $1 (a campaign's merge job) completed.
require_completed() {
    local state
    state=$(scontrol show job "$1" -o | grep -o 'JobState=[A-Z_]*')
    [ "$state" = JobState=COMPLETED ] || fail "merge job $1: $state"
}
# The release binary every script runs (target/release/exofmu).
cargo build --release --locked -q -p exo_cli
