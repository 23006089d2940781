"""The joint drives a physics backend runs at every physics step (docs/design.md, Environment).

Each driven joint follows a PD law towards its target under a DC-motor torque-speed
envelope (as IsaacLab's ``DCMotor``): less torque the faster the joint turns. The gains
and limits come from each design's compiled model (``Robot.pd_gains``,
``Robot.motor_limits``), so gears and motors move them. ``Backend.control`` runs one
control step of ``substeps`` physics steps under this law; a batched GPU backend runs it
inside its own kernels, and ``legforge.testing.check_plugin`` compares it with the law
below.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np


def envelope_torque(tau: np.ndarray, qd: np.ndarray, limits: np.ndarray) -> np.ndarray:
    """``tau`` clipped to the envelope at joint speeds ``qd``; ``limits (n, 3, joints)``:
    torque limit, saturation torque and speed limit."""
    torque, saturation, speed = limits[:, 0], limits[:, 1], limits[:, 2]
    top = np.clip(saturation * (1.0 - qd / speed), 0.0, torque)
    bottom = np.clip(saturation * (-1.0 - qd / speed), -torque, 0.0)
    return np.clip(tau, bottom, top)


@dataclass(frozen=True)
class Drive:
    """Every simulation's joint drives: gains ``kp``, ``kd`` (one for all simulations,
    ``(joints,)`` or a number, or one row each, ``(num_envs, joints)``), the envelope
    ``limits (num_envs, 3, joints)``, and where the driven joints sit in ``qpos``
    (``q``) and ``qvel`` (``qd``); actuator k drives joint k."""

    kp: np.ndarray
    kd: np.ndarray
    limits: np.ndarray
    q: slice
    qd: slice

    def torque(self, q_des: np.ndarray, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The motors' torques ``(num_envs, joints)`` at joint positions ``q`` and speeds
        ``qd`` towards ``q_des``."""
        return envelope_torque(self.kp * (q_des - q) - self.kd * qd, qd, self.limits)


class ControlStep(NamedTuple):
    """One control step's means over its physics steps, ``(num_envs, joints)``: torque,
    joint speed and positive mechanical power; and which simulations failed, ``(num_envs,)``."""

    tau: np.ndarray
    qd: np.ndarray
    power: np.ndarray
    failed: np.ndarray


def control_substeps(backend, q_des, drive: Drive, substeps: int, log=None) -> ControlStep:
    """``substeps`` physics steps of ``backend`` under ``drive`` towards ``q_des``, the
    torques recomputed from the state before each (the law every backend follows).
    ``log`` (a list) receives each physics step's torques."""
    n, joints = q_des.shape
    tau_sum = np.zeros((n, joints))
    qd_sum = np.zeros_like(tau_sum)
    power_sum = np.zeros_like(tau_sum)
    failed = np.zeros(n, dtype=bool)
    for _ in range(substeps):
        q, qd = backend.qpos[:, drive.q], backend.qvel[:, drive.qd]
        tau = drive.torque(q_des, q, qd)
        backend.ctrl[:] = tau
        if log is not None:
            log.append(tau)
        tau_sum += tau
        qd_sum += qd
        power_sum += np.maximum(tau * qd, 0.0)
        failed |= backend.step()
    k = 1.0 / substeps
    return ControlStep(tau_sum * k, qd_sum * k, power_sum * k, failed)
