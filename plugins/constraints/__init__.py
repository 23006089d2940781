"""Built-in design constraints: budgets read off a design's compiled model, no simulation.

Each measures one quantity of a ``legforge.api.BuiltDesign``; its bounds are the
section's ``min`` and ``max`` (``constraints: [{type: standing_height, min: 0.5}]``).
The figures are those ``legforge describe`` prints for the same design.
"""

from __future__ import annotations

import numpy as np

from legforge import hookimpl
from legforge.api import BuiltDesign, Constraint


class TotalMass(Constraint):
    """Total mass of the robot, base and legs (kg)."""

    name = "total_mass"
    unit = "kg"

    def value(self, built: BuiltDesign) -> float:
        return built.total_mass_kg


class StandingHeight(Constraint):
    """Height of the hip (HAA) joints above flat ground at the nominal stance (m)."""

    name = "standing_height"
    unit = "m"

    def value(self, built: BuiltDesign) -> float:
        return built.standing_height_m


class LegLength(Constraint):
    """Hip-to-foot length of the longest leg at full extension: thigh plus shank (m)."""

    name = "leg_length"
    unit = "m"

    def value(self, built: BuiltDesign) -> float:
        return float(np.max(built.thigh_lengths_m + built.shank_lengths_m))


class ThighShankRatio(Constraint):
    """Thigh length over shank length (the legs' extreme ratio, for packaging)."""

    name = "thigh_shank_ratio"

    def value(self, built: BuiltDesign) -> float:
        ratios = built.thigh_lengths_m / built.shank_lengths_m
        # the leg nearest to breaking a bound decides (the built-in robots' legs are alike)
        return float(ratios[np.argmin([self.margin_of(r) for r in ratios])])


class StanceTorque(Constraint):
    """Static joint torque holding the nominal stance, as a share of the motor's peak
    torque, at the most loaded joint (0 to 1)."""

    name = "stance_torque"

    def value(self, built: BuiltDesign) -> float:
        return float(np.max(np.abs(built.stance_torque_nm) / built.torque_limit_nm))


@hookimpl
def register_constraints(register):
    for cls in (TotalMass, StandingHeight, LegLength, ThighShankRatio, StanceTorque):
        register(cls)
