"""The robot state the reward, terminations, signals and observations read, per step."""

from __future__ import annotations

import numpy as np


def quat_rotate_inverse(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate world vectors ``v (n, 3)`` into the frames of unit quaternions ``q (n, 4)`` wxyz."""
    w, xyz = q[:, :1], q[:, 1:]
    t = 2.0 * np.cross(xyz, v)
    return v - w * t + np.cross(xyz, t)


def turn_by_yaw(points_xy: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """Horizontal points ``(k, 2)`` or ``(n, k, 2)`` turned by each heading ``yaw (n,)``
    about the vertical: ``(n, k, 2)`` (base-frame offsets to world axes)."""
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    x, y = points_xy[..., 0], points_xy[..., 1]
    return np.stack([c * x - s * y, s * x + c * y], -1)


def robot_state(env, rows=slice(None)) -> dict[str, np.ndarray]:
    """Base velocities, gravity, feet and contacts of ``env``'s environments ``rows``."""
    qpos, qvel, sensors = env.qpos[rows], env.qvel[rows], env.sensordata[rows]
    quat = qpos[:, 3:7]
    v_b = quat_rotate_inverse(quat, qvel[:, 0:3])
    w_b = qvel[:, 3:6].copy()  # the free joint's angular velocity is in the body frame
    gravity_b = quat_rotate_inverse(quat, np.tile([0.0, 0.0, -1.0], (len(quat), 1)))
    base_ground = env.ground.height_at(qpos[:, :2]) if env.ground else 0.0
    cmd = env.commands.cmd[rows]
    return {
        "v_b": v_b,
        "w_b": w_b,
        "gravity_b": gravity_b,
        "feet": env.xpos[rows][:, env.foot_body],  # (n, legs, 3)
        "foot_contact": sensors[:, env.foot_sensor] > 0,
        "other_contact": sensors[:, env.other_sensor] > 0,
        "base_contact": sensors[:, env.base_sensor] > 0,
        "height": qpos[:, 2] - base_ground,
        "vel_error": np.linalg.norm(cmd[:, :2] - v_b[:, :2], axis=1),
        "yaw_error": np.abs(cmd[:, 2] - w_b[:, 2]),
    }
