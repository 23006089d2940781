"""The one place where the command line changes an experiment, always re-validated.

Every override (a design, another training algorithm, iterations, an initial policy, a
policy, a terrain, a benchmark's population) goes through ``override``: the experiment as
plain data, the change merged in, the whole validated again, so a change is checked
exactly as the same key in a file would be.
"""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from legforge.api.errors import UserError, given
from legforge.api.registry import did_you_mean
from legforge.config.schema import Experiment, TrainingConfig, experiment_model


def override(exp: Experiment, changes: dict[str, Any], where: str | tuple[str, Any]) -> Experiment:
    """``exp`` with ``changes`` merged in (nested mappings merge key by key), validated;
    ``where`` names the change in an error: an option and its value (``("iterations",
    0)``, spelt as the user wrote it: ``legforge.api.errors.given``) or a label. The keys the
    experiment left out stay left out (defaults again), so that what a user gave stays
    told apart from what the policy fixes (``learn.policy.simulated``)."""
    full = exp.model_dump(mode="json")
    data = _merge(exp.model_dump(mode="json", exclude_unset=True), full, changes)
    try:
        return experiment_model(exp.registry).model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        key = ".".join(str(p) for p in err["loc"] if not str(p).startswith("function-"))
        msg = err["msg"].removeprefix("Value error, ")
        label = given(*where) if isinstance(where, tuple) else where
        raise UserError(f"{label}: {msg} (key {key}).") from None


def _merge(data: dict, full: dict, changes: dict) -> dict:
    """``changes`` merged into ``data`` (the keys given); a section given only by the
    changes starts from its plugin ``type`` in ``full`` (everything, defaults included)."""
    out = dict(data)
    for key, value in changes.items():
        whole = full.get(key) if isinstance(full, dict) else None
        if isinstance(value, dict) and key not in out and isinstance(whole, dict):
            out[key] = {"type": whole["type"]} if "type" in whole else {}
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], whole if isinstance(whole, dict) else {}, value)
        else:
            out[key] = value
    return out


def with_algorithm(exp: Experiment, name: str) -> Experiment:
    """Train with algorithm ``name`` instead; the common training keys stay, the
    previous algorithm's own options go."""
    known = sorted(exp.registry.kinds["trainers"])
    if name not in known:
        raise UserError(
            f"{given('mode', name)}: no training algorithm of that name. "
            f"Installed: {', '.join(known)}."
            f"{did_you_mean(name, known)}"
        )
    if name == exp.training.type:
        return exp
    training = exp.training.model_dump(mode="json")
    common = {k: v for k, v in training.items() if k in TrainingConfig.model_fields}
    if "terrains" in training:
        common["terrains"] = training["terrains"]
    data = {**exp.model_dump(mode="json", exclude_unset=True), "training": {**common, "type": name}}
    return experiment_model(exp.registry).model_validate(data)


def checked_design(
    values: dict[str, float], dims, robot_name: str, where: str = "design_values"
) -> dict[str, float]:
    """A design ``{name: value}`` (some of ``dims``' parameters; the others stay nominal),
    each name the robot's and each value within its bounds; ``where``: the option that
    gave it, named in errors."""
    by_name = {d.name: d for d in dims}
    for name, value in values.items():
        if name not in by_name:
            raise UserError(
                f"{given(where, name)}: robot {robot_name} has no design parameter '{name}'. "
                f"Valid: {', '.join(by_name) or 'none'}.{did_you_mean(name, by_name)}"
            )
        dim = by_name[name]
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise UserError(f"{given(where, f'{name}={value!r}')}: the value must be a number")
        if not dim.low <= value <= dim.high:
            raise UserError(
                f"{given(where, f'{name}={value:g}')}: outside its bounds "
                f"[{dim.low:g}, {dim.high:g}] "
                f"(nominal {dim.nominal:g})"
            )
    return {name: float(value) for name, value in values.items()}


def with_nominal(
    exp: Experiment, values: dict[str, float], where: str = "design_values"
) -> Experiment:
    """The nominal design moved to ``values`` ``{name: value}`` (the design a specialised
    policy trains on); ``where``: the option that gave them."""
    if not values:
        return exp
    values = checked_design(values, exp.robot.design, exp.robot.type, where)
    design = [
        {**e.model_dump(mode="json"), **({"nominal": values[e.name]} if e.name in values else {})}
        for e in exp.robot.design
    ]
    shown = " ".join(f"{k}={v:g}" for k, v in values.items())
    return override(exp, {"robot": {"design": design}}, (where, shown))


def with_terrain(exp: Experiment, spec: str | None) -> Experiment:
    """The experiment's terrain replaced by ``spec``, ``NAME[:PRESET]``."""
    if not spec:
        return exp
    name, _, preset = spec.partition(":")
    data = exp.model_dump(mode="json", exclude_unset=True)  # what a user gave stays told apart
    data["terrain"] = {"type": name, **({"preset": preset} if preset else {})}
    try:
        return experiment_model(exp.registry).model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        raise UserError(
            f"{given('terrain', spec)}: {err['msg']}. Write NAME or NAME:PRESET with a preset "
            "easy, "
            f"mid or hard (terrains: {', '.join(sorted(exp.registry.kinds['terrains']))})."
        ) from None


def apply_training_options(
    exp: Experiment,
    *,
    mode: str | None = None,
    iterations: int | None = None,
    init_policy: str | None = None,
    design: dict[str, float] | None = None,
) -> Experiment:
    """``legforge train``'s options, in the order a user reads them: another algorithm,
    iterations, an initial policy, the nominal design ``{name: value}``."""
    if mode is not None:
        exp = with_algorithm(exp, mode)
    changes = {"iterations": iterations, "init_policy": init_policy}
    for key, value in changes.items():
        if value is not None:
            exp = override(exp, {"training": {key: value}}, (key, value))
    return with_nominal(exp, design or {}, "design_values")
