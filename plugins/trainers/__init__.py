"""Built-in training algorithms: ``specialised``, ``naive`` and ``fomaml`` (the paper's MAML).

- specialised: PPO on the nominal design;
- naive: PPO with each environment's design drawn uniformly from the design space, drawn
  anew at each of its episode ends (``redraw: episode_end``; so episodes are not cut short
  and their ends stay spread) or for all robots together every episode's worth of
  iterations (``redraw: together``, before 2026-12);
- reptile: each outer update samples M designs; for each, from theta, K inner PPO updates
  (a fresh Adam, the scoring's adaptation) to theta_i; theta moves by beta times the mean
  of (theta_i - theta) (Nichol et al. 2018), so it moves towards weights that adapt well;
- fomaml: each outer update samples M designs; for each, from theta, take the inner PPO
  update(s) to theta_i' (a fresh Adam, as adaptation does), collect fresh rollouts with
  theta_i' and take one more PPO update to theta_i''; theta moves by beta times the mean of
  (theta_i'' - theta_i'): the post-adaptation PPO step, computed at theta_i', applied to
  theta (first-order MAML). Normaliser statistics are taken from the last task.

Registered through the ``legforge`` entry-point group like any third-party plugin, and
written, like one, against ``legforge.api`` alone. Each adapts its policies the default
way (``TrainingAlgorithm.adapt``: the experiment's PPO updates).
"""

from __future__ import annotations

from typing import Literal

import torch
from pydantic import Field, model_validator

from legforge import hookimpl
from legforge.api import PluginConfig, Stats, TrainingAlgorithm, TrainingContext
from legforge.plugins.trainers.replay import DesignReplay, fall_score
from legforge.plugins.trainers.slots import TaskSlots


class Specialised(TrainingAlgorithm):
    """PPO on one design: the experiment's nominal design (``robot.design``'s nominal values)."""

    name = "specialised"

    def iteration(self, run: TrainingContext) -> Stats:
        return run.learner.iteration()


class NaiveConfig(PluginConfig):
    redraw: Literal["episode_end", "together"] = Field(
        "episode_end",
        description="When a robot's design is drawn anew: at each of its own episode ends "
        "(episodes never cut short), or for all robots together every episode's worth of "
        "iterations (every episode cut short then, all ending at once).",
    )


class Naive(TrainingAlgorithm):
    """PPO over the design space: each robot's design drawn uniformly, anew every episode."""

    name = "naive"
    Config = NaiveConfig

    def start(self, run: TrainingContext) -> None:
        self._draw(run)

    def resumed(self, run: TrainingContext) -> None:
        self._draw(run)

    def _draw(self, run: TrainingContext) -> None:
        run.env.set_designs(run.sample_designs(run.env.num_envs))
        run.learner.refresh_obs()

    def iteration(self, run: TrainingContext) -> Stats:
        if self.config.redraw == "episode_end":
            if run.env.redraw_designs is None:  # a new or a resumed run
                run.env.redraw_designs = run.designs_at
        else:
            per_episode = max(1, run.env.max_episode_length // run.exp.training.steps_per_env)
            if run.iteration > 0 and run.iteration % per_episode == 0:
                self._draw(run)
        return run.learner.iteration()


class MetaConfig(PluginConfig):
    meta_batch: int = Field(5, ge=1, description="Designs sampled per outer update (M).")
    inner_steps: int = Field(1, ge=1, description="Inner PPO updates per design.")
    inner_learning_rate: float = Field(5e-4, gt=0, description="Adam step of the inner updates.")
    outer_step: float = Field(
        1.0, gt=0, description="Outer step size beta applied to the aggregated meta-gradient."
    )
    design_sampling: Literal["uniform", "replay"] = Field(
        "uniform",
        description="Where each task's design comes from: uniform over the design space, or "
        "replay: prioritised design replay (Jiang et al. 2021's level replay), which draws "
        "designs the policy falls on more often (plugins/trainers/replay.py).",
    )
    replay_buffer: int = Field(32, ge=1, description="Designs the replay keeps, with scores.")
    replay_probability: float = Field(
        0.5, ge=0, le=1, description="Share of tasks replayed once the buffer is full."
    )
    replay_temperature: float = Field(
        0.3, gt=0, description="Rank prioritisation temperature (lower: the worst designs more)."
    )
    task_episodes: Literal["reset", "continue"] = Field(
        "reset",
        description="Where a task's robots start: reset onto its design (each task trains "
        "on an episode's first inner_steps x steps_per_env steps), or continue: each of the "
        "meta_batch task slots keeps its design for redraw_every outer updates and its "
        "robots' episodes go on from one outer update to the next, so that the inner "
        "updates see whole episodes, as the scoring does (plugins/trainers/slots.py).",
    )
    redraw_every: int = Field(
        4, ge=1, description="With task_episodes: continue, outer updates a slot keeps its design."
    )

    @model_validator(mode="after")
    def _one_way_to_draw_tasks(self):
        if self.task_episodes == "continue" and self.design_sampling == "replay":
            raise ValueError(
                "task_episodes: continue keeps each task slot's design for redraw_every "
                "outer updates; it does not combine with design_sampling: replay (use one)"
            )
        return self


class MetaAlgorithm(TrainingAlgorithm):
    """What the meta-learners share: their options and, with ``design_sampling: replay``,
    the buffer of designs (checkpointed)."""

    Config = MetaConfig

    def __init__(self, config: MetaConfig | None = None):  # as Plugin's
        super().__init__(config)
        c = self.config
        self.replay = (
            DesignReplay(c.replay_buffer, c.replay_probability, c.replay_temperature)
            if c.design_sampling == "replay"
            else None
        )
        self.slots = (
            TaskSlots(c.meta_batch, c.redraw_every) if c.task_episodes == "continue" else None
        )

    def state_dict(self) -> dict:
        state = {"replay": self.replay.state_dict()} if self.replay is not None else {}
        return state | ({"slots": self.slots.state_dict()} if self.slots is not None else {})

    def load_state_dict(self, state: dict) -> None:
        if self.replay is not None:
            self.replay.load_state_dict(state.get("replay", {}))
        if self.slots is not None:
            self.slots.load_state_dict(state.get("slots", {}))


def _tasks(run: TrainingContext, meta: MetaAlgorithm):
    """One outer update's designs, each one's replay-buffer slot (-1: none) and the state
    its robots go on from (None: reset onto it)."""
    m_tasks = meta.config.meta_batch
    designs, buffer_slots, starts = run.sample_designs(m_tasks), [-1] * m_tasks, [None] * m_tasks
    if meta.replay is not None:
        designs, buffer_slots = meta.replay.draw(run.rng, designs)
    elif meta.slots is not None:
        designs, starts = meta.slots.draw(designs)
    return designs, buffer_slots, starts


def meta_update(run: TrainingContext, meta: MetaAlgorithm, task_step) -> Stats:
    """One outer update: for each of M designs (uniform, drawn by the replay, or the task
    slots' with their episodes under way), K inner PPO updates from theta (the scoring's
    adaptation: a fresh Adam); ``task_step(theta, adapted) -> (start, end)`` says which
    displacement of that task moves theta; theta += beta * mean(end - start). Normaliser
    statistics are taken from the last task."""
    config, replay, slots = meta.config, meta.replay, meta.slots
    designs, buffer_slots, starts = _tasks(run, meta)
    learner = run.learner
    theta = learner.state()
    names = learner.parameter_names()
    deltas = {
        part: {k: torch.zeros_like(theta[part][k]) for k in names[part]}
        for part in ("actor", "critic")
    }
    total = Stats()
    m_tasks = config.meta_batch
    for m, design in enumerate(designs):
        inner = run.adapt(
            theta, design, config.inner_steps, config.inner_learning_rate, start=starts[m]
        )
        for s in inner:
            total.add(s)
        if replay is not None:
            replay.record(design, buffer_slots[m], fall_score(inner))
        start, end = task_step(theta, learner.state(), total)
        if slots is not None:  # after the task's last rollout (FOMAML takes one more)
            slots.record(m, run.env.state_dict())
        for part in ("actor", "critic"):
            for k in names[part]:
                deltas[part][k] += (end[part][k] - start[part][k]) / m_tasks
    new = learner.state()
    for part in ("actor", "critic"):
        for k in names[part]:
            new[part][k] = theta[part][k] + config.outer_step * deltas[part][k]
    learner.train_only("all")
    learner.load(new, optimizer=False)
    return total


class FOMAML(MetaAlgorithm):
    """First-order MAML (the paper's meta-learner): theta moves by the post-adaptation steps."""

    name = "fomaml"
    cuts_episodes = True  # each task resets every robot onto its design

    def iteration(self, run: TrainingContext) -> Stats:
        learner = run.learner

        def post_adaptation_step(theta, adapted, total):
            learner.train_only("all")  # the outer gradient reaches every tensor
            learner.set_learning_rate(run.exp.training.learning_rate)
            total.add(learner.iteration())  # a fresh rollout with theta_i', one PPO step
            return adapted, learner.state()

        total = meta_update(run, self, post_adaptation_step)
        return total.mean_over(self.config.meta_batch * (self.config.inner_steps + 1))


class Reptile(MetaAlgorithm):
    """Reptile: theta moves towards the weights K inner PPO updates adapt it to, per design."""

    name = "reptile"
    cuts_episodes = True

    def iteration(self, run: TrainingContext) -> Stats:
        total = meta_update(run, self, lambda theta, adapted, total: (theta, adapted))
        return total.mean_over(self.config.meta_batch * self.config.inner_steps)


@hookimpl
def register_trainers(register):
    for cls in (Specialised, Naive, FOMAML, Reptile):
        register(cls)
