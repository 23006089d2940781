"""The built-in design parameters: spec editors run before compilation.

They follow the leg conventions of ``legforge.plugins.robots.quadruped``; any robot
that names its bodies, geoms and actuators that way can use them.
"""

from __future__ import annotations

from typing import ClassVar

import mujoco

from legforge.api import DesignParameter, Robot
from legforge.plugins.robots.quadruped import LEGS, set_gear


def _scale_link(
    spec: mujoco.MjSpec, leg: str, link: str, child: str, value: float, tip_inset_m: float = 0.0
) -> None:
    """Scale a link's length and mass by ``value``; the child body moves with the tip."""
    child_body = spec.body(f"{leg}_{child}")
    length = -child_body.pos[2]
    new_length = length * value
    child_body.pos = [child_body.pos[0], child_body.pos[1], -new_length]
    geom = spec.geom(f"{leg}_{link.lower()}")
    geom.fromto = [0, 0, 0, 0, 0, -(new_length - tip_inset_m)]
    geom.mass = geom.mass * value  # a uniform link: mass grows with length


class LengthScale(DesignParameter):
    link: ClassVar[str]
    child: ClassVar[str]

    def apply(self, spec: mujoco.MjSpec, robot: Robot, value: float) -> None:
        for leg in LEGS:
            inset = spec.geom(f"{leg}_foot").size[0] if self.link == "SHANK" else 0.0
            _scale_link(spec, leg, self.link, self.child, value, inset)


class ThighLengthScale(LengthScale):
    """Thigh length (hip to knee) times this scale; thigh mass scales with it."""

    name = "thigh_length_scale"
    link, child = "THIGH", "SHANK"


class ShankLengthScale(LengthScale):
    """Shank length (knee to foot centre) times this scale; shank mass scales with it."""

    name = "shank_length_scale"
    link, child = "SHANK", "FOOT"


class GearRatio(DesignParameter):
    joint_types: ClassVar[tuple[str, ...]]

    def apply(self, spec: mujoco.MjSpec, robot: Robot, value: float) -> None:
        for leg in LEGS:
            for jt in self.joint_types:
                set_gear(spec, robot.motor, f"{leg}_{jt}", value)


class HipGearRatio(GearRatio):
    """Gear of the hip drives (HAA, HFE): torque x g, speed / g, rotor inertia x g^2."""

    name = "hip_gear_ratio"
    joint_types = ("HAA", "HFE")


class KneeGearRatio(GearRatio):
    """Gear of the knee drives (KFE): torque x g, speed / g, rotor inertia x g^2."""

    name = "knee_gear_ratio"
    joint_types = ("KFE",)
