#!/usr/bin/env bash
# Builds the FMUs of the FMU crates fmu/NAME... on this machine into target/fmu/: the release
# cdylibs, a copy of each without debug info (the release profile keeps line tables for profiling;
# the binary shrinks 5 to 8 times and no host uses them), then the archives, each a deterministic
# zip with the generated modelDescription.xml, documentation/index.html, any resources and the
# binary in the folder of the host's target triple (linux64/.so on x86-64 Linux, win64/.dll on
# Windows, darwin64/.dylib on macOS, aarch64-linux/.so on ARM Linux: the packager's platform
# table, crates/fmi_export/src/package.rs).
# - The paper's FMUs (exo_controller, exo_plant_paper, exo_plant_rapier) are packed by their
#   crate's packager (`package-<name>`): target/fmu/NAME.fmu and NAME-fmi3.fmu.
# - The arm FMUs (exo_arm_controller, exo_arm_plant) are packed by `exofmu fmu arm` and `exofmu
#   fmu arm-plant` for the two example arms with their scenarios (models/arms/, docs/own-arm.md):
#   target/fmu/NAME-{planar-2link,panda}.fmu (and the -fmi3.fmu that the command writes too).
# All the crates are compiled by one cargo call. Cargo unifies the features of the crates one
# call builds, so a separate call per crate would compile most dependencies again with another
# feature set (CI builds all five FMUs at once: its arm FMUs took 288 s on their own). The
# archive with every platform, cross-built from Linux, is fmu/cross.sh's.
# Usage: bash fmu/build.sh NAME... (each fmu/NAME/build.sh calls it with its own name).
set -euo pipefail
cd "$(dirname "$0")/.."
(($# > 0)) || { echo "usage: bash fmu/build.sh NAME..." >&2; exit 2; }
triple="$(rustc -vV | sed -n 's/^host: //p')"
packages=()
for name in "$@"; do
    [[ -f "fmu/$name/Cargo.toml" ]] || { echo "fmu/build.sh: no FMU crate fmu/$name" >&2; exit 2; }
    packages+=(-p "$name")
done
# The arm FMUs are packed by exofmu, which is built in the same call (same feature set).
[[ " $* " != *" exo_arm_"* ]] || packages+=(-p exo_cli)
cargo build --release --locked "${packages[@]}"
mkdir -p target/fmu/stripped
# cargo's file names on this host, and a strip that keeps the exported symbols.
exe=""
case "$triple" in
    *-linux-*) lib_pattern="lib%s.so"; strip_debug=(strip --strip-debug -o) ;;
    *-apple-darwin) lib_pattern="lib%s.dylib"; strip_debug=(bash -c 'cp "$1" "$0" && strip -S "$0"') ;;
    *-windows-*) lib_pattern="%s.dll"; strip_debug=(cp); exe=".exe" ;; # msvc keeps debug info in the .pdb
    *) echo "fmu/build.sh: no FMU platform for the host $triple" >&2; exit 1 ;;
esac
for name in "$@"; do
    # shellcheck disable=SC2059 # the pattern is ours
    lib="$(printf "$lib_pattern" "$name")"
    "${strip_debug[@]}" "target/fmu/stripped/$lib" "target/release/$lib"
    case "$name" in
        exo_arm_controller | exo_arm_plant)
            command=arm; [[ "$name" == exo_arm_controller ]] || command=arm-plant
            for arm in planar-2link panda; do
                "target/release/exofmu$exe" fmu "$command" --arm "models/arms/$arm.toml" \
                    --scenario "models/scenarios/own-arm-$arm.toml" \
                    --binary "$triple=target/fmu/stripped/$lib" --out "target/fmu/$name-$arm.fmu"
            done
            ;;
        *) "target/release/package-${name//_/-}$exe" target/fmu "$triple=target/fmu/stripped/$lib" ;;
    esac
done
