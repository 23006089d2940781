"""A trained policy as a user addresses it, and the one place that turns (policy,
experiment) into what is simulated.

A policy is only ever run under what it was trained under: its environment (the MDP), its
robot options (gains, motors) and its network come from its checkpoint. An experiment
key that contradicts them is an error naming the key, never silently replaced; a key the
experiment leaves out takes the policy's value. optimize, costmap, compare, evaluate,
adapt, export and render all go through ``resolve`` or ``simulated``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydantic import ValidationError

from legforge.api.errors import UserError
from legforge.api.registry import get_registry
from legforge.config.overrides import override
from legforge.config.schema import Experiment, experiment_model
from legforge.config.training_type import DEFAULT_TRAINER
from legforge.learn.checkpoints import load_checkpoint

AUTO = "auto"  # policy: auto (or no policy:) takes the shipped meta-policy that fits
GENERATOR = "generator"  # policy: generator scores with the trajectory generator alone


@dataclass
class Policy:
    payload: dict
    experiment: Experiment  # the experiment the policy was trained with

    @property
    def weights(self) -> dict:
        return {"actor": self.payload["actor"], "critic": self.payload["critic"]}

    @property
    def path(self) -> str:
        return self.payload["path"]

    @property
    def algorithm_section(self) -> dict:
        """The training algorithm it was trained with, as plain data: ``{"type": name,
        **its own options}`` (a worker builds it with ``registry.build``)."""
        return algorithm_section(self.payload["experiment"]["training"])

    @property
    def algorithm(self):
        """The ``TrainingAlgorithm`` it was trained with: the one that adapts it."""
        return get_registry().build("trainers", self.algorithm_section)

    @property
    def trained_over(self) -> dict[str, tuple[float, float]]:
        """Each design parameter's trained range, ``{name: (low, high)}``."""
        return trained_over(self.payload["design_space"])


@dataclass
class GeneratorPolicy:
    """The fixed-gait baseline (``policy: generator``): no learned policy, every design
    walks the environment's trajectory generator and inverse kinematics alone (zero
    actions), so nothing adapts; the answer a model-based optimiser with a planned motion
    would give, beside the learned one."""

    experiment: Experiment
    path: str = GENERATOR
    weights: None = None
    algorithm_section: None = None
    algorithm: None = None

    @property
    def trained_over(self) -> dict[str, tuple[float, float]]:
        return {d.name: (d.low, d.high) for d in self.experiment.robot.design}


def algorithm_section(training: dict) -> dict:
    """A ``training`` section's algorithm, ``{"type": name, **its own options}``; an
    algorithm that is not installed is a PluginError naming it and the installed ones."""
    name = training.get("type", DEFAULT_TRAINER)
    fields = get_registry().get("trainers", name).cls.Config.model_fields
    return {"type": name, **{k: v for k, v in training.items() if k in fields and k != "type"}}


def trained_over(design_space: list[dict]) -> dict[str, tuple[float, float]]:
    """A checkpoint's or card's ``design_space`` as ``{name: (low, high)}``: the one read of
    the ranges a policy was trained over."""
    return {d["name"]: (d["low"], d["high"]) for d in design_space}


def load_policy(name_or_path) -> Policy:
    payload = load_checkpoint(name_or_path)
    # policies from before the environment section were all trained under the paper's
    stored = {"environment": {"preset": "paper"}, **payload["experiment"]}
    try:
        exp = experiment_model().model_validate(stored)
    except ValidationError as exc:
        raise UserError(
            f"{payload['path']}: its experiment no longer validates with the installed plugins "
            f"({exc.error_count()} errors, first: {exc.errors()[0]['msg']})."
        ) from None
    return Policy(payload, exp)


def resolve(exp: Experiment, name: str | None = None, source: str = "the experiment"):
    """The policy that scores ``exp``'s designs (``name``, else ``exp.policy``, else the
    shipped meta-policy that fits) and the experiment as simulated with it:
    ``(Policy, Experiment)``. Refuses a policy for another robot or design space, or
    trained over a narrower range, and a key that contradicts the policy."""
    name = name or exp.policy
    if name == GENERATOR:  # nothing to fit or adapt: the experiment as the file gives it
        fixed = {"adaptation": {"updates": 0}, "evaluation": {"verify_updates": 0}}
        exp = override(exp, {**fixed, "policy": GENERATOR}, "policy generator (nothing adapts)")
        return GeneratorPolicy(exp), exp
    if name in (None, AUTO):
        from legforge.learn.cards import auto_policy

        name = auto_policy(exp, source)
    policy = load_policy(name)
    check_fits(policy, exp)
    resolved = simulated(policy, exp, source)
    return policy, override(resolved, {"policy": name}, f"policy {name}")


def check_fits(policy: Policy, exp: Experiment) -> None:
    trained = list(policy.trained_over)
    if policy.experiment.robot.type != exp.robot.type or trained != exp.design_names:
        raise UserError(
            f"policy {policy.path} was trained for {policy.experiment.robot.type} over "
            f"({', '.join(trained)}); this experiment is {exp.robot.type} over "
            f"({', '.join(exp.design_names)})."
        )
    broken = outside(policy.trained_over, exp)
    if broken:
        (entry, (low, high)), *_ = broken
        raise UserError(
            f"robot.design {entry.name}: the bounds [{entry.low:g}, {entry.high:g}] reach "
            f"outside [{low:g}, {high:g}], the range policy {policy.path} was trained over; "
            "the policy has never seen those designs. Keep the bounds within it, or train "
            "a policy over the wider range."
        )


def outside(trained_over: dict[str, tuple[float, float]], exp: Experiment) -> list:
    """The experiment's design entries whose bounds leave their trained range ``(low,
    high)``, each with that range."""
    return [
        (entry, trained_over[entry.name])
        for entry in exp.robot.design
        if entry.low < trained_over[entry.name][0] - 1e-9
        or entry.high > trained_over[entry.name][1] + 1e-9
    ]


# what a policy fixes, by section (None: every key); its robot's design space is the user's
_FIXED = {"environment": None, "robot": None, "training": ("hidden_dims",)}
# the physics step (the built-in robots' ``physics_step_s``) is the user's too: the policy
# acts every 20 ms whatever it is, so a finer step scores the same controller more finely;
# so are the motor assumptions, which `legforge sensitivity` varies under the same policy
_OPEN = (
    "type", "design", "physics_step_s",
    "motor_torque_scale", "motor_speed_scale", "rotor_inertia_scale",
)  # fmt: skip


def simulated(policy: Policy, exp: Experiment | None = None, source: str = "the experiment"):
    """``exp`` as simulated under ``policy`` (without ``exp``, the policy's own
    experiment): the policy's environment, robot options and network, and every other key
    the experiment's. A key the experiment sets that contradicts the policy is an error."""
    if exp is None:
        return policy.experiment
    trained = policy.experiment.model_dump(mode="json")
    given = exp.model_dump(mode="json")
    changes = {}
    for section, fixed in _FIXED.items():
        model = getattr(exp, section, None)
        if model is None or trained.get(section) is None:
            continue
        keys = [k for k in trained[section] if k not in _OPEN] if fixed is None else fixed
        for key in keys:
            if key in model.model_fields_set and given[section].get(key) != trained[section][key]:
                raise UserError(
                    f"{source}: {section}.{key} is {given[section].get(key)!r}, but policy "
                    f"{policy.path} was trained with {trained[section][key]!r}, and a policy is "
                    f"simulated under what it was trained under. Leave {section}.{key} out "
                    "(the policy's value is used) or name a policy trained with yours."
                )
        changes[section] = {k: trained[section][k] for k in keys if k in trained[section]}
    return override(exp, changes, f"policy {policy.path}")


def design_with(dims, values: dict[str, float]) -> np.ndarray:
    return np.array([values.get(d.name, d.nominal) for d in dims])
