#!/usr/bin/env bash
# The call-sequence fuzzer under valgrind memcheck: CALLS random fmi2* calls (NULL, garbage,
# stale and foreign pointers, damaged blobs, wrong states, ...) on each of the three built FMUs;
# fails unless valgrind reports 0 errors (no invalid read or write in the FMU) and 0 bytes
# definitely lost. Usage: bash tests/fuzz/valgrind_fuzz.sh [CALLS [SEED]]
# (default 20000 calls per FMU, about 75 s in all; the test command runs 3000.)
# FMI 3.0: the fmi3 fuzzer (fuzz3-calls) on our three -fmi3.fmu (memory, and the state machine
# against exofmu's documented FMI 3.0 rules, fmi_stress::fuzz3::Rules::Exofmu) and on the 3.0
# Reference FMUs (memory, and the state machine against their own masks).
# Needs the FMUs: bash fmu/NAME/build.sh; the Reference FMUs: $EXO_REFERENCE_FMUS, else
# ../shared/reference-fmus or /work/shared/reference-fmus.
set -euo pipefail
cd "$(dirname "$0")/../.."
calls="${1:-20000}"
seed="${2:-77}"
# One build with the feature set of `cargo test --workspace` (the examples bring in the
# dev-dependencies' features): after the test command's test build it compiles nothing, where a
# `-p` selection would compile most dependencies again with its own feature set.
cargo build --release --locked -q --workspace --bins --examples
mkdir -p target/fuzz
. tests/fuzz/valgrind_common.sh
status=0
run_checked "fuzz-calls $calls $seed" "target/fuzz/valgrind-fuzz-$calls-$seed.log" \
    target/release/fuzz-calls "$calls" "$seed"
reference="${EXO_REFERENCE_FMUS:-}"
for candidate in "$reference" "$(cd .. && pwd)/shared/reference-fmus" /work/shared/reference-fmus; do
    if [ -n "$candidate" ] && [ -d "$candidate/fmi3" ]; then reference="$candidate"; break; fi
done
[ -d "$reference/fmi3" ] || { echo "FAIL: no Reference FMUs (set EXO_REFERENCE_FMUS)" >&2; exit 1; }
run_checked "fuzz3-calls $calls $seed (our FMI 3.0 FMUs)" "target/fuzz/valgrind-fuzz3-ours-$calls-$seed.log" \
    target/release/fuzz3-calls "$calls" "$seed" 1.25e-4 --exofmu-rules \
    target/fmu/exo_controller-fmi3.fmu target/fmu/exo_plant_paper-fmi3.fmu target/fmu/exo_plant_rapier-fmi3.fmu
run_checked "fuzz3-calls $calls $seed (FMI 3.0 Reference FMUs)" "target/fuzz/valgrind-fuzz3-reference-$calls-$seed.log" \
    target/release/fuzz3-calls "$calls" "$seed" 0.01 \
    "$reference"/fmi3/{BouncingBall,Dahlquist,Feedthrough,Stair,VanDerPol,StateSpace}.fmu
exit $status
