"""When an episode ends: a fall (base contact, extreme tilt, base too low) or the time limit.

A diverged simulation ends its episode as a time-out, not a fall: it says nothing of the
design's walking, and its reward is zeroed.
"""

from __future__ import annotations

import numpy as np


def fell(state: dict, standing_height_m: np.ndarray, diverged: np.ndarray) -> np.ndarray:
    return (
        state["base_contact"]
        | (state["gravity_b"][:, 2] > -0.5)
        | (state["height"] < 0.4 * standing_height_m)
    ) & ~diverged


def timed_out(episode_steps: np.ndarray, max_steps: int, diverged: np.ndarray) -> np.ndarray:
    return (episode_steps >= max_steps) | diverged
