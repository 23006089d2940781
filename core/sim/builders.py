"""From a validated experiment (or a robot name) to the objects that simulate it."""

from __future__ import annotations

from legforge.api.registry import Registry, get_registry
from legforge.config.schema import Experiment
from legforge.sim.factory import DesignDim, ModelFactory
from legforge.sim.terrain_field import TerrainField


def design_dims(
    exp: Experiment, registry: Registry | None = None, observed: dict | None = None
) -> list[DesignDim]:
    """The experiment's design space, each axis with its design-parameter editor;
    ``observed``: name -> (low, high) the policy was trained over (its observation scale)."""
    registry = registry or get_registry()
    observed = observed or {}
    return [
        DesignDim(
            e.name,
            registry.create("design_parameters", e),
            e.low,
            e.high,
            e.nominal,
            tuple(observed[e.name]) if e.name in observed else None,
            tuple(e.choices) if getattr(e, "choices", None) else None,
        )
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


def experiment_robot_dims(exp: Experiment, registry: Registry | None = None):
    """An experiment's robot and its design space."""
    registry = registry or get_registry()
    return registry.create("robots", exp.robot), design_dims(exp, registry)


def terrain_field(
    exp: Experiment,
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


def training_terrains(exp: Experiment) -> list:
    """The terrain sections a training mixes: ``training.terrains``, else the experiment's."""
    return list(getattr(exp.training, "terrains", None) or [exp.terrain])


def model_factory(
    exp: Experiment, registry: Registry | None = None, observed: dict | None = None, **ground
) -> ModelFactory:
    """``observed``: the policy's training ranges by design name (see ``design_dims``)."""
    registry = registry or get_registry()
    robot = registry.create("robots", exp.robot)
    dims = design_dims(exp, registry, observed)
    return ModelFactory(robot, dims, terrain_field(exp, registry, **ground))


def design_constraints(exp: Experiment, registry: Registry | None = None):
    """The experiment's constraints over its design space (models on no ground)."""
    from legforge.sim.constraints import DesignConstraints

    registry = registry or get_registry()
    robot = registry.create("robots", exp.robot)
    factory = ModelFactory(robot, design_dims(exp, registry), ground=None)
    return DesignConstraints(factory, [registry.create("constraints", c) for c in exp.constraints])


def described(bot, dims, values: dict) -> dict:
    """``legforge.sim.factory.describe`` of the design ``values`` ``{name: value}``
    (nominal where not given), with its standing height and the design by name."""
    import numpy as np

    from legforge.sim.factory import describe
    from legforge.sim.gait import LegGeometry

    factory = ModelFactory(bot, dims, ground=None)
    design = np.array([values.get(d.name, d.nominal) for d in dims])
    model = factory.model(design)
    pose = bot.default_joint_pos().reshape(1, len(bot.legs), 3)
    foot_radius = float(model.geom_size[model.geom(bot.legs[0].foot_geom).id, 0])
    geometry = LegGeometry.from_models([model], bot.legs)
    height = float(geometry.standing_height(pose, foot_radius)[0])
    from legforge.sim.constraints import stance_torques

    out = {
        "design": dict(zip([d.name for d in dims], design.tolist(), strict=True)),
        **describe(model, bot, standing_height_m=height),
    }
    for name, torque in zip(out["joints"], stance_torques(model, bot, height), strict=True):
        out["joints"][name]["stance_torque_nm"] = float(torque)
    out["corners"] = stance_at_corners(factory)
    return out


MAX_CORNERS = 64  # a design space of up to 6 dimensions has its corners described


def stance_at_corners(factory: ModelFactory, registry=None) -> list[dict]:
    """Each corner of the design box (catalogues: their first and last choices) judged by
    the ``stance_torque`` constraint: the static torque holding the nominal stance at the
    most loaded joint as a share of its peak torque; above 1 the robot cannot stand there."""
    import itertools

    import numpy as np

    from legforge.sim.constraints import build

    registry = registry or get_registry()
    if "stance_torque" not in registry.kinds["constraints"] or 2 ** len(factory.dims) > MAX_CORNERS:
        return []
    check = registry.build("constraints", {"type": "stance_torque", "max": 1.0})
    corners = []
    for corner in itertools.product(*((d.low, d.high) for d in factory.dims)):
        built = build(factory, np.array(corner, float))
        share = check.value(built)
        joint = int(np.argmax(np.abs(built.stance_torque_nm) / built.torque_limit_nm))
        corners.append(
            {
                "design": {d.name: float(v) for d, v in zip(factory.dims, corner, strict=True)},
                "stance_torque_share": share,
                "joint": factory.robot.joint_names[joint],
                "stands": share <= 1.0,
            }
        )
    return corners
