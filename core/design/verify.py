"""``legforge verify RUN``: does the optimum still win when each design has its own controller?

An optimisation scores every design with one meta-policy, adapted in a few updates. A
design can then win because the policy happens to walk it well, not because it is better.
The check the paper skipped: from the same meta-policy, fine-tune a specialised policy at
the best design and another at the nominal design (equal samples, the run's environment,
terrain and robot options), then score both on fresh seeds under the run's objective, each
on its own design, with no further adaptation. The improvement, paired by seed with a 95%
interval as in the verdict, goes to ``verify.json`` in the run folder. The fine-tunes'
halfway checkpoints are scored the same way: where the two disagree (better, tie, worse),
the ranking depends on where the fine-tune stops, and the check says it is not settled.

Each fine-tune is a training run folder under ``RUN/verify/`` (best, nominal): a killed
verify resumes them, and a finished one is not trained again; one that a run folder beside
RUN made for the same design and training is copied (``fine_tune.reused``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from legforge.api.errors import UserError, given
from legforge.api.registry import did_you_mean
from legforge.config.overrides import checked_design, override, with_algorithm, with_nominal
from legforge.config.schema import Experiment, experiment_model
from legforge.design.generation import EvaluatorSetup
from legforge.design.verdict import design_label, pair_file, verdict, verify_seeds
from legforge.learn.checkpoints import load_checkpoint
from legforge.learn.policy import load_policy, resolve
from legforge.learn.training import open_run, train
from legforge.runs.folder import RunFolder

ITERATIONS = 100  # PPO updates per fine-tune: 5M samples at the default 1000 x 50 (REPRODUCTION.md)


def verify(
    run_dir: Path,
    iterations: int = ITERATIONS,
    seeds: int | None = None,
    progress=None,
    design: dict[str, float] | None = None,
    against: dict[str, float] | None = None,
    objective: str | None = None,
) -> dict:
    """Fine-tune at the best and the nominal design and score both on fresh seeds;
    ``progress(label, report)`` is called after each PPO update of each fine-tune.

    ``design`` / ``against`` ``{name: value}`` (the others nominal) put another design in
    the best's / the nominal's place: any two cells of a run, or of a cost map's folder
    when both are given; ``objective``: score them under this objective instead of the
    run's. Such a pair's result goes to ``verify-<objective>-<design>-against-<against>.json``
    and its fine-tunes to ``verify/<values>``, reused by every pair that holds the design
    (a fine-tune does not depend on the objective)."""
    folder = RunFolder(run_dir)
    pair = design is not None or against is not None or objective is not None
    exp, summary = _run(folder, optimised=design is None or against is None)
    trained = exp  # the fine-tunes train under the run's own experiment, whatever scores them
    exp = _scored_under(folder, exp, objective)
    if iterations < 1:
        raise UserError(
            f"{given('iterations', iterations)}: give at least 1 PPO update per fine-tune."
        )
    designs = _designs(exp, summary, design, against)
    fresh = _fresh_seeds(exp, seeds)  # checked before any training
    finals, reused = {}, {}
    for label, values in designs.items():
        tuned = fine_tune_experiment(trained, values, iterations)
        where = design_label(values) if pair else label
        out = folder.path / "verify" / where
        if (twin := made_before(tuned, out)) is not None:
            reused[label] = str(twin)
        finals[label] = _fine_tune(tuned, out, progress, where, twin)
    result = {
        "objective": exp.objective_names[0],
        "best_design": designs["best"],
        "nominal_design": designs["nominal"],
        "fine_tune": {
            "iterations": iterations,
            "samples": iterations * exp.training.num_envs * exp.training.steps_per_env,
            "from": exp.policy,
            **({"reused": reused} if reused else {}),
        },
        **_pair_verdict(exp, designs, finals, fresh),
    }
    halves = {
        label: last.parent / f"model_{halfway(iterations)}.pt" for label, last in finals.items()
    }
    if iterations > 1 and all(path.exists() for path in halves.values()):
        half = _pair_verdict(exp, designs, halves, fresh)
        keep = ("best_mean", "nominal_mean", "improvement_percent", "established")
        result["halfway"] = {"iteration": halfway(iterations), **{k: half[k] for k in keep}}
        result["settled"] = outcome(half) == outcome(result)
    return _written(folder, result, summary if not pair else None)


def halfway(iterations: int) -> int:
    """The fine-tunes' checkpoint interval, and the update whose checkpoints are scored too:
    a ranking that differs there and at the end depends on where the fine-tune stops."""
    return max(1, iterations // 2)


def outcome(v: dict) -> str:
    """``better``, ``worse`` (the first design than the second, beyond the interval) or
    ``tie``."""
    imp = v["improvement_percent"]
    return "better" if v["established"] else "worse" if imp["high"] < 0 else "tie"


def _pair_verdict(exp: Experiment, designs: dict, checkpoints: dict, fresh: list[int]) -> dict:
    """Each design scored with its own checkpoint's weights on the same fresh seeds."""
    scorers = {}
    for label, path in checkpoints.items():
        payload = load_checkpoint(path)
        scorers[label] = _scorer(exp, {"actor": payload["actor"], "critic": payload["critic"]})

    def score(cells, seed):  # each design with its own controller, on the same seed
        return [
            scorers[label].evaluate([np.array(d)], seed)[0]
            for label, d in zip(designs, cells, strict=True)
        ]

    gate = exp.evaluation.max_fall_rate
    result = verdict(score, designs["best"], designs["nominal"], [], fresh, gate)
    result.pop("runners_up")
    return result


def _fresh_seeds(exp: Experiment, seeds: int | None) -> list[int]:
    count = exp.evaluation.verify_seeds if seeds is None else seeds
    if count < 1:
        raise UserError(
            f"{given('seeds', count)}: give at least 1 fresh seed (2 or more for an interval)."
        )
    return verify_seeds(exp.seed, count)


def _scored_under(folder: RunFolder, exp: Experiment, objective: str | None) -> Experiment:
    """The run's experiment scored under ``objective`` (None: its own; a cost map's folder,
    which scores several, must name one)."""
    scored = (folder.read_json("costmap.json", derived=True) or {}).get("objectives")
    if scored and objective is None:
        raise UserError(
            f"verify {folder.path}: a cost map scores several objectives ({', '.join(scored)}); "
            "name the one to verify with --objective."
        )
    if objective is None:
        return exp
    known = sorted(exp.registry.kinds["objectives"])
    if objective not in known:
        raise UserError(
            f"{given('objective', objective)}: no such objective. Installed: "
            f"{', '.join(known)}.{did_you_mean(objective, known)}"
        )
    # the whole section replaced (a list is not merged): the run's options are its own
    return override(exp, {"objective": [{"type": objective}]}, ("objective", objective))


def _designs(exp: Experiment, summary: dict, design, against) -> dict[str, list[float]]:
    """The two designs: ``design`` in the best's place, ``against`` in the nominal's."""
    names, nominal = exp.design_names, {e.name: e.nominal for e in exp.robot.design}
    return {
        "best": _cell(exp, nominal, design, "design")
        if design is not None
        else [summary["best_design"][n] for n in names],
        "nominal": _cell(exp, nominal, against, "against")
        if against is not None
        else [summary["nominal_design"][n] for n in names],
    }


def _written(folder: RunFolder, result: dict, summary: dict | None) -> dict:
    """``verify.json`` for the run's own check (``summary`` given), else the pair's file."""
    if summary is None:
        result["pair"] = True
        name = pair_file(result["objective"], result["best_design"], result["nominal_design"])
    else:
        result["meta_verdict"] = summary.get("verdict", {}).get("improvement_percent")
        name = "verify.json"
    folder.write_json(name, result)
    result["written"] = str(folder.path / name)
    return result


def _cell(exp: Experiment, nominal: dict, values: dict, where: str) -> list[float]:
    """A design given by some of its values, the others nominal, checked against bounds."""
    values = {**nominal, **checked_design(values, exp.robot.design, exp.robot.type, where)}
    return [values[n] for n in exp.design_names]


def _run(folder: RunFolder, optimised: bool = True) -> tuple[Experiment, dict]:
    """The run's experiment as it was simulated and its summary (``optimised``: a finished
    optimisation's, else any folder's config.yaml, a cost map's too), or why there are none."""
    config, summary = folder.path / "config.yaml", folder.read_json("summary.json", derived=True)
    if optimised and (not config.exists() or summary is None or "best_design" not in summary):
        raise UserError(
            f"verify {folder.path}: no finished optimisation there (config.yaml and "
            "summary.json with a best design); give the folder of a `legforge optimize` or "
            "`legforge run` that finished, or resume it first, or give both --design and "
            "--against to compare two designs of any run or cost map."
        )
    if not config.exists():
        raise UserError(
            f"verify {folder.path}: no config.yaml there; give the folder of a `legforge "
            "optimize`, `legforge run` or `legforge costmap`."
        )
    summary = summary or {}
    if "pareto_front" in summary and optimised:
        raise UserError(
            f"verify {folder.path}: a multi-objective run has a front, not one best design; "
            "verify the single-objective run of the cost you care about."
        )
    data = yaml.safe_load(config.read_text())
    if not data.get("policy"):
        raise UserError(f"verify {folder.path}: its config.yaml names no policy to start from.")
    if not (folder.path / "experiment.yaml").exists():
        # a run of legforge <= 0.1 recorded the file's sections; it simulated the policy's
        data.pop("environment", None)
        data["robot"] = {k: data["robot"][k] for k in ("type", "design")}
        data.get("training", {}).pop("hidden_dims", None)
    # the policy moved or deleted since, or no longer fitting: said here, before any training
    _, exp = resolve(experiment_model().model_validate(data), source=str(config))
    return exp, summary


def fine_tune_experiment(exp: Experiment, design: list[float], iterations: int) -> Experiment:
    """A specialised training at ``design`` from the run's policy, on the run's terrain."""
    if exp.policy == "generator":
        raise UserError(
            "verify: the run was scored by the trajectory generator alone (policy: generator), "
            "which has no controller to fine-tune; verify the learned run of the same file."
        )
    tuned = with_algorithm(exp, "specialised")
    training = {
        "iterations": iterations,
        "checkpoint_every": halfway(iterations),  # scored too: is the ranking settled?
        "init_policy": exp.policy,
        "terrains": None,
    }
    tuned = override(tuned, {"training": training}, "verify")
    values = dict(zip(exp.design_names, map(float, design), strict=True))
    return with_nominal(tuned, values, "design_values")


# What a fine-tune's training depends on: the rest of the experiment (objective,
# optimiser, adaptation, evaluation, output) only scores or names it.
TRAINED_UNDER = ("seed", "policy", "environment", "robot", "terrain", "training", "backend")


def made_before(exp: Experiment, out: Path) -> Path | None:
    """A finished fine-tune of the same experiment in a run folder beside this one
    (``<sibling>/verify/*``): the same design, policy, terrain, environment, robot options,
    training and seed make the same fine-tune, so it is copied instead of made again (a
    matrix's runs all fine-tune their nominal design). None where ``out`` has a checkpoint
    of its own or no sibling has one."""
    if RunFolder(out).last_checkpoint.exists():
        return None
    run = out.parent.parent
    wanted = {k: v for k, v in exp.model_dump(mode="json").items() if k in TRAINED_UNDER}
    for config in sorted(run.parent.glob("*/verify/*/config.yaml")):
        twin = RunFolder(config.parent)
        if twin.path.parent.parent == run or not twin.last_checkpoint.exists():
            continue
        saved = yaml.safe_load(config.read_text()) or {}
        if {k: saved.get(k) for k in TRAINED_UNDER} != wanted:
            continue
        if load_checkpoint(twin.last_checkpoint)["iteration"] >= exp.training.iterations:
            return twin.path
    return None


def _fine_tune(exp: Experiment, out: Path, progress, label: str, twin: Path | None) -> Path:
    folder = RunFolder(out)
    if twin is not None:
        import shutil

        shutil.rmtree(out, ignore_errors=True)  # killed before its first checkpoint
        shutil.copytree(twin, out)
        return folder.last_checkpoint
    if folder.last_checkpoint.exists():
        if load_checkpoint(folder.last_checkpoint)["iteration"] >= exp.training.iterations:
            return folder.last_checkpoint  # finished before
        out, payload = open_run(exp, out / "config.yaml", None, out)
        return train(exp, out, resume=payload, progress=_tagged(progress, label))
    if out.exists():  # killed before its first checkpoint: nothing to keep
        import shutil

        shutil.rmtree(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out, _ = open_run(exp, out / "config.yaml", out, None)
    return train(exp, out, progress=_tagged(progress, label))


def _tagged(progress, label: str):
    return None if progress is None else (lambda report: progress(label, report))


def _scorer(exp: Experiment, weights: dict):
    """The run's scoring of one design under ``weights``, as trained (no adaptation)."""
    data = override(exp, {"adaptation": {"updates": 0}}, "verify").model_dump(mode="json")
    objectives = [o.model_dump(mode="json") for o in exp.objectives]
    trained = load_policy(exp.policy).trained_over  # what the networks' design inputs saw
    return EvaluatorSetup(data, weights, objectives, trained)().evaluator
