#!/usr/bin/env bash
# The 10^5-run campaign (tests/scale/scale-1e5.toml: full 10-s closed loops at 1 kHz) through the
# local Slurm of slurm_up.sh: 16 array tasks of 1 CPU on the node's 2 CPUs, then the merge job. Not part of the tests (it takes tens of
# minutes on 2 cores). Writes target/scale-1e5/ (the campaign's results, the sbatch scripts, the
# logs) and prints the wall time from submission to merged results, the merge job's own time,
# and the size of runs.csv.   Usage: bash tests/scale/run_1e5.sh [SHARDS]
set -euo pipefail
cd "$(dirname "$0")/../.."
shards="${1:-16}"
out="$PWD/target/scale-1e5"
source tests/scale/common.sh
rm -rf "$out"
trap 'bash tests/scale/slurm_down.sh' EXIT
bash tests/scale/slurm_up.sh
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
t0=$(date +%s.%N)
target/release/exofmu sweep slurm tests/scale/scale-1e5.toml --shards "$shards" --out "$out" \
    --time 06:00:00 --job-name exofmu-1e5 --submit | tee "$out.log"
ids=$(sed -n 's/^submitted array job \([0-9]*\) .* merge job \([0-9]*\)$/\1,\2/p' "$out.log")
merge=${ids#*,}
wait_jobs "$ids" $((4 * 3600)) 5
t1=$(date +%s.%N)
require_completed "$merge"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
rows=$(($(wc -l < "$out/runs.csv") - 1))
bytes=$(stat -c %s "$out/runs.csv")
# Each task's and the merge's start and end, as Slurm recorded them.
scontrol show job "${ids%,*}" -o | grep -o 'ArrayTaskId=[0-9]* .*StartTime=[^ ]* EndTime=[^ ]*' \
    | sed 's/ .*StartTime=/ start=/; s/EndTime=/end=/' > "$out/task-times.txt" || true
scontrol show job "$merge" -o | grep -o 'StartTime=[^ ]* EndTime=[^ ]*' > "$out/merge-time.txt"
python3 - "$t0" "$t1" "$rows" "$bytes" "$shards" "$out" <<'PY'
import datetime as dt, sys
t0, t1, rows, size, shards, out = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), sys.argv[6]
def span(line):
    f = dict(kv.split("=", 1) for kv in line.split() if "=" in kv)
    a, b = (dt.datetime.fromisoformat(f[k]) for k in ("start", "end")) if "start" in f else \
        (dt.datetime.fromisoformat(f["StartTime"]), dt.datetime.fromisoformat(f["EndTime"]))
    return (b - a).total_seconds()
tasks = [span(l) for l in open(f"{out}/task-times.txt") if l.strip()]
merge = span(open(f"{out}/merge-time.txt").read())
print(f"1e5: {rows} rows through Slurm, {shards} array tasks on 2 CPUs: {t1 - t0:.0f} s from submission to merged results")
print(f"1e5: wall times of the {len(tasks)} of {shards} tasks that Slurm still lists (1 s resolution): "
      f"min {min(tasks):.0f} s, max {max(tasks):.0f} s, mean {sum(tasks) / len(tasks):.0f} s; merge job {merge:.0f} s")
print(f"1e5: runs.csv {size} bytes, {size / rows:.1f} bytes/row")
PY
