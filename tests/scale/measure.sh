#!/usr/bin/env bash
# The measurements of docs/scale.md (not part of the tests; about 10 min on 2 loaded cores):
#   1. throughput-10k (10^4 full 10-s runs) in one process on 2 threads;
#   2. the same 10^4 runs through the local Slurm in 8 and in 64 array tasks of 1 CPU each, from
#      submission to merged results; per-task overhead from the difference;
#   3. the start-up of one task: a shard of a single run, against that run's own time;
#   4. merges: the 8 shards of (2), and 10^6 synthetic rows (the 10^5 rows of run_1e5.sh's
#      target/scale-1e5/runs.csv, each copied to 10 run indices, under scale-1e6.toml's
#      fingerprint); bytes per row.
# Each line of target/scale-measure/results.txt gives the command and its numbers.
set -euo pipefail
cd "$(dirname "$0")/../.."
repo="$PWD"
m="$repo/target/scale-measure"
source tests/scale/common.sh
x="$repo/target/release/exofmu"
c10k="$repo/models/campaigns/throughput-10k.toml"
rm -rf "$m" && mkdir -p "$m"
res="$m/results.txt"
note() { echo "$*" | tee -a "$res"; }
now() { date +%s.%N; }
since() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.2f}')" "$1" "$(now)"; }
note "load average at start: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) CPUs"

# 1. One process.
TIMEFORMAT='%R %U %S'
{ time "$x" sweep run "$c10k" --out "$m/one" --threads 2 > /dev/null 2>&1; } 2> "$m/one.time"
read -r real user sys < "$m/one.time"
note "one process: \`exofmu sweep run models/campaigns/throughput-10k.toml --threads 2\`: wall $real s, user $user s, sys $sys s"

# 2. Through Slurm, 8 and 64 tasks.
trap 'bash tests/scale/slurm_down.sh' EXIT
bash tests/scale/slurm_up.sh > /dev/null
for n in 8 64; do
    t0=$(now)
    "$x" sweep slurm "$c10k" --shards "$n" --out "$m/slurm-$n" --submit > "$m/slurm-$n.log"
    ids=$(sed -n 's/^submitted array job \([0-9]*\) .* merge job \([0-9]*\)$/\1,\2/p' "$m/slurm-$n.log")
    wait_jobs "$ids" 1800 0.5
    wall=$(since "$t0")
    require_completed "${ids#*,}"
    python3 tests/scale/compare.py "$m/one" "$m/slurm-$n" "slurm-$n" >> "$m/compare.txt"
    note "Slurm: \`exofmu sweep slurm models/campaigns/throughput-10k.toml --shards $n --submit\` (tasks of 1 CPU, 2 CPUs): wall $wall s from submission to merged results (merge exact: $(tail -1 "$m/compare.txt" | cut -c1-60)...)"
done
trap - EXIT
bash tests/scale/slurm_down.sh > /dev/null

# 3. Start-up: one run as a shard of its own, against that run's own wall_time_s.
for i in 1 2 3; do
    rm -rf "$m/one-run"
    { time "$x" sweep run "$repo/tests/scale/scale-1e5.toml" --shard 1/100000 --threads 1 \
        --out "$m/one-run" > /dev/null 2>&1; } 2> "$m/one-run.time"
    read -r real user sys < "$m/one-run.time"
    sim=$(python3 -c "import csv,sys; print(next(csv.DictReader(open(sys.argv[1])))['wall_time_s'])" "$m/one-run/shard-1-of-100000.csv")
    note "start-up: \`exofmu sweep run tests/scale/scale-1e5.toml --shard 1/100000 --threads 1\` (1 run): wall $real s, of which the run itself $sim s"
done

# 4. Merges.
files=("$m"/slurm-8/shards/shard-{1..8}-of-8.csv)
{ time "$x" sweep merge "$c10k" "${files[@]}" --out "$m/merge-1e4" --force > /dev/null 2>&1; } 2> "$m/merge.time"
read -r real user sys < "$m/merge.time"
note "merge: \`exofmu sweep merge throughput-10k.toml shard-{1..8}-of-8.csv\` (10^4 rows, summary and plot included): wall $real s"
src="$repo/target/scale-1e5/runs.csv"
if [ -f "$src" ]; then
    # The 10^6 campaign's fingerprint, as the header of its (never submitted) scripts gives it.
    "$x" sweep slurm "$repo/tests/scale/scale-1e6.toml" --shards 100 --out "$m/fp" > /dev/null
    fp=$(sed -n 's/.*fingerprint \([0-9a-f]*\)).*/\1/p' "$m/fp/slurm/shards.sbatch")
    python3 - "$src" "$fp" "$m/synthetic" <<'PY'
import sys
from pathlib import Path
src, fp, out = sys.argv[1], sys.argv[2], Path(sys.argv[3])
out.mkdir(parents=True, exist_ok=True)
lines = open(src).read().splitlines()
header, body = lines[0], lines[1:]
for j in range(10):
    with open(out / f"copy-{j}.csv", "w") as f:
        f.write(header + "\n")
        for line in body:
            camp, run, rest = line.split(",", 2)
            f.write(f"{fp},{int(run) + j * len(body)},{rest}\n")
PY
    { time "$x" sweep merge "$repo/tests/scale/scale-1e6.toml" "$m"/synthetic/copy-{0..9}.csv \
        --out "$m/merge-1e6" --force > /dev/null 2>&1; } 2> "$m/merge6.time"
    read -r real user sys < "$m/merge6.time"
    rows=$(($(wc -l < "$m/merge-1e6/runs.csv") - 1))
    bytes=$(stat -c %s "$m/merge-1e6/runs.csv")
    note "merge: \`exofmu sweep merge tests/scale/scale-1e6.toml copy-{0..9}.csv\` ($rows synthetic rows, summary and plot included): wall $real s, user $user s; runs.csv $bytes bytes ($((bytes / rows)) bytes/row)"
    { time python3 -c "import csv,sys; print(sum(1 for _ in csv.DictReader(open(sys.argv[1]))))" "$m/merge-1e6/runs.csv" > /dev/null; } 2> "$m/read6.time"
    read -r real user sys < "$m/read6.time"
    note "read: \`python3 csv.DictReader\` over the 10^6-row runs.csv: wall $real s"
else
    note "merge of 10^6 rows skipped: run tests/scale/run_1e5.sh first (its runs.csv is the source)"
fi
note "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
