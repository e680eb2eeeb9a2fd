#!/usr/bin/env bash
# Builds target/fmu/exo_controller.fmu: the release cdylib, then a deterministic zip with the
# generated modelDescription.xml and documentation/index.html.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --locked -p exo_controller
cargo run --release --locked -q -p exo_controller --bin package-exo-controller -- \
    target/release/libexo_controller.so target/fmu
