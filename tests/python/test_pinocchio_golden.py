"""The Pinocchio goldens of the rigid arms (tests/golden/pinocchio-<golden>.json): the paper's
5-DOF PUMA, the planar two-link arm and the Franka Emika Panda.

(a) pinocchio_golden.py, run again, writes each committed file: the states bit for bit, every
computed number to REGEN_RTOL, so a stale golden, a changed URDF or arm file, or another Pinocchio
fails here; (b) the golden obeys Pinocchio's own identities (M symmetric positive definite,
C v = Cv, RNEA = M a + Cv + G, ABA inverts it, armature only on M's diagonal), for every golden;
(c) the paper arm's
reversed joint 1 really is reversed: M_paper(q) = D M_armstrong(D q) D with D = diag(-1, 1, 1, 1,
1), and likewise for every other quantity.

Run with `bash tests/python/run.sh -k pinocchio`.
"""

from __future__ import annotations

import copy
import functools
import json
import math
import operator
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pinocchio_golden as pg

NAMES = sorted(pg.GOLDENS)


def golden_path(name: str) -> Path:
    return pg.REPO_ROOT / "tests" / "golden" / f"pinocchio-{name}.json"


GOLDEN = golden_path(pg.DEFAULT_GOLDEN)
SCRIPT = Path(pg.__file__).resolve()


def cases_of(name: str) -> list[tuple[str, bool]]:
    spec = pg.GOLDENS[name]
    return [(f.removesuffix(".toml"), a) for f in spec["arm_files"] for a in spec["armature"]]


CASES = cases_of(pg.DEFAULT_GOLDEN)
# Copied from the arm files, or the script's inputs: compared exactly.
EXACT_KEYS = {"q", "v", "a", "tau_test", "armature_kg_m2", "gravity_m_s2"}
# Regenerated vs committed, elementwise: |x - y| <= REGEN_RTOL * max(1, |y|). The same Pinocchio
# on the same inputs gives the same bits (observed: 0); the margin only allows for another CPU's
# SIMD paths in Eigen.
REGEN_RTOL = 1e-12
# The identities, per array: max |lhs - rhs| <= IDENTITY_RTOL * max(1, max |rhs|). Without armature
# M's smallest eigenvalue is 6.3e-4 kg m^2 and ABA's qdd reaches 3.1e4 rad/s^2, yet M qdd + Cv + G
# misses tau_test by only 4.3e-14 N m; observed worst residuals 1.1e-14 (C v) and 3.2e-15 (RNEA,
# ABA). 1e-10 leaves a wide margin and still catches any real error.
IDENTITY_RTOL = 1e-10
MIRROR_RTOL = 1e-12
D = np.diag([-1.0, 1.0, 1.0, 1.0, 1.0])


# ---------------------------------------------------------------------------------------------
# helpers


def mismatches(got, want, path: str = "$", exact: bool = False) -> list[str]:
    """Where the JSON document `got` differs from `want` (structure, strings, bools, numbers)."""
    if isinstance(want, dict):
        if not isinstance(got, dict) or got.keys() != want.keys():
            return [f"{path}: {got!r:.60} does not have the keys {sorted(want)}"]
        return [m for k in want
                for m in mismatches(got[k], want[k], f"{path}.{k}", exact or k in EXACT_KEYS)]
    if isinstance(want, list):
        if not isinstance(got, list) or len(got) != len(want):
            return [f"{path}: {got!r:.60} does not have {len(want)} items"]
        return [m for i, (g, w) in enumerate(zip(got, want))
                for m in mismatches(g, w, f"{path}[{i}]", exact)]
    if type(want) is float and type(got) is float and not exact:
        ok = abs(got - want) <= REGEN_RTOL * max(1.0, abs(want))
    else:
        ok = type(got) is type(want) and got == want
    return [] if ok else [f"{path}: {got!r} != {want!r}"]


def residual(got: np.ndarray, want: np.ndarray) -> float:
    """max |got - want| / max(1, max |want|)."""
    return float(np.max(np.abs(got - want)) / max(1.0, float(np.max(np.abs(want)))))


def case(doc: dict, arm: str, armature: bool) -> dict:
    (c,) = [c for c in doc["cases"] if (c["arm"], c["armature"]) == (arm, armature)]
    return c


def states(doc: dict, arm: str, armature: bool) -> list[dict[str, np.ndarray]]:
    return [{k: np.array(x) for k, x in s.items()} for s in case(doc, arm, armature)["states"]]


def all_states(doc: dict, cases=CASES):
    for arm, armature in cases:
        for i, s in enumerate(states(doc, arm, armature)):
            yield f"{arm}, armature {armature}, state {i}", s


@pytest.fixture(scope="module")
def golden() -> dict:
    return json.loads(GOLDEN.read_text())


@pytest.fixture(scope="module")
def goldens() -> dict[str, dict]:
    return {name: json.loads(golden_path(name).read_text()) for name in NAMES}


# ---------------------------------------------------------------------------------------------
# (a) the committed file is the script's output


@pytest.mark.parametrize("name", NAMES)
def test_golden_is_what_the_script_writes(goldens, name, tmp_path):
    out = tmp_path / "sub" / "golden.json"
    # From another directory: the script finds the models from its own location.
    p = subprocess.run([sys.executable, str(SCRIPT), "--golden", name, "--out", str(out)],
                       cwd=tmp_path, capture_output=True, text=True)  # fmt: skip
    assert p.returncode == 0, f"pinocchio_golden.py failed:\n{p.stderr}"
    committed = golden_path(name).relative_to(pg.REPO_ROOT)
    bad = mismatches(json.loads(out.read_text()), goldens[name])
    assert not bad, (
        f"{len(bad)} values differ from {committed}, e.g.\n"
        + "\n".join(bad[:10])
        + "\nregenerate it: target/py-venv/bin/python tests/python/pinocchio_golden.py "
        f"--golden {name} --out {committed}"
    )


def test_default_golden_is_the_puma():
    """run_all.sh and the docs call the script without --golden for the PUMA golden."""
    assert pg.DEFAULT_GOLDEN == "puma560-5dof"
    assert [n for n in NAMES if n != pg.DEFAULT_GOLDEN] == ["panda", "planar-2link"]


def bump(x: float) -> float:
    return x + 2 * REGEN_RTOL * max(1.0, abs(x))


@pytest.mark.parametrize(
    "path, change",
    [
        (["cases", 1, "states", 7, "M", 2, 3], bump),
        (["cases", 3, "states", 19, "qdd", 4], bump),
        (["cases", 0, "states", 0, "q", 0], lambda x: math.nextafter(x, math.inf)),
        (["cases", 2, "states"], lambda s: s[:-1]),
        (["cases", 2, "armature"], operator.not_),
        (["generator"], lambda g: g.replace("4.1.0", "4.0.0")),
    ],
    ids=["M-by-2e-12", "qdd-by-2e-12", "q-by-1-ulp", "state-dropped", "armature-flag", "generator"],
)
def test_comparison_catches_one_change(golden, path, change):
    changed = copy.deepcopy(golden)
    assert not mismatches(changed, golden)
    *parents, last = path
    node = functools.reduce(operator.getitem, parents, changed)
    node[last] = change(node[last])
    assert len(mismatches(changed, golden)) == 1


@pytest.mark.parametrize("name", NAMES)
def test_cases_share_the_states(goldens, name):
    golden = goldens[name]
    n = len(pg.GOLDENS[name]["joint_names"])
    assert golden["joint_names"] == pg.GOLDENS[name]["joint_names"]
    assert [(c["arm"], c["armature"]) for c in golden["cases"]] == cases_of(name)
    inputs = [[{k: s[k] for k in ("q", "v", "a", "tau_test")} for s in c["states"]]
              for c in golden["cases"]]  # fmt: skip
    assert len(inputs[0]) == pg.N_STATES
    assert all(i == inputs[0] for i in inputs)
    assert all(len(s["q"]) == n and len(s["M"]) == n for c in golden["cases"] for s in c["states"])
    for c in golden["cases"]:
        assert (max(c["armature_kg_m2"]) > 0) == c["armature"]


# ---------------------------------------------------------------------------------------------
# (b) Pinocchio's identities on the golden


@pytest.mark.parametrize("name", NAMES)
def test_mass_matrix_is_symmetric_positive_definite(goldens, name):
    smallest = math.inf
    for where, s in all_states(goldens[name], cases_of(name)):
        M = s["M"]
        assert np.array_equal(M, M.T), f"{where}: M is not symmetric"
        eig = np.linalg.eigvalsh(M)
        assert eig[0] > 0, f"{where}: eig(M) = {eig}"
        smallest = min(smallest, eig[0])
    print(f"{name}: smallest eigenvalue of M: {smallest:.3e} kg m^2")


@pytest.mark.parametrize(
    "name, lhs, rhs",
    [
        ("C v = Cv", lambda s: s["C"] @ s["v"], lambda s: s["Cv"]),
        ("RNEA: tau = M a + Cv + G", lambda s: s["M"] @ s["a"] + s["Cv"] + s["G"],
         lambda s: s["tau"]),
        ("ABA: M qdd + Cv + G = tau_test", lambda s: s["M"] @ s["qdd"] + s["Cv"] + s["G"],
         lambda s: s["tau_test"]),
    ],
    ids=["coriolis", "rnea", "aba"],
)  # fmt: skip
@pytest.mark.parametrize("golden_name", NAMES)
def test_identity(goldens, golden_name, name, lhs, rhs):
    worst = max(residual(lhs(s), rhs(s))
                for _, s in all_states(goldens[golden_name], cases_of(golden_name)))  # fmt: skip
    print(f"{golden_name}, {name}: worst residual {worst:.2e}")
    assert worst <= IDENTITY_RTOL, f"{name}: residual {worst:.2e} > {IDENTITY_RTOL:g}"


@pytest.mark.parametrize("arm", [arm for arm, _ in CASES[::2]])
def test_armature_is_on_the_diagonal_of_m_only(golden, arm):
    armature = np.array(case(golden, arm, True)["armature_kg_m2"])
    worst = 0.0
    for with_a, without in zip(states(golden, arm, True), states(golden, arm, False)):
        # No rotor gyroscopic terms: G, Cv and C do not see the armature, RNEA adds armature * a.
        pairs = [
            (with_a["M"] - without["M"], np.diag(armature)),
            (with_a["G"], without["G"]),
            (with_a["Cv"], without["Cv"]),
            (with_a["C"], without["C"]),
            (with_a["tau"] - without["tau"], armature * with_a["a"]),
        ]  # fmt: skip
        worst = max([worst] + [residual(got, want) for got, want in pairs])
    print(f"{arm}: armature identities, worst residual {worst:.2e}")
    assert worst <= IDENTITY_RTOL


# ---------------------------------------------------------------------------------------------
# (c) the paper arm's joint 1 is the Armstrong arm's, counted the other way


def test_paper_arm_is_armstrong_arm_with_joint1_reversed():
    """Every golden quantity at (q, v, a, tau_test) equals the Armstrong arm's at the mirrored state
    (D q, D v, D a, D tau_test), mirrored back: D M D, D C D, D x for the vectors."""
    paper, armstrong = (pg.build_model(pg.load_arm(pg.ARMS_DIR / f"puma560-5dof-{n}.toml"), True)
                        for n in ("paper", "armstrong"))  # fmt: skip
    dp, da = paper.createData(), armstrong.createData()
    worst = 0.0
    for s in pg.random_states()[:5]:
        got = pg.dynamics(paper, dp, s["q"], s["v"], s["a"], s["tau_test"])
        mirrored = pg.dynamics(armstrong, da, D @ s["q"], D @ s["v"], D @ s["a"], D @ s["tau_test"])
        for name, x in mirrored.items():
            want = D @ x @ D if x.ndim == 2 else D @ x
            worst = max(worst, residual(got[name], want))
        # Not vacuous: joint 1's coupling terms in M change sign between the two arms.
        assert np.max(np.abs(got["M"][0, 1:] - mirrored["M"][0, 1:])) > 1e-3
    print(f"paper vs mirrored armstrong: worst residual {worst:.2e}")
    assert worst <= MIRROR_RTOL
