"""The built-in robots: ``custom_quadruped`` (ANYmal C body, 0.35 m links) and ``anymal_b``.

Figures from ../shared/reference/robots.yaml (ANYbotics URDFs, IsaacLab actuator
figures, Vitruvio); each number says where it comes from.
"""

from __future__ import annotations

from dataclasses import replace
from typing import ClassVar, Literal

import mujoco
import numpy as np
from pydantic import Field, field_validator

from legforge.api import JOINT_ROLES, DesignDefault, Motor, PluginConfig, Robot
from legforge.plugins.robots.model_file import CONTROL_PERIOD_S
from legforge.plugins.robots.quadruped import (
    GROUND_CONAFFINITY,
    PHYSICS_STEP_S,
    QUADRUPED_LEGS,
    QuadrupedFigures,
    build_quadruped,
    default_pose,
)

# ANYmal C drive seen at the knee (gear 8.0): 80 N m effort, 120 N m saturation,
# 7.5 rad/s (URDF, IsaacLab DCMotor). Motor side = joint side / 8.0 (docs/design.md).
# Rotor inertia: an assumption, no public source gives it (robots.yaml: null); 1.5e-4
# kg m^2 puts 0.0096 kg m^2 of reflected inertia on the nominal knee.
ANYMAL_C_MOTOR = Motor(
    peak_torque_nm=80.0 / 8.0,
    saturation_torque_nm=120.0 / 8.0,
    max_speed_rad_s=7.5 * 8.0,
    rotor_inertia_kgm2=1.5e-4,
)

ANYMAL_ANGLES = {"HAA": 0.0, "F_HFE": 0.4, "H_HFE": -0.4, "F_KFE": -0.8, "H_KFE": 0.8}  # LG_C

CUSTOM_QUADRUPED = QuadrupedFigures(
    base_mass_kg=26.373,  # anymal_c.base.mass_composite (HAA drives included)
    base_com_m=(-0.0178, -0.0002, 0.0085),
    base_inertia=(0.2167, 1.7852, 1.8337, 0.0092, 0.0589, -0.0002),
    base_box_m=(0.58, 0.14, 0.18),  # U_C trunk box (drive housings not modelled)
    haa_pos_m=(0.2999, 0.104),
    hip_to_hfe_m=(0.0599, 0.08381 + 0.1003),  # HAA->HFE plus the thigh's lateral offset
    hip_mass_kg=2.781,
    hip_com_m=(0.0567, 0.0174, -0.0005),
    hip_inertia=(0.003296, 0.004938, 0.005833),
    thigh_length_m=0.35,  # docs/design.md: 350 mm thigh and shank
    thigh_mass_kg=3.071,  # anymal_c thigh incl. KFE drive, at nominal length
    thigh_radius_m=0.04,
    shank_length_m=0.35,
    shank_mass_kg=0.33842,  # anymal_c shank without foot
    shank_radius_m=0.025,
    foot_mass_kg=0.25,
    foot_radius_m=0.03,
    motor=ANYMAL_C_MOTOR,
    gears={"HAA": 5.6, "HFE": 5.6, "KFE": 8.0},  # docs/design.md: nominal gears
    haa_range_rad=(-0.72, 0.49),
    kp_nm_rad=80.0,  # LG_C stiffness
    kd_nms_rad=2.0,  # LG_C damping
    default_angles_rad=ANYMAL_ANGLES,
)

# ANYmal B joints: URDF command effort 40 N m; ANYdrive 40 N m peak, 12 rad/s (VIT),
# directly actuated (gear 1 in Vitruvio). Saturation taken as 1.5 x effort, as for C.
ANYDRIVE_B = Motor(
    peak_torque_nm=40.0,
    saturation_torque_nm=60.0,
    max_speed_rad_s=12.0,
    rotor_inertia_kgm2=0.0096,  # assumption: the reflected inertia of C's nominal knee
)

ANYMAL_B = QuadrupedFigures(
    base_mass_kg=16.7935,
    base_com_m=(-0.00196, -0.00141, 0.05021),
    base_inertia=(0.217391, 0.639433, 0.624141, -0.001329, -0.002282, -0.001381),
    base_box_m=(0.531, 0.27, 0.24),
    haa_pos_m=(0.277, 0.116),
    hip_to_hfe_m=(0.0635, 0.130),  # lateral_haa_to_foot lumped into the hip
    hip_mass_kg=1.42462,
    hip_com_m=(0.0645, -0.0038, -0.0002),
    hip_inertia=(0.002430, 0.002303, 0.001981),
    thigh_length_m=0.25,
    thigh_mass_kg=1.63498,
    thigh_radius_m=0.035,
    shank_length_m=0.3143,  # knee to sphere centre
    shank_mass_kg=0.34738 - 0.14,  # shank + adapter, less the foot part
    shank_radius_m=0.02,
    foot_mass_kg=0.14,  # Vitruvio end-effector mass 0.1402
    foot_radius_m=0.031,
    motor=ANYDRIVE_B,
    gears={"HAA": 1.0, "HFE": 1.0, "KFE": 1.0},
    haa_range_rad=(-0.72, 0.49),
    kp_nm_rad=80.0,
    kd_nms_rad=2.0,
    default_angles_rad=ANYMAL_ANGLES,
)

LENGTH_SPACE = {
    "thigh_length_scale": DesignDefault(nominal=1.0, low=0.6, high=1.4),
    "shank_length_scale": DesignDefault(nominal=1.0, low=0.6, high=1.4),
}


class QuadrupedConfig(PluginConfig):
    pd_gains: Literal["fixed", "scaled"] = Field(
        "fixed",
        description="Joint PD gains: fixed (the robot's, for every design) or scaled with each "
        "leg's length (kp and kd times thigh + shank over their nominal sum), so that a longer "
        "leg's joints hold its larger gravity torques as stiffly.",
    )
    kp_nm_rad: float | None = Field(
        None, gt=0, description="Joint stiffness, N m/rad; unset: the robot's own figure."
    )
    kd_nms_rad: float | None = Field(
        None, ge=0, description="Joint damping, N m s/rad; unset: the robot's own figure."
    )
    motor_torque_scale: float = Field(
        1.0,
        gt=0,
        description="The motors' peak and saturation torques times this: an assumption about "
        "the drive (the paper's actuator network is not public), for checking how far an "
        "answer rests on it (`legforge sensitivity`); a policy scores under any value.",
    )
    motor_speed_scale: float = Field(
        1.0, gt=0, description="The motors' speed limit times this (an assumption, as above)."
    )
    rotor_inertia_scale: float = Field(
        1.0,
        gt=0,
        description="The rotors' inertia times this, so the reflected inertia (armature) at "
        "every gear too (an assumption: the rotor inertia is not published).",
    )
    physics_step_s: float = Field(
        PHYSICS_STEP_S,
        gt=0,
        le=CONTROL_PERIOD_S,
        description="Physics step, s; the 20 ms control step is simulated in 0.02 / "
        "physics_step_s steps, so it must divide 0.02 (0.005, 0.0025, 0.002, 0.001, ...). "
        "A finer step is slower and resolves the torques of short, light legs better "
        "(docs/notes/reproduction-notebook.md, 'Does the 5 ms physics step resolve the costs?').",
    )

    @field_validator("physics_step_s")
    @classmethod
    def _divides_the_control_step(cls, step: float) -> float:
        steps = CONTROL_PERIOD_S / step
        if abs(steps - round(steps)) > 1e-6:
            raise ValueError(
                f"{step:g} s does not divide the 0.02 s control step; give 0.02 / n, e.g. "
                "0.005, 0.0025, 0.002 or 0.001"
            )
        return step


class QuadrupedRobot(Robot):
    """Base of the built-in quadrupeds: a figures table turned into a spec."""

    Config = QuadrupedConfig
    figures: ClassVar[QuadrupedFigures]
    legs = QUADRUPED_LEGS
    ground_conaffinity = GROUND_CONAFFINITY

    def build_spec(self):
        figures = replace(self.figures, motor=self.drive_motor())
        return build_quadruped(figures, self.name, self.config.physics_step_s)

    def drive_motor(self) -> Motor:
        """The figures' motor under the config's assumptions (torque, speed, rotor scales)."""
        m, c = self.figures.motor, self.config
        return replace(
            m,
            peak_torque_nm=m.peak_torque_nm * c.motor_torque_scale,
            saturation_torque_nm=m.saturation_torque_nm * c.motor_torque_scale,
            max_speed_rad_s=m.max_speed_rad_s * c.motor_speed_scale,
            rotor_inertia_kgm2=m.rotor_inertia_kgm2 * c.rotor_inertia_scale,
        )

    def default_joint_pos(self) -> np.ndarray:
        return default_pose(self.figures)

    def pd_gains(self, model) -> tuple[float, float] | tuple[np.ndarray, np.ndarray]:
        kp = self.config.kp_nm_rad or self.figures.kp_nm_rad
        kd = self.figures.kd_nms_rad if self.config.kd_nms_rad is None else self.config.kd_nms_rad
        if self.config.pd_gains == "fixed":
            return kp, kd  # the same for every design
        nominal = self.figures.thigh_length_m + self.figures.shank_length_m
        scale = []
        for leg in self.legs:  # the compiled design's own link lengths
            shank = model.body_pos[
                mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, leg.shank_body)
            ]
            foot = model.body_pos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, leg.foot_body)]
            scale += [(-shank[2] - foot[2]) / nominal] * len(leg.joints)
        scale = np.array(scale)
        return kp * scale, kd * scale

    def motor(self, joint: str) -> tuple[Motor, float]:
        role = JOINT_ROLES[self.joint_names.index(joint) % 3]
        return self.drive_motor(), self.figures.gears[role.upper()]


class CustomQuadruped(QuadrupedRobot):
    """ANYmal C main body with 0.35 m thigh and shank (the paper's design space)."""

    name = "custom_quadruped"
    figures = CUSTOM_QUADRUPED
    design_defaults = {
        **LENGTH_SPACE,
        "hip_gear_ratio": DesignDefault(nominal=5.6, low=3.0, high=9.0),
        "knee_gear_ratio": DesignDefault(nominal=8.0, low=4.0, high=12.0),
    }


class AnymalB(QuadrupedRobot):
    """ANYmal B (0.25 m thigh, 0.31 m shank), for the comparison with Vitruvio."""

    name = "anymal_b"
    figures = ANYMAL_B
    design_defaults = dict(LENGTH_SPACE)
