"""Scoring a whole generation of candidate designs in one simulation batch.

For each candidate: copy the meta weights, take U PPO updates (rsl-rl) on T-step
rollouts of its N environments, then roll the adapted policy out (mean actions) for
the scoring steps and compute the objective. All candidates' simulations share one
``mujoco.batch`` run; each candidate keeps its own PPO, optimiser and torch random
stream, and its environments their own random streams, so a candidate's cost does not
depend on which candidates share its batch.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import torch

from legforge import numerics
from legforge.api.registry import get_registry
from legforge.config.schema import Experiment, experiment_model
from legforge.learn.adaptation import adapt_candidates, make_learners
from legforge.learn.ppo import resolve_device
from legforge.learn.rollout import Timing, Transition, rollout
from legforge.sim.builders import model_factory
from legforge.sim.env import BatchEnv

WORST_COST = 1e12  # handed to the optimiser when a candidate cannot be scored (see reason)


MAX_BATCH_SIMS = 12_000
"""The most simulations one batch steps together: it bounds a batch's memory."""


def designs_per_batch(exp: Experiment) -> int:
    """How many candidates share one simulation batch at ``exp``'s adaptation size."""
    return max(1, MAX_BATCH_SIMS // exp.adaptation.num_envs)


class GenerationEvaluator:
    """``objectives``: name -> objective; the first is the cost handed to the optimiser."""

    def __init__(
        self,
        factory,
        objectives: dict,
        exp: Experiment,
        weights: dict,
        device: str | None = None,
        max_batch_sims: int | None = None,
        nthread: int = 0,
        algorithm=None,
    ):
        """``algorithm``: the policy's ``TrainingAlgorithm``, whose ``adapt`` adapts each
        candidate (None: PPO updates)."""
        self.factory, self.objectives, self.exp, self.weights = factory, objectives, exp, weights
        self.algorithm = algorithm
        self.device = device or resolve_device(exp.training.device)
        self.max_batch_sims = max_batch_sims or MAX_BATCH_SIMS
        self.nthread = nthread

    def evaluate(self, designs: list[np.ndarray], seed: int, progress=None) -> list[dict]:
        """Cost and metrics of each design, as few simulation batches as memory allows.

        Every candidate meets the same protocol: the environments' random streams and the
        torch stream of its PPO updates are seeded by ``seed`` alone (common random numbers).
        """
        per_batch = max(1, self.max_batch_sims // self.exp.adaptation.num_envs)
        results = []
        for start in range(0, len(designs), per_batch):
            results += self._evaluate_batch(designs[start : start + per_batch], seed)
            if progress:
                progress(len(results), len(designs))
        return results

    def _evaluate_batch(self, designs, seed: int) -> list[dict]:
        t_start = time.perf_counter()
        a, e = self.exp.adaptation, self.exp.evaluation
        designs = [np.asarray(d, dtype=float) for d in designs]  # checked by set_designs
        count, n = len(designs), a.num_envs
        timing = Timing()
        env = BatchEnv(
            self.factory,
            count * n,
            commands=e.commands,
            seed=seed,
            groups=count,
            designs=np.repeat(np.stack(designs), n, axis=0),
            nthread=self.nthread,
            backend=self.exp.backend,
            environment=self.exp.environment,
            friction_range=e.foot_friction,
        )
        learners = make_learners(env, count, self.weights, self.exp.training, a, self.device)
        stats = adapt_candidates(self.algorithm, env, learners, a.updates, seed, timing, a.batched)
        adapt_rewards = np.array([[s.mean_reward for s in per] for per in stats])
        signals = self._score(env, learners, e.steps, n, seed, timing)
        wall = time.perf_counter() - t_start
        shares = {"sim": timing.sim_s, "policy": timing.policy_s, "update": timing.update_s}
        shares = {k: t / count for k, t in shares.items()}
        results = []
        for c, design in enumerate(designs):
            part = {k: v[:, c * n : (c + 1) * n] for k, v in signals.items() if v.ndim > 1}
            part["total_mass_kg"] = signals["total_mass_kg"][0, c * n : (c + 1) * n]
            results.append(self._result(design, part, adapt_rewards[c], wall / count, shares))
        return results

    def _result(self, design, part: dict, adapt_rewards, wall_s: float, timing_s: dict) -> dict:
        """One candidate's evaluation line from its environments' signals ``(steps, n)``."""
        diverged = int(part.pop("diverged").sum())
        falls, episodes = fall_count(part.pop("ended"), part["fell"])
        costs = {name: float(np.mean(obj(part))) for name, obj in self.objectives.items()}
        cost, reason = next(iter(costs.values())), None
        if diverged:  # the rollout it was scored on is not the design's: never trust it
            cost = WORST_COST
            reason = f"{diverged} simulation steps diverged while scoring (reset)"
        elif not np.isfinite(cost):
            cost, reason = WORST_COST, "the objective was not finite"
        return {
            "design": design.tolist(),
            "cost": cost,
            "costs": {k: v if np.isfinite(v) else None for k, v in costs.items()},
            "reason": reason,
            "walks": falls <= self.exp.evaluation.max_fall_rate * episodes,
            "metrics": {
                "vel_error_mps": float(part["vel_error_mps"].mean()),
                "yaw_rate_error_rad_s": float(part["yaw_rate_error_rad_s"].mean()),
                "mean_torque_nm": float(np.abs(part["joint_torque_nm"]).mean()),
                "mech_power_w": float(part["mech_power_w"].mean()),
                "falls": falls,
                "episodes": episodes,
                "fall_rate": falls / episodes,
                "adaptation_reward": adapt_rewards.tolist(),
                "total_mass_kg": float(part["total_mass_kg"][0]),
            },
            "wall_s": wall_s,
            "timing_s": timing_s,
        }

    def _score(self, env, learners, steps, n, seed, timing) -> dict[str, np.ndarray]:
        """The adapted policies' mean actions from fresh resets; signals ``(steps, envs, ...)``."""
        env.reseed(seed + 1)
        env.reset()
        record: dict[str, list] = {}

        def act(obs):
            return torch.cat(
                [learner.actor(obs[c * n : (c + 1) * n]) for c, learner in enumerate(learners)]
            )

        def observe(t: Transition) -> None:
            for key, value in env.signals.items():
                record.setdefault(key, []).append(np.array(value, dtype=np.float32))
            record.setdefault("ended", []).append(t.dones.numpy().astype(bool))

        rollout(env, act, steps, observe, timing=timing)
        return {k: np.stack(v) for k, v in record.items()}


def fall_count(ended: np.ndarray, fell: np.ndarray) -> tuple[int, int]:
    """Falls and episodes of a scoring rollout, from its ``(steps, envs)`` episode ends and
    falls: each environment starts one episode, and every end but one on the last step
    starts the next (a fall restarts the robot; a time-out, in a window longer than an
    episode, too)."""
    return int(fell.sum()), int(ended.shape[1] + ended[:-1].sum())


def walks_summary(results: list[dict], max_fall_rate: float) -> dict:
    """The fall gate over several scorings of one design (e.g. one per seed): the share of
    all their episodes that ended in a fall, and whether it stays within the gate (None
    where no scoring counted its episodes)."""
    falls = episodes = 0
    for r in results:
        m = r.get("metrics") or {}
        falls += m.get("falls", 0)
        episodes += m.get("episodes", 0) or 0
    rate = falls / episodes if episodes else None
    return {
        "fall_rate": rate,
        "walks": None if rate is None else rate <= max_fall_rate,
        "max_fall_rate": max_fall_rate,
    }


@dataclass
class EvaluatorSetup:
    """What a worker needs to score candidates, sent to it once: plain data only.

    Called in the worker with its CPU thread budget, it builds the evaluator (its model
    factory compiles and keeps each design's models) and returns the task function. MuJoCo
    gets the whole budget; torch a fixed count under pinned kernels (legforge.numerics).
    """

    experiment: dict
    weights: dict
    objectives: list[dict]  # objective sections; the first is the cost
    observed: dict | None = None  # design name -> (low, high) the policy was trained over
    algorithm: dict | None = None  # the policy's training algorithm (Policy.algorithm_section)

    def __call__(self, threads: int = 0) -> EvaluateTask:
        numerics.fix_scoring_threads(threads)
        exp = experiment_model().model_validate(self.experiment)
        registry = get_registry()
        objectives = {o["type"]: registry.build("objectives", o) for o in self.objectives}
        evaluator = GenerationEvaluator(
            model_factory(exp, observed=self.observed),
            objectives,
            exp,
            self.weights,
            nthread=threads,
            algorithm=registry.build("trainers", self.algorithm) if self.algorithm else None,
        )
        return EvaluateTask(evaluator)


class EvaluateTask:
    """``(designs, seed)`` to the candidates' results, in a worker (designs: ``(D,)`` arrays)."""

    def __init__(self, evaluator: GenerationEvaluator):
        self.evaluator = evaluator

    def __call__(self, item: tuple[list, int]) -> list[dict]:
        designs, seed = item
        return self.evaluator.evaluate(designs, seed=seed)


def split(items: list, parts: int) -> list[list[int]]:
    """Positions of ``items`` in ``parts`` contiguous runs of near-equal length."""
    parts = max(1, min(parts, len(items)))
    bounds = np.linspace(0, len(items), parts + 1).round().astype(int)
    return [list(range(a, b)) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
