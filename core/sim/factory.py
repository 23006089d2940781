"""Designs to compiled models: the robot's spec, edited by its design parameters, plus ground.

A design is a vector in the order of the experiment's design space. Every edit is
made on the ``MjSpec`` before compilation, so derived quantities (inertias, body
masses, armature in the mass matrix) follow. Models are cached per design and
foot friction, since an optimisation asks for the same models many times.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import mujoco
import numpy as np

from legforge.api import DesignParameter, Robot, leg_frames, to_unit
from legforge.api.errors import UserError
from legforge.sim.terrain_field import TerrainField


@dataclass(frozen=True)
class DesignDim:
    """One axis of a design space, with its editor."""

    name: str
    param: DesignParameter
    low: float
    high: float
    nominal: float
    observed: tuple[float, float] | None = None
    choices: tuple[float, ...] | None = None
    """A catalogue's allowed values (None: any value in [low, high])."""
    """The range the policy observes the value in, scaled to [-1, 1]: the range it was trained
    over (default: [low, high]). An optimisation may search a narrower box than that."""

    def to_unit(self, value: float) -> float:
        return to_unit(value, *(self.observed or (self.low, self.high)))


class ModelFactory:
    def __init__(
        self,
        robot: Robot,
        dims: list[DesignDim],
        ground: TerrainField | None,
        cache_size: int = 256,
    ):
        self.robot, self.dims, self.ground = robot, dims, ground
        self._cache: OrderedDict[tuple, mujoco.MjModel] = OrderedDict()
        self.cache_size = cache_size

    @property
    def nominal(self) -> np.ndarray:
        return np.array([d.nominal for d in self.dims])

    def check(self, design) -> np.ndarray:
        """The design as an array, or a UserError naming the parameter out of its bounds."""
        design = np.asarray(design, dtype=float).reshape(-1)
        if design.shape != (len(self.dims),):
            raise UserError(
                f"a design of {self.robot.name} has {len(self.dims)} values "
                f"({', '.join(d.name for d in self.dims)}), got {design.size}"
            )
        for dim, value in zip(self.dims, design, strict=True):
            if not (dim.low - 1e-9 <= value <= dim.high + 1e-9) or not np.isfinite(value):
                raise UserError(
                    f"design parameter {dim.name} = {value:g} is outside its bounds "
                    f"[{dim.low:g}, {dim.high:g}]"
                )
        return design

    def to_unit(self, design) -> np.ndarray:
        """The design scaled to [-1, 1] per axis, as the policy observes it."""
        return np.array([d.to_unit(v) for d, v in zip(self.dims, design, strict=True)])

    def spec(self, design, foot_friction: float = 1.0) -> mujoco.MjSpec:
        """The design's spec: the robot edited by each design parameter, sensors, ground."""
        return self._spec(self.check(design), foot_friction)

    def _spec(self, design: np.ndarray, foot_friction: float) -> mujoco.MjSpec:
        spec = self.robot.build_spec()
        for dim, value in zip(self.dims, design, strict=True):
            dim.param.apply(spec, self.robot, float(value))
        for leg in self.robot.legs:
            spec.geom(leg.foot_geom).friction = [foot_friction, 0.005, 0.0001]
        add_contact_sensors(spec, self.robot)
        if self.ground is not None:
            self.ground.add_to(spec, self.robot.ground_conaffinity)
        return spec

    def model(self, design: np.ndarray, foot_friction: float = 1.0) -> mujoco.MjModel:
        """The compiled model of a checked design (``check``), cached; for simulation, so
        without the robot's visual-only geoms where it says so (``Robot.discard_visual``)."""
        key = (tuple(np.round(np.asarray(design, float), 12)), round(foot_friction, 9))
        model = self._cache.get(key)
        if model is None:
            spec = self._spec(design, foot_friction)
            spec.compiler.discardvisual = self.robot.discard_visual
            model = spec.compile()
            self._cache[key] = model
            if len(self._cache) > self.cache_size:
                self._cache.popitem(last=False)
        else:
            self._cache.move_to_end(key)
        return model


def contact_sensor(body: str) -> str:
    """The name of the contact sensor legforge adds for ``body``."""
    return f"legforge_contact_{body}"


def add_contact_sensors(spec: mujoco.MjSpec, robot: Robot) -> None:
    """One ground-contact sensor per foot, per ``robot.contact_bodies()`` body and the base."""
    bodies = [leg.foot_body for leg in robot.legs] + robot.contact_bodies() + [robot.base_body]
    for body in bodies:
        spec.add_sensor(
            name=contact_sensor(body),
            type=mujoco.mjtSensor.mjSENS_CONTACT,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            objname=body,
            intprm=[1, 0, 1],
        )


def describe(model: mujoco.MjModel, robot: Robot, standing_height_m: float | None = None) -> dict:
    """A built design as a user checks it: masses, link lengths, joint limits."""

    def body(name):
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)

    legs = {}
    for leg in robot.legs:
        thigh, shank, foot = body(leg.thigh_body), body(leg.shank_body), body(leg.foot_body)
        frames = leg_frames(model, leg)  # joint to joint to foot, as the model has them
        legs[leg.name] = {
            "thigh_length_m": float(np.linalg.norm(frames["thigh"])),
            "shank_length_m": float(np.linalg.norm(frames["shank"])),
            "hip_mass_kg": float(model.body_mass[model.body_parentid[thigh]]),
            "thigh_mass_kg": float(model.body_mass[thigh]),
            "shank_mass_kg": float(model.body_mass[shank]),
            "foot_mass_kg": float(model.body_mass[foot]),
        }
    joints = {}
    limits = robot.motor_limits(model)  # (3, joints)
    for i in range(model.nu):
        joint_id = model.actuator_trnid[i, 0]
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, joint_id)
        joints[name] = {
            "torque_limit_nm": float(limits[0, i]),
            "saturation_torque_nm": float(limits[1, i]),
            "speed_limit_rad_s": float(limits[2, i]),
            # the built-in robots keep the drive's gear as the fourth actuator user value
            "gear": float(model.actuator_user[i, 3]) if model.nuser_actuator > 3 else 1.0,
            "armature": float(model.dof_armature[model.jnt_dofadr[joint_id]]),
        }
    out = {
        "total_mass_kg": float(model.body_mass.sum()),
        "base_mass_kg": float(model.body_mass[body(robot.base_body)]),
        "legs": legs,
        "joints": joints,
    }
    if standing_height_m is not None:
        out["standing_height_m"] = standing_height_m
    return out
