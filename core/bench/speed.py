"""Speed benchmarks: ``legforge bench env | train | optimize | executors``.

Environment steps per second of ``BatchEnv`` with random actions, against the raw
physics rate of the same batch and models: the same states, replaying the torques
the environment applied, in one ``Batch.rollout`` call (no Python in the loop).
Medians of several repeats; ratio = env / physics.
"""

from __future__ import annotations

import os
import statistics
import time
from pathlib import Path

import numpy as np
import torch

from legforge.api.registry import get_registry
from legforge.config.overrides import override
from legforge.config.schema import CommandRanges, Experiment
from legforge.learn.adaptation import runs_batched
from legforge.learn.ppo import resolve_device, resolve_precision
from legforge.sim.builders import robot_dims
from legforge.sim.env import BatchEnv
from legforge.sim.factory import ModelFactory
from legforge.sim.terrain_field import TerrainField


def _env(robot_name: str, terrain: str, num_envs: int, nthread: int, seed: int) -> BatchEnv:
    registry = get_registry()
    robot, dims = robot_dims(robot_name, registry)
    ground = TerrainField([registry.get("terrains", terrain).cls()], [0.5], seed=seed)
    factory = ModelFactory(robot, dims, ground)
    return BatchEnv(factory, num_envs, commands=CommandRanges(), seed=seed, nthread=nthread)


def bench_env_once(env: BatchEnv, steps: int, rng: np.random.Generator) -> tuple[float, float]:
    """(env steps/s, physics control steps/s) over ``steps`` control steps from one state."""
    n, sub = env.num_envs, env.substeps
    actions = torch.from_numpy(rng.normal(size=(steps, n, env.num_actions)).astype(np.float32))
    start_state = env.backend.get_state()
    env.control_log = []
    t0 = time.perf_counter()
    for k in range(steps):
        env.step(actions[k])
    env_s = time.perf_counter() - t0
    # the torques the env applied, per substep, replayed from the same start state
    controls = np.ascontiguousarray(np.stack(env.control_log).transpose(1, 0, 2))
    env.control_log = None
    env.backend.set_state(start_state)
    env.backend.forward()
    t0 = time.perf_counter()
    env.backend.rollout(steps * sub, control=controls)
    physics_s = time.perf_counter() - t0
    return n * steps / env_s, n * steps / physics_s


def bench_env(
    robot: str = "custom_quadruped",
    terrain: str = "flat",
    sims: tuple[int, ...] = (64, 256, 1024),
    threads: tuple[int, ...] = (1, 2),
    steps: int = 25,
    repeats: int = 5,
    seed: int = 0,
    progress=None,
) -> dict:
    rows = []
    for nthread in threads:
        for num_envs in sims:
            env = _env(robot, terrain, num_envs, nthread, seed)
            rng = np.random.default_rng(seed)
            bench_env_once(env, 3, rng)  # warm-up
            results = [bench_env_once(env, steps, rng) for _ in range(repeats)]
            env_rate = statistics.median(r[0] for r in results)
            physics_rate = statistics.median(r[1] for r in results)
            row = {
                "num_sims": num_envs,
                "threads": nthread,
                "env_steps_per_s": env_rate,
                "physics_steps_per_s": physics_rate,
                "ratio": env_rate / physics_rate,
                "diverged": env.diverged_total,
            }
            rows.append(row)
            if progress:
                progress(row)
    head = max((r for r in rows if r["threads"] == max(threads)), key=lambda r: r["num_sims"])
    return {
        "robot": robot,
        "terrain": terrain,
        "steps": steps,
        "repeats": repeats,
        "substeps": env.substeps,
        "env_steps_per_s": head["env_steps_per_s"],
        "physics_steps_per_s": head["physics_steps_per_s"],
        "ratio": head["ratio"],
        "at": {"num_sims": head["num_sims"], "threads": head["threads"]},
        "rows": rows,
    }


def _time_training(trainer, iterations: int, repeats: int) -> dict:
    """The median of ``repeats`` runs of ``iterations`` training iterations, after a warm-up."""
    trainer.step()
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        parts = {"samples": 0, "sim_s": 0.0, "policy_s": 0.0, "update_s": 0.0}
        for _ in range(iterations):
            s = trainer.step()
            for k in parts:
                parts[k] += getattr(s, k)
        wall = time.perf_counter() - t0
        runs.append({**parts, "wall_s": wall, "samples_per_s": parts["samples"] / wall})
    return sorted(runs, key=lambda r: r["samples_per_s"])[len(runs) // 2]


def _time_adaptation(exp: Experiment, repeats: int) -> dict:
    """The median wall time of one adaptation at the nominal design."""
    from legforge.learn.adaptation import Adapter
    from legforge.sim.builders import model_factory

    a = exp.adaptation
    adapter = Adapter(
        model_factory(exp),
        exp.training,
        a,
        exp.evaluation.commands,
        environment=exp.environment,
        backend=exp.backend,
    )
    weights = adapter.learner.state()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        adapter.adapt(weights, [d.nominal for d in adapter.env.factory.dims])
        times.append(time.perf_counter() - t0)
    return {
        "updates": a.updates,
        "steps_per_env": a.steps_per_env,
        "num_envs": a.num_envs,
        "wall_s": statistics.median(times),
    }


def bench_train(exp: Experiment, iterations: int = 3, repeats: int = 3, progress=None) -> dict:
    """Training samples/s (naive PPO and meta) with the sim / policy / update split, the
    environment's own steps/s at the same size, and the wall time of one adaptation."""
    import tempfile

    from legforge.config.overrides import with_algorithm
    from legforge.learn.training import TrainingRun

    out: dict = {
        "num_envs": exp.training.num_envs,
        "steps_per_env": exp.training.steps_per_env,
        "hidden_dims": exp.training.hidden_dims,
    }
    with tempfile.TemporaryDirectory() as tmp:
        for mode, algorithm in (("naive", "naive"), ("meta", "fomaml")):
            trainer = TrainingRun(with_algorithm(exp, algorithm), tmp)
            out[mode] = _time_training(trainer, iterations if mode == "naive" else 1, repeats)
            if progress:
                progress(mode, out[mode])
            if mode == "naive":
                rng = np.random.default_rng(0)
                rates = [
                    bench_env_once(trainer.env, exp.training.steps_per_env, rng)[0]
                    for _ in range(repeats)
                ]
                out["env_steps_per_s"] = statistics.median(rates)
        out["adaptation"] = _time_adaptation(exp, repeats)
    for mode in ("naive", "meta"):
        out[mode]["ratio_to_env"] = out[mode]["samples_per_s"] / out["env_steps_per_s"]
    return out


def bench_optimize(
    exp: Experiment,
    policy: str | None,
    population: int = 35,
    generations: int = 30,
    progress=None,
    variants: list[dict] | None = None,
) -> dict:
    """One measured generation at the experiment's protocol, split and extrapolated.

    The floor is this machine's physics (the same env steps at the raw rate of a replayed
    batch) plus the PPO updates; the rest is policy inference and our code. ``variants``
    (each ``{"batched": True | False | "auto", "precision": str}``) measures one generation
    per variant in this run, the same designs each time; the top-level figures are the
    first variant's.
    """
    size = {"population": population, "generations": generations}
    exp = override(exp, {"optimizer": size}, ("population", population))
    a, e = exp.adaptation, exp.evaluation
    variants = variants or [{"batched": a.batched, "precision": a.precision}]
    designs = None
    measured = []
    for v in variants:
        changes = {"adaptation": {"batched": v["batched"], "precision": v["precision"]}}
        r, designs = _one_generation(
            override(exp, changes, ("precisions", v["precision"])), policy, designs
        )
        ran = resolve_precision(v["precision"], resolve_device(exp.training.device))
        as_run = {"precision_run": ran, "batched_run": runs_batched(v["batched"], ran == "bf16")}
        measured.append({**v, **as_run, **r})
        if progress:
            progress(measured[-1])
    physics_rate, floor_sim = _physics_floor(exp, population)
    for m in measured:
        _against_floor(m, measured[0], floor_sim, generations * population + 1)
    first = measured[0]
    return {
        "policy": first.pop("policy"),
        "population": population,
        "generations": generations,
        "protocol": {
            "updates": a.updates,
            "steps_per_env": a.steps_per_env,
            "num_envs": a.num_envs,
            "scoring_steps": e.steps,
        },
        **{k: v for k, v in first.items() if k != "costs"},
        "physics_steps_per_s": physics_rate,
        "floor_per_candidate_s": {
            "physics": floor_sim,
            "ppo_update": first["per_candidate_split_s"]["update"],
            "total": floor_sim + first["per_candidate_split_s"]["update"],
        },
        "ppo_update_share": first["per_candidate_split_s"]["update"] / first["per_candidate_s"],
        "costs": first["costs"],
        "variants": [{k: v for k, v in m.items() if k != "policy"} for m in measured]
        if len(measured) > 1
        else None,
    }


def _physics_floor(exp: Experiment, population: int) -> tuple[float, float]:
    """The raw physics rate of a replayed batch (env steps/s) and the seconds a candidate's
    env steps take at it."""
    a, e = exp.adaptation, exp.evaluation
    env = _env(exp.robot.type, exp.terrain.type, min(2048, a.num_envs * population), 0, exp.seed)
    rng = np.random.default_rng(0)
    bench_env_once(env, 3, rng)
    physics_rate = statistics.median(bench_env_once(env, 20, rng)[1] for _ in range(3))
    env_steps = a.num_envs * (a.updates * a.steps_per_env + e.steps)
    return physics_rate, env_steps / physics_rate


def _against_floor(m: dict, first: dict, floor_sim: float, candidates: int) -> None:
    """Add to the measured variant ``m`` its ratios to the floor and to the first variant."""
    m["above_physics_floor"] = m["per_candidate_s"] / floor_sim
    m["above_floor"] = m["per_candidate_s"] / (floor_sim + m["per_candidate_split_s"]["update"])
    m["vs_first"] = first["per_candidate_s"] / m["per_candidate_s"]
    update = m["per_candidate_split_s"]["update"]  # zero where the protocol adapts nothing
    m["update_vs_first"] = first["per_candidate_split_s"]["update"] / update if update else None
    m["full_run_h"] = candidates * m["per_candidate_s"] / 3600
    m["cost_change_vs_first"] = max(
        abs(c - c0) / max(abs(c0), 1e-12) for c, c0 in zip(m["costs"], first["costs"], strict=True)
    )


def _one_generation(exp: Experiment, policy: str | None, designs) -> tuple[dict, list]:
    """Ask (unless ``designs`` are given), evaluate, record and tell one generation."""
    import tempfile

    from legforge.design.optimization import _evaluator, make_optimizer
    from legforge.runs.folder import RunFolder

    evaluator, pol = _evaluator(exp, policy)
    optimizer = make_optimizer(exp)
    with tempfile.TemporaryDirectory() as tmp:
        folder = RunFolder(Path(tmp) / "run")
        folder.create({"bench": True})
        t0 = time.perf_counter()
        asked = optimizer.ask()
        designs = asked if designs is None else designs
        ask_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        results = evaluator.evaluate(designs, seed=exp.seed)
        evaluate_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        for i, r in enumerate(results):
            folder.append_evaluation({"generation": 0, "index": i, **r})
        optimizer.tell(asked, [r["cost"] for r in results])
        bookkeeping_s = ask_s + time.perf_counter() - t0
    generation_s = evaluate_s + bookkeeping_s
    split = {
        k: sum(r["timing_s"][k] for r in results) / len(results)
        for k in ("sim", "policy", "update")
    }
    return {
        "policy": pol.path,
        "generation_s": generation_s,
        "per_candidate_s": generation_s / len(results),
        "per_candidate_split_s": split,
        "bookkeeping_s": bookkeeping_s,
        "bookkeeping_share": bookkeeping_s / generation_s,
        "costs": [r["cost"] for r in results],
    }, designs


def _time_executor(executor, setup, designs, seed: int, repeats: int) -> dict:
    """Start ``executor``, run one warm-up generation (it compiles each worker's models),
    then ``repeats`` timed ones."""
    from legforge.design.optimization import run_tasks

    t0 = time.perf_counter()
    executor.start(setup)
    start_s = time.perf_counter() - t0
    try:
        run_tasks(executor, designs, seed)
        times, busy, results = [], [], []
        for _ in range(repeats):
            t0 = time.perf_counter()
            results = run_tasks(executor, designs, seed)
            times.append(time.perf_counter() - t0)
            busy.append(sum(r["wall_s"] for r in results))  # time spent evaluating
    finally:
        executor.close()
    return {
        "start_s": start_s,
        "generation_s": statistics.median(times),
        "generation_runs_s": times,
        "costs": [r["cost"] for r in results],
        "busy_s": busy,
    }


def bench_executors(
    exp: Experiment,
    policy: str | None,
    population: int = 8,
    repeats: int = 3,
    workers: tuple[int, ...] = (1, 2),
    kinds: tuple[str, ...] = ("process", "ray"),
    progress=None,
) -> dict:
    """One generation on each executor: wall time (median of ``repeats`` after a warm-up
    generation that compiles the models), worker start time, and whether the costs are
    the local executor's to the last digit.

    Overhead is measured with one worker (which has the CPU threads the local executor
    has): the generation's wall time less the time the worker spent evaluating (each
    result's ``wall_s``), per candidate, and as a share of the evaluation time; machine
    noise between generations does not enter it.
    """
    from legforge.design.optimization import _setup, make_optimizer

    registry = get_registry()
    setup, pol, _ = _setup(exp, policy)
    sized = override(exp, {"optimizer": {"population": population}}, ("population", population))
    designs = make_optimizer(sized).ask()
    plans = [("local", 1)] + [(kind, n) for kind in kinds for n in workers]
    rows = []
    for kind, n in plans:
        section = {"type": kind, **({"workers": n} if kind != "local" else {})}
        row = _time_executor(
            registry.build("executors", section), setup, designs, exp.seed, repeats
        )
        busy = row.pop("busy_s")
        row = {"executor": kind, "workers": n, **row}
        if n == 1:  # everything but the evaluation itself: dispatch, transfer, bookkeeping
            spare = [t - b for t, b in zip(row["generation_runs_s"], busy, strict=True)]
            overhead = statistics.median(spare) / population
            row["overhead_per_candidate_s"] = overhead
            row["overhead_share"] = overhead * population / statistics.median(busy)
        rows.append(row)
        if progress:
            progress(row)
    local = rows[0]
    per_candidate = local["generation_s"] / population
    for row in rows:
        row["same_costs_as_local"] = row["costs"] == local["costs"]
        row["speedup_vs_local"] = local["generation_s"] / row["generation_s"]
    return {
        "policy": pol.path,
        "population": population,
        "repeats": repeats,
        "cpus": os.cpu_count(),
        "per_candidate_s_local": per_candidate,
        "protocol": {
            "updates": exp.adaptation.updates,
            "steps_per_env": exp.adaptation.steps_per_env,
            "num_envs": exp.adaptation.num_envs,
            "scoring_steps": exp.evaluation.steps,
        },
        "rows": rows,
    }
