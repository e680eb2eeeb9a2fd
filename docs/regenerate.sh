#!/usr/bin/env bash
# Regenerates the generated documents under docs/ from the code at this commit, then stamps each
# data folder with the command, the commit and a SHA-256 of every input (provenance.json and a
# footer in its documents). `python3 tests/docs/check_docs.py` (part of the test command) fails
# when an input has changed since its folder was stamped: the data is older than its code.
#
#   bash docs/regenerate.sh                      # all of them (about 10 core-minutes)
#   bash docs/regenerate.sh reproduce sweep      # some: reproduce sweep practical-sweep robustness practical own-arm
#
# Inputs: what computes the numbers (the numeric crates' sources, the models/ files, the CLI code
# of the command). Not included: Cargo.lock (dependency versions: a Rapier or nalgebra update
# needs a regeneration by hand) and the host (the results are bit-reproducible on x86-64 Linux).
set -euo pipefail
cd "$(dirname "$0")/.."

EXOFMU=(cargo run --release --locked -q -p exo_cli --)
CORE=(crates/exo_model/src crates/exo_control/src crates/exo_sim/src models/constants models/scenarios)
ARMS=(crates/exo_rigid/src crates/exo_rapier/src models/arms)
stamp() { python3 tests/docs/check_docs.py stamp "$@"; }
inputs() { for p in "$@"; do printf -- '--input\n%s\n' "$p"; done; }

run_sweep() {  # name, out folder
    local cmd="cargo run --release -p exo_cli -- sweep run models/campaigns/$1.toml --out $2 --force"
    rm -rf "$2/worst"
    "${EXOFMU[@]}" sweep run "models/campaigns/$1.toml" --out "$2" --force
    mapfile -t args < <(inputs "${CORE[@]}" crates/exo_campaign/src crates/exo_cli/src/sweep.rs \
        crates/exo_cli/src/load.rs "models/campaigns/$1.toml")
    stamp "$2" --command "$cmd" "${args[@]}" --doc "$2/summary.md"
}

run_compare() {  # name, out folder
    local cmd="cargo run --release -p exo_cli -- compare models/campaigns/$1.toml --out $2 --force"
    "${EXOFMU[@]}" compare "models/campaigns/$1.toml" --out "$2" --force
    mapfile -t args < <(inputs "${CORE[@]}" "${ARMS[@]}" crates/exo_cli/src/compare.rs crates/exo_cli/src/compare \
        crates/exo_cli/src/load.rs "models/campaigns/$1.toml")
    stamp "$2" --command "$cmd" "${args[@]}" --doc "$2/README.md"
}

run_reproduce() {
    # The README's "What reproduces" figures: the JSON of `exofmu reproduce` (not its CSV and
    # figures), with the controller FMU built so that the FMU-in-the-loop rows are run.
    local tmp=target/docs-reproduce
    bash fmu/exo_controller/build.sh > /dev/null
    rm -rf "$tmp" "$tmp.partial" "$tmp.previous"
    "${EXOFMU[@]}" reproduce --out "$tmp"
    mkdir -p docs/reproduce
    find docs/reproduce -name '*.json' ! -name provenance.json -delete
    (cd "$tmp" && find . -name '*.json' -print0 | xargs -0 cp --parents -t ../../docs/reproduce)
    # The CLI files that compute or write these JSON files (not the PNG, CSV or other commands').
    local cli=(main.rs run.rs summary.rs plants.rs fmu_loop.rs convergence.rs load.rs)
    mapfile -t args < <(inputs "${CORE[@]}" "${ARMS[@]}" "${cli[@]/#/crates/exo_cli/src/}" \
        crates/cosim_master/src fmu/exo_controller/src fmu/exo_controller_core/src crates/fmi_export/src)
    stamp docs/reproduce --command "cargo run --release -p exo_cli -- reproduce (JSON copied by bash docs/regenerate.sh reproduce)" "${args[@]}"
}

run_own_arm() {
    # docs/own-arm.md's figures: the example arms' inertia, gravity and gain bounds; the example
    # arms' scenarios on both plants (metrics.json of each, the Panda's figures; not the CSV,
    # 50 MB for the Panda) and the URDF PUMA's rigid run (the cost per period for N = 5).
    local out=docs/own-arm/gain-figures.json
    local cmd="cargo run --release -p exo_rigid --example arm_gain_figures -- $out"
    cargo run --release --locked -q -p exo_rigid --example arm_gain_figures -- "$out"
    local tmp=target/docs-own-arm runs=docs/own-arm/runs
    rm -rf "$tmp" "$runs"
    "${EXOFMU[@]}" run models/scenarios/own-arm-planar-2link.toml --out "$tmp"
    "${EXOFMU[@]}" run models/scenarios/own-arm-panda.toml --out "$tmp"
    "${EXOFMU[@]}" run models/scenarios/urdf-puma560-4.1.toml --plant rigid --out "$tmp"
    mkdir -p "$runs"
    (cd "$tmp" && find . -name metrics.json -print0 | xargs -0 cp --parents -t "../../$runs")
    (cd "$tmp" && find ./own-arm-panda -name '*.png' -print0 | xargs -0 cp --parents -t "../../$runs")
    cmd="$cmd; cargo run --release -p exo_cli -- run models/scenarios/{own-arm-planar-2link,own-arm-panda}.toml --out $tmp, urdf-puma560-4.1.toml --plant rigid (metrics.json and the Panda's PNGs copied to $runs by bash docs/regenerate.sh own-arm)"
    local cli=(arm_run.rs arm_figures.rs plots.rs load.rs models.rs)
    mapfile -t args < <(inputs "${CORE[@]}" "${ARMS[@]}" "${cli[@]/#/crates/exo_cli/src/}" \
        crates/exo_rigid/examples/arm_gain_figures.rs)
    stamp docs/own-arm --command "$cmd" "${args[@]}" --doc docs/own-arm.md
}

targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(reproduce sweep practical-sweep robustness practical own-arm)
for t in "${targets[@]}"; do
    echo "== $t"
    case "$t" in
        reproduce) run_reproduce ;;
        sweep) run_sweep fixed-time-sweep docs/sweep ;;
        practical-sweep) run_sweep practical-sweep docs/practical-sweep ;;
        robustness) run_compare robustness docs/robustness ;;
        practical) run_compare practical docs/practical ;;
        own-arm) run_own_arm ;;
        *) echo "unknown target $t (reproduce sweep practical-sweep robustness practical own-arm)" >&2; exit 2 ;;
    esac
done
python3 tests/docs/check_docs.py
