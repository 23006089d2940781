"""A procedural quadruped in ``mujoco.MjSpec``: boxes, cylinders, capsules and sphere feet.

Leg conventions:

- bodies ``{leg}_HIP`` (joint ``{leg}_HAA``, axis x), ``{leg}_THIGH`` (``{leg}_HFE``, y),
  ``{leg}_SHANK`` (``{leg}_KFE``, y) and ``{leg}_FOOT`` (no joint), legs LF, RF, LH, RH;
- at zero joint angles the thigh and shank hang straight down: the shank body sits at
  ``(0, 0, -thigh_length)`` in the thigh, the foot sphere centre at ``(0, 0, -shank_length)``
  in the shank (knee to foot centre). The lateral offsets of the real leg are lumped
  into the hip, so that a length scale changes the joint-to-joint distance exactly;
- link geoms ``{leg}_thigh`` and ``{leg}_shank`` are capsules that carry the link mass
  (the compiler computes the inertia from the shape), the foot ``{leg}_foot`` a sphere;
- one motor actuator ``{joint}`` per joint, torque in N m, set by ``legforge.api.set_drive``
  (``actuator.userdata``: torque limit, saturation, speed limit, gear).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from legforge.api import DRIVE_USERDATA, Leg, Motor, set_drive

LEGS = ("LF", "RF", "LH", "RH")
JOINT_TYPES = ("HAA", "HFE", "KFE")
TROT_OFFSETS_RAD = {"LF": 0.0, "RF": np.pi, "LH": np.pi, "RH": 0.0}

# The legs as legforge's robot contract names them: front knees bend back, hind knees forward.
QUADRUPED_LEGS = tuple(
    Leg(
        name=leg,
        joints=tuple(f"{leg}_{jt}" for jt in JOINT_TYPES),
        thigh_body=f"{leg}_THIGH",
        shank_body=f"{leg}_SHANK",
        foot_body=f"{leg}_FOOT",
        foot_geom=f"{leg}_foot",
        knee_sign=-1.0 if leg[1] == "F" else 1.0,
        phase_offset_rad=TROT_OFFSETS_RAD[leg],
    )
    for leg in LEGS
)

# Collision filter: robot geoms (type 2) touch only the ground (affinity 2), never each
# other. Each simulation holds one robot, so this removes only self-collisions.
ROBOT_CONTYPE, GROUND_CONAFFINITY = 2, 2


@dataclass(frozen=True)
class QuadrupedFigures:
    """Dimensions and masses of a quadruped (LF leg; other legs mirrored)."""

    base_mass_kg: float
    base_com_m: tuple[float, float, float]
    base_inertia: tuple[float, float, float, float, float, float]  # ixx iyy izz ixy ixz iyz
    base_box_m: tuple[float, float, float]  # full sizes
    haa_pos_m: tuple[float, float]  # |x|, |y| of the HAA joint in the base
    hip_to_hfe_m: tuple[float, float]  # |x|, |y| from HAA to HFE (all lateral offset lumped)
    hip_mass_kg: float
    hip_com_m: tuple[float, float, float]  # LF, relative to HAA
    hip_inertia: tuple[float, float, float]  # principal, about the hip com
    thigh_length_m: float
    thigh_mass_kg: float
    thigh_radius_m: float
    shank_length_m: float  # knee to foot sphere centre
    shank_mass_kg: float
    shank_radius_m: float
    foot_mass_kg: float
    foot_radius_m: float
    motor: Motor
    gears: dict[str, float]  # joint type -> nominal gear
    haa_range_rad: tuple[float, float]  # left legs; mirrored for right legs
    kp_nm_rad: float
    kd_nms_rad: float
    default_angles_rad: dict[str, float]  # HAA, F_HFE, H_HFE, F_KFE, H_KFE
    joint_damping: float = 0.0
    joint_frictionloss: float = 0.0


def _sign(leg: str) -> tuple[float, float]:
    return (1.0 if leg[1] == "F" else -1.0, 1.0 if leg[0] == "L" else -1.0)


def default_pose(fig: QuadrupedFigures) -> np.ndarray:
    """Joint angles (12,) in the order LF, RF, LH, RH x HAA, HFE, KFE."""
    a = fig.default_angles_rad
    pose = []
    for leg in LEGS:
        front = leg[1] == "F"
        pose += [a["HAA"], a["F_HFE" if front else "H_HFE"], a["F_KFE" if front else "H_KFE"]]
    return np.array(pose)


PHYSICS_STEP_S = 0.005  # 4 physics steps per 20 ms control step


def build_quadruped(
    fig: QuadrupedFigures, name: str, physics_step_s: float = PHYSICS_STEP_S
) -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    spec.modelname = name
    spec.nuser_actuator = DRIVE_USERDATA
    spec.option.timestep = physics_step_s
    spec.compiler.degree = False  # every angle here is in radians (MjSpec's default: degrees)
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_AUTO
    base = spec.worldbody.add_body(name="base", pos=[0, 0, 0.7])
    base.add_freejoint(name="root")
    base.explicitinertial = True
    base.mass = fig.base_mass_kg
    base.ipos = list(fig.base_com_m)
    base.fullinertia = list(fig.base_inertia)
    base.add_geom(
        name="base",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[s / 2 for s in fig.base_box_m],
        contype=ROBOT_CONTYPE,
        conaffinity=0,
        mass=0,
        rgba=[0.8, 0.5, 0.1, 1],
    )
    base.add_site(name="imu", pos=[0, 0, 0])
    for leg in LEGS:
        _add_leg(spec, base, fig, leg)
    for leg in LEGS:
        for jt in JOINT_TYPES:
            _add_actuator(spec, fig, f"{leg}_{jt}", fig.gears[jt])
    return spec


def _add_leg(spec, base, fig: QuadrupedFigures, leg: str) -> None:
    sx, sy = _sign(leg)
    hip = base.add_body(name=f"{leg}_HIP", pos=[sx * fig.haa_pos_m[0], sy * fig.haa_pos_m[1], 0])
    lo, hi = fig.haa_range_rad
    hip.add_joint(
        name=f"{leg}_HAA",
        axis=[1, 0, 0],
        range=[lo, hi] if sy > 0 else [-hi, -lo],
        limited=mujoco.mjtLimited.mjLIMITED_TRUE,
        damping=fig.joint_damping,
        frictionloss=fig.joint_frictionloss,
    )
    hip.explicitinertial = True
    hip.mass = fig.hip_mass_kg
    cx, cy, cz = fig.hip_com_m
    hip.ipos = [sx * cx, sy * cy, cz]
    hip.inertia = list(fig.hip_inertia)
    hx, hy = fig.hip_to_hfe_m
    hip.add_geom(
        name=f"{leg}_hip",
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        size=[0.045, 0, 0],
        fromto=[0, 0, 0, sx * hx, sy * hy, 0],
        contype=0,
        conaffinity=0,
        mass=0,
        rgba=[0.3, 0.3, 0.3, 1],
    )
    thigh = _add_link(
        hip,
        fig,
        f"{leg}_THIGH",
        [sx * hx, sy * hy, 0],
        f"{leg}_HFE",
        f"{leg}_thigh",
        (fig.thigh_radius_m, fig.thigh_length_m, fig.thigh_mass_kg),
        0.6,
    )
    shank = _add_link(
        thigh,
        fig,
        f"{leg}_SHANK",
        [0, 0, -fig.thigh_length_m],
        f"{leg}_KFE",
        f"{leg}_shank",
        (fig.shank_radius_m, fig.shank_length_m - fig.foot_radius_m, fig.shank_mass_kg),
        0.5,
    )
    foot = shank.add_body(name=f"{leg}_FOOT", pos=[0, 0, -fig.shank_length_m])
    foot.add_geom(
        name=f"{leg}_foot",
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=[fig.foot_radius_m, 0, 0],
        mass=fig.foot_mass_kg,
        contype=ROBOT_CONTYPE,
        conaffinity=0,
        condim=3,
        friction=[1.0, 0.005, 0.0001],
        rgba=[0.1, 0.1, 0.1, 1],
    )


def _add_link(parent, fig: QuadrupedFigures, body, pos, joint, geom, shape, grey: float):
    """A pitch-jointed link body hanging straight down: ``shape`` is (radius, length of its
    capsule, mass)."""
    radius, length, mass = shape
    link = parent.add_body(name=body, pos=pos)
    link.add_joint(
        name=joint,
        axis=[0, 1, 0],
        damping=fig.joint_damping,
        frictionloss=fig.joint_frictionloss,
    )
    link.add_geom(
        name=geom,
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        size=[radius, 0, 0],
        fromto=[0, 0, 0, 0, 0, -length],
        mass=mass,
        contype=ROBOT_CONTYPE,
        conaffinity=0,
        rgba=[grey, grey, grey, 1],
    )
    return link


def _add_actuator(spec, fig: QuadrupedFigures, joint: str, gear: float) -> None:
    act = spec.add_actuator(name=joint, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.set_to_motor()
    set_drive(spec, joint, fig.motor, gear)
