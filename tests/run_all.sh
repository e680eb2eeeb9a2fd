#!/usr/bin/env bash
# Every check of the project: formatting, lints, docs, all Rust tests, then the controller FMU
# built and driven by fmpy. CI runs exactly this.
# Tests run in release mode: the energy and closed-loop tests take 10^5 steps, and the build is
# shared with the main job (`cargo run --release -p exo_cli -- reproduce`).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy (warnings are errors)"
cargo clippy --release --workspace --all-targets --locked -- -D warnings
echo "== cargo doc (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --release --no-deps --workspace --locked --quiet
echo "== controller FMU: build target/fmu/exo_controller.fmu (the importer's tests load it)"
bash fmu/exo_controller/build.sh
echo "== cargo test"
cargo test --release --workspace --locked
echo "== controller FMU in fmpy (pinned venv in target/py-venv)"
bash tests/python/run.sh
