#!/usr/bin/env python3
"""Per-phase instruction counts of one Rapier plant step, from a callgrind profile of the
`step_rapier` example (bench/rapier_profile.sh runs it).

    python3 bench/rapier_profile.py CALLGRIND_OUT --steps S [--markdown]

The profile must be collected with `--toggle-collect=step_rapier::step`, so it holds the S steps
and nothing else. It reads callgrind's raw output (not callgrind_annotate's): each call edge there
carries the caller's source file at the call site, which separates, e.g., the forward kinematics
Rapier runs at the start of every step from the one after each substep's integration, and code
the compiler inlined keeps its own source file. A phase is the inclusive cost of a set of call
edges (or of the caller's own instructions); the rows of the first table add up to the total.
Standard library only (Python 3.11).
"""

import argparse
import collections
import re
import sys


class Profile:
    """Exclusive costs per (function, source file) and call edges per (caller, caller's source
    file at the call site, callee) -> [calls, inclusive Ir]."""

    def __init__(self, path):
        names = {}

        def name(kind, text):
            m = re.match(r"\((\d+)\)(?: (.*))?", text)
            if not m:
                return text
            key = (kind, m.group(1))
            if m.group(2) is not None:
                names[key] = m.group(2)
            return names[key]

        self.self_cost = collections.Counter()
        self.edges = collections.defaultdict(lambda: [0, 0])
        fn = fl = fi = cfn = None
        pending = None
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                if not line.strip():
                    continue
                c = line[0]
                if c.isdigit() or c in "+-*":
                    parts = line.split()
                    ir = int(parts[1]) if len(parts) > 1 else 0
                    if pending is not None:
                        e = self.edges[(fn, fi or fl, pending[0])]
                        e[0] += pending[1]
                        e[1] += ir
                        pending = None
                    else:
                        self.self_cost[(fn, fi or fl)] += ir
                    continue
                key, _, value = line.rstrip("\n").partition("=")
                if key == "fl":
                    fl, fi = name("fl", value), None
                elif key in ("fi", "fe"):
                    fi = name("fl", value)
                elif key == "fn":
                    fn, fi = name("fn", value), None
                elif key == "cfn":
                    cfn = name("fn", value)
                elif key in ("cfl", "cfi"):
                    name("fl", value)
                elif key == "calls":
                    pending = (cfn, int(value.split()[0]))
        self.inclusive = collections.Counter()
        self.calls = collections.Counter()
        for (f, _), ir in self.self_cost.items():
            self.inclusive[f] += ir
        for (f, _, g), (n, ir) in self.edges.items():
            self.calls[g] += n
            if f != g:
                self.inclusive[f] += ir

    def function(self, pattern):
        """The one function whose name matches `pattern` (a regular expression)."""
        found = [f for f in self.inclusive if re.search(pattern, f)]
        if len(found) != 1:
            sys.exit(f"rapier_profile: {len(found)} functions match {pattern!r}: {found[:5]}")
        return found[0]

    def callees(self, caller):
        """[(callee, caller's file at the call site, calls, inclusive Ir)] of `caller`."""
        return [(g, fl, n, ir) for (f, fl, g), (n, ir) in self.edges.items() if f == caller and g != caller]

    def own(self, caller):
        """[(file, Ir)] of `caller`'s own instructions, inlined code by its source file."""
        return [(fl, ir) for (f, fl), ir in self.self_cost.items() if f == caller]


def split(p, callers, groups, rest_label):
    """Splits the inclusive cost of `callers` (a function, or a list of functions that call each
    other, such as the staged solver and its worker) into `groups` [(label, callee regex,
    call-site file regex or None)] of call edges, in order (an edge goes to its first match),
    plus `rest_label`: the callers' own instructions and every other call. Returns
    [(label, Ir)]."""
    if isinstance(callers, str):
        callers = [callers]
    rows = collections.OrderedDict((label, 0) for label, _, _ in groups)
    rest = sum(ir for c in callers for _, ir in p.own(c))
    for c in callers:
        for g, fl, _, ir in p.callees(c):
            if g in callers:
                continue
            for label, callee, site in groups:
                if re.search(callee, g) and (site is None or re.search(site, fl)):
                    rows[label] += ir
                    break
            else:
                rest += ir
    return list(rows.items()) + [(rest_label, rest)]


def phase_table(p, steps):
    step = p.function(r"^step_rapier::step$")
    try_step = p.function(r"RapierArm::try_step$")
    world_step = p.function(r"PhysicsWorld::step$")
    inner = p.function(r"PhysicsPipeline>::step_inner$")
    solve = p.function(r"StagedIslandSolver>::init_and_solve")
    mass = p.function(r"Multibody::update_mass_matrix$")
    worker = p.function(r"worker::run_worker$")
    total = p.inclusive[step]
    rapier = sum(ir for g, _, _, ir in p.callees(try_step) if g == world_step)
    rows = []  # (depth, label, Ir)

    def add(depth, label, ir):
        rows.append((depth, label, ir))

    add(0, "exo_rapier wrapper (our code)", total - rapier)
    for label, ir in split(p, try_step, [
        ("body torques: ±τ·axis on child/parent links (apply_joint_forces)", r"apply_joint_forces$", None),
        ("state read-back q, q̇ (read_state)", r"read_state$", None),
        ("plant load τ_d + τ_h", r"SinusoidReference::sample|PlantLoad|^__sin|^__cos", None),
        ("Rapier", r"PhysicsWorld::step$", None),
    ], "checks (finite τ and state), step record"):
        if label != "Rapier":
            add(1, label, ir)
    add(1, "Plant::step and the example's call", total - p.inclusive[try_step])

    add(0, "Rapier PhysicsWorld::step", rapier)
    for label, ir in split(p, inner, [
        ("staged island solver: the substeps", r"init_and_solve", None),
        ("forward kinematics at step start (unconditional; a Rapier TODO)", r"Multibody::forward_kinematics$", None),
        ("link world mass properties after that FK", r"update_world_mass_properties$", r"multibody\.rs$"),
        ("end of step: poses, world mass properties", r"update_world_mass_properties$", None),
        ("user changes (modified bodies, quarantine checks)", r"handle_user_changes|Quarantine::", None),
        ("collision detection: broad + narrow phase (no colliders)", r"detect_collisions$", None),
        ("solver contact graph upkeep", r"maintain_solver_contact_graph", None),
        ("island manager (islands, sleep energy)", r"IslandManager|island_manager|update_energy", None),
        ("CCD", r"ccd_solver|CCDSolver", None),
        ("soft-body passes (none in the world)", r"soft_body", None),
    ], "pipeline bookkeeping (step_inner's own code, other calls)"):
        add(1, label, ir)
        if not label.startswith("staged"):
            continue
        for l2, ir2 in split(p, [solve, worker], [
            ("mass matrix M and M + h·∂(Coriolis)/∂v, each substep (update_mass_matrix)", r"Multibody::update_mass_matrix$", None),
            ("forward kinematics after each substep's position update", r"Multibody::forward_kinematics$", None),
            ("free acceleration: Jᵀf − Coriolis, LU solve (update_acceleration)", r"Multibody::update_acceleration$", None),
            ("link velocities from q̇ (update_velocities)", r"Multibody::update_velocities$", None),
            ("link world mass properties after that FK", r"update_world_mass_properties$", None),
            ("joint coordinate integration (MultibodyJoint::integrate, sincos)", r"MultibodyJoint::integrate$", None),
            ("PGS and stabilization passes (no rows), stage sync", r"solve_pass|StageSync", None),
            ("constraint set-up (joint rows: none), solver bodies", r"JointGenericInternal|group_interactions|Chain|SolverBodies|constraint", None),
        ], "solver's own code: v += h·a, body write-back, buffers"):
            add(2, l2, ir2)
            if l2.startswith("mass matrix"):
                for l3, ir3 in split(p, mass, [
                    ("Jᵀ·diag(m, I)·J per link, for both matrices (nalgebra quadform)", r"quadform$", None),
                    ("dense LU of both matrices (nalgebra LU::new, partial pivoting)", r"linalg::lu::LU<.*>::new$", None),
                    ("copies of the matrices for the LU (into_owned: 2 allocations)", r"SpecFromIter|from_iter", None),
                    ("joint Jacobians", r"MultibodyJoint::jacobian$", None),
                ], "Coriolis/gyroscopic Jacobian terms (dynamic-size gemm), fills"):
                    add(3, l3, ir3)
    return total, rows


def cross_cutting(p, steps):
    """Allocation and libm calls per step, their inclusive Ir; exclusive Ir by source crate."""
    def calls_and_cost(pattern):
        fs = [f for f in p.inclusive if re.search(pattern, f)]
        return sum(p.calls[f] for f in fs), sum(p.inclusive[f] for f in fs)

    alloc = {k: calls_and_cost(v) for k, v in [
        ("alloc", r"^__rustc::__rust_alloc$"),
        ("realloc", r"^__rustc::__rust_realloc$"),
        ("free", r"^__rustc::__rust_dealloc$"),
    ]}
    math = calls_and_cost(r"^__(sin|cos|sincos|tan|atan2?|asin|acos|exp|log|pow)(_fma|_avx2)?$|^(sin|cos|sincos|atan2|sqrt)$")
    crates = collections.Counter()
    for (f, fl), ir in p.self_cost.items():
        m = re.search(r"registry/src/[^/]+/([A-Za-z0-9_-]+?)-\d+\.\d+\.\d+", fl or "")
        if m:
            crate = m.group(1)
        elif fl and "/rustc/" in fl:
            crate = "Rust core/alloc, inlined (operators on f64, iterators, ranges, Vec)"
        elif fl and "crates/exo_" in fl:
            crate = "exo_* (this workspace)"
        elif f and re.search(r"^(malloc|free|realloc|_int_|posix_memalign|__mem|__libc|cfree)", f):
            crate = "libc allocator, memset/memcpy"
        elif f and re.search(r"^__(sin|cos|sincos)", f):
            crate = "libm"
        else:
            crate = "other"
        crates[crate] += ir
    return alloc, math, crates


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("profile")
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--markdown", action="store_true", help="markdown tables")
    args = ap.parse_args()
    p = Profile(args.profile)
    n = args.steps
    total, rows = phase_table(p, n)
    if args.markdown:
        print("| phase | instructions / step | % |\n|---|---:|---:|")
        for depth, label, ir in rows:
            indent = "&nbsp;&nbsp;" * 2 * depth + ("└ " if depth else "")
            text = f"**{label}**" if depth == 0 else label
            print(f"| {indent}{text} | {ir / n:,.0f} | {100 * ir / total:.1f} |")
        print(f"| **total** | **{total / n:,.0f}** | 100 |")
    else:
        print(f"{'phase':<82} {'Ir/step':>9} {'%':>6}")
        for depth, label, ir in rows:
            print(f"{'  ' * depth + label:<82} {ir / n:>9,.0f} {100 * ir / total:>6.1f}")
        print(f"{'total':<82} {total / n:>9,.0f} {100.0:>6.1f}")
    alloc, math, crates = cross_cutting(p, n)
    print()
    print("Cross-cutting (already inside the phases above):")
    for k, (calls, ir) in alloc.items():
        print(f"  {k:<8} {calls / n:6.2f} calls/step, {ir / n:7,.0f} Ir/step")
    print(f"  libm     {math[0] / n:6.2f} calls/step, {math[1] / n:7,.0f} Ir/step (sin/cos/sincos)")
    print("  own instructions by source crate (inlined code counted where it was written):")
    for crate, ir in crates.most_common():
        if ir / n >= 1:
            print(f"    {crate:<74} {ir / n:>9,.0f} {100 * ir / total:>6.1f}")


if __name__ == "__main__":
    main()
