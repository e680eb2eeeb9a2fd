#!/usr/bin/env bash
# The 3D viewer's browser tests (tests/view/test_view.py): installs chromium if missing, runs
# scenario 4.1 with `reproduce --view`, writes the page again with `exofmu view`, and checks the
# page in headless chromium (poses against exo_rigid's FK, screenshots at t = 0 and 1 s).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tests/view/install.sh
out=target/view-test
cargo run --release --locked -q -p exo_cli -- reproduce --out "$out" \
    --scenario models/scenarios/4.1-fixed-time-tracking.toml --skip-convergence --skip-plants --view
test -f "$out/4.1/view.html" || { echo "error: reproduce --view wrote no $out/4.1/view.html" >&2; exit 1; }
cargo run --release --locked -q -p exo_cli -- view "$out/4.1" --out "$out/4.1/view-cli.html"
cmp "$out/4.1/view.html" "$out/4.1/view-cli.html"
echo "page of 10 s of 4.1: $(stat -c %s "$out/4.1/view.html") bytes"
python3 tests/view/test_view.py "$out/4.1" "$out/4.1/view.html"
