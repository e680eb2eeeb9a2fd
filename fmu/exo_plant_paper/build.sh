#!/usr/bin/env bash
# Builds target/fmu/exo_plant_paper.fmu: the release cdylib, then a deterministic zip with the
# generated modelDescription.xml and documentation/index.html.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --locked -p exo_plant_paper
# Debug info stays out of the FMU (the release profile keeps line tables for profiling): the binary
# shrinks 5 to 8 times, and no host uses it.
mkdir -p target/fmu/stripped
strip --strip-debug -o target/fmu/stripped/libexo_plant_paper.so target/release/libexo_plant_paper.so
cargo run --release --locked -q -p exo_plant_paper --bin package-exo-plant-paper -- \
    target/fmu/stripped/libexo_plant_paper.so target/fmu
