"""Instructions per control period from two callgrind runs of the 4.1 loop (bench/instructions.sh).

Standard library only, so that bench/instructions.sh runs with the machine's python3.
"""

import json
import re

# Where a control period's instructions go: callgrind's self cost summed by the source file the
# (possibly inlined) code was written in, so the table does not depend on what got inlined where.
CALLGRIND_GROUPS = [
    ("exo_control: power.rs, lanes.rs (odd roots, integer powers, SIMD lanes)",
     ("exo_control/src/power.rs", "exo_control/src/lanes.rs", "exo_control/src/dispatch.rs")),
    ("exo_control: controller.rs (sliding law, eq 21)", ("exo_control/src/controller.rs",)),
    ("exo_control: observer.rs, reference.rs", ("exo_control/src/observer.rs",
                                                "exo_control/src/reference.rs")),
    ("exo_model (closed form, trig, Cholesky)", ("exo_model/src/",)),
    ("exo_sim (loop, RK4 plant, loads)", ("exo_sim/src/",)),
    ("libm (sin_cos, sin, pow, exp, ln)", ("/math/", "libm.so")),
    ("nalgebra, Rust core/std, libc, other", ()),
]


def callgrind_self(path):
    """(program total, [self cost per CALLGRIND_GROUPS entry]) from `callgrind_annotate` output."""
    # Self-cost lines look like "12,345 (1.23%)  /path/file.rs:function [binary]".
    pattern = re.compile(r"^\s*([\d,]+) \(\s*[\d.]+%\)\s+(\S.*?):")
    total, sums = None, [0] * len(CALLGRIND_GROUPS)
    for line in path.read_text().splitlines():
        if "Auto-annotated source" in line:
            break
        if "PROGRAM TOTALS" in line:
            total = int(line.split()[0].replace(",", ""))
            continue
        m = pattern.match(line)
        if not m:
            continue
        count, source = int(m.group(1).replace(",", "")), m.group(2)
        group = next((i for i, (_, keys) in enumerate(CALLGRIND_GROUPS)
                      if any(k in source for k in keys)), len(CALLGRIND_GROUPS) - 1)
        sums[group] += count
    return total, sums


def callgrind(results):
    """(periods, per-period total, [(label, instructions per period)]) from the two callgrind runs
    (1 s and 2 s of 4.1): their difference is the cost of the extra periods alone, setup cancelled
    out. None if they did not run."""
    files = [(results / f"callgrind_self_{s}.txt", results / f"callgrind_loop_{s}.json")
             for s in (1, 2)]
    if not all(a.exists() and b.exists() for a, b in files):
        return None
    (short_total, short), (long_total, long) = (callgrind_self(a) for a, _ in files)
    periods = json.loads(files[1][1].read_text())["steps"] - json.loads(files[0][1].read_text())["steps"]
    total = (long_total - short_total) / periods
    return periods, total, [(label, (n2 - n1) / periods)
                            for (label, _), n1, n2 in zip(CALLGRIND_GROUPS, short, long)]
