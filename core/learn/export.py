"""``legforge export``: a policy's actor, adapted to a design when asked, as ONNX for a robot.

The exported graph is rsl-rl's actor with its observation normaliser folded in (observation
in, mean action out, one robot at a time); the JSON sidecar beside it says how to feed and
read it: the observation and action layouts, the control rate, the design the policy was
adapted to, the PD gains, stance and motor limits of that design, the environment section.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import torch

from legforge.api.errors import UserError
from legforge.config.overrides import override
from legforge.learn.adaptation import Adapter
from legforge.learn.policy import Policy, simulated
from legforge.learn.ppo import Learner
from legforge.runs.atomic import atomic_write_bytes
from legforge.sim import gait, observations
from legforge.sim.builders import model_factory
from legforge.sim.env import BatchEnv


def export_onnx(policy: Policy, design: np.ndarray, out: Path, adapt: int = 0) -> dict:
    """Write ``out`` (ONNX) and ``out`` with ``.json`` (the sidecar); returns the sidecar."""
    exp = simulated(policy)
    factory = model_factory(exp)
    env = BatchEnv(
        factory,
        1,
        commands=exp.evaluation.commands,
        designs=design[None],
        backend=exp.backend,
        environment=exp.environment,
    )
    learner = Learner(env, exp.training, steps=1)
    weights = policy.weights
    if adapt > 0:
        adaptation = override(exp, {"adaptation": {"updates": adapt}}, ("adapt", adapt)).adaptation
        adapter = Adapter(
            factory,
            exp.training,
            adaptation,
            exp.evaluation.commands,
            environment=exp.environment,
            backend=exp.backend,
        )
        weights, _ = adapter.adapt(weights, design, algorithm=policy.algorithm)
    learner.load(weights, optimizer=False)
    model = learner.actor_onnx()
    model.to("cpu").eval()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)  # the TorchScript exporter's
            torch.onnx.export(
                model,
                model.get_dummy_inputs(),
                str(out),
                export_params=True,
                opset_version=18,
                input_names=model.input_names,
                output_names=model.output_names,
                dynamo=False,  # a plain MLP: the TorchScript exporter suffices
            )
    except OSError as exc:
        raise UserError(f"cannot write {out}: {exc.strerror or exc}.") from None
    sidecar = _sidecar(policy, exp, env, factory, design, adapt)
    side = out.with_suffix(".json")
    atomic_write_bytes(side, lambda f: f.write((json.dumps(sidecar, indent=2) + "\n").encode()))
    return sidecar


def _sidecar(policy: Policy, exp, env: BatchEnv, factory, design: np.ndarray, adapt: int) -> dict:
    """What a controller outside legforge needs to run the exported actor."""
    legs = env.robot.legs
    return {
        "policy": policy.path,
        "robot": exp.robot.type,
        "onnx": {"input": "obs", "output": "actions", "batch": 1, "opset": 18},
        "design": dict(zip([d.name for d in factory.dims], design.tolist(), strict=True)),
        "adapted_updates": adapt,
        "control_rate_hz": 1.0 / env.dt,
        "physics_timestep_s": env.dt / env.substeps,
        "observation": observations.layout(env),
        "action": {
            "size": env.num_actions,
            "frequency_offset": {
                "start": 0,
                "size": len(legs),
                "hz_per_unit": exp.environment.frequency_scale_hz,
                "base_frequency_hz": gait.BASE_FREQUENCY_HZ,
            },
            "foot_residual": {
                "start": len(legs),
                "size": 3 * len(legs),
                "m_per_unit": exp.environment.residual_scale_m,
                "order": "x, y, z per leg, base axes, relative to the trotting foot path",
                "foot_path": (
                    "lifts in swing and strides at the command (legforge.sim.gait.stride_offset)"
                    if exp.environment.stride
                    else "lifts in swing only (legforge.sim.gait.foot_path)"
                ),
            },
            "legs": [leg.name for leg in legs],
            "clip": 10.0,
        },
        "joints": env.robot.joint_names,
        "stance_rad": env.default_q[0].tolist(),
        "pd_gains": {
            "kp_nm_rad": np.broadcast_to(env.kp, env.default_q.shape)[0].tolist(),
            "kd_nms_rad": np.broadcast_to(env.kd, env.default_q.shape)[0].tolist(),
        },
        "motor_limits": {
            "torque_nm": env.limits[0, 0].tolist(),
            "saturation_nm": env.limits[0, 1].tolist(),
            "speed_rad_s": env.limits[0, 2].tolist(),
        },
        "environment": exp.environment.model_dump(),
    }
