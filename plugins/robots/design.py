"""The built-in design parameters: spec editors that any robot can use, by name.

``link_length_scale`` stretches a group of links (``thigh``: HFE to KFE, ``shank``: KFE to
the foot) on every leg: the child body moves along the link, the link's geoms and sites
stretch with it, and its mass and inertia grow with its length (a uniform link). A geom
end within the foot's radius of the foot keeps its distance to it (a shank that ends at
the foot's surface still does). Meshes move but keep their shape.

``gear_ratio`` sets the gear of a group of joints (``haa``, ``hfe``, ``kfe``) on every leg,
for the robot's motor behind each (``Robot.motor``): torque x g, speed / g, rotor inertia
x g^2 as armature.

The paper's parameters are these with their groups fixed: ``thigh_length_scale``,
``shank_length_scale``, ``hip_gear_ratio`` (haa, hfe) and ``knee_gear_ratio`` (kfe).
"""

from __future__ import annotations

from typing import ClassVar, Literal

import mujoco
import numpy as np
from pydantic import Field

from legforge.api import DesignParameter, DesignParameterConfig, Leg, Robot, UserError, set_drive


def _rotation(quat) -> np.ndarray:
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(quat, float))
    return mat.reshape(3, 3)


class _Stretch:
    """The map that stretches a link by ``value`` along its axis ``u`` about ``anchor``
    (its joint), in the link body's frame; points within ``keep_m`` of the tip move with it."""

    def __init__(self, anchor, tip, value: float, keep_m: float):
        self.anchor, self.tip, self.value, self.keep_m = anchor, tip, value, keep_m
        seg = tip - anchor
        self.length = float(np.linalg.norm(seg))
        self.u = seg / self.length
        self.new_tip = anchor + value * seg
        self.mass_factor = value  # a uniform link: mass grows with length

    def point(self, p) -> np.ndarray:
        p = np.asarray(p, float)
        gap = p - self.tip
        if self.keep_m and np.linalg.norm(gap) <= self.keep_m + 1e-9:
            along = float(self.u @ gap)
            if np.allclose(gap, along * self.u, atol=1e-9) and abs(abs(along) - self.keep_m) < 1e-9:
                return (
                    self.new_tip + (np.sign(along) * self.keep_m) * self.u
                )  # at the foot's surface
            return self.new_tip + gap
        rel = p - self.anchor
        along = (self.u @ rel) * self.u
        return self.anchor + (rel - along) + self.value * along

    def parallel(self, axis) -> bool:
        return abs(abs(float(np.asarray(axis) @ self.u)) - 1.0) < 1e-6

    def inertia(self, body) -> None:
        """Mass, centre of mass and inertia of an explicit inertial, stretched: mass x
        ``mass_factor``, second moments ``mass_factor * S M S^T`` (the mass spread along the
        stretched link as before)."""
        if body.fullinertia[0] == body.fullinertia[0]:  # given as a full matrix
            xx, yy, zz, xy, xz, yz = body.fullinertia
            inertia = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        else:
            rot = _rotation(body.iquat)
            inertia = rot @ np.diag(body.inertia) @ rot.T
        moments = 0.5 * np.trace(inertia) * np.eye(3) - inertia
        stretch = np.eye(3) + (self.value - 1.0) * np.outer(self.u, self.u)
        moments = self.mass_factor * stretch @ moments @ stretch.T
        inertia = np.trace(moments) * np.eye(3) - moments
        values, vectors = np.linalg.eigh(inertia)
        if np.linalg.det(vectors) < 0:
            vectors[:, 0] = -vectors[:, 0]
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, vectors.reshape(-1))
        body.mass = body.mass * self.mass_factor
        body.ipos = self.point(body.ipos)
        body.fullinertia = [np.nan, 0, 0, 0, 0, 0]
        body.inertia, body.iquat = values, quat


def stretch_link(
    spec: mujoco.MjSpec, leg: Leg, link: str, value: float, mass_exponent: float = 1.0
) -> None:
    """Stretch ``leg``'s ``link`` (thigh or shank) by ``value`` in ``spec``; its mass grows
    as ``value ** mass_exponent``."""
    owner = spec.body(leg.thigh_body if link == "thigh" else leg.shank_body)
    child = spec.body(leg.shank_body if link == "thigh" else leg.foot_body)
    anchor = np.array(spec.joint(leg.joints[1 if link == "thigh" else 2]).pos, float)
    child_joint = (
        _rotation(child.quat) @ np.asarray(spec.joint(leg.joints[2]).pos, float)
        if link == "thigh"
        else 0.0
    )
    foot = spec.geom(leg.foot_geom)
    keep = float(foot.size[0]) if link == "shank" else 0.0
    stretch = _Stretch(anchor, np.asarray(child.pos, float) + child_joint, value, keep)
    stretch.mass_factor = value**mass_exponent
    child.pos = stretch.new_tip - child_joint
    for geom in owner.geoms:
        _stretch_geom(geom, stretch)
    for site in owner.sites:
        site.pos = stretch.point(site.pos)
    if owner.explicitinertial:
        stretch.inertia(owner)


def _stretch_geom(geom, stretch: _Stretch) -> None:
    if geom.fromto[0] == geom.fromto[0]:  # given by its end points
        geom.fromto = [*stretch.point(geom.fromto[:3]), *stretch.point(geom.fromto[3:])]
    else:
        rot = _rotation(geom.quat)
        geom.pos = stretch.point(geom.pos)
        kind = geom.type
        if kind in (mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_CYLINDER):
            if stretch.parallel(rot[:, 2]):
                geom.size = [geom.size[0], geom.size[1] * stretch.value, geom.size[2]]
        elif kind == mujoco.mjtGeom.mjGEOM_BOX:
            geom.size = [
                s * stretch.value if stretch.parallel(rot[:, k]) else s
                for k, s in enumerate(geom.size)
            ]
    if geom.mass == geom.mass:
        geom.mass = geom.mass * stretch.mass_factor
    else:  # mass from density: the stretched volume gives value x mass, the density the rest
        geom.density = geom.density * stretch.mass_factor / stretch.value


class LengthScaleConfig(DesignParameterConfig):
    mass_exponent: float = Field(
        1.0,
        ge=0,
        description="A stretched link's mass grows as the scale to this power: 1, a uniform "
        "link (our model: a tube of the same wall); 0, a mass that stays (drives and "
        "electronics); 2, a link that thickens as it lengthens. Its inertia follows at the "
        "same density. An assumption `legforge sensitivity` varies.",
    )


class LinkLengthConfig(LengthScaleConfig):
    links: list[Literal["thigh", "shank"]] = Field(
        ["thigh", "shank"],
        min_length=1,
        description="The links to stretch on every leg: thigh (hip flexion to knee joint), "
        "shank (knee joint to foot centre); default both (the whole leg).",
    )


def _group_name(cls, fixed: tuple, given, default, suffix: str) -> str:
    """A generic parameter's name from its group (``thigh_shank_length_scale``,
    ``kfe_gear_ratio``: the given group, else the default one); a named subclass with a
    fixed group (thigh_length_scale) keeps its own name."""
    return cls.name if fixed else f"{'_'.join(given or default)}_{suffix}"


class LinkLengthScale(DesignParameter):
    """Length of a group of links times this scale, on every leg; mass and inertia scale."""

    name = "link_length_scale"
    Config = LinkLengthConfig
    links: ClassVar[tuple[str, ...]] = ()

    @property
    def groups(self) -> tuple[str, ...]:
        return tuple(getattr(self.config, "links", None) or self.links)

    @classmethod
    def default_name(cls, config: dict) -> str:
        default = LinkLengthConfig.model_fields["links"].default
        return _group_name(cls, cls.links, config.get("links"), default, "length_scale")

    def apply(self, spec: mujoco.MjSpec, robot: Robot, value: float) -> None:
        for leg in robot.legs:
            for link in self.groups:
                stretch_link(spec, leg, link, value, self.config.mass_exponent)


class ThighLengthScale(LinkLengthScale):
    """Thigh length (hip flexion to knee joint) times this scale; thigh mass scales with it."""

    name = "thigh_length_scale"
    Config = LengthScaleConfig
    links = ("thigh",)


class ShankLengthScale(LinkLengthScale):
    """Shank length (knee joint to foot centre) times this scale; shank mass scales with it."""

    name = "shank_length_scale"
    Config = LengthScaleConfig
    links = ("shank",)


class GearConfig(DesignParameterConfig):
    joints: list[Literal["haa", "hfe", "kfe"]] = Field(
        ["haa", "hfe", "kfe"],
        min_length=1,
        description="The joints whose gear this sets on every leg: haa (abduction), hfe (hip "
        "flexion), kfe (knee); default all three.",
    )


class GearRatio(DesignParameter):
    """Gear of a group of joint drives, on every leg: torque x g, speed / g, rotor inertia x
    g^2 (the robot's motor behind each joint)."""

    name = "gear_ratio"
    Config = GearConfig
    joints: ClassVar[tuple[str, ...]] = ()

    @classmethod
    def default_name(cls, config: dict) -> str:
        default = GearConfig.model_fields["joints"].default
        return _group_name(cls, cls.joints, config.get("joints"), default, "gear_ratio")

    def apply(self, spec: mujoco.MjSpec, robot: Robot, value: float) -> None:
        roles = tuple(getattr(self.config, "joints", None) or self.joints)
        for joint in robot.joints_of(roles):
            drive = robot.motor(joint)
            if drive is None:
                raise UserError(
                    f"{self.name}: robot {robot.name} declares no motor behind joint {joint}, "
                    "so its gear cannot be a design parameter (a robot read from a file takes "
                    "its motors from robot.motors: peak torque, speed limit, gear, rotor inertia)."
                )
            set_drive(spec, joint, drive[0], value)


class HipGearRatio(GearRatio):
    """Gear of the hip drives (HAA, HFE): torque x g, speed / g, rotor inertia x g^2."""

    name = "hip_gear_ratio"
    Config = DesignParameterConfig
    joints = ("haa", "hfe")


class KneeGearRatio(GearRatio):
    """Gear of the knee drives (KFE): torque x g, speed / g, rotor inertia x g^2."""

    name = "knee_gear_ratio"
    Config = DesignParameterConfig
    joints = ("kfe",)
