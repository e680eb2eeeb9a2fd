#!/usr/bin/env bash
# darwin64 cannot run here, so each architecture of each FMU's universal Mach-O is checked by its
# symbols with llvm's tools: it is the right architecture (x86_64 and arm64 slices, a dylib);
# it exports exactly the fmi2* functions of the linux64 binary (44) and nothing else; its only
# library is libSystem, with two-level namespace binding (each undefined symbol is bound to the
# library it was linked against, so every undefined symbol is libSystem's); the arm64 slice is
# code-signed (arm64 macOS loads only signed code; zig's linker signs ad hoc).
# Usage: bash tests/platforms/check_darwin.sh DIR (the extracted FMUs: DIR/<model>/binaries/...).
set -euo pipefail
dir="${1:?usage: check_darwin.sh DIR}"
fail=0
for fmu in "$dir"/*/; do
    m="$(basename "$fmu")"
    dylib="$fmu/binaries/darwin64/$m.dylib"
    so="$fmu/binaries/linux64/$m.so"
    want="$(llvm-nm-14 -D --defined-only --format=just-symbols "$so" | grep '^fmi2' | sort)"
    n_want="$(wc -l <<<"$want")"
    [[ "$n_want" == 44 ]] || { echo "FAIL $m: linux64 exports $n_want fmi2* functions, not 44"; fail=1; }
    archs="$(llvm-lipo-14 -archs "$dylib" | xargs)"
    [[ "$archs" == "x86_64 arm64" ]] || { echo "FAIL $m: architectures '$archs', want 'x86_64 arm64'"; fail=1; }
    for arch in x86_64 arm64; do
        header="$(llvm-objdump-14 --macho --private-header --arch="$arch" "$dylib")"
        cpu="$(awk '/MH_MAGIC_64/ {print $2, $5}' <<<"$header")"
        exported="$(llvm-nm-14 --arch="$arch" -g --defined-only --format=just-symbols "$dylib" | sed 's/^_//' | sort)"
        undefined="$(llvm-nm-14 --arch="$arch" -u --format=just-symbols "$dylib" | wc -l)"
        # The libraries it loads (the first entry of --dylibs-used is its own install name).
        libs="$(llvm-objdump-14 --macho --dylibs-used --arch="$arch" "$dylib" | tail -n +2 | awk '{print $1}' | grep -vx "@rpath/$m.dylib" | sort -u | tr '\n' ' ')"
        signed="$(llvm-objdump-14 --macho --private-headers --arch="$arch" "$dylib" | grep -c LC_CODE_SIGNATURE || true)"
        status=ok
        [[ "$exported" == "$want" ]] || { status=FAIL; diff <(echo "$want") <(echo "$exported") | head -5; }
        case "$arch" in x86_64) [[ "$cpu" == "X86_64 DYLIB" ]] || status=FAIL ;; arm64) [[ "$cpu" == "ARM64 DYLIB" ]] || status=FAIL ;; esac
        [[ "$libs" == "/usr/lib/libSystem.B.dylib " ]] || status=FAIL
        grep -q TWOLEVEL <<<"$header" || status=FAIL
        [[ "$arch" != arm64 || "$signed" -ge 1 ]] || status=FAIL
        echo "$status $m darwin64/$arch: $cpu, $(wc -l <<<"$exported") exported symbols (= the $n_want fmi2* of linux64: $([[ "$exported" == "$want" ]] && echo yes || echo NO)), $undefined undefined, libraries: $libs, two-level namespace: $(grep -q TWOLEVEL <<<"$header" && echo yes || echo NO), code signature: $signed"
        [[ "$status" == ok ]] || fail=1
    done
done
exit "$fail"
