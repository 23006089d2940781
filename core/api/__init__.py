"""``legforge.api``: every contract a plugin implements, the hooks that register them, errors.

Plugin authors import from here (``from legforge.api import Robot, Terrain, ...``) and
from ``legforge`` itself (``hookimpl``); nothing else in legforge is a plugin's concern.
"""

from legforge.api.contracts import (
    DesignDefault,
    DesignParameter,
    DesignParameterConfig,
    Executor,
    Objective,
    Optimizer,
    OptimizerConfig,
    Plugin,
    PluginConfig,
    Robot,
    Terrain,
    TerrainConfig,
)
from legforge.api.errors import ExperimentError, PluginError, UserError

__all__ = [
    "DesignDefault",
    "DesignParameter",
    "DesignParameterConfig",
    "Executor",
    "ExperimentError",
    "Objective",
    "Optimizer",
    "OptimizerConfig",
    "Plugin",
    "PluginConfig",
    "PluginError",
    "Robot",
    "Terrain",
    "TerrainConfig",
    "UserError",
]
