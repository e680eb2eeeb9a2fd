#!/usr/bin/env bash
# Builds target/fmu/exo_plant_rapier.fmu: the release cdylib, then a deterministic zip with the
# generated modelDescription.xml and documentation/index.html and the arm files in resources/.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --locked -p exo_plant_rapier
cargo run --release --locked -q -p exo_plant_rapier --bin package-exo-plant-rapier -- \
    target/release/libexo_plant_rapier.so target/fmu
