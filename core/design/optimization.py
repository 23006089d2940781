"""``legforge optimize``: the design optimisation loop (docs/design.md, Design optimisation).

Each generation: ask the optimiser for a population, score every candidate in one
batch (adapt the meta-policy, roll it out, apply the objective), tell the optimiser,
record. Resuming replays the recorded evaluations into a fresh optimiser of the same
seed (asks are deterministic), so nothing recorded is evaluated again and nothing
is lost; a generation cut by a kill evaluates only its missing candidates.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from legforge.api.errors import UserError, given
from legforge.api.registry import get_registry
from legforge.config.schema import Experiment
from legforge.design.generation import EvaluatorSetup, designs_per_batch, split, walks_summary
from legforge.design.pareto import cost_vector, hypervolume, non_dominated
from legforge.design.verdict import runners_up, verdict, verify_seeds
from legforge.learn.policy import resolve
from legforge.runs.folder import RunFolder
from legforge.sim.builders import design_constraints, design_dims


@dataclass
class Progress:
    generation: int
    generations: int
    evaluations: list[dict] = field(default_factory=list)
    elapsed_s: float = 0.0
    done: int = 0
    total: int = 0
    start: int = 0  # generations replayed from the run folder (they took no time)


def run_config(exp: Experiment, given: bool = False) -> dict:
    """What a run folder records (the output location aside): the experiment as simulated
    (``config.yaml``, which a resume must match), or with ``given`` only the keys the user
    gave (``experiment.yaml``)."""
    data = exp.model_dump(mode="json", exclude_unset=given)
    data.pop("output", None)
    return data


def recorded_config(folder: RunFolder) -> dict | None:
    """The experiment a run folder's ``config.yaml`` records, as this legforge resolves it
    (an option added since at its default); None where it no longer validates."""
    from legforge.config.loader import load_experiment

    try:
        return run_config(load_experiment(folder.path / "config.yaml"))
    except Exception:  # noqa: BLE001 - then the record is compared as it is written
        return None


def make_optimizer(exp: Experiment, registry=None, constraints=None):
    """The experiment's optimiser; with ``constraints`` (``DesignConstraints``) it is given
    their violation to keep its proposals feasible."""
    registry = registry or get_registry()
    dims = design_dims(exp, registry)
    violation = constraints.violation_of if constraints else None
    return registry.create(
        "optimizers",
        exp.optimizer,
        low=[d.low for d in dims],
        high=[d.high for d in dims],
        nominal=[d.nominal for d in dims],
        seed=exp.seed,
        choices=[d.choices for d in dims],
        violation=violation,
    )


def _setup(exp: Experiment, policy_name: str | None, objectives: list[dict] | None = None):
    """What each worker builds its evaluator from, the policy it scores with, and the
    experiment as simulated (``learn.policy.resolve``): ``(setup, policy, simulated)``."""
    policy, exp = resolve(exp, policy_name)
    if objectives is None:  # all of them: the first is the single-objective cost
        objectives = [o.model_dump(mode="json") for o in exp.objectives]
    data = exp.model_dump(mode="json")
    setup = EvaluatorSetup(
        data, policy.weights, objectives, policy.trained_over, policy.algorithm_section
    )
    return setup, policy, exp


def _evaluator(exp: Experiment, policy_name: str | None):
    """An evaluator in this process (benchmarks)."""
    setup, policy, _ = _setup(exp, policy_name)
    return setup().evaluator, policy


def run_tasks(executor, designs: list, seed: int, record=None, per_task=None) -> list[dict]:
    """Score ``designs`` on the executor's workers, one task per worker, or more where a
    task would hold over ``per_task`` designs (one simulation batch: ``designs_per_batch``),
    so that results arrive, and are recorded, a batch at a time; the task count is a
    multiple of the workers, so that they stay equally busy. ``record(i, result)`` is
    called as each candidate's result arrives. Which designs share a task does not change
    their results."""
    rounds = -(-len(designs) // (per_task * executor.workers)) if per_task else 1
    parts = split(designs, rounds * executor.workers)

    def arrived(t, results):
        for i, result in zip(parts[t], results, strict=True):
            if record is not None:
                record(i, result)

    tasks = [([np.asarray(designs[i], dtype=float) for i in p], seed) for p in parts]
    done = executor.map(tasks, arrived)
    return [r for results in done for r in results]


def _start(exp: Experiment, setup):
    executor = get_registry().create("executors", exp.executor)
    executor.start(setup)
    return executor


def optimize(
    exp: Experiment,
    run_dir: Path,
    *,
    policy: str | None = None,
    resume: bool = False,
    progress=None,
    started=None,
) -> dict:
    """Run (or resume) the optimisation in ``run_dir``; ``started()`` is called once every
    check that can refuse the run has passed, before the run folder is made."""
    folder = RunFolder(run_dir)
    named = {"policy": policy} if policy else {}
    as_given, before = run_config(exp, given=True) | named, run_config(exp) | named
    # refuses a policy that does not fit or a key that contradicts it, before any file
    setup, pol, exp = _setup(exp, policy)
    config = run_config(exp)
    if resume and folder.has_run():
        # before: a folder of legforge <= 0.1; resolved: one recorded before an option existed
        folder.check_config(config, before=before, resolved=recorded_config(folder))
        folder.record_resume(config)
    constraints = design_constraints(exp)
    constraints.check_space(exp.seed)  # a box with no feasible design: refused here
    if started is not None:
        started()
    if not (resume and folder.has_run()):  # a new run, or one killed before its config
        folder.create(config, as_given)
        folder.start_evaluations()
    optimizer = make_optimizer(exp, constraints=constraints)
    recorded = {(r["generation"], r["index"]): r for r in folder.read_evaluations()}
    executor = _start(exp, setup)
    try:
        with folder.logging_to():
            return _loop(
                exp, folder, optimizer, (executor, setup), pol, recorded, progress, constraints
            )
    except ReplayError:
        raise
    except UserError as exc:  # lost workers, a full disk: the run can go on from here
        raise UserError(
            f"{exc} Every evaluation recorded so far is in {folder.evaluations}; continue "
            f"with {given('resume', folder.path)}."
        ) from None
    finally:
        executor.close()


class ReplayError(UserError):
    """The recorded evaluations do not match what the optimiser asks now."""


def _loop(
    exp: Experiment, folder, optimizer, workers, pol, recorded, progress, constraints
) -> dict:
    """The generations (each replayed from the run folder where recorded), the summary and
    the verdict; ``workers``: the executor and the setup it was started with."""
    executor, setup = workers
    start = time.perf_counter()
    generations = exp.optimizer.generations
    history: list[dict] = []
    first_new = 0
    for g in range(generations):
        designs = optimizer.ask()
        if not designs:
            break
        todo = _to_evaluate(folder, recorded, g, designs)
        if not todo and first_new == g:
            first_new = g + 1  # replayed from the run folder
        entry = {"seed": exp.seed, "names": exp.design_names}
        margins = {i: constraints.margins(designs[i]) for i in todo} if constraints else {}
        for i in [i for i in todo if not constraints.met(margins.get(i, {}))]:
            # infeasible: recorded with its margins and the penalty it is told, never simulated
            recorded[(g, i)] = infeasible_record(exp, designs[i], margins[i], constraints)
            recorded[(g, i)].update({"generation": g, "index": i, **entry})
            folder.append_evaluation(recorded[(g, i)])
            todo.remove(i)
        todo = _repeats(folder, recorded, g, designs, todo, entry)
        if todo:
            # tasks of a simulation batch each; each result is recorded as it arrives
            def record(k, res, g=g, first_new=first_new, todo=todo, margins=margins, entry=entry):
                i = todo[k]
                fit = {"feasible": True, "margins": margins[i]} if constraints else {}
                recorded[(g, i)] = {"generation": g, "index": i, **entry, **res, **fit}
                folder.append_evaluation(recorded[(g, i)])
                if progress:
                    done = sum((g, j) in recorded for j in todo)
                    elapsed = time.perf_counter() - start
                    progress(Progress(g, generations, history, elapsed, done, len(todo), first_new))

            batch = designs_per_batch(exp)  # a candidate's cost does not depend on its batch
            run_tasks(executor, [designs[i] for i in todo], exp.seed, record, batch)
        generation = [recorded[(g, i)] for i in range(len(designs))]
        _tell(optimizer, designs, generation, exp.objective_names)
        history.extend(generation)
        if progress:
            n, elapsed = len(designs), time.perf_counter() - start
            progress(Progress(g + 1, generations, history, elapsed, n, n, first_new))
    summary = _summary(exp, folder, executor, history, pol, constraints)
    summary["restarts"] = optimizer.restarts  # a resume replays them too
    if exp.evaluation.verify_seeds:
        summary["verdict"] = _verdict(exp, folder, (executor, setup), summary, history)
    folder.write_json("summary.json", summary)
    return summary


def _pareto(exp: Experiment, history: list[dict], nominal: dict) -> dict:
    """The summary's multi-objective part: the front and the hypervolume per generation,
    against the nominal design's costs."""
    names = exp.objective_names
    reference = cost_vector(nominal, names)
    front = non_dominated(history, names)
    return {
        "objectives": names,
        "nominal_costs": dict(zip(names, reference, strict=True)),
        "pareto_front": [
            {
                "design": dict(zip(exp.design_names, r["design"], strict=True)),
                "costs": dict(zip(names, cost_vector(r, names), strict=True)),
                "generation": r["generation"],
                "index": r["index"],
            }
            for r in sorted(front, key=lambda r: cost_vector(r, names))
        ],
        "hypervolume_reference": "the nominal design's costs (nominal_costs)",
        "hypervolume": [
            hypervolume([r for r in history if r["generation"] <= g], names, reference)
            for g in range(max(r["generation"] for r in history) + 1)
        ],
    }


def _to_evaluate(folder, recorded: dict, g: int, designs: list) -> list[int]:
    """The candidates of generation ``g`` the run folder does not hold; an error where a
    held one is not the design the optimiser asks now (the run cannot be replayed)."""
    todo = []
    for i, d in enumerate(designs):
        r = recorded.get((g, i))
        if r is None:
            todo.append(i)
        elif not np.allclose(r["design"], d, rtol=0, atol=1e-9):
            raise ReplayError(
                f"{folder.evaluations}: generation {g} candidate {i} was {r['design']}, but "
                f"the optimiser now asks {list(d)}; the run cannot be replayed (was the "
                f"optimiser or its version changed?). Start a new run."
            )
    return todo


def _repeats(folder, recorded: dict, g: int, designs: list, todo: list[int], entry: dict):
    """The candidates of ``todo`` still to simulate. One whose design the run has scored
    in an earlier generation (a proposal clipped onto a corner of the box, say) is
    recorded with that score, no time of its own, and ``repeat_of`` naming the first:
    every candidate is scored on the run's seed and its cost does not depend on its
    batch, so simulating it again would give the same cost to the digit."""
    scored = {}
    for r in recorded.values():
        if r.get("feasible", True) and "repeat_of" not in r and r["generation"] < g:
            scored.setdefault(tuple(map(float, r["design"])), r)
    left = []
    for i in todo:
        first = scored.get(tuple(map(float, designs[i])))
        if first is None:
            left.append(i)
            continue
        copied = {k: v for k, v in first.items() if k != "timing_s"}
        where = {"generation": g, "index": i, **entry, "wall_s": 0.0}
        recorded[(g, i)] = {**copied, **where, "repeat_of": [first["generation"], first["index"]]}
        folder.append_evaluation(recorded[(g, i)])
    return left


def _tell(optimizer, designs: list, generation: list[dict], names: list[str]) -> None:
    if len(names) == 1:
        optimizer.tell(designs, [r["cost"] for r in generation])
    else:  # one cost vector per design, the optimiser's multi-objective mode
        optimizer.tell(designs, [cost_vector(r, names) for r in generation])


def _verdict(exp: Experiment, folder, workers, summary: dict, history: list[dict]) -> dict:
    """The best, nominal and runner-up designs on fresh seeds (legforge.design.verdict),
    adapted with ``evaluation.verify_updates`` updates (by workers of their own where that
    differs from the search's); a resumed run that finished keeps the verdict its summary
    holds for the same designs."""
    names = exp.design_names
    best = [summary["best_design"][n] for n in names]
    nominal = [summary["nominal_design"][n] for n in names]
    low, high = [e.low for e in exp.robot.design], [e.high for e in exp.robot.design]
    others = runners_up(history, best, low, high, exp.evaluation.runners_up)
    seeds = verify_seeds(exp.seed, exp.evaluation.verify_seeds)
    old = (folder.read_json("summary.json", derived=True) or {}).get("verdict") or {}
    updates = exp.evaluation.verify_updates
    updates = exp.adaptation.updates if updates is None else updates
    same = [r["design"] for r in old.get("runners_up", [])] == others and old.get("seeds") == seeds
    same = same and old.get("adaptation_updates", exp.adaptation.updates) == updates
    if same and old.get("best_design") == best and old.get("nominal_design") == nominal:
        return old
    executor, setup = workers
    if updates != exp.adaptation.updates:  # the search's cheaper protocol, checked
        data = {**setup.experiment, "adaptation": {**setup.experiment["adaptation"]}}
        data["adaptation"]["updates"] = updates
        executor.close()  # the search is done: its workers go before the verdict's start
        executor = _start(exp, replace(setup, experiment=data))

    def score(designs, seed):
        return run_tasks(executor, [np.array(d) for d in designs], seed)

    try:
        return {
            "best_design": best,
            "nominal_design": nominal,
            "adaptation_updates": updates,
            **verdict(score, best, nominal, others, seeds, exp.evaluation.max_fall_rate),
        }
    finally:
        if executor is not workers[0]:
            executor.close()


def infeasible_record(exp: Experiment, design, margins: dict, constraints) -> dict:
    """An evaluation line for a design that breaks a constraint: no rollouts, its margins,
    and the penalty the optimiser is told."""
    broken = [f"{label} (margin {m:+.4g})" for label, m in margins.items() if m < 0]
    return {
        "design": np.asarray(design, float).tolist(),
        "cost": constraints.penalty(margins),
        "costs": {n: None for n in exp.objective_names},
        "reason": "infeasible: " + "; ".join(broken),
        "feasible": False,
        "margins": margins,
        "metrics": {},
        "wall_s": 0.0,
    }


BOUND_SHARE = 0.01
"""A coordinate within this share of its range from a bound is on the box's edge."""


def at_bounds(exp: Experiment, design) -> list[dict]:
    """The coordinates of ``design`` on the edge of the box: there the cost may still fall
    beyond the box, which the search could not look at."""
    edges = []
    for d, name, x in zip(exp.robot.design, exp.design_names, design, strict=True):
        for bound, value in (("low", d.low), ("high", d.high)):
            if abs(x - value) <= BOUND_SHARE * (d.high - d.low):
                key = "choices" if d.choices else bound  # what widens the box there
                edges.append({"name": name, "bound": bound, "value": value, "key": key})
    return edges


def fall_gate(exp: Experiment, best: dict, nominal: dict) -> dict:
    """The fall gate on the search's own seed: the best's and the nominal design's shares
    of scoring episodes that ended in a fall (None in a record made before they were
    counted), and whether both stay within ``evaluation.max_fall_rate``."""
    gate = exp.evaluation.max_fall_rate
    rates = {
        k: walks_summary([r], gate)["fall_rate"] for k, r in (("best", best), ("nominal", nominal))
    }
    walks = all(rate is None or rate <= gate for rate in rates.values())
    return {**rates, "max_fall_rate": gate, "walks": walks}


def _summary(exp: Experiment, folder, executor, history, policy, constraints=None) -> dict:
    nominal = folder.read_json("nominal.json", derived=True)
    nominal_design = [d.nominal for d in exp.robot.design]
    if nominal is None or nominal["design"] != nominal_design:
        # the reference: the robot as it is, scored whether or not it meets the constraints
        nominal = run_tasks(executor, [np.array(nominal_design)], exp.seed)[0]
        folder.write_json("nominal.json", nominal)
    feasible = [r for r in history if r.get("feasible", True)]
    if not feasible:
        raise UserError(
            f"none of the {len(history)} designs the optimiser proposed meets the constraints "
            f"({', '.join(constraints.labels)}); every one is recorded in {folder.evaluations} "
            "with its margins. Give the optimiser more generations, a larger population or a "
            "smaller sigma, or loosen a constraint."
        )
    best = min(feasible, key=lambda r: r["cost"])
    improvement = (
        100.0 * (nominal["cost"] - best["cost"]) / nominal["cost"] if nominal["cost"] > 0 else None
    )
    summary = {
        "objective": exp.objective_names[0],
        "names": exp.design_names,
        "best_design": dict(zip(exp.design_names, best["design"], strict=True)),
        "best_cost": best["cost"],
        "best_generation": best["generation"],
        "nominal_design": dict(zip(exp.design_names, nominal_design, strict=True)),
        "nominal_cost": nominal["cost"],
        "improvement_percent": improvement,
        "evaluations": len(history),
        "policy": policy.path,
        "protocol": {
            "adaptation": exp.adaptation.model_dump(),
            "scoring_steps": exp.evaluation.steps,
            "num_envs": exp.adaptation.num_envs,
            "seed": exp.seed,
        },
    }
    summary["at_bounds"] = at_bounds(exp, best["design"])
    summary["falls"] = fall_gate(exp, best, nominal)
    if constraints:
        summary["constraints"] = constraints.binding(best["design"])
        summary["nominal_feasible"] = constraints.feasible(nominal_design)
        summary["infeasible_evaluations"] = len(history) - len(feasible)
    if len(exp.objective_names) > 1:
        summary.update(_pareto(exp, history, nominal))
    return summary
