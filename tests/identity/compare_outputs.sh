#!/usr/bin/env bash
# Issue 21's bit-identity check: the outputs of two builds of exofmu must be the same.
#
#   bash tests/identity/compare_outputs.sh produce /tmp/b21-before   # at the old commit
#   bash tests/identity/compare_outputs.sh produce /tmp/b21-after    # at the new commit
#   bash tests/identity/compare_outputs.sh compare /tmp/b21-before /tmp/b21-after
#
# `produce` builds the exofmu binary once, copies it into the folder (so that later edits cannot
# leak into a run) and runs what docs/regenerate.sh runs: `reproduce` (the 4.1 CSV and every
# plant's time series), the robustness campaign (`compare`) and the fixed-time sweep (`sweep run`),
# about 5 minutes on 2 cores; it also keeps the committed golden modelDescription.xml files and
# the one the binary's embedded controller FMU carries.
#
# `compare`: every CSV byte for byte (cmp; a campaign's runs.csv field by field apart from its
# wall_time_s column); every JSON equal as data with the wall-time keys
# (wall_time_s, loop_wall_time_s, real_time_factor) removed; the XML files byte for byte. It
# exits 1 on the first class of difference it reports, after listing all of them.
set -euo pipefail
cd "$(dirname "$0")/../.."

produce() {
    local out=$1
    mkdir -p "$out"
    cargo build --release --locked -q -p exo_cli
    cp target/release/exofmu "$out/exofmu"
    for f in fmu/*/modelDescription.xml; do
        cp "$f" "$out/$(basename "$(dirname "$f")").golden.xml"
    done
    "$out/exofmu" fmu export --out "$out/fmu" > /dev/null
    (cd "$out/fmu" && unzip -o -q exo_controller.fmu modelDescription.xml)
    "$out/exofmu" reproduce --out "$out/reproduce" > "$out/reproduce.log" 2>&1
    "$out/exofmu" compare models/campaigns/robustness.toml --out "$out/robustness" --force \
        > "$out/robustness.log" 2>&1
    "$out/exofmu" sweep run models/campaigns/fixed-time-sweep.toml --out "$out/sweep" --force \
        > "$out/sweep.log" 2>&1
}

compare() {
    local a=$1 b=$2 bad=0 n=0
    while IFS= read -r f; do
        n=$((n + 1))
        if [ ! -e "$b/$f" ]; then echo "missing in $b: $f"; bad=1
        elif cmp -s "$a/$f" "$b/$f"; then :
        elif head -1 "$a/$f" | grep -q wall_time_s; then
            # A campaign's runs.csv carries each job's wall time: every other field must be the
            # same text.
            python3 - "$a/$f" "$b/$f" <<'PY' || { echo "differs (apart from wall_time_s): $f"; bad=1; }
import csv, sys
rows = [list(csv.DictReader(open(p, newline=""))) for p in sys.argv[1:]]
strip = lambda r: [{k: v for k, v in x.items() if k != "wall_time_s"} for x in r]
sys.exit(0 if strip(rows[0]) == strip(rows[1]) else 1)
PY
        else echo "differs: $f"; bad=1; fi
    done < <(cd "$a" && find . \( -name '*.csv' -o -name '*.xml' \) | sort)
    echo "$n CSV and XML files compared byte for byte (runs.csv apart from its wall_time_s column)"
    python3 - "$a" "$b" <<'PY' || bad=1
import json, sys
from pathlib import Path

WALL = {"wall_time_s", "loop_wall_time_s", "real_time_factor"}

def strip(o):
    if isinstance(o, dict):
        return {k: strip(v) for k, v in o.items() if k not in WALL}
    if isinstance(o, list):
        return [strip(v) for v in o]
    return o

a, b = Path(sys.argv[1]), Path(sys.argv[2])
bad = 0
files = sorted(p.relative_to(a) for p in a.rglob("*.json"))
for rel in files:
    if not (b / rel).exists():
        print(f"missing in {b}: {rel}")
        bad = 1
        continue
    x, y = (json.loads((d / rel).read_text()) for d in (a, b))
    if strip(x) != strip(y):
        print(f"differs (apart from wall times): {rel}")
        bad = 1
    # Same keys in the same order too (serde_json keeps the struct's order).
    elif json.dumps(strip(x)) != json.dumps(strip(y)):
        print(f"same values, other key order: {rel}")
        bad = 1
print(f"{len(files)} JSON files compared apart from {sorted(WALL)}")
sys.exit(bad)
PY
    [ "$bad" = 0 ] && echo "IDENTICAL" || { echo "DIFFERENT"; exit 1; }
}

case "${1:-}" in
    produce) produce "$2" ;;
    compare) compare "$2" "$3" ;;
    *) echo "usage: $0 produce DIR | compare BEFORE AFTER" >&2; exit 2 ;;
esac
