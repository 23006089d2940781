"""``legforge render``: a short offscreen clip of a design walking (MuJoCo, EGL)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from legforge.api.errors import UserError


def render_gif(
    policy,
    designs,
    out: Path,
    *,
    seconds: float = 4.0,
    command=(0.6, 0.0, 0.0),
    width: int = 320,
    height: int = 240,
    fps: int = 25,
    seed: int = 0,
) -> Path:
    """One clip per design, side by side (left to right), same command and seed."""
    import imageio.v2 as imageio

    clips = [_frames(policy, d, seconds, command, width, height, fps, seed) for d in designs]
    frame_s = clips[0][1]
    frames = [np.concatenate(row, axis=1) for row in zip(*(c[0] for c in clips), strict=True)]
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    imageio.mimsave(out, frames, duration=1000 * frame_s, loop=0)
    return out


def _frames(policy, design, seconds, command, width, height, fps, seed):
    import mujoco

    from legforge.config.schema import CommandRanges
    from legforge.learn.ppo import Learner
    from legforge.learn.rollout import Transition, rollout
    from legforge.sim.builders import model_factory
    from legforge.sim.env import BatchEnv

    exp = policy.experiment
    factory = model_factory(exp)
    fixed = CommandRanges(
        v_x_mps=(command[0],) * 2,
        v_y_mps=(command[1],) * 2,
        w_z_rad_s=(command[2],) * 2,
        resample_s=1e9,
    )
    env = BatchEnv(
        factory,
        1,
        commands=fixed,
        seed=seed,
        designs=np.asarray(design)[None],
        episode_s=seconds + 1.0,
        environment=exp.environment,
    )
    learner = Learner(env, exp.training, steps=1)
    learner.load(policy.weights, optimizer=False)
    spec = factory.spec(design)
    spec.add_texture(
        name="grid",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        width=256,
        height=256,
        rgb1=[0.35, 0.4, 0.45],
        rgb2=[0.25, 0.3, 0.35],
    )
    spec.add_material(name="grid", textures=["", "grid"], texrepeat=[8, 8], reflectance=0.1)
    spec.geom("ground").material = "grid"
    spec.worldbody.add_light(
        name="sun",
        pos=[0, 0, 6],
        dir=[0.3, 0.3, -1],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        diffuse=[0.9, 0.9, 0.9],
        ambient=[0.3, 0.3, 0.3],
    )
    model = spec.compile()
    data = mujoco.MjData(model)
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as exc:  # noqa: BLE001 - no OpenGL: tell the user what to install
        raise UserError(
            f"offscreen rendering failed ({exc}); it needs EGL (libegl1) or set MUJOCO_GL=osmesa"
        ) from None
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    camera.trackbodyid = model.body("base").id
    camera.distance, camera.elevation, camera.azimuth = 2.8, -15.0, 120.0
    frames = []
    every = max(1, int(round(1.0 / (fps * env.dt))))

    def observe(t: Transition) -> None:
        if t.step % every == 0:
            data.qpos[:] = env.qpos[0]
            mujoco.mj_forward(model, data)
            renderer.update_scene(data, camera)
            frames.append(renderer.render().copy())

    rollout(env, learner.alg.actor, int(seconds / env.dt), observe)
    renderer.close()
    return frames, every * env.dt
