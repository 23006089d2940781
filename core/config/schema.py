"""The experiment file format: a pydantic ``Experiment`` built from the installed plugins.

Every section named by ``type:`` is validated by the ``Config`` of the plugin of
that name; the model is assembled from the registry so that ``legforge schema``
shows every installed plugin's options. Unknown keys are errors everywhere.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Annotated, Any, ClassVar, Literal, Union

from pydantic import BaseModel, Field, create_model, field_validator, model_validator

from legforge.api import DEFAULT_BACKEND
from legforge.api.registry import Registry, get_registry
from legforge.config.environment import (
    ENVIRONMENT_PRESETS,
    CommandRanges,
    EnvironmentConfig,
    Section,
)
from legforge.config.training_type import DEFAULT_TRAINER, with_training_type


class TrainingConfig(Section):
    """Policy training (PPO from rsl-rl; hyperparameters of the paper where it gives them).

    These keys are common to every training algorithm; ``type`` names the algorithm (a
    ``trainers`` plugin) and its own options sit beside them.
    """

    iterations: int = Field(2000, ge=1, description="PPO updates (outer updates for meta).")
    num_envs: int = Field(1000, ge=1, description="Parallel simulations.")
    steps_per_env: int = Field(50, ge=1, description="Rollout length per update, policy steps.")
    learning_rate: float = Field(5e-4, gt=0, description="Adam step size.")
    gamma: float = Field(0.993, gt=0, le=1, description="Discount factor.")
    lam: float = Field(0.95, ge=0, le=1, description="GAE lambda.")
    clip_param: float = Field(0.2, gt=0, description="PPO clip range.")
    entropy_coef: float = Field(0.0, ge=0, description="Entropy bonus coefficient.")
    num_mini_batches: int = Field(10, ge=1, description="Mini-batches per PPO epoch.")
    num_learning_epochs: int = Field(5, ge=1, description="PPO epochs per update (ours).")
    hidden_dims: list[int] = Field([256, 128, 64], description="MLP hidden sizes (actor, critic).")
    init_noise_std: float = Field(1.0, gt=0, description="Initial action standard deviation.")
    schedule: Literal["fixed", "adaptive"] = Field(
        "fixed",
        description="Adam step: fixed (the paper's) or rsl-rl's adaptive schedule, which moves "
        "the step to keep each update's KL divergence near desired_kl.",
    )
    desired_kl: float = Field(0.01, gt=0, description="KL target of the adaptive schedule.")
    clip_value_loss: bool = Field(
        True,
        description="Clip the value loss around the old values (rsl-rl's default; the clip is "
        "clip_param in return units, tight for returns of 60-90).",
    )
    fall_demotes: bool = Field(
        False,
        description="Terrain curriculum: a robot that falls moves to an easier row, however far "
        "it walked (default: distance alone decides, as in legged_gym).",
    )
    random_episode_starts: bool = Field(
        False,
        description="Start a training's first episodes at random points of their time limit, "
        "so that the environments do not all reset together.",
    )
    precision: Literal["fp32", "bf16", "auto"] = Field(
        "fp32",
        description="Training's PPO update arithmetic (meta-training's inner loops included): "
        "fp32, bf16 autocast (rsl-rl's mixed precision; fp32 master weights), or auto: bf16 "
        "where the device computes it in hardware (CPUs with AMX or AVX-512 bf16 under "
        "LEGFORGE_KERNELS=native, CUDA GPUs with bf16). Scoring's adaptation has its own, "
        "adaptation.precision.",
    )
    commands: CommandRanges = Field(default_factory=CommandRanges, description="Command ranges.")
    checkpoint_every: int = Field(50, ge=1, description="Iterations between checkpoints.")
    init_policy: str | None = Field(
        None,
        description="Start from this policy's actor and critic (shipped name, checkpoint or "
        "run folder) instead of random weights: a fine-tune, e.g. onto more terrains. With a "
        "terrain curriculum the robots start on rows drawn from those its robots had reached.",
    )
    device: str = Field("auto", description="Torch device: auto (CUDA if present), cpu, cuda.")


class AdaptationConfig(Section):
    """Fast adaptation of the meta-policy to one design (docs/design.md, Design optimisation)."""

    updates: int = Field(
        5, ge=0, description="PPO updates U (0: score the policy as trained, no adaptation)."
    )
    steps_per_env: int = Field(50, ge=1, description="Rollout length T per update.")
    num_envs: int = Field(
        300, ge=1, description="Parallel simulations N (a candidate is scored on the same ones)."
    )
    learning_rate: float = Field(5e-4, gt=0, description="Adam step size.")
    precision: Literal["fp32", "bf16", "auto"] = Field(
        "fp32",
        description="The adaptation's PPO update arithmetic (optimisation, evaluate --adapt, "
        "compare, export): fp32, the same costs on every x86-64 CPU; bf16 autocast (fp32 "
        "master weights), faster where the CPU has AMX or AVX-512 bf16 and run with "
        "LEGFORGE_KERNELS=native, with costs that depend on the machine; or auto: bf16 where "
        "the device computes it in hardware with the kernels in effect, else fp32 "
        "(RELIABILITY.md, BENCHMARKS.md).",
    )
    batched: Literal[True, False, "auto"] = Field(
        "auto",
        description="true: update every candidate's PPO in one stacked computation (the same "
        "mini-batches and steps as rsl-rl's update, equal to float rounding); false: rsl-rl's "
        "PPO.update one candidate after another; auto: batched under bf16 (updates 2x faster "
        "for 35 candidates here), one after another under fp32 (where batching is slower).",
    )
    parameters: Literal["all", "head", "bias"] = Field(
        "all",
        description="What adaptation (and meta-training's inner loop) updates in the actor: "
        "all its tensors; head, the output layer and action std; bias, the first layer's "
        "bias (a learned context) and action std. The critic always adapts.",
    )


class EvaluationConfig(Section):
    """Scoring an (adapted) policy on a design."""

    steps: int = Field(
        250,
        ge=1,
        description="Scoring transitions per environment (on the adaptation's environments).",
    )
    commands: CommandRanges = Field(default_factory=CommandRanges, description="Command ranges.")
    verify_seeds: int = Field(
        8,
        ge=0,
        description="The verdict: the best, nominal and runner-up designs scored again on this "
        "many fresh seeds (never the optimiser's), the improvement with a 95% interval paired "
        "by seed; 0: no verdict. One seed gives no interval.",
    )
    runners_up: int = Field(
        1, ge=0, description="Distinct next-best designs the verdict scores beside the best."
    )
    verify_updates: int | None = Field(
        None,
        ge=0,
        description="The adaptation updates the verdict's designs get (default: "
        "adaptation.updates). A search scored without adaptation (adaptation.updates: 0, "
        "two to four times faster, REPRODUCTION.md) is checked here under the paper's "
        "adaptation: verify_updates: 5.",
    )
    foot_friction: tuple[float, float] = Field(
        (0.5, 1.25),
        description="Foot friction range a scoring's environments draw from (8 levels, as "
        "training draws from 0.5 to 1.25): an assumption about the ground that `legforge "
        "sensitivity` varies; adaptation and scoring both meet it.",
    )
    max_fall_rate: float = Field(
        0.10,
        ge=0,
        le=1,
        description="The fall gate: a scoring in which the robot falls in more than this share "
        "of its episodes (each environment's rollout is one episode; a fall ends it and starts "
        "the next) marks the design as one the policy does not walk, and a verdict over such a "
        "design is never established: its cost says more about the controller than the design.",
    )

    @field_validator("foot_friction")
    @classmethod
    def _friction_range(cls, value: tuple[float, float]) -> tuple[float, float]:
        if not 0 < value[0] <= value[1]:
            raise ValueError(f"give [low, high] with 0 < low <= high, not {list(value)}")
        return value


class CompareConfig(Section):
    """``legforge compare``: meta versus naive over a grid, and versus specialised policies."""

    meta: str | None = Field(
        None, description="Meta-policy: shipped name, checkpoint or run folder."
    )
    naive: str | None = Field(
        None, description="Naive policy: shipped name, checkpoint or run folder."
    )
    specialised: list[str] = Field(
        default_factory=list,
        description="Specialised policies (each trained on its experiment's nominal design).",
    )
    grid: int = Field(5, ge=2, description="Grid points per design parameter (2-D spaces).")
    designs: int | None = Field(None, ge=2, description="Latin hypercube designs, not the grid.")
    episodes: int = Field(50, ge=1, description="Episodes per evaluation (one per simulation).")
    seconds: float = Field(20.0, gt=0, description="Episode length, s.")
    seeds: int = Field(
        1,
        ge=1,
        description="Seeds (each its own commands, terrain and resets, shared by every "
        "policy); two or more give 95% intervals per design.",
    )


class OutputConfig(Section):
    """Where a run's folder is made."""

    dir: str = Field("~/legforge-runs", description="Parent folder of run folders.")
    name: str | None = Field(None, description="Run folder name (default: file stem + time).")


class ExperimentBase(Section):
    """Common part of every experiment; plugin sections are added from the registry."""

    registry: ClassVar[Registry]

    seed: int = Field(0, description="Seed of every random draw of the run.")
    policy: str | None = Field(
        None,
        description="The policy that scores designs: a shipped policy's name (legforge "
        "policies), a checkpoint or a run folder; left out or auto: the shipped meta-policy "
        "whose robot, design space, ranges and terrains cover the experiment; generator: no "
        "policy, the fixed-gait baseline (the trajectory generator and inverse kinematics "
        "alone, nothing adapts; set environment: {preset: stride} so that it strides at the "
        "commanded velocity).",
    )
    environment: EnvironmentConfig = Field(
        default_factory=EnvironmentConfig,
        description="The policy's MDP: action scaling and tracking kernels (paper preset).",
    )
    adaptation: AdaptationConfig = Field(
        default_factory=AdaptationConfig, description="Adaptation to a candidate design."
    )
    evaluation: EvaluationConfig = Field(
        default_factory=EvaluationConfig, description="Scoring of a candidate design."
    )
    output: OutputConfig = Field(default_factory=OutputConfig, description="Run folder.")
    compare: CompareConfig = Field(
        default_factory=CompareConfig, description="Policies for legforge compare."
    )

    @model_validator(mode="before")
    @classmethod
    def _training_type(cls, data: Any) -> Any:
        """A training section without ``type`` trains with the default algorithm (fomaml)."""
        return with_training_type(data)

    @model_validator(mode="before")
    @classmethod
    def _fill_design_defaults(cls, data: Any) -> Any:
        """Fill each design parameter's missing bounds and nominal from the robot's defaults."""
        robot = data.get("robot") if isinstance(data, dict) else None
        if not isinstance(robot, dict) or not isinstance(robot.get("design"), list):
            return data
        kind = robot.get("type")
        info = cls.registry.kinds["robots"].get(kind) if isinstance(kind, str) else None
        if info is None:
            return data
        design = []
        for entry in robot["design"]:
            if isinstance(entry, dict) and isinstance(entry.get("type"), str):
                default = info.cls.design_default(entry["type"], entry, robot)
                if entry.get("choices") is not None:
                    entry = _with_choices(entry, default)
                elif default is not None:
                    entry = {**default.model_dump(), **entry}
            design.append(entry)
        return {**data, "robot": {**robot, "design": design}}

    @model_validator(mode="before")
    @classmethod
    def _fill_recipe_defaults(cls, data: Any) -> Any:
        """A robot of another size than the recipe's (``Robot.recipe_scale``) gets, where
        the file leaves them unset, command speeds at the recipe's Froude number and a
        foot residual in proportion to its legs."""
        robot = data.get("robot") if isinstance(data, dict) else None
        kind = robot.get("type") if isinstance(robot, dict) else None
        info = cls.registry.kinds["robots"].get(kind) if isinstance(kind, str) else None
        scale = info.cls.recipe_scale(robot) if info is not None else None
        if scale is None:
            return data
        return recipe_defaults(data, scale)

    @model_validator(mode="after")
    def _scale_default_residual(self):
        """Without an environment section the residual is scaled too, as a default: a
        policy's environment then replaces it instead of being contradicted by it."""
        if self.environment.model_fields_set:
            return self
        scale = self.registry.kinds["robots"][self.robot.type].cls.recipe_scale(
            self.robot.model_dump(mode="json")
        )
        scaled = scaled_residual({}, scale) if scale is not None else {}
        if scaled:
            given = "environment" in self.model_fields_set
            self.environment = self.environment.model_copy(update=scaled)
            self.environment.model_fields_set.difference_update(scaled)
            if not given:
                self.model_fields_set.discard("environment")
        return self

    @model_validator(mode="after")
    def _unique_design_names(self):
        kinds, design = self.registry.kinds["design_parameters"], self.robot.design
        names = [e.name or kinds[e.type].cls.default_name(e.model_dump()) for e in design]
        for entry, name in zip(self.robot.design, names, strict=True):
            entry.name = name
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise ValueError(
                f"robot.design lists {', '.join(dupes)} more than once; give each a distinct "
                "name: (e.g. name: front_thigh)"
            )
        return self

    @model_validator(mode="after")
    def _objectives_and_their_optimiser(self):
        names = [o.type for o in self.objectives]
        if not names:
            raise ValueError("objective is an empty list; give one objective or several")
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise ValueError(f"objective lists {', '.join(dupes)} more than once; keep one")
        optimizer = self.registry.kinds["optimizers"].get(getattr(self.optimizer, "type", None))
        if len(names) > 1 and optimizer is not None and not optimizer.cls.multi_objective:
            able = sorted(
                n for n, i in self.registry.kinds["optimizers"].items() if i.cls.multi_objective
            )
            raise ValueError(
                f"optimizer {optimizer.name} takes one objective, and objective lists "
                f"{len(names)} ({', '.join(names)}); choose one that takes several: "
                f"{', '.join(able)}"
            )
        return self

    @property
    def objectives(self) -> list:
        """The objective sections: one, or several for a Pareto front (the first is the
        cost a single-objective report shows)."""
        return list(self.objective) if isinstance(self.objective, list) else [self.objective]

    @property
    def objective_names(self) -> list[str]:
        return [o.type for o in self.objectives]

    @property
    def design_names(self) -> list[str]:
        return [entry.name for entry in self.robot.design]


def _with_choices(entry: dict, default) -> dict:
    """A catalogue entry: no low or high of its own; the nominal defaults to the choice
    nearest the robot's nominal."""
    choices = entry["choices"]
    numbers = (
        [c for c in choices if isinstance(c, int | float)] if isinstance(choices, list) else []
    )
    # a catalogue's own bounds (as a validated experiment writes them back) are no conflict
    own = {"low": min(numbers), "high": max(numbers)} if numbers else {}
    both = [k for k in ("low", "high") if k in entry and entry[k] != own.get(k)]
    if both:
        raise ValueError(
            f"robot.design {entry['type']}: give choices or {' and '.join(both)}, not both "
            "(the bounds of a catalogue are its smallest and largest choice)"
        )
    if "nominal" in entry or not numbers or default is None:
        return entry
    return {**entry, "nominal": min(numbers, key=lambda c: abs(c - default.nominal))}


def _section(info, extra: dict[str, Any] | None = None) -> type[BaseModel]:
    """The plugin's Config with ``type: Literal[name]`` (and ``extra`` fields) added."""
    fields = {
        "type": (Literal[info.name], Field(description=f"{info.description}")),
        **(extra or {}),
    }
    model = create_model(f"{info.cls.__name__}Section", __base__=info.cls.Config, **fields)
    model.__doc__ = info.cls.__doc__
    return model


def _union(registry: Registry, kind: str, extra: dict[str, Any] | None = None):
    models = [_section(info, extra) for _, info in sorted(registry.kinds[kind].items())]
    if not models:
        return None
    return Annotated[Union[tuple(models)], Field(discriminator="type")]  # noqa: UP007


CONSTRAINTS_DOC = (
    "Budgets every design must meet, read off its compiled model before any simulation "
    "(e.g. [{type: standing_height, min: 0.5}, {type: total_mass, max: 45}]); an infeasible "
    "design is recorded with its margins and never simulated."
)


def build_experiment_model(registry: Registry) -> type[ExperimentBase]:
    """The Experiment model for the plugins installed in ``registry``."""
    design = _union(
        registry,
        "design_parameters",
        {"name": (str | None, Field(None, description="Name in results (default: the type)."))},
    )
    robot_extra = {
        "design": (
            list[design] if design is not None else list[dict],
            Field(default_factory=list, description="The design space: parameters to optimise."),
        )
    }
    fields: dict[str, Any] = {}
    for key, kind, default in (
        ("robot", "robots", ...),
        ("terrain", "terrains", ...),
        ("objective", "objectives", ...),
        ("optimizer", "optimizers", {"type": "cmaes"}),
        ("executor", "executors", {"type": "local"}),
        ("backend", "backends", {"type": DEFAULT_BACKEND}),
    ):
        extra = robot_extra if kind == "robots" else None
        union = _union(registry, kind, extra)
        if union is not None and kind == "objectives":  # one, or a list for a Pareto front
            union = union | list[union]
        if union is None:
            fields[key] = (dict | None, Field(None, description=f"No {kind} plugin installed."))
        else:
            fields[key] = (
                union,
                Field(default, validate_default=True, description=f"The {kind[:-1]} section."),
            )
    constraint = _union(registry, "constraints")
    fields["constraints"] = (
        list[constraint] if constraint is not None else list[dict],
        Field(default_factory=list, description=CONSTRAINTS_DOC),
    )
    fields["training"] = _training_field(registry)
    model = create_model("Experiment", __base__=ExperimentBase, **fields)
    model.registry = registry
    return model


def _training_field(registry: Registry):
    """``training``: the common keys and, chosen by ``type``, one training algorithm's own."""
    common: dict[str, Any] = {
        name: (field.annotation, field) for name, field in TrainingConfig.model_fields.items()
    }
    terrain = _union(registry, "terrains")
    if terrain is not None:
        common["terrains"] = (
            list[terrain] | None,
            Field(
                None,
                description="Terrains mixed during training, each its own curriculum "
                "columns (default: the experiment's terrain).",
            ),
        )
    union = _union(registry, "trainers", common)
    if union is None:
        return (dict | None, Field(None, description="No training algorithm installed."))
    return (
        union,
        Field(
            {"type": DEFAULT_TRAINER},
            validate_default=True,
            description="Training: the algorithm (type) and its settings.",
        ),
    )


def recipe_defaults(data: dict, scale: float) -> dict:
    """``data`` with the command ranges of training and evaluation and the environment's
    foot residual, where not given, scaled for a robot ``scale`` times the recipe's size:
    speeds by its square root (equal Froude number), the residual by it; yaw rates and
    resampling as they are."""
    ranges = CommandRanges()
    speed = scale**0.5
    commands = {
        "v_x_mps": [round(v * speed, 3) for v in ranges.v_x_mps],
        "v_y_mps": [round(v * speed, 3) for v in ranges.v_y_mps],
    }
    out = dict(data)
    for section in ("training", "evaluation"):
        given = out.get(section)
        if given is None or isinstance(given, dict):
            given = dict(given or {})
            given["commands"] = {**commands, **(given.get("commands") or {})}
            out[section] = given
    environment = out.get("environment")
    if isinstance(environment, dict) and environment:  # no section: _scale_default_residual
        out["environment"] = {**environment, **scaled_residual(environment, scale)}
    return out


def scaled_residual(environment: dict, scale: float) -> dict:
    """The foot residual of ``environment``'s preset for a robot ``scale`` times the
    recipe's size, where ``environment`` leaves it unset."""
    preset = ENVIRONMENT_PRESETS.get(environment.get("preset", "paper"), {})
    if "residual_scale_m" in environment or "residual_scale_m" not in preset:
        return {}
    return {"residual_scale_m": round(preset["residual_scale_m"] * scale, 4)}


@lru_cache(maxsize=8)
def _cached_model(registry: Registry) -> type[ExperimentBase]:
    return build_experiment_model(registry)


def experiment_model(registry: Registry | None = None) -> type[ExperimentBase]:
    return _cached_model(registry or get_registry())


Experiment = ExperimentBase  # what every function that takes a validated experiment expects
