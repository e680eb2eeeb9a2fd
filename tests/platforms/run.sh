#!/usr/bin/env bash
# Every platform of the FMUs, checked on this Linux x86-64 machine (the test command runs this):
#  1. installs the cross tools (tests/platforms/setup.sh) and cross-builds one archive per model
#     with linux64, win64, darwin64 (universal) and aarch64-linux binaries (fmu/cross.sh);
#  2. builds one C host (cosim_host.c) for linux64 (gcc), win64 (mingw, with the test-only
#     bcryptprimitives.dll stub beside it, never in an FMU) and aarch64 Linux (zig cc);
#  3. checks the darwin64 library of each FMU by its symbols (check_darwin.sh; it cannot run here);
#  4. fmpy info and fmpy validate on each archive (the pinned target/py-venv);
#  5. runs scenario 4.1's closed loop, controller + paper plant and controller + Rapier plant, with
#     the linux64 binaries natively, the win64 ones under Wine and the aarch64 ones under qemu-user,
#     and compares each run with linux64 bit for bit (and linux64 with the project's master,
#     `exofmu system run`); the third-party Reference FMUs' linux64 and
#     win64 binaries go through the same host (closed_loop.py);
#  6. the README's fmpy loop (fmpy_closed_loop.py) against the C host's linux64 run, bit for bit.
# Needs target/fmu/*.fmu (fmu/<name>/build.sh) first. Usage: bash tests/platforms/run.sh
# [STOP_TIME_S [RAPIER_STOP_TIME_S]] (defaults 10, the scenario's length, and 3: qemu runs the Rapier
# loop about 60 times slower than native).
set -euo pipefail
cd "$(dirname "$0")/../.."
stop="${1:-10}"
rapier_stop="${2:-3}"
start=$SECONDS
bash tests/platforms/setup.sh
echo "== platforms: cross-builds (fmu/cross.sh)"
bash fmu/cross.sh
echo "platforms: cross-builds and packing took $((SECONDS - start)) s with the installs"

work=target/platforms
hosts="$work/hosts"
rm -rf "$work/extracted" "$work/runs" "$work/fmu" "$work/ref" "$work/system"
mkdir -p "$hosts" "$work/extracted"
gcc -O2 -std=c11 -Wall -Wextra -Werror -o "$hosts/cosim_host" tests/platforms/cosim_host.c -ldl
x86_64-w64-mingw32-gcc -O2 -std=c11 -Wall -Wextra -Werror -o "$hosts/cosim_host.exe" tests/platforms/cosim_host.c
x86_64-w64-mingw32-gcc -O2 -Wall -Werror -shared -o "$hosts/bcryptprimitives.dll" \
    tests/platforms/bcryptprimitives_stub.c -ladvapi32
target/platforms-venv/bin/python -m ziglang cc -target aarch64-linux-gnu.2.17 -O2 -std=c11 -Wall \
    -Wextra -Werror -o "$hosts/cosim_host-aarch64" tests/platforms/cosim_host.c

echo "== platforms: the archives (FMI 2.0 <model>.fmu, FMI 3.0 <model>-fmi3.fmu)"
for f in target/fmu-all/*.fmu; do
    n="$(basename "$f" .fmu)"
    m="${n%-fmi3}"
    python3 -m zipfile -e "$f" "$work/extracted/$n"
    printf '%-27s %9d bytes:' "$n.fmu" "$(stat -c %s "$f")"
    (cd "$work/extracted/$n/binaries" && for b in */*; do printf ' %s (%d)' "$b" "$(stat -c %s "$b")"; done)
    echo
    if [[ "$n" == *-fmi3 ]]; then
        want=(x86_64-linux/$m.so x86_64-windows/$m.dll x86_64-darwin/$m.dylib aarch64-darwin/$m.dylib aarch64-linux/$m.so)
    else
        want=(linux64/$m.so win64/$m.dll darwin64/$m.dylib aarch64-linux/$m.so)
    fi
    for b in "${want[@]}"; do
        [[ -f "$work/extracted/$n/binaries/$b" ]] || { echo "FAIL: $f has no binaries/$b"; exit 1; }
    done
done

echo "== platforms: darwin64 (universal) and FMI 3.0's x86_64-darwin, aarch64-darwin (thin) by their symbols (llvm-nm, llvm-objdump)"
bash tests/platforms/check_darwin.sh "$work/extracted"

echo "== platforms: fmpy info and fmpy validate (fmpy 0.3.32, target/py-venv)"
bash tests/python/setup_venv.sh
for f in target/fmu-all/*-fmi3.fmu; do
    target/py-venv/bin/fmpy validate "$f"
done
for f in target/fmu-all/*.fmu; do
    [[ "$f" == *-fmi3.fmu ]] && continue
    info="$(target/py-venv/bin/fmpy info "$f")"
    platforms="$(grep -E '^ *Platforms' <<<"$info")"
    echo "$(basename "$f"): $platforms"
    # fmpy 0.3.32 lists c-code, darwin64, linux32/64 and win32/64 only: its FMI 2 loader has no
    # name for aarch64 Linux (the folder's presence is checked above, its binary run below).
    for p in linux64 win64 darwin64; do
        grep -qw "$p" <<<"$platforms" || { echo "FAIL: fmpy info does not list $p for $f"; exit 1; }
    done
    target/py-venv/bin/fmpy validate "$f"
done

# The third-party Reference FMUs (linux64 and win64 builds, see their README); EXO_REFERENCE_FMUS=none
# leaves them out with a message (for machines without them, e.g. the GitHub workflow).
# shared/ lies beside the checkout (in CI and on the developers' machines, /work/shared there).
reference_fmus="${EXO_REFERENCE_FMUS:-}"
if [[ -z "$reference_fmus" ]]; then
    for candidate in "$(cd .. && pwd)/shared/reference-fmus" /work/shared/reference-fmus; do
        [[ -d "$candidate" ]] && { reference_fmus="$candidate"; break; }
    done
    reference_fmus="${reference_fmus:-$(cd .. && pwd)/shared/reference-fmus}"
fi
if [[ "$reference_fmus" == none ]]; then
    echo "platforms: EXO_REFERENCE_FMUS=none: the Reference FMUs' win64/linux64 comparison is NOT run"
    reference_fmus=""
elif [[ ! -d "$reference_fmus/fmi2-win64" || ! -d "$reference_fmus/fmi2" ]]; then
    echo "FAIL: the Reference FMUs are not in $reference_fmus (fmi2/, fmi2-win64/); set EXO_REFERENCE_FMUS=DIR, or =none to leave them out"
    exit 1
fi
echo "== platforms: the project's master on the same loop (exofmu system export/run, linux64)"
cargo run --release --locked -q -p exo_cli -- system export --plant paper --out "$work/system" \
    --stop-time "$stop"
cargo run --release --locked -q -p exo_cli -- system run "$work/system/closed_loop.ssp" \
    --output "$work/system/run.csv"
echo "== platforms: scenario 4.1's closed loop on every platform that runs here, against linux64"
export WINEPREFIX="$PWD/$work/wine" WINEDEBUG=-all
python3 tests/platforms/closed_loop.py --fmus target/fmu-all --work "$work" --hosts "$hosts" \
    --stop-time "$stop" --rapier-stop-time "$rapier_stop" --reference-fmus "$reference_fmus" \
    --master-csv "$work/system/run.csv"
echo "== platforms: the README's fmpy closed loop on the multi-platform archives, against the C host"
target/py-venv/bin/python tests/platforms/fmpy_closed_loop.py target/fmu-all --stop-time "$stop" \
    --expect "$work/runs/controller+exo_plant_paper.linux64.csv"
echo "platforms: all checks took $((SECONDS - start)) s"
