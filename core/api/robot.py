"""The legged-robot contract: everything legforge's core reads about a robot, and its design.

Core never looks inside a robot plugin: the environment, the gait, the model factory and
``legforge describe`` read only what ``Robot`` declares here. A robot is a
``mujoco.MjSpec`` built in code with

- a free joint on the base body ``base_body``, then the joints of ``legs`` in leg order
  (each leg: abduction HAA about x, hip flexion HFE about y, knee KFE about y), so that
  their positions follow the free joint's seven in ``qpos``;
- one motor actuator per leg joint, in the same order, torque in N m;
- legs that hang straight down at zero joint angles: the shank body at
  ``(0, 0, -thigh_length)`` in the thigh body, the foot body at ``(0, 0, -shank_length)``
  in the shank, a sphere geom on the foot. A design parameter that changes a length moves
  these bodies, and the gait's inverse kinematics reads the lengths back from each compiled
  model;
- geoms that collide with a ground whose ``conaffinity`` is ``ground_conaffinity``.

legforge adds the ground, the foot friction and one contact sensor per foot, per
``contact_bodies`` body and for the base; it derives the standing height from the legs
and ``default_joint_pos``. ``legforge.testing.check_plugin`` builds a robot and steps the
environment with it.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from legforge.api.plugin import Plugin, PluginConfig

if TYPE_CHECKING:
    import mujoco


@dataclass(frozen=True)
class Leg:
    """One leg: its three joints and the bodies the gait's kinematics reads."""

    name: str
    joints: tuple[str, str, str]
    """Joint names: abduction (HAA, about x), hip flexion (HFE, y), knee (KFE, y)."""
    thigh_body: str
    """The body the HFE joint moves; its position in its parent is the HAA-to-HFE offset."""
    shank_body: str
    """The body the KFE joint moves, at ``(0, 0, -thigh_length)`` in the thigh."""
    foot_body: str
    """The foot's body, at ``(0, 0, -shank_length)`` in the shank."""
    foot_geom: str
    """The sphere that touches the ground (its radius and friction are read and set)."""
    knee_sign: float
    """-1: the knee bends backwards (ANYmal's front legs); +1: forwards (its hind legs)."""
    phase_offset_rad: float = 0.0
    """This leg's gait phase offset (a trot: diagonal pairs half a period apart)."""


class DesignDefault(BaseModel):
    """A robot's default range for one design parameter."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    nominal: float
    low: float
    high: float


class Robot(Plugin):
    """A legged robot built in code as a ``mujoco.MjSpec`` (the contract above)."""

    design_defaults: ClassVar[dict[str, DesignDefault]] = {}
    """Design parameters this robot supports, by design-parameter plugin name."""
    legs: ClassVar[tuple[Leg, ...]] = ()
    """The legs, in the order of the joints and actuators."""
    base_body: ClassVar[str] = "base"
    """The floating base (the free joint's body); its ground contact is a fall."""
    ground_conaffinity: ClassVar[int] = 1
    """The ground's ``conaffinity``: what the robot's geoms' ``contype`` collides with."""

    @abc.abstractmethod
    def build_spec(self) -> mujoco.MjSpec:
        """A fresh spec of the robot at its nominal design (no ground)."""

    @abc.abstractmethod
    def default_joint_pos(self) -> np.ndarray:
        """The nominal stance: joint angles ``(num_joints,)``, rad, in leg order."""

    @abc.abstractmethod
    def pd_gains(self, model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
        """Joint PD gains ``(kp_nm_rad, kd_nms_rad)`` for a compiled design, each a scalar or
        ``(num_joints,)``: a robot whose gains should scale with the design reads it here."""

    def motor_limits(self, model: mujoco.MjModel) -> np.ndarray:
        """The torque-speed envelope of each joint's drive, ``(3, num_joints)``: torque limit
        (N m), saturation torque (N m) and speed limit (rad/s). By default the first three
        ``actuator.userdata`` values of each actuator."""
        return model.actuator_user[:, :3].T

    @property
    def joint_names(self) -> list[str]:
        return [joint for leg in self.legs for joint in leg.joints]

    def contact_bodies(self) -> list[str]:
        """Non-foot bodies whose ground contact the reward penalises (default: thighs and
        shanks)."""
        return [body for leg in self.legs for body in (leg.thigh_body, leg.shank_body)]


class DesignParameterConfig(PluginConfig):
    """Bounds and nominal value of one design parameter; defaults come from the robot."""

    low: float | None = Field(None, description="Lower bound (default: the robot's).")
    high: float | None = Field(None, description="Upper bound (default: the robot's).")
    nominal: float | None = Field(
        None, description="Nominal value, the optimiser's start (default: the robot's)."
    )
    choices: list[float] | None = Field(
        None,
        description="The only values allowed (a catalogue: gear ratios, stock lengths), instead "
        "of low and high; the nominal value must be one of them.",
    )

    @model_validator(mode="after")
    def _nominal_in_bounds(self):
        if self.choices is not None:
            if len(self.choices) < 2:
                raise ValueError(
                    "choices needs at least two values (a single value is a fixed design: "
                    "leave the parameter out of robot.design, or set it as its nominal)"
                )
            if len(set(self.choices)) != len(self.choices):
                dupes = sorted({c for c in self.choices if self.choices.count(c) > 1})
                raise ValueError(f"choices lists {', '.join(f'{c:g}' for c in dupes)} twice")
            self.choices = sorted(self.choices)
            self.low, self.high = self.choices[0], self.choices[-1]
            if self.nominal is None or self.nominal not in self.choices:
                raise ValueError(
                    f"nominal {self.nominal} is not one of the choices "
                    f"{', '.join(f'{c:g}' for c in self.choices)}"
                )
            return self
        missing = [k for k in ("low", "high", "nominal") if getattr(self, k) is None]
        if missing:
            raise ValueError(
                f"the robot gives no default {', '.join(missing)} for this parameter; "
                "set low, high and nominal"
            )
        if not self.low < self.high:
            raise ValueError(f"low ({self.low}) must be below high ({self.high})")
        if not self.low <= self.nominal <= self.high:
            raise ValueError(
                f"nominal {self.nominal} is outside the bounds [{self.low}, {self.high}]"
            )
        return self


class DesignParameter(Plugin):
    """An editor that changes a robot's spec, before compilation, for one scalar value."""

    Config: ClassVar[type[PluginConfig]] = DesignParameterConfig
    unit: ClassVar[str] = ""
    """Unit of the value (empty for a dimensionless scale)."""

    @abc.abstractmethod
    def apply(self, spec: mujoco.MjSpec, robot: Robot, value: float) -> None:
        """Edit ``spec`` (built by ``robot``) in place for this parameter at ``value``."""
