#!/usr/bin/env bash
# The scale tests (issue 20), on a Slurm cluster and a Ray cluster started here and stopped after:
#   1. tests/scale/scale-ci.toml (800 runs x 2 controllers) in one process: the reference;
#   2. the same through Slurm: `exofmu sweep slurm --shards 8 --submit` (8 array tasks and the
#      merge job): runs.csv sorted equals the reference byte for byte (wall times aside), and the
#      summary is equal;
#   3. faults: array task 3 is killed (SIGKILL) in the middle of its shard; the merge job is then
#      cancelled by Slurm, and a merge by hand refuses naming the missing runs (shard 3/8); the task
#      is run again (sbatch --array=3): it resumes from its .partial file, and while it runs the same
#      shard started by hand refuses (locked); the merge after it is exact again;
#   4. Ray (tests/scale/ray_driver.py, pinned venv target/ray-venv): 8 shards as Ray tasks on a
#      local Ray (num_cpus=2), merged, exact again.
# Every wait is bounded. An engine that cannot be installed or started fails the test, naming it.
set -euo pipefail
cd "$(dirname "$0")/../.."
repo="$PWD"
work="$repo/target/scale"
campaign="$repo/tests/scale/scale-ci.toml"
shards=8
source tests/scale/common.sh
exofmu="$repo/target/release/exofmu"
rm -rf "$work" && mkdir -p "$work"

trap 'bash tests/scale/slurm_down.sh' EXIT
bash tests/scale/slurm_up.sh || fail "Slurm (slurm-wlm, munge) could not be installed or started"

# The states of a job's tasks, one per line (COMPLETED, FAILED, CANCELLED, ...).
states() { scontrol show job "$1" -o | grep -o 'JobState=[A-Z_]*' | cut -d= -f2; }
submitted() { # log -> "ARRAY MERGE"
    sed -n 's/^submitted array job \([0-9]*\) .* merge job \([0-9]*\)$/\1 \2/p' "$1"
}

echo "== scale 1: $campaign in one process"
t0=$SECONDS
"$exofmu" sweep run "$campaign" --out "$work/one" --threads 2 > "$work/one.log"
echo "one process: $((SECONDS - t0)) s"

echo "== scale 2: the same through Slurm, $shards array tasks and a merge job"
t0=$SECONDS
"$exofmu" sweep slurm "$campaign" --shards "$shards" --out "$work/slurm" --time 00:10:00 \
    --submit | tee "$work/slurm.log"
read -r array merge < <(submitted "$work/slurm.log")
[ -n "${merge:-}" ] || fail "no job ids in the output of exofmu sweep slurm --submit"
wait_jobs "$array,$merge" 300
bad=$(states "$array" | grep -vx COMPLETED || true)
[ -z "$bad" ] || fail "array job $array: tasks ended $bad (logs in $work/slurm/logs)"
[ "$(states "$merge")" = COMPLETED ] || fail "merge job $merge: $(states "$merge") (see $work/slurm/logs/merge.log)"
echo "Slurm: $((SECONDS - t0)) s from submission to the merged results"
python3 tests/scale/compare.py "$work/one" "$work/slurm" "Slurm, $shards array tasks"

echo "== scale 3: a task killed in the middle of its shard, run again; merge refusals; the lock"
f="$work/fault"
"$exofmu" sweep slurm "$campaign" --shards "$shards" --out "$f" --job-name exofmu-fault \
    --time 00:10:00 --submit > "$work/fault.log"
read -r array merge < <(submitted "$work/fault.log")
[ -n "${merge:-}" ] || fail "no job ids in the output of exofmu sweep slurm --submit"
partial="$f/shards/shard-3-of-$shards.csv.partial"
lock="$f/shards/shard-3-of-$shards.csv.lock"
deadline=$((SECONDS + 120))
until [ -s "$lock" ] && [ -f "$partial" ] && [ "$(wc -l < "$partial")" -ge 20 ]; do
    (( SECONDS < deadline )) || fail "task 3 did not write 20 rows within 120 s"
    [ -e "$f/shards/shard-3-of-$shards.csv" ] && fail "task 3 finished before it could be killed"
    sleep 0.05
done
pid=$(awk '{print $2}' "$lock")
kill -KILL "$pid"
rows_at_kill=$(($(wc -l < "$partial") - 1))
echo "killed task 3 (pid $pid) after $rows_at_kill of its $((800 / shards * 2)) rows"
wait_jobs "$array,$merge" 300
[ "$(scontrol show job "${array}_3" -o | grep -o 'JobState=[A-Z_]*')" = JobState=FAILED ] \
    || fail "task ${array}_3 is not FAILED after SIGKILL"
[ "$(states "$merge")" = CANCELLED ] || fail "merge job $merge: $(states "$merge"), expected CANCELLED (--kill-on-invalid-dep)"
[ -e "$f/shards/shard-3-of-$shards.csv" ] && fail "the killed task left a finished shard"
# A shard that never finished: the merge refuses and names its runs.
set +e
"$exofmu" sweep merge "$campaign" "$f"/shards/shard-{1..8}-of-$shards.csv --out "$f/early" \
    > /dev/null 2> "$work/early.err"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "merge with shard 3 unfinished exited $rc, expected 2"
grep -q "runs 2, 10, 18, 26" "$work/early.err" && grep -q "shard 3/8" "$work/early.err" \
    && grep -q "no such file: .*shard-3-of-8.csv" "$work/early.err" \
    || fail "the merge's refusal does not name the missing runs: $(cat "$work/early.err")"
echo "merge refused: $(cat "$work/early.err")"
# Task 3 again, as a user would: sbatch --array=3, then the merge after it.
rerun=$(sbatch --parsable --array=3 "$f/slurm/shards.sbatch")
merge2=$(sbatch --parsable --dependency=afterok:"$rerun" "$f/slurm/merge.sbatch")
# While it runs (its lock names its pid), the same shard by hand is refused.
deadline=$((SECONDS + 120))
until [ -s "$lock" ] && [ "$(awk '{print $2}' "$lock")" != "$pid" ]; do
    (( SECONDS < deadline )) || fail "the rerun of task 3 did not take the lock within 120 s"
    sleep 0.05
done
set +e
"$exofmu" sweep run "$campaign" --out "$f/shards" --shard "3/$shards" --resume \
    > /dev/null 2> "$work/twice.err"
rc=$?
set -e
holder=$(awk '{print $2}' "$lock" 2>/dev/null || true)
[ "$rc" -ne 0 ] && grep -q "being run by another process" "$work/twice.err" \
    || fail "the same shard twice at once was not refused: $(cat "$work/twice.err")"
[ -n "$holder" ] && kill -0 "$holder" 2>/dev/null \
    || fail "the rerun of task 3 finished before the second run of its shard: the lock was not tested"
echo "second run of shard 3 refused: $(cat "$work/twice.err")"
wait_jobs "$rerun,$merge2" 300
[ "$(states "$rerun")" = COMPLETED ] || fail "rerun $rerun of task 3: $(states "$rerun")"
[ "$(states "$merge2")" = COMPLETED ] || fail "merge job $merge2: $(states "$merge2")"
done_before=$(sed -n 's/.*jobs (\([0-9]*\) done before).*/\1/p' "$f/logs/shard-3-of-$shards.log" | tail -1)
[ "${done_before:-0}" -ge "$((rows_at_kill - 1))" ] && [ "$done_before" -gt 0 ] \
    || fail "the rerun of task 3 did not resume: ${done_before:-no} rows done before, $rows_at_kill at the kill"
echo "task 3 resumed with $done_before rows done before"
python3 tests/scale/compare.py "$work/one" "$f" "Slurm, task 3 killed and resumed"

trap - EXIT
bash tests/scale/slurm_down.sh

echo "== scale 4: Ray, $shards shards as Ray tasks on a local Ray (2 CPUs)"
bash tests/scale/setup_ray_venv.sh || fail "Ray could not be installed (tests/scale/requirements-ray.txt into target/ray-venv)"
t0=$SECONDS
target/ray-venv/bin/python tests/scale/ray_driver.py --exofmu "$exofmu" --campaign "$campaign" \
    --shards "$shards" --out "$work/ray" || fail "the Ray driver failed (Ray did not start, or a shard failed)"
echo "Ray: $((SECONDS - t0)) s including Ray's start"
python3 tests/scale/compare.py "$work/one" "$work/ray" "Ray, $shards tasks"
echo "scale: all passed"
