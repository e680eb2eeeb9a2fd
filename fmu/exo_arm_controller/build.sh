#!/usr/bin/env bash
# Builds the arm controller's cdylib for this machine (Linux x86-64 or aarch64: the binary the
# tests load), a copy without debug info, and packs the two example arms with their scenarios'
# controllers through `exofmu fmu arm`, each as FMI 2.0 and FMI 3.0 (one binary serves both):
#   target/fmu/exo_arm_controller-planar-2link.fmu, target/fmu/exo_arm_controller-planar-2link-fmi3.fmu,
#   target/fmu/exo_arm_controller-panda.fmu, target/fmu/exo_arm_controller-panda-fmi3.fmu
# Another arm: `exofmu fmu arm --arm ARM.toml [--scenario S.toml] --out ARM.fmu` (also writes
# ARM-fmi3.fmu; docs/own-arm.md).
# Not in fmu/cross.sh; for another platform cross-build the cdylib (`cargo build --release
# --target x86_64-pc-windows-gnu -p exo_arm_controller`, with the toolchains of
# tests/platforms/setup.sh) and give it as `--binary win64=target/x86_64-pc-windows-gnu/release/exo_arm_controller.dll`.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --locked -p exo_arm_controller
case "$(rustc -vV | sed -n 's/^host: //p')" in
    x86_64-unknown-linux-gnu) platform=linux64 ;;
    aarch64-unknown-linux-gnu) platform=aarch64-linux ;;
    *) echo "fmu/exo_arm_controller/build.sh: Linux hosts only (see the comment for others)" >&2; exit 1 ;;
esac
mkdir -p target/fmu/stripped
strip --strip-debug -o target/fmu/stripped/libexo_arm_controller.so target/release/libexo_arm_controller.so
for arm in planar-2link panda; do
    cargo run --release --locked -q -p exo_cli -- fmu arm --arm "models/arms/$arm.toml" \
        --scenario "models/scenarios/own-arm-$arm.toml" \
        --binary "$platform=target/fmu/stripped/libexo_arm_controller.so" \
        --out "target/fmu/exo_arm_controller-$arm.fmu"
done
