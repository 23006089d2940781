"""Where robots spawn on the terrain field, and the terrain curriculum over its rows.

With a curriculum a robot that walked far enough at its episode's end moves to a harder
row, one that walked less than 40% of its commanded distance to an easier one, and one
that masters the hardest row goes to a random row (as in legged_gym). Without one,
each episode starts on a random row. Columns (terrain kinds) are always random.
"""

from __future__ import annotations

import numpy as np


class TerrainRows:
    """Each environment's row ``level (n,)`` and column ``col (n,)`` on ``ground``."""

    def __init__(self, ground, num_envs: int, curriculum: bool):
        self.ground, self.curriculum = ground, curriculum
        self.level = np.zeros(num_envs, dtype=int)
        self.col = np.zeros(num_envs, dtype=int)

    @property
    def moves(self) -> bool:
        return self.ground is not None and len(self.ground.levels) > 1 and self.curriculum

    def promote(self, ids, u, walked_m: np.ndarray, expected_m: np.ndarray) -> None:
        """Move ``ids`` at their episode's end; ``u (len(ids),)`` uniforms for the random row."""
        if not self.moves:
            return
        up = walked_m > 0.4 * self.ground.tile_m
        down = (walked_m < 0.4 * expected_m) & ~up
        top = len(self.ground.levels) - 1
        level = self.level[ids] + up - down
        level = np.where(level > top, (u * (top + 1)).astype(int), level)
        self.level[ids] = np.clip(level, 0, top)

    def spawn(self, ids, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Spawn points ``(len(ids), 2)`` and ground heights for ``ids`` from uniforms
        ``u (len(ids), 4)``: row (without a curriculum), column, offset in the tile."""
        if self.ground is None:
            return np.zeros((len(ids), 2)), np.zeros(len(ids))
        if not self.curriculum:
            self.level[ids] = (u[:, 0] * len(self.ground.levels)).astype(int)
        self.col[ids] = (u[:, 1] * self.ground.columns).astype(int)
        xy = self.ground.tile_centre(self.level[ids], self.col[ids])
        xy = xy + 2.0 * u[:, 2:4] - 1.0
        return xy, self.ground.height_at(xy)
