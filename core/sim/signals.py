"""The per-step signals objectives read (the vocabulary is ``legforge.api.signals.SIGNALS``)."""

from __future__ import annotations

import numpy as np


def objective_signals(state, tau, qd, power, total_mass_kg, diverged, fell) -> dict:
    """One control step's signals; joint arrays ``(n, joints)``, the rest ``(n,)``."""
    return {
        "vel_error_mps": state.vel_error,
        "yaw_rate_error_rad_s": state.yaw_error,
        "joint_torque_nm": tau,
        "joint_speed_rad_s": qd,
        "mech_power_w": power.sum(axis=1),
        "base_speed_mps": np.linalg.norm(state.v_b[:, :2], axis=1),
        "total_mass_kg": total_mass_kg,
        "diverged": diverged,
        "fell": fell,
    }
