#!/usr/bin/env bash
# Leak check of the three FMUs: CYCLES instantiate / setup / initialize / set / get / step / free
# cycles (every 10th with FMU states saved, serialized, restored, one freed by the host and one
# left to fmi2FreeInstance) of target/fmu/NAME.fmu under valgrind (memcheck), driven by
# crates/fmi_stress's `lifecycle-cycles`. Fails unless valgrind reports 0 errors and 0 bytes
# definitely lost for each FMU; prints each LEAK SUMMARY.
# Usage: bash tests/fuzz/valgrind_cycles.sh [CYCLES [FMU_NAME ...]]
#   default: 100000 cycles of each of exo_controller, exo_plant_paper, exo_plant_rapier and their
#   FMI 3.0 archives (NAME-fmi3: fmi_stress::cycles3).
#   CPU time under valgrind: about 14 ms per cycle for the controller, 12 ms for the paper plant,
#   50 ms for the Rapier plant (10^5 cycles: 25, 20 and 85 CPU-minutes; measured 62 min wall for
#   the controller on a loaded 2-core machine). The test command runs 300 cycles of each (~25 s).
# Needs the FMUs: bash fmu/NAME/build.sh.
set -euo pipefail
cd "$(dirname "$0")/../.."
cycles="${1:-100000}"
shift || true
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(exo_controller exo_plant_paper exo_plant_rapier
    exo_controller-fmi3 exo_plant_paper-fmi3 exo_plant_rapier-fmi3)
# One build with the feature set of `cargo test --workspace` (the examples bring in the
# dev-dependencies' features): after the test command's test build it compiles nothing, where a
# `-p` selection would compile most dependencies again with its own feature set.
cargo build --release --locked -q --workspace --bins --examples
mkdir -p target/fuzz
. tests/fuzz/valgrind_common.sh
status=0
for name in "${names[@]}"; do
    run_checked "$name: $cycles cycles" "target/fuzz/valgrind-$name-$cycles.log" \
        target/release/lifecycle-cycles "$name" "$cycles"
done
exit $status
