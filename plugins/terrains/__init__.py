"""Built-in terrains: ``flat``, ``hills`` and ``steps``, each a heightfield generator.

Difficulty in [0, 1] scales the terrain's relief; presets easy / mid / hard are
0.2 / 0.5 / 0.9. For one random generator state, a higher difficulty gives the same
pattern with more relief, so roughness grows monotonically with difficulty.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from legforge import hookimpl
from legforge.api import Terrain, TerrainConfig


class Flat(Terrain):
    """Flat ground (difficulty has no effect)."""

    name = "flat"
    has_relief = False

    def heights(self, difficulty, shape, cell_m, rng):
        return np.zeros(shape)


class HillsConfig(TerrainConfig):
    amplitude_m: float = Field(
        0.25, ge=0, description="Hill amplitude at difficulty 1, m (scales with difficulty)."
    )
    frequency_per_m: float = Field(0.25, gt=0, description="Spatial frequency of the hills, 1/m.")
    roughness_m: float = Field(
        0.04, ge=0, description="Peak-to-peak roughness at difficulty 1, m (scales with it)."
    )


class Hills(Terrain):
    """Smooth random slopes plus uniform roughness."""

    name = "hills"
    Config = HillsConfig

    def heights(self, difficulty, shape, cell_m, rng):
        rows, cols = shape
        y, x = np.meshgrid(np.arange(rows) * cell_m, np.arange(cols) * cell_m, indexing="ij")
        f = self.config.frequency_per_m
        smooth = np.zeros(shape)
        for octave in range(3):  # a few random sinusoids per axis give rolling hills
            kx, ky = rng.uniform(0.5, 1.5, 2) * f * (1.6**octave)
            px, py = rng.uniform(0, 2 * np.pi, 2)
            smooth += np.sin(2 * np.pi * kx * x + px) * np.sin(2 * np.pi * ky * y + py) / 2**octave
        smooth /= max(np.abs(smooth).max(), 1e-9)
        rough = rng.uniform(-0.5, 0.5, shape)
        return difficulty * (self.config.amplitude_m * smooth + self.config.roughness_m * rough)


class StepsConfig(TerrainConfig):
    step_width_m: float = Field(0.5, gt=0, description="Width of each square step, m.")
    step_height_m: float = Field(
        0.16, ge=0, description="Largest step height at difficulty 1, m (scales with it)."
    )


class Steps(Terrain):
    """Random square steps of a given width, heights up to the step height."""

    name = "steps"
    Config = StepsConfig

    def heights(self, difficulty, shape, cell_m, rng):
        rows, cols = shape
        per = max(1, int(round(self.config.step_width_m / cell_m)))
        blocks = rng.uniform(-0.5, 0.5, (rows // per + 1, cols // per + 1))
        field = np.kron(blocks, np.ones((per, per)))[:rows, :cols]
        return difficulty * self.config.step_height_m * 2 * field


@hookimpl
def register_terrains(register):
    for cls in (Flat, Hills, Steps):
        register(cls)
