#!/usr/bin/env python3
"""The docs check: every marked number in the prose is compared with the data it comes from.

A marker is an HTML comment right after a number, on the same line:

    RMS |d − v_o| 0.118 <!-- from: json("docs/reproduce/plants.json", "/plants/1/x") --> rad/s²

`from:` means the printed number is the data rounded to the printed precision (decimals, or
mantissa decimals in 1.23e4 notation; "1,234" is 1234). `max:` means the printed number is an
upper bound the data must not exceed (a test's assertion bound, "to ~1e-15"), `min:` a lower bound.
The expression is Python syntax, evaluated without `eval`, with these functions:

    json(path, pointer)   a value of a JSON file; pointer segments are keys, list indices, or
                          [key=value&key2=value2] for the one list element with those fields
    cell(path, condition, controller, field)   a field of the cell of `exofmu compare`'s
                          cells.json (field may go on: "settle_s/0/1")
    csv(path, column, agg, where="True")   agg of a column over the rows where `where` holds
                          (agg: count, max, min, sum, first; `where` sees the row's columns)
    table(path, row, col, after="")   the number in column `col` (0 = the row's label) of the
                          first markdown table row whose label contains `row` (is `row` without
                          its "=" if it starts with "="), after the first line containing `after`
    src(path, regex)      the number captured by the regex's first group in a source file
    abs, len, min, max, round, log10; + - * / ** and comparisons

A folder with a `provenance.json` (written by `check_docs.py stamp`) records the command and
commit that made its data and a SHA-256 of every input (campaign file, scenarios, crate
sources). The check fails when an input changed since: the data is older than its code.

    python3 tests/docs/check_docs.py            # check README.md, ARCHITECTURE.md, docs/**/*.md
    python3 tests/docs/check_docs.py --write    # rewrite every `from:` number from its data
    python3 tests/docs/check_docs.py stamp DIR --command CMD --input PATH... [--doc FILE.md]
"""

import argparse
import ast
import csv as csv_mod
import datetime
import hashlib
import json as json_mod
import math
import re
import subprocess
import sys
from pathlib import Path

MARKER = re.compile(r"<!--\s*(from|max|min):\s*(.*?)\s*-->")
# A printed number: optional sign, digits with optional thousands commas, decimals, exponent.
NUMBER = re.compile(r"(?<![\w.])([-−]?)(\d{1,3}(?:,\d{3})+|\d+)(\.\d+)?(?:[eE]([-+−]?\d+))?(?![\w])")
PROVENANCE_BEGIN = "<!-- provenance (written by tests/docs/check_docs.py stamp; checked) -->"
PROVENANCE_END = "<!-- /provenance -->"


class DocError(Exception):
    """A marker that cannot be evaluated, or a number that does not match."""


class Evaluator:
    """Evaluates a marker expression over the repository's files (no `eval`)."""

    def __init__(self, root: Path):
        self.root = root
        self.cache = {}

    def _path(self, rel):
        p = (self.root / rel).resolve()
        if self.root.resolve() not in p.parents:
            raise DocError(f"path {rel!r} is outside the repository")
        if not p.is_file():
            raise DocError(f"data file {rel!r} does not exist")
        return p

    def _text(self, rel):
        if rel not in self.cache:
            self.cache[rel] = self._path(rel).read_text(encoding="utf-8")
        return self.cache[rel]

    def f_json(self, rel, pointer):
        key = ("json", rel)
        if key not in self.cache:
            self.cache[key] = json_mod.loads(self._text(rel))
        value = self.cache[key]
        # Segments split on "/", except inside a [key=value] filter.
        for seg in re.findall(r"\[[^\]]*\]|[^/\[]+", pointer):
            if seg.startswith("[") and seg.endswith("]"):
                conds = dict(kv.split("=", 1) for kv in seg[1:-1].split("&"))
                if not isinstance(value, list):
                    raise DocError(f"{rel}{pointer}: {seg} needs a list")
                hits = [v for v in value if all(str(v.get(k)) == w for k, w in conds.items())]
                if len(hits) != 1:
                    raise DocError(f"{rel}{pointer}: {seg} matches {len(hits)} elements, not 1")
                value = hits[0]
            elif isinstance(value, list):
                try:
                    value = value[int(seg)]
                except (ValueError, IndexError):
                    raise DocError(f"{rel}{pointer}: no index {seg!r}") from None
            elif isinstance(value, dict) and seg in value:
                value = value[seg]
            else:
                raise DocError(f"{rel}{pointer}: no key {seg!r}")
        return value

    def f_cell(self, rel, condition, controller, field):
        return self.f_json(rel, f"/[condition={condition}&controller={controller}]/{field}")

    def f_csv(self, rel, column, agg, where="True"):
        key = ("csv", rel)
        if key not in self.cache:
            rows = list(csv_mod.DictReader(self._text(rel).splitlines()))
            self.cache[key] = [{k: _scalar(v) for k, v in r.items()} for r in rows]
        rows = self.cache[key]
        if rows and column not in rows[0]:
            raise DocError(f"{rel}: no column {column!r}")
        cond = ast.parse(where, mode="eval").body
        vals = [r[column] for r in rows if self._eval(cond, r)]
        if agg == "count":
            return len(vals)
        nums = [v for v in vals if isinstance(v, (int, float))]
        if agg == "first":
            if not vals:
                raise DocError(f"{rel}: no row where {where}")
            return vals[0]
        if not nums:
            raise DocError(f"{rel}: no numeric {column} where {where}")
        return {"max": max, "min": min, "sum": sum}[agg](nums)

    def f_table(self, rel, row, col, after=""):
        lines = self._text(rel).splitlines()
        start = 0
        if after:
            start = next((i for i, ln in enumerate(lines) if after in ln), None)
            if start is None:
                raise DocError(f"{rel}: no line containing {after!r}")
        for ln in lines[start:]:
            if not ln.strip().startswith("|"):
                continue
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", ln.strip().strip("|"))]
            if (cells[0] == row[1:]) if row.startswith("=") else (row in cells[0]):
                m = NUMBER.search(cells[col])
                if m is None:
                    raise DocError(f"{rel}: no number in column {col} of row {cells[0]!r}")
                return _parse(m)[0]
        raise DocError(f"{rel}: no table row containing {row!r}")

    def f_src(self, rel, regex):
        m = re.search(regex, self._text(rel))
        if m is None:
            raise DocError(f"{rel}: {regex!r} not found")
        return float(m.group(1).replace("_", ""))

    FUNCS = {"abs": abs, "len": len, "min": min, "max": max, "round": round, "log10": math.log10}
    BINOPS = {
        ast.Add: lambda a, b: a + b,
        ast.Sub: lambda a, b: a - b,
        ast.Mult: lambda a, b: a * b,
        ast.Div: lambda a, b: a / b,
        ast.Pow: lambda a, b: a**b,
    }
    CMPOPS = {
        ast.Lt: lambda a, b: a < b,
        ast.LtE: lambda a, b: a <= b,
        ast.Gt: lambda a, b: a > b,
        ast.GtE: lambda a, b: a >= b,
        ast.Eq: lambda a, b: a == b,
        ast.NotEq: lambda a, b: a != b,
    }

    def evaluate(self, text):
        try:
            tree = ast.parse(text, mode="eval").body
        except SyntaxError as e:
            raise DocError(f"marker expression {text!r}: {e.msg}") from None
        return self._eval(tree, {})

    def _eval(self, node, names):
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, ast.Name):
            if node.id in names:
                return names[node.id]
            if node.id in ("True", "False", "None"):
                return {"True": True, "False": False, "None": None}[node.id]
            raise DocError(f"unknown name {node.id!r}")
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.Not)):
            v = self._eval(node.operand, names)
            return -v if isinstance(node.op, ast.USub) else not v
        if isinstance(node, ast.BinOp) and type(node.op) in self.BINOPS:
            return self.BINOPS[type(node.op)](self._eval(node.left, names), self._eval(node.right, names))
        if isinstance(node, ast.BoolOp):
            vals = (self._eval(v, names) for v in node.values)
            return all(vals) if isinstance(node.op, ast.And) else any(vals)
        if isinstance(node, ast.Compare):
            left = self._eval(node.left, names)
            for op, right_node in zip(node.ops, node.comparators):
                right = self._eval(right_node, names)
                if type(op) not in self.CMPOPS:
                    raise DocError(f"unsupported comparison {type(op).__name__}")
                if (left is None or right is None) and not isinstance(op, (ast.Eq, ast.NotEq)):
                    return False  # an empty CSV cell is never below or above a number
                if not self.CMPOPS[type(op)](left, right):
                    return False
                left = right
            return True
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords:
            args = [self._eval(a, names) for a in node.args]
            name = node.func.id
            if name in self.FUNCS:
                return self.FUNCS[name](*args)
            if name in ("json", "cell", "csv", "table", "src"):
                return getattr(self, "f_" + name)(*args)
            raise DocError(f"unknown function {name!r}")
        raise DocError(f"unsupported expression {ast.dump(node)[:60]}")


def _scalar(text):
    if text in ("", None):
        return None
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def _parse(m):
    """(value, decimals, exponent-or-None) of a NUMBER match."""
    sign, whole, frac, exp = m.group(1), m.group(2).replace(",", ""), m.group(3) or "", m.group(4)
    decimals = len(frac) - 1 if frac else 0
    mant = float(whole + frac) * (-1 if sign else 1)
    if exp is None:
        return mant, decimals, None
    e = int(exp.replace("−", "-"))
    return mant * 10.0**e, decimals, e


def printed(value, decimals, exp):
    """The data value printed as the document prints its number."""
    if exp is None:
        return float(f"{value:.{decimals}f}")
    return float(f"{value:.{decimals}e}")


def format_like(value, m):
    """The data value in the form of the printed number (for --write)."""
    _, decimals, exp = _parse(m)
    if exp is None:
        text = f"{abs(value):,.{decimals}f}" if "," in m.group(2) else f"{abs(value):.{decimals}f}"
    else:
        mant, e = f"{abs(value):.{decimals}e}".split("e")
        text = f"{mant}e{int(e)}"
    return ("−" if m.group(1) == "−" else "-") + text if value < 0 else text


def check_text(ev, text, name, write):
    """Returns (errors, new text, markers seen) of one document. A marker's number is the last
    number before it on its line, or on the line before if the marker starts its line."""
    errors, out, pos, seen = [], [], 0, 0
    for mk in MARKER.finditer(text):
        if text[mk.start() - 1 : mk.start()] == "`":
            continue  # a marker quoted in code (`<!-- from: ... -->`) is documentation, not a marker
        seen += 1
        kind, expr = mk.group(1), mk.group(2)
        where = f"{name}:{text.count(chr(10), 0, mk.start()) + 1}"
        line_start = text.rfind("\n", 0, mk.start()) + 1
        if text[line_start : mk.start()].strip() == "" and line_start > 0:
            line_start = text.rfind("\n", 0, line_start - 1) + 1
        seg = max(line_start, pos)
        out.append(text[pos:seg])
        before = text[seg : mk.start()]
        nums = list(NUMBER.finditer(before))
        pos = mk.end()
        if not nums:
            errors.append(f"{where}: marker `{expr}` has no number before it")
            out.append(before + mk.group(0))
            continue
        num = nums[-1]
        try:
            data = ev.evaluate(expr)
            if isinstance(data, bool) or not isinstance(data, (int, float)):
                raise DocError(f"`{expr}` is {data!r}, not a number")
            shown, decimals, exp = _parse(num)
            ok = {
                "from": lambda: math.isclose(printed(data, decimals, exp), shown, rel_tol=1e-12, abs_tol=0.0),
                "max": lambda: data <= shown,
                "min": lambda: data >= shown,
            }[kind]()
            if not ok and kind == "from" and write:
                before = before[: num.start()] + format_like(data, num) + before[num.end() :]
            elif not ok:
                want = {"from": "is printed as", "max": "must be at most", "min": "must be at least"}[kind]
                errors.append(
                    f"{where}: {num.group(0)} {want} the data, but `{expr}` = {data!r}"
                    + (f" (printed at this precision: {printed(data, decimals, exp)!r})" if kind == "from" else "")
                )
        except DocError as e:
            errors.append(f"{where}: {e}")
        except (TypeError, ValueError, ZeroDivisionError, KeyError) as e:
            errors.append(f"{where}: `{expr}`: {type(e).__name__}: {e}")
        out.append(before + mk.group(0))
    out.append(text[pos:])
    return errors, "".join(out), seen


def tree_hash(root, rel):
    """SHA-256 over a file, or over a folder's files (sorted relative paths and contents)."""
    p = root / rel
    h = hashlib.sha256()
    if p.is_file():
        h.update(p.read_bytes())
    elif p.is_dir():
        for f in sorted(q for q in p.rglob("*") if q.is_file()):
            h.update(str(f.relative_to(p)).encode() + b"\0" + f.read_bytes() + b"\0")
    else:
        raise DocError(f"input {rel!r} does not exist")
    return h.hexdigest()


def provenance_block(prov):
    inputs = ", ".join(f"`{k}`" for k in prov["inputs"])
    return (
        f"{PROVENANCE_BEGIN}\n"
        f"Made by `{prov['command']}` at commit `{prov['commit']}` on {prov['date']}. "
        f"`tests/docs/check_docs.py` fails when one of its inputs has changed since "
        f"(SHA-256 in `provenance.json`): {inputs}.\n{PROVENANCE_END}\n"
    )


def check_provenance(root, prov_path):
    errors = []
    prov = json_mod.loads(prov_path.read_text())
    rel_dir = prov_path.parent.relative_to(root)
    for rel, digest in prov["inputs"].items():
        try:
            now = tree_hash(root, rel)
        except DocError as e:
            errors.append(f"{rel_dir}/provenance.json: {e}")
            continue
        if now != digest:
            errors.append(
                f"{rel_dir}: its data is older than `{rel}` (changed since it was made): "
                f"regenerate it with `bash docs/regenerate.sh {rel_dir.name}` (runs `{prov['command']}` "
                f"and stamps the folder)"
            )
    for doc in prov.get("docs", []):
        text = (root / doc).read_text(encoding="utf-8")
        if provenance_block(prov) not in text:
            errors.append(f"{doc}: its provenance footer does not match {rel_dir}/provenance.json")
    return errors


def stamp(root, folder, command, inputs, docs):
    git = lambda *a: subprocess.run(["git", *a], cwd=root, capture_output=True, text=True, check=False)  # noqa: E731
    commit = git("rev-parse", "--short=12", "HEAD").stdout.strip() or "unknown"
    # Only the inputs matter: the regenerated data itself is always uncommitted when it is stamped.
    if git("status", "--porcelain", "--", *inputs).stdout.strip():
        commit += " with uncommitted changes to its inputs"
    prov = {
        "command": command,
        "commit": commit,
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d"),
        "inputs": {rel: tree_hash(root, rel) for rel in inputs},
        "docs": docs,
    }
    (root / folder / "provenance.json").write_text(json_mod.dumps(prov, indent=2) + "\n")
    for doc in docs:
        p = root / doc
        text = p.read_text(encoding="utf-8")
        text = re.sub(re.escape(PROVENANCE_BEGIN) + r".*?" + re.escape(PROVENANCE_END) + r"\n?", "", text, flags=re.S)
        p.write_text(text.rstrip("\n") + "\n\n" + provenance_block(prov))


def documents(root):
    docs = [root / "README.md", root / "ARCHITECTURE.md"]
    docs += sorted((root / "docs").rglob("*.md"))
    return [d for d in docs if d.is_file()]


def check(root, write=False, files=None):
    ev = Evaluator(root)
    errors, markers = [], 0
    for doc in files or documents(root):
        text = doc.read_text(encoding="utf-8")
        errs, new, seen = check_text(ev, text, str(doc.relative_to(root)), write)
        errors += errs
        markers += seen
        if write and new != text:
            doc.write_text(new, encoding="utf-8")
    for prov in sorted((root / "docs").rglob("provenance.json")) if (root / "docs").is_dir() else []:
        errors += check_provenance(root, prov)
    return errors, markers


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", type=Path, default=Path(__file__).resolve().parents[2])
    ap.add_argument("--write", action="store_true", help="rewrite `from:` numbers from their data")
    sub = ap.add_subparsers(dest="cmd")
    st = sub.add_parser("stamp", help="record the command, commit and input hashes of a data folder")
    st.add_argument("folder")
    st.add_argument("--command", required=True)
    st.add_argument("--input", action="append", required=True)
    st.add_argument("--doc", action="append", default=[])
    args = ap.parse_args()
    root = args.root.resolve()
    if args.cmd == "stamp":
        stamp(root, args.folder, args.command, args.input, args.doc)
        return 0
    errors, markers = check(root, write=args.write)
    for e in errors:
        print(e, file=sys.stderr)
    print(f"docs check: {markers} marked numbers, {len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
