"""Benchmarks a user can rerun: ``legforge bench env``.

Environment steps per second of ``BatchEnv`` with random actions, against the raw
physics rate of the same batch and models: the same states, replaying the torques
the environment applied, in one ``Batch.rollout`` call (no Python in the loop).
Medians of several repeats; ratio = env / physics.
"""

from __future__ import annotations

import statistics
import time

import numpy as np
import torch

from legforge.builders import robot_dims
from legforge.config import CommandRanges
from legforge.env import BatchEnv
from legforge.model_factory import ModelFactory
from legforge.registry import get_registry
from legforge.terrain_field import TerrainField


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
    start_state = env.batch.state.copy()
    env.control_log = np.zeros((steps * sub, n, env.ctrl.shape[1]))
    env.control_log_at = 0
    t0 = time.perf_counter()
    for k in range(steps):
        env.step(actions[k])
    env_s = time.perf_counter() - t0
    # the torques the env applied, per substep, replayed from the same start state
    controls = np.ascontiguousarray(env.control_log.transpose(1, 0, 2))
    env.control_log = None
    env.batch.state[:] = start_state
    env.batch.forward()
    t0 = time.perf_counter()
    env.batch.rollout(steps * sub, control=controls, record=())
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
        "substeps": 4,
        "env_steps_per_s": head["env_steps_per_s"],
        "physics_steps_per_s": head["physics_steps_per_s"],
        "ratio": head["ratio"],
        "at": {"num_sims": head["num_sims"], "threads": head["threads"]},
        "rows": rows,
    }
