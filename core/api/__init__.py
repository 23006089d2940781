"""``legforge.api``: every contract a plugin implements, the hooks that register them, errors.

Plugin authors import from here (``from legforge.api import Robot, Terrain, ...``) and
from ``legforge`` itself (``hookimpl``); nothing else in legforge is a plugin's concern.
"""

from legforge.api.box import from_uniform, from_unit, to_unit
from legforge.api.constraints import INFEASIBLE_COST, BuiltDesign, Constraint, ConstraintConfig
from legforge.api.contracts import (
    DEFAULT_BACKEND,
    Backend,
    Executor,
    Objective,
    Optimizer,
    OptimizerConfig,
    Terrain,
    TerrainConfig,
    TrainingAlgorithm,
)
from legforge.api.drive import ControlStep, Drive, envelope_torque
from legforge.api.errors import ExperimentError, PluginError, UserError
from legforge.api.learning import (
    PARAMETER_SETS,
    AdaptationContext,
    Learner,
    Stats,
    TrainingContext,
    TrainingEnv,
)
from legforge.api.plugin import Plugin, PluginConfig
from legforge.api.robot import (
    DRIVE_USERDATA,
    JOINT_ROLES,
    LINKS,
    RECIPE_LEG_M,
    DesignDefault,
    DesignParameter,
    DesignParameterConfig,
    Leg,
    Motor,
    Robot,
    leg_frames,
    set_drive,
)

__all__ = [
    "AdaptationContext",
    "Backend",
    "DEFAULT_BACKEND",
    "BuiltDesign",
    "DRIVE_USERDATA",
    "Constraint",
    "ControlStep",
    "Drive",
    "ConstraintConfig",
    "DesignDefault",
    "DesignParameter",
    "DesignParameterConfig",
    "Executor",
    "INFEASIBLE_COST",
    "JOINT_ROLES",
    "RECIPE_LEG_M",
    "LINKS",
    "Leg",
    "Learner",
    "ExperimentError",
    "Motor",
    "Objective",
    "Optimizer",
    "OptimizerConfig",
    "PARAMETER_SETS",
    "Plugin",
    "PluginConfig",
    "PluginError",
    "Robot",
    "Stats",
    "Terrain",
    "TerrainConfig",
    "TrainingAlgorithm",
    "TrainingContext",
    "TrainingEnv",
    "UserError",
    "envelope_torque",
    "from_uniform",
    "from_unit",
    "to_unit",
    "leg_frames",
    "set_drive",
]
