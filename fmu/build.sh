#!/usr/bin/env bash
# Builds target/fmu/NAME.fmu for the FMU crate fmu/NAME on this machine: the release cdylib, a copy
# without debug info (the release profile keeps line tables for profiling; the binary shrinks 5 to
# 8 times and no host uses them), then the crate's packager (`package-<name>`), which writes a
# deterministic zip with the generated modelDescription.xml, documentation/index.html, any
# resources and the binary in the folder of the host's target triple (linux64/.so on x86-64
# Linux, win64/.dll on Windows, darwin64/.dylib on macOS, aarch64-linux/.so on ARM Linux: the
# packager's platform table, crates/fmi_export/src/package.rs). The archive with every platform,
# cross-built from Linux, is fmu/cross.sh's.
# Usage: bash fmu/build.sh NAME (each fmu/NAME/build.sh calls this).
set -euo pipefail
cd "$(dirname "$0")/.."
name="${1:?usage: bash fmu/build.sh NAME}"
triple="$(rustc -vV | sed -n 's/^host: //p')"
cargo build --release --locked -p "$name"
mkdir -p target/fmu/stripped
# cargo's file name of a cdylib on this host, and a strip that keeps the exported symbols.
case "$triple" in
    *-linux-*) lib="lib$name.so"; strip_debug=(strip --strip-debug -o) ;;
    *-apple-darwin) lib="lib$name.dylib"; strip_debug=(bash -c 'cp "$1" "$0" && strip -S "$0"') ;;
    *-windows-*) lib="$name.dll"; strip_debug=(cp) ;; # msvc keeps debug info in the .pdb
    *) echo "fmu/build.sh: no FMU platform for the host $triple" >&2; exit 1 ;;
esac
"${strip_debug[@]}" "target/fmu/stripped/$lib" "target/release/$lib"
cargo run --release --locked -q -p "$name" --bin "package-${name//_/-}" -- \
    target/fmu "$triple=target/fmu/stripped/$lib"
