"""``BatchEnv``: many legged-robot simulations, each with its own design, as an rsl-rl VecEnv.

Physics runs on ``mujoco.batch.Batch``; simulation i runs the model of its own
design (``set_models``). The PD loop with the torque-speed envelope runs at every
physics substep (vectorised numpy), the policy at ``1 / (timestep * substeps)``.

Observation groups: ``policy`` holds everything, the privileged terms (contacts,
height scan, design vector) included, as in the paper, since design optimisation
happens in simulation; rsl-rl's ``obs_groups`` maps it to both actor and critic.
"""

from __future__ import annotations

import mujoco
import mujoco.batch
import numpy as np
import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from legforge.plugins.robots.quadruped import LEGS
from legforge.sim import gait, rewards
from legforge.sim.factory import ModelFactory

# height scan around each foot: the centre and 8 points on a 10 cm circle (our choice)
_ANGLES = np.linspace(0, 2 * np.pi, 8, endpoint=False)
SCAN_XY = np.concatenate([[[0.0, 0.0]], 0.1 * np.stack([np.cos(_ANGLES), np.sin(_ANGLES)], 1)])
_BAD_WARNINGS = [
    int(w)
    for w in (
        mujoco.mjtWarning.mjWARN_BADQPOS,
        mujoco.mjtWarning.mjWARN_BADQVEL,
        mujoco.mjtWarning.mjWARN_BADQACC,
    )
]
NUM_ACTIONS = 16  # 4 frequency offsets + 4 x 3 foot residuals
OTHER_BODIES = [f"{leg}_{part}_contact" for leg in LEGS for part in ("thigh", "shank")]


def quat_rotate_inverse(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate world vectors ``v (n, 3)`` into the frames of unit quaternions ``q (n, 4)`` wxyz."""
    w, xyz = q[:, :1], q[:, 1:]
    t = 2.0 * np.cross(xyz, v)
    return v - w * t + np.cross(xyz, t)


class BatchEnv(VecEnv):
    """Vectorised locomotion over designs. Shapes: ``(num_envs, ...)`` throughout."""

    def __init__(
        self,
        factory: ModelFactory,
        num_envs: int,
        *,
        commands,
        seed: int = 0,
        designs: np.ndarray | None = None,
        curriculum: bool = False,
        groups: int = 1,
        episode_s: float = 20.0,
        substeps: int = 4,
        nthread: int = 0,
        friction_range: tuple[float, float] = (0.5, 1.25),
        friction_bins: int = 8,
        device: str = "cpu",
    ):
        self.factory, self.num_envs, self.commands = factory, num_envs, commands
        self.ground = factory.ground
        if num_envs % groups:
            raise ValueError(f"{num_envs} environments do not split into {groups} groups")
        self.group_size = num_envs // groups
        self.reseed(seed)
        self.curriculum, self.substeps, self.device = curriculum, substeps, device
        self.num_actions = NUM_ACTIONS
        self.cfg = {"episode_s": episode_s, "substeps": substeps}
        self.frictions = np.linspace(*friction_range, friction_bins)
        base = factory.model(factory.nominal)
        self.dt = base.opt.timestep * substeps
        self.max_episode_length = int(round(episode_s / self.dt))
        self.batch = mujoco.batch.Batch(base, num_envs, nthread=nthread)
        self.qpos, self.qvel = self.batch.bind("qpos"), self.batch.bind("qvel")
        self.ctrl = self.batch.bind("ctrl")
        self.xpos, self.sensordata = self.batch.bind("xpos"), self.batch.bind("sensordata")
        self._ids(base)
        self.default_q = np.tile(factory.robot.default_joint_pos(), (num_envs, 1))
        self.kp, self.kd = factory.robot.pd_gains()
        n = num_envs
        self.episode_length_buf = torch.zeros(n, dtype=torch.long)
        self.phase = np.zeros((n, 4))
        self.frequency = np.full((n, 4), gait.BASE_FREQUENCY_HZ)
        self.cmd = np.zeros((n, 3))
        self.resample_at = np.zeros(n, dtype=int)
        self.actions = np.zeros((n, 2, NUM_ACTIONS))  # the last two
        self.targets = np.zeros((n, 2, 12))  # foot targets at t-1, t-2
        self.q_des = self.default_q.copy()
        self.spawn_xy = np.zeros((n, 2))
        self.level = np.zeros(n, dtype=int)
        self.col = np.zeros(n, dtype=int)
        self.tau = np.zeros((n, 12))
        self.diverged_total = 0
        self.control_log: np.ndarray | None = None  # (steps * substeps, n, nu) when set
        self.control_log_at = 0
        self._warnings = np.zeros((n, len(_BAD_WARNINGS)))
        self.signals: dict[str, np.ndarray] = {}
        self.set_designs(np.tile(factory.nominal, (n, 1)) if designs is None else designs)

    # --- randomness ------------------------------------------------------------------

    def reseed(self, seed: int) -> None:
        """One random stream per environment; environment i of every group gets the same one.

        So each group (one candidate design in an optimisation) meets the same commands,
        spawn points and friction whatever the others do, and a rollout does not depend
        on which other simulations share the batch.
        """
        self.seed = seed
        self.streams = [
            np.random.default_rng([seed, i % self.group_size]) for i in range(self.num_envs)
        ]

    def _draw(self, ids, k: int) -> np.ndarray:
        """``k`` uniform [0, 1) numbers per environment in ``ids``, ``(len(ids), k)``."""
        return np.array([self.streams[i].random(k) for i in ids]).reshape(len(ids), k)

    # --- designs ---------------------------------------------------------------------

    def _ids(self, model):
        def sensor(name):
            i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
            return model.sensor_adr[i]

        self.foot_body = [
            mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"{leg}_FOOT") for leg in LEGS
        ]
        self.foot_sensor = [sensor(f"{leg}_foot_contact") for leg in LEGS]
        self.other_sensor = [sensor(name) for name in OTHER_BODIES] + [sensor("base_contact")]
        self.base_sensor = sensor("base_contact")

    def set_designs(self, designs: np.ndarray) -> None:
        """Give environment i the design ``designs[i]`` (``(num_envs, D)``) and reset all."""
        designs = np.asarray(designs, dtype=float).reshape(self.num_envs, -1)
        unique, inverse = np.unique(designs, axis=0, return_inverse=True)
        unique = [self.factory.check(d) for d in unique]
        draws = self._draw(range(self.num_envs), 1)[:, 0]
        friction = np.minimum((draws * len(self.frictions)).astype(int), len(self.frictions) - 1)
        models, per_env = {}, []
        for i in range(self.num_envs):
            key = (int(inverse[i]), int(friction[i]))
            if key not in models:
                models[key] = self.factory.model(unique[key[0]], float(self.frictions[key[1]]))
            per_env.append(models[key])
        self.batch.set_models(per_env)
        self.models = per_env
        self.designs = designs
        self.design_unit = np.stack([self.factory.to_unit(d) for d in designs])
        self.foot_friction = self.frictions[friction]
        self._read_models(per_env)
        self.reset_idx(np.arange(self.num_envs), episode_end=False)

    def _read_models(self, models):
        """Per-environment constants, read from each compiled model (never patched)."""
        n = self.num_envs
        self.legs = gait.LegGeometry.from_models(models)
        self.limits = np.stack([m.actuator_user[:, :3].T for m in models])  # (n, 3, 12)
        self.total_mass = np.array([m.body_mass.sum() for m in models])
        foot = mujoco.mj_name2id(models[0], mujoco.mjtObj.mjOBJ_GEOM, "LF_foot")
        self.foot_radius = float(models[0].geom_size[foot, 0])
        pose = self.default_q.reshape(n, 4, 3)
        self.stance = self.legs.forward(pose)  # (n, 4, 3), relative to the HAA joints
        self.standing_height = self.legs.standing_height(pose, self.foot_radius)
        self.clearance = gait.CLEARANCE_SHARE * (self.legs.thigh + self.legs.shank)

    # --- resets ----------------------------------------------------------------------

    def _set_commands(self, ids, u):
        """Commands from uniforms ``u (n, 4)``: three values and the time to the next one."""
        c = self.commands
        lows = np.array([c.v_x_mps[0], c.v_y_mps[0], c.w_z_rad_s[0]])
        highs = np.array([c.v_x_mps[1], c.v_y_mps[1], c.w_z_rad_s[1]])
        self.cmd[ids] = lows + u[:, :3] * (highs - lows)
        wait_s = -np.log1p(-u[:, 3]) * c.resample_s  # exponential, mean resample_s
        self.resample_at[ids] = self.episode_length_buf.numpy()[ids] + 1 + (wait_s / self.dt)

    def _update_levels(self, ids, u):
        if self.ground is None or len(self.ground.levels) < 2 or not self.curriculum:
            return
        walked = np.linalg.norm(self.qpos[ids, :2] - self.spawn_xy[ids], axis=1)
        t = self.episode_length_buf.numpy()[ids] * self.dt
        expected = np.linalg.norm(self.cmd[ids, :2], axis=1) * t
        up = walked > 0.4 * self.ground.tile_m
        down = (walked < 0.4 * expected) & ~up
        top = len(self.ground.levels) - 1
        level = self.level[ids] + up - down
        # envs that master the hardest row go to a random row, as in legged_gym
        level = np.where(level > top, (u * (top + 1)).astype(int), level)
        self.level[ids] = np.clip(level, 0, top)

    def reset_idx(self, ids: np.ndarray, episode_end: bool = True) -> None:
        """Start new episodes; the curriculum moves rows only at real episode ends (a fall or
        the time limit), not when a reset cuts an episode short (new designs, ``reset()``)."""
        ids = np.asarray(ids, dtype=int)
        if len(ids) == 0:
            return
        n = len(ids)
        u = self._draw(ids, 11)
        if episode_end:
            self._update_levels(ids, u[:, 0])
        if self.ground is not None:
            if not self.curriculum:
                self.level[ids] = (u[:, 1] * len(self.ground.levels)).astype(int)
            self.col[ids] = (u[:, 2] * self.ground.columns).astype(int)
            xy = self.ground.tile_centre(self.level[ids], self.col[ids])
            xy = xy + 2.0 * u[:, 3:5] - 1.0
            ground_z = self.ground.height_at(xy)
        else:
            xy, ground_z = np.zeros((n, 2)), np.zeros(n)
        self.batch.reset(ids, stage=mujoco.mjtStage.mjSTAGE_NONE)
        yaw = np.pi * (2.0 * u[:, 5] - 1.0)
        qpos = np.zeros((n, self.qpos.shape[1]))
        qpos[:, :2] = xy
        qpos[:, 2] = ground_z + self.standing_height[ids] + 0.02
        qpos[:, 3], qpos[:, 6] = np.cos(yaw / 2), np.sin(yaw / 2)
        qpos[:, 7:] = self.default_q[ids]
        self.qpos[ids] = qpos
        self.qvel[ids] = 0.0
        self.ctrl[ids] = 0.0
        self.batch.forward(ids)
        self.spawn_xy[ids] = xy
        self.episode_length_buf[ids] = 0
        self._set_commands(ids, u[:, 7:11])
        self.phase[ids] = (gait.TROT_OFFSETS + 2 * np.pi * u[:, 6:7]) % (2 * np.pi)
        self.frequency[ids] = gait.BASE_FREQUENCY_HZ
        self.actions[ids] = 0.0
        self.targets[ids] = self.stance[ids].reshape(n, 1, 12)
        self.q_des[ids] = self.default_q[ids]
        self._warnings[ids] = self.batch.warning[ids][:, _BAD_WARNINGS, 1]

    def reset(self) -> TensorDict:
        self.reset_idx(np.arange(self.num_envs), episode_end=False)
        return self.get_observations()

    # --- stepping --------------------------------------------------------------------

    def _joint_targets(self, a: np.ndarray) -> np.ndarray:
        n = self.num_envs
        self.frequency = np.clip(
            gait.BASE_FREQUENCY_HZ + gait.FREQUENCY_SCALE_HZ * a[:, :4], 0.0, 4.0
        )
        self.phase = gait.advance(self.phase, self.frequency, self.dt)
        lift, self.swing = gait.foot_path(self.phase, self.clearance)
        target = self.stance.copy()
        target[..., 2] += lift
        target += gait.RESIDUAL_SCALE_M * a[:, 4:].reshape(n, 4, 3)
        self.foot_target = target.reshape(n, 12)
        return self.legs.inverse(target).reshape(n, 12)

    def _physics(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Substeps of PD control under the torque-speed envelope; mean torque, speed, power."""
        torque, saturation, speed = self.limits[:, 0], self.limits[:, 1], self.limits[:, 2]
        tau_sum = np.zeros((self.num_envs, 12))
        qd_sum = np.zeros_like(tau_sum)
        power_sum = np.zeros_like(tau_sum)
        failed = np.zeros(self.num_envs, dtype=bool)
        for sub in range(self.substeps):
            q, qd = self.qpos[:, 7:], self.qvel[:, 6:]
            tau = self.kp * (self.q_des - q) - self.kd * qd
            # DC motor envelope (as IsaacLab's DCMotor): less torque the faster it turns
            top = np.clip(saturation * (1.0 - qd / speed), 0.0, torque)
            bottom = np.clip(saturation * (-1.0 - qd / speed), -torque, 0.0)
            tau = np.clip(tau, bottom, top)
            self.ctrl[:] = tau
            if self.control_log is not None:  # the benchmark replays these torques
                self.control_log[self.control_log_at + sub] = tau
            tau_sum += tau
            qd_sum += qd
            power_sum += np.maximum(tau * qd, 0.0)
            try:
                self.batch.step()
            except mujoco.batch.SimulationError as exc:
                failed[exc.ids] = True
        if self.control_log is not None:
            self.control_log_at += self.substeps
        k = 1.0 / self.substeps
        return tau_sum * k, qd_sum * k, power_sum * k, failed

    def step(self, actions: torch.Tensor):
        a = np.asarray(actions.detach().cpu().numpy(), dtype=float).clip(-10.0, 10.0)
        prev_q_des = self.q_des
        self.q_des = self._joint_targets(a)
        tau, qd, power, failed = self._physics()
        self.tau = tau
        self.episode_length_buf += 1

        warnings = self.batch.warning[:, _BAD_WARNINGS, 1]
        diverged = (
            failed
            | (warnings > self._warnings).any(axis=1)
            | ~np.isfinite(self.qpos).all(axis=1)
            | ~np.isfinite(self.qvel).all(axis=1)
        )
        self._warnings = warnings

        state = self._state()
        terms = self._reward_terms(state, tau, prev_q_des)
        reward = rewards.total(terms)
        fell = (
            state["base_contact"]
            | (state["gravity_b"][:, 2] > -0.5)
            | (state["height"] < 0.4 * self.standing_height)
        ) & ~diverged
        time_out = (self.episode_length_buf.numpy() >= self.max_episode_length) | diverged
        done = fell | time_out
        reward = np.where(diverged, 0.0, reward)
        self.signals = self._signals(state, tau, qd, power, diverged)

        self.actions[:, 1] = self.actions[:, 0]
        self.actions[:, 0] = a
        self.targets[:, 1] = self.targets[:, 0]
        self.targets[:, 0] = self.foot_target

        # commands are resampled on average every `resample_s` within an episode
        due = np.flatnonzero(self.episode_length_buf.numpy() >= self.resample_at)
        if len(due):
            self._set_commands(due, self._draw(due, 4))

        self.diverged_total += int(diverged.sum())
        episode_stats = {"fall_rate": fell[done].mean() if done.any() else 0.0}
        reset_ids = np.flatnonzero(done)
        self.reset_idx(reset_ids)
        if len(reset_ids):  # only the reset environments' state changed
            fresh = self._state(reset_ids)
            for key, value in fresh.items():
                state[key][reset_ids] = value
        obs = self.get_observations(state)
        extras = {
            "time_outs": torch.from_numpy(time_out.astype(np.float32)),
            "log": {
                "/vel_error_mps": float(state["vel_error"].mean()),
                "/falls": float(fell.sum()),
                "/diverged": float(diverged.sum()),
                "/terrain_level": float(self.level.mean()),
                **{f"/reward/{k}": float(v.mean()) for k, v in terms.items()},
            },
            "fell": fell,
            "episode": episode_stats,
        }
        return (
            obs,
            torch.from_numpy(reward.astype(np.float32)),
            torch.from_numpy(done.astype(np.float32)),
            extras,
        )

    # --- state, reward, signals, observations ---------------------------------------

    def _state(self, rows=slice(None)) -> dict[str, np.ndarray]:
        """Base velocities, gravity, feet and contacts of the environments ``rows``."""
        qpos, qvel, sensors = self.qpos[rows], self.qvel[rows], self.sensordata[rows]
        quat = qpos[:, 3:7]
        v_b = quat_rotate_inverse(quat, qvel[:, 0:3])
        w_b = qvel[:, 3:6].copy()  # the free joint's angular velocity is in the body frame
        gravity_b = quat_rotate_inverse(quat, np.tile([0.0, 0.0, -1.0], (len(quat), 1)))
        base_ground = self.ground.height_at(qpos[:, :2]) if self.ground else 0.0
        cmd = self.cmd[rows]
        return {
            "v_b": v_b,
            "w_b": w_b,
            "gravity_b": gravity_b,
            "feet": self.xpos[rows][:, self.foot_body],  # (n, 4, 3)
            "foot_contact": sensors[:, self.foot_sensor] > 0,
            "other_contact": sensors[:, self.other_sensor] > 0,
            "base_contact": sensors[:, self.base_sensor] > 0,
            "height": qpos[:, 2] - base_ground,
            "vel_error": np.linalg.norm(cmd[:, :2] - v_b[:, :2], axis=1),
            "yaw_error": np.abs(cmd[:, 2] - w_b[:, 2]),
        }

    def _reward_terms(self, s, tau, prev_q_des) -> dict[str, np.ndarray]:
        return {
            "r_v": rewards.linear_tracking(self.cmd[:, :2], s["v_b"][:, :2]),
            "r_w": rewards.yaw_tracking(self.cmd[:, 2], s["w_b"][:, 2]),
            "r_vstab": rewards.vertical_stability(s["v_b"][:, 2]),
            "r_wstab": rewards.roll_pitch_stability(s["w_b"][:, :2]),
            "r_fm": rewards.foot_clearance(self.swing, s["foot_contact"]),
            "r_bc": rewards.body_contacts(s["other_contact"]),
            "r_ts": rewards.target_smoothness(
                self.foot_target, self.targets[:, 0], self.targets[:, 1]
            ),
            "r_ms": rewards.command_smoothness(self.q_des, prev_q_des),
            "r_tau": rewards.torque_magnitude(tau),
        }

    def _signals(self, s, tau, qd, power, diverged) -> dict[str, np.ndarray]:
        """Per-step signals the objectives read (see ``legforge.plugins.objectives``)."""
        return {
            "vel_error_mps": s["vel_error"],
            "yaw_rate_error_rad_s": s["yaw_error"],
            "joint_torque_nm": tau,
            "joint_speed_rad_s": qd,
            "mech_power_w": power.sum(axis=1),
            "base_speed_mps": np.linalg.norm(s["v_b"][:, :2], axis=1),
            "total_mass_kg": self.total_mass,
            "diverged": diverged,
        }

    def get_observations(self, state: dict | None = None) -> TensorDict:
        s = self._state() if state is None else state
        n = self.num_envs
        feet = s["feet"]
        scan_xy = feet[:, :, None, :2] + SCAN_XY  # (n, 4, 9, 2)
        ground = (
            self.ground.height_at(scan_xy)
            if self.ground is not None
            else np.zeros(scan_xy.shape[:-1])
        )
        scan = (feet[:, :, None, 2] - ground - self.foot_radius).reshape(n, -1)
        obs = np.concatenate(
            [
                self.cmd,
                s["v_b"],
                s["w_b"],
                s["gravity_b"],
                self.qpos[:, 7:] - self.default_q,
                0.05 * self.qvel[:, 6:],
                np.sin(self.phase),
                np.cos(self.phase),
                self.frequency - gait.BASE_FREQUENCY_HZ,
                self.actions.reshape(n, -1),
                s["foot_contact"],
                s["other_contact"],
                np.clip(scan, -1.0, 1.0),
                self.design_unit,
            ],
            axis=1,
        ).astype(np.float32)
        policy = torch.from_numpy(obs)
        return TensorDict({"policy": policy}, batch_size=[n], device=self.device)
