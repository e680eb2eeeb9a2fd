#!/usr/bin/env python3
"""Counts circles between the modules of each crate (issue 21's measure).

A module is a file under src/ (a folder's mod.rs is the folder). An edge a -> b is a `crate::b`
path in a, or `crate::Name` where lib.rs re-exports Name from b (`pub use b::{Name, ...}`).
`#[cfg(test)] mod` blocks are left out. Items defined in lib.rs (the error enum) and lib.rs itself are left out: lib.rs declares every
module, so every module would be in a circle with it. A circle is a strongly connected
component of more than one module.

    python3 tests/identity/module_cycles.py crates/*/src fmu/*/src
"""
import re
import sys
from pathlib import Path


def module_of(src: Path, f: Path) -> str:
    rel = f.relative_to(src).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "mod":
        parts = parts[:-1]
    return "::".join(parts)


def reexports(lib: str) -> dict:
    names = {}
    for m in re.finditer(r"pub use (\w+)::(\{[^}]*\}|\w+);", lib):
        mod, items = m.group(1), m.group(2).strip("{}")
        for item in items.split(","):
            item = item.strip()
            if item:
                names[item.split(" as ")[-1].strip()] = mod
    return names


def edges(src: Path):
    files = [f for f in src.rglob("*.rs")]
    mods = {module_of(src, f): f for f in files}
    lib = (src / "lib.rs").read_text() if (src / "lib.rs").exists() else ""
    names = reexports(lib)
    graph = {m: set() for m in mods if m not in ("lib", "main")}
    for m, f in mods.items():
        if m in ("lib", "main"):
            continue
        # Test modules are left out (they may use anything); they sit at the end of a file.
        text = re.split(r"\n#\[cfg\(test\)\]\s*\nmod ", f.read_text())[0]
        text = re.sub(r"//.*", "", text)
        # `use crate::{a, b::c}` groups and plain `crate::x::y` paths.
        targets = []
        for g in re.finditer(r"crate::\{([^}]*)\}", text):
            targets += [t.strip().split("::")[0] for t in g.group(1).split(",")]
        targets += re.findall(r"crate::(\w+)", text)
        for t in targets:
            top = m.split("::")[0]
            dest = t if t in graph or any(k.split("::")[0] == t for k in graph) else names.get(t)
            if dest and dest != top and dest != m:
                graph[m].add(dest)
    # Collapse submodules to their top-level module (a folder is one module).
    top = {}
    for m, ds in graph.items():
        top.setdefault(m.split("::")[0], set()).update(d.split("::")[0] for d in ds)
    for m in top:
        top[m].discard(m)
    return top


def sccs(graph):
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            out.append(comp)

    for v in graph:
        if v not in index:
            visit(v)
    return [c for c in out if len(c) > 1]


total = 0
for arg in sys.argv[1:]:
    src = Path(arg)
    if not src.is_dir():
        continue
    for comp in sccs(edges(src)):
        total += 1
        print(f"{src}: circle {' <-> '.join(sorted(comp))}")
print(f"{total} circles")
