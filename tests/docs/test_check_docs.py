#!/usr/bin/env python3
"""The docs checker's own tests: it must pass true figures and fail on wrong or stale ones."""

import json
import sys
import tempfile
import unittest
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(Path(__file__).resolve().parent))
import check_docs  # noqa: E402


class Fixture:
    def __init__(self, doc):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = Path(self.tmp.name)
        (self.root / "docs").mkdir()
        (self.root / "docs" / "d.json").write_text(
            json.dumps({"rms": 0.11803, "big": 13987.0, "cells": [{"c": "a", "v": 2.5}, {"c": "b", "v": 7.25}]})
        )
        (self.root / "docs" / "cells.json").write_text(
            json.dumps([{"condition": "x, 1 kHz", "controller": "law", "settle_s": [[0.01, 0.684]]}])
        )
        (self.root / "docs" / "r.csv").write_text("run,x,t\n0,1.0,2.0\n1,2500.0,\n2,3000.0,6.39\n")
        (self.root / "src.rs").write_text("assert!(err < 1e-12, \"tolerance\");\n")
        (self.root / "README.md").write_text(doc)

    def check(self, write=False):
        return check_docs.check(self.root, write=write)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.tmp.cleanup()


J = 'json("docs/d.json", "/rms")'


class CheckDocs(unittest.TestCase):
    def test_true_figures_pass(self):
        doc = (
            f"RMS 0.118 <!-- from: {J} --> and 0.12 <!-- from: {J} --> rad, "
            'peak 1.40e4 <!-- from: json("docs/d.json", "/big") --> N·m or 13,987 <!-- from: json("docs/d.json", "/big") -->, '
            'cell 7.25 <!-- from: json("docs/d.json", "/cells/[c=b]/v") -->, '
            '×2.9 <!-- from: json("docs/d.json", "/cells/[c=b]/v") / json("docs/d.json", "/cells/[c=a]/v") -->, '
            '1 of 2 <!-- from: csv("docs/r.csv", "run", "count", "x > 2000") --> settle at 6.39 '
            '<!-- from: csv("docs/r.csv", "t", "max", "x > 2000") --> s, '
            'bound 1e-12 <!-- max: src("src.rs", r"err < ([0-9.e-]+)") -->, '
            'settles in 0.684 <!-- from: cell("docs/cells.json", "x, 1 kHz", "law", "settle_s/0/1") --> s\n'
        )
        with Fixture(doc) as f:
            errors, markers = f.check()
            self.assertEqual(errors, [])
            self.assertEqual(markers, 10)

    def test_wrong_figure_fails(self):
        # The issue's own example: 0.12 printed as if it were the 0.118 of the data at 3 decimals.
        with Fixture(f"RMS 0.120 <!-- from: {J} --> rad/s²\n") as f:
            errors, _ = f.check()
            self.assertEqual(len(errors), 1)
            self.assertIn("README.md:1: 0.120 is printed as the data", errors[0])
            self.assertIn("0.118", errors[0])

    def test_wrong_exponent_and_bound_fail(self):
        doc = (
            'a 1.40e3 <!-- from: json("docs/d.json", "/big") -->\n'
            'b 1e-13 <!-- max: src("src.rs", r"err < ([0-9.e-]+)") -->\n'
            'c 3 <!-- from: csv("docs/r.csv", "run", "count", "x > 2000") -->\n'
        )
        with Fixture(doc) as f:
            errors, _ = f.check()
            self.assertEqual([e.split(":")[1] for e in errors], ["1", "2", "3"])

    def test_broken_marker_fails(self):
        doc = (
            'no number <!-- from: json("docs/d.json", "/rms") -->\n'
            'x 1.0 <!-- from: json("docs/d.json", "/nope") -->\n'
            'y 1.0 <!-- from: json("docs/missing.json", "/rms") -->\n'
            'z 1.0 <!-- from: __import__("os") -->\n'
            'w 1.0 <!-- from: json("docs/d.json", "/cells/[c=z]/v") -->\n'
        )
        with Fixture(doc) as f:
            errors, _ = f.check()
            self.assertEqual(len(errors), 5, errors)

    def test_write_fills_numbers_from_data(self):
        with Fixture(f"RMS 0.999 <!-- from: {J} --> and 9.9e9 <!-- from: json(\"docs/d.json\", \"/big\") -->\n") as f:
            f.check(write=True)
            self.assertEqual(
                (f.root / "README.md").read_text(),
                f"RMS 0.118 <!-- from: {J} --> and 1.4e4 <!-- from: json(\"docs/d.json\", \"/big\") -->\n",
            )
            self.assertEqual(f.check()[0], [])

    def test_table_cells_and_markers_on_the_next_line(self):
        doc = (
            "| what | value | ratio |\n|---|---|---|\n"
            "| max \\|Δq\\| of the run | 9.52 µs | 3.53× |\n"
            "| · sub | 1,213 | 1.4 |\n| · · sub | 7 | 0 |\n\n"
            "It is 9.52\n"
            '<!-- from: table("README.md", "Δq", 1) --> µs, 3.53× <!-- from: table("README.md", "Δq", 2) -->, '
            '1,213 <!-- from: table("README.md", "=· sub", 1) --> and 7 <!-- from: table("README.md", "· · sub", 1) -->; '
            'wrong: 3.54 <!-- from: table("README.md", "Δq", 2) -->\n'
        )
        with Fixture(doc) as f:
            errors, markers = f.check()
            self.assertEqual(markers, 5)
            self.assertEqual(len(errors), 1, errors)
            self.assertIn("3.54 is printed as the data", errors[0])

    def test_stale_data_fails(self):
        with Fixture("nothing marked\n") as f:
            (f.root / "docs" / "s.md").write_text("# generated\n")
            (f.root / "inputs").mkdir()
            (f.root / "inputs" / "a.toml").write_text("x = 1\n")
            check_docs.stamp(f.root, "docs", "make docs", ["inputs", "src.rs"], ["docs/s.md"])
            self.assertEqual(f.check()[0], [])
            self.assertIn("Made by `make docs` at commit", (f.root / "docs" / "s.md").read_text())
            (f.root / "inputs" / "a.toml").write_text("x = 2\n")
            errors, _ = f.check()
            self.assertEqual(len(errors), 1)
            self.assertIn("its data is older than `inputs`", errors[0])
            # A hand edit of the footer is caught too.
            (f.root / "inputs" / "a.toml").write_text("x = 1\n")
            s = f.root / "docs" / "s.md"
            s.write_text(s.read_text().replace("make docs", "something else"))
            self.assertIn("provenance footer does not match", f.check()[0][0])


if __name__ == "__main__":
    unittest.main()
