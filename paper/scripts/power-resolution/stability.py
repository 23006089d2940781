"""Each joint's explicit-damping margin at the robot's physics step, over a grid of designs.

The drive applies tau = kp (q_des - q) - kd qd from the state before each physics step
(an explicit law); on a joint of effective inertia I (the mass matrix's diagonal, at the
standing pose) that damping is stable only while dt kd / I < 2. Prints dt kd / I per joint
role (the largest over the legs) for every design of a 5 x 5 grid of thigh and shank scale:

    python paper/scripts/power-resolution/stability.py anymal_b
"""

import sys

import mujoco
import numpy as np

from legforge.sim.builders import robot_dims
from legforge.sim.factory import ModelFactory

name = sys.argv[1]
robot, dims = robot_dims(name)
names = ["thigh_length_scale", "shank_length_scale"]
factory = ModelFactory(robot, [next(d for d in dims if d.name == n) for n in names], None)
print(f"{name}: dt kd / I, the smallest inertia over the legs; over 2 the damping is unstable")
for shank in (0.6, 0.8, 1.0, 1.2, 1.4):
    row = []
    for thigh in (0.6, 0.8, 1.0, 1.2, 1.4):
        model = factory.model(np.array([thigh, shank]))
        data = mujoco.MjData(model)
        data.qpos[7:] = robot.default_joint_pos()
        mujoco.mj_forward(model, data)
        full = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, full)
        kd = np.broadcast_to(robot.pd_gains(model)[1], (model.nv - 6,))  # the design's gains
        ratio = model.opt.timestep * kd / np.diag(full)[6:]
        row.append(ratio.reshape(len(robot.legs), 3).max(axis=0))  # HAA, HFE, KFE
    cells = zip((0.6, 0.8, 1.0, 1.2, 1.4), row, strict=True)
    said = "  ".join(f"({t}) HFE {r[1]:.2f} KFE {r[2]:.2f}" for t, r in cells)
    print(f"shank {shank:.1f}: {said}")
