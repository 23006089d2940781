"""The robot state the reward, terminations, signals and observations read, per step."""

from __future__ import annotations

from dataclasses import dataclass, fields

import mujoco
import numpy as np

from legforge.sim.factory import contact_sensor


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


@dataclass(frozen=True)
class Addresses:
    """Where the parts the robot contract names sit in the compiled model (one topology for
    every design): the foot bodies, the contact sensors' ``sensordata`` indices, and the
    driven joints' columns in ``qpos`` (``q``) and ``qvel`` (``qd``)."""

    feet: list[int]
    foot_sensors: list[int]
    other_sensors: list[int]  # the other contact bodies', the base's last
    base_sensor: int
    q: slice
    qd: slice

    @classmethod
    def of(cls, model, robot) -> Addresses:
        """The addresses of ``robot``'s parts in ``model``."""

        def sensor(body):
            i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, contact_sensor(body))
            return int(model.sensor_adr[i])

        legs = robot.legs
        feet = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, leg.foot_body) for leg in legs]
        base = sensor(robot.base_body)
        first = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, robot.joint_names[0])
        q0, d0, joints = model.jnt_qposadr[first], model.jnt_dofadr[first], 3 * len(legs)
        return cls(
            feet=feet,
            foot_sensors=[sensor(leg.foot_body) for leg in legs],
            other_sensors=[sensor(b) for b in robot.contact_bodies()] + [base],
            base_sensor=base,
            q=slice(q0, q0 + joints),
            qd=slice(d0, d0 + joints),
        )


@dataclass
class RobotState:
    """One control step's robot state over environments, ``(n, ...)``: what the gait,
    reward, terminations, signals and observations read. Velocities are in the base
    frame; ``feet`` are world positions ``(n, legs, 3)``; ``height`` is the base's over
    the ground under it; the errors are against the command."""

    base_pos: np.ndarray
    quat: np.ndarray
    v_b: np.ndarray
    w_b: np.ndarray
    gravity_b: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    feet: np.ndarray
    foot_contact: np.ndarray
    other_contact: np.ndarray
    base_contact: np.ndarray
    height: np.ndarray
    vel_error: np.ndarray
    yaw_error: np.ndarray

    @classmethod
    def read(cls, sim, at: Addresses, ground, cmd: np.ndarray, rows=slice(None)) -> RobotState:
        """The state of simulations ``rows`` of ``sim`` (a backend, or the environment with
        its arrays as a saved state put them back) under commands ``cmd`` (all
        environments')."""
        qpos, qvel, sensors = sim.qpos[rows], sim.qvel[rows], sim.sensordata[rows]
        quat = qpos[:, 3:7].copy()
        v_b = quat_rotate_inverse(quat, qvel[:, 0:3])
        w_b = qvel[:, 3:6].copy()  # the free joint's angular velocity is in the body frame
        gravity_b = quat_rotate_inverse(quat, np.tile([0.0, 0.0, -1.0], (len(quat), 1)))
        base_ground = ground.height_at(qpos[:, :2]) if ground else 0.0
        cmd = cmd[rows]
        return cls(
            base_pos=qpos[:, :3].copy(),
            quat=quat,
            v_b=v_b,
            w_b=w_b,
            gravity_b=gravity_b,
            q=qpos[:, at.q].copy(),
            qd=qvel[:, at.qd].copy(),
            feet=sim.xpos[rows][:, at.feet],
            foot_contact=sensors[:, at.foot_sensors] > 0,
            other_contact=sensors[:, at.other_sensors] > 0,
            base_contact=sensors[:, at.base_sensor] > 0,
            height=qpos[:, 2] - base_ground,
            vel_error=np.linalg.norm(cmd[:, :2] - v_b[:, :2], axis=1),
            yaw_error=np.abs(cmd[:, 2] - w_b[:, 2]),
        )

    def assign(self, ids: np.ndarray, other: RobotState) -> None:
        """Environments ``ids`` take ``other``'s state (one row per id)."""
        for f in fields(self):
            getattr(self, f.name)[ids] = getattr(other, f.name)
