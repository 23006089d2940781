"""The per-step signals an environment records and objectives read: declared once, here.

A rollout's signals are arrays shaped ``(steps, num_envs, ...)``; an objective names the
ones it reads in ``Objective.signals`` and gets each with the shape given here.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Signal:
    name: str
    unit: str
    shape: str
    description: str


SIGNALS: dict[str, Signal] = {
    s.name: s
    for s in (
        Signal("vel_error_mps", "m/s", "(steps, envs)", "e_v = |v_xy_cmd - v_xy|, base frame"),
        Signal("yaw_rate_error_rad_s", "rad/s", "(steps, envs)", "e_w = |w_z_cmd - w_z|"),
        Signal(
            "joint_torque_nm",
            "N m",
            "(steps, envs, joints)",
            "joint torque, mean over the physics substeps of a control step",
        ),
        Signal("joint_speed_rad_s", "rad/s", "(steps, envs, joints)", "joint speed, substep mean"),
        Signal(
            "mech_power_w",
            "W",
            "(steps, envs)",
            "positive mechanical power summed over joints, substep mean",
        ),
        Signal("base_speed_mps", "m/s", "(steps, envs)", "horizontal base speed |v_xy|"),
        Signal("total_mass_kg", "kg", "(envs,)", "the design's total mass (per environment)"),
        Signal("diverged", "", "(steps, envs)", "the simulation diverged at this step (reset)"),
        Signal("fell", "", "(steps, envs)", "the robot fell at this step (reset)"),
    )
}
