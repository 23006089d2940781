"""From a validated experiment (or a robot name) to the objects that simulate it."""

from __future__ import annotations

from legforge.api.errors import UserError
from legforge.api.registry import Registry, did_you_mean, get_registry
from legforge.sim.factory import DesignDim, ModelFactory
from legforge.sim.terrain_field import TerrainField


def design_dims(exp, registry: Registry | None = None) -> list[DesignDim]:
    """The experiment's design space, each axis with its design-parameter editor."""
    registry = registry or get_registry()
    return [
        DesignDim(e.name, registry.create("design_parameters", e), e.low, e.high, e.nominal)
        for e in exp.robot.design
    ]


def robot_dims(robot_name: str, registry: Registry | None = None) -> tuple[object, list[DesignDim]]:
    """A robot and every design parameter it declares, at its default bounds."""
    registry = registry or get_registry()
    info = registry.get("robots", robot_name)
    dims = []
    for name, default in info.cls.design_defaults.items():
        cls = registry.get("design_parameters", name).cls
        config = cls.Config(low=default.low, high=default.high, nominal=default.nominal)
        dims.append(DesignDim(name, cls(config), default.low, default.high, default.nominal))
    return info.cls(), dims


def parse_sets(sets: list[str], dims: list[DesignDim], robot_name: str) -> dict[str, float]:
    """``NAME=VALUE`` pairs for a robot's design parameters, checked against the bounds."""
    by_name = {d.name: d for d in dims}
    values = {}
    for item in sets:
        name, sep, raw = item.partition("=")
        name = name.strip()
        if not sep:
            raise UserError(f"--set {item!r}: write NAME=VALUE, e.g. thigh_length_scale=1.2")
        if name not in by_name:
            raise UserError(
                f"--set {name}: robot {robot_name} has no design parameter '{name}'. "
                f"Valid: {', '.join(by_name) or 'none'}.{did_you_mean(name, by_name)}"
            )
        try:
            value = float(raw)
        except ValueError:
            raise UserError(f"--set {name}={raw}: the value must be a number") from None
        dim = by_name[name]
        if not dim.low <= value <= dim.high:
            raise UserError(
                f"--set {name}={value:g}: outside its bounds [{dim.low:g}, {dim.high:g}] "
                f"(nominal {dim.nominal:g})"
            )
        values[name] = value
    return values


def terrain_field(
    exp,
    registry: Registry | None = None,
    *,
    curriculum_levels: int = 0,
    seed: int | None = None,
    sections: list | None = None,
) -> TerrainField:
    """The ground of an experiment: its terrain(s) at their difficulty, or curriculum rows."""
    registry = registry or get_registry()
    terrains = [registry.create("terrains", s) for s in (sections or [exp.terrain])]
    levels = (
        [(i + 0.5) / curriculum_levels for i in range(curriculum_levels)]
        if curriculum_levels
        else [terrains[0].difficulty]
    )
    return TerrainField(terrains, levels, seed=exp.seed if seed is None else seed)


def training_terrains(exp) -> list:
    """The terrain sections a training mixes: ``training.terrains``, else the experiment's."""
    return list(getattr(exp.training, "terrains", None) or [exp.terrain])


def model_factory(exp, registry: Registry | None = None, **ground) -> ModelFactory:
    registry = registry or get_registry()
    robot = registry.create("robots", exp.robot)
    return ModelFactory(robot, design_dims(exp, registry), terrain_field(exp, registry, **ground))
