"""PPO from rsl-rl, sized for one environment, with the state handling MAML needs.

rsl-rl's ``PPO`` and ``MLPModel`` do the PPO work (rollout storage, GAE, clipped
surrogate, Adam). legforge adds what rsl-rl lacks: taking and restoring the
weights and optimiser state around inner updates, and timing each part.
"""

from __future__ import annotations

import contextlib
import copy
import io
import time
from dataclasses import dataclass, field

import torch
from rsl_rl.algorithms import PPO


def resolve_device(name: str) -> str:
    """``auto``: CUDA where present, else the CPU (the tested path)."""
    if name == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    return name


def ppo_config(training, steps: int, learning_rate: float | None = None) -> dict:
    """The rsl-rl runner-style config (a fresh dict each call: rsl-rl mutates what it gets)."""
    hidden = list(training.hidden_dims)
    return {
        "algorithm": {
            "class_name": "PPO",
            "num_learning_epochs": training.num_learning_epochs,
            "num_mini_batches": training.num_mini_batches,
            "clip_param": training.clip_param,
            "gamma": training.gamma,
            "lam": training.lam,
            "value_loss_coef": 1.0,
            "entropy_coef": training.entropy_coef,
            "learning_rate": learning_rate or training.learning_rate,
            "max_grad_norm": 1.0,
            "schedule": "fixed",  # the paper's fixed Adam step
            "desired_kl": 0.01,
        },
        "actor": {
            "class_name": "MLPModel",
            "hidden_dims": hidden,
            "activation": "elu",
            "obs_normalization": True,
            "distribution_cfg": {
                "class_name": "GaussianDistribution",
                "init_std": training.init_noise_std,
            },
        },
        "critic": {
            "class_name": "MLPModel",
            "hidden_dims": hidden,
            "activation": "elu",
            "obs_normalization": True,
        },
        "obs_groups": {"actor": ["policy"], "critic": ["policy"]},
        "num_steps_per_env": steps,
        "multi_gpu": None,
    }


@dataclass
class Stats:
    """What one rollout (and its update) measured."""

    samples: int = 0
    mean_reward: float = 0.0
    vel_error_mps: float = 0.0
    episodes: int = 0
    falls: int = 0
    sim_s: float = 0.0
    policy_s: float = 0.0
    update_s: float = 0.0
    losses: dict = field(default_factory=dict)

    @property
    def fall_rate(self) -> float:
        return self.falls / self.episodes if self.episodes else 0.0

    def as_dict(self) -> dict:
        return {
            "samples": self.samples,
            "mean_reward": self.mean_reward,
            "vel_error_mps": self.vel_error_mps,
            "fall_rate": self.fall_rate,
            "episodes": self.episodes,
            "sim_s": self.sim_s,
            "policy_s": self.policy_s,
            "update_s": self.update_s,
            **{f"loss_{k}": v for k, v in self.losses.items()},
        }


class Learner:
    """An rsl-rl PPO for ``env`` with ``steps``-step rollouts."""

    def __init__(
        self, env, training, steps: int, learning_rate: float | None = None, device: str = "cpu"
    ):
        self.env, self.steps, self.device = env, steps, device
        cfg = ppo_config(training, steps, learning_rate)
        with contextlib.redirect_stdout(io.StringIO()):  # rsl-rl prints the models
            self.alg = PPO.construct_algorithm(env.get_observations(), env, cfg, device)
        self.alg.train_mode()
        self.obs = env.get_observations().to(device)

    # --- weights and optimiser state ---------------------------------------------------

    def state(self) -> dict:
        """A detached copy of actor, critic (normalisers included) and optimiser state."""
        return {
            "actor": {k: v.detach().clone() for k, v in self.alg.actor.state_dict().items()},
            "critic": {k: v.detach().clone() for k, v in self.alg.critic.state_dict().items()},
            "optimizer": copy.deepcopy(self.alg.optimizer.state_dict()),
        }

    def load(self, state: dict, optimizer: bool = True) -> None:
        self.alg.actor.load_state_dict(state["actor"])
        self.alg.critic.load_state_dict(state["critic"])
        if optimizer and state.get("optimizer") is not None:
            self.alg.optimizer.load_state_dict(state["optimizer"])
        self.set_learning_rate(self.alg.learning_rate)

    def reset_optimizer(self) -> None:
        self.alg.optimizer.state.clear()

    def set_learning_rate(self, lr: float) -> None:
        self.alg.learning_rate = lr
        for group in self.alg.optimizer.param_groups:
            group["lr"] = lr

    def refresh_obs(self) -> None:
        """Take the env's current observations (after it reset or changed designs)."""
        self.obs = self.env.get_observations().to(self.device)

    # --- rollouts and updates ----------------------------------------------------------

    def collect(self) -> Stats:
        """One ``steps``-step rollout with the current policy, into rsl-rl's storage."""
        stats = Stats()
        reward_sum = vel_sum = 0.0
        obs = self.obs
        with torch.inference_mode():
            for _ in range(self.steps):
                t0 = time.perf_counter()
                actions = self.alg.act(obs)
                t1 = time.perf_counter()
                obs, rewards, dones, extras = self.env.step(actions)
                t2 = time.perf_counter()
                self.alg.process_env_step(obs, rewards, dones, extras)
                stats.policy_s += (t1 - t0) + (time.perf_counter() - t2)
                stats.sim_s += t2 - t1
                reward_sum += float(rewards.mean())
                vel_sum += float(self.env.signals["vel_error_mps"].mean())
                stats.episodes += int(dones.sum())
                stats.falls += int(extras["fell"].sum())
            t0 = time.perf_counter()
            self.alg.compute_returns(obs)
            stats.policy_s += time.perf_counter() - t0
        self.obs = obs
        stats.samples = self.steps * self.env.num_envs
        stats.mean_reward = reward_sum / self.steps
        stats.vel_error_mps = vel_sum / self.steps
        return stats

    def update(self, stats: Stats) -> Stats:
        t0 = time.perf_counter()
        stats.losses = self.alg.update()
        stats.update_s = time.perf_counter() - t0
        return stats

    def iteration(self) -> Stats:
        return self.update(self.collect())

    def act_deterministic(self, obs) -> torch.Tensor:
        with torch.inference_mode():
            return self.alg.actor(obs)


def parameter_names(learner: Learner) -> dict[str, set[str]]:
    """Names of the trainable tensors (not the normaliser buffers) of actor and critic."""
    return {
        "actor": {n for n, _ in learner.alg.actor.named_parameters()},
        "critic": {n for n, _ in learner.alg.critic.named_parameters()},
    }
