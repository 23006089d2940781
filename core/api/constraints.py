"""The constraint contract: a budget a design must meet, read off its compiled model.

A constraint measures one quantity of a built design (a mass, a height, a length, a
ratio, a torque share) and compares it with the bounds the user gave. Its signed
``margin`` is in the quantity's unit: positive inside the bounds, zero on a boundary,
negative outside. Reading a compiled model takes milliseconds and no simulation, so
legforge checks every design before it spends a rollout on it.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from pydantic import Field, model_validator

from legforge.api.plugin import Plugin, PluginConfig

INFEASIBLE_COST = 2e12
"""What an infeasible design is told as, times (1 + its violation): above any cost a scored
design reaches (a candidate that could not be scored gets 1e12)."""

if TYPE_CHECKING:
    import mujoco

    from legforge.api.robot import Robot


@dataclass(frozen=True)
class BuiltDesign:
    """One design, compiled, with what legforge derives from it (what a constraint reads)."""

    model: mujoco.MjModel
    """The compiled model of the design, on no ground."""
    robot: Robot
    design: dict[str, float]
    """Design parameter name -> value."""
    standing_height_m: float
    """Height of the HAA joints above flat ground at the nominal stance (``legforge
    describe``'s figure)."""
    thigh_lengths_m: np.ndarray
    """``(legs,)`` HFE-to-knee distances."""
    shank_lengths_m: np.ndarray
    """``(legs,)`` knee-to-foot-centre distances."""
    stance_torque_nm: np.ndarray
    """``(actuators,)`` joint torques that hold the nominal stance on flat ground, each foot
    carrying a quarter of the weight (for four legs; 1/legs in general), in actuator order."""
    torque_limit_nm: np.ndarray
    """``(actuators,)`` the motors' peak joint torques."""

    @property
    def total_mass_kg(self) -> float:
        return float(self.model.body_mass.sum())


class ConstraintConfig(PluginConfig):
    """Bounds on the constraint's quantity: a minimum, a maximum, or both."""

    min: float | None = Field(None, description="Smallest allowed value (in the unit shown).")
    max: float | None = Field(None, description="Largest allowed value (in the unit shown).")

    @model_validator(mode="after")
    def _some_bound(self):
        if self.min is None and self.max is None:
            raise ValueError("give min, max or both")
        if self.min is not None and self.max is not None and not self.min <= self.max:
            raise ValueError(f"min ({self.min}) must not exceed max ({self.max})")
        return self


class Constraint(Plugin):
    """A budget on one quantity of a built design, with a signed margin (>= 0: met)."""

    Config: ClassVar[type[PluginConfig]] = ConstraintConfig
    unit: ClassVar[str] = ""
    """Unit of the quantity (empty for a ratio or a share)."""

    @abc.abstractmethod
    def value(self, built: BuiltDesign) -> float:
        """The quantity, in ``unit``, of the design ``built``."""

    def margin(self, built: BuiltDesign) -> float:
        """Distance to the nearer bound, in ``unit``: positive inside, negative outside."""
        return self.margin_of(self.value(built))

    def margin_of(self, value: float) -> float:
        margins = []
        if self.config.min is not None:
            margins.append(value - self.config.min)
        if self.config.max is not None:
            margins.append(self.config.max - value)
        return float(min(margins))

    @property
    def scale(self) -> float:
        """The size a margin is measured against (the larger bound's magnitude, or 1)."""
        bounds = [abs(b) for b in (self.config.min, self.config.max) if b is not None]
        return max(bounds) if bounds and max(bounds) > 0 else 1.0

    @property
    def label(self) -> str:
        """``name >= min unit``, ``name <= max unit`` or ``min <= name <= max unit``."""
        unit = f" {self.unit}" if self.unit else ""
        low, high = self.config.min, self.config.max
        if low is not None and high is not None:
            return f"{low:g} <= {self.name} <= {high:g}{unit}"
        if low is not None:
            return f"{self.name} >= {low:g}{unit}"
        return f"{self.name} <= {high:g}{unit}"
