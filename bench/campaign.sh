#!/usr/bin/env bash
# Campaign throughput (issue 23's target: 10,000 ten-second closed loops on the analytic plant in
# under 30 s on 2 cores; issue 7's was 60 s): runs models/campaigns/throughput-10k.toml (full 10-s
# runs at 1 kHz, no early stop, no step refinement) on 2 threads, prints the wall time and runs per
# second and writes them to OUT.json (wall_s, runs, runs_per_s, threads) for bench/report.py.
# Called by bench/run.sh; not part of the test command. Usage: bash bench/campaign.sh [OUT]
# (the sweep's folder; default target/bench/throughput, with OUT.log and OUT.json beside it).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-target/bench/throughput}"
threads=2
mkdir -p "$(dirname "$out")"
cargo build --release --locked -q -p exo_cli
start=$(date +%s.%N)
./target/release/exofmu sweep run models/campaigns/throughput-10k.toml --out "$out" --force --threads "$threads" > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
end=$(date +%s.%N)
runs=$(($(wc -l < "$out/runs.csv") - 1))
python3 - "$start" "$end" "$runs" "$threads" "$out.json" <<'PY'
import json, sys
start, end, runs, threads, path = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
wall = end - start
with open(path, "w") as f:
    json.dump({"wall_s": wall, "runs": runs, "runs_per_s": runs / wall, "threads": threads}, f)
    f.write("\n")
print(f"campaign throughput-10k: {runs} runs of 10 s at 1 kHz in {wall:.1f} s wall on {threads} threads "
      f"= {runs / wall:.0f} runs/s ({runs * 10.0 / wall:.0f}x real time in aggregate); target < 30 s")
PY
