#!/usr/bin/env bash
# The call-sequence fuzzer under valgrind memcheck: CALLS random fmi2* calls (NULL, garbage,
# stale and foreign pointers, damaged blobs, wrong states, ...) on each of the three built FMUs;
# fails unless valgrind reports 0 errors (no invalid read or write in the FMU) and 0 bytes
# definitely lost. Usage: bash tests/fuzz/valgrind_fuzz.sh [CALLS [SEED]]
# (default 20000 calls per FMU, about 75 s in all; the test command runs 3000.)
# Needs the FMUs: bash fmu/NAME/build.sh.
set -euo pipefail
cd "$(dirname "$0")/../.."
calls="${1:-20000}"
seed="${2:-77}"
cargo build --release --locked -q -p fmi_stress --bin fuzz-calls
mkdir -p target/fuzz
. tests/fuzz/valgrind_common.sh
status=0
run_checked "fuzz-calls $calls $seed" "target/fuzz/valgrind-fuzz-$calls-$seed.log" \
    target/release/fuzz-calls "$calls" "$seed"
exit $status
