"""Fast adaptation and evaluation: one code path for training, evaluation and optimisation.

``adapt_together`` takes U PPO updates (rsl-rl) on T-step rollouts for one or many
candidates sharing one simulation batch, each candidate with its own PPO, optimiser and
torch random stream. ``adapt_candidates`` hands them to the policy's training algorithm
(``TrainingAlgorithm.adapt``, whose default is ``adapt_together``); ``Adapter.adapt`` is
its one-design form, used by ``evaluate``, ``compare`` and ``export``, and the
optimisation's generation evaluator calls it for a whole population at once. Every call
starts from the same random state, so designs are adapted and scored under the same
commands, terrain and seeds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from legforge.api.learning import Stats
from legforge.api.robot import JOINT_ROLES
from legforge.learn.ppo import Cohort, Learner
from legforge.learn.rollout import Timing, Transition, rollout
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
    """One PPO per candidate, each on its slice of ``env``, all starting from ``weights``
    (None: zero actions, the trajectory generator alone)."""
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
        if weights is None:  # the trajectory generator alone (policy: generator)
            learner.zero_actions()
        else:
            prepare(learner, weights, adaptation.learning_rate, adaptation.parameters)
        learners.append(learner)
    return learners


def prepare(learner: Learner, weights: dict, learning_rate: float, parameters: str = "all") -> None:
    """Reset a learner to ``weights`` with a fresh Adam (our choice, in training as here),
    adapting the actor's ``parameters`` (``adapted_parameters``)."""
    learner.load(weights, optimizer=False)
    learner.reset_optimizer()
    learner.set_learning_rate(learning_rate)
    learner.train_only(parameters)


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
    batched = runs_batched(batched, learners[0].bf16)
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


@dataclass
class Adaptation:
    """The ``AdaptationContext`` legforge hands a training algorithm's ``adapt``."""

    env: BatchEnv
    learners: list[Learner]
    updates: int
    seed: int
    timing: Timing | None = None
    batched: bool | str = "auto"

    def ppo(self, updates: int | None = None) -> list[list[Stats]]:
        updates = self.updates if updates is None else updates
        return adapt_together(
            self.env, self.learners, updates, self.seed, self.timing, self.batched
        )


def adapt_candidates(algorithm, env, learners, updates, seed, timing=None, batched="auto"):
    """Every learner adapted to its slice of ``env`` the way the policy's training
    ``algorithm`` adapts (``TrainingAlgorithm.adapt``; None: PPO updates)."""
    ctx = Adaptation(env, learners, updates, seed, timing, batched)
    return ctx.ppo() if algorithm is None else algorithm.adapt(ctx)


class Adapter:
    """Adapts policy weights to one design the policy's algorithm's way (by default U PPO
    updates of T-step rollouts on N envs)."""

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
        backend=None,
    ):
        self.seed, self.adaptation = seed, adaptation
        self.env = BatchEnv(
            factory,
            adaptation.num_envs,
            commands=commands,
            seed=seed,
            nthread=nthread,
            environment=environment,
            backend=backend,
        )
        self.learner = Learner(
            self.env,
            adapting(training, adaptation),
            adaptation.steps_per_env,
            adaptation.learning_rate,
            device,
        )

    def adapt(
        self, weights: dict, design, updates: int | None = None, algorithm=None
    ) -> tuple[dict, list[Stats]]:
        """``weights`` adapted to ``design`` as ``algorithm`` (the policy's training
        algorithm, ``Policy.algorithm``) adapts; None: PPO updates."""
        updates = self.adaptation.updates if updates is None else updates
        self.env.reseed(self.seed)
        self.env.set_designs(np.tile(np.asarray(design, float), (self.env.num_envs, 1)))
        prepare(self.learner, weights, self.adaptation.learning_rate, self.adaptation.parameters)
        a = self.adaptation
        stats = adapt_candidates(
            algorithm, self.env, [self.learner], updates, self.seed, batched=a.batched
        )[0]
        self.learner.refresh_obs()
        return self.learner.state(), stats


def evaluate_policy(
    learner: Learner, env: BatchEnv, design, *, max_steps: int, seed: int = 0
) -> dict:
    """One episode per environment (up to ``max_steps``), deterministic actions.

    Returns mean reward per step, mean velocity tracking error (m/s), fall rate, and how
    the joints worked: RMS torque and speed per joint role (``JOINT_ROLES``, the mean over
    legs) and the mean positive mechanical power (W), over the steps the robots walked.
    """
    n = env.num_envs
    legs = len(env.robot.legs)
    joints = {k: np.zeros(len(JOINT_ROLES)) for k in ("torque_sq", "speed_sq")}
    power_w = 0.0
    env.reseed(seed)
    env.set_designs(np.tile(np.asarray(design, float), (n, 1)))
    alive = np.ones(n, dtype=bool)
    fell = np.zeros(n, dtype=bool)
    sums = {k: np.zeros(n) for k in ("reward", "vel", "yaw", "steps", "steady", "steady_steps")}
    held = np.zeros(n)  # how long the command scored at this step had been held, s

    def act(obs):
        held[:] = env.commands.held_s(env.episode_length_buf.numpy()) + env.dt
        return learner.actor(obs)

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
        tau, qd = env.signals["joint_torque_nm"][alive], env.signals["joint_speed_rad_s"][alive]
        joints["torque_sq"] += (tau**2).reshape(-1, legs, len(JOINT_ROLES)).sum(axis=(0, 1))
        joints["speed_sq"] += (qd**2).reshape(-1, legs, len(JOINT_ROLES)).sum(axis=(0, 1))
        nonlocal power_w
        power_w += float(np.maximum(tau * qd, 0.0).sum())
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
        "joint_torque_rms_nm": _per_role(joints["torque_sq"], sums["steps"].sum() * legs),
        "joint_speed_rms_rad_s": _per_role(joints["speed_sq"], sums["steps"].sum() * legs),
        "mech_power_w": power_w / max(sums["steps"].sum(), 1),
    }


def _per_role(sum_sq: np.ndarray, count: float) -> dict[str, float]:
    return {
        role: float(np.sqrt(s / max(count, 1))) for role, s in zip(JOINT_ROLES, sum_sq, strict=True)
    }
