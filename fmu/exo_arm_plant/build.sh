#!/usr/bin/env bash
# Builds the arm plant's cdylib for this machine (Linux x86-64 or aarch64: the binary the tests
# load), a copy without debug info, and packs the two example arms with their scenarios' plants
# through `exofmu fmu arm-plant`:
#   target/fmu/exo_arm_plant-planar-2link.fmu, target/fmu/exo_arm_plant-panda.fmu
# Another arm: `exofmu fmu arm-plant --arm ARM.toml [--scenario S.toml] --out ARM.fmu`
# (docs/own-arm.md). For another platform cross-build the cdylib (`cargo build --release --target
# x86_64-pc-windows-gnu -p exo_arm_plant`, with the toolchains of tests/platforms/setup.sh) and
# give it as `--binary win64=target/x86_64-pc-windows-gnu/release/exo_arm_plant.dll`.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --locked -p exo_arm_plant
case "$(rustc -vV | sed -n 's/^host: //p')" in
    x86_64-unknown-linux-gnu) platform=linux64 ;;
    aarch64-unknown-linux-gnu) platform=aarch64-linux ;;
    *) echo "fmu/exo_arm_plant/build.sh: Linux hosts only (see the comment for others)" >&2; exit 1 ;;
esac
mkdir -p target/fmu/stripped
strip --strip-debug -o target/fmu/stripped/libexo_arm_plant.so target/release/libexo_arm_plant.so
for arm in planar-2link panda; do
    cargo run --release --locked -q -p exo_cli -- fmu arm-plant --arm "models/arms/$arm.toml" \
        --scenario "models/scenarios/own-arm-$arm.toml" \
        --binary "$platform=target/fmu/stripped/libexo_arm_plant.so" \
        --out "target/fmu/exo_arm_plant-$arm.fmu"
done
