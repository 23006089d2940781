"""Built-in costs (docs/design.md, Design optimisation): plain functions of per-step signals.

Each objective names the signals it reads (``signals``), from the vocabulary
``legforge.api.signals.SIGNALS`` (names, units, shapes): arrays ``(steps, num_envs, ...)``
as a rollout records them, ``total_mass_kg`` per environment. Each returns one cost per
environment, ``(envs,)``; lower is better.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from legforge import hookimpl
from legforge.api import Objective, PluginConfig

GRAVITY_MPS2 = 9.81
TRADE_OFF_CLIP = 100.0  # docs/design.md: w_t = min(exp(1.5 (e_v^2 + e_w^2)), 100)


def tracking_error_sq(signals) -> np.ndarray:
    """``e_v^2 + e_w^2`` per step, ``(steps, envs)``."""
    return signals["vel_error_mps"] ** 2 + signals["yaw_rate_error_rad_s"] ** 2


def trade_off_weight(signals, clip: float = TRADE_OFF_CLIP) -> np.ndarray:
    """``w_t``: makes a design that saves effort by not walking pay for it, ``(steps, envs)``."""
    return np.minimum(np.exp(1.5 * tracking_error_sq(signals)), clip)


def torque_sq(signals) -> np.ndarray:
    return np.sum(signals["joint_torque_nm"] ** 2, axis=-1)


def positive_power_w(signals) -> np.ndarray:
    """Mechanical power with regeneration ignored: ``sum_i max(qdot_i tau_i, 0)``."""
    power = signals["joint_speed_rad_s"] * signals["joint_torque_nm"]
    return np.sum(np.maximum(power, 0.0), axis=-1)


def c_v(signals) -> np.ndarray:
    return tracking_error_sq(signals).sum(axis=0)


def c_tau(signals, clip: float = TRADE_OFF_CLIP) -> np.ndarray:
    return (trade_off_weight(signals, clip) * torque_sq(signals)).sum(axis=0)


def c_p(signals, clip: float = TRADE_OFF_CLIP) -> np.ndarray:
    return (trade_off_weight(signals, clip) * positive_power_w(signals)).sum(axis=0)


def mcot(signals, min_speed_mps: float = 0.05) -> np.ndarray:
    """Mechanical cost of transport ``P_mech / (m g |v|)``, time-averaged power and speed.

    ``min_speed_mps`` keeps a robot that stands still from dividing by zero (our choice).
    """
    power = positive_power_w(signals).mean(axis=0)
    speed = np.maximum(signals["base_speed_mps"].mean(axis=0), min_speed_mps)
    return power / (signals["total_mass_kg"] * GRAVITY_MPS2 * speed)


class WeightedConfig(PluginConfig):
    clip: float = Field(
        TRADE_OFF_CLIP, gt=0, description="Upper clip of the trade-off weight w_t (paper: 100)."
    )


class CV(Objective):
    """Velocity tracking: sum over steps of e_v^2 + e_w^2."""

    name = "C_v"
    signals = ("vel_error_mps", "yaw_rate_error_rad_s")

    def __call__(self, signals):
        return c_v(signals)


class CTau(Objective):
    """Torque: sum over steps of w_t times the sum of squared joint torques."""

    name = "C_tau"
    Config = WeightedConfig
    signals = ("vel_error_mps", "yaw_rate_error_rad_s", "joint_torque_nm")

    def __call__(self, signals):
        return c_tau(signals, self.config.clip)


class CP(Objective):
    """Power: sum over steps of w_t times the positive mechanical power."""

    name = "C_p"
    Config = WeightedConfig
    signals = ("vel_error_mps", "yaw_rate_error_rad_s", "joint_torque_nm", "joint_speed_rad_s")

    def __call__(self, signals):
        return c_p(signals, self.config.clip)


class MCOTConfig(PluginConfig):
    min_speed_mps: float = Field(
        0.05, gt=0, description="Speed floor of the denominator, m/s (keeps standing finite)."
    )


class MCOT(Objective):
    """Mechanical cost of transport: mean positive power over m g |v|."""

    name = "mcot"
    Config = MCOTConfig
    signals = ("joint_torque_nm", "joint_speed_rad_s", "base_speed_mps", "total_mass_kg")

    def __call__(self, signals):
        return mcot(signals, self.config.min_speed_mps)


class Torque(Objective):
    """Torque without the tracking weight: sum over steps of squared joint torques."""

    name = "torque"
    signals = ("joint_torque_nm",)

    def __call__(self, signals):
        return torque_sq(signals).sum(axis=0)


class Power(Objective):
    """Power without the tracking weight: sum over steps of positive mechanical power."""

    name = "power"
    signals = ("joint_torque_nm", "joint_speed_rad_s")

    def __call__(self, signals):
        return positive_power_w(signals).sum(axis=0)


@hookimpl
def register_objectives(register):
    for cls in (CV, CTau, CP, MCOT, Torque, Power):
        register(cls)
