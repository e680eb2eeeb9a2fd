#!/usr/bin/env bash
# Leak check of the three FMUs: CYCLES instantiate / setup / initialize / set / get / step / free
# cycles (every 10th with FMU states saved, serialized, restored, one freed by the host and one
# left to fmi2FreeInstance) of target/fmu/NAME.fmu under valgrind (memcheck), driven by
# crates/fmi_stress's `lifecycle-cycles`. Fails unless valgrind reports 0 errors and 0 bytes
# definitely lost for each FMU; prints each LEAK SUMMARY.
# Usage: bash tests/fuzz/valgrind_cycles.sh [CYCLES [FMU_NAME ...]]
#   default: 100000 cycles of each of exo_controller, exo_plant_paper, exo_plant_rapier
#   (about 25 min each for the controller and the paper plant, more for the Rapier plant, on one
#   core); the test command runs 300 cycles of each (about 25 s in all).
# Needs the FMUs: bash fmu/NAME/build.sh.
set -euo pipefail
cd "$(dirname "$0")/../.."
cycles="${1:-100000}"
shift || true
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(exo_controller exo_plant_paper exo_plant_rapier)
cargo build --release --locked -q -p fmi_stress --bin lifecycle-cycles
mkdir -p target/fuzz
. tests/fuzz/valgrind_common.sh
status=0
for name in "${names[@]}"; do
    run_checked "$name: $cycles cycles" "target/fuzz/valgrind-$name-$cycles.log" \
        target/release/lifecycle-cycles "$name" "$cycles"
done
exit $status
