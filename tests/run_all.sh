#!/usr/bin/env bash
# Every check of the project: formatting, lints, docs, the Pinocchio golden regenerated, all Rust
# tests, then the controller FMU built and driven by fmpy (and the Python tests of the golden). CI
# runs exactly this.
# The Rust tests compare the rigid-body dynamics with Pinocchio's golden
# (tests/python/pinocchio_golden.py, pin pinned in tests/python/requirements.txt), regenerated here
# into target/golden/ and passed to them as EXO_PINOCCHIO_GOLDEN; the last step's pytest checks that
# the committed tests/golden/ copy is what the script writes.
# Tests run in release mode: the energy and closed-loop tests take 10^5 steps, and the build is
# shared with the main job (`cargo run --release -p exo_cli -- reproduce`).
set -euo pipefail
cd "$(dirname "$0")/.."

# --- phase timing: `phase TITLE` starts a section (printed as `== TITLE`) and ends the one before;
# the seconds of every section are printed as a table when the run ends, also when a check fails,
# so that each CI log says where its time went. A new section starts with `phase`, not `echo`.
ci_start=$SECONDS phase_title="" phase_start=$SECONDS phase_table=""
phase_close() {
    [[ -z "$phase_title" ]] ||
        phase_table+="$(printf '%6d s  %.100s' "$((SECONDS - phase_start))" "$phase_title")"$'\n'
    phase_title=""
}
phase() {
    phase_close
    phase_title="$1" phase_start=$SECONDS
    echo "== $1"
}
# The background cross-builds (the platforms block) are stopped with the run, whatever ends it.
cross_pid=""
ci_exit() {
    local rc=$?
    [[ -z "$cross_pid" ]] || kill -- "-$cross_pid" 2>/dev/null || true
    phase_close
    echo "== time per section, $((SECONDS - ci_start)) s in all$( ((rc == 0)) || echo ", stopped by a failure (exit $rc) in the last one"):"
    printf '%s' "$phase_table"
}
trap ci_exit EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
# --- end of phase timing

# --- docs check (issue 28): every marked number in README.md, ARCHITECTURE.md and docs/ against its
# data, and each generated folder's inputs against provenance.json; the checker's own tests first.
phase "docs check: marked figures against their data (tests/docs/check_docs.py)"
python3 tests/docs/test_check_docs.py -q
python3 tests/docs/check_docs.py
# --- end of docs check
phase "cargo fmt --check"
cargo fmt --all -- --check
phase "cargo clippy (warnings are errors)"
cargo clippy --release --workspace --all-targets --locked -- -D warnings
phase "cargo doc (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --release --no-deps --workspace --locked --quiet
# The FMUs, then every test target, each by one cargo call: cargo unifies the features of the
# crates a call builds, so the FMU crates built one by one compiled most dependencies again
# (fmu/build.sh). The test build has the dev-dependencies' features too, so it is a second one.
phase "FMUs: target/fmu/ (the controller, the paper and Rapier plants, the arm controller and arm plant for the two example arms; FMI 2.0 and 3.0), one cargo build"
bash fmu/build.sh exo_controller exo_plant_paper exo_plant_rapier exo_arm_controller exo_arm_plant
phase "cargo test: build every test target (cargo test --no-run)"
cargo test --release --workspace --locked --no-run
phase "system files: target/system/ (OSP, SSD, .ssp + FMUs) for the libcosim tests"
target/release/examples/write_system target/system
phase "Pinocchio goldens: target/golden/pinocchio-{puma560-5dof,panda,planar-2link}.json (pinned venv in target/py-venv)"
bash tests/python/setup_venv.sh
target/py-venv/bin/python tests/python/pinocchio_golden.py --out target/golden/pinocchio-puma560-5dof.json
target/py-venv/bin/python tests/python/pinocchio_golden.py --golden panda --out target/golden/pinocchio-panda.json
target/py-venv/bin/python tests/python/pinocchio_golden.py --golden planar-2link --out target/golden/pinocchio-planar-2link.json
export EXO_PINOCCHIO_GOLDEN="$PWD/target/golden/pinocchio-puma560-5dof.json"
export EXO_PINOCCHIO_GOLDEN_PANDA="$PWD/target/golden/pinocchio-panda.json"
export EXO_PINOCCHIO_GOLDEN_PLANAR_2LINK="$PWD/target/golden/pinocchio-planar-2link.json"
phase "cargo test: run"
cargo test --release --workspace --locked
# --- platforms (issue 18), part 1: the cross-builds, in the background ---------------------------
# fmu/cross.sh is CPU-bound and the sections from here to the platforms block are mostly
# single-threaded (fmpy, valgrind, pytest, chromium, Slurm/Ray waits), so it runs beside them at a
# lower priority, its output in target/ci/cross.log. The installs stay in the foreground (apt's
# lock: the valgrind section may install too). The platforms block waits for it, shows its log
# and fails if it failed; tests/platforms/run.sh then finds the builds up to date.
phase "platforms: installs (tests/platforms/setup.sh), then fmu/cross.sh in the background (log: target/ci/cross.log)"
bash tests/platforms/setup.sh
mkdir -p target/ci
# setsid: the build gets a process group of its own, which ci_exit stops if the run ends first.
setsid nice -n 10 bash fmu/cross.sh > target/ci/cross.log 2>&1 &
cross_pid=$!
# --- end of platforms part 1
# ---- issue 19 (import): the Reference FMUs, FMI 2.0 and 3.0 -------------------------------------
# Our master's result equals fmpy's bit for bit on every Co-Simulation Reference FMU of both
# versions, and the reference CSV inside each archive; Clocks (Scheduled Execution) is refused.
phase "Reference FMUs: our master = fmpy (FMI 2.0 and 3.0)"
bash tests/reference/run.sh
# ---- end issue 19 (import) ------------------------------------------------------------------------
# ---- issue 22: exofmu as an installed tool --------------------------------------------------------
# `cargo install` (reusing the release build above) into target/install, `exofmu reproduce` from an
# empty folder, and the README's main command in the repository: the two summary.json must be the
# same but for wall times (the FMU rows included: the controller FMU is compiled into exofmu).
phase "installed exofmu: reproduce from an empty folder = the README command in the repository"
CARGO_TARGET_DIR="$PWD/target" cargo install --locked --quiet --path crates/exo_cli --root target/install
rm -rf target/reproduce && mkdir -p target/reproduce/empty-folder
(cd target/reproduce/empty-folder && ../../install/bin/exofmu reproduce --out installed > ../installed.log)
cargo run --release --locked -q -p exo_cli -- reproduce --out target/reproduce/repo > target/reproduce/repo.log
target/py-venv/bin/python - target/reproduce/repo/summary.json \
    target/reproduce/empty-folder/installed/summary.json <<'PY'
import json, sys
TIMES = {"wall_time_s", "loop_wall_time_s", "real_time_factor"}
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in TIMES}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
repo, installed = (strip(json.load(open(p))) for p in sys.argv[1:3])
assert installed["fmu_in_the_loop"] and installed["plants"], "no FMU-in-the-loop rows"
assert all(p["fmu"]["bit_identical"] for p in installed["plants"]), "an FMU row differs from native"
if repo != installed:
    sys.exit("the installed exofmu's summary.json differs from the repository's")
print("same summary.json (wall times aside), FMU rows included")
PY
if grep -q "not run" target/reproduce/empty-folder/installed/plants/plants.md; then
    echo "plants.md has a row that was not run" >&2; exit 1
fi
# ---- end of issue 22 ---------------------------------------------------------------------------------
if ! command -v valgrind > /dev/null; then
    echo "== installing valgrind from Debian's packages (the leak and fuzz checks need it)"
    SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    $SUDO apt-get update -qq && $SUDO apt-get install -y -qq valgrind
fi
phase "leak check: 300 lifecycle cycles of each FMU under valgrind (10^5: bash tests/fuzz/valgrind_cycles.sh)"
bash tests/fuzz/valgrind_cycles.sh 300
phase "the call-sequence fuzzer under valgrind: 3000 calls per FMU (more: bash tests/fuzz/valgrind_fuzz.sh)"
bash tests/fuzz/valgrind_fuzz.sh 3000
phase "the FMUs in fmpy, FMI 2.0 and 3.0 (pinned venv in target/py-venv; the 3.0 ones: tests/python/test_fmi3_fmus.py)"
bash tests/python/run.sh
# ---- 3D viewer (issue 25): the page in headless chromium (tests/view/; installs chromium) ----
phase "3D viewer: exofmu view of 4.1 in headless chromium (poses against exo_rigid's FK, screenshots)"
bash tests/view/run.sh
# ---- end of the 3D viewer block ----
# --- scale (issue 20): campaigns on a local Slurm and a local Ray, started and stopped here ------
phase "scale: a campaign through Slurm (8 array tasks + merge), a task killed and resumed, the lock, Ray; merges exact"
bash tests/scale/run.sh
# --- end scale ---------------------------------------------------------------------------------
# --- platforms (issue 18): every platform's binary of the three FMUs -------------------------
phase "platforms: waiting for the background cross-builds (fmu/cross.sh, target/ci/cross.log)"
cross_rc=0
wait "$cross_pid" || cross_rc=$?
cross_pid=""
cat target/ci/cross.log
if ((cross_rc != 0)); then
    echo "FAIL: fmu/cross.sh (run in the background) exited $cross_rc; its log is above (target/ci/cross.log)" >&2
    exit 1
fi
phase "platforms: cross-builds into target/fmu-all, darwin64 symbols, fmpy, Wine and qemu closed loops"
bash tests/platforms/run.sh
# --- end platforms ---------------------------------------------------------------------------
