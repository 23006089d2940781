"""CMA-ES's boundary handling on a surrogate of the hard-steps C_tau search's landscape.

The surrogate is the unadapted seed-0 hard-steps map (the landscape the search on seed 0
sees, at the map's 81 cells), interpolated bilinearly, plus a fixed per-design noise of
the size by which the search's own evaluations scatter about that interpolation. The
truth a result is judged by is the mean map of the two adapted seeds. Two boundary
handlings: ``clip`` (a proposal outside the box is scored at its clipped design and told
that cost, as legforge's CMA-ES does) and ``penalty`` (told that cost plus |cost| times the
squared distance outside the box, in half-widths). Prints, per handling and over seeds,
pycma's restarts, the evaluations on an edge of the box, the distinct designs simulated
(a repeat is not simulated again) and the truth at the recommended design.

    python paper/scripts/optimizer-bounds/surrogate.py ~/legforge-runs/paper 10
    python paper/scripts/optimizer-bounds/surrogate.py ~/legforge-runs/paper 10 \
        2d_C_tau_flat-quick custom_quadruped-flat-seed0 custom_quadruped-flat-mean C_tau

(the flat search's landscape is stood in for by the adapted seed-0 map: there is no
unadapted flat map; the two rank the designs alike, REPRODUCTION.md).
"""

import hashlib
import json
import sys
from pathlib import Path

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from legforge.plugins.optimizers import CMAES, CMAESConfig


class Penalised(CMAES):
    """legforge's CMA-ES, each proposal outside the box told its clipped design's cost plus
    |cost| times its squared distance outside, in half-widths."""

    def tell(self, designs, costs):
        unit = [np.asarray(c.value, float) for c in self._asked]
        outside = [float(np.sum(np.clip(np.abs(u) - 1.0, 0.0, None) ** 2)) for u in unit]
        super().tell(designs, [c + abs(c) * d for c, d in zip(costs, outside, strict=True)])


STEPS = (  # the hard-steps C_tau search: its landscape, the truth, the objective
    "2d_C_tau_steps_hard-quick",
    "custom_quadruped-steps-hard-unadapted-seed0",
    "custom_quadruped-steps-hard-mean",
    "C_tau",
)
AXIS = np.round(np.arange(0.6, 1.41, 0.1), 2)


def grid(path: Path, objective: str) -> RegularGridInterpolator:
    costs = np.array(json.loads(path.read_text())["costs"][objective])  # [shank][thigh]
    return RegularGridInterpolator((AXIS, AXIS), costs.T)  # at (thigh, shank)


def noise(design, scale: float) -> float:
    digest = hashlib.sha256(np.round(design, 9).tobytes()).digest()
    return scale * np.random.default_rng(int.from_bytes(digest[:8], "little")).standard_normal()


def run(seed: int, handling: str, surrogate, truth, scale: float) -> dict:
    config = CMAESConfig(generations=30, population=35, sigma=0.3)
    opt = {"clip": CMAES, "penalty": Penalised}[handling](
        config,
        low=[0.6, 0.6],
        high=[1.4, 1.4],
        nominal=[1.0, 1.0],
        seed=seed,
        choices=[None, None],
        violation=None,
    )
    es, restarts, edge, seen = None, 0, 0, set()
    for _ in range(30):
        designs = opt.ask()
        if es is not None and opt._opt._es is not es:
            restarts += 1
        es = opt._opt._es
        costs = [float(surrogate(d)[0]) + noise(d, scale) for d in designs]
        edge += sum(bool(np.any(np.isclose(d, 0.6) | np.isclose(d, 1.4))) for d in designs)
        seen |= {tuple(np.round(d, 9)) for d in designs}
        opt.tell(designs, costs)
    design = opt.recommend()
    return {
        "restarts": restarts,
        "edge": edge,
        "unique": len(seen),
        "truth": float(truth(design)[0]),
        "design": design.round(3).tolist(),
    }


def main(out: str, seeds: int, run_name: str, seen: str, mean: str, objective: str) -> None:
    maps = Path(out).expanduser() / "maps"
    surrogate = grid(maps / seen / "costmap.json", objective)
    truth = grid(maps / mean / "costmap.json", objective)
    runs = Path(out).expanduser() / "runs" / run_name / "evaluations.jsonl"
    lines = [json.loads(line) for line in runs.read_text().splitlines()]
    resid = [r["cost"] - surrogate(r["design"])[0] for r in lines if "repeat_of" not in r]
    scale = float(np.std(resid))
    print(f"noise: std of the search's evaluations about the interpolated map {scale:,.0f}")
    for handling in ("clip", "penalty"):
        rs = [run(s, handling, surrogate, truth, scale) for s in range(seeds)]
        t = np.array([r["truth"] for r in rs])
        print(
            f"{handling}: restarts {[r['restarts'] for r in rs]}, evaluations on an edge "
            f"{[r['edge'] for r in rs]}, designs simulated (not repeats) "
            f"{[r['unique'] for r in rs]}, truth at the recommendation median "
            f"{np.median(t):,.0f} (min {t.min():,.0f}, max {t.max():,.0f}); designs "
            f"{[r['design'] for r in rs]}"
        )


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), *(sys.argv[3:] or STEPS))
