"""Random velocity commands ``(v_x, v_y, w_z)``, base frame, resampled within episodes."""

from __future__ import annotations

import numpy as np


class Commands:
    """Each environment's command ``cmd (n, 3)`` and the step ``resample_at (n,)`` of its next
    draw, after an exponential wait of mean ``ranges.resample_s``."""

    def __init__(self, ranges, num_envs: int, dt_s: float):
        self.ranges, self.dt_s = ranges, dt_s
        self.cmd = np.zeros((num_envs, 3))
        self.resample_at = np.zeros(num_envs, dtype=int)
        self.drawn_at = np.zeros(num_envs, dtype=int)  # the episode step of the last draw

    def draw(self, ids, u: np.ndarray, now_steps: np.ndarray) -> None:
        """New commands for ``ids`` from uniforms ``u (len(ids), 4)``: three values, the wait."""
        c = self.ranges
        lows = np.array([c.v_x_mps[0], c.v_y_mps[0], c.w_z_rad_s[0]])
        highs = np.array([c.v_x_mps[1], c.v_y_mps[1], c.w_z_rad_s[1]])
        self.cmd[ids] = lows + u[:, :3] * (highs - lows)
        wait_s = -np.log1p(-u[:, 3]) * c.resample_s  # exponential, mean resample_s
        self.resample_at[ids] = now_steps[ids] + 1 + (wait_s / self.dt_s)
        self.drawn_at[ids] = now_steps[ids]

    def held_s(self, now_steps: np.ndarray) -> np.ndarray:
        """How long each environment's command has been held, s."""
        return (now_steps - self.drawn_at) * self.dt_s

    def due(self, now_steps: np.ndarray) -> np.ndarray:
        """Environments whose command is to be drawn again."""
        return np.flatnonzero(now_steps >= self.resample_at)
