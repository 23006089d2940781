"""The learning contract: what a training algorithm sees of a training and of an adaptation.

A ``TrainingAlgorithm`` (``legforge.api.contracts``) gets a ``TrainingContext`` at each
iteration and an ``AdaptationContext`` wherever its policy is adapted to a design (an
optimisation's scoring, ``evaluate --adapt``, ``compare``, ``export``, ``verify``). Both
hand it ``Learner``s: a policy, its critic and its optimiser, behind the methods below;
how they learn (rsl-rl's PPO) stays inside legforge.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

PARAMETER_SETS = ("all", "head", "bias")
"""What an adaptation may update (``Learner.train_only``): every actor tensor; the output
layer and the action std; the first layer's bias (a context vector, as CAVIA) and the std."""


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

    def add(self, other: Stats) -> None:
        """Accumulate ``other`` (its sums; ``mean_over`` turns the means back into means)."""
        for key in ("samples", "mean_reward", "vel_error_mps", "episodes", "falls"):
            setattr(self, key, getattr(self, key) + getattr(other, key))
        for key in ("sim_s", "policy_s", "update_s"):
            setattr(self, key, getattr(self, key) + getattr(other, key))
        for k, v in other.losses.items():
            self.losses[k] = self.losses.get(k, 0.0) + v

    def mean_over(self, parts: int) -> Stats:
        """These accumulated stats as the means over ``parts`` rollouts."""
        self.mean_reward /= parts
        self.vel_error_mps /= parts
        self.losses = {k: v / parts for k, v in self.losses.items()}
        return self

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


class Learner(Protocol):
    """One policy with its critic and optimiser, on its own share of the environments."""

    steps: int
    """Control steps per environment in one rollout."""

    def iteration(self) -> Stats:
        """One rollout of ``steps`` per environment and one update of the trainable tensors."""

    def state(self) -> dict:
        """``{"actor": ..., "critic": ..., "optimizer": ...}``: tensors by name (copies)."""

    def load(self, state: dict, optimizer: bool = True) -> None:
        """Take the weights of ``state`` (and its optimiser state, where ``optimizer``)."""

    def reset_optimizer(self) -> None:
        """A fresh optimiser (no moments)."""

    def set_learning_rate(self, lr: float) -> None: ...

    def refresh_obs(self) -> None:
        """Read the observations again after the environments were changed (new designs)."""

    def parameter_names(self) -> dict[str, set[str]]:
        """The trainable tensors' names, ``{"actor": ..., "critic": ...}``."""

    def train_only(self, parameters: str) -> None:
        """Only the actor tensors of ``parameters`` (``PARAMETER_SETS``) take gradients
        from now on; the critic always does."""


class TrainingEnv(Protocol):
    """The training's batched environments, as an algorithm drives them."""

    num_envs: int
    max_episode_length: int
    redraw_designs: Callable[[np.ndarray], np.ndarray] | None
    """Where set, each robot's next design at its episode's end, from uniforms ``(n, D)``."""

    def set_designs(self, designs: np.ndarray) -> None:
        """Every robot onto its row of ``designs (num_envs, D)``, reset."""

    def state_dict(self) -> dict:
        """Every environment as it is now (physics, designs, commands, episode clocks and
        random streams): what ``TrainingContext.adapt(..., start=)`` goes on from."""


class TrainingContext(Protocol):
    """One training, as ``TrainingAlgorithm.iteration`` sees it."""

    exp: Any
    """The validated experiment (``exp.training``: the common keys and the algorithm's)."""
    env: TrainingEnv
    learner: Learner
    rng: np.random.Generator
    """The run's random stream (checkpointed): draw every random choice from it."""
    iteration: int

    def sample_designs(self, n: int) -> np.ndarray:
        """``n`` designs drawn uniformly from the design space, ``(n, D)``."""

    def designs_at(self, u: np.ndarray) -> np.ndarray:
        """The designs at uniforms ``u (n, D)`` in [0, 1) of the design space's box."""

    def adapt(
        self,
        weights: dict,
        design: np.ndarray,
        updates: int,
        learning_rate: float,
        start: dict | None = None,
    ):
        """Every robot onto ``design``, reset (or, with ``start``, an ``env.state_dict()``,
        the environments put back as they were, their episodes going on); the learner from
        ``weights`` with a fresh optimiser, adapting what ``exp.adaptation.parameters``
        names, takes ``updates`` updates (the scoring's adaptation). Returns their
        ``Stats``; the adapted weights are ``learner.state()``."""


class AdaptationContext(Protocol):
    """Candidates being adapted to their designs: one learner each, all starting from the
    policy's weights with a fresh optimiser, on one batch of environments."""

    learners: list[Learner]
    updates: int
    """The experiment's ``adaptation.updates`` (or ``evaluate --adapt N``)."""
    seed: int

    def ppo(self, updates: int | None = None) -> list[list[Stats]]:
        """``updates`` (default: ``self.updates``) rollouts and PPO updates of every learner
        at once; ``Stats`` per learner per update."""
