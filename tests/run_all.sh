#!/usr/bin/env bash
# Every check of the project: formatting, lints, docs, and all tests. CI runs exactly this.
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
echo "== cargo test"
cargo test --release --workspace --locked
