#!/usr/bin/env bash
# The Reference-FMU comparison (FMI 2.0 and 3.0): our master vs fmpy, bit for bit, and vs the
# reference CSV in each archive. Needs the Reference FMUs ($EXO_REFERENCE_FMUS, else
# ../shared/reference-fmus or /work/shared/reference-fmus). Extra arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/../.."

# One build with the feature set of `cargo test --workspace` (the examples bring in the
# dev-dependencies' features): after the test command's test build it compiles nothing, where a
# `-p` selection would compile most dependencies again with its own feature set.
cargo build --release --locked -q --workspace --bins --examples
bash tests/python/setup_venv.sh
export PYTHONDONTWRITEBYTECODE=1
exec target/py-venv/bin/python -m pytest -q -s -p no:cacheprovider tests/reference "$@"
