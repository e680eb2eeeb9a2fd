#!/usr/bin/env bash
# Builds target/fmu/exo_plant_paper.fmu: the release cdylib, then a deterministic zip with the
# generated modelDescription.xml and documentation/index.html.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --locked -p exo_plant_paper
cargo run --release --locked -q -p exo_plant_paper --bin package-exo-plant-paper -- \
    target/release/libexo_plant_paper.so target/fmu
