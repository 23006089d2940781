"""The policy's observation (docs/design.md, Environment), privileged terms included.

Layout, per environment: command (3), base linear and angular velocity (3 + 3), gravity
in the base frame (3), joint positions relative to the stance and scaled speeds
(joints + joints), each leg's phase (sin, cos) and frequency offset (3 x legs), the last
two actions, foot and other-body contacts, a height scan around each foot (9 x legs),
with ``environment.terrain_scan`` a terrain scan around the base (35), the design scaled
to [-1, 1].
"""

from __future__ import annotations

import numpy as np

from legforge.sim import gait
from legforge.sim.state import RobotState, turn_by_yaw

SCAN_XY = gait.FOOT_RING_XY  # height scan around each foot: its ring of 9 points


def height_scan(ground, feet: np.ndarray, foot_radius_m: float) -> np.ndarray:
    """Foot sole heights above the ground at the scan points, ``(n, legs * 9)``, clipped to 1 m."""
    n = len(feet)
    scan_xy = feet[:, :, None, :2] + SCAN_XY  # (n, legs, 9, 2)
    under = ground.height_at(scan_xy) if ground is not None else np.zeros(scan_xy.shape[:-1])
    scan = (feet[:, :, None, 2] - under - foot_radius_m).reshape(n, -1)
    return np.clip(scan, -1.0, 1.0)


# terrain scan: a 7 x 5 grid, 0.2 m apart, centred on the base and turned with its
# heading (legged_gym's scan, coarser; our choice)
_GX, _GY = np.meshgrid(np.linspace(-0.6, 0.6, 7), np.linspace(-0.4, 0.4, 5), indexing="ij")
GRID_XY = np.stack([_GX.ravel(), _GY.ravel()], 1)
TERRAIN_SCAN_SIZE = len(GRID_XY)


def terrain_scan(ground, state: RobotState, standing_height_m: np.ndarray) -> np.ndarray:
    """The base's height above the ground under each grid point less its standing height,
    ``(n, 35)``, clipped to 1 m: 0 everywhere on flat ground at the standing height."""
    w, x, y, z = state.quat.T
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    points = state.base_pos[:, None, :2] + turn_by_yaw(GRID_XY, yaw)
    under = ground.height_at(points) if ground is not None else 0.0
    return np.clip(state.base_pos[:, 2:3] - under - standing_height_m[:, None], -1.0, 1.0)


def observe(state: RobotState, cmd, *, phase, frequency, actions, stance_q, scans, design_unit):
    """The observation ``(n, dims)``, float32: ``state`` and the command ``cmd``, the
    generators' ``phase`` and ``frequency`` ``(n, legs)``, the last two ``actions``, the
    joints relative to ``stance_q``, the ``scans`` (``height_scan``, then
    ``terrain_scan`` where observed) and the design scaled to [-1, 1]."""
    n = len(cmd)
    return np.concatenate(
        [
            cmd,
            state.v_b,
            state.w_b,
            state.gravity_b,
            state.q - stance_q,
            0.05 * state.qd,
            np.sin(phase),
            np.cos(phase),
            frequency - gait.BASE_FREQUENCY_HZ,
            actions.reshape(n, -1),
            state.foot_contact,
            state.other_contact,
            *scans,
            design_unit,
        ],
        axis=1,
    ).astype(np.float32)


def layout(env) -> list[dict]:
    """The observation's parts in order: name, size and meaning (what ``observe`` concatenates)."""
    legs = [leg.name for leg in env.robot.legs]
    joints = env.robot.joint_names
    others = [*env.robot.contact_bodies(), env.robot.base_body]
    parts = [
        ("command", 3, "v_x (m/s), v_y (m/s), w_z (rad/s) commanded, base frame"),
        ("base_linear_velocity", 3, "m/s, base frame"),
        ("base_angular_velocity", 3, "rad/s, base frame"),
        ("gravity", 3, "unit gravity direction in the base frame"),
        ("joint_position", len(joints), f"rad minus the stance, joints {', '.join(joints)}"),
        ("joint_velocity", len(joints), "rad/s times 0.05, same joints"),
        ("phase_sin", len(legs), f"sin of each leg's gait phase, legs {', '.join(legs)}"),
        ("phase_cos", len(legs), "cos of each leg's gait phase"),
        ("frequency_offset", len(legs), f"Hz above the {gait.BASE_FREQUENCY_HZ} Hz base"),
        ("last_actions", 2 * env.num_actions, "the two previous actions, newest first"),
        ("foot_contact", len(legs), "1 where the foot touches the ground"),
        ("body_contact", len(others), f"1 where touching: {', '.join(others)}"),
        ("height_scan", 9 * len(legs), "foot sole height above ground at 9 points per foot, m"),
        (
            "terrain_scan",
            TERRAIN_SCAN_SIZE,
            "base height above the ground less the standing "
            "height, m, on a 7 x 5 grid 0.2 m apart in the heading frame, x-major",
        ),
        ("design", len(env.factory.dims), "the design scaled to [-1, 1] per parameter"),
    ]
    if not env.environment.terrain_scan:
        parts = [p for p in parts if p[0] != "terrain_scan"]
    out, start = [], 0
    for name, size, meaning in parts:
        out.append({"name": name, "start": start, "size": size, "meaning": meaning})
        start += size
    return out
