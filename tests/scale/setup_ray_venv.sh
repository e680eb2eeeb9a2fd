#!/usr/bin/env bash
# The pinned Ray venv of the scale tests: tests/scale/requirements-ray.txt into target/ray-venv,
# through tests/python/setup_venv.sh (cached by the requirements' sha256).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tests/python/setup_venv.sh target/ray-venv tests/scale/requirements-ray.txt
