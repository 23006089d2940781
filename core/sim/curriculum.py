"""Where robots spawn on the terrain field, and the terrain curriculum over its rows.

With a curriculum a robot that walked far enough at its episode's end moves to a harder
row, one that walked less than 40% of its commanded distance to an easier one, and one
that masters the hardest row goes to a random row (as in legged_gym); with
``training.fall_demotes`` a robot that fell moves to an easier row however far it walked.
The commanded
distance is how far a robot that tracked every command exactly would be from its spawn
point (a "ghost" following the commands, yaw rate included: a perfect tracker of a turn
walks an arc, not a straight line). Without one,
each episode starts on a random row. Columns (terrain kinds) are always random.
"""

from __future__ import annotations

import numpy as np
import torch

from legforge.sim.gait import FOOT_RING_XY
from legforge.sim.state import turn_by_yaw


class TerrainRows:
    """Each environment's row ``level (n,)`` and column ``col (n,)`` on ``ground``."""

    def __init__(self, ground, num_envs: int, curriculum: bool, fall_demotes: bool = False):
        self.ground, self.curriculum, self.fall_demotes = ground, curriculum, fall_demotes
        self.level = np.zeros(num_envs, dtype=int)
        self.col = np.zeros(num_envs, dtype=int)
        self.ghost = np.zeros((num_envs, 3))  # x, y, yaw of the exact command follower

    def start(self, ids, xy: np.ndarray, yaw: np.ndarray) -> None:
        """The ghosts of ``ids`` start at the robots' spawn points and headings."""
        self.ghost[ids, :2], self.ghost[ids, 2] = xy, yaw

    def follow(self, cmd: np.ndarray, dt_s: float) -> None:
        """Every ghost moves one step at its command ``(n, 3)`` (base-frame v_x, v_y, w_z)."""
        if not self.moves:
            return
        yaw = self.ghost[:, 2] + 0.5 * cmd[:, 2] * dt_s  # the step's mid heading
        c, s = np.cos(yaw), np.sin(yaw)
        self.ghost[:, 0] += (c * cmd[:, 0] - s * cmd[:, 1]) * dt_s
        self.ghost[:, 1] += (s * cmd[:, 0] + c * cmd[:, 1]) * dt_s
        self.ghost[:, 2] += cmd[:, 2] * dt_s

    def commanded_m(self, ids, spawn_xy: np.ndarray) -> np.ndarray:
        """How far the ghosts of ``ids`` are from their spawn points ``(len(ids), 2)``."""
        return np.linalg.norm(self.ghost[ids, :2] - spawn_xy, axis=1)

    def state_dict(self) -> dict:
        return {k: torch.from_numpy(getattr(self, k).copy()) for k in ("level", "col", "ghost")}

    def load_state_dict(self, state: dict) -> None:
        for key, value in state.items():  # no ghost in checkpoints made before 2026-12-13
            getattr(self, key)[:] = value.numpy()

    @property
    def moves(self) -> bool:
        return self.ground is not None and len(self.ground.levels) > 1 and self.curriculum

    def promote(self, ids, u, walked_m: np.ndarray, expected_m: np.ndarray, fell=None) -> None:
        """Move ``ids`` at their episode's end; ``u (len(ids),)`` uniforms for the random row.
        With ``fall_demotes``, one that fell (``fell``, bool per id) moves down whatever it
        walked."""
        if not self.moves:
            return
        if fell is None or not self.fall_demotes:
            fell = np.zeros(len(ids), bool)
        up = (walked_m > 0.4 * self.ground.tile_m) & ~fell
        down = ((walked_m < 0.4 * expected_m) | fell) & ~up
        top = len(self.ground.levels) - 1
        level = self.level[ids] + up - down
        level = np.where(level > top, (u * (top + 1)).astype(int), level)
        self.level[ids] = np.clip(level, 0, top)

    def spawn(self, ids, u: np.ndarray, yaw: np.ndarray, feet_b: np.ndarray):
        """Spawn points ``(len(ids), 2)`` and ground heights for ``ids`` from uniforms
        ``u (len(ids), 4)``: row (without a curriculum), column, offset in the tile. The
        height is the highest ground under the base or within 5 cm of a foot, the feet
        ``feet_b (len(ids), legs, 2)`` in the base frame turned by ``yaw``, so that no foot
        starts inside a step."""
        if self.ground is None:
            return np.zeros((len(ids), 2)), np.zeros(len(ids))
        if not self.curriculum:
            self.level[ids] = (u[:, 0] * len(self.ground.levels)).astype(int)
        self.col[ids] = (u[:, 1] * self.ground.columns).astype(int)
        xy = self.ground.tile_centre(self.level[ids], self.col[ids])
        xy = xy + 2.0 * u[:, 2:4] - 1.0
        feet = xy[:, None] + turn_by_yaw(feet_b, yaw)
        ring = self.ground.height_at(feet[:, :, None] + 0.5 * FOOT_RING_XY)
        return xy, np.maximum(self.ground.height_at(xy), ring.max(axis=(1, 2)))
