"""The paper's reward (DESIGN.md, Environment): plain functions of named per-step signals.

Every function takes arrays over environments and returns ``(num_envs,)``.
"""

from __future__ import annotations

import numpy as np

WEIGHTS = {
    "r_v": 0.5,
    "r_w": 0.2,
    "r_vstab": 0.1,
    "r_wstab": 0.1,
    "r_fm": 0.005,
    "r_bc": -0.5,
    "r_ts": -0.05,
    "r_ms": -0.005,
    "r_tau": -0.001,
}


def linear_tracking(cmd_xy, v_xy):
    return np.exp(-1.5 * np.sum((cmd_xy - v_xy) ** 2, axis=-1))


def yaw_tracking(cmd_wz, w_z):
    return np.exp(-2.0 * (cmd_wz - w_z) ** 2)  # the paper prints no square; DESIGN.md adds it


def vertical_stability(v_z):
    return np.exp(-1.5 * v_z**2)


def roll_pitch_stability(w_xy):
    return np.exp(-1.5 * np.sum(w_xy**2, axis=-1))


def foot_clearance(swing, foot_in_contact):
    """Share of the swing feet that clear the ground, ``swing`` and contacts ``(n, 4)``."""
    n_swing = swing.sum(axis=-1)
    clear = (swing & ~foot_in_contact).sum(axis=-1)
    return np.where(n_swing > 0, clear / np.maximum(n_swing, 1), 0.0)


def body_contacts(other_contacts):
    """Number of non-foot bodies in contact, from ``(n, bodies)`` flags."""
    return other_contacts.sum(axis=-1).astype(float)


def target_smoothness(f_t, f_t1, f_t2):
    """``|f_t - 2 f_(t-1) + f_(t-2)|`` over all foot targets ``(n, 12)``."""
    return np.linalg.norm(f_t - 2 * f_t1 + f_t2, axis=-1)


def command_smoothness(u_t, u_t1):
    return np.linalg.norm(u_t - u_t1, axis=-1)


def torque_magnitude(tau):
    return np.abs(tau).sum(axis=-1)


def total(terms: dict[str, np.ndarray]) -> np.ndarray:
    return sum(WEIGHTS[name] * value for name, value in terms.items())
