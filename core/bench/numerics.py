"""``legforge bench numerics``: what the pinned numeric path costs in speed, and what the
other paths change in the costs.

Kernels are chosen once per process (legforge.numerics), so each path is measured in its
own process (``python -m legforge.bench.numerics``: one ``bench_optimize``), the paths
interleaved repeat by repeat so that machine noise falls on all of them alike; the figure
is each path's median.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

from legforge.api.errors import UserError
from legforge.numerics import KERNELS_VARIABLE, pin

# name -> (LEGFORGE_KERNELS, adaptation precision, variables set for that path alone)
PATHS = {
    "pinned fp32": ("pinned", "fp32", {}),
    "pinned fp32 spinning": ("pinned", "fp32", {"OMP_WAIT_POLICY": "ACTIVE"}),
    "native fp32 1 thread": ("native", "fp32", {"OMP_NUM_THREADS": "1"}),
    "native fp32": ("native", "fp32", {}),
    "native bf16": ("native", "bf16", {}),
}


def _one(
    file: Path, policy: str | None, population: int, kernels: str, precision: str, extra: dict
) -> dict:
    job = {"file": str(file), "policy": policy, "population": population, "precision": precision}
    cmd = [sys.executable, "-m", "legforge.bench.numerics", json.dumps(job)]
    env = {k: v for k, v in os.environ.items() if k not in pin()["set_here"]}  # not ours
    env[KERNELS_VARIABLE] = kernels
    env.update(extra)
    done = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if done.returncode != 0:
        raise UserError(
            f"bench numerics: the {kernels} {precision} path on {file} failed: "
            f"{done.stderr.strip()}"
        )
    return json.loads(done.stdout)


def _measure(job: dict) -> dict:
    """One path's measurement in this process: one generation of ``bench_optimize``."""
    from legforge.bench.speed import bench_optimize
    from legforge.config.loader import load_experiment

    exp = load_experiment(Path(job["file"]))
    variants = [{"batched": exp.adaptation.batched, "precision": job["precision"]}]
    return bench_optimize(exp, job["policy"], job["population"], 30, None, variants)


def bench_numerics(
    file: Path,
    policy: str | None = None,
    population: int = 8,
    repeats: int = 3,
    paths: tuple[str, ...] = ("pinned fp32", "native fp32", "native bf16"),
    progress=None,
) -> dict:
    """Per path: median seconds per candidate over ``repeats`` processes, its speed
    relative to the first path, whether its repeats gave the same costs to the last digit,
    and its largest relative cost change against the first path (same designs, seed)."""
    unknown = [p for p in paths if p not in PATHS]
    if unknown:
        raise UserError(f"bench numerics: unknown path {unknown[0]!r}; valid: {', '.join(PATHS)}.")
    runs: dict[str, list[dict]] = {p: [] for p in paths}
    for r in range(repeats):
        for p in paths:
            runs[p].append(_one(file, policy, population, *PATHS[p]))
            if progress:
                progress(r + 1, p, runs[p][-1])
    first = runs[paths[0]][0]["costs"]
    rows = []
    for p in paths:
        per = statistics.median(x["per_candidate_s"] for x in runs[p])
        costs = runs[p][0]["costs"]
        rows.append(
            {
                "path": p,
                "per_candidate_s": per,
                "update_s": statistics.median(
                    x["per_candidate_split_s"]["update"] for x in runs[p]
                ),
                "repeatable": all(x["costs"] == costs for x in runs[p]),
                "cost_change_vs_first": max(
                    abs(c - c0) / max(abs(c0), 1e-12) for c, c0 in zip(costs, first, strict=True)
                ),
                "costs": costs,
            }
        )
    for row in rows:
        row["speed_vs_first"] = rows[0]["per_candidate_s"] / row["per_candidate_s"]
    return {"file": str(file), "population": population, "repeats": repeats, "paths": rows}


if __name__ == "__main__":  # one path, in its own process (``_one``)
    try:
        print(json.dumps(_measure(json.loads(sys.argv[1]))))
    except UserError as exc:
        sys.exit(str(exc))
