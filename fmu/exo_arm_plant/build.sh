#!/usr/bin/env bash
# Builds the arm plant's cdylib for this machine (the binary the tests load), a copy without debug
# info, and packs the two example arms with their scenarios' plants through `exofmu fmu
# arm-plant`, each as FMI 2.0 and FMI 3.0:
#   target/fmu/exo_arm_plant-{planar-2link,panda}.fmu and -{planar-2link,panda}-fmi3.fmu
# Another arm: `exofmu fmu arm-plant --arm ARM.toml [--scenario S.toml] --out ARM.fmu`
# (docs/own-arm.md). For another platform cross-build the cdylib (`cargo build --release --target
# x86_64-pc-windows-gnu -p exo_arm_plant`, with the toolchains of tests/platforms/setup.sh) and
# give it as `--binary win64=target/x86_64-pc-windows-gnu/release/exo_arm_plant.dll`.
exec bash "$(dirname "$0")/../build.sh" exo_arm_plant
