#!/usr/bin/env bash
# Instructions per control period of the section-4.1 closed loop, counted by callgrind (repeatable,
# unlike wall time on a shared machine): bash bench/instructions.sh [RESULTS_DIR]
#
# Runs `time_loop loop` over 1 s and 2 s of 4.1 (8000 and 16000 periods) under
# `valgrind --tool=callgrind`; the difference of the two runs is the cost of 8000 periods with the
# setup cancelled out, whatever the compiler inlined where. Prints the total and the split by source
# file (bench/report.py's groups) and leaves the callgrind files in RESULTS_DIR (default
# target/bench/instructions). Called by bench/run.sh; about 10 s.
set -euo pipefail
cd "$(dirname "$0")/.."
results="${1:-target/bench/instructions}"
mkdir -p "$results"
cargo build --release --locked -q -p exo_sim --example time_loop
time_loop="$PWD/target/release/examples/time_loop"
for seconds in 1 2; do
    valgrind --tool=callgrind --callgrind-out-file="$results/callgrind_$seconds.out" \
        "$time_loop" loop --runs 1 --duration "$seconds" >"$results/callgrind_loop_$seconds.json" \
        2>"$results/callgrind_$seconds.log"
    # Run from the results folder: from the repository root, callgrind_annotate 3.19 shortens the
    # source paths.
    (cd "$results" && callgrind_annotate --auto=no --threshold=100 "callgrind_$seconds.out" \
        >"callgrind_self_$seconds.txt" 2>/dev/null)
done
python3 - "$results" <<'PY'
import sys
from pathlib import Path
sys.path.insert(0, "bench")
from callgrind import callgrind
periods, total, groups = callgrind(Path(sys.argv[1]))
print(f"{total:,.0f} instructions per control period ({periods} periods: 2 s minus 1 s of 4.1)")
for label, n in groups:
    print(f"  {n:8,.0f}  {label}")
PY
