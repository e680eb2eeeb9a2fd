"""Writes the Pinocchio goldens of the rigid arms (tests/golden/pinocchio-<golden>.json).

Pinocchio is the independent oracle for the project's rigid-body dynamics. Each golden names its
arm files (GOLDENS below): the paper's 5-DOF PUMA (models/arms/puma560-5dof-{paper,armstrong}.toml,
with and without their armature), the planar two-link example arm and the 7-joint Franka Emika
Panda (models/arms/planar-2link.toml, panda.toml: no armature, one case each). For every case and
the same 20 random states it records M (CRBA), G, Cv = h - G (h: the nonlinear effects),
Pinocchio's Coriolis matrix C (C v = Cv), the inverse dynamics tau = RNEA(q, v, a) and the forward
dynamics qdd = ABA(q, v, tau_test). A case's `armature_kg_m2` is the armature in its model (zeros
for the cases without).

The model is the arm file's URDF as Pinocchio's URDF parser builds it (fixed base; welded links
merged into their parent), with each `reversed = true` joint's <axis xyz> negated in the XML.

    target/py-venv/bin/python tests/python/pinocchio_golden.py \
        --out tests/golden/pinocchio-puma560-5dof.json
    target/py-venv/bin/python tests/python/pinocchio_golden.py --golden panda \
        --out tests/golden/pinocchio-panda.json

Relative --out paths are taken from the repository root, so it runs from any directory.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

REPO_ROOT = Path(__file__).resolve().parents[2]
ARMS_DIR = REPO_ROOT / "models" / "arms"
# Per golden: its arm files, their joints in coordinate order, and the armature variants (True: the
# arm file's armature, False: none). The PUMA golden's content is what it was before the others.
GOLDENS = {
    "puma560-5dof": {
        "arm_files": ["puma560-5dof-paper.toml", "puma560-5dof-armstrong.toml"],
        "joint_names": [f"joint{i}" for i in range(1, 6)],
        "armature": (True, False),
    },
    "planar-2link": {
        "arm_files": ["planar-2link.toml"],
        "joint_names": ["joint1", "joint2"],
        "armature": (False,),
    },
    "panda": {
        "arm_files": ["panda.toml"],
        "joint_names": [f"panda_joint{i}" for i in range(1, 8)],
        "armature": (False,),
    },
}
DEFAULT_GOLDEN = "puma560-5dof"
ARM_FILES = GOLDENS[DEFAULT_GOLDEN]["arm_files"]
JOINT_NAMES = GOLDENS[DEFAULT_GOLDEN]["joint_names"]
SEED = 20261215
N_STATES = 20
GENERATOR = f"pinocchio {pin.__version__} (tests/python/pinocchio_golden.py)"
JOINT_KEYS = {"armature_kg_m2", "reversed"}


def load_arm(toml_path: Path, joint_names: list[str] = JOINT_NAMES) -> dict:
    """An arm file: its name (the file stem), URDF text, gravity, armature and reversed joints."""
    with toml_path.open("rb") as f:
        doc = tomllib.load(f)
    joints = doc.get("joints", {})
    # A misspelt joint or key would otherwise be ignored silently and change the golden.
    if bad := set(joints) - set(joint_names):
        raise ValueError(f"{toml_path}: unknown joints {sorted(bad)}")
    for name, keys in joints.items():
        if bad := set(keys) - JOINT_KEYS:
            raise ValueError(f"{toml_path}: joints.{name}: unknown keys {sorted(bad)}")
    tables = [joints.get(n, {}) for n in joint_names]
    gravity = [float(g) for g in doc["gravity_m_s2"]]
    if len(gravity) != 3:
        raise ValueError(f"{toml_path}: gravity_m_s2 must have 3 components")
    return {
        "name": toml_path.stem,
        "urdf": (toml_path.parent / doc["urdf"]).read_text(),
        "gravity_m_s2": gravity,
        "armature_kg_m2": [float(t.get("armature_kg_m2", 0.0)) for t in tables],
        "reversed": [n for n, t in zip(joint_names, tables) if t.get("reversed", False)],
        "joint_names": list(joint_names),
    }


def reverse_axes(urdf: str, reversed_joints: list[str]) -> str:
    """The URDF text with the <axis xyz> of the named joints negated."""
    root = ET.fromstring(urdf)
    for name in reversed_joints:
        joint = root.find(f"joint[@name='{name}']")
        axis = None if joint is None else joint.find("axis")
        # URDF defaults the axis to +x, but every joint of this arm states its own.
        if axis is None or "xyz" not in axis.attrib:
            raise ValueError(f"reversed joint {name} has no <axis xyz> in the URDF")
        axis.set("xyz", " ".join(repr(-float(c)) for c in axis.get("xyz").split()))
    return ET.tostring(root, encoding="unicode")


def build_model(arm: dict, armature: bool) -> pin.Model:
    model = pin.buildModelFromXML(reverse_axes(arm["urdf"], arm["reversed"]))
    names = list(model.names)[1:]  # names[0] is the universe
    expected, n = arm["joint_names"], len(arm["joint_names"])
    if (model.nq, model.nv) != (n, n) or names != expected:
        raise ValueError(f"{arm['name']}: expected joints {expected} with nq = nv = {n}, got "
                         f"{names} with nq = {model.nq}, nv = {model.nv}")  # fmt: skip
    model.gravity = pin.Motion(np.array(arm["gravity_m_s2"]), np.zeros(3))
    model.armature = np.array(arm["armature_kg_m2"]) if armature else np.zeros(n)
    return model


def random_states(n: int = 5) -> list[dict[str, np.ndarray]]:
    """The 20 states of an n-joint arm, the same for every case (a new generator each call)."""
    rng = np.random.default_rng(SEED)
    states = []
    for _ in range(N_STATES):
        q = rng.uniform(-np.pi, np.pi, n)
        v = rng.uniform(-2.0, 2.0, n)
        a = rng.uniform(-5.0, 5.0, n)
        tau_test = rng.uniform(-20.0, 20.0, n)
        states.append({"q": q, "v": v, "a": a, "tau_test": tau_test})
    return states


def dynamics(model: pin.Model, data: pin.Data, q, v, a, tau_test) -> dict[str, np.ndarray]:
    """Every quantity of a golden state. Pinocchio returns views into `data`: each is copied
    before the next call overwrites it."""
    M = np.array(pin.crba(model, data, q))
    # The C++ CRBA fills only the upper triangle (pin 4.1.0's Python binding mirrors it already):
    # the golden's lower triangle is the exact mirror whatever the binding does.
    M = np.triu(M) + np.triu(M, 1).T
    G = np.array(pin.computeGeneralizedGravity(model, data, q))
    h = np.array(pin.nonLinearEffects(model, data, q, v))
    C = np.array(pin.computeCoriolisMatrix(model, data, q, v))
    tau = np.array(pin.rnea(model, data, q, v, a))
    qdd = np.array(pin.aba(model, data, q, v, tau_test))
    return {"M": M, "G": G, "Cv": h - G, "C": C, "tau": tau, "qdd": qdd}


def golden(name: str = DEFAULT_GOLDEN) -> dict:
    spec = GOLDENS[name]
    joint_names = spec["joint_names"]
    cases = []
    for arm_file in spec["arm_files"]:
        arm = load_arm(ARMS_DIR / arm_file, joint_names)
        for armature in spec["armature"]:
            model = build_model(arm, armature)
            data = model.createData()
            states = []
            for s in random_states(len(joint_names)):
                out = dynamics(model, data, s["q"], s["v"], s["a"], s["tau_test"])
                states.append({k: x.tolist() for k, x in (s | out).items()})
            cases.append({
                "arm": arm["name"],
                "armature": armature,
                "armature_kg_m2": model.armature.tolist(),
                "gravity_m_s2": model.gravity.linear.tolist(),
                "states": states,
            })  # fmt: skip
    return {"generator": GENERATOR, "seed": SEED, "joint_names": joint_names, "cases": cases}


def write_json_atomic(path: Path, doc: dict) -> None:
    """json writes floats with repr, so they read back bit for bit; NaN or inf is an error."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o644)  # mkstemp's 0600 would make the golden unreadable to other users
        with os.fdopen(fd, "w") as f:
            json.dump(doc, f, indent=1, allow_nan=False)
            f.write("\n")
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, required=True, help="the JSON file to write")
    parser.add_argument("--golden", choices=sorted(GOLDENS), default=DEFAULT_GOLDEN,
                        help=f"which arm's golden (default {DEFAULT_GOLDEN})")  # fmt: skip
    args = parser.parse_args()
    write_json_atomic(REPO_ROOT / args.out, golden(args.golden))


if __name__ == "__main__":
    main()
