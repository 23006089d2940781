"""The physics backend seam: many simulations, each with its own model, stepped together.

``Backend`` is what the environment asks of a physics engine: bound state arrays
``(num_envs, ...)``, per-simulation models, reset, forward, step with divergence
detection. This one runs MuJoCo's ``mujoco.batch.Batch`` on a CPU thread pool; a GPU
backend (MuJoCo Warp) would implement the same methods over device arrays.
"""

from __future__ import annotations

import mujoco
import mujoco.batch
import numpy as np

# MuJoCo warnings that mean a simulation's state is no longer physical
_BAD_WARNINGS = [
    int(w)
    for w in (
        mujoco.mjtWarning.mjWARN_BADQPOS,
        mujoco.mjtWarning.mjWARN_BADQVEL,
        mujoco.mjtWarning.mjWARN_BADQACC,
    )
]


class Backend:
    """``num_envs`` simulations; ``qpos``, ``qvel``, ``ctrl``, ``xpos``, ``sensordata`` are
    live ``(num_envs, ...)`` views of their state."""

    def __init__(self, model: mujoco.MjModel, num_envs: int, nthread: int = 0):
        self.num_envs = num_envs
        self.batch = mujoco.batch.Batch(model, num_envs, nthread=nthread)
        self.qpos, self.qvel = self.batch.bind("qpos"), self.batch.bind("qvel")
        self.ctrl = self.batch.bind("ctrl")
        self.xpos, self.sensordata = self.batch.bind("xpos"), self.batch.bind("sensordata")
        self._warnings = np.zeros((num_envs, len(_BAD_WARNINGS)))

    def set_models(self, models: list[mujoco.MjModel]) -> None:
        """Simulation i runs ``models[i]`` (one compiled design each)."""
        self.batch.set_models(models)

    def reset(self, ids: np.ndarray) -> None:
        """Reset simulations ``ids`` to their model's defaults (no forward pass)."""
        self.batch.reset(ids, stage=mujoco.mjtStage.mjSTAGE_NONE)

    def forward(self, ids: np.ndarray | None = None) -> None:
        if ids is None:
            self.batch.forward()
        else:
            self.batch.forward(ids)
            self._warnings[ids] = self.batch.warning[ids][:, _BAD_WARNINGS, 1]

    def step(self) -> np.ndarray:
        """One physics step of every simulation; the mask ``(num_envs,)`` of those that failed."""
        failed = np.zeros(self.num_envs, dtype=bool)
        try:
            self.batch.step()
        except mujoco.batch.SimulationError as exc:
            failed[exc.ids] = True
        return failed

    def diverged(self) -> np.ndarray:
        """Simulations that raised a bad-state warning since the last call, or hold a
        non-finite state, ``(num_envs,)``."""
        warnings = self.batch.warning[:, _BAD_WARNINGS, 1]
        new = (warnings > self._warnings).any(axis=1)
        self._warnings = warnings
        return new | ~np.isfinite(self.qpos).all(axis=1) | ~np.isfinite(self.qvel).all(axis=1)

    def sync_warnings(self) -> None:
        """Take the warning counts as they are now as the baseline (after a restore)."""
        self._warnings = self.batch.warning[:, _BAD_WARNINGS, 1].copy()

    # --- what the benchmarks use: the raw physics rate of the same batch ----------------

    @property
    def state(self) -> np.ndarray:
        return self.batch.state

    def rollout(self, steps: int, control: np.ndarray) -> None:
        """``steps`` physics steps under ``control (num_envs, steps, nu)``, no Python between."""
        self.batch.rollout(steps, control=control, record=())
