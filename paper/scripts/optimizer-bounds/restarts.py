"""Replay each run's CMA-ES from its recorded evaluations and say at which generations
nevergrad rebuilt pycma's state, a restart from the nominal design with the initial step
(nevergrad does so when pycma's ``stop()`` is true), and why pycma stopped.

    python paper/scripts/optimizer-bounds/restarts.py ~/legforge-runs/paper/runs/*-quick
"""

import collections
import json
import sys

import numpy as np

from legforge.design.optimization import make_optimizer
from legforge.workflows import load_experiment


def restarts(folder: str) -> list[tuple[int, list[str]]]:
    """(generation, pycma's stop conditions) for each restart of the run's CMA-ES."""
    opt = make_optimizer(load_experiment(f"{folder}/config.yaml"))
    generations = collections.defaultdict(list)
    for line in open(f"{folder}/evaluations.jsonl"):
        record = json.loads(line)
        generations[record["generation"]].append(record)
    for g in sorted(generations):
        designs = opt.ask()
        recorded = sorted(generations[g], key=lambda r: r["index"])
        if len(recorded) < len(designs):  # a generation the run had not finished
            break
        assert all(np.allclose(d, r["design"]) for d, r in zip(designs, recorded, strict=True))
        opt.tell(designs, [r["cost"] for r in recorded])
    return [(r["generation"], r["why"]) for r in opt.restarts]  # legforge's CMA-ES says them


if __name__ == "__main__":
    for folder in sys.argv[1:]:
        said = ", ".join(f"before generation {g} ({', '.join(s)})" for g, s in restarts(folder))
        print(f"{folder.rstrip('/').split('/')[-1]}: {said or 'no restart'}")
