#!/usr/bin/env bash
# Installs, idempotently, what fmu/cross.sh and tests/platforms/run.sh need on a Debian/Ubuntu
# machine: the four rustup targets, Debian's mingw-w64 (links the Windows DLL, builds the test
# host and the test-only bcryptprimitives.dll stub), wine (runs the win64 binaries), qemu-user and
# the arm64 cross libc (run the aarch64 Linux binaries), llvm (llvm-lipo for the universal macOS
# library, llvm-nm/llvm-objdump for its symbol check), lld-14 (ld64.lld links the macOS dylibs),
# and the pinned venv with zig and
# cargo-zigbuild (target/platforms-venv, tests/platforms/requirements.txt). A piece that cannot be
# installed stops the script with the installer's error and the name of the piece.
set -euo pipefail
cd "$(dirname "$0")/../.."

targets=(x86_64-pc-windows-gnu x86_64-apple-darwin aarch64-apple-darwin aarch64-unknown-linux-gnu)
packages=(gcc-mingw-w64-x86-64 wine wine64 qemu-user libc6-arm64-cross llvm lld-14)

missing_targets=()
installed="$(rustup target list --installed)"
for t in "${targets[@]}"; do
    grep -qx "$t" <<<"$installed" || missing_targets+=("$t")
done
if ((${#missing_targets[@]})); then
    echo "platforms/setup: rustup target add ${missing_targets[*]}" >&2
    rustup target add "${missing_targets[@]}" ||
        { echo "platforms/setup: FAILED: rustup target add ${missing_targets[*]}" >&2; exit 1; }
fi

missing_packages=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
        missing_packages+=("$p")
done
if ((${#missing_packages[@]})); then
    echo "platforms/setup: apt-get install ${missing_packages[*]}" >&2
    SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    { $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq \
        --no-install-recommends "${missing_packages[@]}" >/dev/null; } ||
        { echo "platforms/setup: FAILED: apt-get install ${missing_packages[*]}" >&2; exit 1; }
fi

bash tests/python/setup_venv.sh target/platforms-venv tests/platforms/requirements.txt ||
    { echo "platforms/setup: FAILED: the pinned venv target/platforms-venv" >&2; exit 1; }

# What the scripts call, found (a package can install without the file they expect).
for tool in x86_64-w64-mingw32-gcc /usr/lib/wine/wine64 qemu-aarch64 llvm-lipo-14 llvm-nm-14 ld64.lld-14 \
    llvm-objdump-14 target/platforms-venv/bin/cargo-zigbuild /usr/aarch64-linux-gnu/lib/ld-linux-aarch64.so.1; do
    command -v "$tool" >/dev/null || [[ -x "$tool" || -f "$tool" ]] ||
        { echo "platforms/setup: FAILED: $tool is missing after the installs" >&2; exit 1; }
done
