#!/usr/bin/env python3
"""A campaign on a local Ray cluster: each shard k/N is a Ray task that runs
`exofmu sweep run CAMPAIGN --shard k/N --resume --threads C` in a subprocess, then the driver
merges the shards with `exofmu sweep merge`.

    ray_driver.py --exofmu PATH --campaign FILE --shards N --out DIR [--cpus 2] [--timeout-s 600]

Ray starts inside the driver (ray.init(num_cpus=...), on 127.0.0.1, no dashboard) and stops with
it. A task whose worker dies is retried by Ray (max_retries), and --resume makes the retry go on
from the shard's .partial file; a shard that exofmu refuses or fails is an error, not retried.
On a real Ray cluster, pass --address (ray.init(address=...)) and an --out that every node mounts.
"""
import argparse
import subprocess
import sys
import time
from pathlib import Path

import ray


@ray.remote(max_retries=2)
def run_shard(exofmu: str, campaign: str, k: int, n: int, out: str, threads: int) -> dict:
    t0 = time.monotonic()
    cmd = [exofmu, "sweep", "run", campaign, "--out", out, "--shard", f"{k}/{n}",
           "--resume", "--threads", str(threads)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        # A refusal or a failed run: an application error, which Ray does not retry.
        raise RuntimeError(f"shard {k}/{n}: exit {p.returncode}: {p.stderr.strip()}")
    return {"shard": k, "wall_s": time.monotonic() - t0, "host": ray.util.get_node_ip_address()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--exofmu", required=True)
    ap.add_argument("--campaign", required=True)
    ap.add_argument("--shards", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--cpus", type=int, default=2, help="CPUs of the local Ray (ray.init num_cpus)")
    ap.add_argument("--cpus-per-task", type=int, default=1)
    ap.add_argument("--address", help="an existing Ray cluster instead of a local one")
    ap.add_argument("--timeout-s", type=float, default=600.0)
    a = ap.parse_args()
    if a.shards < 1:
        sys.exit(f"--shards {a.shards}: must be ≥ 1")
    out = Path(a.out).resolve()
    shard_dir = out / "shards"
    shard_dir.mkdir(parents=True, exist_ok=True)

    t0 = time.monotonic()
    if a.address:
        ray.init(address=a.address, include_dashboard=False, log_to_driver=False)
    else:
        ray.init(num_cpus=a.cpus, include_dashboard=False, log_to_driver=False,
                 _node_ip_address="127.0.0.1")
    t_up = time.monotonic() - t0
    try:
        task = run_shard.options(num_cpus=a.cpus_per_task)
        refs = [task.remote(a.exofmu, a.campaign, k, a.shards, str(shard_dir), a.cpus_per_task)
                for k in range(1, a.shards + 1)]
        results = ray.get(refs, timeout=a.timeout_s)
    finally:
        ray.shutdown()
    t_shards = time.monotonic() - t0 - t_up
    files = [str(shard_dir / f"shard-{k}-of-{a.shards}.csv") for k in range(1, a.shards + 1)]
    t1 = time.monotonic()
    p = subprocess.run([a.exofmu, "sweep", "merge", a.campaign, *files, "--out", str(out), "--force"],
                       stdout=subprocess.DEVNULL)
    if p.returncode != 0:
        return p.returncode
    t_merge = time.monotonic() - t1
    slowest = max(results, key=lambda r: r["wall_s"])
    print(f"ray: up in {t_up:.1f} s; {a.shards} shard tasks in {t_shards:.1f} s "
          f"(slowest: shard {slowest['shard']}, {slowest['wall_s']:.1f} s); merge {t_merge:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
