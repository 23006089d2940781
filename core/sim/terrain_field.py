"""The ground every simulation stands on: tiles of one heightfield, or a plane.

Tiles are laid in a grid: row r has difficulty ``levels[r]`` (the curriculum moves an
environment between rows), column c is terrain ``terrains[c % len(terrains)]``
with its own random draw. A flat border surrounds the tiles. Heights are kept here
too, so that a height scan is a lookup rather than a ray cast.
"""

from __future__ import annotations

import mujoco
import numpy as np

from legforge.api import Terrain


class TerrainField:
    def __init__(
        self,
        terrains: list[Terrain],
        levels: list[float],
        *,
        tile_m: float = 8.0,
        cell_m: float = 0.1,
        border_m: float = 4.0,
        columns: int = 4,
        seed: int = 0,
    ):
        self.terrains = terrains
        self.levels = np.asarray(levels, dtype=float)
        self.tile_m, self.cell_m, self.border_m = tile_m, cell_m, border_m
        # a whole number of columns per terrain, so that each gets the same share
        self.columns = len(terrains) * max(1, -(-columns // len(terrains)))
        rows, cols = len(self.levels), self.columns
        self.size_m = (cols * tile_m + 2 * border_m, rows * tile_m + 2 * border_m)  # x, y
        per = int(round(tile_m / cell_m))
        edge = int(round(border_m / cell_m))
        field = np.zeros((rows * per + 2 * edge + 1, cols * per + 2 * edge + 1))
        rng = np.random.default_rng(seed)
        for r, level in enumerate(self.levels):
            for c in range(cols):
                terrain = terrains[c % len(terrains)]
                tile = terrain.heights(level, (per, per), cell_m, rng)
                tile = tile - tile[per // 2 - 5 : per // 2 + 5, per // 2 - 5 : per // 2 + 5].mean()
                field[
                    edge + r * per : edge + (r + 1) * per, edge + c * per : edge + (c + 1) * per
                ] = tile
        # (rows along y, cols along x), metres; ground without relief is a plane
        self.heights = field if np.any(field) else None

    # --- geometry --------------------------------------------------------------------

    def tile_centre(self, row: np.ndarray, col: np.ndarray) -> np.ndarray:
        """World (x, y) of tile centres, ``(n, 2)``."""
        x = -self.size_m[0] / 2 + self.border_m + (np.asarray(col) + 0.5) * self.tile_m
        y = -self.size_m[1] / 2 + self.border_m + (np.asarray(row) + 0.5) * self.tile_m
        return np.stack([x, y], axis=-1)

    def height_at(self, xy: np.ndarray) -> np.ndarray:
        """Ground height (bilinear) at world points ``(..., 2)``; 0 outside the field."""
        if self.heights is None:
            return np.zeros(xy.shape[:-1])
        nrow, ncol = self.heights.shape
        gx = (xy[..., 0] + self.size_m[0] / 2) / self.cell_m
        gy = (xy[..., 1] + self.size_m[1] / 2) / self.cell_m
        gx = np.clip(gx, 0, ncol - 1.000001)
        gy = np.clip(gy, 0, nrow - 1.000001)
        x0, y0 = gx.astype(np.intp), gy.astype(np.intp)
        fx, fy = gx - x0, gy - y0
        h = self.heights
        return (h[y0, x0] * (1 - fx) + h[y0, x0 + 1] * fx) * (1 - fy) + (
            h[y0 + 1, x0] * (1 - fx) + h[y0 + 1, x0 + 1] * fx
        ) * fy

    def near_edge(self, xy: np.ndarray, margin_m: float = 1.0) -> np.ndarray:
        """Which world points ``(n, 2)`` lie within ``margin_m`` of the heightfield's edge or
        beyond it (no ground there); none on a plane."""
        if self.heights is None:
            return np.zeros(len(xy), dtype=bool)
        half = np.asarray(self.size_m) / 2 - margin_m
        return np.any(np.abs(xy) > half, axis=1)

    # --- the spec --------------------------------------------------------------------

    def add_to(self, spec: mujoco.MjSpec, conaffinity: int) -> None:
        """Add the ground (a plane, or the heightfield) to a robot's spec; ``conaffinity``:
        what the robot's geoms collide with (``Robot.ground_conaffinity``)."""
        common = dict(
            contype=0,
            conaffinity=conaffinity,
            condim=3,
            friction=[1.0, 0.005, 0.0001],
            rgba=[0.4, 0.45, 0.5, 1],
        )
        if self.heights is None:
            spec.worldbody.add_geom(
                name="ground", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 1], **common
            )
            return
        low, high = float(self.heights.min()), float(self.heights.max())
        span = max(high - low, 1e-3)
        nrow, ncol = self.heights.shape
        hfield = spec.add_hfield(
            name="terrain",
            nrow=nrow,
            ncol=ncol,
            size=[self.size_m[0] / 2, self.size_m[1] / 2, span, 0.5],
        )
        hfield.userdata = ((self.heights - low) / span).ravel().tolist()
        spec.worldbody.add_geom(
            name="ground",
            type=mujoco.mjtGeom.mjGEOM_HFIELD,
            hfieldname="terrain",
            pos=[0, 0, low],
            **common,
        )
