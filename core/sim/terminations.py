"""When an episode ends: a fall (base contact, extreme tilt, base too low) or the time limit.

A diverged simulation ends its episode as a time-out, not a fall: it says nothing of the
design's walking, and its reward is zeroed. So does a robot about to walk off the terrain
field's edge (``TerrainField.near_edge``): beyond it there is no ground.
"""

from __future__ import annotations

import numpy as np


def fell(state: dict, standing_height_m: np.ndarray, diverged: np.ndarray) -> np.ndarray:
    return (
        state.base_contact
        | (state.gravity_b[:, 2] > -0.5)
        | (state.height < 0.4 * standing_height_m)
    ) & ~diverged


def timed_out(
    episode_steps: np.ndarray, max_steps: int, diverged: np.ndarray, near_edge: np.ndarray
) -> np.ndarray:
    return (episode_steps >= max_steps) | diverged | near_edge
