"""``legforge compare``: the paper's comparison of meta, naive and specialised policies.

On a grid over a 2-D design space, or on designs drawn by Latin hypercube over a space of
any dimension (``compare.designs``): naive and meta policies, each before and after
the same adaptation, scored on the same seeds (each seed its own commands, terrain and
resets); per design each figure's mean over seeds with a 95% interval, the adaptation's
gain, and which policy is better after adaptation beyond the interval of their paired
difference. At each specialised policy's design, the adapted meta-policy against the
specialised one. A table, ``compare.json`` and ``compare.png`` in the run folder.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from pathlib import Path

import numpy as np
from scipy import stats

from legforge import numerics
from legforge.api import from_uniform
from legforge.api.errors import UserError, given, option
from legforge.config.schema import Experiment
from legforge.learn.adaptation import Adapter, evaluate_policy
from legforge.learn.policy import load_policy, resolve, simulated
from legforge.learn.ppo import Learner, resolve_device
from legforge.runs.atomic import atomic_write_bytes
from legforge.runs.folder import RunFolder, differing_sections
from legforge.sim.builders import model_factory
from legforge.sim.env import BatchEnv


def _scorer(exp: Experiment, cfg, seed, factory):
    env = BatchEnv(
        factory,
        cfg.episodes,
        commands=exp.evaluation.commands,
        seed=seed,
        episode_s=cfg.seconds,
        backend=exp.backend,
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
        backend=exp.backend,
    )

    def score(weights, design):
        learner.load(weights, optimizer=False)
        return evaluate_policy(learner, env, design, max_steps=env.max_episode_length, seed=seed)

    return score, adapter


LABELS = ("naive", "naive_adapted", "meta", "meta_adapted")
METRICS = (
    "mean_reward",
    "vel_error_mps",
    "steady_vel_error_mps",
    "yaw_rate_error_rad_s",
    "fall_rate",
)


def half_width(values) -> float | None:
    """Half-width of the 95% Student-t interval of the mean of ``values`` (None for one)."""
    values = np.asarray(values, float)
    if len(values) < 2:
        return None
    return float(stats.t.ppf(0.975, len(values) - 1) * values.std(ddof=1) / np.sqrt(len(values)))


def summarise(scores: list[dict]) -> dict:
    """Each metric's mean over seeds, its interval (``ci95``) and the seeds' own scores."""
    out: dict = {"ci95": {}}
    for key in METRICS:
        values = [s[key] for s in scores if s[key] is not None]
        out[key] = float(np.mean(values)) if values else None
        out["ci95"][key] = half_width(values)
    out["per_seed"] = scores
    return out


def paired(after: list[dict], before: list[dict], key: str = "mean_reward") -> dict:
    """``after - before`` per seed (the same seeds score both): mean and interval."""
    d = [a[key] - b[key] for a, b in zip(after, before, strict=True)]
    return {key: float(np.mean(d)), "ci95": half_width(d)}


def verdict(diff: dict, key: str = "mean_reward") -> str:
    """``meta``, ``naive`` or ``tie``: which is better beyond the interval of ``diff``
    (meta minus naive); with one seed there is no interval and any difference decides."""
    h = diff["ci95"] or 0.0
    return "meta" if diff[key] > h else "naive" if diff[key] < -h else "tie"


def compared_designs(dims, cfg, seed: int) -> tuple[list | None, list[np.ndarray]]:
    """The grid's axes and designs (2-D spaces), or ``cfg.designs`` designs drawn by Latin
    hypercube (seeded by the experiment's seed; no axes)."""
    if cfg.designs is not None:
        unit = stats.qmc.LatinHypercube(d=len(dims), seed=seed).random(cfg.designs)
        low, high = np.array([d.low for d in dims]), np.array([d.high for d in dims])
        return None, list(from_uniform(unit, low, high))
    if len(dims) != 2:
        raise UserError(
            f"compare: the grid covers 2-D design spaces; this one has {len(dims)} "
            f"parameters ({', '.join(d.name for d in dims)}): give compare.designs (or "
            f"{option('designs')} N) to score N designs drawn by Latin hypercube."
        )
    axes = [np.linspace(d.low, d.high, cfg.grid) for d in dims]
    return axes, [np.array(p) for p in itertools.product(*axes)]


def run_compare(exp: Experiment, out_dir: Path, progress=None, resume: bool = False) -> dict:
    """Meta and naive over the grid, each before and after the same adaptation, on
    ``compare.seeds`` seeds (each its own commands, terrain and resets, shared by every
    policy and design), and the adapted meta-policy against each specialised one.

    ``compare.json`` is written after every seed; with ``resume`` the seeds it holds are
    kept (when it was made with the same policies, designs and protocol) and only the
    others are scored."""
    cfg = exp.compare
    if not cfg.meta or not cfg.naive:
        raise UserError("compare: give compare.meta and compare.naive (policy names or paths).")
    as_given = exp
    meta, exp = resolve(exp, cfg.meta, "compare.meta")  # what is simulated: the meta-policy's
    naive = load_policy(cfg.naive)
    specialised = [load_policy(name) for name in cfg.specialised]
    observed = _check_policies(exp, as_given, meta, naive, specialised)
    seeds = [exp.seed + s for s in range(cfg.seeds)]
    numerics.fix_scoring_threads()
    factory = model_factory(exp, observed=observed)
    axes, designs = compared_designs(factory.dims, cfg, exp.seed)
    settings = protocol(exp, meta, naive, specialised, designs)
    scores = [{k: [] for k in LABELS} for _ in designs]
    spec_scores = [{"specialised": [], "meta_adapted": []} for _ in specialised]
    path = out_dir / "compare.json"
    done = kept_seeds(path, settings, seeds, scores, spec_scores) if resume else []
    _open_folder(out_dir, exp, as_given, resume)
    per_seed = len(designs) + len(specialised)
    step, total = len(done) * per_seed, len(seeds) * per_seed

    def report() -> dict:
        rows = summary(designs, scores, specialised, spec_scores)
        complete = {"complete": len(done) == len(seeds), **protocol_summary(exp, settings)}
        return {"names": [d.name for d in factory.dims], "seeds": list(done), **rows, **complete}

    for seed in (s for s in seeds if s not in done):
        score, adapter = _scorer(exp, cfg, seed, factory)
        for design, per in zip(designs, scores, strict=True):
            for label, pol in (("naive", naive), ("meta", meta)):
                per[label].append(score(pol.weights, design))
                adapted, _ = adapter.adapt(pol.weights, design, algorithm=pol.algorithm)
                per[f"{label}_adapted"].append(score(adapted, design))
            step += 1
            if progress:
                progress(step, total, seed, {"design": design.tolist(), **per})
        for pol, per in zip(specialised, spec_scores, strict=True):
            design = np.array([d["nominal"] for d in pol.payload["design_space"]])
            adapted, _ = adapter.adapt(meta.weights, design, algorithm=meta.algorithm)
            per["specialised"].append(score(pol.weights, design))
            per["meta_adapted"].append(score(adapted, design))
            step += 1
        done.append(seed)
        text = json.dumps(report(), indent=2).encode()
        atomic_write_bytes(path, lambda f, text=text: f.write(text))
    result = report()
    plot_compare(result, axes, out_dir / "compare.png")
    return result


def _check_policies(exp: Experiment, as_given: Experiment, meta, naive, specialised) -> dict:
    """The design ranges the compared policies share; an error where the naive or a
    specialised policy was trained for another robot, MDP or design space."""
    for pol in (naive, *specialised):
        if pol.experiment.robot.type != exp.robot.type:
            raise UserError(f"compare: {pol.path} is a policy for {pol.experiment.robot.type}.")
        theirs = simulated(pol, as_given, f"compare ({pol.path})").model_dump(mode="json")
        ours = exp.model_dump(mode="json")
        for section in ("environment", "robot"):
            if theirs[section] != ours[section]:
                key = next(k for k in ours[section] if theirs[section].get(k) != ours[section][k])
                raise UserError(
                    f"compare: {pol.path} was trained with {section}.{key} "
                    f"{theirs[section].get(key)!r} and {meta.path} with {ours[section][key]!r}; "
                    "policies are compared under the one MDP they were all trained in."
                )
    ranges = [meta.trained_over, naive.trained_over]
    if ranges[0] != ranges[1]:
        raise UserError(
            f"compare: {meta.path} and {naive.path} were trained over different design ranges "
            f"({ranges[0]} and {ranges[1]}); compare policies of one design space."
        )
    return ranges[0]


def _open_folder(out_dir: Path, exp: Experiment, as_given: Experiment, resume: bool) -> None:
    if not resume and (out_dir / "compare.json").exists():
        raise UserError(
            f"{out_dir} already holds a comparison (compare.json); use {given('resume', out_dir)}"
            f" to score only the seeds it lacks, or another {option('out')}."
        )
    out_dir.mkdir(parents=True, exist_ok=True)
    folder = RunFolder(out_dir)
    if resume:
        folder.record_resume(exp.model_dump(mode="json"))
    else:
        folder.write_config(
            exp.model_dump(mode="json"), as_given.model_dump(mode="json", exclude_unset=True)
        )
        folder.record_start(exp.model_dump(mode="json"))


def protocol(exp: Experiment, meta, naive, specialised, designs) -> dict:
    """What a comparison's scores depend on: the policies (by content), the designs, the
    robot, terrain, environment, evaluation commands, the training section's PPO settings
    (adaptation runs with them), adaptation, episodes and seconds."""

    def policy(pol) -> dict:
        return {"path": pol.path, "sha256": hashlib.sha256(Path(pol.path).read_bytes()).hexdigest()}

    return {
        "meta": policy(meta),
        "naive": policy(naive),
        "specialised": [policy(p) for p in specialised],
        "designs": [d.tolist() for d in designs],
        **{
            key: getattr(exp, key).model_dump(mode="json")
            for key in ("robot", "terrain", "environment", "evaluation", "adaptation", "training")
        },
        "episodes": exp.compare.episodes,
        "seconds": exp.compare.seconds,
    }


def kept_seeds(path: Path, settings: dict, seeds, scores, spec_scores) -> list:
    """The seeds of ``path`` (a compare.json) that ``seeds`` asks for, their scores appended
    to ``scores`` and ``spec_scores``; a clear error if it was made under other settings."""
    if not path.exists():
        raise UserError(
            f"compare {option('resume')}: {path} does not exist; there is no comparison to go "
            f"on with in that folder (run without {option('resume')} to start one)."
        )
    stored = json.loads(path.read_text())
    theirs = stored.get("settings", {})
    differ = differing_sections(theirs, settings)
    if differ:
        raise UserError(
            f"compare {option('resume')}: {path} was made under other settings "
            f"({', '.join(differ)} "
            "differ); its scores cannot be pooled with this file's. Resume with the file it "
            f"was made with, or give another {option('out')}."
        )
    keep = [i for i, s in enumerate(stored["seeds"]) if s in seeds]
    rows = [*stored["grid"], *stored["specialised"]]
    for row, per in zip(rows, [*scores, *spec_scores], strict=True):
        for key, values in per.items():
            values.extend(row[key]["per_seed"][i] for i in keep)
    return [stored["seeds"][i] for i in keep]


def summary(designs, scores, specialised, spec_scores) -> dict:
    """Per design each figure over the seeds scored, the paired differences and verdicts;
    the specialised rows."""
    grid = []
    for design, per in zip(designs, scores, strict=True):
        diff = paired(per["meta_adapted"], per["naive_adapted"])
        grid.append(
            {
                "design": design.tolist(),
                **{k: summarise(per[k]) for k in LABELS},
                "adaptation_gain": {
                    k: paired(per[f"{k}_adapted"], per[k]) for k in ("naive", "meta")
                },
                "meta_minus_naive_adapted": diff,
                "better_after_adaptation": verdict(diff),
            }
        )
    spec_rows = []
    for pol, per in zip(specialised, spec_scores, strict=True):
        spec, ours = summarise(per["specialised"]), summarise(per["meta_adapted"])
        spec_rows.append(
            {
                "policy": pol.path,
                "design": [d["nominal"] for d in pol.payload["design_space"]],
                "specialised": spec,
                "meta_adapted": ours,
                "reward_share": ours["mean_reward"] / spec["mean_reward"]
                if spec["mean_reward"] > 0
                else None,
            }
        )
    count = {
        who: sum(r["better_after_adaptation"] == who for r in grid) for who in ("meta", "naive")
    }
    return {
        "interval": "95% Student-t interval over seeds of the paired difference (the same "
        "seeds score every policy); none with one seed",
        "grid": grid,
        "specialised": spec_rows,
        "meta_beats_naive_after_adaptation": f"{count['meta']}/{len(grid)}",
        "naive_beats_meta_after_adaptation": f"{count['naive']}/{len(grid)}",
    }


def protocol_summary(exp: Experiment, settings: dict) -> dict:
    return {
        "meta": settings["meta"]["path"],
        "naive": settings["naive"]["path"],
        "terrain": exp.terrain.model_dump(mode="json"),
        "episodes": exp.compare.episodes,
        "seconds": exp.compare.seconds,
        "adaptation": exp.adaptation.model_dump(),
        "settings": settings,
    }


def plot_compare(result: dict, axes, path: Path) -> None:
    """Mean reward over the grid, four panels; for drawn designs (``axes`` None) each
    design's reward, before and after adaptation, as bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if axes is None:
        _plot_designs(result, path, plt)
        return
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


def _plot_designs(result: dict, path: Path, plt) -> None:
    rows = result["grid"]
    x = np.arange(len(rows))
    fig, ax = plt.subplots(figsize=(max(6.0, 0.6 * len(rows)), 3.6), constrained_layout=True)
    bars = (("naive", -0.3), ("naive_adapted", -0.1), ("meta", 0.1), ("meta_adapted", 0.3))
    values = {k: np.array([r[k]["mean_reward"] for r in rows]) for k, _ in bars}
    for key, shift in bars:
        errors = [r[key]["ci95"]["mean_reward"] or 0.0 for r in rows]
        ax.bar(x + shift, values[key], 0.2, yerr=errors, label=key.replace("_", ", "))
    lo, hi = min(v.min() for v in values.values()), max(v.max() for v in values.values())
    ax.set_ylim(lo - 0.1 * (hi - lo) - 0.02, hi + 0.1 * (hi - lo) + 0.02)
    ax.set_xticks(x, [str(i) for i in x])
    ax.set_xlabel("design (compare.json's grid, in order)")
    ax.set_ylabel("mean reward per step (+- 95% interval)")
    fig.legend(loc="outside upper center", ncols=4, fontsize="small")
    atomic_write_bytes(path, lambda f: fig.savefig(f, format="png", dpi=90))
    plt.close(fig)
