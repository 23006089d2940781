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

import numpy as np
import torch

from legforge.learn.ppo import Learner
from legforge.learn.rollout import Cohort, Stats, Timing, Transition, rollout
from legforge.sim.env import BatchEnv

STEADY_AFTER_S = 1.0  # a command held this long is tracked in steady state (issue 15)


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


def adapting(training, adaptation):
    """``training``'s PPO settings with the adaptation's arithmetic (``adaptation.precision``)."""
    return training.model_copy(update={"precision": adaptation.precision})


def runs_batched(batched: bool | str, bf16: bool) -> bool:
    """``adaptation.batched`` resolved: ``auto`` batches where the updates run under bf16 (only
    there do stacked products beat one learner after another)."""
    return bf16 if batched == "auto" else bool(batched)


def make_learners(
    env: BatchEnv, count: int, weights: dict, training, adaptation, device: str = "cpu"
) -> list[Learner]:
    """One PPO per candidate, each on its slice of ``env``, all starting from ``weights``."""
    n = env.num_envs // count
    learners = []
    for c in range(count):
        learner = Learner(
            EnvSlice(env, c, n),
            adapting(training, adaptation),
            adaptation.steps_per_env,
            adaptation.learning_rate,
            device,
        )
        prepare(learner, weights, adaptation.learning_rate, adaptation.parameters)
        learners.append(learner)
    return learners


def prepare(learner: Learner, weights: dict, learning_rate: float, parameters: str = "all") -> None:
    """Reset a learner to ``weights`` with a fresh Adam (our choice, in training as here),
    adapting the actor's ``parameters`` (``adapted_parameters``)."""
    learner.load(weights, optimizer=False)
    learner.reset_optimizer()
    learner.set_learning_rate(learning_rate)
    select_adapted(learner, parameters)


def adapted_parameters(learner: Learner, parameters: str) -> set[str]:
    """The actor tensors an adaptation updates: ``all``; ``head``, the output layer and
    the action std; ``bias``, the first layer's bias (a context vector the observation's
    features are shifted by, as in CAVIA) and the action std. The critic always adapts."""
    actor = learner.alg.actor
    names = {n for n, _ in actor.named_parameters()}
    if parameters == "all":
        return names
    linear = [n for n, m in actor.mlp.named_children() if isinstance(m, torch.nn.Linear)]
    keep = {f"mlp.{linear[-1]}.weight", f"mlp.{linear[-1]}.bias"}
    if parameters == "bias":
        keep = {f"mlp.{linear[0]}.bias"}
    return keep | {n for n in names if n.startswith("distribution.")}


def select_adapted(learner: Learner, parameters: str) -> None:
    """Only ``adapted_parameters`` take gradients; with a subset the actor's observation
    normaliser stays as it is too (the features the fixed layers were trained on)."""
    adapted = adapted_parameters(learner, parameters)
    for name, tensor in learner.alg.actor.named_parameters():
        tensor.requires_grad_(name in adapted)
    normaliser = getattr(learner.alg.actor, "obs_normalizer", None)
    if isinstance(normaliser, torch.nn.Module):
        normaliser.train(parameters == "all")


def adapt_together(
    env: BatchEnv,
    learners: list[Learner],
    updates: int,
    seed: int,
    timing: Timing | None = None,
    batched: bool | str = "auto",
) -> list[list[Stats]]:
    """U PPO updates for every learner on its slice; ``Stats`` per learner per update.
    ``batched``: all learners' updates as one stacked computation (``batched_update``),
    else rsl-rl's ``PPO.update`` one learner after another; ``auto``: batched where the
    updates run under bf16 (only there do stacked products beat one after another)."""
    timing = timing or Timing()
    batched = runs_batched(batched, learners[0].alg.use_mixed_precision)
    cohort = Cohort(env, learners, seed=seed, batched=batched)
    stats = [[] for _ in learners]
    for _ in range(updates):
        before = Timing(timing.sim_s, timing.policy_s, timing.update_s)
        rollout = cohort.collect(learners[0].steps, timing)
        for s, losses in zip(rollout, cohort.update(timing), strict=True):
            s.losses = losses
        share = 1.0 / len(learners)
        for c, s in enumerate(rollout):
            s.sim_s = (timing.sim_s - before.sim_s) * share
            s.policy_s = (timing.policy_s - before.policy_s) * share
            s.update_s = (timing.update_s - before.update_s) * share
            stats[c].append(s)
    return stats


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
        environment=None,
    ):
        self.seed, self.adaptation = seed, adaptation
        self.env = BatchEnv(
            factory,
            adaptation.num_envs,
            commands=commands,
            seed=seed,
            nthread=nthread,
            environment=environment,
        )
        self.learner = Learner(
            self.env,
            adapting(training, adaptation),
            adaptation.steps_per_env,
            adaptation.learning_rate,
            device,
        )

    def adapt(self, weights: dict, design, updates: int | None = None) -> tuple[dict, list[Stats]]:
        updates = self.adaptation.updates if updates is None else updates
        self.env.reseed(self.seed)
        self.env.set_designs(np.tile(np.asarray(design, float), (self.env.num_envs, 1)))
        prepare(self.learner, weights, self.adaptation.learning_rate, self.adaptation.parameters)
        a = self.adaptation
        stats = adapt_together(self.env, [self.learner], updates, self.seed, batched=a.batched)[0]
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
    alive = np.ones(n, dtype=bool)
    fell = np.zeros(n, dtype=bool)
    sums = {k: np.zeros(n) for k in ("reward", "vel", "yaw", "steps", "steady", "steady_steps")}
    held = np.zeros(n)  # how long the command scored at this step had been held, s

    def act(obs):
        held[:] = env.commands.held_s(env.episode_length_buf.numpy()) + env.dt
        return learner.alg.actor(obs)

    def observe(t: Transition) -> bool:
        nonlocal alive
        vel = env.signals["vel_error_mps"]
        steady = alive & (held >= STEADY_AFTER_S)
        sums["reward"] += np.where(alive, t.rewards.numpy(), 0.0)
        sums["vel"] += np.where(alive, vel, 0.0)
        sums["yaw"] += np.where(alive, env.signals["yaw_rate_error_rad_s"], 0.0)
        sums["steps"] += alive
        sums["steady"] += np.where(steady, vel, 0.0)
        sums["steady_steps"] += steady
        fell[:] |= alive & t.extras["fell"]
        alive = alive & ~t.dones.numpy().astype(bool)
        return bool(alive.any())

    rollout(env, act, max_steps, observe)
    steps = np.maximum(sums["steps"], 1)
    steady_steps = sums["steady_steps"].sum()
    return {
        "mean_reward": float((sums["reward"] / steps).mean()),
        "vel_error_mps": float((sums["vel"] / steps).mean()),
        # every step at least STEADY_AFTER_S after a command change, pooled over episodes
        "steady_vel_error_mps": float(sums["steady"].sum() / steady_steps)
        if steady_steps
        else None,
        "yaw_rate_error_rad_s": float((sums["yaw"] / steps).mean()),
        "fall_rate": float(fell.mean()),
        "episodes": int(n),
    }
