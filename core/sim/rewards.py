"""The paper's reward (docs/design.md, Environment): plain functions of named per-step signals.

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


def linear_tracking(cmd_xy, v_xy, k: float = 1.5):
    """``exp(-k |cmd - v|^2)``; the paper's k is 1.5."""
    return np.exp(-k * np.sum((cmd_xy - v_xy) ** 2, axis=-1))


def yaw_tracking(cmd_wz, w_z, k: float = 2.0):
    """``exp(-k (cmd - w)^2)``; the paper's k is 2.0 (it prints no square: docs/design.md)."""
    return np.exp(-k * (cmd_wz - w_z) ** 2)


def vertical_stability(v_z):
    return np.exp(-1.5 * v_z**2)


def roll_pitch_stability(w_xy):
    return np.exp(-1.5 * np.sum(w_xy**2, axis=-1))


def foot_clearance(swing, foot_in_contact):
    """Share of the swing feet that clear the ground, ``swing`` and contacts ``(n, legs)``."""
    n_swing = swing.sum(axis=-1)
    clear = (swing & ~foot_in_contact).sum(axis=-1)
    return np.where(n_swing > 0, clear / np.maximum(n_swing, 1), 0.0)


def body_contacts(other_contacts):
    """Number of non-foot bodies in contact, from ``(n, bodies)`` flags."""
    return other_contacts.sum(axis=-1).astype(float)


def target_smoothness(f_t, f_t1, f_t2):
    """``|f_t - 2 f_(t-1) + f_(t-2)|`` over all foot targets ``(n, 3 legs)``."""
    return np.linalg.norm(f_t - 2 * f_t1 + f_t2, axis=-1)


def command_smoothness(u_t, u_t1):
    return np.linalg.norm(u_t - u_t1, axis=-1)


def torque_magnitude(tau):
    return np.abs(tau).sum(axis=-1)


def total(terms: dict[str, np.ndarray]) -> np.ndarray:
    return sum(WEIGHTS[name] * value for name, value in terms.items())


def reward_terms(
    cmd, state, swing, foot_target, targets, q_des, prev_q_des, tau, environment
) -> dict:
    """Every term of one control step; ``targets (n, 2, joints)``: foot targets at t-1, t-2;
    ``environment``: the kernels' sharpness (``EnvironmentConfig``)."""
    return {
        "r_v": linear_tracking(cmd[:, :2], state.v_b[:, :2], environment.linear_tracking_k),
        "r_w": yaw_tracking(cmd[:, 2], state.w_b[:, 2], environment.yaw_tracking_k),
        "r_vstab": vertical_stability(state.v_b[:, 2]),
        "r_wstab": roll_pitch_stability(state.w_b[:, :2]),
        "r_fm": foot_clearance(swing, state.foot_contact),
        "r_bc": body_contacts(state.other_contact),
        "r_ts": target_smoothness(foot_target, targets[:, 0], targets[:, 1]),
        "r_ms": command_smoothness(q_des, prev_q_des),
        "r_tau": torque_magnitude(tau),
    }
