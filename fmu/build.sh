#!/usr/bin/env bash
# Builds target/fmu/NAME.fmu for the FMU crate fmu/NAME: the release cdylib, a copy without debug
# info (the release profile keeps line tables for profiling; the binary shrinks 5 to 8 times and no
# host uses them), then the crate's packager (`package-<name>`), which writes a deterministic zip
# with the generated modelDescription.xml, documentation/index.html and any resources.
# Usage: bash fmu/build.sh NAME (each fmu/NAME/build.sh calls this).
set -euo pipefail
cd "$(dirname "$0")/.."
name="${1:?usage: bash fmu/build.sh NAME}"
cargo build --release --locked -p "$name"
mkdir -p target/fmu/stripped
strip --strip-debug -o "target/fmu/stripped/lib$name.so" "target/release/lib$name.so"
cargo run --release --locked -q -p "$name" --bin "package-${name//_/-}" -- \
    "target/fmu/stripped/lib$name.so" target/fmu
