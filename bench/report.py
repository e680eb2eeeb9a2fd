"""Reads the measurements bench/run.sh left in a results folder, checks the equivalences, prints
the table of medians and ratios against issue 23's targets and its figures at filing
(docs/performance/baseline.json) and writes docs/performance.md, and the raw measurements to
docs/performance/bench.json.

    python bench/report.py RESULTS_DIR --reproduce-csv CSV --system-csv CSV --started EPOCH_S

Exit status 1 if an equivalence check fails (the document is written all the same, saying so).
"""

import argparse
import datetime
import importlib.metadata
import json
import pathlib
import platform
import re
import statistics
import subprocess
import time

import numpy as np

from callgrind import callgrind

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOC = ROOT / "docs/performance.md"
RAW = ROOT / "docs/performance/bench.json"
# Issue 23's figures at filing, each with its source: the "before" column.
BASELINE = ROOT / "docs/performance/baseline.json"

# Targets of issue 23.
INSTRUCTIONS_PER_PERIOD = 4000
LOOP_MS = 40.0
REAL_TIME_FACTOR = 250.0
CONTROLLER_STEP_US = 0.3
ABI_STEP_US = 0.5
NUMPY_RATIO = 500.0
CAMPAIGN_S = 30.0
# An earlier issue's (the one that asked for this harness), kept on the Rapier rows.
RAPIER_OVER_MUJOCO = 2.0
NUMPY_TOL_RAD = 1e-6
MUJOCO_M_TOL = 1e-9
FMPY_TOL_RAD = 1e-9


def load_json(path):
    return json.loads(path.read_text().strip().splitlines()[-1])


def criterion(path):
    """{benchmark id: ns per iteration} from criterion's `--output-format bencher` lines."""
    pattern = re.compile(r"^test (.+?) \.\.\. bench:\s+([\d,\.]+) ns/iter")
    out = {}
    for line in path.read_text().splitlines():
        m = pattern.match(line.strip())
        if m:
            out[m.group(1)] = float(m.group(2).replace(",", ""))
    return out


def pick(table, fragment, source):
    hits = [v for k, v in table.items() if fragment in k]
    if len(hits) != 1:
        raise SystemExit(f"report: {source}: expected one benchmark matching {fragment!r}, "
                         f"found {len(hits)} in {sorted(table)}")
    return hits[0]


def median(values):
    return statistics.median(values)


def verdict(ok):
    return "PASS" if ok else "FAIL"


def machine():
    info = {}
    try:
        text = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        for line in text.splitlines():
            key, _, value = line.partition(":")
            info[key.strip()] = value.strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    return {
        "model": info.get("Model name", platform.processor() or "unknown"),
        "cpus": info.get("CPU(s)", "?"),
        "cores_per_socket": info.get("Core(s) per socket", "?"),
        "threads_per_core": info.get("Thread(s) per core", "?"),
        "sockets": info.get("Socket(s)", "?"),
    }


def main():
    p = argparse.ArgumentParser()
    p.add_argument("results", type=pathlib.Path)
    p.add_argument("--reproduce-csv", type=pathlib.Path, required=True)
    p.add_argument("--system-csv", type=pathlib.Path, required=True)
    p.add_argument("--started", type=float, required=True, help="epoch s at which run.sh started")
    p.add_argument("--load-before", default="?")
    args = p.parse_args()
    r = args.results
    before = {k: f["value"] for k, f in json.loads(BASELINE.read_text())["figures"].items()}

    # --- 2. closed loop: native vs numpy -------------------------------------------------------
    native_runs = [load_json(f) for f in sorted(r.glob("native_*.json"))]
    numpy_runs = [load_json(f) for f in sorted(r.glob("numpy_*.json"))]
    native_s = [t for run in native_runs for t in run["loop_s"]]
    numpy_s = [t for run in numpy_runs for t in run["loop_s"]]
    steps = native_runs[0]["steps"]
    duration_s = native_runs[0]["duration_s"]
    numpy_duration_s = numpy_runs[0]["duration_s"]
    numpy_steps = numpy_runs[0]["steps"]
    native_med = median(native_s)
    # The numpy loop is timed over numpy_duration_s; scaled per control period if shorter.
    numpy_med = median(numpy_s) * steps / numpy_steps
    # One ratio per round (a numpy run and the native runs right after it): on a shared machine
    # their spread shows how much of the median ratio is the machine.
    round_ratios = [median(n["loop_s"]) * steps / numpy_steps / median(c["loop_s"])
                    for n, c in zip(numpy_runs, native_runs)]
    # The target's ratio: the median round, less at the mercy of one slow minute than the
    # ratio of the two medians (taken from runs minutes apart).
    numpy_ratio = median(round_ratios)

    trajectory = np.load(r / "numpy_trajectory.npy")
    ours = np.loadtxt(args.reproduce_csv, delimiter=",", skiprows=1, usecols=(0, 1, 2, 3, 4, 5),
                      max_rows=trajectory.shape[0])
    first_second = ours[:, 0] <= 1.0 + 1e-12
    dq = np.abs(ours[:, 1:6] - trajectory[: ours.shape[0]])
    dq_1s = float(dq[first_second].max())
    dq_all = float(dq.max())
    numpy_ok = dq_1s <= NUMPY_TOL_RAD

    # --- 3. plant step: ours vs MuJoCo ---------------------------------------------------------
    mj = load_json(r / "mujoco.json")
    mj_step_us = median(mj["mj_step_us"])
    rollout_us = median(mj["rollout_us"]) if mj.get("rollout_us") else None
    core = criterion(r / "criterion_core.txt")
    rigid = criterion(r / "criterion_rigid.txt")
    rapier = criterion(r / "criterion_rapier.txt")
    abi = criterion(r / "criterion_abi.txt")
    rapier1_us = pick(rapier, "rapier_iters_1", "rapier bench") / 1e3
    rapier4_us = pick(rapier, "rapier_iters_4", "rapier bench") / 1e3
    rigid_rk4_us = pick(rigid, "rk4_plant_step_1ms", "rigid bench") / 1e3
    paper_rk4_us = pick(core, "plant step (1 RK4 step", "core bench") / 1e3
    controller_us = pick(core, "controller + observer step", "core bench") / 1e3
    abi_us = pick(abi, "FMU control step via C ABI", "abi bench") / 1e3
    # The abi bench's own native twin: the same work (the internal reference's sample, evaluate,
    # advance) without the C calls, unlike the core bench's controller step (no reference sample).
    abi_native_us = pick(abi, "the same step natively", "abi bench") / 1e3
    native_bench_s = pick(core, "no recording/T = 1.25e-4", "core bench") / 1e9
    mj_ok = mj["M_rel_err_max"] <= MUJOCO_M_TOL

    # --- 4. FMU host vs native -----------------------------------------------------------------
    fmpy_runs = [load_json(f) for f in sorted(r.glob("fmpy_*.json"))]
    fmpy_s = [t for run in fmpy_runs for t in run["loop_s"]]
    fmpy_med = median(fmpy_s)
    system_s = [float(f.read_text()) for f in sorted(r.glob("system_run_*.txt"))]
    system_med = median(system_s)
    q_native = np.array(native_runs[-1]["q_final_rad"])
    q_fmpy = np.array(fmpy_runs[-1]["q_final_rad"])
    dq_fmpy = float(np.abs(q_fmpy - q_native).max())
    with open(args.system_csv) as f:
        header = f.readline().strip().split(",")
        last, system_rows = None, 0
        for line in f:
            last, system_rows = line, system_rows + 1
    row = dict(zip(header, (float(x) for x in last.strip().split(","))))
    q_system = np.array([row[f"plant.q[{i}]"] for i in range(1, 6)])
    dq_system = float(np.abs(q_system - q_native).max())
    fmpy_ok = dq_fmpy <= FMPY_TOL_RAD and dq_system <= FMPY_TOL_RAD

    # --- 5. Monte Carlo ------------------------------------------------------------------------
    mc2 = load_json(r / "mc_threads_2.json")
    mc1 = load_json(r / "mc_threads_1.json")
    camp = load_json(r / "campaign.json")
    clock = load_json(r / "clock.json") if (r / "clock.json").exists() else None
    counts = callgrind(r)

    # --- the table: (measurement, before, now, ratio, target, verdict) ---------------------------
    def loop(seconds):
        return f"{seconds * 1e3:.1f} ms", f"{duration_s / seconds:.0f}× real time"

    def loop_ok(seconds):
        return seconds * 1e3 <= LOOP_MS and duration_s / seconds >= REAL_TIME_FACTOR

    loop_target = f"≤ {LOOP_MS:g} ms, ≥ {REAL_TIME_FACTOR:g}× real time"
    rapier_target = f"≤ {RAPIER_OVER_MUJOCO:g}× MuJoCo (earlier issue)"
    if counts is None:
        count_cells = ("not run (no valgrind)", "", f"≤ {INSTRUCTIONS_PER_PERIOD:,}", "")
    else:
        count_cells = (f"{counts[1]:,.0f}", "", f"≤ {INSTRUCTIONS_PER_PERIOD:,}",
                       verdict(counts[1] <= INSTRUCTIONS_PER_PERIOD))
    rows = [
        ("4.1 loop, instructions per control period (callgrind, `bash bench/instructions.sh`)",
         f"{before['instructions_per_period']:,.0f}", *count_cells),
        ("controller + observer step, native (criterion)", f"{before['controller_step']:.3f} µs",
         f"{controller_us:.3f} µs", "", f"≤ {CONTROLLER_STEP_US} µs",
         verdict(controller_us <= CONTROLLER_STEP_US)),
        ("controller step through the C ABI: set 10, get 5, fmi2DoStep (criterion)",
         f"{before['abi_step']:.3f} µs", f"{abi_us:.3f} µs",
         f"{abi_us / abi_native_us:.2f}× the same step natively ({abi_native_us:.3f} µs)",
         f"≤ {ABI_STEP_US} µs",
         verdict(abi_us <= ABI_STEP_US)),
        (f"4.1 closed loop, {duration_s:g} s, {steps} periods, native (paper plant)",
         ", ".join(loop(before["native_loop_median"] / 1e3)), *loop(native_med), loop_target,
         verdict(loop_ok(native_med))),
        ("the same, criterion (`core` bench, bench profile: thin LTO, 1 codegen unit)",
         ", ".join(loop(before["criterion_loop"] / 1e3)), *loop(native_bench_s), loop_target,
         verdict(loop_ok(native_bench_s))),
        (f"4.1 closed loop, numpy ({numpy_duration_s:g} s timed"
         + (", scaled to 10 s" if numpy_steps != steps else "") + ")",
         f"{median(before['numpy_round_ratios']):.0f}× native ("
         f"{before['numpy_loop_median'] / (before['native_loop_median'] / 1e3):.0f}× by the medians)",
         f"{numpy_med:.2f} s",
         f"{numpy_ratio:.0f}× native ({numpy_med / native_med:.0f}× by the medians)",
         f"native ≥ {NUMPY_RATIO:.0f}× faster, median of the rounds",
         verdict(numpy_ratio >= NUMPY_RATIO)),
        (f"campaign throughput-10k: {camp['runs']:,} runs of 10 s at 1 kHz, {camp['threads']} "
         "threads (`bash bench/campaign.sh`, one run)", f"{before['campaign_wall']:g} s",
         f"{camp['wall_s']:.1f} s", f"{camp['runs_per_s']:.0f} runs/s", f"< {CAMPAIGN_S:g} s",
         verdict(camp["wall_s"] < CAMPAIGN_S)),
        ("plant step 1 ms: MuJoCo 4 Euler, mj_step(nstep) C loop", "", f"{mj_step_us:.2f} µs",
         "1×", "", ""),
    ]
    if rollout_us is not None:
        rows.append(("plant step 1 ms: MuJoCo 4 Euler, mujoco.rollout", "", f"{rollout_us:.2f} µs",
                     f"{rollout_us / mj_step_us:.2f}× mj_step", "", ""))
    rows += [
        ("plant step 1 ms: Rapier f64, 1 solver iteration", "", f"{rapier1_us:.2f} µs",
         f"{rapier1_us / mj_step_us:.2f}× MuJoCo", rapier_target,
         verdict(rapier1_us <= RAPIER_OVER_MUJOCO * mj_step_us)),
        ("plant step 1 ms: Rapier f64, 4 iterations (reproduce's default)", "",
         f"{rapier4_us:.2f} µs", f"{rapier4_us / mj_step_us:.2f}× MuJoCo", rapier_target,
         verdict(rapier4_us <= RAPIER_OVER_MUJOCO * mj_step_us)),
        ("plant step 1 ms: rigid-body model, 1 RK4 step", "", f"{rigid_rk4_us:.2f} µs",
         f"{rigid_rk4_us / mj_step_us:.2f}× MuJoCo", "", ""),
        ("plant step: paper closed form, 1 RK4 step with τ_d, τ_h", "", f"{paper_rk4_us:.3f} µs",
         f"{paper_rk4_us / mj_step_us:.2f}× MuJoCo", "", ""),
        ("4.1, 10 s: controller FMU + paper plant FMU in fmpy (Python loop)", "",
         f"{fmpy_med:.2f} s", f"{fmpy_med / native_med:.1f}× native", "", ""),
        (f"4.1, 10 s: `exofmu system run closed_loop.ssp` (process wall, incl. {system_rows}-row "
         "CSV)", "", f"{system_med:.2f} s", f"{system_med / native_med:.1f}× native", "", ""),
        ("4.1, 10 s: native loop (as above)", "", f"{native_med:.3f} s", "1×", "", ""),
        (f"Monte Carlo, {mc2['duration_s']:g}-s runs of 4.1, perturbed q(0), 2 threads", "",
         f"{mc2['runs_per_s']:.1f} runs/s",
         f"{mc2['runs_per_s'] / mc1['runs_per_s']:.2f}× 1 thread ({mc1['runs_per_s']:.1f} runs/s)",
         "", ""),
    ]
    checks = [
        (f"numpy loop vs `exofmu reproduce` q(t), t ≤ 1 s (tol {NUMPY_TOL_RAD:g} rad)",
         f"max |Δq| = {dq_1s:.2e} rad (over {numpy_duration_s:g} s: {dq_all:.2e})",
         verdict(numpy_ok)),
        (f"MuJoCo M(q) vs Pinocchio golden, {mj['states']} states (tol {MUJOCO_M_TOL:g} rel.)",
         f"max |ΔM| / max |M| = {mj['M_rel_err_max']:.2e}", verdict(mj_ok)),
        (f"fmpy q(10 s) vs native (tol {FMPY_TOL_RAD:g} rad)", f"max |Δq| = {dq_fmpy:.2e} rad",
         verdict(dq_fmpy <= FMPY_TOL_RAD)),
        (f"`exofmu system run` q(10 s) vs native (tol {FMPY_TOL_RAD:g} rad)",
         f"max |Δq| = {dq_system:.2e} rad", verdict(dq_system <= FMPY_TOL_RAD)),
    ]
    mc_failed = mc1["failed"] + mc2["failed"]

    def table(header, body):
        lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        lines += ["| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |"
                  for row in body]
        return "\n".join(lines)

    columns = ["measurement", "before (at filing)", "now (median)", "ratio", "target", "verdict"]
    perf_table = table(columns, rows)
    check_table = table(["equivalence check", "measured", "verdict"], checks)
    if counts is None:
        count_section = "valgrind was not installed: no instruction counts."
    else:
        periods, total, count_rows = counts
        count_section = (
            f"callgrind (`valgrind --tool=callgrind`), release build, `time_loop loop --runs 1 "
            f"--duration 1` and `--duration 2` of 4.1: the difference of the two runs, "
            f"{periods} periods, is **{total:,.0f} instructions per control period** (setup "
            f"cancelled out). Unlike the times above, these counts do not depend on other jobs on "
            f"the machine. By source file (self cost, inlined code counted where it was written; "
            f"the same difference):\n\n"
            + table(["source", "instructions per period"],
                    [(label, f"{n:,.0f}") for label, n in count_rows]))

    print(perf_table)
    print()
    print(check_table)

    m = machine()
    elapsed_s = time.time() - args.started
    today = datetime.date.today().isoformat()
    commit = subprocess.run(["git", "describe", "--always", "--dirty", "--abbrev=12"], cwd=ROOT,
                            capture_output=True, text=True, check=False).stdout.strip() or "unknown"
    fmpy_version = importlib.metadata.version("fmpy")
    # What the real-time target leaves per period, against the plant's RK4 step alone.
    period_s = f"{duration_s / steps:.2e} s".replace("e-0", "e-")
    budget_ns = min(LOOP_MS / 1e3, duration_s / REAL_TIME_FACTOR) / steps * 1e9
    plant_ns = paper_rk4_us * 1e3
    budget_text = (
        f"The real-time target (≤ {LOOP_MS:g} ms for the {duration_s:g} s, ≥ {REAL_TIME_FACTOR:g}×\n"
        f"  real time) leaves {budget_ns:.0f} ns per period at T = {period_s}; one RK4 step of the\n"
        f"  closed-form plant alone (four forward-dynamics solves) measures {plant_ns:.0f} ns in the\n"
        "  `plant step` row above, "
        + ("more than that, so the target cannot be met with RK4 at the\n  default step, however "
           "the controller is tuned." if plant_ns >= budget_ns else
           f"{100 * plant_ns / budget_ns:.0f} % of it: the controller and the loop have the\n"
           f"  other {budget_ns - plant_ns:.0f} ns."))
    # The machine's throughput on this loop: cycles and instructions per period, and what the
    # targets would need at the instructions per cycle measured here.
    if clock is None or counts is None:
        throughput_text = "(No clock rate or no instruction count in this run: no cycles per period.)"
    else:
        hz = clock["clock_ghz"] * 1e9
        cycles = native_med / steps * hz
        ipc = counts[1] / cycles
        budget_cycles = budget_ns * 1e-9 * hz
        throughput_text = (
            f"At the measured clock rate ({clock['clock_ghz']:.2f} GHz: a chain of dependent adds, "
            f"`bench/clock.c`),\n  the native loop's {native_med / steps * 1e9:.0f} ns per period "
            f"are {cycles:,.0f} cycles for {counts[1]:,.0f} instructions: {ipc:.2f}\n"
            f"  instructions per cycle. At that rate the {budget_ns:.0f}-ns budget of the real-time "
            f"target is {budget_cycles:,.0f} cycles,\n  room for {budget_cycles * ipc:,.0f} "
            f"instructions per period, and {INSTRUCTIONS_PER_PERIOD:,} instructions would take "
            f"{INSTRUCTIONS_PER_PERIOD / ipc / hz * steps * 1e3:.0f} ms\n  for the {duration_s:g} s.")
    spread = lambda xs, scale=1.0, unit="": f"{min(xs) * scale:.3g}–{max(xs) * scale:.3g}{unit}"  # noqa: E731
    doc = f"""# Performance

Written by `bash bench/run.sh` (the harness in `bench/`; not part of `bash tests/run_all.sh`).
The "now" figures are medians (the instruction count and the campaign's wall time are one run
each); ratios are that median over the reference's. The targets are issue 23's (the Rapier rows':
an earlier issue's); "before" is issue 23's figure at filing, from `docs/performance/baseline.json`,
which names each one's source. These are measurements of one day on one machine (below), not
results the test command reproduces; the raw measurements are in `docs/performance/bench.json`.

- Machine: {m['model']}, {m['cpus']} CPUs ({m['sockets']} socket(s) × {m['cores_per_socket']}
  core(s) × {m['threads_per_core']} thread(s)); load average before the run: {args.load_before}.
- Date: {today}, commit `{commit}`. Command: `bash bench/run.sh`, which took {elapsed_s / 60:.1f} min
  (including the builds it needed).
- Rust: `rustc` release profile for the loop timings (`time_loop` example, `exofmu`), bench profile
  (thin LTO, 1 codegen unit) for the criterion figures. Python {platform.python_version()},
  numpy {np.__version__}, MuJoCo {mj['mujoco_version']}, fmpy {fmpy_version} (pins: `bench/requirements.txt`).

{perf_table}

{check_table}

## Instruction counts

{count_section}

## What was measured

- **Closed loop vs numpy.** Scenario 4.1 (`models/scenarios/4.1-fixed-time-tracking.toml`: paper
  plant and controller, T = 1.25e-4 s, 1 RK4 step per period, τ_d and τ_h in the plant).
  Ours: `crates/exo_sim/examples/time_loop.rs loop`, which times `run_closed_loop_with` with a
  counting sink (no recording, setup outside the clock): {len(native_s)} runs
  ({spread(native_s, 1e3, ' ms')}). numpy: `bench/numpy_loop.py`, the same model, FTDO, NTSMC
  and RK4 plant written with per-joint numpy arrays in a per-period Python loop (it stores q each
  period into a preallocated array): {len(numpy_s)} runs of {numpy_duration_s:g} s
  ({spread(numpy_s, 1, ' s')}), alternating with the native runs ({len(native_runs[0]['loop_s'])} native runs per numpy run).
  The ratio round by round (one numpy run over the median of the native runs after it):
  {', '.join(f'{x:.0f}×' for x in round_ratios)}; their median, {numpy_ratio:.0f}×, is the one the
  target is checked on. The spread is the machine's: on a shared VM the same binary's time moves
  by tens of percent from one minute to the next.
  The numpy trajectory equals `exofmu reproduce`'s to the last bits only because the reference
  is computed as `reference.rs` does (sin/cos of ωt, then a rotation per joint): the observer
  starts on s_o = 0, where v_o ∝ s_o/‖s_o‖^½ turns a 1e-16 difference in ẋ_d into 1e-8, and a
  first draft with `np.sin(ωt + iφ)` differed by 1.6e-6 rad within the first second.
- **Plant step vs MuJoCo.** `bench/mujoco_arm.py` writes the MJCF (`target/bench/arm.xml`) from
  `models/arms/puma560-5dof-paper.toml` + URDF (joint 1 axis −z, armature, link6 welded as a
  jointless child of link5, Euler, dt = 1 ms, contacts off, damping 0) and checks its M against
  Pinocchio's. MuJoCo is timed through `mj_step(m, d, nstep=1000)` chunks (reset every 1000 steps,
  as the Rapier bench does) from q = 0.1..0.5, q̇ = (0.3, −0.2, 0.1, 0.05, 0.4) under the gravity-
  holding torque; {len(mj['mj_step_us'])} repeats of {spread(mj['mj_step_us'], 1, ' µs')}. Ours:
  criterion, `cargo bench -p exo_rapier --bench rapier` (Rapier at 1 and 4 substeps, same start and
  torque, 1 ms), `-p exo_rigid --bench rigid` (`rk4_plant_step_1ms`, rigid-body model, no loads),
  `-p exo_sim --bench core` (`plant step`, paper closed form with τ_d and τ_h, one RK4 step; its
  cost does not depend on the step size). MuJoCo's Euler step is one force evaluation, RK4 four.
- **FMU host vs native.** `bench/fmpy_loop.py`: the controller FMU (`target/fmu/exo_controller.fmu`,
  internal reference) and the paper plant FMU (`target/fmu/exo_plant_paper.fmu`) as two fmpy
  `FMU2Slave`s in a Python loop, in the native order (get q, q̇ from the plant, set them into the
  controller, get τ, set τ into the plant, doStep both); the stepping loop is timed. Our importer:
  `target/release/exofmu system run target/system/closed_loop.ssp` (written by
  `exofmu system export --out target/system --stop-time 10`), timed as a whole process, so its
  figure includes unzipping, loading and writing the 80001-row CSV of every output.
- **Monte Carlo.** `time_loop mc`: {mc2['runs']} runs of {mc2['duration_s']:g} s of 4.1, each from
  q(0) + U(±0.05 rad) per joint (splitmix64, seed 1), over 2 threads (`std::thread::scope`), and the
  same runs on 1 thread; the wall time includes building each run's setup. Failed runs:
  {mc_failed}.
- **Campaign.** `bash bench/campaign.sh`:
  `exofmu sweep run models/campaigns/throughput-10k.toml --threads {camp['threads']}` ({camp['runs']:,} runs of 4.1
  over 10 s each at the 1 kHz control rate, no early stop), timed as a whole process, so its
  figure includes loading the campaign and writing `runs.csv` and the summary.

## Notes

- The targets are issue 23's. Instructions per control period (the callgrind method above,
  release build), pass by pass:

  | commit | change | instructions per period |
  |---|---|---|
  | 563cf04 | before any tuning (whole run / 8000) | 14,748 |
  | da3d600 | sparse Cholesky solve in the plant, Newton odd roots, RK4 stage-1 and load caches, sqrt in the FTDO | 11,109 |
  | 46afc8a | Table 1's exponents as compile-time constants, torque parts on demand, one finiteness test | 9,189 |
  | e85b4eb | reference phase rotation precomputed; RK4 stages 2-4 rotate stage 1's sines and cosines; `libm::sincos` | 8,226 |
  | 1627bc2 | the sliding law in phases across the joints, and before the model (for wall time; same bits) | 8,078 |
  | 10f43cd | `libm::sin` in the law's φ (the same on every host; glibc's depends on the processor) | 8,017 |
  | 5483e2e | the same loop after later changes (the library generic over N among them), measured again | 8,355 |
  | 14a1692 | the sliding law in SIMD lanes, AVX2 chosen at run time (`EXO_SIMD=baseline`: 7,940) | 7,455 |
  | 4e0bb07 | merged with per-joint loads (issue 26: `[reference]`, `[disturbance]`, `[interaction]` one number or N; the load's form matched per evaluation) | 7,584 |
  | 2a929fa | the plant: the human's intent sampled without ẍ_d, its caches read where they are stored (no `memcpy` of the load, no anchor move) | 7,437 |
  | 16b41bf | the plant's RK4 substeps in an AVX2 copy chosen at run time (`EXO_SIMD=baseline`: 7,650) | 6,577 |
  | 37f5513 | the plant's Cholesky pivot test as two float compares (`EXO_SIMD=baseline`: 7,244) | 6,199 |
  | bc96c2d | the controller's `evaluate` in the AVX2 copy (nominal model, Cholesky, observer output); the plant's two load times in one 4-lane `sincos` with libm's bits (`exo_model::lane_trig`) | 5,913 |
  | ede1837 | the paired loads built by an inlined function (a closure had stayed a call outside the AVX2 copy) | 5,777 |
  | 7a2635c | `Plant::acceleration` (the recorded d, reused as the next step's first stage) in the AVX2 copy (`EXO_SIMD=baseline`: 7,214) | 5,769 |

  Tried and dropped: the paper arm's sparse Cholesky factor for the controller's M̂ in place of
  nalgebra's dense one (no gain: +43 per period, the returned factor costs its copies).
- SIMD across the joints (issue 23, 14a1692): each phase of the sliding law (a level of odd
  roots, the powers, the terms of eq 21) runs on a block of lanes, plain loops over `[f64; L]`
  that the compiler vectorizes (`exo_control/src/lanes.rs`), every lane the scalar operations in
  the scalar order, so the same bits (no FMA: Rust never contracts; the identity check of all
  outputs is unchanged). 8 lanes (two f64x4) in an AVX2 copy chosen at run time
  (`exo_control/src/dispatch.rs`), 6 lanes (three f64x2) in the baseline build (SSE2 on any
  x86-64, NEON on aarch64). power.rs + lanes.rs per period: 1,557 → 840 (AVX2), 1,236 (baseline);
  the controller FMU's step (`fmu/exo_controller/benches/instructions.sh`): natively 3,640 → 2,904
  (baseline 3,318), through the C ABI 4,402 → 3,684 (4,099). The root's first guess casts f64 →
  i64, which has no vector instruction before AVX-512: a per-lane shift of the mantissa does it
  exactly (−62 per period with AVX2, −115 with SSE2); an exact vector form of the other cast
  (u64 → f64) cost 10 more, so it stays scalar. Tried and dropped: 8 lanes in the baseline
  (8,323 per period), two blocks of 4 (8,831). Still scalar: φ (`libm::sin`, per joint), the
  observer (the order of its norm's sum is part of its bits) and the plant.
- The plant and the controller FMU's C ABI (issue 23, items 3 and 4; 2a929fa to 37f5513; same
  bits: the identity check of all outputs is unchanged). The human's intent in τ_h is sampled
  without ẍ_d (`SinusoidReference::sample_state`, the same bits as `sample`'s x_d and ẋ_d), and
  the plant reads its caches (first stage, anchor, end load) where they are stored and writes the
  end load into its slot: that removes three `memcpy` of a 168-byte load and the anchor's move per
  period (7,584 → 7,437). The RK4 substeps of a step then run in an AVX2 copy chosen at run time
  through exo_control's dispatch (`exo_control::run_kernel`, the same one `unsafe` call as the
  law's; no FMA, so the same bits, tested against the baseline copy): VEX's three-operand form
  needs none of SSE2's register copies in the stage's scalar chains. The stage path is
  `#[inline(always)]` down to the closed form, or the AVX2 copy would call the baseline one; one
  dispatch per step, not per stage, whose wrapper cost 34 instructions a stage (7,437 → 6,577;
  the baseline copy 7,922 → 7,650). The sparse solve's pivot test `p > 0.0 && p.is_finite()` was
  lowered by LLVM to a 22-instruction integer classification of the bits, 20 times a period;
  `p > 0.0 && p <= f64::MAX` refuses the same values (+∞ and NaN fail the second compare) in two
  compares (6,577 → 6,199; baseline 7,650 → 7,244). The RK4 stage's trigonometry was already
  shared by M, C q̇ and G (one `Trig` per stage, rotated from the anchor's) and the solve already
  skips the structural zeros. Tried and dropped: a branch-free divergence test in `check_state`
  (97 instructions a period against 79: the five-joint fold is not vectorized). Wall time, one
  session on the shared machine, builds alternated (`cargo bench -p exo_sim --bench core`):
  `plant step` 604 ns before, 466 and 470 ns after; the 10-s 4.1 loop 99.7 ms before, 83.5 and
  91.4 ms after (the `time_loop` release build: fastest of 15 runs 90.8 ms before, 80.0 ms after).
  The controller FMU's step through the C ABI (`bash fmu/exo_controller/benches/instructions.sh`):
  3,678 → 3,647 instructions, 763 → 732 over the native step. fmi_export recognises one run of
  consecutive value references in one vectorizable pass instead of its split's branch per element
  (`fmi2SetReal` of 10: 156 → 119 instructions a call; `fmi2GetReal` of 5: 106 → 112), and FMI
  3.0 finds an array's value references in O(1) from the group starts (two bisections before, and
  a Get or Set looks each reference up twice). The criterion ABI step (`cargo bench -p
  exo_controller --bench abi`, one session, builds alternated): 576 and 559 ns before, 556 and
  569 ns after: no change that the machine's spread shows. The rest of the overhead is the
  model's side of a Set and a Get (exo_controller_core's `write_reals` and `read_reals`: 295 + 121
  instructions a step, with `field_mut` 21, `output` 12 and a `memcpy` 22) and the fixed cost of
  three C calls (prologue, pointer and state checks, the status); what the export layer still
  checks per call is the call's arguments and the instance's state (FMI's call sequence).
  Where a 4.1 period's 6,199 instructions go (callgrind, by function): the controller 2,461 (the
  law's AVX2 lanes 1,228, `evaluate` 609, the nominal model's terms 341 and nalgebra's Cholesky
  132, the observer 146), the plant's RK4 step 2,241 (four stages, their loads, the RK4 sums),
  libm 894 (7 `sincos`: the reference, the intent at t + h/2 and t + h, the anchor's q2 and q3,
  the controller's q2 and q3; 7 `sin`: τ_d twice, φ five times) and the loop 603 (the
  reference's rotation, the sensor, the controller's outputs, `check_state`). Without the plant
  the rest is 3,958: the 4,000 target is not within reach of the plant's side, and the RK4 stages
  (four per period, the bits' definition) cannot be dropped.
- The pass of bc96c2d to 7a2635c (issue 23; same bits: the identity check of all outputs is
  unchanged). The controller's `evaluate` runs in the AVX2 copy as the plant's stages do (a
  `Kernel` of `exo_control::dispatch`, its model terms `#[inline(always)]`; 6,199 → 6,023). libm's
  `sincos` and `sin` have a lane form with their bits (`exo_model/src/lane_trig.rs`): every lane
  takes libm's multiple of π/2 (0, the rounding of x·2/π; the lanes where libm's thresholds pick
  another, or where it reduces a second time, take libm itself), one formula for its three
  reduction branches, both forms of its sine polynomial and the quadrant's swap by masks, tested
  bit for bit against libm at every branch edge and at 60,000 random arguments. It pays from four
  lanes: the plant's loads at t + h/2 and t + h (the intent's `sincos`, τ_d's `sin`, each at both
  times) are one 4-lane call (6,023 → 5,777 with their constructor inlined). Tried and dropped:
  the model's q2, q3 as one 2-lane call (6,443 against 6,199: every lane runs all of libm's paths),
  φ in lanes (5,777 → 5,850, baseline 7,222 → 7,629, the loop 79.4 → 80.6 ms: φ's sine is cheap
  at its small arguments and runs on the joints inside η only), one pivot test after the plant's
  sparse factor instead of one per pivot (5,777 → 5,785). Where a 4.1 period's 5,769
  instructions go now (callgrind, inclusive): the controller's `evaluate` 2,494 (the law's lanes
  1,382 with φ 267), the plant's step 2,505, the rest of the loop 770 (the reference
  sample with its `sincos`, the observer's advance, `check_state` 79, the sensor, the outputs). The controller and the
  loop alone are 3,264, so 4,000 would leave 736 for an RK4 step whose four stages (the bits'
  definition) measure about 330 each in their closed form and solve.
- The last pass is about wall time, not instructions. A root's Newton steps depend on each other
  and the roots of s wait for those of e1 and e2, so the law is a latency chain; computed one joint
  at a time, the processor overlapped little of one joint's chain with the next's. The law now
  computes each level of roots for all five joints side by side, and runs before the nominal model
  (whose Cholesky pivots are the other chain). Same bits, 1.8
  <!-- from: 100 * (1 - table("docs/performance.md", "1627bc2", 2) / table("docs/performance.md", "e85b4eb", 2)) -->
  % fewer instructions (8,226 → 8,078; the next row's 8,017 is a later change), and the criterion
  controller step went from 825 to 619 ns on this machine (same session, alternating builds; those
  two timings were not kept).
  Tried and dropped: an LDLᵀ solve in the plant (a division per pivot instead of a `sqrt` and a
  division; no measurable change, and other bits); `#[inline(always)]` on the plant's stage
  function (no measurable change). A build for x86-64-v3 (AVX2, FMA; `-C target-cpu=x86-64-v3`)
  gives the same bits and a 7 % faster loop (median of 15 runs, 110.3 → 102.6 ms); part of it is
  likely VEX's three-operand form, which removes register-to-register copies (`movapd`: 892 of the
  10,499 instructions of the compiled `evaluate`). The shipped build stays on baseline x86-64 so that the FMU loads on any x86-64
  host; runtime dispatch would be the way to get both (done for the sliding law since:
  `exo_control/src/dispatch.rs`, above).
- What remains, per period: 20 odd roots and ~50 integer powers in the sliding law
  (~1,500 instructions scalar, ~840 in the AVX2 lanes; the roots of e1, e2, s and the bracket depend on each other, so they are
  also a latency chain), four forward-dynamics evaluations in the RK4 plant and one model
  evaluation in the controller (~2,000 in exo_model, ~900 in libm for 2 + 2 `sincos` of q and
  the reference and the load's `sin`), and five 5-pivot Cholesky factorisations (a `sqrt` and a
  division per pivot, in a dependency chain). {budget_text}
  {throughput_text}
- The Rapier step: `docs/performance-rapier.md` profiles it (`bash bench/rapier_profile.sh`). The
  dense LU is 2.3 <!-- from: table("docs/performance-rapier.md", "dense LU of both", 2) -->–3.1
  <!-- from: table("docs/performance-rapier.md", "dense LU of both", 4) --> % of a step; Rapier's
  generic mass-matrix assembly (47.1 <!-- from: table("docs/performance-rapier.md", "mass matrix M and", 2) -->–62.2
  <!-- from: table("docs/performance-rapier.md", "mass matrix M and", 4) --> %) and its forward
  kinematics (18.0 <!-- from: table("docs/performance-rapier.md", "forward kinematics after each", 2) + table("docs/performance-rapier.md", "forward kinematics at step start", 2) -->
  % at 1 iteration) dominate, and our wrapper is 2.6 <!-- from: table("docs/performance-rapier.md", "exo_rapier wrapper", 2) --> %.
  The earlier issue's 2× MuJoCo target is not reachable from this side of Rapier's API.
- Per control period the native loop costs {native_med / steps * 1e9:.0f} ns (release) or
  {native_bench_s / steps * 1e9:.0f} ns (bench profile): one controller step, one RK4 plant step
  and the plant acceleration for the recorded d, which the plant reuses as the first RK4 stage:
  four forward-dynamics solves with τ_d, τ_h in all, plus the controller's model terms.
- The criterion figures come from short runs (`--warm-up-time 1 --measurement-time 3`); criterion's
  bencher output rounds to whole ns.
- Other jobs on the machine, if any, show up as spread between runs (the ranges above) and as a
  Monte Carlo scaling below 2× (here {mc2['runs_per_s'] / mc1['runs_per_s']:.2f}×).
"""
    DOC.write_text(doc)
    # The raw measurements behind the tables, so that figures quoted elsewhere can be checked
    # against them (tests/docs/check_docs.py) and a later run can be compared with this one.
    raw = {
        "date": today,
        "commit": commit,
        "command": "bash bench/run.sh",
        "machine": m,
        "load_before": args.load_before,
        "native_loop_s": native_s,
        "numpy_loop_s": numpy_s,
        "numpy_round_ratios": round_ratios,
        "numpy_max_dq_rad": {"first_second": dq_1s, "whole_run": dq_all},
        "mujoco": mj,
        "criterion_ns": {"core": core, "rigid": rigid, "rapier": rapier, "abi": abi},
        "fmpy_loop_s": fmpy_s,
        "system_run_s": system_s,
        "fmu_max_dq_rad": {"fmpy": dq_fmpy, "system": dq_system},
        "monte_carlo": {"threads_1": mc1, "threads_2": mc2},
        "clock": clock,
        "callgrind": None if counts is None else {
            "periods": counts[0], "per_period": counts[1],
            "by_source": {label: n for label, n in counts[2]}},
        "campaign": camp,
        "baseline": str(BASELINE.relative_to(ROOT)),
        "table": [dict(zip(columns, row)) for row in rows],
    }
    RAW.parent.mkdir(exist_ok=True)
    RAW.write_text(json.dumps(raw, indent=1) + "\n")
    print(f"\nwrote {DOC.relative_to(ROOT)} ({elapsed_s / 60:.1f} min since bench/run.sh started)")
    if not (numpy_ok and mj_ok and fmpy_ok):
        raise SystemExit("report: an equivalence check failed (see the table)")


if __name__ == "__main__":
    main()
