"""The legged-robot contract: everything legforge's core reads about a robot, and its design.

Core never looks inside a robot plugin: the environment, the gait, the model factory and
``legforge describe`` read only what ``Robot`` declares here. A robot is a
``mujoco.MjSpec``, built in code or read from a model file (the ``mjcf`` robot), with

- a free joint on the base body ``base_body``, then the joints of ``legs`` in leg order
  (each leg: abduction HAA about the base's x axis, hip flexion HFE and knee KFE about its
  y axis, either sense), so that their positions follow the free joint's seven in ``qpos``;
- one motor actuator per leg joint, in the same order, torque in N m (ctrl = torque);
- per leg a thigh body (moved by HFE), a shank body (moved by KFE) and a foot body on the
  shank with a sphere geom. Offsets between the joints and the foot are taken as the
  compiled model has them at zero joint angles; the gait's kinematics reads them back from
  each compiled design (``legforge.sim.gait.LegGeometry``), so a design parameter that
  moves a body moves the gait's leg with it;
- geoms that collide with a ground whose ``conaffinity`` is ``ground_conaffinity``.

legforge adds the ground, the foot friction and one contact sensor per foot, per
``contact_bodies`` body and for the base; it derives the standing height from the legs
and ``default_joint_pos``. ``legforge.testing.check_plugin`` builds a robot and steps the
environment with it.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from legforge.api.errors import UserError
from legforge.api.plugin import Plugin, PluginConfig

if TYPE_CHECKING:
    import mujoco


RECIPE_LEG_M = 0.7  # thigh + shank of custom_quadruped's nominal design, the recipe's robot
JOINT_ROLES = ("haa", "hfe", "kfe")
"""A leg's joints by role (the names of ``gear_ratio``'s groups): abduction, hip flexion, knee."""
LINKS = ("thigh", "shank")
"""A leg's links (the names of ``link_length_scale``'s groups): hip to knee, knee to foot."""


@dataclass(frozen=True)
class Motor:
    """The motor side of a joint drive; a gear g maps it to the joint (docs/design.md)."""

    peak_torque_nm: float
    saturation_torque_nm: float
    max_speed_rad_s: float
    rotor_inertia_kgm2: float

    def at_joint(self, gear: float) -> tuple[float, float, float, float]:
        """(torque_limit_nm, saturation_nm, speed_limit_rad_s, armature_kgm2) at gear g."""
        return (
            gear * self.peak_torque_nm,
            gear * self.saturation_torque_nm,
            self.max_speed_rad_s / gear,
            self.rotor_inertia_kgm2 * gear**2,
        )


DRIVE_USERDATA = 4
"""``actuator.userdata`` of a drive set by ``set_drive``: torque limit (N m), saturation
torque (N m), speed limit (rad/s), gear (what ``Robot.motor_limits`` and ``legforge
describe`` read by default)."""


def set_drive(spec: mujoco.MjSpec, joint: str, motor: Motor, gear: float) -> None:
    """Make ``joint``'s actuator the drive of ``motor`` at ``gear``: torque limits, the
    torque-speed envelope in its userdata and the reflected rotor inertia as armature."""
    import mujoco

    torque, saturation, speed, armature = motor.at_joint(gear)
    act = spec.actuator(joint)
    act.ctrlrange = [-torque, torque]
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    act.forcerange = [-torque, torque]
    act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    act.userdata = [torque, saturation, speed, gear]
    spec.joint(joint).armature = armature


@dataclass(frozen=True)
class Leg:
    """One leg: its three joints and the bodies the gait's kinematics reads."""

    name: str
    joints: tuple[str, str, str]
    """Joint names: abduction (HAA, about x), hip flexion (HFE, y), knee (KFE, y)."""
    thigh_body: str
    """The body the HFE joint moves."""
    shank_body: str
    """The body the KFE joint moves (a child of the thigh)."""
    foot_body: str
    """The foot's body (a child of the shank); its origin is the foot sphere's centre."""
    foot_geom: str
    """The sphere that touches the ground (its radius and friction are read and set)."""
    knee_sign: float
    """-1: the knee bends backwards (ANYmal's front legs); +1: forwards (its hind legs)."""
    phase_offset_rad: float = 0.0
    """This leg's gait phase offset (a trot: diagonal pairs half a period apart)."""


class DesignDefault(BaseModel):
    """A robot's default range for one design parameter."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    nominal: float
    low: float
    high: float


class Robot(Plugin):
    """A legged robot built in code as a ``mujoco.MjSpec`` (the contract above)."""

    design_defaults: ClassVar[dict[str, DesignDefault]] = {}
    """Design parameters this robot supports, by design-parameter plugin name."""
    legs: ClassVar[tuple[Leg, ...]] = ()
    """The legs, in the order of the joints and actuators."""
    base_body: ClassVar[str] = "base"
    """The floating base (the free joint's body); its ground contact is a fall."""
    ground_conaffinity: ClassVar[int] = 1
    """The ground's ``conaffinity``: what the robot's geoms' ``contype`` collides with."""
    discard_visual: ClassVar[bool] = False
    """Simulate without the purely visual geoms and their meshes (MuJoCo's
    ``compiler.discardvisual``; masses and inertias are unchanged). A robot with visual
    meshes sets it: one compiled design then holds kilobytes, not tens of megabytes. Renders
    and exported model files keep everything."""

    @classmethod
    def design_default(cls, kind: str, entry: dict, robot: dict) -> DesignDefault | None:
        """The default range of design parameter ``kind`` for the experiment's
        ``robot.design`` entry ``entry`` and ``robot`` section (by default
        ``design_defaults[kind]``); a robot read from a file gives its file's figures."""
        return cls.design_defaults.get(kind)

    def motor(self, joint: str) -> tuple[Motor, float] | None:
        """The motor behind ``joint`` and its nominal gear, for ``gear_ratio``; None: the
        robot declares none (its gear cannot be a design parameter)."""
        return None

    @classmethod
    def recipe_scale(cls, robot: dict) -> float | None:
        """The robot's size against the leg the training recipe was tuned on
        (``RECIPE_LEG_M``), for the experiment's ``robot`` section: where a number, the
        command speeds left unset scale by its square root (equal Froude number) and the
        foot residual left unset by it. None (the default, and the built-in robots'): the
        recipe's figures as they are."""
        return None

    @abc.abstractmethod
    def build_spec(self) -> mujoco.MjSpec:
        """A fresh spec of the robot at its nominal design (no ground)."""

    @abc.abstractmethod
    def default_joint_pos(self) -> np.ndarray:
        """The nominal stance: joint angles ``(num_joints,)``, rad, in leg order."""

    @abc.abstractmethod
    def pd_gains(self, model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
        """Joint PD gains ``(kp_nm_rad, kd_nms_rad)`` for a compiled design, each a scalar or
        ``(num_joints,)``: a robot whose gains should scale with the design reads it here."""

    def motor_limits(self, model: mujoco.MjModel) -> np.ndarray:
        """The torque-speed envelope of each joint's drive, ``(3, num_joints)``: torque limit
        (N m), saturation torque (N m) and speed limit (rad/s). By default the first three
        ``actuator.userdata`` values of each actuator."""
        return model.actuator_user[:, :3].T

    @property
    def joint_names(self) -> list[str]:
        return [joint for leg in self.legs for joint in leg.joints]

    def joints_of(self, roles) -> list[str]:
        """Every leg's joints of ``roles`` (from ``JOINT_ROLES``), in leg order."""
        picks = [JOINT_ROLES.index(r) for r in roles]
        return [leg.joints[i] for leg in self.legs for i in picks]

    def contact_bodies(self) -> list[str]:
        """Non-foot bodies whose ground contact the reward penalises (default: thighs and
        shanks)."""
        return [body for leg in self.legs for body in (leg.thigh_body, leg.shank_body)]


class DesignParameterConfig(PluginConfig):
    """Bounds and nominal value of one design parameter; defaults come from the robot."""

    low: float | None = Field(None, description="Lower bound (default: the robot's).")
    high: float | None = Field(None, description="Upper bound (default: the robot's).")
    nominal: float | None = Field(
        None, description="Nominal value, the optimiser's start (default: the robot's)."
    )
    choices: list[float] | None = Field(
        None,
        description="The only values allowed (a catalogue: gear ratios, stock lengths), instead "
        "of low and high; the nominal value must be one of them.",
    )

    @model_validator(mode="after")
    def _nominal_in_bounds(self):
        if self.choices is not None:
            if len(self.choices) < 2:
                raise ValueError(
                    "choices needs at least two values (a single value is a fixed design: "
                    "leave the parameter out of robot.design, or set it as its nominal)"
                )
            if len(set(self.choices)) != len(self.choices):
                dupes = sorted({c for c in self.choices if self.choices.count(c) > 1})
                raise ValueError(f"choices lists {', '.join(f'{c:g}' for c in dupes)} twice")
            self.choices = sorted(self.choices)
            self.low, self.high = self.choices[0], self.choices[-1]
            if self.nominal is None or self.nominal not in self.choices:
                raise ValueError(
                    f"nominal {self.nominal} is not one of the choices "
                    f"{', '.join(f'{c:g}' for c in self.choices)}"
                )
            return self
        missing = [k for k in ("low", "high", "nominal") if getattr(self, k) is None]
        if missing:
            raise ValueError(
                f"the robot gives no default {', '.join(missing)} for this parameter; "
                "set low, high and nominal"
            )
        if not self.low < self.high:
            raise ValueError(f"low ({self.low}) must be below high ({self.high})")
        if not self.low <= self.nominal <= self.high:
            raise ValueError(
                f"nominal {self.nominal} is outside the bounds [{self.low}, {self.high}]"
            )
        return self


class DesignParameter(Plugin):
    """An editor that changes a robot's spec, before compilation, for one scalar value."""

    Config: ClassVar[type[PluginConfig]] = DesignParameterConfig
    unit: ClassVar[str] = ""
    """Unit of the value (empty for a dimensionless scale)."""

    @classmethod
    def default_name(cls, config: dict) -> str:
        """The name of an entry that gives none (by default the plugin's); a parameter with
        groups names itself after them (``links: [thigh]``: ``thigh_length_scale``)."""
        return cls.name

    @abc.abstractmethod
    def apply(self, spec: mujoco.MjSpec, robot: Robot, value: float) -> None:
        """Edit ``spec`` (built by ``robot``) in place for this parameter at ``value``."""


def _frame(model, body: int, ancestor: int) -> tuple[np.ndarray, np.ndarray]:
    """Rotation and position ``(R, p)`` of ``body``'s frame in ``ancestor``'s (zero angles)."""
    import mujoco

    chain = []
    while body != ancestor:
        if body == 0:
            raise ValueError("not an ancestor")
        chain.append(body)
        body = model.body_parentid[body]
    rot, pos = np.eye(3), np.zeros(3)
    for b in reversed(chain):
        pos = pos + rot @ model.body_pos[b]
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, model.body_quat[b])
        rot = rot @ mat.reshape(3, 3)
    return rot, pos


def leg_frames(model, leg) -> dict:
    """A leg of a compiled model at zero joint angles, in the base's axes: the HAA joint's
    position ``haa`` in the base, the vectors HAA to HFE (``hip``), HFE to KFE (``thigh``)
    and KFE to the foot (``shank``), and each joint's ``axis_sign`` against x, y, y."""
    import mujoco

    def body(name):
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)

    joints = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in leg.joints]
    owners = [int(model.jnt_bodyid[j]) for j in joints]
    free = [b for b in _ancestors(model, owners[0]) if _free(model, b)]
    if not free:
        raise UserError(f"leg {leg.name}: no body above its joints has a free joint (the base)")
    base = free[0]
    try:
        r0, p0 = _frame(model, owners[0], base)
        r1, p1 = _frame(model, owners[1], owners[0])
        r2, p2 = _frame(model, owners[2], owners[1])
        _, p3 = _frame(model, body(leg.foot_body), owners[2])
    except ValueError:
        raise UserError(
            f"leg {leg.name}: its joints {', '.join(leg.joints)} and foot {leg.foot_body} "
            "must follow each other down one branch of the body tree"
        ) from None
    jpos = [model.jnt_pos[j] for j in joints]
    to_base = [r0, r0 @ r1, r0 @ r1 @ r2]
    axes = [to_base[k] @ model.jnt_axis[j] for k, j in enumerate(joints)]
    signs = []
    for k, (axis, want) in enumerate(zip(axes, (0, 1, 1), strict=True)):
        if abs(abs(axis[want]) - 1.0) > 1e-3:
            raise UserError(
                f"leg {leg.name}: joint {leg.joints[k]} turns about {np.round(axis, 3).tolist()} "
                f"in the base's axes; legforge's gait takes legs whose abduction turns about the "
                "base's x axis and whose hip and knee turn about its y axis (either sense)"
            )
        signs.append(np.sign(axis[want]))
    return {
        "haa": p0 + r0 @ jpos[0],
        "hip": r0 @ (p1 + r1 @ jpos[1] - jpos[0]),
        "thigh": to_base[1] @ (p2 + r2 @ jpos[2] - jpos[1]),
        "shank": to_base[2] @ (p3 - jpos[2]),
        "axis_sign": np.array(signs),
    }


def _free(model, body: int) -> bool:
    import mujoco

    first, count = model.body_jntadr[body], model.body_jntnum[body]
    return bool(count) and model.jnt_type[first] == mujoco.mjtJoint.mjJNT_FREE


def _ancestors(model, body: int) -> list[int]:
    out = []
    while body != 0:
        out.append(body)
        body = int(model.body_parentid[body])
    return out
