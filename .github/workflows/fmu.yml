# Native builds and tests of the FMUs on GitHub's ubuntu, windows and macos runners, with the
# project's own scripts: fmu/<name>/build.sh packs each FMU for the runner's platform (the packager
# names the folder and suffix after the target: linux64/.so, win64/.dll, darwin64/.dylib), the
# Rust tests load target/fmu/*.fmu, and fmpy (the pinned tests/python/requirements.txt) validates
# and simulates each FMU natively. The ubuntu job also runs tests/platforms/run.sh: the cross-builds
# into one archive per model and the Wine/qemu comparisons (what the test command runs).
#
# NOT RUN: this workflow was written on a machine without GitHub Actions and has never run; the
# windows and macos jobs are untested (on this machine only the cross-built win64 binaries under
# Wine and the darwin64 symbol check are). Expect to fix paths on the first run.
name: fmu

on:
  push:
  pull_request:

jobs:
  native:
    strategy:
      fail-fast: false
      matrix:
        os: [ubuntu-latest, windows-latest, macos-latest]
    runs-on: ${{ matrix.os }}
    defaults:
      run:
        shell: bash
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: build the three FMUs for this runner
        run: |
          bash fmu/exo_controller/build.sh
          bash fmu/exo_plant_paper/build.sh
          bash fmu/exo_plant_rapier/build.sh
      - name: Rust tests of the FMU crates (they load target/fmu/*.fmu)
        run: cargo test --release --locked -p exo_controller -p exo_plant_paper -p exo_plant_rapier -p fmi_export
      - name: fmpy validate, info and a closed loop on the native binaries
        run: |
          python -m pip install fmpy==0.3.32
          for f in target/fmu/*.fmu; do fmpy validate "$f"; fmpy info "$f"; done
          python tests/platforms/fmpy_closed_loop.py target/fmu

  cross:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - name: build the linux64 FMUs, then every platform, Wine and qemu comparisons
        env:
          # The Reference FMUs are not in the repository (shared/reference-fmus on the project's
          # machine): their comparison is left out here, with a message.
          EXO_REFERENCE_FMUS: none
        run: |
          bash fmu/exo_controller/build.sh
          bash fmu/exo_plant_paper/build.sh
          bash fmu/exo_plant_rapier/build.sh
          bash tests/platforms/run.sh
      - uses: actions/upload-artifact@v4
        with:
          name: fmus-all-platforms
          path: target/fmu-all/*.fmu
