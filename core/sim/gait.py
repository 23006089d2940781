"""Policies modulating trajectory generators (Lee et al. 2020): phases, foot paths, IK.

Each foot has a phase generator; the policy offsets its frequency and adds a residual
to the periodic foot target; inverse kinematics of the design's own leg (its link
lengths, read from the compiled model) turns foot targets into joint targets. The
periodic target lifts the foot in swing; with ``environment.stride`` it also strides:
in stance the foot moves back at the speed the command asks of it (base velocity plus
yaw rate times the foot's lever arm), in swing it returns forward (``stride_offset``).
With ``environment.follow_ground`` the feet follow the ground under them
(``ground_offset``); the paper's generator assumes flat ground.
Arrays are ``(num_envs, legs, ...)``, legs in the robot's order (``Robot.legs``).
"""

from __future__ import annotations

import numpy as np

from legforge.api.robot import leg_frames
from legforge.sim.state import quat_rotate_inverse

BASE_FREQUENCY_HZ = 1.25  # our choice: a trot at 1.25 Hz, as in Lee et al. 2020


def phase_offsets(legs) -> np.ndarray:
    """Each leg's gait phase offset ``(legs,)``, rad (``Leg.phase_offset_rad``)."""
    return np.array([leg.phase_offset_rad for leg in legs])


class LegGeometry:
    """Per-environment leg dimensions, ``(num_envs, legs)`` each, read from each compiled
    model at zero joint angles, in the base's axes: the HAA-to-HFE offset (``hip_x``,
    ``hip_y``, ``hip_z``; ``hip_y`` also holds the links' own sideways offsets, since hip
    and knee turn about y), each link's length in the sagittal plane and its angle from
    straight down (``thigh_angle``, ``shank_angle``, rad, about +y), each knee's bend sense
    ``knee_sign (legs,)`` and each joint's axis sense ``axis_sign (legs, 3)`` (+1: the
    joint turns about +x, +y, +y)."""

    def __init__(
        self,
        hip_x,
        hip_y,
        thigh,
        shank,
        knee_sign,
        haa_xy=None,
        *,
        hip_z=None,
        thigh_angle=None,
        shank_angle=None,
        axis_sign=None,
    ):
        self.hip_x, self.hip_y = hip_x, hip_y
        self.thigh, self.shank = thigh, shank
        self.knee_sign = knee_sign  # (legs,)
        self.haa_xy = haa_xy  # (num_envs, legs, 2): each HAA joint in the base frame
        zeros = np.zeros_like(hip_x)
        self.hip_z = zeros if hip_z is None else hip_z
        self.thigh_angle = zeros.copy() if thigh_angle is None else thigh_angle
        self.shank_angle = zeros.copy() if shank_angle is None else shank_angle
        self.axis_sign = np.ones((len(knee_sign), 3)) if axis_sign is None else axis_sign

    _PER_ENV = ("hip_x", "hip_y", "thigh", "shank", "haa_xy", "hip_z", "thigh_angle", "shank_angle")

    def subset(self, ids) -> LegGeometry:
        """The geometry of environments ``ids``."""
        rows = {k: getattr(self, k)[ids] for k in self._PER_ENV}
        return LegGeometry(
            *(rows[k] for k in self._PER_ENV[:4]),
            self.knee_sign,
            rows["haa_xy"],
            hip_z=rows["hip_z"],
            thigh_angle=rows["thigh_angle"],
            shank_angle=rows["shank_angle"],
            axis_sign=self.axis_sign,
        )

    def assign(self, ids, other: LegGeometry) -> None:
        """Environments ``ids`` take ``other``'s dimensions (one row per id)."""
        for key in self._PER_ENV:
            getattr(self, key)[ids] = getattr(other, key)

    @classmethod
    def from_models(cls, models, legs) -> LegGeometry:
        """Read each model's compiled leg (the design's own offsets and link lengths) for
        the robot's ``legs`` (``Robot.legs``); a UserError where a leg's joints do not turn
        about the base's x, y, y axes."""
        dims = np.zeros((8, len(models), len(legs)))
        haa_xy = np.zeros((len(models), len(legs), 2))
        signs = np.ones((len(legs), 3))
        for i, m in enumerate(models):
            for j, leg in enumerate(legs):
                frames = leg_frames(m, leg)
                signs[j] = frames["axis_sign"]
                haa_xy[i, j] = frames["haa"][:2]
                h, t, s = frames["hip"], frames["thigh"], frames["shank"]
                dims[:, i, j] = (
                    h[0],
                    h[1] + t[1] + s[1],
                    np.hypot(t[0], t[2]),
                    np.hypot(s[0], s[2]),
                    h[2],
                    np.arctan2(-t[0], -t[2]),
                    np.arctan2(-s[0], -s[2]),
                    0.0,
                )
        knee = np.array([leg.knee_sign for leg in legs])
        return cls(
            *dims[:4],
            knee,
            haa_xy,
            hip_z=dims[4],
            thigh_angle=dims[5],
            shank_angle=dims[6],
            axis_sign=signs,
        )

    def standing_height(self, pose: np.ndarray, foot_radius_m: float) -> np.ndarray:
        """Height of the HAA joints above flat ground at joint angles ``pose (n, legs, 3)``."""
        return -self.forward(pose)[..., 2].min(axis=-1) + foot_radius_m

    def forward(self, q: np.ndarray) -> np.ndarray:
        """Foot centre relative to the HAA joint, base axes, from joints ``(n, legs, 3)``."""
        sign = self.axis_sign
        q1 = sign[:, 0] * q[..., 0]
        q2 = sign[:, 1] * q[..., 1] + self.thigh_angle
        q23 = q2 + (sign[:, 2] * q[..., 2] + (self.shank_angle - self.thigh_angle))
        x = self.hip_x - self.thigh * np.sin(q2) - self.shank * np.sin(q23)
        zs = self.hip_z - self.thigh * np.cos(q2) - self.shank * np.cos(q23)
        y = self.hip_y * np.cos(q1) - zs * np.sin(q1)
        z = self.hip_y * np.sin(q1) + zs * np.cos(q1)
        return np.stack([x, y, z], axis=-1)

    def inverse(self, p: np.ndarray) -> np.ndarray:
        """Joint angles ``(n, legs, 3)`` that put each foot at ``p`` (relative to HAA)."""
        px, py, pz = p[..., 0], p[..., 1], p[..., 2]
        r2 = py**2 + pz**2
        zs = -np.sqrt(np.maximum(r2 - self.hip_y**2, 1e-6))
        q1 = np.arctan2(pz, py) - np.arctan2(zs, self.hip_y)
        x, z = px - self.hip_x, zs - self.hip_z
        reach = 0.98 * (self.thigh + self.shank)
        d2 = np.minimum(x**2 + z**2, reach**2)
        c3 = (d2 - self.thigh**2 - self.shank**2) / (2 * self.thigh * self.shank)
        q3 = self.knee_sign * np.arccos(np.clip(c3, -1.0, 1.0))
        alpha = np.arctan2(-x, -z)
        q2 = alpha - np.arctan2(self.shank * np.sin(q3), self.thigh + self.shank * np.cos(q3))
        q1 = (q1 + np.pi) % (2 * np.pi) - np.pi
        q3 = q3 - (self.shank_angle - self.thigh_angle)
        q2 = q2 - self.thigh_angle
        return np.stack([q1, q2, q3], axis=-1) * self.axis_sign


def foot_path(phase: np.ndarray, clearance_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Periodic foot height offset ``(n, legs)`` and the swing mask (phase in [0, pi))."""
    swing = phase < np.pi
    height = np.where(swing, clearance_m * np.sin(np.minimum(phase, np.pi)), 0.0)
    return height, swing


def commanded_foot_velocity(cmd: np.ndarray, lever_xy: np.ndarray) -> np.ndarray:
    """The ground speed ``(n, legs, 2)`` the command ``(n, 3)`` asks of each stance foot
    relative to the base: the commanded velocity plus yaw rate x the foot's lever arm
    ``lever_xy (n, legs, 2)`` from the base centre (base frame)."""
    spin = cmd[:, None, 2:3] * np.stack([-lever_xy[..., 1], lever_xy[..., 0]], axis=-1)
    return cmd[:, None, :2] + spin


def stride_offset(
    phase: np.ndarray, frequency_hz: np.ndarray, foot_velocity_xy: np.ndarray
) -> np.ndarray:
    """Foot target offset ``(n, legs, 2)`` that strides at ``foot_velocity_xy (n, legs, 2)``
    (the ground speed the command asks of each foot, base frame): in stance (phase in
    [pi, 2 pi)) the foot moves from +D/2 back to -D/2 at that speed, D = v / (2 f); in swing
    it returns on a smooth path. Frequencies under 0.5 Hz stride as 0.5 Hz (no endless steps).
    """
    stride = foot_velocity_xy / (2.0 * np.maximum(frequency_hz, 0.5))[..., None]
    s = np.where(phase < np.pi, phase, phase - np.pi) / np.pi  # progress through the half
    share = np.where(phase < np.pi, 0.5 * (1.0 - np.cos(np.pi * s)) - 0.5, 0.5 - s)
    return stride * share[..., None]


def advance(phase: np.ndarray, frequency_hz: np.ndarray, dt_s: float) -> np.ndarray:
    return (phase + 2 * np.pi * frequency_hz * dt_s) % (2 * np.pi)


# a foot's ring: its centre and 8 points on a 10 cm circle (our choice; also the points of
# the observation's height scan)
_ANGLES = np.linspace(0, 2 * np.pi, 8, endpoint=False)
FOOT_RING_XY = np.concatenate([[[0.0, 0.0]], 0.1 * np.stack([np.cos(_ANGLES), np.sin(_ANGLES)], 1)])


def ground_offset(ground, feet, swing, quat, legs_m) -> np.ndarray:
    """Foot target offset ``(n, legs, 3)``, base axes, that makes the generator follow the
    ground (``environment.follow_ground``): each foot moves along the world's up by its
    ground's height over the mean of the four feet's, a stance foot's ground being the
    height under it and a swing foot's the highest on its ring (``FOOT_RING_XY``), so that
    it lifts over a step's edge before it reaches it. ``feet (n, legs, 3)``: world
    positions; ``quat (n, 4)``: the base's orientation; offsets clipped to 0.3 of the leg
    ``legs_m (n, legs)``."""
    return _offset_over_rings(foot_rings(ground, feet), swing, quat, legs_m)


def foot_rings(ground, feet) -> np.ndarray:
    """The ground ``(n, legs, 9)`` on each foot's ring ``FOOT_RING_XY`` ([..., 0]: under it)."""
    return ground.height_at(feet[:, :, None, :2] + FOOT_RING_XY)


def _offset_over_rings(ring, swing, quat, legs_m) -> np.ndarray:
    height = np.where(swing, ring.max(axis=-1), ring[..., 0])
    offset = np.clip(height - height.mean(axis=1, keepdims=True), -0.3 * legs_m, 0.3 * legs_m)
    up_b = quat_rotate_inverse(quat, np.tile([0.0, 0.0, 1.0], (len(quat), 1)))
    return offset[..., None] * up_b[:, None, :]


def follow_ground(ground, feet, quat, swing, phase, legs_m, environment) -> np.ndarray:
    """The foot target offset ``(n, legs, 3)`` of ``environment.follow_ground``:
    ``ground_offset`` plus, with ``relief_lift``, a higher swing, the generator's lift
    path (``foot_path``) again with the height ``relief_lift`` x the relief under the
    robot (the highest less the lowest ground on its four feet's rings), at most
    ``relief_lift_max_share`` of the leg, along the base's up. ``feet (n, legs, 3)``,
    ``quat (n, 4)``: the robots as they stand; ``swing``, ``phase``: the generators'."""
    ring = foot_rings(ground, feet)
    offset = _offset_over_rings(ring, swing, quat, legs_m)
    if environment.relief_lift:
        relief = (ring.max(axis=(1, 2)) - ring.min(axis=(1, 2)))[:, None]
        extra = np.minimum(
            environment.relief_lift * relief, environment.relief_lift_max_share * legs_m
        )
        offset[..., 2] += foot_path(phase, extra)[0]
    return offset
