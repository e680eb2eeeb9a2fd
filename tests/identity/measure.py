#!/usr/bin/env python3
"""Issue 21's size measures: lines per crate (src/), the largest src file, src files over 800
lines and functions over 120 lines (from the `fn` line to its closing brace, by brace count,
strings and comments ignored roughly: good enough to find the long ones).

    python3 tests/identity/measure.py crates/* fmu/*
"""
import re
import sys
from pathlib import Path

FN = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?(extern\s+\"C\"\s+)?fn\s+(\w+)")


def strip(line: str) -> str:
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])'", "''", line)
    return line.split("//")[0]


def functions(path: Path):
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        m = FN.match(lines[i])
        if not m:
            i += 1
            continue
        depth, started, j = 0, False, i
        while j < len(lines):
            s = strip(lines[j])
            if not started and ";" in s and "{" not in s:
                break  # a declaration without a body
            depth += s.count("{") - s.count("}")
            started = started or "{" in s
            if started and depth <= 0:
                yield m.group(7), i + 1, j - i + 1
                break
            j += 1
        i += 1


rows, long_fns, big_files = [], [], []
for arg in sys.argv[1:]:
    src = Path(arg) / "src"
    if not src.is_dir():
        continue
    files = sorted(src.rglob("*.rs"))
    sizes = [(len(f.read_text().splitlines()), f) for f in files]
    total = sum(n for n, _ in sizes)
    n, f = max(sizes)
    rows.append((arg, total, n, f))
    big_files += [(n, f) for n, f in sizes if n > 800]
    for f in files:
        for name, line, length in functions(f):
            if length > 120:
                long_fns.append((length, f"{f}:{line} {name}"))
print("| crate | src lines | largest src file |")
print("|---|---:|---|")
for arg, total, n, f in rows:
    print(f"| {arg} | {total} | {f.relative_to(Path(arg))} ({n}) |")
print(f"\nsrc files over 800 lines: {len(big_files)}")
for n, f in sorted(big_files, reverse=True):
    print(f"  {n} {f}")
print(f"functions over 120 lines: {len(long_fns)}")
for n, where in sorted(long_fns, reverse=True):
    print(f"  {n} {where}")
