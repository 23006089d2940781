"""Several objectives at once: cost vectors, the Pareto front, its hypervolume.

Every cost is minimised. A design that could not be scored carries the worst cost in
every objective; a design that breaks a constraint is on no front. The hypervolume is
measured against a stated reference point, the nominal design's costs under the same
protocol: the volume of cost space that the front dominates and the nominal design does
not, so 0 means "no better than nominal".
"""

from __future__ import annotations

import numpy as np

from legforge.design.generation import WORST_COST


def cost_vector(record: dict, names: list[str]) -> list[float]:
    """A recorded evaluation's costs in ``names`` order (the worst where it has none; an
    infeasible design's penalty in every objective)."""
    if record.get("feasible") is False:
        return [record["cost"]] * len(names)
    if record.get("reason"):
        return [WORST_COST] * len(names)
    costs = record["costs"]
    return [costs[n] if costs.get(n) is not None else WORST_COST for n in names]


def dominates(a: np.ndarray, b: np.ndarray) -> bool:
    """``a`` is no worse than ``b`` in every cost and better in one."""
    return bool(np.all(a <= b) and np.any(a < b))


def non_dominated(records: list[dict], names: list[str]) -> list[dict]:
    """The feasible records no other record dominates (the first of equal cost vectors
    only); an infeasible design is never on a front."""
    records = [r for r in records if r.get("feasible", True)]
    vectors = [np.array(cost_vector(r, names)) for r in records]
    front = []
    for i, v in enumerate(vectors):
        if any(dominates(w, v) for w in vectors):
            continue
        if any(np.array_equal(v, vectors[j]) for j in front):
            continue
        front.append(i)
    return [records[i] for i in front]


def hypervolume(records: list[dict], names: list[str], reference: list[float]) -> float:
    """The hypervolume of ``records``' front against ``reference`` (points beyond it add 0)."""
    ref = np.asarray(reference, dtype=float)
    points = [np.array(cost_vector(r, names)) for r in non_dominated(records, names)]
    points = [p for p in points if np.all(p < ref)]
    if not points:
        return 0.0
    from nevergrad.optimization.multiobjective import HypervolumeIndicator  # slow to import

    return float(HypervolumeIndicator(ref).compute(points))
