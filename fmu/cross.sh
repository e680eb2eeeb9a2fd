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
# Usage: bash fmu/cross.sh (prints each target's build time).
#
# The cross builds go to their own target folder (target/cross) with debug info off, so they
# neither invalidate nor share the release build (which keeps line tables for profiling). The
# profile's options do not change results: rustc never contracts a*b+c into an FMA and the
# trigonometry is libm's, so every platform computes the same IEEE operations (checked bit for
# bit against linux64 by tests/platforms/run.sh, under Wine and qemu).
set -euo pipefail
cd "$(dirname "$0")/.."
models=(exo_controller exo_plant_paper exo_plant_rapier)
packages=()
for m in "${models[@]}"; do packages+=(-p "$m"); done
export PATH="$PWD/target/platforms-venv/bin:$PATH"
export CARGO_TARGET_DIR="$PWD/target/cross" CARGO_PROFILE_RELEASE_DEBUG=false
command -v cargo-zigbuild >/dev/null ||
    { echo "fmu/cross.sh: cargo-zigbuild missing: run bash tests/platforms/setup.sh" >&2; exit 1; }
for m in "${models[@]}"; do
    [[ -f "target/fmu/stripped/lib$m.so" ]] ||
        { echo "fmu/cross.sh: target/fmu/stripped/lib$m.so missing: run bash fmu/$m/build.sh" >&2; exit 1; }
done

build() { # target, cargo subcommand, strip setting
    local start=$SECONDS
    CARGO_PROFILE_RELEASE_STRIP="$3" cargo "$2" --release --locked --lib --target "$1" "${packages[@]}"
    echo "fmu/cross.sh: $1 built in $((SECONDS - start)) s"
}
# Debug info is stripped at link time on the ELF and PE targets.
build x86_64-pc-windows-gnu build debuginfo
build aarch64-unknown-linux-gnu.2.17 zigbuild debuginfo

# macOS: linked by LLVM's ld64.lld (Debian's lld-14), not by zig. zig's Mach-O linker ignores
# -exported_symbols_list (cargo-zigbuild drops it: rust-cross/cargo-zigbuild#171, #273), so a
# zig-linked dylib exported ~2700 Rust-internal symbols beside the fmi2*/fmi3*; ld64.lld honours
# rustc's list. It links against the libSystem stub that zig ships, with its arm64e targets
# renamed arm64 (lld 14 does not match an arm64 link against arm64e; libc and libm are libSystem
# on macOS). ld64.lld signs the arm64 slice ad hoc (arm64 macOS loads only signed code), so the
# dylibs are not changed after the link (no strip: a Mach-O keeps its debug info in the object
# files anyway). `cargo rustc` gives the link flags to the FMU crate only (one crate a call).
zig_lib="$(target/platforms-venv/bin/python -c 'import ziglang, os; print(os.path.dirname(ziglang.__file__))')/lib"
sdk=target/cross/sdk
mkdir -p "$sdk"
for lib in libSystem libc libm; do
    sed 's/arm64e\.x1-/arm64-/g; s/arm64e-/arm64-/g' "$zig_lib/libc/darwin/libSystem.tbd" >"$sdk/$lib.tbd"
done
# The libc crate asks for -liconv on macOS; nothing calls it, so an empty stub satisfies the
# link and -dead_strip_dylibs leaves it out of the dylib (check_darwin.sh fails if it stays).
printf '%s\n' '--- !tapi-tbd' 'tbd-version: 4' 'targets: [ x86_64-macos, arm64-macos ]' \
    "install-name: '/usr/lib/libiconv.2.dylib'" '...' >"$sdk/libiconv.tbd"
for target in x86_64-apple-darwin aarch64-apple-darwin; do
    start=$SECONDS
    for m in "${models[@]}"; do
        CARGO_PROFILE_RELEASE_STRIP=none cargo rustc --release --locked --lib --target "$target" \
            -p "$m" -- -C linker="$(command -v ld64.lld-14)" -C linker-flavor=ld64.lld \
            -C link-arg=-L"$PWD/$sdk" -C link-arg=-dead_strip_dylibs \
            -C link-arg=-install_name -C link-arg="@rpath/$m.dylib"
    done
    echo "fmu/cross.sh: $target built in $((SECONDS - start)) s"
done

out=target/cross/universal
mkdir -p "$out" target/fmu-all target/cross/stripped
for m in "${models[@]}"; do
    # The PE keeps a COFF symbol table no host reads (a quarter of the Rapier DLL); the exports stay.
    x86_64-w64-mingw32-strip --strip-all -o "target/cross/stripped/$m.dll" \
        "target/cross/x86_64-pc-windows-gnu/release/$m.dll"
    llvm-lipo-14 -create -output "$out/lib$m.dylib" \
        "target/cross/x86_64-apple-darwin/release/lib$m.dylib" \
        "target/cross/aarch64-apple-darwin/release/lib$m.dylib"
    cargo run --release --locked -q -p "$m" --bin "package-${m//_/-}" -- target/fmu-all \
        "linux64=target/fmu/stripped/lib$m.so" \
        "win64=target/cross/stripped/$m.dll" \
        "darwin64=$out/lib$m.dylib" \
        "aarch64-linux=target/cross/aarch64-unknown-linux-gnu/release/lib$m.so" \
        "x86_64-darwin=target/cross/x86_64-apple-darwin/release/lib$m.dylib" \
        "aarch64-darwin=target/cross/aarch64-apple-darwin/release/lib$m.dylib"
done
