#!/usr/bin/env bash
# Runs the Python FMU tests (fmpy against target/fmu/exo_controller.fmu) in the pinned venv.
# Extra arguments go to pytest (e.g. `bash tests/python/run.sh -k serial`).
set -euo pipefail
cd "$(dirname "$0")/../.."

bash tests/python/setup_venv.sh
# No .pytest_cache or __pycache__ in the work tree.
export PYTHONDONTWRITEBYTECODE=1
exec target/py-venv/bin/python -m pytest -q -p no:cacheprovider tests/python "$@"
