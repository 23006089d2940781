"""Fast adaptation and evaluation: one code path for training, evaluation and optimisation.

``adapt_together`` takes U PPO updates (rsl-rl) on T-step rollouts for one or many
candidates sharing one simulation batch, each candidate with its own PPO, optimiser and
torch random stream; ``Adapter.adapt`` is its one-design form, used by ``evaluate``,
``compare`` and meta-training's inner updates, and the optimisation's generation
evaluator calls it for a whole population at once. Every call starts from the same
random state, so designs are adapted and scored under the same commands, terrain and
seeds.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import torch

from legforge.learn.ppo import Learner, Stats
from legforge.sim.env import BatchEnv


@dataclass
class Timing:
    sim_s: float = 0.0
    policy_s: float = 0.0
    update_s: float = 0.0


class EnvSlice:
    """What rsl-rl's PPO needs to size itself: one candidate's share of the batch."""

    def __init__(self, env: BatchEnv, index: int, size: int):
        self.env, self.sl = env, slice(index * size, (index + 1) * size)
        self.num_envs, self.num_actions = size, env.num_actions
        self.max_episode_length = env.max_episode_length
        self.episode_length_buf = env.episode_length_buf[self.sl]
        self.device, self.cfg = env.device, env.cfg

    def get_observations(self):
        return self.env.get_observations()[self.sl]


class _rng:
    """Run a block on candidate ``c``'s own torch random stream."""

    def __init__(self, states, c):
        self.states, self.c = states, c

    def __enter__(self):
        self.saved = torch.get_rng_state()
        torch.set_rng_state(self.states[self.c])

    def __exit__(self, *exc):
        self.states[self.c] = torch.get_rng_state()
        torch.set_rng_state(self.saved)


def make_learners(
    env: BatchEnv, count: int, weights: dict, training, adaptation, device: str = "cpu"
) -> list[Learner]:
    """One PPO per candidate, each on its slice of ``env``, all starting from ``weights``."""
    n = env.num_envs // count
    learners = []
    for c in range(count):
        learner = Learner(
            EnvSlice(env, c, n),
            training,
            adaptation.steps_per_env,
            adaptation.learning_rate,
            device,
        )
        prepare(learner, weights, adaptation.learning_rate)
        learners.append(learner)
    return learners


def prepare(learner: Learner, weights: dict, learning_rate: float) -> None:
    """Reset a learner to ``weights`` with a fresh Adam (our choice, in training as here)."""
    learner.load(weights, optimizer=False)
    learner.reset_optimizer()
    learner.set_learning_rate(learning_rate)


def adapt_together(
    env: BatchEnv, learners: list[Learner], updates: int, seed: int, timing: Timing | None = None
) -> list[list[Stats]]:
    """U PPO updates for every learner on its slice; ``Stats`` per learner per update."""
    timing = timing or Timing()
    rng_states = [torch.Generator().manual_seed(seed).get_state() for _ in learners]
    stats = [[] for _ in learners]
    for _ in range(updates):
        before = Timing(timing.sim_s, timing.policy_s, timing.update_s)
        rollout = _collect(env, learners, rng_states, timing)
        for c, learner in enumerate(learners):
            t0 = time.perf_counter()
            with _rng(rng_states, c):
                rollout[c].losses = learner.alg.update()
            timing.update_s += time.perf_counter() - t0
        share = 1.0 / len(learners)
        for c, s in enumerate(rollout):
            s.sim_s = (timing.sim_s - before.sim_s) * share
            s.policy_s = (timing.policy_s - before.policy_s) * share
            s.update_s = (timing.update_s - before.update_s) * share
            stats[c].append(s)
    return stats


def _collect(env, learners, rng_states, timing) -> list[Stats]:
    """T steps of stochastic rollouts for every learner, into each one's rsl-rl storage."""
    n = env.num_envs // len(learners)
    steps = learners[0].steps
    obs = env.get_observations()
    out = [Stats(samples=steps * n) for _ in learners]
    with torch.inference_mode():
        for _ in range(steps):
            t0 = time.perf_counter()
            actions = []
            for c, learner in enumerate(learners):
                with _rng(rng_states, c):
                    actions.append(learner.alg.act(obs[c * n : (c + 1) * n]))
            t1 = time.perf_counter()
            obs, rewards, dones, extras = env.step(torch.cat(actions))
            t2 = time.perf_counter()
            vel = env.signals["vel_error_mps"]
            for c, learner in enumerate(learners):
                sl = slice(c * n, (c + 1) * n)
                learner.alg.process_env_step(
                    obs[sl], rewards[sl], dones[sl], {"time_outs": extras["time_outs"][sl]}
                )
                s = out[c]
                s.mean_reward += float(rewards[sl].mean()) / steps
                s.vel_error_mps += float(vel[sl].mean()) / steps
                s.episodes += int(dones[sl].sum())
                s.falls += int(extras["fell"][sl].sum())
            timing.policy_s += (t1 - t0) + (time.perf_counter() - t2)
            timing.sim_s += t2 - t1
        t0 = time.perf_counter()
        for c, learner in enumerate(learners):
            learner.alg.compute_returns(obs[c * n : (c + 1) * n])
        timing.policy_s += time.perf_counter() - t0
    return out


class Adapter:
    """Adapts policy weights to one design: U PPO updates of T-step rollouts on N envs."""

    def __init__(
        self,
        factory,
        training,
        adaptation,
        commands,
        seed: int = 0,
        device: str = "cpu",
        nthread: int = 0,
    ):
        self.seed, self.adaptation = seed, adaptation
        self.env = BatchEnv(
            factory, adaptation.num_envs, commands=commands, seed=seed, nthread=nthread
        )
        self.learner = Learner(
            self.env, training, adaptation.steps_per_env, adaptation.learning_rate, device
        )

    def adapt(self, weights: dict, design, updates: int | None = None) -> tuple[dict, list[Stats]]:
        updates = self.adaptation.updates if updates is None else updates
        self.env.reseed(self.seed)
        self.env.set_designs(np.tile(np.asarray(design, float), (self.env.num_envs, 1)))
        prepare(self.learner, weights, self.adaptation.learning_rate)
        stats = adapt_together(self.env, [self.learner], updates, self.seed)[0]
        self.learner.refresh_obs()
        return self.learner.state(), stats


def evaluate_policy(
    learner: Learner, env: BatchEnv, design, *, max_steps: int, seed: int = 0
) -> dict:
    """One episode per environment (up to ``max_steps``), deterministic actions.

    Returns mean reward per step, mean velocity tracking error (m/s), fall rate.
    """
    n = env.num_envs
    env.reseed(seed)
    env.set_designs(np.tile(np.asarray(design, float), (n, 1)))
    obs = env.get_observations()
    alive = np.ones(n, dtype=bool)
    fell = np.zeros(n, dtype=bool)
    reward_sum, vel_sum, steps = np.zeros(n), np.zeros(n), np.zeros(n)
    for _ in range(max_steps):
        actions = learner.act_deterministic(obs)
        obs, rewards, dones, extras = env.step(actions)
        reward_sum += np.where(alive, rewards.numpy(), 0.0)
        vel_sum += np.where(alive, env.signals["vel_error_mps"], 0.0)
        steps += alive
        fell |= alive & extras["fell"]
        alive &= ~dones.numpy().astype(bool)
        if not alive.any():
            break
    steps = np.maximum(steps, 1)
    return {
        "mean_reward": float((reward_sum / steps).mean()),
        "vel_error_mps": float((vel_sum / steps).mean()),
        "fall_rate": float(fell.mean()),
        "episodes": int(n),
    }
