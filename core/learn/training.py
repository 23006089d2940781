"""``legforge train``: specialised, naive and meta-trained (first-order MAML) policies.

- specialised: PPO on the nominal design;
- naive: PPO with each environment's design drawn uniformly from the design space,
  drawn anew every ``episode`` worth of iterations (so episodes are not cut short);
- meta: each outer update samples M designs; for each, from theta, take the inner PPO
  update(s) to theta_i' (a fresh Adam, as adaptation does), collect fresh rollouts with
  theta_i' and take one more PPO update to theta_i''; theta moves by beta times the mean of
  (theta_i'' - theta_i'): the post-adaptation PPO step, computed at theta_i', applied to
  theta (first-order MAML). Normaliser statistics are taken from the last task.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import yaml

from legforge.api.errors import UserError
from legforge.learn.adaptation import adapt_together, prepare
from legforge.learn.checkpoints import load_checkpoint, save_checkpoint
from legforge.learn.ppo import Learner, Stats, parameter_names, resolve_device
from legforge.sim.builders import model_factory, training_terrains
from legforge.sim.env import BatchEnv

MODES = ("specialised", "naive", "meta")
CURRICULUM_LEVELS = 10


@dataclass
class IterationReport:
    iteration: int
    total: int
    stats: Stats
    wall_s: float
    elapsed_s: float
    start: int = 0  # the iteration this process started from (a resume)


def sample_designs(factory, rng: np.random.Generator, n: int) -> np.ndarray:
    low = np.array([d.low for d in factory.dims])
    high = np.array([d.high for d in factory.dims])
    return rng.uniform(low, high, (n, len(factory.dims)))


def experiment_dict(exp) -> dict:
    return exp.model_dump(mode="json")


class Trainer:
    def __init__(self, exp, mode: str, run_dir: Path, *, resume: dict | None = None):
        if mode not in MODES:
            raise UserError(f"--mode {mode}: choose one of {', '.join(MODES)}.")
        self.exp, self.mode, self.run_dir = exp, mode, Path(run_dir)
        t = exp.training
        self.device = resolve_device(t.device)
        terrains = training_terrains(exp)
        levels = 0 if all(s.type == "flat" for s in terrains) else CURRICULUM_LEVELS
        self.factory = model_factory(exp, curriculum_levels=levels, sections=terrains)
        self.rng = np.random.default_rng(exp.seed)
        torch.manual_seed(exp.seed)
        # meta tasks reset every robot when they change designs, so episodes never reach
        # their end, where the curriculum moves robots: meta training draws rows uniformly
        self.env = BatchEnv(
            self.factory,
            t.num_envs,
            commands=t.commands,
            seed=exp.seed,
            curriculum=levels > 0 and mode != "meta",
        )
        self.learner = Learner(self.env, t, t.steps_per_env, device=self.device)
        self.iteration = 0
        self.samples = 0
        if mode == "naive":
            self.env.set_designs(sample_designs(self.factory, self.rng, t.num_envs))
            self.learner.refresh_obs()
        if resume is not None:
            self._restore(resume)
        elif t.init_policy is not None:
            self._initialise(t.init_policy)

    # --- one iteration per mode -------------------------------------------------------

    def _plain_iteration(self) -> Stats:
        t = self.exp.training
        per_episode = max(1, self.env.max_episode_length // t.steps_per_env)
        if self.mode == "naive" and self.iteration > 0 and self.iteration % per_episode == 0:
            self.env.set_designs(sample_designs(self.factory, self.rng, t.num_envs))
            self.learner.refresh_obs()
        return self.learner.iteration()

    def _meta_iteration(self) -> Stats:
        t, meta = self.exp.training, self.exp.training.meta
        learner = self.learner
        theta = learner.state()
        names = parameter_names(learner)
        deltas = {
            part: {k: torch.zeros_like(theta[part][k]) for k in names[part]}
            for part in ("actor", "critic")
        }
        total = Stats()
        for design in sample_designs(self.factory, self.rng, meta.meta_batch):
            self.env.set_designs(np.tile(design, (t.num_envs, 1)))
            prepare(learner, theta, meta.inner_learning_rate)
            seed = int(self.rng.integers(2**31))
            for s in adapt_together(self.env, [learner], meta.inner_steps, seed)[0]:
                _accumulate(total, s)
            learner.refresh_obs()
            adapted = learner.state()
            learner.set_learning_rate(t.learning_rate)
            _accumulate(total, learner.iteration())  # post-adaptation rollout and PPO step
            post = learner.state()
            for part in ("actor", "critic"):
                for k in names[part]:
                    deltas[part][k] += (post[part][k] - adapted[part][k]) / meta.meta_batch
        new = learner.state()  # normaliser buffers from the last task
        for part in ("actor", "critic"):
            for k in names[part]:
                new[part][k] = theta[part][k] + meta.outer_step * deltas[part][k]
        learner.load(new, optimizer=False)
        return _mean(total, parts=meta.meta_batch * (meta.inner_steps + 1))

    def step(self) -> Stats:
        stats = self._meta_iteration() if self.mode == "meta" else self._plain_iteration()
        self.iteration += 1
        self.samples += stats.samples
        return stats

    # --- checkpoints ------------------------------------------------------------------

    def payload(self) -> dict:
        state = self.learner.state()
        return {
            "mode": self.mode,
            "iteration": self.iteration,
            "samples": self.samples,
            "actor": state["actor"],
            "critic": state["critic"],
            "optimizer": state["optimizer"],
            "experiment": experiment_dict(self.exp),
            "design_space": [
                {"name": d.name, "low": d.low, "high": d.high, "nominal": d.nominal}
                for d in self.factory.dims
            ],
            "terrain_level": torch.as_tensor(self.env.level),  # curriculum rows, per env
            "rng": {
                "numpy": self.rng.bit_generator.state,
                "torch": torch.get_rng_state(),
            },
        }

    def save(self) -> Path:
        ckpt = self.run_dir / "checkpoints"
        save_checkpoint(ckpt / f"model_{self.iteration}.pt", self.payload())
        save_checkpoint(ckpt / "last.pt", self.payload())
        return ckpt / "last.pt"

    def _initialise(self, policy: str) -> None:
        """Start from another policy's actor and critic (a fresh optimiser)."""
        payload = fit_design_inputs(load_checkpoint(policy), [d.name for d in self.factory.dims])
        try:
            self.learner.load(payload, optimizer=False)
        except RuntimeError as exc:
            raise UserError(
                f"training.init_policy {policy}: its networks do not fit this experiment "
                f"(another robot or hidden_dims?): {str(exc).splitlines()[0]}"
            ) from None
        self.learner.refresh_obs()

    def _restore(self, payload: dict) -> None:
        self.learner.load({k: payload[k] for k in ("actor", "critic", "optimizer")})
        self.iteration, self.samples = int(payload["iteration"]), int(payload["samples"])
        self.rng.bit_generator.state = payload["rng"]["numpy"]
        self.env.reseed(self.exp.seed + 1_000_003 * self.iteration)  # a fresh, reproducible stream
        level = payload.get("terrain_level")  # absent in checkpoints made before it was kept
        if level is not None and len(level) == self.env.num_envs:
            self.env.level[:] = level.numpy()
        torch.set_rng_state(payload["rng"]["torch"])
        if self.mode == "naive":
            self.env.set_designs(sample_designs(self.factory, self.rng, self.env.num_envs))
        self.env.reset()  # each robot back on its curriculum row
        self.learner.refresh_obs()


def fit_design_inputs(payload: dict, names: list[str]) -> dict:
    """``payload``'s networks with inputs for the design ``names`` (the observation's end).

    A policy trained over other design dimensions (a 2-D length policy starting a 4-D run
    of lengths and gears) keeps its weights for the dimensions both spaces share; a new
    dimension's input starts with zero weights, so the start policy acts as before, and its
    normaliser as for a design uniform on [-1, 1]. Payloads whose design space already
    matches come back as they are.
    """
    source = [d["name"] for d in payload.get("design_space", [])]
    if source == names or not source:
        return payload
    out = dict(payload)
    for part in ("actor", "critic"):
        state = dict(payload[part])
        width = state["mlp.0.weight"].shape[1]
        base = width - len(source)
        for key, value in state.items():
            if key == "mlp.0.weight" or key.startswith("obs_normalizer._"):
                new = torch.zeros(*value.shape[:-1], base + len(names), dtype=value.dtype)
                if key != "mlp.0.weight":  # mean 0, variance 1/3: uniform on [-1, 1]
                    uniform = {"_mean": 0.0, "_var": 1 / 3, "_std": 3**-0.5}
                    new[..., base:] = uniform[key.removeprefix("obs_normalizer.")]
                new[..., :base] = value[..., :base]
                for j, name in enumerate(names):
                    if name in source:
                        new[..., base + j] = value[..., base + source.index(name)]
                state[key] = new
        out[part] = state
    return out


def _accumulate(total: Stats, s: Stats) -> None:
    total.samples += s.samples
    total.mean_reward += s.mean_reward
    total.vel_error_mps += s.vel_error_mps
    total.episodes += s.episodes
    total.falls += s.falls
    total.sim_s += s.sim_s
    total.policy_s += s.policy_s
    total.update_s += s.update_s
    for k, v in s.losses.items():
        total.losses[k] = total.losses.get(k, 0.0) + v


def _mean(total: Stats, parts: int) -> Stats:
    total.mean_reward /= parts
    total.vel_error_mps /= parts
    total.losses = {k: v / parts for k, v in total.losses.items()}
    return total


# A resumed run may be given a larger budget or another checkpoint interval; everything
# else must be the experiment it was started with.
BUDGET_KEYS = ("iterations", "checkpoint_every")


def _identity(experiment: dict) -> dict:
    data = {k: v for k, v in experiment.items() if k != "output"}
    data["training"] = {k: v for k, v in data["training"].items() if k not in BUDGET_KEYS}
    return data


def open_run(exp, mode: str, source: Path, out: Path | None, resume: Path | None):
    """The run folder and, when resuming, its last checkpoint (refused if it differs)."""
    if mode not in MODES:
        raise UserError(f"--mode {mode}: choose one of {', '.join(MODES)}.")
    if resume is not None:
        run_dir = Path(resume).expanduser()
        payload = load_checkpoint(run_dir / "checkpoints" / "last.pt")
        if payload["mode"] != mode:
            raise UserError(
                f"--resume {run_dir}: that run trains mode '{payload['mode']}', not '{mode}'."
            )
        saved, now = _identity(payload["experiment"]), _identity(experiment_dict(exp))
        if saved != now:
            diff = sorted(k for k in set(saved) | set(now) if saved.get(k) != now.get(k))
            raise UserError(
                f"--resume {run_dir}: the run was made from a different experiment "
                f"(sections that differ: {', '.join(diff)}). Resume with the same file and "
                f"--set options, or with {run_dir / 'config.yaml'}."
            )
        return run_dir, payload
    if out is None:
        stamp = time.strftime("%Y%m%d-%H%M%S")
        name = exp.output.name or f"{Path(source).stem}-{mode}-{stamp}"
        out = Path(exp.output.dir).expanduser() / name
    out = Path(out).expanduser()
    if (out / "checkpoints" / "last.pt").exists():
        raise UserError(f"{out} already holds a training run; use --resume {out} or another --out.")
    out.mkdir(parents=True, exist_ok=True)
    (out / "config.yaml").write_text(yaml.safe_dump(experiment_dict(exp), sort_keys=False))
    return out, None


def train(exp, mode: str, run_dir: Path, resume: dict | None = None, progress=None) -> Path:
    """Train to ``exp.training.iterations``, checkpointing; returns the last checkpoint."""
    trainer = Trainer(exp, mode, run_dir, resume=resume)
    if resume is not None:  # a resume may extend the budget: record the file it ran with
        (Path(run_dir) / "config.yaml").write_text(
            yaml.safe_dump(experiment_dict(exp), sort_keys=False)
        )
    from torch.utils.tensorboard import SummaryWriter

    writer = SummaryWriter(str(Path(run_dir) / "tb"))
    log_path = Path(run_dir) / "train.jsonl"
    if resume is not None and log_path.exists():  # drop rows past the checkpoint resumed from
        kept = []
        for line in log_path.read_text().splitlines():
            try:
                if json.loads(line)["iteration"] <= trainer.iteration:
                    kept.append(line + "\n")
            except (json.JSONDecodeError, KeyError, TypeError):
                continue  # a line cut by a kill
        log_path.write_text("".join(kept))
    log = log_path.open("a")
    total = exp.training.iterations
    start, first = time.perf_counter(), trainer.iteration
    try:
        while trainer.iteration < total:
            t0 = time.perf_counter()
            stats = trainer.step()
            wall = time.perf_counter() - t0
            row = {
                "iteration": trainer.iteration,
                "samples_total": trainer.samples,
                "wall_s": wall,
                **stats.as_dict(),
            }
            if trainer.env.curriculum:  # mean curriculum row, 0 (easiest) to levels - 1
                row["terrain_level"] = float(trainer.env.level.mean())
            log.write(json.dumps(row) + "\n")
            log.flush()
            for key, value in row.items():
                if isinstance(value, int | float) and key != "iteration":
                    writer.add_scalar(f"train/{key}", value, trainer.iteration)
            if trainer.iteration % exp.training.checkpoint_every == 0 or trainer.iteration == total:
                trainer.save()
            if progress is not None:
                progress(
                    IterationReport(
                        trainer.iteration,
                        total,
                        stats,
                        wall,
                        time.perf_counter() - start,
                        first,
                    )
                )
    finally:
        writer.close()
        log.close()
    return Path(run_dir) / "checkpoints" / "last.pt"
