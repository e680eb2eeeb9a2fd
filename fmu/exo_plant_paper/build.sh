#!/usr/bin/env bash
# Builds target/fmu/exo_plant_paper.fmu: the release cdylib, then a deterministic zip with the
# generated modelDescription.xml and documentation/index.html.
exec bash "$(dirname "$0")/../build.sh" exo_plant_paper
