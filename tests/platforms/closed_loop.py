"""Runs scenario 4.1's closed loop (controller FMU + plant FMU) with every binary of the
multi-platform FMUs that can run on this machine, through the one C host of cosim_host.c built for
each platform, and compares every run with the linux64 one bit for bit. Also runs the third-party
Reference FMUs' linux64 and win64 binaries through the same host and compares them.

Standard library only (it runs before any venv). Exit status 1 if a run fails or differs.

Usage: python3 tests/platforms/closed_loop.py --fmus DIR --work DIR --hosts DIR [--stop-time S]
       [--step H] [--platforms linux64,win64,aarch64-linux] [--reference-fmus DIR]
--hosts holds cosim_host (linux64), cosim_host.exe + bcryptprimitives.dll (win64) and
cosim_host-aarch64 (aarch64-linux), as tests/platforms/run.sh builds them.
"""

import argparse
import os
import struct
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

N_JOINTS = 5
SUFFIX = {"linux64": "so", "win64": "dll", "aarch64-linux": "so"}
# Wine 8's 64-bit loader (Debian's wine package); qemu-user with the arm64 cross libc.
WINE = "/usr/lib/wine/wine64"
QEMU = ["qemu-aarch64", "-L", "/usr/aarch64-linux-gnu"]


# Where bit-identity is not reached, measured and explained (fmu/README.md): the Rapier plant's
# own trigonometry (rapier3d/parry/nalgebra call acos, asin, atan2, cos, sin through Rust's std)
# goes to the platform's C library, msvcrt on Windows, glibc on Linux, which round some results
# differently; the project's own code uses libm. Measured over 3 s: first difference at step
# 10253 (qd[2]), max |dq| 5.4e-20 rad. Everything else must be bit for bit.
TOLERANCE_RAD = {("exo_plant_rapier", "win64"): 1e-12}


class Model:
    """An extracted FMU: its folder, GUID, model identifier and the value references by name."""

    def __init__(self, fmu: Path, dest: Path):
        with zipfile.ZipFile(fmu) as z:
            z.extractall(dest)
        root = ET.parse(dest / "modelDescription.xml").getroot()
        self.dir = dest
        self.guid = root.get("guid")
        self.identifier = root.find("CoSimulation").get("modelIdentifier")
        self.vr = {
            v.get("name"): int(v.get("valueReference"))
            for v in root.find("ModelVariables")
            if v.find("Real") is not None or v.find("Boolean") is not None
        }
        self.real_outputs = [
            v.get("name")
            for v in root.find("ModelVariables")
            if v.get("causality") == "output" and v.find("Real") is not None
        ]

    def library(self, platform: str) -> Path:
        return self.dir / "binaries" / platform / f"{self.identifier}.{SUFFIX[platform]}"


def host_path(path: Path, platform: str) -> str:
    """A path as the host process sees it: Wine maps the Unix root to drive Z:."""
    return "Z:" + str(path.resolve()) if platform == "win64" else str(path.resolve())


def resource_uri(model: Model, platform: str) -> str:
    return "file://" + ("/" if platform == "win64" else "") + host_path(model.dir / "resources", platform)


def closed_loop_spec(ctrl: Model, plant: Model, platform: str, step: float, steps: int,
                     clock_sum: bool = False) -> str:
    """The project's closed loop (cosim_master::system::closed_loop): the controller on its
    internal reference, both FMUs otherwise at their defaults (scenario 4.1); plant q, qd to the
    controller, then the controller's tau to the plant (dependency order)."""
    lines = [f"step {step.hex()} {steps}"] + (["clock sum"] if clock_sum else [])
    for name, m in (("controller", ctrl), ("plant", plant)):
        lines.append(
            f"fmu {name} {host_path(m.library(platform), platform)} {m.guid} {resource_uri(m, platform)}"
        )
    lines.append(f"bool controller {ctrl.vr['use_internal_reference']} 1")
    joint = [f"[{i + 1}]" for i in range(N_JOINTS)]
    for base in ("q", "qd"):
        for j in joint:
            lines.append(f"conn plant {plant.vr[base + j]} controller {ctrl.vr[base + j]}")
    for j in joint:
        lines.append(f"conn controller {ctrl.vr['tau' + j]} plant {plant.vr['tau' + j]}")
    for base in ("q", "qd"):
        for j in joint:
            lines.append(f"out plant {plant.vr[base + j]} plant.{base}{j}")
    for j in joint:
        lines.append(f"out controller {ctrl.vr['tau' + j]} controller.tau{j}")
    return "\n".join(lines) + "\n"


def single_spec(model: Model, platform: str, step: float, steps: int) -> str:
    lines = [f"step {step.hex()} {steps}"]
    lines.append(
        f"fmu m {host_path(model.library(platform), platform)} {model.guid} {resource_uri(model, platform)}"
    )
    for name in model.real_outputs:
        lines.append(f"out m {model.vr[name]} {name}")
    return "\n".join(lines) + "\n"


def run_host(platform: str, hosts: Path, spec_text: str, work: Path, label: str) -> tuple[Path, float]:
    work.mkdir(parents=True, exist_ok=True)
    spec = work / f"{label}.{platform}.spec"
    out = work / f"{label}.{platform}.csv"
    spec.write_text(spec_text)
    if out.exists():
        out.unlink()
    if platform == "linux64":
        cmd = [str(hosts / "cosim_host")]
    elif platform == "win64":
        cmd = [WINE, str(hosts / "cosim_host.exe")]
    elif platform == "aarch64-linux":
        cmd = QEMU + [str(hosts / "cosim_host-aarch64")]
    else:
        raise SystemExit(f"closed_loop.py: no way to run platform `{platform}` here")
    cmd += [host_path(spec, platform), host_path(out, platform)]
    env = dict(os.environ)
    env.setdefault("WINEDEBUG", "-all")
    # Windows finds the test-only bcryptprimitives.dll stub beside the .exe (never in an FMU).
    t0 = time.monotonic()
    r = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if r.returncode != 0 or not out.exists():
        sys.stderr.write(r.stderr[-4000:])
        raise RuntimeError(f"{label} on {platform}: the host exited with {r.returncode}: {' '.join(cmd)}")
    return out, wall


def read_bits(csv: Path) -> tuple[list[str], list[list[int]]]:
    with open(csv) as f:
        header = f.readline().strip().split(",")
        rows = [[int(x, 16) for x in line.strip().split(",")] for line in f if line.strip()]
    return header, rows


def as_float(bits: int) -> float:
    return struct.unpack("<d", struct.pack("<Q", bits))[0]


def compare(a: Path, b: Path) -> dict:
    """Bit-level comparison of two runs: rows, differing values, max |Δ| of the q columns."""
    ha, ra = read_bits(a)
    hb, rb = read_bits(b)
    if ha != hb or len(ra) != len(rb):
        return {"same_shape": False, "rows": (len(ra), len(rb)), "differing": None, "max_dq": None}
    q_cols = [i for i, h in enumerate(ha) if ".q[" in h] or list(range(1, len(ha)))
    differing = 0
    first = None
    max_dq = 0.0
    for k, (x, y) in enumerate(zip(ra, rb)):
        for i, (u, v) in enumerate(zip(x, y)):
            if u != v:
                differing += 1
                if first is None:
                    first = (k, ha[i])
                if i in q_cols:
                    max_dq = max(max_dq, abs(as_float(u) - as_float(v)))
    return {"same_shape": True, "rows": len(ra), "values": len(ra) * len(ha), "differing": differing,
            "first": first, "max_dq": max_dq}


def compare_with_master(host_csv: Path, master_csv: Path) -> tuple[int, int]:
    """The C host's linux64 run against `exofmu system run` (the project's master, decimal CSV in
    Rust's shortest round-trip form): (values compared, values that differ)."""
    header, rows = read_bits(host_csv)
    with open(master_csv) as f:
        mh = f.readline().strip().split(",")
        master = [line.strip().split(",") for line in f if line.strip()]
    if len(master) != len(rows):
        return 0, max(len(master), len(rows))
    cols = [(i, mh.index(name)) for i, name in enumerate(header) if name in mh]
    if len(cols) != len(header) - 1:
        return 0, len(header)
    differ = sum(as_float(r[i]) != float(m[j]) for r, m in zip(rows, master) for i, j in cols)
    return len(rows) * len(cols), differ


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--fmus", type=Path, required=True, help="folder of the multi-platform .fmu files")
    ap.add_argument("--work", type=Path, required=True)
    ap.add_argument("--hosts", type=Path, required=True)
    ap.add_argument("--stop-time", type=float, default=10.0)
    ap.add_argument("--rapier-stop-time", type=float, default=3.0,
                    help="the Rapier loop's length (qemu runs it about 60 times slower than native)")
    ap.add_argument("--step", type=float, default=1.25e-4)
    ap.add_argument("--platforms", default="linux64,win64,aarch64-linux")
    ap.add_argument("--master-csv", type=Path, default=None,
                    help="`exofmu system run` of the paper loop over --stop-time: compared with linux64")
    ap.add_argument("--reference-fmus", default="",
                    help="shared/reference-fmus: its fmi2/ (linux64) and fmi2-win64/ FMUs")
    args = ap.parse_args()
    platforms = args.platforms.split(",")
    if platforms[0] != "linux64":
        raise SystemExit("closed_loop.py: the first platform must be linux64 (the baseline)")
    failures = []
    ctrl = Model(args.fmus / "exo_controller.fmu", args.work / "fmu" / "exo_controller")
    print(f"closed loop of scenario 4.1: h = {args.step} s")
    for plant_name, stop in (("exo_plant_paper", args.stop_time), ("exo_plant_rapier", args.rapier_stop_time)):
        plant = Model(args.fmus / f"{plant_name}.fmu", args.work / "fmu" / plant_name)
        n = round(stop / args.step)
        print(f"  {plant_name}: {n} steps, t = 0 .. {n * args.step:g} s")
        base = None
        for platform in platforms:
            label = f"controller+{plant_name}"
            try:
                out, wall = run_host(platform, args.hosts,
                                     closed_loop_spec(ctrl, plant, platform, args.step, n),
                                     args.work / "runs", label)
            except RuntimeError as e:
                failures.append(str(e))
                print(f"  {label:32} {platform:14} FAILED: {e}")
                continue
            if base is None:
                base = out
                print(f"  {label:32} {platform:14} baseline ({wall:.1f} s wall)")
                if plant_name == "exo_plant_paper" and args.master_csv is not None:
                    n_values, differ = compare_with_master(out, args.master_csv)
                    if differ or not n_values:
                        failures.append(f"{label}: the C host's linux64 run differs from the project's master in {differ} values")
                    print(f"  {label:32} {'':14} against `exofmu system run`: {differ} of {n_values} values differ")
                continue
            c = compare(base, out)
            tolerance = TOLERANCE_RAD.get((plant_name, platform), 0.0)
            if not c["same_shape"] or (c["differing"] and not c["max_dq"] <= tolerance):
                failures.append(f"{label} on {platform} differs from linux64: {c}")
            if c["same_shape"] and c["differing"]:
                verdict = (f"{'differs within ' + format(tolerance, 'g') + ' rad (C library trig)' if c['max_dq'] <= tolerance else 'DIFFERS'}: "
                           f"{c['differing']} of {c.get('values')} values, max |dq| = {c['max_dq']:.3e} rad, first at {c.get('first')}")
            else:
                verdict = f"bit-identical to linux64 ({c['values']} values), max |dq| = 0"
            print(f"  {label:32} {platform:14} {verdict} ({wall:.1f} s wall)")
    print("host clocks (linux64, controller + paper plant): t_k = k*h against OMSimulator's t_k+1 = t_k + h")
    plant = Model(args.fmus / "exo_plant_paper.fmu", args.work / "fmu" / "exo_plant_paper")
    for step, must_equal in ((2.0**-13, True), (args.step, False)):
        n = round(args.stop_time / step)
        grid, _ = run_host("linux64", args.hosts, closed_loop_spec(ctrl, plant, "linux64", step, n),
                           args.work / "runs", f"clock-grid-{step.hex()}")
        summed, _ = run_host("linux64", args.hosts,
                             closed_loop_spec(ctrl, plant, "linux64", step, n, clock_sum=True),
                             args.work / "runs", f"clock-sum-{step.hex()}")
        c = compare(grid, summed)
        # The time column itself differs when t + h rounds; the outputs are what matters.
        print(f"  h = {step:.6g} s: {c['differing']} of {c['values']} values differ, max |dq| = {c['max_dq']:.3e} rad")
        if must_equal and c["differing"]:
            failures.append(f"h = 2^-13: the summed clock differs from k*h: {c}")
    if args.reference_fmus:
        print("Reference FMUs (third party), linux64 against win64 through the same host, h = 1e-2 s, 3 s:")
        reference = Path(args.reference_fmus)
        fmus = sorted((reference / "fmi2-win64").glob("*.fmu"))
        if not fmus:
            failures.append(f"no Reference FMUs in {reference / 'fmi2-win64'}")
        for fmu in fmus:
            name = fmu.stem
            runs = {}
            for platform, folder in (("linux64", "fmi2"), ("win64", "fmi2-win64")):
                m = Model(reference / folder / f"{name}.fmu", args.work / "ref" / folder / name)
                try:
                    runs[platform], _ = run_host(platform, args.hosts, single_spec(m, platform, 1e-2, 300),
                                                 args.work / "runs", f"ref-{name}")
                except RuntimeError as e:
                    failures.append(str(e))
            if len(runs) == 2:
                c = compare(runs["linux64"], runs["win64"])
                ok = c["same_shape"] and not c["differing"]
                if not ok:
                    failures.append(f"Reference FMU {name}: win64 differs from linux64: {c}")
                print(f"  {name:14} {'bit-identical' if ok else 'DIFFERS ' + str(c)} ({c.get('values')} values)")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    print("every platform's run equals linux64 bit for bit, but where TOLERANCE_RAD says otherwise")
    return 0


if __name__ == "__main__":
    sys.exit(main())
