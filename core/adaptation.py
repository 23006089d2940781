"""Fast adaptation and evaluation: one code path for training, evaluation and optimisation.

``Adapter.adapt``: given policy weights and a design, take U PPO updates on T-step
rollouts from N environments of that design, and return the adapted weights and
the statistics of each update. Every call starts from the same random state, so
two designs are adapted and scored under the same commands, terrain and seeds.
"""

from __future__ import annotations

import numpy as np
import torch

from legforge.env import BatchEnv
from legforge.learning import Learner, Stats


class Adapter:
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
        n = self.env.num_envs
        self.env.reseed(self.seed)
        torch.manual_seed(self.seed)
        self.env.set_designs(np.tile(np.asarray(design, float), (n, 1)))
        self.learner.load(weights, optimizer=False)
        self.learner.reset_optimizer()  # our choice: a fresh Adam per adaptation, as in training
        self.learner.set_learning_rate(self.adaptation.learning_rate)
        self.learner.refresh_obs()
        stats = [self.learner.iteration() for _ in range(updates)]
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
