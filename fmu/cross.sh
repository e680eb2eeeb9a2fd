#!/usr/bin/env bash
# Cross-builds the three FMUs on this Linux x86-64 machine and packs one deterministic archive per
# model with every platform: target/fmu-all/{exo_controller,exo_plant_paper,exo_plant_rapier}.fmu
# holding binaries/linux64/*.so (the binary of target/fmu/, which fmu/build.sh builds and the tests
# load), binaries/win64/*.dll (Rust's x86_64-pc-windows-gnu, linked by Debian's mingw-w64),
# binaries/darwin64/*.dylib (one universal Mach-O: x86_64-apple-darwin + aarch64-apple-darwin,
# linked by ld64.lld, joined by llvm-lipo) and binaries/aarch64-linux/*.so (aarch64-unknown-linux-gnu,
# glibc >= 2.17, linked by zig; FMI 2.0 has no name for this platform, see fmu/README.md), and
# target/fmu-all/<model>-fmi3.fmu with the same binaries in FMI 3.0's folders: x86_64-linux,
# x86_64-windows, x86_64-darwin and aarch64-darwin (two thin Mach-Os: FMI 3.0 has no universal
# folder), aarch64-linux. Each library exports both the fmi2* and the fmi3* functions.
# Needs tests/platforms/setup.sh's installs and the three target/fmu/*.fmu builds first.
# Usage: bash fmu/cross.sh (prints the build time).
#
# The cross builds go to their own target folder (target/cross) with debug info off, so they
# neither invalidate nor share the release build (which keeps line tables for profiling). The
# profile's options do not change results: rustc never contracts a*b+c into an FMA and the
# trigonometry is libm's, so every platform computes the same IEEE operations (checked bit for
# bit against linux64 by tests/platforms/run.sh, under Wine and qemu).
#
# All four targets are built by one cargo call: cargo then compiles the four targets' crates side
# by side (one call per target, and one per crate for macOS, left a core idle while each call's
# last crate compiled). Each target's linker and link flags are therefore set per target
# (`--config target.<triple>....`), and the one flag that names the crate, the macOS install
# name, comes from the crates' build.rs (fmu/dylib_install_name.rs).
set -euo pipefail
cd "$(dirname "$0")/.."
models=(exo_controller exo_plant_paper exo_plant_rapier)
targets=(x86_64-pc-windows-gnu aarch64-unknown-linux-gnu x86_64-apple-darwin aarch64-apple-darwin)
venv="$PWD/target/platforms-venv"
[[ -x "$venv/bin/cargo-zigbuild" ]] ||
    { echo "fmu/cross.sh: cargo-zigbuild missing: run bash tests/platforms/setup.sh" >&2; exit 1; }
for m in "${models[@]}"; do
    [[ -f "target/fmu/stripped/lib$m.so" ]] ||
        { echo "fmu/cross.sh: target/fmu/stripped/lib$m.so missing: run bash fmu/$m/build.sh" >&2; exit 1; }
done
# cargo ignores target.<triple>.rustflags (below: the link flags) when these are set.
for v in RUSTFLAGS CARGO_ENCODED_RUSTFLAGS CARGO_BUILD_RUSTFLAGS; do
    [[ -z "${!v:-}" ]] ||
        { echo "fmu/cross.sh: $v is set; it would replace each target's link flags: unset it" >&2; exit 1; }
done
cross="$PWD/target/cross"
mkdir -p "$cross"

# aarch64 Linux: linked by zig for glibc >= 2.17 through cargo-zigbuild's `zig cc` (which filters
# the arguments zig does not take), called exactly as the linker script that `cargo zigbuild
# --target aarch64-unknown-linux-gnu.2.17` writes; CARGO_ZIGBUILD_RUSTC_VERSION is what
# cargo-zigbuild gives that script's environment.
zig_linker="$cross/zigcc-aarch64-linux-gnu.2.17.sh"
cat >"$zig_linker" <<EOF
#!/bin/sh
export CARGO_ZIGBUILD_ZIG_COMMAND='$venv/bin/python3' CARGO_ZIGBUILD_ZIG_COMMAND_ARGS='-m ziglang'
exec '$venv/bin/cargo-zigbuild' zig cc -- -g -fno-sanitize=all -target aarch64-linux-gnu.2.17 "\$@"
EOF
chmod +x "$zig_linker"
export CARGO_ZIGBUILD_RUSTC_VERSION="$(rustc -V | awk '{print $2}')"

# macOS: linked by LLVM's ld64.lld (Debian's lld-14), not by zig. zig's Mach-O linker ignores
# -exported_symbols_list (cargo-zigbuild drops it: rust-cross/cargo-zigbuild#171, #273), so a
# zig-linked dylib exported ~2700 Rust-internal symbols beside the fmi2*/fmi3*; ld64.lld honours
# rustc's list. It links against the libSystem stub that zig ships, with its arm64e targets
# renamed arm64 (lld 14 does not match an arm64 link against arm64e; libc and libm are libSystem
# on macOS). ld64.lld signs the arm64 slice ad hoc (arm64 macOS loads only signed code), so the
# dylibs are not changed after the link (no strip: a Mach-O keeps its debug info in the object
# files anyway). The install name, @rpath/<model>.dylib, is set by each crate's build.rs.
zig_lib="$("$venv/bin/python" -c 'import ziglang, os; print(os.path.dirname(ziglang.__file__))')/lib"
sdk="$cross/sdk"
mkdir -p "$sdk"
for lib in libSystem libc libm; do
    sed 's/arm64e\.x1-/arm64-/g; s/arm64e-/arm64-/g' "$zig_lib/libc/darwin/libSystem.tbd" >"$sdk/$lib.tbd"
done
# The libc crate asks for -liconv on macOS; nothing calls it, so an empty stub satisfies the
# link and -dead_strip_dylibs leaves it out of the dylib (check_darwin.sh fails if it stays).
printf '%s\n' '--- !tapi-tbd' 'tbd-version: 4' 'targets: [ x86_64-macos, arm64-macos ]' \
    "install-name: '/usr/lib/libiconv.2.dylib'" '...' >"$sdk/libiconv.tbd"

# Per target: its linker, and its rustflags (TOML arrays, so a path with spaces stays one
# argument). Debug info is stripped at link time on the ELF and PE targets (what the profile's
# strip = "debuginfo" asks rustc for); the profile itself says none, for the Mach-Os.
config=(--config "target.aarch64-unknown-linux-gnu.linker = '$zig_linker'")
for t in x86_64-pc-windows-gnu aarch64-unknown-linux-gnu; do
    config+=(--config "target.$t.rustflags = ['-Cstrip=debuginfo']")
done
for t in x86_64-apple-darwin aarch64-apple-darwin; do
    config+=(--config "target.$t.linker = '$(command -v ld64.lld-14)'"
        --config "target.$t.rustflags = ['-Clinker-flavor=ld64.lld', '-Clink-arg=-L$sdk', '-Clink-arg=-dead_strip_dylibs']")
done
args=()
for m in "${models[@]}"; do args+=(-p "$m"); done
for t in "${targets[@]}"; do args+=(--target "$t"); done
start=$SECONDS
CARGO_TARGET_DIR="$cross" CARGO_PROFILE_RELEASE_DEBUG=false CARGO_PROFILE_RELEASE_STRIP=none \
    cargo build --release --locked --lib "${config[@]}" "${args[@]}"
echo "fmu/cross.sh: ${targets[*]} built in $((SECONDS - start)) s"

out=target/cross/universal
mkdir -p "$out" target/fmu-all target/cross/stripped
for m in "${models[@]}"; do
    # The PE keeps a COFF symbol table no host reads (a quarter of the Rapier DLL); the exports stay.
    x86_64-w64-mingw32-strip --strip-all -o "target/cross/stripped/$m.dll" \
        "target/cross/x86_64-pc-windows-gnu/release/$m.dll"
    llvm-lipo-14 -create -output "$out/lib$m.dylib" \
        "target/cross/x86_64-apple-darwin/release/lib$m.dylib" \
        "target/cross/aarch64-apple-darwin/release/lib$m.dylib"
    # The packager of target/release, which fmu/build.sh has just built (a packager of its own in
    # target/cross was a second host build of every dependency: its output is the same archive).
    cargo run --release --locked -q -p "$m" --bin "package-${m//_/-}" -- target/fmu-all \
        "linux64=target/fmu/stripped/lib$m.so" \
        "win64=target/cross/stripped/$m.dll" \
        "darwin64=$out/lib$m.dylib" \
        "aarch64-linux=target/cross/aarch64-unknown-linux-gnu/release/lib$m.so" \
        "x86_64-darwin=target/cross/x86_64-apple-darwin/release/lib$m.dylib" \
        "aarch64-darwin=target/cross/aarch64-apple-darwin/release/lib$m.dylib"
done
