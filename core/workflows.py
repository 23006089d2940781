"""legforge from Python: the command line's jobs as functions that return plain data.

    import legforge

    exp = legforge.load_experiment("examples/quickstart.yaml")  # or a dict
    result = legforge.optimize(exp, out="~/legforge-runs/qs")
    result["best_design"], result["best_cost"], len(result["evaluations"])

Every function validates what it is given exactly as the command line does, writes the
same run folder, and returns that folder's contents as Python objects. ``progress``
arguments take the callbacks the live views use (optional).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from legforge.api.errors import ExperimentError, UserError
from legforge.config.loader import load_experiment as _load_file
from legforge.config.loader import validate_experiment
from legforge.config.overrides import apply_training_options, checked_design, with_terrain
from legforge.config.schema import Experiment
from legforge.runs.folder import RunFolder


def load_experiment(source: str | Path | dict[str, Any]) -> Experiment:
    """An experiment from a YAML file or a dict with the same sections, validated."""
    if isinstance(source, dict):
        return validate_experiment(source, Path("<dict>"))
    return _load_file(Path(source).expanduser())


def _experiment(exp: Experiment | str | Path | dict) -> Experiment:
    return exp if isinstance(exp, Experiment) else load_experiment(exp)


def _run_dir(exp: Experiment, job: str, out) -> Path:
    return RunFolder.named(exp.output, "python", job, Path(out).expanduser() if out else None).path


def optimize(
    exp: Experiment | str | Path | dict,
    *,
    out: str | Path | None = None,
    policy: str | None = None,
    resume: bool = False,
    progress=None,
) -> dict:
    """The design optimisation; its ``summary.json`` with the run folder and every evaluation."""
    from legforge.design.optimization import optimize as run

    exp = _experiment(exp)
    run_dir = _run_dir(exp, "optimize", out)
    summary = run(exp, run_dir, policy=policy, resume=resume, progress=progress)
    folder = RunFolder(run_dir)
    return {**summary, "run_dir": str(run_dir), "evaluations": folder.read_evaluations()}


def costmap(
    exp: Experiment | str | Path | dict,
    grid: tuple[int, int] = (12, 12),
    *,
    objectives: list[str] | None = None,
    out: str | Path | None = None,
    policy: str | None = None,
    progress=None,
) -> dict:
    """Every design of a grid scored for several objectives; ``costmap.json``'s contents."""
    from legforge.design.costmap import costmap as run

    exp = _experiment(exp)
    run_dir = _run_dir(exp, "costmap", out)
    data = run(exp, run_dir, grid, policy=policy, objectives=objectives, progress=progress)
    return {**data, "run_dir": str(run_dir)}


def compare(
    exp: Experiment | str | Path | dict,
    *,
    out: str | Path | None = None,
    resume: bool = False,
    progress=None,
) -> dict:
    """Meta against naive (and specialised) policies, as ``legforge compare``:
    ``compare.json``'s contents and the folder; ``resume`` keeps the seeds ``out`` holds."""
    from legforge.design.compare import run_compare

    exp = _experiment(exp)
    if resume and out is None:
        raise UserError("compare(resume=True): give out, the folder whose seeds to keep.")
    run_dir = _run_dir(exp, "compare", out)
    return {**run_compare(exp, run_dir, progress=progress, resume=resume), "run_dir": str(run_dir)}


def train(
    exp: Experiment | str | Path | dict,
    *,
    out: str | Path | None = None,
    mode: str | None = None,
    iterations: int | None = None,
    init_policy: str | None = None,
    design: dict[str, float] | None = None,
    resume: str | Path | None = None,
    progress=None,
) -> dict:
    """Train a policy; the last checkpoint's path and the rows of ``train.jsonl``.
    ``mode``: another training algorithm; ``init_policy``: the policy to start from;
    ``design``: the nominal design ``{name: value}`` (a specialised policy's)."""
    import json

    from legforge.learn.training import open_run
    from legforge.learn.training import train as run

    exp = apply_training_options(
        _experiment(exp), mode=mode, iterations=iterations, init_policy=init_policy, design=design
    )
    out = Path(out).expanduser() if out else None
    run_dir, payload = open_run(exp, Path("python"), out, Path(resume) if resume else None)
    last = run(exp, run_dir, resume=payload, progress=progress)
    rows = [json.loads(line) for line in (run_dir / "train.jsonl").read_text().splitlines()]
    return {"run_dir": str(run_dir), "checkpoint": str(last), "rows": rows}


def _design(policy, design: dict[str, float] | None) -> np.ndarray:
    from legforge.learn.policy import design_with
    from legforge.sim.builders import design_dims

    exp = policy.experiment
    dims = design_dims(exp)
    return design_with(dims, checked_design(design or {}, dims, exp.robot.type, "design_values"))


def evaluate(
    policy: str,
    design: dict[str, float] | None = None,
    *,
    terrain: str | None = None,
    adapt: int = 0,
    episodes: int = 100,
    seconds: float = 20.0,
    seed: int = 0,
) -> dict:
    """``legforge evaluate --json``: a policy on a design (default nominal), before and after
    ``adapt`` adaptation updates: reward, velocity errors, yaw-rate error, falls."""
    from legforge.learn.evaluation import evaluate_command

    return evaluate_command(
        policy, None, design or {}, terrain, adapt, episodes, seconds, seed, where="design_values"
    )


def adapt(policy: str, design: dict[str, float] | None = None, updates: int | None = None) -> dict:
    """The policy's weights adapted to ``design`` the way its training algorithm adapts
    (``TrainingAlgorithm.adapt``; the built-ins: ``updates`` PPO updates, default the
    policy's own); ``{"actor": ..., "critic": ...}`` and the reward of each update."""
    from legforge.learn.adaptation import Adapter
    from legforge.learn.policy import load_policy, simulated
    from legforge.sim.builders import model_factory

    pol = load_policy(policy)
    exp = simulated(pol)
    adapter = Adapter(
        model_factory(exp),
        exp.training,
        exp.adaptation,
        exp.evaluation.commands,
        environment=exp.environment,
        backend=exp.backend,
    )
    weights, stats = adapter.adapt(pol.weights, _design(pol, design), updates, pol.algorithm)
    return {
        "actor": weights["actor"],
        "critic": weights["critic"],
        "adaptation_reward": [s.mean_reward for s in stats],
    }


def export(
    policy: str, out: str | Path, design: dict[str, float] | None = None, adapt: int = 0
) -> dict:
    """``legforge export``: the actor as ONNX at ``out`` and its JSON sidecar (returned)."""
    from legforge.learn.export import export_onnx
    from legforge.learn.policy import load_policy

    pol = load_policy(policy)
    if adapt < 0:
        raise UserError(f"adapt {adapt}: give 0 (no adaptation) or more updates.")
    return export_onnx(pol, _design(pol, design), Path(out).expanduser(), adapt)


def verify(run: str | Path, iterations: int = 100, seeds: int | None = None, progress=None) -> dict:
    """``legforge verify``: a policy fine-tuned at the run's best and at its nominal design
    (``iterations`` PPO updates each), both scored on fresh seeds (default
    ``evaluation.verify_seeds``); ``verify.json``'s contents. ``progress(label, report)``
    after each update of each fine-tune."""
    from legforge.design.verify import verify as run_verify

    return run_verify(Path(run).expanduser(), iterations, seeds, progress)


def export_design(run: str | Path, out: str | Path, design: str = "best") -> dict:
    """``legforge export-design``: the run's ``best`` (or ``nominal``) robot written to
    ``out`` as a standalone MJCF file; returns the design's values by name."""
    from legforge.design.export_design import export_design as write_design

    return write_design(Path(run).expanduser(), Path(out).expanduser(), design)


def average(checkpoints: list[str | Path], out: str | Path) -> dict:
    """``legforge average``: the mean of several checkpoints' networks saved at ``out``;
    returns where it came from (``out``, ``averaged_from``: each checkpoint's path and
    iteration)."""
    from legforge.learn.checkpoints import average_checkpoints, save_checkpoint

    averaged = average_checkpoints(list(checkpoints))
    path = Path(out).expanduser()
    path.parent.mkdir(parents=True, exist_ok=True)
    save_checkpoint(path, averaged)
    return {"out": str(path), "averaged_from": averaged["averaged_from"]}


def terrain(exp: Experiment, spec: str) -> Experiment:
    """The experiment on another terrain, ``NAME[:PRESET]`` (as ``--terrain``)."""
    return with_terrain(exp, spec)


__all__ = [
    "ExperimentError",
    "UserError",
    "adapt",
    "average",
    "costmap",
    "evaluate",
    "export",
    "load_experiment",
    "optimize",
    "terrain",
    "train",
]
