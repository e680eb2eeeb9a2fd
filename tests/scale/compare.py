#!/usr/bin/env python3
"""Compares a merged campaign folder with the one-process run of the same campaign.

    compare.py ONE_PROCESS_DIR OTHER_DIR [LABEL]

runs.csv: the lines sorted, with the wall_time_s column removed (the only value that depends on
the machine's load), must be equal byte for byte; summary.json must be equal; summary.md must be
equal once each folder's own path is replaced by OUT (it lists the worst runs' files by path).
Exits 1 naming the first difference. Standard library only (runs from any python3).
"""
import csv
import io
import json
import sys
from pathlib import Path


def runs_lines(path: Path) -> list[bytes]:
    text = path.read_text()
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    if "wall_time_s" not in header:
        sys.exit(f"{path}: no wall_time_s column in {header}")
    drop = header.index("wall_time_s")
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    for r in body:
        w.writerow(r[:drop] + r[drop + 1:])
    return sorted(out.getvalue().encode().splitlines())


def main() -> None:
    one, other = Path(sys.argv[1]), Path(sys.argv[2])
    label = sys.argv[3] if len(sys.argv) > 3 else other.name
    a, b = runs_lines(one / "runs.csv"), runs_lines(other / "runs.csv")
    if len(a) != len(b):
        sys.exit(f"{label}: {len(b)} rows, the one-process run has {len(a)}")
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            sys.exit(f"{label}: sorted row {i} differs:\n  one process: {x!r}\n  {label}: {y!r}")
    if json.loads((one / "summary.json").read_text()) != json.loads((other / "summary.json").read_text()):
        sys.exit(f"{label}: summary.json differs from the one-process run's")
    md = [(d / "summary.md").read_text().replace(str(d.resolve()), "OUT").replace(str(d), "OUT") for d in (one, other)]
    if md[0] != md[1]:
        sys.exit(f"{label}: summary.md differs from the one-process run's")
    raw = [(d / "summary.json").read_bytes() for d in (one, other)]
    print(f"{label}: {len(a)} rows equal byte for byte after sorting (wall_time_s aside); "
          f"summary.json {'byte-identical' if raw[0] == raw[1] else 'equal as JSON'}; summary.md equal")


if __name__ == "__main__":
    main()
