#!/usr/bin/env bash
# Campaign throughput (issue 7's target: 10,000 ten-second closed loops on the analytic plant in
# under 60 s on 2 cores): runs models/campaigns/throughput-10k.toml (full 10-s runs at 1 kHz, no
# early stop, no step refinement) on 2 threads and prints the wall time and runs per second.
# Not part of the test command. Usage: bash bench/campaign.sh [RUNS_FILE_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-target/bench/throughput}"
cargo build --release --locked -q -p exo_cli
start=$(date +%s.%N)
./target/release/exofmu sweep run models/campaigns/throughput-10k.toml --out "$out" --force --threads 2 > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
end=$(date +%s.%N)
runs=$(($(wc -l < "$out/runs.csv") - 1))
python3 - "$start" "$end" "$runs" <<'PY'
import sys
start, end, runs = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
wall = end - start
print(f"campaign throughput-10k: {runs} runs of 10 s at 1 kHz in {wall:.1f} s wall on 2 threads "
      f"= {runs / wall:.0f} runs/s ({runs * 10.0 / wall:.0f}x real time in aggregate); target < 60 s")
PY
