#!/usr/bin/env bash
# Remakes the README's animation docs/img/view-4.1-first-second.gif: screenshots of the viewer page
# of scenario 4.1 (headless chromium) at 20 times of its first second, slow at the start where the
# torque spike is (plots over the first 0.1 s up to t = 0.1 s, then over 1 s), joined by ImageMagick (apt-get install imagemagick). Not part of the test command.
#   bash tests/view/readme_animation.sh [RUN_DIR]   (default: a fresh run in target/view-test/4.1)
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tests/view/install.sh
command -v convert > /dev/null && convert -version > /dev/null 2>&1 \
    || { echo "error: ImageMagick's \`convert\` is needed: apt-get install imagemagick" >&2; exit 1; }
run="${1:-}"
if [ -z "$run" ]; then
    cargo run --release --locked -q -p exo_cli -- reproduce --out target/view-test \
        --scenario models/scenarios/4.1-fixed-time-tracking.toml --skip-convergence --skip-plants
    run=target/view-test/4.1
fi
cargo run --release --locked -q -p exo_cli -- view "$run" --out "$run/view-readme.html"
frames="$(mktemp -d)"
profile="$(mktemp -d)"
trap 'rm -rf "$frames" "$profile"' EXIT
times=(0 0.001 0.002 0.003 0.005 0.0075 0.01 0.015 0.02 0.03 0.05 0.075 0.1 0.15 0.2 0.3 0.4 0.5 0.7 1)
for i in "${!times[@]}"; do
    # Plots over the first 0.1 s while the torque spike and the observer's convergence happen.
    span=1; awk "BEGIN { exit !(${times[$i]} <= 0.1) }" && span=0.1
    chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --user-data-dir="$profile" --use-angle=swiftshader --enable-unsafe-swiftshader \
        --virtual-time-budget=10000 --hide-scrollbars --window-size=1000,440 \
        --screenshot="$frames/$(printf %02d "$i").png" \
        "file://$PWD/$run/view-readme.html#t=${times[$i]}&span=$span&frame=1000x440" 2> /dev/null
done
# Hold the first and the last frame; 0.4 s per frame between.
convert -loop 0 -delay 120 "$frames/00.png" -delay 40 $(ls "$frames"/*.png | sed '1d;$d') \
    -delay 250 "$frames/19.png" -layers Optimize -colors 128 docs/img/view-4.1-first-second.gif
convert "$frames/04.png" docs/img/view-4.1-t0.005.png
ls -la docs/img/view-4.1-first-second.gif docs/img/view-4.1-t0.005.png
