#!/usr/bin/env bash
# The long call-sequence fuzz run: 10^6 random fmi2* calls (default) on each of the three built
# FMUs through their raw C symbols (crates/fmi_stress, `fuzz-calls`); the test command runs 2*10^4
# per FMU (crates/fmi_stress/tests/fuzz_calls.rs). Fails on any violation, printing each with its
# seed and call index (rerun `fuzz-calls CALLS SEED NAME` to reproduce it).
# Usage: bash tests/fuzz/run_long.sh [CALLS [SEED]]   (about 20 s per FMU for 10^6 calls)
# Needs the FMUs: bash fmu/NAME/build.sh.
set -euo pipefail
cd "$(dirname "$0")/../.."
calls="${1:-1000000}"
seed="${2:-20260101}"
cargo build --release --locked -q -p fmi_stress --bin fuzz-calls
target/release/fuzz-calls "$calls" "$seed"
