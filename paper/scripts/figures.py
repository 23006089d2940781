"""The figures REPRODUCTION.md reads off finished jobs, printed (seconds, no simulation).

    python paper/scripts/figures.py map ~/legforge-runs/paper/maps/custom_quadruped-steps-hard-seed*
    python paper/scripts/figures.py run ~/legforge-runs/paper/runs/4d_C_tau_flat-quick
    python paper/scripts/figures.py floor \
        ~/legforge-runs/paper/maps/custom_quadruped-steps-hard-seed*
    python paper/scripts/figures.py adaptation \
        ~/legforge-runs/paper/maps/custom_quadruped-steps-hard-seed* \
        ~/legforge-runs/paper/maps/custom_quadruped-steps-hard-unadapted-seed*

map: per objective the three cheapest cells of the seeds' mean map, the nominal cell, the
cell (1.4, 1.4), the seed-to-seed rank correlation (two seeds or more); then the falls per
100 scoring robots of each cell (``cells.jsonl``), the seeds' mean.
floor (two seeds or more): per objective, the seed-noise floor against the spread over
designs: the std over seeds at the nominal cell and the median over cells (percent of the
cell's mean), the spread of the mean map (percent of nominal), the optimum's improvement on
each seed, how many seeds a paired 95% interval of that size and scatter needs to exclude
zero, and how many other cells one seed cannot tell from the optimum (their mean gap to it
within the seeds' scatter of that gap: the seed shifts every cell of a map alike, so the
gap, not the cost, is what a map's ranking rests on).
adaptation (the adapted seeds' folders, then as many unadapted ones): per objective, the
unadapted mean map over the adapted one (median, range, cells where it is lower) and each
seed's cost at the nominal cell, adapted and unadapted.
run: the candidates' summed wall time, the mean per candidate of each generation, the
best so far after each generation, and the generations whose every design lies within 0.05
of the best.
"""

import json
import sys
from pathlib import Path

import numpy as np
import yaml


def ranks(x):
    return np.argsort(np.argsort(x.ravel()))


def said(v):
    """A cost as the tables write it: one decimal, or four digits for a small one (mcot)."""
    return f"{v:,.1f}" if abs(v) >= 10 else f"{v:.4g}"


def maps(folders):
    data = [json.loads((f / "costmap.json").read_text()) for f in folders]
    ax, ay = (np.asarray(a) for a in data[0]["axes"])
    iy, ix = (int(np.argmin(np.abs(a - 1.0))) for a in (ay, ax))
    for name in data[0]["objectives"]:
        costs = [np.asarray(d["costs"][name], float) for d in data]
        mean = np.mean(costs, axis=0)
        cheapest = [
            f"({ax[i % len(ax)]:.1f}, {ay[i // len(ax)]:.1f}) {said(mean.ravel()[i])}"
            for i in np.argsort(mean.ravel())[:3]
        ]
        line = f"{name}: {', '.join(cheapest)}; nominal {said(mean[iy, ix])}"
        line += f" (the cheapest {100 * (1 - mean.min() / mean[iy, ix]):.1f}% below it);"
        line += f" at (1.4, 1.4) {said(mean[-1, -1])}"
        if len(costs) > 1:
            line += f"; rank correlation {np.corrcoef(ranks(costs[0]), ranks(costs[1]))[0, 1]:.2f}"
        print(line)
    falls = []
    for f in folders:
        robots = yaml.safe_load((f / "config.yaml").read_text())["adaptation"]["num_envs"]
        count = np.zeros(len(ax) * len(ay))
        for line in (f / "cells.jsonl").read_text().splitlines():
            cell = json.loads(line)
            count[cell["cell"]] = 100 * cell["metrics"]["falls"] / robots
        falls.append(count.reshape(len(ay), len(ax)))
    print(f"falls per 100 robots (rows shank {ay.min():g} to {ay.max():g}, columns thigh):")
    print(np.round(np.mean(falls, axis=0)).astype(int))


def floor(folders):
    from scipy import stats

    data = [json.loads((f / "costmap.json").read_text()) for f in folders]
    ax, ay = (np.asarray(a) for a in data[0]["axes"])
    iy, ix = (int(np.argmin(np.abs(a - 1.0))) for a in (ay, ax))
    for name in data[0]["objectives"]:
        costs = np.array([d["costs"][name] for d in data], float)  # (seeds, ny, nx)
        mean, std = costs.mean(axis=0), costs.std(axis=0, ddof=1)
        best = np.unravel_index(np.argmin(mean), mean.shape)
        gain = 100 * (costs[:, iy, ix] - costs[:, best[0], best[1]]) / costs[:, iy, ix]
        need = next(
            (n for n in range(2, 65)
             if stats.t.ppf(0.975, n - 1) * gain.std(ddof=1) / np.sqrt(n) < abs(gain.mean())),
            None,
        )  # fmt: skip
        floor_ = np.median(std / mean)
        gap = costs - costs[:, best[0], best[1]][:, None, None]  # each cell against the optimum
        within = int(np.sum(gap.mean(axis=0) <= gap.std(axis=0, ddof=1))) - 1
        print(
            f"{name}: seed std {100 * std[iy, ix] / mean[iy, ix]:.1f}% of nominal, median "
            f"{100 * floor_:.1f}% over cells; spread {100 * np.ptp(mean) / mean[iy, ix]:.0f}% "
            f"of nominal; optimum's gain per seed {', '.join(f'{g:.1f}%' for g in gain)}; "
            f"seeds for an interval excluding 0: {need or 'over 64'}; "
            f"cells not separable from the optimum by one seed: {within}"
        )


def adaptation(folders):
    half = len(folders) // 2
    adapted, bare = (
        [json.loads((f / "costmap.json").read_text()) for f in part]
        for part in (folders[:half], folders[half:])
    )
    ax, ay = (np.asarray(a) for a in adapted[0]["axes"])
    iy, ix = (int(np.argmin(np.abs(a - 1.0))) for a in (ay, ax))
    for name in adapted[0]["objectives"]:
        a, u = (np.array([d["costs"][name] for d in ds], float) for ds in (adapted, bare))
        ratio = u.mean(axis=0) / a.mean(axis=0)
        print(
            f"{name}: unadapted / adapted median {np.median(ratio):.3f} "
            f"({ratio.min():.3f} to {ratio.max():.3f}), lower at {int((ratio < 1).sum())} of "
            f"{ratio.size} cells; nominal per seed adapted "
            f"{', '.join(f'{c:,.1f}' for c in a[:, iy, ix])}, unadapted "
            f"{', '.join(f'{c:,.1f}' for c in u[:, iy, ix])}"
        )


def run(folder):
    lines = [json.loads(x) for x in (folder / "evaluations.jsonl").read_text().splitlines()]
    print(f"candidates' wall time: {sum(e['wall_s'] for e in lines) / 60:.0f} min")
    best = None
    for g in sorted({e["generation"] for e in lines}):
        gen = [e for e in lines if e["generation"] == g]
        top = min(gen, key=lambda e: e["cost"])
        best = top if best is None or top["cost"] < best["cost"] else best
        design = ", ".join(f"{v:.3g}" for v in best["design"])
        mean_s = np.mean([e["wall_s"] for e in gen])
        cost = best["cost"]  # C_v is about 20, C_tau about a million
        shown = f"{cost:,.0f}" if cost >= 1000 else f"{cost:.4g}"
        said = f"best so far ({design}) {shown}"
        print(f"generation {g}: {mean_s:.1f} s per candidate; {said}")
    final = np.asarray(min(lines, key=lambda e: e["cost"])["design"])
    near = [
        g
        for g in sorted({e["generation"] for e in lines})
        if all(
            np.linalg.norm(np.asarray(e["design"]) - final) < 0.05
            for e in lines
            if e["generation"] == g
        )
    ]
    print(f"generations whose every design lies within 0.05 of the best: {near}")


if __name__ == "__main__":
    kind, *paths = sys.argv[1:]
    if kind == "run":
        run(Path(paths[0]))
    else:
        {"map": maps, "floor": floor, "adaptation": adaptation}[kind]([Path(p) for p in paths])
