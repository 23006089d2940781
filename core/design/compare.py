"""``legforge compare``: the paper's comparison of meta, naive and specialised policies.

On a grid over the 2-D design space: naive and meta policies, each before and after
the same adaptation, scored with the same seeds; at each specialised policy's design,
the adapted meta-policy against the specialised one. A table, ``compare.json`` and
``compare.png`` in the run folder.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np

from legforge.api.errors import UserError
from legforge.config.schema import Experiment
from legforge.learn.adaptation import Adapter, evaluate_policy
from legforge.learn.policy import load_policy
from legforge.learn.ppo import Learner, resolve_device
from legforge.runs.atomic import atomic_write_bytes
from legforge.sim.builders import model_factory
from legforge.sim.env import BatchEnv


def _scorer(exp: Experiment, cfg, seed, observed: dict):
    factory = model_factory(exp, observed=observed)
    env = BatchEnv(
        factory,
        cfg.episodes,
        commands=exp.evaluation.commands,
        seed=seed,
        episode_s=cfg.seconds,
        environment=exp.environment,
    )
    learner = Learner(env, exp.training, steps=1, device=resolve_device(exp.training.device))
    adapter = Adapter(
        factory,
        exp.training,
        exp.adaptation,
        exp.evaluation.commands,
        seed=seed,
        environment=exp.environment,
    )

    def score(weights, design):
        learner.load(weights, optimizer=False)
        return evaluate_policy(learner, env, design, max_steps=env.max_episode_length, seed=seed)

    return factory, score, adapter


def run_compare(exp: Experiment, out_dir: Path, progress=None) -> dict:
    cfg = exp.compare
    if not cfg.meta or not cfg.naive:
        raise UserError("compare: give compare.meta and compare.naive (policy names or paths).")
    meta, naive = load_policy(cfg.meta), load_policy(cfg.naive)
    for pol in (meta, naive):
        if pol.experiment.robot.type != exp.robot.type:
            raise UserError(f"compare: {pol.path} is a policy for {pol.experiment.robot.type}.")
        if pol.experiment.environment != exp.environment:
            raise UserError(
                f"compare: {pol.path} was trained under environment "
                f"{pol.experiment.environment.model_dump()}, not this file's "
                f"{exp.environment.model_dump()}; policies are compared under the MDP they "
                "were trained in: set the file's environment section to theirs."
            )
    ranges = [
        {d["name"]: (d["low"], d["high"]) for d in p.payload["design_space"]} for p in (meta, naive)
    ]
    if ranges[0] != ranges[1]:
        raise UserError(
            f"compare: {meta.path} and {naive.path} were trained over different design ranges "
            f"({ranges[0]} and {ranges[1]}); compare policies of one design space."
        )
    factory, score, adapter = _scorer(exp, cfg, exp.seed, ranges[0])
    if len(factory.dims) != 2:
        raise UserError("compare: the grid comparison needs a 2-D design space.")
    axes = [np.linspace(d.low, d.high, cfg.grid) for d in factory.dims]
    grid = []
    designs = [np.array(p) for p in itertools.product(*axes)]
    for i, design in enumerate(designs):
        row = {"design": design.tolist()}
        for label, pol in (("naive", naive), ("meta", meta)):
            row[label] = score(pol.weights, design)
            adapted, _ = adapter.adapt(pol.weights, design)
            row[f"{label}_adapted"] = score(adapted, design)
        grid.append(row)
        if progress:
            progress(i + 1, len(designs), row)
    specialised = []
    for name in cfg.specialised:
        pol = load_policy(name)
        design = np.array([d["nominal"] for d in pol.payload["design_space"]])
        adapted, _ = adapter.adapt(meta.weights, design)
        spec_score, meta_score = score(pol.weights, design), score(adapted, design)
        specialised.append(
            {
                "policy": pol.path,
                "design": design.tolist(),
                "specialised": spec_score,
                "meta_adapted": meta_score,
                "reward_share": meta_score["mean_reward"] / spec_score["mean_reward"]
                if spec_score["mean_reward"] > 0
                else None,
            }
        )
    wins = sum(r["meta_adapted"]["mean_reward"] > r["naive_adapted"]["mean_reward"] for r in grid)
    result = {
        "names": [d.name for d in factory.dims],
        "grid": grid,
        "specialised": specialised,
        "meta_beats_naive_after_adaptation": f"{wins}/{len(grid)}",
        "meta": meta.path,
        "naive": naive.path,
        "adaptation": exp.adaptation.model_dump(),
    }
    out_dir.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(
        out_dir / "compare.json", lambda f: f.write(json.dumps(result, indent=2).encode())
    )
    plot_compare(result, axes, out_dir / "compare.png")
    return result


def plot_compare(result: dict, axes, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(axes[0])
    panels = [
        ("naive", "naive"),
        ("naive_adapted", "naive, adapted"),
        ("meta", "meta"),
        ("meta_adapted", "meta, adapted"),
    ]
    fig, ax = plt.subplots(1, 4, figsize=(15, 3.6), constrained_layout=True)
    values = {
        k: np.array([r[k]["mean_reward"] for r in result["grid"]]).reshape(n, n) for k, _ in panels
    }
    lo = min(v.min() for v in values.values())
    hi = max(v.max() for v in values.values())
    for a, (key, title) in zip(ax, panels, strict=True):
        im = a.imshow(
            values[key].T,
            origin="lower",
            vmin=lo,
            vmax=hi,
            cmap="viridis",
            extent=[axes[0][0], axes[0][-1], axes[1][0], axes[1][-1]],
            aspect="auto",
        )
        a.set_title(f"{title} (mean reward)")
        a.set_xlabel(result["names"][0])
        a.set_ylabel(result["names"][1])
        for s in result["specialised"]:
            a.plot(*s["design"], "r*", ms=10)
    fig.colorbar(im, ax=ax, shrink=0.8)
    atomic_write_bytes(path, lambda f: fig.savefig(f, format="png", dpi=90))
    plt.close(fig)
