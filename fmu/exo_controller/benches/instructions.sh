#!/usr/bin/env bash
# Instructions of one controller step through the C ABI (set 10, get 5, fmi2DoStep) and of the
# same work natively, counted by callgrind (repeatable, unlike wall time on a shared machine):
# bash fmu/exo_controller/benches/instructions.sh [RESULTS_DIR]
#
# Runs the abi bench binary (bench profile, as criterion measures it) with EXO_ABI_STEPS=N and 2N
# under `valgrind --tool=callgrind`; the difference over N is one step with the setup cancelled out.
# Leaves the callgrind files and `callgrind_annotate` self-cost listings in RESULTS_DIR (default
# target/bench/abi-instructions). About 30 s.
set -euo pipefail
cd "$(dirname "$0")/../../.."
results="${1:-target/bench/abi-instructions}"
mkdir -p "$results"
bench="$(cargo bench --locked -q -p exo_controller --bench abi --no-run --message-format=json 2>/dev/null |
    python3 -c 'import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "abi" and m.get("executable"):
        print(m["executable"])')"
n=2000
for path in abi native; do
    for steps in "$n" "$((2 * n))"; do
        out="$results/callgrind_${path}_$steps.out"
        EXO_ABI_PATH="$path" EXO_ABI_STEPS="$steps" valgrind --tool=callgrind \
            --callgrind-out-file="$out" "$bench" 2>"$results/callgrind_${path}_$steps.log"
        (cd "$results" && callgrind_annotate --auto=no --threshold=100 "$(basename "$out")" \
            >"callgrind_self_${path}_$steps.txt" 2>/dev/null)
    done
done
python3 - "$results" "$n" <<'PY'
import re, sys
from pathlib import Path
results, n = Path(sys.argv[1]), int(sys.argv[2])
def total(path):
    for line in path.read_text().splitlines():
        if "PROGRAM TOTALS" in line:
            return int(line.split()[0].replace(",", ""))
    raise SystemExit(f"no PROGRAM TOTALS in {path}")
per = {p: (total(results / f"callgrind_self_{p}_{2 * n}.txt")
           - total(results / f"callgrind_self_{p}_{n}.txt")) / n for p in ("abi", "native")}
print(f"{per['abi']:,.0f} instructions per step through the C ABI (set 10, get 5, fmi2DoStep)")
print(f"{per['native']:,.0f} instructions per step natively (reference sample, evaluate, advance)")
print(f"{per['abi'] - per['native']:,.0f} instructions of ABI overhead "
      f"({per['abi'] / per['native']:.3f}x native)")
PY
