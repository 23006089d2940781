"""The verdict of an optimisation: is the best design better than the nominal one?

The optimiser scores every candidate on one seed (common random numbers), so its best cost
is the best of many draws on that seed's commands and terrain, and biased low. The verdict
scores the best design, the nominal design and the next-best distinct designs again on
``evaluation.verify_seeds`` fresh seeds, none of which the optimiser used, and reports the
improvement over nominal with a 95% Student-t interval paired by seed (each seed's
commands, terrain and resets shared by every design), and each runner-up's difference from
the best the same way. Where an interval includes zero, the improvement (or the winner's
lead) is not established.
"""

from __future__ import annotations

import numpy as np

from legforge.api import to_unit
from legforge.design.generation import WORST_COST, walks_summary

SEED_OFFSET = 10_000  # verification seeds: seed + 10_000 + 2k (a scoring uses seed and seed + 1)
DISTINCT = 0.1  # a runner-up lies at least this far from the best in some coordinate of the
#                 box scaled to [-1, 1], and from every other runner-up


def verify_seeds(seed: int, count: int) -> list[int]:
    """Seeds no optimisation of ``seed`` uses (it scores on ``seed`` and ``seed + 1``)."""
    return [seed + SEED_OFFSET + 2 * k for k in range(count)]


def design_label(values: list[float]) -> str:
    """A design as ``legforge verify`` names its folders and files: ``0.7-0.9``."""
    return "-".join(f"{v:g}" for v in values)


def pair_file(objective: str, design: list[float], against: list[float]) -> str:
    """Where ``legforge verify RUN --design ... --against ...`` keeps a pair's result."""
    return f"verify-{objective}-{design_label(design)}-against-{design_label(against)}.json"


def runners_up(history: list[dict], best: list[float], low, high, count: int) -> list[list]:
    """The ``count`` cheapest scored designs, each distinct from the best and each other."""
    low, high = np.asarray(low, float), np.asarray(high, float)

    def unit(d):
        return to_unit(np.asarray(d, float), low, high)

    chosen: list[list] = []
    for r in sorted(history, key=lambda r: r["cost"]):
        if len(chosen) == count:
            break
        if r["cost"] >= WORST_COST or not r.get("feasible", True):
            continue
        if all(np.max(np.abs(unit(r["design"]) - unit(d))) >= DISTINCT for d in [best, *chosen]):
            chosen.append(list(r["design"]))
    return chosen


def interval(values: np.ndarray) -> tuple[float, float, float]:
    """Mean and 95% Student-t interval of per-seed values (NaN bounds for one seed)."""
    mean = float(np.mean(values))
    if len(values) < 2:
        return mean, float("nan"), float("nan")
    from scipy import stats  # slow to import: only where an interval is computed

    half = float(
        stats.t.ppf(0.975, len(values) - 1) * np.std(values, ddof=1) / np.sqrt(len(values))
    )
    return mean, mean - half, mean + half


def verdict(
    score, best, nominal, others: list[list], seeds: list[int], max_fall_rate: float = 1.0
) -> dict:
    """``score(designs, seed)`` on each seed: each design's result (``cost`` and ``metrics``
    with its falls, as a generation's evaluator gives) or its cost alone; the paired
    comparisons. The fall gate: where the best or the nominal design falls in more than
    ``max_fall_rate`` of its episodes (over all seeds), the policy does not walk there and
    the improvement is never established."""
    designs = [list(best), list(nominal), *others]
    results = [[_result(r) for r in score(designs, seed)] for seed in seeds]
    per_design = list(zip(*results, strict=True))  # (designs,) of (seeds,) results
    costs = np.array([[r["cost"] for r in rs] for rs in per_design])  # (designs, seeds)
    gates = [walks_summary(rs, max_fall_rate) for rs in per_design]
    lost = bool((costs >= WORST_COST).any())
    improvement = 100.0 * (costs[1] - costs[0]) / costs[1]
    mean, low, high = interval(improvement)
    walks = all(g["walks"] is not False for g in gates[:2])
    out = {
        "seeds": seeds,
        "best_costs": costs[0].tolist(),
        "nominal_costs": costs[1].tolist(),
        "best_mean": float(costs[0].mean()),
        "nominal_mean": float(costs[1].mean()),
        "improvement_percent": {"mean": mean, "low": low, "high": high},
        "established": bool(low > 0) and not lost and walks,
        "unscored": lost,  # a verification rollout diverged: its seed's figures are the worst
        "fall_rates": {"best": gates[0]["fall_rate"], "nominal": gates[1]["fall_rate"]},
        "max_fall_rate": max_fall_rate,
        "walks": walks,
        "runners_up": [],
    }
    for design, c, gate in zip(others, costs[2:], gates[2:], strict=True):
        m, lo, hi = interval(c - costs[0])
        out["runners_up"].append(
            {
                "design": design,
                "costs": c.tolist(),
                "mean": float(c.mean()),
                "more_than_best": {"mean": m, "low": lo, "high": hi},
                "separable": bool(lo > 0) and walks and gate["walks"] is not False,
                "fall_rate": gate["fall_rate"],
            }
        )
    return out


def _result(r) -> dict:
    """A scorer's answer for one design as a result: a bare cost has no falls counted."""
    return r if isinstance(r, dict) else {"cost": float(r), "metrics": {}}
