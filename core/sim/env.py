"""``BatchEnv``: many legged-robot simulations, each with its own design, shaped as rsl-rl's
``VecEnv`` (``num_envs``, ``num_actions``, ``get_observations``, ``step``), which it does
not import: rsl-rl lives in ``legforge.learn.ppo``.

Physics runs on a ``Backend`` plugin (``mujoco_batch`` by default); simulation i runs the
model of its own design. The drives (``motors``) run at every physics step, the policy
every 20 ms (its ``substeps``: physics steps of the robot's own timestep). The MDP's parts: the gait
(``gait``), commands (``commands``), spawn points and curriculum (``curriculum``), the
state they read (``state``), reward (``rewards``), terminations (``terminations``),
objective signals (``signals``) and observations (``observations``); this class holds
the per-environment buffers and calls them in order. Everything about the robot comes
from its contract (``legforge.api.Robot``).

Observation groups: ``policy`` holds everything, the privileged terms (contacts,
height scan, design vector) included, as in the paper, since design optimisation
happens in simulation; rsl-rl's ``obs_groups`` maps it to both actor and critic.
"""

from __future__ import annotations

import mujoco
import numpy as np
import torch
from tensordict import TensorDict

from legforge.api import Drive
from legforge.config.environment import EnvironmentConfig
from legforge.sim import gait, motors, observations, rewards, terminations
from legforge.sim.backend import make_backend
from legforge.sim.commands import Commands
from legforge.sim.curriculum import TerrainRows
from legforge.sim.factory import ModelFactory
from legforge.sim.signals import objective_signals
from legforge.sim.state import Addresses, RobotState

COMMAND_STATE = ("cmd", "resample_at", "drawn_at")


class BatchEnv:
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
        fall_demotes: bool = False,
        groups: int = 1,
        episode_s: float = 20.0,
        substeps: int | None = None,
        nthread: int = 0,
        friction_range: tuple[float, float] = (0.5, 1.25),
        friction_bins: int = 8,
        environment=None,
        device: str = "cpu",
        backend=None,
    ):
        self.factory, self.num_envs, self.robot = factory, num_envs, factory.robot
        self.environment = environment if environment is not None else EnvironmentConfig()
        self.ground = factory.ground
        if num_envs % groups:
            raise ValueError(f"{num_envs} environments do not split into {groups} groups")
        self.group_size = num_envs // groups
        self.reseed(seed)
        base = factory.model(factory.nominal)
        substeps = substeps or max(1, round(motors.CONTROL_PERIOD_S / base.opt.timestep))
        self.curriculum, self.substeps, self.device = curriculum, substeps, device
        legs = self.robot.legs
        self.num_actions = 4 * len(legs)  # a frequency offset and a 3-D foot residual per leg
        self.cfg = {"episode_s": episode_s, "substeps": substeps}
        self.frictions = np.linspace(*friction_range, friction_bins)
        self.dt = base.opt.timestep * substeps
        self.max_episode_length = int(round(episode_s / self.dt))
        self.backend = make_backend(backend, base, num_envs, nthread)
        self.qpos, self.qvel, self.ctrl = self.backend.qpos, self.backend.qvel, self.backend.ctrl
        self.xpos, self.sensordata = self.backend.xpos, self.backend.sensordata
        self.at = Addresses.of(base, self.robot)
        self.default_q = np.tile(self.robot.default_joint_pos(), (num_envs, 1))
        self.phase_offsets = gait.phase_offsets(legs)
        n, joints = num_envs, 3 * len(legs)
        self.episode_length_buf = torch.zeros(n, dtype=torch.long)
        self.phase = np.zeros((n, len(legs)))
        self.frequency = np.full((n, len(legs)), gait.BASE_FREQUENCY_HZ)
        self.commands = Commands(commands, n, self.dt)
        self.rows = TerrainRows(self.ground, n, curriculum, fall_demotes)
        self.actions = np.zeros((n, 2, self.num_actions))  # the last two
        self.targets = np.zeros((n, 2, joints))  # foot targets at t-1, t-2
        self.q_des = self.default_q.copy()
        self.spawn_xy = np.zeros((n, 2))
        self.tau = np.zeros((n, joints))
        self.diverged_total = 0
        self.control_log: list | None = None  # each substep's torques, when set (benchmarks)
        self.signals: dict[str, np.ndarray] = {}
        # given: each environment's next design at each of its episode ends, from uniforms
        # (len(ids), D) (naive training: designs change one robot at a time)
        self.redraw_designs = None
        self.set_designs(np.tile(factory.nominal, (n, 1)) if designs is None else designs)

    @property
    def level(self) -> np.ndarray:
        """Each environment's curriculum row ``(num_envs,)``, 0 the easiest."""
        return self.rows.level

    # --- randomness ------------------------------------------------------------------

    def reseed(self, seed: int) -> None:
        """One random stream per environment; environment i of every group gets the same one.

        So each group (one candidate design in an optimisation) meets the same commands,
        spawn points and friction whatever the others do: a rollout does not depend on
        which other simulations share the batch."""
        self.seed = seed
        self.streams = [
            np.random.default_rng([seed, i % self.group_size]) for i in range(self.num_envs)
        ]

    def _draw(self, ids, k: int) -> np.ndarray:
        """``k`` uniform [0, 1) numbers per environment in ``ids``, ``(len(ids), k)``."""
        return np.array([self.streams[i].random(k) for i in ids]).reshape(len(ids), k)

    # --- designs ---------------------------------------------------------------------

    def set_designs(self, designs: np.ndarray) -> None:
        """Give environment i the design ``designs[i]`` (``(num_envs, D)``) and reset all."""
        designs = np.asarray(designs, dtype=float).reshape(self.num_envs, -1)
        self.designs = np.zeros_like(designs)
        self.design_unit = np.zeros_like(designs)
        self.foot_friction = np.zeros(self.num_envs)
        self.models = [None] * self.num_envs
        self._redesign(np.arange(self.num_envs), designs)
        self.reset_idx(np.arange(self.num_envs), episode_end=False)

    def _redesign(self, ids: np.ndarray, designs: np.ndarray) -> None:
        """Environments ``ids`` run ``designs (len(ids), D)``, each at a friction drawn from
        its stream; their per-environment constants are read again (no reset)."""
        unique, inverse = np.unique(designs, axis=0, return_inverse=True)
        unique = [self.factory.check(d) for d in unique]
        draws = self._draw(ids, 1)[:, 0]
        friction = np.minimum((draws * len(self.frictions)).astype(int), len(self.frictions) - 1)
        for k, i in enumerate(ids):
            self.models[i] = self.factory.model(
                unique[int(inverse[k])], float(self.frictions[friction[k]])
            )
        self.backend.set_models(self.models)
        self.designs[ids] = designs
        self.design_unit[ids] = np.stack([self.factory.to_unit(d) for d in designs])
        self.foot_friction[ids] = self.frictions[friction]
        self._read_models(ids)

    def _read_models(self, ids: np.ndarray | None = None):
        """Per-environment constants of ``ids`` (all by default), read from each compiled
        model (never patched)."""
        n, legs = self.num_envs, self.robot.legs
        if ids is None or len(ids) == n:
            ids, models = np.arange(n), self.models
            self.geometry = gait.LegGeometry.from_models(models, legs)
            self.limits = np.stack([self.robot.motor_limits(m) for m in models])
            self.total_mass = np.array([m.body_mass.sum() for m in models])
            self.stance = np.zeros((n, len(legs), 3))
            self.standing_height = np.zeros(n)
        else:
            models = [self.models[i] for i in ids]
            self.geometry.assign(ids, gait.LegGeometry.from_models(models, legs))
            self.limits[ids] = np.stack([self.robot.motor_limits(m) for m in models])
            self.total_mass[ids] = [m.body_mass.sum() for m in models]
        joints = 3 * len(legs)
        kp, kd = zip(*(self.robot.pd_gains(m) for m in models), strict=True)
        if len(ids) == n:
            self.kp, self.kd = motors.per_env(kp, joints), motors.per_env(kd, joints)
        else:  # only the redrawn robots' gains are read again
            self.kp = motors.assign_gains(self.kp, ids, kp, n, joints)
            self.kd = motors.assign_gains(self.kd, ids, kd, n, joints)
        foot = mujoco.mj_name2id(models[0], mujoco.mjtObj.mjOBJ_GEOM, legs[0].foot_geom)
        self.foot_radius = float(models[0].geom_size[foot, 0])
        pose = self.default_q[ids].reshape(len(ids), len(legs), 3)
        geometry = self.geometry.subset(ids)
        self.stance[ids] = geometry.forward(pose)  # (n, legs, 3), relative to the HAA joints
        self.standing_height[ids] = geometry.standing_height(pose, self.foot_radius)
        legs_m = self.geometry.thigh + self.geometry.shank
        self.clearance = self.environment.swing_clearance_share * legs_m

    @property
    def drive(self) -> Drive:
        """The joint drives of every environment's design (gains, limits, joints)."""
        return Drive(self.kp, self.kd, self.limits, self.at.q, self.at.qd)

    # --- resets ----------------------------------------------------------------------

    def reset_idx(self, ids: np.ndarray, episode_end: bool = True, fell=None) -> None:
        """Start new episodes; the curriculum moves rows only at real episode ends (a fall or
        the time limit), not when a reset cuts an episode short (new designs, ``reset()``);
        ``fell``: which of ``ids`` fell."""
        ids = np.asarray(ids, dtype=int)
        if len(ids) == 0:
            return
        n = len(ids)
        u = self._draw(ids, 11)
        steps = self.episode_length_buf.numpy()
        if episode_end and self.rows.moves:
            walked = np.linalg.norm(self.qpos[ids, :2] - self.spawn_xy[ids], axis=1)
            expected = self.rows.commanded_m(ids, self.spawn_xy[ids])
            self.rows.promote(ids, u[:, 0], walked, expected, fell)
        if episode_end and self.redraw_designs is not None:
            self._redesign(ids, self.redraw_designs(self._draw(ids, self.designs.shape[1])))
        yaw = np.pi * (2.0 * u[:, 5] - 1.0)
        feet_b = self.geometry.haa_xy[ids] + self.stance[ids, :, :2]
        xy, ground_z = self.rows.spawn(ids, u[:, 1:5], yaw, feet_b)
        self.backend.reset(ids)
        qpos = np.zeros((n, self.qpos.shape[1]))
        qpos[:, :2] = xy
        qpos[:, 2] = ground_z + self.standing_height[ids] + 0.02
        qpos[:, 3], qpos[:, 6] = np.cos(yaw / 2), np.sin(yaw / 2)
        qpos[:, self.at.q] = self.default_q[ids]
        self.qpos[ids] = qpos
        self.qvel[ids] = 0.0
        self.ctrl[ids] = 0.0
        self.backend.forward(ids)
        if self.xpos is not self.backend.xpos:  # put back from a state: these rows are new
            self.xpos[ids], self.sensordata[ids] = (
                self.backend.xpos[ids],
                self.backend.sensordata[ids],
            )
        self.spawn_xy[ids] = xy
        self.rows.start(ids, xy, yaw)
        self.episode_length_buf[ids] = 0
        self.commands.draw(ids, u[:, 7:11], steps)
        self.phase[ids] = (self.phase_offsets + 2 * np.pi * u[:, 6:7]) % (2 * np.pi)
        self.frequency[ids] = gait.BASE_FREQUENCY_HZ
        self.actions[ids] = 0.0
        self.targets[ids] = self.stance[ids].reshape(n, 1, -1)
        self.q_des[ids] = self.default_q[ids]

    def reset(self) -> TensorDict:
        self.reset_idx(np.arange(self.num_envs), episode_end=False)
        return self.get_observations()

    # --- stepping --------------------------------------------------------------------

    def _joint_targets(self, a: np.ndarray) -> np.ndarray:
        n, legs = self.num_envs, len(self.robot.legs)
        self.frequency = np.clip(
            gait.BASE_FREQUENCY_HZ + self.environment.frequency_scale_hz * a[:, :legs], 0.0, 4.0
        )
        self.phase = gait.advance(self.phase, self.frequency, self.dt)
        lift, self.swing = gait.foot_path(self.phase, self.clearance)
        target = self.stance.copy()
        target[..., 2] += lift
        if self.environment.stride:
            lever = self.geometry.haa_xy + self.stance[..., :2]  # each foot from the base centre
            speed = gait.commanded_foot_velocity(self.commands.cmd, lever)
            target[..., :2] += gait.stride_offset(self.phase, self.frequency, speed)
        if self.environment.follow_ground and self.ground is not None:
            target += gait.follow_ground(
                self.ground,
                self.xpos[:, self.at.feet],
                self.qpos[:, 3:7],
                self.swing,
                self.phase,
                self.geometry.thigh + self.geometry.shank,
                self.environment,
            )
        target += self.environment.residual_scale_m * a[:, legs:].reshape(n, legs, 3)
        self.foot_target = target.reshape(n, -1)
        return self.geometry.inverse(target).reshape(n, -1)

    def step(self, actions: torch.Tensor):
        a = np.asarray(actions.detach().cpu().numpy(), dtype=float).clip(-10.0, 10.0)
        prev_q_des = self.q_des
        self.q_des = self._joint_targets(a)
        tau, qd, power, failed = self.backend.control(
            self.q_des, self.drive, self.substeps, self.control_log
        )
        self.xpos, self.sensordata = self.backend.xpos, self.backend.sensordata  # live again
        self.tau = tau
        self.episode_length_buf += 1
        diverged = failed | self.backend.diverged()

        state = self.robot_state()
        cmd = self.commands.cmd
        terms = rewards.reward_terms(
            cmd,
            state,
            self.swing,
            self.foot_target,
            self.targets,
            self.q_des,
            prev_q_des,
            tau,
            self.environment,
        )
        reward = np.where(diverged, 0.0, rewards.total(terms))
        steps = self.episode_length_buf.numpy()
        fell = terminations.fell(state, self.standing_height, diverged)
        edge = self.ground is not None and self.ground.near_edge(self.qpos[:, :2])
        time_out = terminations.timed_out(steps, self.max_episode_length, diverged, edge)
        done = fell | time_out
        self.signals = objective_signals(
            state, tau, qd, power, self.total_mass, diverged, fell.copy()
        )
        self._advance(a, cmd, steps)
        self.diverged_total += int(diverged.sum())
        obs = self._restart(state, done, fell)
        extras = self._extras(state, terms, time_out, fell, done, diverged)
        return (
            obs,
            torch.from_numpy(reward.astype(np.float32)),
            torch.from_numpy(done.astype(np.float32)),
            extras,
        )

    def _extras(self, state, terms, time_out, fell, done, diverged) -> dict:
        """What the step returns beside the observation: time-outs, the training log's
        figures, the falls and the ended episodes' fall rate."""
        return {
            "time_outs": torch.from_numpy(time_out.astype(np.float32)),
            "log": {
                "/vel_error_mps": float(state.vel_error.mean()),
                "/falls": float(fell.sum()),
                "/diverged": float(diverged.sum()),
                "/terrain_level": float(self.level.mean()),
                **{f"/reward/{k}": float(v.mean()) for k, v in terms.items()},
            },
            "fell": fell,
            "episode": {"fall_rate": fell[done].mean() if done.any() else 0.0},
        }

    def _advance(self, a: np.ndarray, cmd: np.ndarray, steps: np.ndarray) -> None:
        """The action and foot-target histories move on; commands due are redrawn."""
        self.actions[:, 1] = self.actions[:, 0]
        self.actions[:, 0] = a
        self.targets[:, 1] = self.targets[:, 0]
        self.targets[:, 0] = self.foot_target
        self.rows.follow(cmd, self.dt)  # the command this step was taken under
        due = self.commands.due(steps)
        if len(due):
            self.commands.draw(due, self._draw(due, 4), steps)

    def _restart(self, state: RobotState, done: np.ndarray, fell: np.ndarray) -> TensorDict:
        """Reset the environments whose episode ended; the observation after it."""
        reset_ids = np.flatnonzero(done)
        self.reset_idx(reset_ids, fell=fell[reset_ids])
        if len(reset_ids):  # only the reset environments' state changed
            state.assign(reset_ids, self.robot_state(reset_ids))
        return self.get_observations(state)

    # --- checkpoints: everything a resumed training needs to go on bit for bit ----------

    _BUFFERS = ("phase", "frequency", "actions", "targets", "q_des", "spawn_xy", "tau")

    def state_dict(self) -> dict:
        """Physics state rows, designs and frictions, every per-environment buffer, commands,
        curriculum rows, episode clocks and the environments' random streams."""
        buffers = {k: torch.from_numpy(np.array(getattr(self, k))) for k in self._BUFFERS}
        for key in ("swing", "foot_target"):  # set by the first step
            if hasattr(self, key):
                buffers[key] = torch.from_numpy(np.array(getattr(self, key)))
        c, r = self.commands, self.rows
        return {
            "physics": torch.from_numpy(self.backend.get_state()),
            # positions and sensors as the last physics step left them (they lag its state
            # by that step, as MuJoCo computes them before integrating): what the next
            # observation and ground-following target read
            "derived": {
                k: torch.from_numpy(np.array(getattr(self, k))) for k in ("xpos", "sensordata")
            },
            "designs": torch.from_numpy(self.designs.copy()),
            "foot_friction": torch.from_numpy(np.array(self.foot_friction)),
            "episode_length": self.episode_length_buf.clone(),
            "commands": {k: torch.from_numpy(getattr(c, k).copy()) for k in COMMAND_STATE},
            "rows": r.state_dict(),
            "buffers": buffers,
            "diverged_total": self.diverged_total,
            "seed": self.seed,
            "streams": [g.bit_generator.state for g in self.streams],
        }

    def load_state_dict(self, state: dict) -> None:
        """Put every environment back as ``state_dict`` found it (same batch size)."""
        designs = state["designs"].numpy()
        if designs.shape != self.designs.shape:
            raise ValueError(f"state of {designs.shape} designs for {self.designs.shape}")
        frictions = state["foot_friction"].numpy()
        models = [self.factory.model(d, float(f)) for d, f in zip(designs, frictions, strict=True)]
        self.backend.set_models(models)
        self.models, self.designs, self.foot_friction = models, designs.copy(), frictions.copy()
        self.design_unit = np.stack([self.factory.to_unit(d) for d in designs])
        self._read_models()
        self.backend.set_state(state["physics"].numpy())
        if "derived" in state:  # read from copies until the next physics step
            self.xpos = state["derived"]["xpos"].numpy().copy()
            self.sensordata = state["derived"]["sensordata"].numpy().copy()
        else:  # a checkpoint from before they were kept: computed from the state
            self.backend.forward()
        self.backend.sync_warnings()
        self.episode_length_buf[:] = state["episode_length"]
        for key, value in state["commands"].items():
            getattr(self.commands, key)[:] = value.numpy()
        self.rows.load_state_dict(state["rows"])
        for key, value in state["buffers"].items():
            setattr(self, key, value.numpy().copy())
        self.diverged_total = int(state["diverged_total"])
        self.seed = int(state["seed"])
        for stream, saved in zip(self.streams, state["streams"], strict=True):
            stream.bit_generator.state = saved

    def robot_state(self, rows=slice(None)) -> RobotState:
        """The robot state of environments ``rows`` (all by default), as the physics is now."""
        return RobotState.read(self, self.at, self.ground, self.commands.cmd, rows)

    def get_observations(self, state: RobotState | None = None) -> TensorDict:
        s = self.robot_state() if state is None else state
        scans = [observations.height_scan(self.ground, s.feet, self.foot_radius)]
        if self.environment.terrain_scan:
            scans.append(observations.terrain_scan(self.ground, s, self.standing_height))
        obs = observations.observe(
            s,
            self.commands.cmd,
            phase=self.phase,
            frequency=self.frequency,
            actions=self.actions,
            stance_q=self.default_q,
            scans=scans,
            design_unit=self.design_unit,
        )
        return TensorDict(
            {"policy": torch.from_numpy(obs)}, batch_size=[self.num_envs], device=self.device
        )
