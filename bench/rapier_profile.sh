#!/usr/bin/env bash
# Where one Rapier plant step spends its instructions: bash bench/rapier_profile.sh [ITERATIONS...]
#
# Builds the step_rapier example (release profile, as exofmu and the FMUs are built), runs it under
# callgrind for 2000 steps of 1 ms from the criterion bench's start state under its gravity-holding
# torque (reset every 1000 steps, as the bench does), collecting only the steps
# (--toggle-collect=step_rapier::step), and prints the per-phase table of bench/rapier_profile.py
# for each number of solver iterations (default: 1 and 4). Instruction counts are repeatable to a
# few instructions per step whatever the machine's load; wall times under valgrind mean nothing.
# Results: target/rapier-profile/callgrind.iters<N>.out (open with callgrind_annotate or kcachegrind).
# Takes about 30 s with the example built. STEPS=... overrides the step count.
set -euo pipefail
cd "$(dirname "$0")/.."

steps="${STEPS:-2000}"
iterations=("$@")
[ ${#iterations[@]} -gt 0 ] || iterations=(1 4)
command -v valgrind >/dev/null || { echo "rapier_profile: valgrind not found" >&2; exit 1; }

cargo build --release --locked -q -p exo_rapier --example step_rapier
out=target/rapier-profile
mkdir -p "$out"
for n in "${iterations[@]}"; do
    file="$out/callgrind.iters$n.out"
    valgrind --tool=callgrind --toggle-collect='step_rapier::step' --callgrind-out-file="$file" \
        target/release/examples/step_rapier --iterations "$n" --steps "$steps" \
        >"$out/step_rapier.iters$n.json" 2>"$out/callgrind.iters$n.log"
    echo "== num_solver_iterations = $n, $steps steps of 1 ms ($file)"
    python3 bench/rapier_profile.py "$file" --steps "$steps"
    echo
done
