"""The joint drives' gains per environment and the control period.

The law itself (PD towards joint targets under a DC-motor torque-speed envelope) is the
backend's contract, ``legforge.api.Drive``; the limits come from each design's compiled
model (``Robot.motor_limits``), so gears and motors move them.
"""

from __future__ import annotations

import numpy as np

CONTROL_PERIOD_S = 0.02  # the policy's step, 50 Hz: 4 physics steps of the built-in 5 ms


def per_env(values, joints: int):
    """One gain for all environments where every design has the same, else ``(n, joints)``."""
    if all(np.array_equal(v, values[0]) for v in values):
        return values[0]
    return np.stack([np.broadcast_to(np.asarray(v, float), (joints,)) for v in values])


def assign_gains(current, ids, values, num_envs: int, joints: int):
    """``current`` gains (shared, or ``(num_envs, joints)``) with environments ``ids`` given
    ``values`` (one per id); stays shared while every new value equals it."""
    if np.ndim(current) < 2 and all(np.array_equal(v, current) for v in values):
        return current
    full = np.array(np.broadcast_to(np.asarray(current, float), (num_envs, joints)))
    full[ids] = [np.broadcast_to(np.asarray(v, float), (joints,)) for v in values]
    return full
