"""``legforge train``: one training run, whatever its algorithm (a ``trainers`` plugin).

``TrainingRun`` holds what every algorithm works on: the batched environment over the
training terrains (a curriculum over their rows unless the algorithm cuts episodes
short), the rsl-rl PPO learner, the model factory and the run's random streams. It
starts from random weights, from another policy (``training.init_policy``) or from a
checkpoint (a resume); ``train`` runs it to its budget, logging and checkpointing.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from tensordict import TensorDict

from legforge.api import from_uniform
from legforge.api.errors import UserError, given, option
from legforge.api.learning import Stats
from legforge.api.registry import get_registry
from legforge.config.schema import Experiment, experiment_model
from legforge.learn.adaptation import adapt_together, prepare
from legforge.learn.checkpoints import load_checkpoint, save_checkpoint
from legforge.learn.ppo import Learner, resolve_device
from legforge.runs.folder import RunFolder, differing_sections
from legforge.sim.builders import model_factory, training_terrains
from legforge.sim.env import BatchEnv
from legforge.sim.observations import TERRAIN_SCAN_SIZE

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


def designs_at(factory, u: np.ndarray) -> np.ndarray:
    """The designs at uniforms ``u (n, D)`` in [0, 1) of the design space's box."""
    low = np.array([d.low for d in factory.dims])
    high = np.array([d.high for d in factory.dims])
    return from_uniform(u, low, high)


class TrainingRun:
    """One training: ``exp.training.type`` names the algorithm that runs its iterations."""

    def __init__(self, exp: Experiment, run_dir: Path, *, resume: dict | None = None):
        self.exp, self.run_dir = exp, Path(run_dir)
        t = exp.training
        registry = get_registry()
        self.algorithm = registry.create("trainers", t)
        self.device = resolve_device(t.device)
        terrains = training_terrains(exp)
        relief = any(registry.get("terrains", s.type).cls.has_relief for s in terrains)
        levels = CURRICULUM_LEVELS if relief else 0
        self.factory = model_factory(exp, curriculum_levels=levels, sections=terrains)
        self.rng = np.random.default_rng(exp.seed)
        torch.manual_seed(exp.seed)
        self.env = BatchEnv(
            self.factory,
            t.num_envs,
            commands=t.commands,
            seed=exp.seed,
            curriculum=levels > 0 and not self.algorithm.cuts_episodes,
            fall_demotes=t.fall_demotes,
            backend=exp.backend,
            environment=exp.environment,
        )
        self.learner = Learner(self.env, t, t.steps_per_env, device=self.device)
        self.iteration = 0
        self.samples = 0
        if resume is not None:
            self._restore(resume)
        else:
            self.algorithm.start(self)
            if t.init_policy is not None:
                self._initialise(t.init_policy)
            if t.random_episode_starts:  # as legged_gym: spread the first time-outs
                start = self.rng.integers(0, self.env.max_episode_length, t.num_envs)
                self.env.episode_length_buf[:] = torch.as_tensor(start)

    def sample_designs(self, n: int) -> np.ndarray:
        """``n`` designs drawn uniformly from the design space, ``(n, D)``."""
        return sample_designs(self.factory, self.rng, n)

    def designs_at(self, u: np.ndarray) -> np.ndarray:
        """The designs at uniforms ``u (n, D)`` in [0, 1) of the design space's box."""
        return designs_at(self.factory, u)

    def adapt(
        self, weights: dict, design, updates: int, learning_rate: float, start=None
    ) -> list[Stats]:
        """Every robot onto ``design`` (or, from ``start``, an ``env.state_dict()``, the
        environments as they were: their episodes go on); from ``weights`` with a fresh
        Adam, ``updates`` PPO updates of what ``adaptation.parameters`` names, on a seed
        from the run's stream."""
        if start is None:
            self.env.set_designs(np.tile(design, (self.env.num_envs, 1)))
        else:
            self.env.load_state_dict(start)
        prepare(self.learner, weights, learning_rate, self.exp.adaptation.parameters)
        seed = int(self.rng.integers(2**31))
        batched = self.exp.adaptation.batched
        stats = adapt_together(self.env, [self.learner], updates, seed, batched=batched)[0]
        self.learner.refresh_obs()
        return stats

    def step(self) -> Stats:
        stats = self.algorithm.iteration(self)
        self.iteration += 1
        self.samples += stats.samples
        return stats

    # --- checkpoints ------------------------------------------------------------------

    def payload(self) -> dict:
        state = self.learner.state()
        return {
            "algorithm": self.exp.training.type,
            "iteration": self.iteration,
            "samples": self.samples,
            "actor": state["actor"],
            "critic": state["critic"],
            "optimizer": state["optimizer"],
            "experiment": self.exp.model_dump(mode="json"),
            "design_space": [
                {"name": d.name, "low": d.low, "high": d.high, "nominal": d.nominal}
                for d in self.factory.dims
            ],
            "terrain_level": torch.as_tensor(self.env.level),  # curriculum rows, per env
            "algorithm_state": self.algorithm.state_dict(),
            # what a resume needs to go on bit for bit: every environment as it is now, the
            # observations the next rollout starts from, the (adaptive) Adam step
            "env": self.env.state_dict(),
            "obs": self.learner.obs["policy"].clone(),
            "learning_rate": self.learner.learning_rate,
            "rng": {
                "numpy": self.rng.bit_generator.state,
                "torch": torch.get_rng_state(),
            },
        }

    def save(self) -> Path:
        folder = RunFolder(self.run_dir)
        payload = self.payload()
        save_checkpoint(folder.checkpoints / f"model_{self.iteration}.pt", payload)
        save_checkpoint(folder.last_checkpoint, payload)
        return folder.last_checkpoint

    def _initialise(self, policy: str) -> None:
        """Start from another policy's actor and critic (a fresh optimiser) and, with a
        curriculum, on rows drawn from those its robots had reached (a policy that walks
        the hardest rows does not start again on the easiest)."""
        scan = TERRAIN_SCAN_SIZE if self.exp.environment.terrain_scan else 0
        names = [d.name for d in self.factory.dims]
        payload = fit_inputs(load_checkpoint(policy), names, scan)
        reached = payload.get("terrain_level")
        if self.env.curriculum and reached is not None and int(reached.max()) > 0:
            top = len(self.factory.ground.levels) - 1
            rows = self.rng.choice(reached.numpy(), self.env.num_envs)
            self.env.level[:] = np.minimum(rows, top)
            self.env.reset()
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
        self.algorithm.load_state_dict(payload.get("algorithm_state", {}))
        if "env" in payload:  # the whole state: the run goes on as if never stopped
            self.env.load_state_dict(payload["env"])
            self.learner.obs = TensorDict(
                {"policy": payload["obs"]}, batch_size=[self.env.num_envs], device=self.device
            )
            self.learner.set_learning_rate(float(payload["learning_rate"]))
            torch.set_rng_state(payload["rng"]["torch"])
            return
        # a checkpoint of an older legforge: weights and random streams, fresh environments
        self.env.reseed(self.exp.seed + 1_000_003 * self.iteration)  # a fresh, reproducible stream
        level = payload.get("terrain_level")  # absent in checkpoints made before it was kept
        if level is not None and len(level) == self.env.num_envs:
            self.env.level[:] = level.numpy()
        torch.set_rng_state(payload["rng"]["torch"])
        self.algorithm.resumed(self)
        self.env.reset()  # each robot back on its curriculum row
        self.learner.refresh_obs()


def fit_inputs(payload: dict, names: list[str], scan: int) -> dict:
    """``payload``'s networks with the inputs of a run whose observation ends with a
    terrain scan of ``scan`` values (0: none) and the design ``names``.

    A policy trained over other design dimensions (a 2-D length policy starting a 4-D run
    of lengths and gears) or without the terrain scan keeps its weights for the inputs both
    observations share; a new input starts with zero weights, so the start policy acts as
    before, and its normaliser as for a design uniform on [-1, 1] (a scan: mean 0,
    variance 1); an input the run lacks is dropped. Payloads that already fit come back as
    they are.
    """
    # a payload that names no design space (an older legforge's) has this run's
    source = [d["name"] for d in payload.get("design_space", [])] or names
    environment = payload.get("experiment", {}).get("environment") or {}
    source_scan = TERRAIN_SCAN_SIZE if environment.get("terrain_scan") else 0
    if source == names and source_scan == scan:
        return payload
    base = payload["actor"]["mlp.0.weight"].shape[1] - len(source) - source_scan
    # per input of the run: the payload's input it takes over (None: a new input), and the
    # normaliser statistics a new input starts from
    columns: list[int | None] = list(range(base))
    columns += list(range(base, base + scan)) if scan == source_scan else [None] * scan
    columns += [base + source_scan + source.index(n) if n in source else None for n in names]
    fresh = {"_mean": 0.0, "_var": 1.0, "_std": 1.0}
    uniform = {"_mean": 0.0, "_var": 1 / 3, "_std": 3**-0.5}
    out = dict(payload)
    for part in ("actor", "critic"):
        state = dict(payload[part])
        for key, value in state.items():
            if key != "mlp.0.weight" and not key.startswith("obs_normalizer._"):
                continue
            new = torch.zeros(*value.shape[:-1], len(columns), dtype=value.dtype)
            stat = key.removeprefix("obs_normalizer.")
            for j, i in enumerate(columns):
                if i is not None:
                    new[..., j] = value[..., i]
                elif key != "mlp.0.weight":
                    new[..., j] = (fresh if j < base + scan else uniform)[stat]
            state[key] = new
        out[part] = state
    return out


# A resumed run may be given a larger budget or another checkpoint interval; everything
# else must be the experiment it was started with.
BUDGET_KEYS = ("iterations", "checkpoint_every")
START_KEYS = ("init_policy",)  # where a run started: a resume goes on from its checkpoint


def _identity(experiment: dict) -> dict:
    data = {k: v for k, v in experiment.items() if k != "output"}
    skip = BUDGET_KEYS + START_KEYS
    data["training"] = {k: v for k, v in data["training"].items() if k not in skip}
    return data


def open_run(
    exp: Experiment, source: Path, out: Path | None, resume: Path | None
) -> tuple[Path, dict | None]:
    """The run folder and, when resuming, its last checkpoint (refused if it differs)."""
    if resume is None:  # made by train, once the run has been built (its checks passed)
        folder = RunFolder.named(exp.output, source, exp.training.type, out)
        folder.check_new()
        return folder.path, None
    folder = RunFolder(resume)
    payload = load_checkpoint(folder.resume_checkpoint())
    try:  # a checkpoint of an older legforge stores the experiment in the old format
        stored = experiment_model().model_validate(payload["experiment"])
    except Exception:  # noqa: BLE001 - reported as a mismatch below
        stored = None
    if stored is not None and stored.training.type != exp.training.type:
        raise UserError(
            f"{given('resume', folder.path)}: that run trains with '{stored.training.type}', "
            f"not '{exp.training.type}'; resume with {given('mode', stored.training.type)} "
            "(or the file's training.type)."
        )
    saved = _identity(stored.model_dump(mode="json")) if stored is not None else None
    diff = differing_sections(saved, _identity(exp.model_dump(mode="json")))
    if diff:
        raise UserError(
            f"{given('resume', folder.path)}: the run was made from a different experiment "
            f"(sections that differ: {', '.join(diff)}). Resume with the same file and "
            f"{option('design_values')} and {option('mode')} options, or with "
            f"{folder.path / 'config.yaml'}."
        )
    return folder.path, payload


def _truncate_log(log_path: Path, iteration: int) -> None:
    """Drop the rows past the checkpoint resumed from (and a line cut by a kill)."""
    kept = []
    for line in log_path.read_text().splitlines():
        try:
            if json.loads(line)["iteration"] <= iteration:
                kept.append(line + "\n")
        except (json.JSONDecodeError, KeyError, TypeError):
            continue
    log_path.write_text("".join(kept))


def train(
    exp: Experiment, run_dir: Path, resume: dict | None = None, progress=None, started=None
) -> Path:
    """Train to ``exp.training.iterations``, checkpointing; returns the last checkpoint.
    ``started()`` is called once the run is built (every check passed) and its folder made."""
    run = TrainingRun(exp, run_dir, resume=resume)
    folder = RunFolder(run_dir)
    if resume is None:
        folder.create(exp.model_dump(mode="json"))
    else:  # a resume may extend the budget: record the file it ran with
        folder.write_config(exp.model_dump(mode="json"))
        folder.record_resume(exp.model_dump(mode="json"))
    if started is not None:
        started()
    from torch.utils.tensorboard import SummaryWriter

    writer = SummaryWriter(str(folder.path / "tb"))
    log_path = folder.path / "train.jsonl"
    if resume is not None and log_path.exists():
        _truncate_log(log_path, run.iteration)
    log = log_path.open("a")
    total = exp.training.iterations
    start, first = time.perf_counter(), run.iteration
    logging_to = folder.logging_to()
    logging_to.__enter__()
    try:
        while run.iteration < total:
            t0 = time.perf_counter()
            stats = run.step()
            wall = time.perf_counter() - t0
            row = {
                "iteration": run.iteration,
                "samples_total": run.samples,
                "wall_s": wall,
                **stats.as_dict(),
            }
            if run.env.curriculum:  # mean curriculum row, 0 (easiest) to levels - 1
                row["terrain_level"] = float(run.env.level.mean())
            log.write(json.dumps(row) + "\n")
            log.flush()
            for key, value in row.items():
                if isinstance(value, int | float) and key != "iteration":
                    writer.add_scalar(f"train/{key}", value, run.iteration)
            if run.iteration % exp.training.checkpoint_every == 0 or run.iteration == total:
                run.save()
            if progress is not None:
                progress(
                    IterationReport(
                        run.iteration, total, stats, wall, time.perf_counter() - start, first
                    )
                )
    finally:
        writer.close()
        log.close()
        logging_to.__exit__(None, None, None)
    return folder.last_checkpoint
