#!/usr/bin/env bash
# Builds target/fmu/exo_plant_rapier.fmu: the release cdylib, then a deterministic zip with the
# generated modelDescription.xml and documentation/index.html and the arm files in resources/.
exec bash "$(dirname "$0")/../build.sh" exo_plant_rapier
