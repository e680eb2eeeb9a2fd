#!/usr/bin/env bash
# The performance harness, in one command: bash bench/run.sh
#
# Builds what it needs (exofmu, the time_loop example, the controller and paper plant FMUs, the
# criterion benches), sets up the pinned venv target/bench-venv (bench/requirements.txt), runs every
# measurement, prints the table of medians and ratios and writes docs/performance.md. It is kept out
# of the test command (tests/run_all.sh). Intermediate results go to target/bench/.
# With everything built it took about 4 minutes on 2 cores (3 numpy runs of 10 s are 40 s of it;
# the callgrind runs of 1 s and 2 s of 4.1, if valgrind is installed, a few seconds) before
# bash bench/campaign.sh was added: 60-85 s more (10,000 runs of 10 s; issue 23's target is 30 s).
# On the 2 cores shared with other jobs, under nice -n 19, the measurements took 12 minutes (the
# criterion benches 8.5 of them). From a clean clone add the release, FMU and bench builds (the
# bench profile alone, thin LTO, took 4.5-7 minutes here) and the venv install (about 20 s).
set -euo pipefail
cd "$(dirname "$0")/.."

started="$(date +%s.%N)"
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
out=target/bench
results="$out/results"
rm -rf "$results"
mkdir -p "$results"
log() { echo "bench: $*" >&2; }

log "building exofmu, the time_loop example and the FMUs"
cargo build --release --locked -p exo_cli
cargo build --release --locked -p exo_sim --example time_loop
bash fmu/exo_controller/build.sh
bash fmu/exo_plant_paper/build.sh
log "building the criterion benches"
benches=(-p exo_sim --bench core -p exo_rigid --bench rigid -p exo_rapier --bench rapier
    -p exo_controller --bench abi)
cargo bench --locked --no-run "${benches[@]}"
log "setting up target/bench-venv"
bash tests/python/setup_venv.sh target/bench-venv bench/requirements.txt
py=target/bench-venv/bin/python
exofmu=target/release/exofmu
time_loop=target/release/examples/time_loop

log "reference trajectory: exofmu reproduce (4.1, every period)"
"$exofmu" reproduce --scenario models/scenarios/4.1-fixed-time-tracking.toml --csv-period-s 0 \
    --skip-convergence --skip-plants --out "$out/reproduce" >"$results/reproduce.log"

log "closed loop: numpy vs native, alternating (3 numpy runs of 10 s, about 20 s each)"
for i in 1 2 3; do
    trajectory=()
    [[ $i == 1 ]] && trajectory=(--trajectory "$results/numpy_trajectory.npy")
    "$py" bench/numpy_loop.py --runs 1 "${trajectory[@]}" >"$results/numpy_$i.json"
    "$time_loop" loop --runs 3 >"$results/native_$i.json"
done

log "plant step: MuJoCo"
"$py" bench/mujoco_arm.py --mjcf "$out/arm.xml" >"$results/mujoco.json"

log "criterion benches (short runs)"
criterion_args=(--output-format bencher --warm-up-time 1 --measurement-time 3)
cargo bench --locked -q -p exo_sim --bench core -- "${criterion_args[@]}" >"$results/criterion_core.txt"
cargo bench --locked -q -p exo_rigid --bench rigid -- "${criterion_args[@]}" >"$results/criterion_rigid.txt"
cargo bench --locked -q -p exo_rapier --bench rapier -- "${criterion_args[@]}" >"$results/criterion_rapier.txt"
cargo bench --locked -q -p exo_controller --bench abi -- "${criterion_args[@]}" >"$results/criterion_abi.txt"

log "instruction counts: callgrind on 1 s and 2 s of 4.1 (8000 and 16000 periods; independent of the machine's load)"
if command -v valgrind >/dev/null && command -v callgrind_annotate >/dev/null; then
    bash bench/instructions.sh "$results" >"$results/instructions.txt"
else
    log "valgrind not found: no instruction counts"
fi

log "FMU hosts: fmpy and exofmu system run, alternating"
"$exofmu" system export --out target/system --stop-time 10 >"$results/system_export.log"
for i in 1 2 3; do
    "$py" bench/fmpy_loop.py --stop-time 10 >"$results/fmpy_$i.json"
    t0="$(date +%s.%N)"
    "$exofmu" system run target/system/closed_loop.ssp --output "$out/system_run.csv" \
        >"$results/system_run_$i.log"
    t1="$(date +%s.%N)"
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.6f\n", b - a }' >"$results/system_run_$i.txt"
done

log "Monte Carlo: 1-s runs of 4.1 with perturbed q(0), 2 threads and 1"
"$time_loop" mc --runs 400 --threads 2 --duration 1 --seed 1 >"$results/mc_threads_2.json"
"$time_loop" mc --runs 400 --threads 1 --duration 1 --seed 1 >"$results/mc_threads_1.json"

log "campaign: 10,000 runs of 10 s at 1 kHz on 2 threads (bash bench/campaign.sh)"
bash bench/campaign.sh "$results/campaign" >"$results/campaign.txt"

log "clock rate: a chain of dependent adds (bench/clock.c; for the cycles and IPC of the report)"
if command -v cc >/dev/null; then
    cc -O2 -o "$out/clock" bench/clock.c
    "$out/clock" >"$results/clock.json"
else
    log "no C compiler: no clock rate"
fi

log "report"
"$py" bench/report.py "$results" --reproduce-csv "$out/reproduce/4.1/timeseries.csv" \
    --system-csv "$out/system_run.csv" --started "$started" --load-before "$load_before"
