"""Does a control step's power depend on how it is resolved in time?

The objectives read each 20 ms control step's torque and joint speed as their means over
the physics substeps, and take power as the product of those means (``C_p``, ``power``,
``mcot``); ``mech_power_w`` is the mean over the substeps of each substep's positive
power. This probe walks a policy (deterministic, unadapted, the forward command of the
ANYmal B files) at some designs and prints, per design, both readings of positive power
and of the squared torque (substep means of tau^2 from the torques each substep applied),
at the robot's 5 ms physics step and at finer ones (`robot.physics_step_s`), the finest
step's substep mean the reference.

    python paper/scripts/power-resolution/probe.py anymal_b "0.6 0.6" "1.0 1.0" "1.3 1.1" ...
"""

import argparse
import json

import numpy as np

from legforge.config.overrides import override
from legforge.learn.adaptation import Learner
from legforge.learn.evaluation import _what_walks
from legforge.learn.rollout import rollout
from legforge.sim.builders import model_factory
from legforge.sim.env import BatchEnv

parser = argparse.ArgumentParser()
parser.add_argument("policy")
parser.add_argument("designs", nargs="+", help='"thigh shank" scales, one per argument')
parser.add_argument("--envs", type=int, default=64)
parser.add_argument("--steps", type=int, default=250)
parser.add_argument("--timesteps", default="0.005,0.001", help="physics steps, s")
parser.add_argument("--vx", type=float, default=0.36, help="forward command, m/s")
args = parser.parse_args()

policy, exp = _what_walks(args.policy, None, None, 0, args.envs, 20.0, None)
fixed = {"v_x_mps": [args.vx, args.vx], "v_y_mps": [0.0, 0.0], "w_z_rad_s": [0.0, 0.0]}
exp = override(exp, {"evaluation": {"commands": fixed}}, "probe")
rows = []
for dt in (float(t) for t in args.timesteps.split(",")):
    at_step = override(exp, {"robot": {"physics_step_s": dt}}, "probe")
    factory = model_factory(at_step)
    substeps = round(0.02 / dt)
    for text in args.designs:
        design = np.array([float(v) for v in text.split()])
        env = BatchEnv(
            factory, args.envs, commands=exp.evaluation.commands, seed=0, substeps=substeps,
            environment=at_step.environment, backend=at_step.backend,
        )  # fmt: skip
        learner = Learner(env, at_step.training, steps=1)
        learner.load(policy.weights, optimizer=False)
        env.set_designs(np.tile(design, (args.envs, 1)))
        env.control_log = []
        sums = dict.fromkeys(("p_means", "p_substeps", "t_means", "t_substeps"), 0.0)

        def observe(t, env=env, sums=sums, substeps=substeps):
            s = env.signals
            sums["p_means"] += np.maximum(s["joint_torque_nm"] * s["joint_speed_rad_s"], 0).sum()
            sums["p_substeps"] += s["mech_power_w"].sum()
            sums["t_means"] += (s["joint_torque_nm"] ** 2).sum()
            taus = np.array(env.control_log[-substeps:])
            sums["t_substeps"] += (taus**2).mean(axis=0).sum()
            env.control_log.clear()

        rollout(env, learner.actor, args.steps, observe)
        per = {k: v / (args.envs * args.steps) for k, v in sums.items()}
        rows.append({"dt_s": dt, "design": design.tolist(), **per})
        print(
            f"dt {dt * 1000:g} ms  design ({design[0]:.2f}, {design[1]:.2f})  positive power W: "
            f"product of means {per['p_means']:.1f}, substep mean {per['p_substeps']:.1f}; "
            f"sum tau^2: of means {per['t_means']:.0f}, substep mean {per['t_substeps']:.0f}",
            flush=True,
        )
print(json.dumps(rows))
