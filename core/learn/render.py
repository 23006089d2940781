"""``legforge render``: a short offscreen clip of designs walking (MuJoCo, EGL), GIF or MP4.

A camera tracks each robot's base; each clip is captioned with its design, the command and
the base's actual forward velocity. Any terrain the policy can be scored on renders.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from legforge.api.errors import UserError, given
from legforge.config.overrides import with_terrain
from legforge.learn.policy import simulated

FORMATS = (".gif", ".mp4")


def render_clip(
    policy,
    designs,
    out: Path,
    *,
    seconds: float = 4.0,
    command=(0.6, 0.0, 0.0),
    width: int = 480,
    height: int = 360,
    fps: int = 25,
    seed: int = 0,
    terrain: str | None = None,
    labels: list[str] | None = None,
) -> Path:
    """One clip per design, side by side (left to right), same command, seed and terrain
    (``NAME[:PRESET]``, default the policy's); ``out`` ends in .gif or .mp4."""
    import imageio.v2 as imageio

    out = Path(out)
    if out.suffix.lower() not in FORMATS:
        raise UserError(f"{given('out', out)}: write a .gif or an .mp4 file.")
    if out.suffix.lower() == ".mp4" and (width % 16 or height % 16):
        raise UserError(f"MP4 frames need sizes divisible by 16; got {width} x {height}.")
    exp = with_terrain(simulated(policy), terrain)
    labels = labels or [""] * len(designs)
    clips = [
        _frames(policy, exp, d, label, seconds, command, width, height, fps, seed)
        for d, label in zip(designs, labels, strict=True)
    ]
    frame_s = clips[0][1]
    frames = [np.concatenate(row, axis=1) for row in zip(*(c[0] for c in clips), strict=True)]
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix.lower() == ".mp4":
        imageio.mimsave(out, frames, fps=round(1.0 / frame_s), macro_block_size=16)
    else:
        imageio.mimsave(out, frames, duration=1000 * frame_s, loop=0)
    return out


def _caption(frame: np.ndarray, lines: list[str]) -> np.ndarray:
    from PIL import Image, ImageDraw

    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image)
    size = max(10, frame.shape[0] // 24)
    try:
        from PIL import ImageFont

        font = ImageFont.load_default(size=size)
    except TypeError:  # an older pillow: its one bitmap font
        font = None
    y = 4
    for line in lines:
        draw.text((6, y), line, fill=(255, 255, 255), font=font, stroke_width=2, stroke_fill=0)
        y += size + 4
    return np.asarray(image)


def _scene(spec, width: int, height: int):
    """The design's model with a checker ground, a sun and an offscreen buffer of the size."""
    import mujoco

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
    spec.visual.global_.offwidth = max(width, 640)
    spec.visual.global_.offheight = max(height, 480)
    return spec


def _frames(policy, exp, design, label, seconds, command, width, height, fps, seed):
    import mujoco

    from legforge.config.schema import CommandRanges
    from legforge.learn.ppo import Learner
    from legforge.learn.rollout import Transition, rollout
    from legforge.sim.builders import model_factory
    from legforge.sim.env import BatchEnv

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
        backend=exp.backend,
        environment=exp.environment,
    )
    learner = Learner(env, exp.training, steps=1)
    learner.load(policy.weights, optimizer=False)
    model = _scene(factory.spec(design), width, height).compile()
    data = mujoco.MjData(model)
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as exc:  # noqa: BLE001 - no OpenGL: tell the user what to install
        raise UserError(
            f"offscreen rendering failed ({exc}); it needs EGL (libegl1) or set MUJOCO_GL=osmesa"
        ) from None
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    camera.trackbodyid = model.body(factory.robot.base_body).id
    camera.distance, camera.elevation, camera.azimuth = 2.8, -15.0, 120.0
    frames = []
    every = max(1, int(round(1.0 / (fps * env.dt))))

    def observe(t: Transition) -> None:
        if t.step % every == 0:
            data.qpos[:] = env.qpos[0]
            mujoco.mj_forward(model, data)
            renderer.update_scene(data, camera)
            v = env.robot_state(slice(0, 1)).v_b[0]
            lines = [
                f"command {command[0]:.2f} m/s, actual {v[0]:.2f} m/s",
                f"t = {(t.step + 1) * env.dt:.1f} s",
            ]
            frames.append(_caption(renderer.render().copy(), [label, *lines] if label else lines))

    rollout(env, learner.actor, int(seconds / env.dt), observe)
    renderer.close()
    return frames, every * env.dt
