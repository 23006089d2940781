import json

import mujoco
import numpy as np
import pytest
import torch

from legforge.api.registry import get_registry
from legforge.api.signals import SIGNALS
from legforge.config.schema import CommandRanges
from legforge.plugins.robots.quadruped import LEGS
from legforge.sim.builders import robot_dims
from legforge.sim.env import BatchEnv
from legforge.sim.factory import ModelFactory, describe
from legforge.sim.gait import LegGeometry
from legforge.sim.terrain_field import TerrainField

from ..conftest import EXAMPLES, run_cli


def factory(robot="custom_quadruped", terrain="flat", difficulty=0.5, seed=0):
    bot, dims = robot_dims(robot)
    ground = TerrainField([get_registry().get("terrains", terrain).cls()], [difficulty], seed=seed)
    return ModelFactory(bot, dims, ground)


def design(f, **values):
    return np.array([values.get(d.name, d.nominal) for d in f.dims])


@pytest.mark.parametrize(
    ("param", "key", "mass_key"),
    [
        ("thigh_length_scale", "thigh_length_m", "thigh_mass_kg"),
        ("shank_length_scale", "shank_length_m", "shank_mass_kg"),
    ],
)
def test_length_scale_scales_length_and_mass(param, key, mass_key):
    f = factory()
    nominal = describe(f.model(f.nominal), f.robot)
    scaled = describe(f.model(design(f, **{param: 1.3})), f.robot)
    for leg in LEGS:
        assert scaled["legs"][leg][key] == pytest.approx(1.3 * nominal["legs"][leg][key])
        assert scaled["legs"][leg][mass_key] == pytest.approx(1.3 * nominal["legs"][leg][mass_key])
    assert nominal["legs"]["LF"]["thigh_length_m"] == pytest.approx(0.35)
    assert nominal["legs"]["LF"]["shank_length_m"] == pytest.approx(0.35)
    # inertia is recomputed by the compiler, not left at the nominal link's
    m0, m1 = f.model(f.nominal), f.model(design(f, **{param: 1.3}))
    body = m0.body("LF_THIGH" if "thigh" in param else "LF_SHANK").id
    assert m1.body_inertia[body][0] > 1.3 * m0.body_inertia[body][0]


def test_gear_ratio_scales_torque_speed_and_armature():
    f = factory()
    g0 = describe(f.model(f.nominal), f.robot)["joints"]
    g = describe(f.model(design(f, knee_gear_ratio=10.0, hip_gear_ratio=7.0)), f.robot)["joints"]
    assert g0["LF_KFE"]["torque_limit_nm"] == pytest.approx(80.0)
    assert g0["LF_KFE"]["speed_limit_rad_s"] == pytest.approx(7.5)
    for joint, new, old in (("LF_KFE", 10.0, 8.0), ("RH_HFE", 7.0, 5.6), ("LH_HAA", 7.0, 5.6)):
        r = new / old
        assert g[joint]["torque_limit_nm"] == pytest.approx(r * g0[joint]["torque_limit_nm"])
        assert g[joint]["speed_limit_rad_s"] == pytest.approx(g0[joint]["speed_limit_rad_s"] / r)
        assert g[joint]["armature"] == pytest.approx(r**2 * g0[joint]["armature"])
    # the armature reaches the compiled joint (mass matrix), not only the actuator table
    m = f.model(design(f, knee_gear_ratio=10.0))
    assert m.dof_armature[m.jnt_dofadr[m.joint("LF_KFE").id]] == pytest.approx(1.5e-4 * 10.0**2)


@pytest.mark.parametrize("terrain", ["hills", "steps"])
def test_terrain_roughness_grows_with_difficulty(terrain):
    cls = get_registry().get("terrains", terrain).cls
    roughness = []
    for d in np.linspace(0.0, 1.0, 6):
        h = cls().heights(d, (80, 80), 0.1, np.random.default_rng(4))
        roughness.append(np.abs(np.diff(h, axis=0)).mean() + np.std(h))
    assert roughness[0] == 0.0
    assert all(b > a for a, b in zip(roughness, roughness[1:], strict=False)), roughness


def test_presets_order_difficulty():
    cls = get_registry().get("terrains", "hills").cls
    d = [cls(cls.Config(preset=p)).difficulty for p in ("easy", "mid", "hard")]
    assert d == sorted(d) and d[0] > 0


def test_ik_follows_the_design_link_lengths():
    f = factory()
    m = f.model(design(f, thigh_length_scale=1.3, shank_length_scale=0.7))
    legs = LegGeometry.from_models([m], f.robot.legs)
    rng = np.random.default_rng(0)
    q = np.array([0.1, 0.5, -1.0, -0.1, 0.3, -0.7, 0.2, -0.4, 0.9, 0.0, -0.6, 1.1])
    q = (q + rng.uniform(-0.2, 0.2, 12)).reshape(1, 4, 3)
    d = mujoco.MjData(m)
    d.qpos[3] = 1.0
    d.qpos[7:] = q.ravel()
    mujoco.mj_kinematics(m, d)
    feet = np.stack(
        [d.xpos[m.body(f"{leg}_FOOT").id] - d.xpos[m.body(f"{leg}_HIP").id] for leg in LEGS]
    )
    np.testing.assert_allclose(legs.forward(q)[0], feet, atol=1e-9)
    np.testing.assert_allclose(legs.inverse(legs.forward(q))[0], q[0], atol=1e-9)


def make_env(num_envs=8, seed=0, designs=None, terrain="flat", **kwargs):
    return BatchEnv(
        factory(terrain=terrain),
        num_envs,
        commands=kwargs.pop("commands", CommandRanges()),
        seed=seed,
        designs=designs,
        nthread=2,
        **kwargs,
    )


def test_the_striding_generator_moves_stance_feet_back_at_the_commanded_speed():
    """With ``stride`` and zero actions, each stance foot target moves against the base at
    the commanded velocity plus yaw rate x its lever arm; swing brings it back, no jumps."""
    from legforge.config.environment import EnvironmentConfig

    cmd = (0.6, -0.2, 0.5)
    names = ("v_x_mps", "v_y_mps", "w_z_rad_s")
    fixed = CommandRanges(**{k: (v, v) for k, v in zip(names, cmd, strict=True)})
    env = make_env(1, commands=fixed.model_copy(update={"resample_s": 1e9}))
    env.environment = EnvironmentConfig(preset="stride")
    env.reset()
    haa = env.geometry.haa_xy[0]  # (legs, 2), the hips in the base frame
    np.testing.assert_allclose(np.abs(haa), np.tile(np.abs(haa[0]), (4, 1)))  # mirrored
    lever = haa + env.stance[0, :, :2]
    wanted = np.array(cmd[:2]) + cmd[2] * np.stack([-lever[:, 1], lever[:, 0]], axis=-1)
    targets, swing = [], []
    for _ in range(60):
        env.step(torch.zeros(1, env.num_actions))
        targets.append(env.foot_target.reshape(4, 3)[:, :2].copy())
        swing.append(env.swing[0].copy())
    targets, swing = np.array(targets), np.array(swing)
    speed = -np.diff(targets, axis=0) / env.dt  # (steps - 1, legs, 2)
    stance = ~swing[1:] & ~swing[:-1]
    for leg in range(4):
        moving = speed[stance[:, leg], leg]
        np.testing.assert_allclose(moving, np.broadcast_to(wanted[leg], moving.shape), atol=1e-9)
    assert np.abs(np.diff(targets, axis=0)).max() < 3 * np.abs(wanted).max() * env.dt
    env.environment = EnvironmentConfig(preset="sharp")  # no stride: the feet stay put
    env.step(torch.zeros(1, env.num_actions))
    np.testing.assert_allclose(env.foot_target.reshape(4, 3)[:, :2], env.stance[0, :, :2])


def test_swing_clearance_share_sets_how_high_the_generator_lifts_the_feet():
    from legforge.config.environment import EnvironmentConfig

    lifts = {}
    for share in (0.12, 0.2):
        env = make_env(1, environment=EnvironmentConfig(swing_clearance_share=share))
        np.testing.assert_allclose(env.clearance, share * (env.geometry.thigh + env.geometry.shank))
        heights = []
        for _ in range(60):  # more than a gait cycle at 1.25 Hz
            env.step(torch.zeros(1, env.num_actions))
            heights.append(env.foot_target.reshape(4, 3)[:, 2].copy())
        lifts[share] = np.ptp(np.array(heights), axis=0)  # per leg, m
    np.testing.assert_allclose(lifts[0.12], 0.12 * 0.7, rtol=1e-3)  # nominal legs: 8.4 cm
    np.testing.assert_allclose(lifts[0.2], lifts[0.12] * 0.2 / 0.12, rtol=1e-6)
    assert EnvironmentConfig(preset="stride").swing_clearance_share == 0.12  # every preset's


def test_follow_ground_moves_each_foot_by_its_ground_over_the_feet_mean():
    """``follow_ground``: a stance foot's target moves along the world's up by its ground
    over the four feet's mean, a swing foot's by the highest ground on its 10 cm ring; on
    flat ground the targets are those of the plain generator."""
    from types import SimpleNamespace

    from legforge.config.environment import EnvironmentConfig
    from legforge.sim import gait

    plain, follow = make_env(2), make_env(2, environment=EnvironmentConfig(follow_ground=True))
    actions = torch.from_numpy(np.random.default_rng(0).normal(size=(2, plain.num_actions)))
    for _ in range(5):
        plain.step(actions.float())
        follow.step(actions.float())
    np.testing.assert_array_equal(follow.q_des, plain.q_des)

    # on steps the environment adds exactly ground_offset to the plain generator's targets
    plain, follow = (
        make_env(2, terrain="steps", environment=EnvironmentConfig(follow_ground=f))
        for f in (False, True)
    )
    zero = np.zeros((2, plain.num_actions))
    plain._joint_targets(zero)
    feet, legs_m = follow.xpos[:, follow.at.feet], follow.geometry.thigh + follow.geometry.shank
    follow._joint_targets(zero)
    want = gait.ground_offset(follow.ground, feet, follow.swing, follow.qpos[:, 3:7], legs_m)
    assert np.abs(want).max() > 1e-3  # the robots stand on uneven ground
    np.testing.assert_allclose(follow.foot_target - plain.foot_target, want.reshape(2, -1))

    # a step 0.1 m high for x > 0.5; feet at x = 0, 0, 1, 0.45; the base level
    ground = SimpleNamespace(height_at=lambda xy: 0.1 * (xy[..., 0] > 0.5))
    feet = np.array([[[0.0, 0.2, 0.0], [0.0, -0.2, 0.0], [1.0, 0.2, 0.1], [0.45, -0.2, 0.0]]])
    level = np.array([[1.0, 0.0, 0.0, 0.0]])
    stance = np.zeros((1, 4), bool)
    legs_m = np.full((1, 4), 0.7)
    got = gait.ground_offset(ground, feet, stance, level, legs_m)
    np.testing.assert_allclose(got[0, :, 2], [-0.025, -0.025, 0.075, -0.025])
    np.testing.assert_allclose(got[..., :2], 0.0, atol=1e-12)
    swing = np.array([[False, False, False, True]])  # the last foot is 5 cm from the step
    got = gait.ground_offset(ground, feet, swing, level, legs_m)
    np.testing.assert_allclose(got[0, :, 2], [-0.05, -0.05, 0.05, 0.05])
    tall = SimpleNamespace(height_at=lambda xy: 1.0 * (xy[..., 0] > 0.5))  # clipped to 0.21 m
    assert gait.ground_offset(tall, feet, stance, level, legs_m)[0, 2, 2] == pytest.approx(0.21)
    # the base rolled 90 degrees about x: its y axis points up
    rolled = np.array([[np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0, 0.0]])
    got = gait.ground_offset(ground, feet, stance, rolled, legs_m)
    np.testing.assert_allclose(got[0, 2], [0.0, 0.075, 0.0], atol=1e-12)


def test_relief_lift_raises_the_swing_by_the_relief_under_the_robot_capped():
    """``relief_lift``: each swing foot's target rises by the generator's lift path with
    the height relief_lift x (highest - lowest ground on the four feet's rings), at most
    relief_lift_max_share of the leg; nothing on flat ground."""
    from legforge.config.environment import EnvironmentConfig
    from legforge.sim import gait

    def env(terrain, **keys):
        config = EnvironmentConfig(follow_ground=True, **keys)
        return make_env(4, terrain=terrain, environment=config, seed=1)

    zero = np.zeros((4, env("flat").num_actions))
    flat, lifted = env("flat"), env("flat", relief_lift=1.0)
    np.testing.assert_array_equal(lifted._joint_targets(zero), flat._joint_targets(zero))

    for share in (0.5, 0.01):  # the cap far off, then binding
        plain = env("steps", relief_lift_max_share=share)
        lifted = env("steps", relief_lift=0.75, relief_lift_max_share=share)
        for e in (plain, lifted):
            e.phase[:] = np.linspace(0.3, 2.8, 4)[:, None] + [0.0, 3.2, 3.2, 0.0]
        feet = lifted.xpos[:, lifted.at.feet]
        plain._joint_targets(zero)
        lifted._joint_targets(zero)
        ring = lifted.ground.height_at(feet[:, :, None, :2] + gait.FOOT_RING_XY)
        relief = ring.max(axis=(1, 2)) - ring.min(axis=(1, 2))
        assert relief.max() > 0.02  # uneven ground under these robots
        legs_m = lifted.geometry.thigh + lifted.geometry.shank
        extra = np.minimum(0.75 * relief[:, None], share * legs_m)
        want = np.where(lifted.swing, extra * np.sin(lifted.phase), 0.0)
        got = (lifted.foot_target - plain.foot_target).reshape(4, 4, 3)
        np.testing.assert_allclose(got[..., 2], want, atol=1e-12)
        np.testing.assert_allclose(got[..., :2], 0.0, atol=1e-12)
        assert np.abs(want).max() > 1e-3


def test_the_terrain_scan_turns_with_the_heading_and_reads_the_ground():
    """``terrain_scan`` adds 35 values before the design: the base height over the ground
    less the standing height under a grid turned with the base's yaw (x-major order)."""
    from types import SimpleNamespace

    from legforge.config.environment import EnvironmentConfig
    from legforge.sim import observations

    plain = make_env(2)
    env = make_env(2, environment=EnvironmentConfig(terrain_scan=True))
    parts = {p["name"]: p for p in observations.layout(env)}
    assert "terrain_scan" not in {p["name"] for p in observations.layout(plain)}
    scan = parts["terrain_scan"]
    assert scan["size"] == 35 and parts["design"]["start"] == scan["start"] + 35
    obs = env.get_observations()["policy"].numpy()
    assert obs.shape[1] == plain.get_observations()["policy"].shape[1] + 35
    values = obs[:, scan["start"] : scan["start"] + 35]
    base_over = env.qpos[:, 2] - env.standing_height  # flat ground: the same everywhere
    np.testing.assert_allclose(values, np.repeat(base_over[:, None], 35, 1), atol=1e-6)

    # a ground sloping up along world x, the base at the origin turned 90 degrees: the grid
    # point 0.6 m ahead lies on world y (height 0), the one 0.4 m to the left at x = -0.4
    yaw = np.pi / 2
    qpos = np.array([[0.0, 0.0, 1.0, np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]])
    ground = SimpleNamespace(height_at=lambda xy: 0.5 * xy[..., 0])
    state = SimpleNamespace(base_pos=qpos[:, :3], quat=qpos[:, 3:7])
    got = observations.terrain_scan(ground, state, np.array([0.5])).reshape(
        7, 5
    )  # x from -0.6, y from -0.4
    np.testing.assert_allclose(got[6, 2], 0.5, atol=1e-12)  # ahead: ground 0
    np.testing.assert_allclose(got[3, 4], 0.5 + 0.2, atol=1e-12)  # left: ground -0.2
    np.testing.assert_allclose(got[3, 0], 0.5 - 0.2, atol=1e-12)  # right: ground +0.2


def test_designs_redrawn_at_episode_ends_change_only_the_robots_that_ended():
    """Naive training's redraw: the robots whose episodes end get new designs, with every
    per-robot constant read from their new models; the others keep theirs, mid-episode."""
    from legforge.learn.training import designs_at

    env = make_env(8)
    env.redraw_designs = lambda u: designs_at(env.factory, u)
    before = env.designs.copy()
    env.step(torch.zeros(8, env.num_actions))
    env.episode_length_buf[:4] = env.max_episode_length - 1  # 0-3 time out at the next step
    env.step(torch.zeros(8, env.num_actions))
    assert (env.designs[:4] != before[:4]).all() and (env.designs[4:] == before[4:]).all()
    assert (env.episode_length_buf[4:] == 2).all() and (env.episode_length_buf[:4] == 0).all()
    fresh = make_env(8, designs=env.designs)  # the same designs built from scratch
    for key in ("stance", "standing_height", "clearance", "limits", "total_mass"):
        np.testing.assert_allclose(getattr(env, key), getattr(fresh, key), err_msg=key)
    for key in ("thigh", "shank", "hip_x", "hip_y", "haa_xy"):
        np.testing.assert_allclose(getattr(env.geometry, key), getattr(fresh.geometry, key))
    np.testing.assert_allclose(env.design_unit, fresh.design_unit)
    # the physics runs the new models: a redrawn robot's thigh is its design's length
    thigh = [m.body_pos[m.body("LF_SHANK").id][2] for m in env.backend.batch.models]
    np.testing.assert_allclose(thigh, [m.body_pos[m.body("LF_SHANK").id][2] for m in fresh.models])


def test_robot_options_set_the_joint_gains():
    from legforge.plugins.robots.robots import CustomQuadruped

    f = factory()
    model = f.model(f.nominal)
    assert CustomQuadruped().pd_gains(model) == (80.0, 2.0)  # the robot's own figures
    stiff = CustomQuadruped(CustomQuadruped.Config(kp_nm_rad=300.0, kd_nms_rad=6.0))
    assert stiff.pd_gains(model) == (300.0, 6.0)


def test_the_physics_step_is_a_robot_option_and_the_control_step_stays_20_ms():
    """``robot.physics_step_s`` (the built-in quadrupeds'): the model's step, and as many
    physics steps per 20 ms control step as it takes; the robot still walks."""
    from legforge.plugins.robots.robots import AnymalB

    _, dims = robot_dims("anymal_b")
    fine = AnymalB(AnymalB.Config(physics_step_s=0.001))
    f = ModelFactory(fine, dims, None)
    assert f.model(f.nominal).opt.timestep == 0.001
    env = BatchEnv(f, 4, commands=CommandRanges(), seed=0, nthread=2)
    assert env.substeps == 20 and abs(env.dt - 0.02) < 1e-12
    coarse = BatchEnv(ModelFactory(AnymalB(), dims, None), 4, commands=CommandRanges(), seed=0)
    assert coarse.substeps == 4  # the default 5 ms
    for _ in range(25):
        env.step(torch.zeros(4, env.num_actions))
    assert np.isfinite(env.signals["joint_torque_nm"]).all() and env.diverged_total == 0


def rollout(env, steps, seed):
    gen = torch.Generator().manual_seed(seed)
    out = []
    for _ in range(steps):
        obs, rew, done, _ = env.step(torch.randn(env.num_envs, env.num_actions, generator=gen))
        out.append((obs["policy"].clone(), rew.clone(), done.clone()))
    return out


def test_same_seed_same_rollout():
    a = rollout(make_env(seed=5, terrain="hills"), 30, seed=1)
    b = rollout(make_env(seed=5, terrain="hills"), 30, seed=1)
    c = rollout(make_env(seed=6, terrain="hills"), 30, seed=1)
    for (oa, ra, da), (ob, rb, db) in zip(a, b, strict=True):
        assert torch.equal(oa, ob) and torch.equal(ra, rb) and torch.equal(da, db)
    assert not torch.equal(a[-1][0], c[-1][0])


def test_diverging_simulation_is_reset_and_counted():
    env = make_env()
    env.step(torch.zeros(8, env.num_actions))
    env.qvel[3] = np.nan
    obs, _, done, extras = env.step(torch.zeros(8, env.num_actions))
    assert env.diverged_total == 1 and done[3] == 1.0 and extras["time_outs"][3] == 1.0
    assert extras["log"]["/diverged"] == 1.0
    assert torch.isfinite(obs["policy"]).all()
    assert env.episode_length_buf[3] == 0 and env.episode_length_buf[2] == 2
    obs, *_ = env.step(torch.zeros(8, env.num_actions))
    assert torch.isfinite(obs["policy"]).all() and env.diverged_total == 1


def test_base_on_the_ground_is_a_fall():
    env = make_env()
    env.qpos[0, 2] = 0.12  # base box on the floor
    env.backend.forward()
    _, _, done, extras = env.step(torch.zeros(8, env.num_actions))
    assert done[0] == 1.0 and extras["fell"][0] and extras["time_outs"][0] == 0.0
    assert not extras["fell"][1:].any()


def test_random_policy_on_eight_designs():
    f = factory()
    grid = np.linspace(0.6, 1.4, 8)
    designs = np.stack(
        [
            design(
                f, thigh_length_scale=t, shank_length_scale=1.4 - t + 0.6, knee_gear_ratio=6 + i % 3
            )
            for i, t in enumerate(grid)
        ]
    )
    env = BatchEnv(
        f, 16, commands=CommandRanges(), designs=np.repeat(designs, 2, axis=0), seed=0, nthread=2
    )
    assert len({id(m) for m in env.models}) >= 8
    masses = np.unique(np.round(env.total_mass, 6))
    assert len(masses) == 8
    obs = rollout(env, 40, seed=0)[-1][0]
    assert obs.shape == (16, 129 + len(f.dims)) and torch.isfinite(obs).all()
    np.testing.assert_allclose(obs[:, -len(f.dims) :].numpy(), env.design_unit, atol=1e-6)
    s = env.signals
    assert s["joint_torque_nm"].shape == (16, 12) and s["total_mass_kg"].shape == (16,)
    for key in (
        "vel_error_mps",
        "yaw_rate_error_rad_s",
        "joint_speed_rad_s",
        "mech_power_w",
        "base_speed_mps",
    ):
        assert np.isfinite(s[key]).all()
    limits = env.limits[:, 0]  # torque limits follow each env's knee gear
    assert len(np.unique(np.round(limits[:, 2], 6))) == 3
    # the signals are the declared vocabulary, each with its declared shape
    assert set(env.signals) == set(SIGNALS)
    for name, signal in SIGNALS.items():
        ndim = {"(steps, envs)": 1, "(steps, envs, joints)": 2, "(envs,)": 1}[signal.shape]
        assert np.ndim(env.signals[name]) == ndim, name


def test_out_of_bounds_design_is_refused():
    f = factory()
    with pytest.raises(Exception, match=r"thigh_length_scale = 1.6 is outside its bounds"):
        f.spec(design(f, thigh_length_scale=1.6))
    with pytest.raises(Exception, match=r"shank_length_scale = 0.5 is outside its bounds"):
        BatchEnv(
            f,
            2,
            commands=CommandRanges(),
            designs=np.tile(design(f, shank_length_scale=0.5), (2, 1)),
        )


def test_describe_cli_json():
    r = run_cli("describe", "custom_quadruped", "--set", "shank_length_scale=0.8", "--json")
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert info["legs"]["RH"]["shank_length_m"] == pytest.approx(0.28)
    assert info["joints"]["LF_KFE"]["torque_limit_nm"] == pytest.approx(80.0)
    assert {"total_mass_kg", "legs", "joints", "standing_height_m"} <= set(info)
    assert set(info["joints"]["LF_HAA"]) >= {"torque_limit_nm", "speed_limit_rad_s", "armature"}
    r = run_cli("describe", "custom_quadruped", "--set", "shank_length_scale=2")
    assert r.returncode == 2 and "outside its bounds [0.6, 1.4]" in r.stderr
    assert "Traceback" not in r.stderr


def test_describe_says_which_corners_of_the_box_can_stand():
    """The widened 4-D box: a knee at gear 3 peaks at 3 x 10 N m, and still holds the stance
    at every corner, nearest its limit with the longest shank."""
    path = EXAMPLES / "train_reptile_4d_wide.yaml"
    r = run_cli("describe", path, "--set", "knee_gear_ratio=3", "--json")
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert info["joints"]["LF_KFE"]["torque_limit_nm"] == pytest.approx(30.0)
    knee = info["joints"]["LF_KFE"]["stance_torque_nm"]
    assert 5.0 < abs(knee) < 30.0  # it holds the stance, with a margin
    corners = info["corners"]
    assert len(corners) == 16 and all(c["stands"] for c in corners)
    worst = max(corners, key=lambda c: c["stance_torque_share"])
    assert worst["design"]["knee_gear_ratio"] == 3.0 and worst["joint"].endswith("KFE")
    assert worst["design"]["shank_length_scale"] == 1.4  # the longest lever on the weakest knee


def test_bench_env_cli_json():
    r = run_cli(
        "bench", "env", "--sims", "16", "--threads", "1", "--steps", "3", "--repeats", "1", "--json"
    )
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["env_steps_per_s"] > 0 and out["physics_steps_per_s"] > 0
    assert out["ratio"] == pytest.approx(out["env_steps_per_s"] / out["physics_steps_per_s"])


def test_height_lookup_matches_the_simulated_heightfield():
    f = factory(terrain="hills", difficulty=1.0, seed=2)
    m = f.model(f.nominal)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    rng = np.random.default_rng(0)
    xy = rng.uniform([-18, -6], [18, 6], (50, 2))  # the field is 40 m x 16 m
    ground = m.geom("ground").id
    for x, y in xy:
        geomid = np.array([-1], dtype=np.int32)
        dist = mujoco.mj_ray(
            m, d, np.array([x, y, 5.0]), np.array([0, 0, -1.0]), None, 1, -1, geomid
        )
        assert geomid[0] == ground
        # the lookup is bilinear, MuJoCo's surface two triangles per cell: both lie within
        # the cell's corner heights, and the smooth part of the relief agrees
        g = f.ground
        col = int((x + g.size_m[0] / 2) / g.cell_m)
        row = int((y + g.size_m[1] / 2) / g.cell_m)
        corners = g.heights[row : row + 2, col : col + 2]
        assert corners.min() - 1e-6 <= 5.0 - dist <= corners.max() + 1e-6
        assert 5.0 - dist == pytest.approx(g.height_at(np.array([x, y])), abs=0.02)
    assert np.ptp(f.ground.heights) > 0.1


def test_a_robot_at_the_fields_edge_times_out_without_a_fall():
    """Beyond the heightfield there is no ground: a robot within 1 m of its edge ends its
    episode as a time-out, not a fall (on a plane there is no edge)."""
    env = make_env(3, terrain="steps")
    env.reset()
    half = np.asarray(env.ground.size_m) / 2
    env.qpos[1, 0] = half[0] - 0.5  # 0.5 m from the +x edge
    env.qpos[2, 1] = -half[1] - 0.5  # beyond the -y edge
    env.backend.forward(np.arange(3))
    _, _, dones, extras = env.step(torch.zeros(3, env.num_actions))
    assert dones.tolist() == [0, 1, 1] and extras["time_outs"].tolist() == [0, 1, 1]
    points = np.array([[half[0] - 1.1, 0.0], [0.0, half[1] - 0.9]])
    assert env.ground.near_edge(points).tolist() == [False, True]
    plane = make_env(1)
    assert plane.ground.near_edge(np.array([[1e3, 1e3]])).tolist() == [False]


def test_no_foot_spawns_inside_the_ground():
    """On hard steps every robot starts with each foot over the ground under it (the base is
    raised over the highest ground near its feet)."""
    env = BatchEnv(
        factory(terrain="steps", difficulty=1.0), 64, commands=CommandRanges(), seed=3, nthread=2
    )
    env.reset()
    feet = env.xpos[:, env.at.feet]
    ground = env.ground.height_at(feet[..., :2])
    assert (feet[..., 2] - env.foot_radius - ground).min() > 0.0
    assert (feet[..., 2] - env.foot_radius - ground).max() > 0.1  # some hang over a low step


def test_the_curriculum_measures_turns_against_the_arc_a_perfect_tracker_walks():
    """A robot that tracks v = 0.5 m/s at w = 0.5 rad/s for 20 s walks an arc whose chord is
    2 v / w |sin(w t / 2)| = 1.92 m, not v t = 10 m: it keeps its row."""
    from legforge.sim.curriculum import TerrainRows

    ground = factory(terrain="hills").ground
    ground = TerrainField(ground.terrains, [0.2, 0.5, 0.8], seed=0)
    rows = TerrainRows(ground, 2, curriculum=True)
    rows.level[:] = 1
    spawn = np.array([[1.0, 2.0], [1.0, 2.0]])
    rows.start([0, 1], spawn, np.array([0.3, 0.3]))
    cmd = np.array([[0.5, 0.0, 0.5], [0.5, 0.0, 0.5]])
    for _ in range(1000):
        rows.follow(cmd, 0.02)
    chord = 2 * 0.5 / 0.5 * abs(np.sin(0.5 * 20 / 2))
    np.testing.assert_allclose(rows.commanded_m([0, 1], spawn), [chord, chord], rtol=1e-4)
    rows.promote(
        np.array([0, 1]), np.zeros(2), np.array([chord, 0.1]), rows.commanded_m([0, 1], spawn)
    )
    assert rows.level.tolist() == [1, 0]  # the tracker stays, the one that stood is demoted


def test_with_fall_demotes_a_robot_that_fell_moves_down_however_far_it_walked():
    from legforge.sim.curriculum import TerrainRows

    ground = factory(terrain="hills").ground
    ground = TerrainField(ground.terrains, [0.2, 0.5, 0.8], seed=0)
    far, expected = np.full(3, 0.5 * ground.tile_m), np.full(3, 1.0)
    fell = np.array([True, False, True])
    for demotes, after in ((False, [2, 2, 2]), (True, [0, 2, 0])):
        rows = TerrainRows(ground, 3, curriculum=True, fall_demotes=demotes)
        rows.level[:] = 1
        rows.promote(np.arange(3), np.zeros(3), far, expected, fell)
        assert rows.level.tolist() == after  # far enough: up, unless it fell and falls count
    env = BatchEnv(factory(terrain="hills"), 2, commands=CommandRanges(), curriculum=True)
    saved = env.state_dict()["rows"]
    assert set(saved) == {"level", "col", "ghost"}
    env.rows.level[:] = 7
    env.rows.load_state_dict(saved)
    assert env.rows.level.tolist() == saved["level"].tolist()


@pytest.mark.parametrize("robot", ["custom_quadruped", "anymal_b"])
def test_joint_ranges_are_radians(robot):
    """The abduction range is the robot's figure in radians (MjSpec reads degrees unless
    told otherwise: before 2026-12-13 the HAA joints were held within +-0.7 degrees)."""
    f = factory(robot)
    m = f.model(f.nominal)
    lo, hi = f.robot.figures.haa_range_rad
    np.testing.assert_allclose(m.joint("LF_HAA").range, [lo, hi])
    np.testing.assert_allclose(m.joint("RH_HAA").range, [-hi, -lo])
