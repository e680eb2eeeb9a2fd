#!/usr/bin/env bash
# The cost per control period against the number of joints N (issue 26): the native controller in
# the closed loop of `exofmu run` on the rigid-body and the Rapier plant, for the 2-link (N = 2),
# the PUMA through the URDF path (N = 5) and the Panda (N = 7). Each run's `wall_time_s` (the loop
# only, not the CSV) over its periods (duration_s / control_period_s of the scenario); the median
# of ROUNDS runs, with the fastest and slowest, printed and written to target/bench/arm_cost.json.
# A wall-time figure: run it on a quiet machine, and compare figures of one run only.
# Usage: bash bench/arm_cost.sh [ROUNDS] (default 5; a round is 6 runs, 52 s of simulated time,
# which took 4.5 min on the 2 shared cores while other builds ran).
set -euo pipefail
cd "$(dirname "$0")/.."
rounds="${1:-5}"
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "bench/arm_cost.sh: ROUNDS must be a whole number >= 1, not '$rounds'" >&2; exit 2; }
cargo build --release --locked -q -p exo_cli
out=target/bench/arm_cost
rm -rf "$out" && mkdir -p "$out"
scenarios=(own-arm-planar-2link urdf-puma560-4.1 own-arm-panda)
for ((round = 1; round <= rounds; round++)); do
    for s in "${scenarios[@]}"; do
        for plant in rigid rapier; do
            target/release/exofmu run "models/scenarios/$s.toml" --plant "$plant" \
                --out "$out/round-$round" > /dev/null
        done
    done
done
python3 - "$out" "$rounds" "${scenarios[@]}" <<'PY'
import json, pathlib, statistics, sys, tomllib
out, rounds, scenarios = pathlib.Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3:]
rows = []
for s in scenarios:
    scenario = tomllib.loads(pathlib.Path(f"models/scenarios/{s}.toml").read_text())
    periods = round(scenario["duration_s"] / scenario["simulation"]["control_period_s"])
    for plant in ("rigid", "rapier"):
        runs = [json.loads((out / f"round-{r}" / s / plant / "metrics.json").read_text())
                for r in range(1, rounds + 1)]
        us = sorted(m["wall_time_s"] / periods * 1e6 for m in runs)
        rows.append({"scenario": s, "joints": runs[0]["joints"], "plant": plant,
                     "periods": periods, "rounds": rounds,
                     "median_us_per_period": statistics.median(us),
                     "min_us_per_period": us[0], "max_us_per_period": us[-1]})
print(f"cost per control period, median of {rounds} runs (min .. max), µs:")
print(f"{'N':>2}  {'scenario':<22} {'plant':<7} {'median':>8}  range")
for r in rows:
    print(f"{r['joints']:>2}  {r['scenario']:<22} {r['plant']:<7} {r['median_us_per_period']:8.2f}"
          f"  {r['min_us_per_period']:.2f} .. {r['max_us_per_period']:.2f}")
(out.parent / "arm_cost.json").write_text(json.dumps(rows, indent=2) + "\n")
print(f"written: {out.parent / 'arm_cost.json'}")
PY
