"""A robot's 9 x 9 cost maps against each design's statics, read off its compiled model.

For every cell of the map: the joint torques that hold the nominal stance (each foot
carrying a quarter of the weight), the standing height and the mass, and the rank
correlation of each with the map's mean cost over its seeds. Run from the repository:

    python paper/scripts/stance_physics.py ~/legforge-runs/paper/maps/custom_quadruped-flat-seed*
"""

import json
import sys
from pathlib import Path

import numpy as np
import yaml

import legforge
from legforge.sim.builders import robot_dims
from legforge.sim.constraints import build
from legforge.sim.factory import ModelFactory


def ranks(x):
    return np.argsort(np.argsort(x.ravel())).astype(float)


def spearman(a, b):
    return float(np.corrcoef(ranks(a), ranks(b))[0, 1])


maps = [json.loads((Path(m) / "costmap.json").read_text()) for m in sys.argv[1:]]
names, (thighs, shanks) = maps[0]["names"], maps[0]["axes"]
robot_type = yaml.safe_load((Path(sys.argv[1]) / "config.yaml").read_text())["robot"]["type"]
robot, dims = robot_dims(robot_type)  # the map's robot, as its config.yaml names it
factory = ModelFactory(robot, [next(d for d in dims if d.name == n) for n in names], None)
shape = (len(shanks), len(thighs))  # costs are indexed [shank][thigh]
hfe, kfe, height, mass = (np.zeros(shape) for _ in range(4))
for i, shank in enumerate(shanks):
    for j, thigh in enumerate(thighs):
        built = build(factory, np.array([thigh, shank]))
        tau = np.abs(built.stance_torque_nm).reshape(len(robot.legs), 3)
        hfe[i, j], kfe[i, j] = tau[:, 1].mean(), tau[:, 2].mean()
        height[i, j], mass[i, j] = built.standing_height_m, built.total_mass_kg
squared = 4 * (hfe**2 + kfe**2)  # per step, all legs (HAA carries ~0 at the stance)
print(f"legforge {legforge.__version__}; {robot_type}, cells {shape[0]} x {shape[1]}")
nominal = (
    int(np.argmin(np.abs(np.array(shanks) - 1))),
    int(np.argmin(np.abs(np.array(thighs) - 1))),
)
for name, values in (("|tau_HFE|", hfe), ("|tau_KFE|", kfe), ("sum tau^2", squared)):
    low, high = values.min(), values.max()
    print(f"{name:10s} nominal {values[nominal]:8.2f}  min {low:8.2f}  max {high:8.2f}")
print(f"standing height m: {height.min():.3f} to {height.max():.3f}")
print(f"mass kg: {mass.min():.2f} to {mass.max():.2f}")
print("rank correlation over the cells with the mean map:")
for objective in maps[0]["objectives"]:
    cost = np.mean([np.asarray(m["costs"][objective], dtype=float) for m in maps], axis=0)
    statics = {"sum tau^2": squared, "tau_KFE": kfe, "tau_HFE": hfe, "height": height}
    row = {n: spearman(cost, v) for n, v in {**statics, "mass": mass}.items()}
    print(f"  {objective:6s} " + "  ".join(f"{k} {v:+.2f}" for k, v in row.items()))
