"""Largest difference between two `exofmu reproduce` timeseries.csv files, column group by group.

    python3 bench/compare_timeseries.py BEFORE.csv AFTER.csv [--until-s T]

Used to check that a performance change alters the 4.1 trajectory only at round-off level: it
prints, for each quantity (q, qd, tau, v_o, d, ...), the max |after - before| over the rows
(t <= T if given) and the time where it occurs. Standard library only.
"""

import argparse
import csv
import sys


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--until-s", type=float, default=float("inf"))
    args = parser.parse_args()
    with open(args.before, newline="") as fb, open(args.after, newline="") as fa:
        rb, ra = csv.reader(fb), csv.reader(fa)
        header = next(rb)
        if next(ra) != header:
            print("the two files have different columns", file=sys.stderr)
            return 1
        groups = {}
        for name in header[1:]:
            groups.setdefault(name.rsplit("_", 1)[0], []).append(header.index(name))
        worst = {g: (0.0, 0.0) for g in groups}
        rows = 0
        for row_b, row_a in zip(rb, ra):
            t = float(row_b[0])
            if float(row_a[0]) != t:
                print(f"time columns differ at row {rows}", file=sys.stderr)
                return 1
            if t > args.until_s:
                break
            rows += 1
            for g, cols in groups.items():
                diff = max(abs(float(row_a[c]) - float(row_b[c])) for c in cols)
                if diff > worst[g][0]:
                    worst[g] = (diff, t)
    print(f"{rows} rows compared")
    for g, (diff, t) in worst.items():
        print(f"  {g:24s} max |diff| = {diff:.3e} at t = {t:.6f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
