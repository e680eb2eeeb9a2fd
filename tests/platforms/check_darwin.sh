#!/usr/bin/env bash
# darwin cannot run here, so each Mach-O of each FMU is checked by its symbols with llvm's tools:
# FMI 2.0's darwin64 universal binary (x86_64 and arm64 slices) and FMI 3.0's two thin ones
# (x86_64-darwin, aarch64-darwin in <model>-fmi3/); each is the right architecture and a dylib;
# it exports exactly the fmi2* and fmi3* functions of the linux64 binary (44 + 75) and nothing else; its only
# library is libSystem, with two-level namespace binding (each undefined symbol is bound to the
# library it was linked against, so every undefined symbol is libSystem's); the arm64 slice is
# code-signed (arm64 macOS loads only signed code; zig's linker signs ad hoc).
# Usage: bash tests/platforms/check_darwin.sh DIR (the extracted FMUs: DIR/<model>/binaries/...,
# DIR/<model>-fmi3/binaries/...).
set -euo pipefail
dir="${1:?usage: check_darwin.sh DIR}"
fail=0
# check MODEL DYLIB WANT ARCH...: DYLIB has exactly the ARCHs and each exports WANT.
check() {
    local m="$1" dylib="$2" want="$3"
    shift 3
    local archs
    archs="$(llvm-lipo-14 -archs "$dylib" | xargs)"
    [[ "$archs" == "$*" ]] || { echo "FAIL $m: $dylib has architectures '$archs', want '$*'"; fail=1; }
    for arch in "$@"; do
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
        echo "$status $m $(basename "$(dirname "$dylib")")/$arch: $cpu, $(wc -l <<<"$exported") exported symbols (= the $(wc -l <<<"$want") fmi2*/fmi3* of linux64: $([[ "$exported" == "$want" ]] && echo yes || echo NO)), $undefined undefined, libraries: $libs, two-level namespace: $(grep -q TWOLEVEL <<<"$header" && echo yes || echo NO), code signature: $signed"
        [[ "$status" == ok ]] || fail=1
    done
}
for fmu in "$dir"/*/; do
    n="$(basename "$fmu")"
    m="${n%-fmi3}"
    [[ "$n" == *-fmi3 ]] && continue
    want="$(llvm-nm-14 -D --defined-only --format=just-symbols "$fmu/binaries/linux64/$m.so" | grep '^fmi[23]' | sort)"
    n2="$(grep -c '^fmi2' <<<"$want")" n3="$(grep -c '^fmi3' <<<"$want")"
    [[ "$n2 $n3" == "44 75" ]] || { echo "FAIL $m: linux64 exports $n2 fmi2* and $n3 fmi3* functions, not 44 and 75"; fail=1; }
    check "$m" "$fmu/binaries/darwin64/$m.dylib" "$want" x86_64 arm64
    check "$m" "$dir/$m-fmi3/binaries/x86_64-darwin/$m.dylib" "$want" x86_64
    check "$m" "$dir/$m-fmi3/binaries/aarch64-darwin/$m.dylib" "$want" arm64
done
exit "$fail"
