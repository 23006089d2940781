"""Policies modulating trajectory generators (Lee et al. 2020): phases, foot paths, IK.

Each foot has a phase generator; the policy offsets its frequency and adds a residual
to the periodic foot target; inverse kinematics of the design's own leg (its link
lengths, read from the compiled model) turns foot targets into joint targets.
Arrays are ``(num_envs, legs, ...)``, legs in the robot's order (``Robot.legs``).
"""

from __future__ import annotations

import numpy as np

BASE_FREQUENCY_HZ = 1.25  # our choice: a trot at 1.25 Hz, as in Lee et al. 2020
CLEARANCE_SHARE = 0.12  # swing height as a share of (thigh + shank)


def phase_offsets(legs) -> np.ndarray:
    """Each leg's gait phase offset ``(legs,)``, rad (``Leg.phase_offset_rad``)."""
    return np.array([leg.phase_offset_rad for leg in legs])


class LegGeometry:
    """Per-environment leg dimensions, ``(num_envs, legs)`` each, and each knee's sense."""

    def __init__(self, hip_x, hip_y, thigh, shank, knee_sign):
        self.hip_x, self.hip_y = hip_x, hip_y  # HAA -> HFE offset in the hip frame
        self.thigh, self.shank = thigh, shank
        self.knee_sign = knee_sign  # (legs,)

    @classmethod
    def from_models(cls, models, legs) -> LegGeometry:
        """Read each model's compiled leg dimensions (the design's own link lengths) for the
        robot's ``legs`` (``Robot.legs``)."""
        import mujoco

        dims = np.zeros((4, len(models), len(legs)))
        for i, m in enumerate(models):
            for j, leg in enumerate(legs):

                def pos(name, m=m):
                    return m.body_pos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)]

                dims[0, i, j], dims[1, i, j] = pos(leg.thigh_body)[:2]
                dims[2, i, j] = -pos(leg.shank_body)[2]
                dims[3, i, j] = -pos(leg.foot_body)[2]
        return cls(*dims, np.array([leg.knee_sign for leg in legs]))

    def standing_height(self, pose: np.ndarray, foot_radius_m: float) -> np.ndarray:
        """Height of the HAA joints above flat ground at joint angles ``pose (n, legs, 3)``."""
        return -self.forward(pose)[..., 2].min(axis=-1) + foot_radius_m

    def forward(self, q: np.ndarray) -> np.ndarray:
        """Foot centre relative to the HAA joint, base axes, from joints ``(n, legs, 3)``."""
        q1, q2, q3 = q[..., 0], q[..., 1], q[..., 2]
        x = self.hip_x - self.thigh * np.sin(q2) - self.shank * np.sin(q2 + q3)
        zs = -self.thigh * np.cos(q2) - self.shank * np.cos(q2 + q3)
        y = self.hip_y * np.cos(q1) - zs * np.sin(q1)
        z = self.hip_y * np.sin(q1) + zs * np.cos(q1)
        return np.stack([x, y, z], axis=-1)

    def inverse(self, p: np.ndarray) -> np.ndarray:
        """Joint angles ``(n, legs, 3)`` that put each foot at ``p`` (relative to HAA)."""
        px, py, pz = p[..., 0], p[..., 1], p[..., 2]
        r2 = py**2 + pz**2
        zs = -np.sqrt(np.maximum(r2 - self.hip_y**2, 1e-6))
        q1 = np.arctan2(pz, py) - np.arctan2(zs, self.hip_y)
        x = px - self.hip_x
        reach = 0.98 * (self.thigh + self.shank)
        d2 = np.minimum(x**2 + zs**2, reach**2)
        c3 = (d2 - self.thigh**2 - self.shank**2) / (2 * self.thigh * self.shank)
        q3 = self.knee_sign * np.arccos(np.clip(c3, -1.0, 1.0))
        alpha = np.arctan2(-x, -zs)
        q2 = alpha - np.arctan2(self.shank * np.sin(q3), self.thigh + self.shank * np.cos(q3))
        q1 = (q1 + np.pi) % (2 * np.pi) - np.pi
        return np.stack([q1, q2, q3], axis=-1)


def foot_path(phase: np.ndarray, clearance_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Periodic foot height offset ``(n, legs)`` and the swing mask (phase in [0, pi))."""
    swing = phase < np.pi
    height = np.where(swing, clearance_m * np.sin(np.minimum(phase, np.pi)), 0.0)
    return height, swing


def advance(phase: np.ndarray, frequency_hz: np.ndarray, dt_s: float) -> np.ndarray:
    return (phase + 2 * np.pi * frequency_hz * dt_s) % (2 * np.pi)
