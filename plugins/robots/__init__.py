"""Built-in robots and design parameters, registered through the ``legforge`` entry points."""

from legforge import hookimpl
from legforge.plugins.robots.design import (
    HipGearRatio,
    KneeGearRatio,
    ShankLengthScale,
    ThighLengthScale,
)
from legforge.plugins.robots.robots import AnymalB, CustomQuadruped


@hookimpl
def register_robots(register):
    register(CustomQuadruped)
    register(AnymalB)


@hookimpl
def register_design_parameters(register):
    for cls in (ThighLengthScale, ShankLengthScale, HipGearRatio, KneeGearRatio):
        register(cls)
