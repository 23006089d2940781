"""Contract checks a plugin author runs on their own plugin classes.

    from legforge.testing import check_plugin
    check_plugin(MyTerrain)          # raises AssertionError listing every problem

legforge's own suite runs the same checks over every registered plugin.
"""

from __future__ import annotations

import functools
import inspect
import operator
import os
import re
import signal

import numpy as np

from legforge import api

NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_\-]*$")


class _Scaler:
    """A picklable setup whose task multiplies by a factor chosen at setup (held by workers)."""

    def __init__(self, factor: int):
        self.factor = factor

    def __call__(self, threads: int):
        return functools.partial(operator.mul, self.factor)


def _kind_of(cls) -> str:
    from legforge.api.registry import KINDS

    for kind, (_, base, _) in KINDS.items():
        if isinstance(cls, type) and issubclass(cls, base):
            return kind
    raise AssertionError(f"{cls!r} derives from none of the legforge.api plugin bases")


def _config_problems(cls) -> list[str]:
    problems = []
    config = getattr(cls, "Config", None)
    if not (isinstance(config, type) and issubclass(config, api.PluginConfig)):
        return [f"{cls.__name__}.Config must subclass legforge.api.PluginConfig"]
    if config.model_config.get("extra") != "forbid":
        problems.append(f"{cls.__name__}.Config must forbid unknown keys (extra='forbid')")
    if "type" in config.model_fields:
        problems.append(f"{cls.__name__}.Config must not define 'type' (legforge adds it)")
    for fname, field in config.model_fields.items():
        if not field.description:
            problems.append(f"{cls.__name__}.Config.{fname} has no description")
    return problems


def _default_config(cls):
    if issubclass(cls, api.DesignParameter):
        return cls.Config(**{"low": 0.8, "high": 1.2, "nominal": 1.0, **cls.example_config})
    if issubclass(cls, api.Constraint):  # a constraint has no default bounds
        return cls.Config(min=-1e9, max=1e9, **cls.example_config)
    return cls.Config(**cls.example_config)


def check_plugin(cls, robot: api.Robot | None = None) -> None:
    """Check ``cls`` against the contract of its kind; raise AssertionError with all problems.

    ``robot`` is the robot a design parameter is tried on (default: custom_quadruped).
    """
    kind = _kind_of(cls)
    problems: list[str] = []
    name = getattr(cls, "name", None)
    if not isinstance(name, str) or not NAME_RE.match(name):
        problems.append(f"{cls.__name__}.name must be an identifier-like string, got {name!r}")
    if not cls.description():
        problems.append(f"{cls.__name__} needs a docstring: its first line is its description")
    if inspect.isabstract(cls):
        missing = ", ".join(sorted(cls.__abstractmethods__))
        problems.append(f"{cls.__name__} leaves abstract methods unimplemented: {missing}")
    problems += _config_problems(cls)
    if not problems:
        try:
            config = _default_config(cls)
        except Exception as exc:  # noqa: BLE001 - reported as a contract failure
            problems.append(f"{cls.__name__}.Config() must validate with its defaults: {exc}")
        else:
            problems += CHECKS[kind](cls, config, robot)
    if problems:
        raise AssertionError(f"plugin {name!r} ({kind}):\n- " + "\n- ".join(problems))


def _default_robot(robot):
    if robot is not None:
        return robot
    from legforge.api.registry import get_registry

    try:
        return get_registry().get("robots", "custom_quadruped").cls()
    except api.PluginError:
        raise AssertionError(
            "give check_plugin a robot to try this plugin on (custom_quadruped is not installed)"
        ) from None


def _check_robot(cls, config, robot):
    """The robot contract (``legforge.api.robot``), then a few control steps of the env."""
    bot = cls(config)
    model = bot.build_spec().compile()
    if not bot.legs:
        return ["the robot declares no legs (Robot.legs)"]
    problems = _missing_names(bot, model)
    if problems:
        return problems
    problems = _drive_problems(bot, model)
    for pname, default in cls.design_defaults.items():
        if not default.low <= default.nominal <= default.high:
            problems.append(f"design default {pname}: nominal outside [low, high]")
    return problems or _step_robot(bot)


def _missing_names(bot, model) -> list[str]:
    """The joints, bodies and geoms the robot names that its model lacks."""
    import mujoco

    problems = []
    for leg in bot.legs:
        names = (
            [(mujoco.mjtObj.mjOBJ_JOINT, j) for j in leg.joints]
            + [
                (mujoco.mjtObj.mjOBJ_BODY, b)
                for b in (leg.thigh_body, leg.shank_body, leg.foot_body)
            ]
            + [(mujoco.mjtObj.mjOBJ_GEOM, leg.foot_geom)]
        )
        for obj, name in names:
            if mujoco.mj_name2id(model, obj, name) < 0:
                problems.append(f"leg {leg.name}: no {obj.name[6:].lower()} named {name!r}")
    for body in [bot.base_body, *bot.contact_bodies()]:
        if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body) < 0:
            problems.append(f"no body named {body!r} (base_body or contact_bodies())")
    return problems


def _drive_problems(bot, model) -> list[str]:
    """Motors, joint order, stance, limits and gains against the contract."""
    problems = []
    joints = [model.joint(j).id for j in bot.joint_names]
    if model.nu != len(joints) or list(model.actuator_trnid[:, 0]) != joints:
        problems.append("one motor actuator per leg joint is needed, in the order of Robot.legs")
    adr = [int(model.jnt_qposadr[j]) for j in joints]
    if adr != list(range(adr[0], adr[0] + len(adr))):
        problems.append("the legs' joints must follow each other in qpos, in leg order")
    pose = np.asarray(bot.default_joint_pos())
    if pose.shape != (len(joints),):
        problems.append(f"default_joint_pos() is {pose.shape}, expected ({len(joints)},)")
    limits = np.asarray(bot.motor_limits(model))
    if limits.shape != (3, len(joints)) or not np.all(limits > 0):
        problems.append(f"motor_limits() must be positive (3, {len(joints)}), got {limits.shape}")
    for gain in bot.pd_gains(model):
        if np.shape(gain) not in ((), (len(joints),)):
            problems.append(f"pd_gains() gives a gain of shape {np.shape(gain)}")
    return problems


def _step_robot(bot) -> list[str]:
    """A few control steps of the environment with the robot at its nominal design."""
    import torch

    from legforge.config.schema import CommandRanges
    from legforge.sim.env import BatchEnv
    from legforge.sim.factory import ModelFactory

    try:
        env = BatchEnv(ModelFactory(bot, [], ground=None), 4, commands=CommandRanges())
        for _ in range(10):
            obs, reward, _, _ = env.step(torch.zeros(4, env.num_actions))
    except Exception as exc:  # noqa: BLE001 - reported as a contract failure
        return [f"the environment fails with this robot: {type(exc).__name__}: {exc}"]
    if env.diverged_total or not torch.isfinite(obs["policy"]).all():
        return ["10 control steps at the stance diverged or gave non-finite observations"]
    return []


def _check_design_parameter(cls, config, robot):
    robot = _default_robot(robot)
    param = cls(config)
    nominal = robot.build_spec().compile()
    spec = robot.build_spec()
    param.apply(spec, robot, config.high)
    edited = spec.compile()
    same = all(
        np.array_equal(getattr(nominal, f), getattr(edited, f))
        for f in (
            "body_mass",
            "body_pos",
            "geom_size",
            "actuator_gear",
            "actuator_ctrlrange",
            "actuator_user",
            "dof_armature",
            "body_inertia",
            "geom_pos",
        )
    )
    return [f"apply(value={config.high}) changed nothing in {robot.name}'s model"] if same else []


def _check_terrain(cls, config, robot):
    problems = []
    terrain = cls(config)
    reliefs = []
    for difficulty in (0.0, 0.5, 1.0):
        h = np.asarray(terrain.heights(difficulty, (40, 30), 0.1, np.random.default_rng(0)))
        if h.shape != (40, 30) or not np.all(np.isfinite(h)):
            problems.append(f"heights() must return finite (40, 30), got {h.shape}")
            return problems
        reliefs.append(float(np.ptp(h)))
    if any(b < a - 1e-12 for a, b in zip(reliefs, reliefs[1:], strict=False)):
        problems.append(f"relief must not fall with difficulty: {reliefs}")
    return problems


def _signals(steps=7, envs=3, joints=12, seed=0):
    """Random signals of every name in the vocabulary, with its shape."""
    from legforge.api.signals import SIGNALS

    rng = np.random.default_rng(seed)
    shapes = {
        "(steps, envs)": (steps, envs),
        "(steps, envs, joints)": (steps, envs, joints),
        "(envs,)": (envs,),
    }
    out = {name: np.abs(rng.normal(size=shapes[s.shape])) for name, s in SIGNALS.items()}
    out["joint_torque_nm"] = rng.normal(size=(steps, envs, joints)) * 20
    out["joint_speed_rad_s"] = rng.normal(size=(steps, envs, joints)) * 3
    out["total_mass_kg"] = np.full(envs, 50.0)
    return out


def _check_objective(cls, config, robot):
    signals = _signals()
    unknown = set(cls.signals) - set(signals)
    if unknown:
        return [
            f"signals names unknown signals: {sorted(unknown)} (legforge.api.signals.SIGNALS "
            f"has {', '.join(signals)})"
        ]
    cost = np.asarray(cls(config)({k: signals[k] for k in cls.signals}))
    if cost.shape != (3,) or not np.all(np.isfinite(cost)):
        return [f"the cost must be finite (num_envs,) = (3,), got {cost.shape}"]
    return []


def _check_optimizer(cls, config, robot):
    low, high, nominal = np.array([0.6, 0.6]), np.array([1.4, 1.4]), np.array([1.0, 1.0])
    opt = cls(config, low=low, high=high, nominal=nominal, seed=0)
    problems = []
    for _ in range(2):
        designs = opt.ask()
        if not designs:
            break
        for d in designs:
            if np.shape(d) != (2,) or np.any(d < low - 1e-9) or np.any(d > high + 1e-9):
                problems.append(f"ask() returned {d}, outside the box or of the wrong shape")
        opt.tell(designs, [float(np.sum((d - 0.8) ** 2)) for d in designs])
    best = opt.recommend()
    if np.shape(best) != (2,) or np.any(best < low - 1e-9) or np.any(best > high + 1e-9):
        problems.append(f"recommend() returned {best}, outside the box")
    return problems


def _check_executor(cls, config, robot):
    executor = cls(config)
    arrived = {}
    try:
        executor.start(_Scaler(2))
        out = executor.map([1, 2, 3, 4, 5], lambda i, r: arrived.setdefault(i, r))
    finally:
        executor.close()
    problems = []
    try:
        executor.close()  # a run closes its search's workers early, then again at its end
    except Exception as exc:  # noqa: BLE001 - a contract check reports what it finds
        problems.append(f"a second close() raised {exc!r}")
    if list(out) != [2, 4, 6, 8, 10]:
        problems.append(f"map([1, 2, 3, 4, 5]) after start(x -> 2x) gave {out}")
    if arrived != {i: 2 * (i + 1) for i in range(5)}:
        problems.append(f"on_result saw {arrived}, not each (index, result) once")
    if not (isinstance(executor.workers, int) and executor.workers >= 1):
        problems.append(f"workers is {executor.workers!r}, not a positive int")
    return problems


def _check_trainer(cls, config, robot):
    """Options that do not shadow the common training keys, and one tiny iteration."""
    import tempfile

    from legforge.config.schema import TrainingConfig, experiment_model
    from legforge.learn.training import TrainingRun

    clash = sorted(set(cls.Config.model_fields) & set(TrainingConfig.model_fields))
    if clash:
        return [f"Config redefines common training keys: {', '.join(clash)}"]
    robot = _default_robot(robot)
    exp = experiment_model().model_validate(
        {
            "robot": {"type": robot.name, "design": [{"type": n} for n in robot.design_defaults]},
            "terrain": {"type": "flat"},
            "objective": {"type": "C_v"},
            "training": {
                "type": cls.name,
                "iterations": 1,
                "num_envs": 8,
                "steps_per_env": 4,
                "num_mini_batches": 1,
                "num_learning_epochs": 1,
                "hidden_dims": [8],
            },
        }
    )
    with tempfile.TemporaryDirectory() as tmp:
        run = TrainingRun(exp, tmp)
        stats = run.step()
    if stats.samples <= 0 or not np.isfinite(stats.mean_reward):
        return [f"one iteration gave {stats.samples} samples, mean reward {stats.mean_reward}"]
    return _check_adapt(run, exp)


def _check_adapt(run, exp) -> list[str]:
    """The algorithm's ``adapt`` on its own policy: one list of ``Stats`` per learner."""
    from legforge.api import Stats
    from legforge.learn.adaptation import Adapter

    tiny = {"num_envs": 8, "steps_per_env": 4, "updates": 1}
    adaptation = exp.adaptation.model_copy(update=tiny)
    adapter = Adapter(run.factory, exp.training, adaptation, exp.evaluation.commands)
    weights = run.learner.state()
    try:
        adapted, stats = adapter.adapt(weights, run.factory.nominal, algorithm=run.algorithm)
    except (TypeError, IndexError) as exc:
        return [f"adapt(ctx) must return a list of Stats per learner ({exc})"]
    if not all(isinstance(s, Stats) and np.isfinite(s.mean_reward) for s in stats):
        return [f"adapt(ctx) gave {stats!r}, not a list of Stats with finite rewards per learner"]
    if set(adapted["actor"]) != set(weights["actor"]):
        return ["adapt(ctx) changed which tensors the actor has"]
    return []


def _check_constraint(cls, config, robot):
    """A finite value at the robot's nominal design, and the margin its bounds imply."""
    from legforge.sim.builders import robot_dims
    from legforge.sim.constraints import build
    from legforge.sim.factory import ModelFactory

    bot = _default_robot(robot)
    _, dims = robot_dims(bot.name)
    built = build(ModelFactory(bot, dims, ground=None), [d.nominal for d in dims])
    constraint = cls(config)
    value = float(constraint.value(built))
    if not np.isfinite(value):
        return [f"value() at the nominal design must be finite, got {value}"]
    tight = cls(cls.Config(max=value - 1.0))
    if abs(tight.margin(built) + 1.0) > 1e-9 or constraint.name not in constraint.label:
        return ["margin() must be max - value for a max bound (keep Constraint.margin)"]
    return []


def _check_backend(cls, config, robot):
    """Every array, state row and reset as plain MuJoCo's ``mj_step`` gives them, to the
    bit, for simulations on two different designs under random torques."""
    import mujoco

    from legforge.sim.builders import robot_dims
    from legforge.sim.factory import ModelFactory

    bot = _default_robot(robot)
    _, dims = robot_dims(bot.name)
    factory = ModelFactory(bot, dims, ground=None)
    models = [factory.model(factory.nominal), factory.model([d.high for d in dims])]
    backend = cls(config)
    backend.start(models[0], 2)
    backend.set_models(models)
    backend.reset(np.arange(2))
    reference = [mujoco.MjData(m) for m in models]
    rng = np.random.default_rng(0)
    for i, (m, d) in enumerate(zip(models, reference, strict=True)):
        d.qpos[2] += 0.05 * (i + 1)  # dropped from two heights
        backend.qpos[i] = d.qpos
        mujoco.mj_forward(m, d)
    backend.forward()
    for _ in range(30):
        ctrl = rng.uniform(-1, 1, (2, models[0].nu))
        backend.ctrl[:] = ctrl
        if backend.step().any():
            return ["step() reported a failure on a plain drop"]
        for i, (m, d) in enumerate(zip(models, reference, strict=True)):
            d.ctrl[:] = ctrl[i]
            mujoco.mj_step(m, d)
    problems = []
    for name in ("qpos", "qvel", "xpos", "sensordata"):
        got, want = getattr(backend, name), np.stack([getattr(d, name) for d in reference])
        if got.shape != want.shape or not np.array_equal(got, want):
            problems.append(f"{name} after 30 steps differs from mujoco.mj_step's")
    state = backend.get_state()
    backend.step()
    backend.set_state(state)
    if not np.array_equal(backend.get_state(), state) or backend.diverged().any():
        problems.append("set_state(get_state()) does not restore the simulations")
    problems += _check_control(backend, bot, models, reference)
    backend.reset(np.array([1]))
    if not np.array_equal(backend.qpos[1], models[1].qpos0):
        problems.append("reset(ids) does not put a simulation at its model's defaults")
    return problems


def _check_control(backend, bot, models, reference) -> list[str]:
    """One control step of ``backend.control`` against the drive law over ``mj_step``,
    to the bit: the state after it and the step's mean torques."""
    import mujoco

    from legforge.api import Drive

    first = mujoco.mj_name2id(models[0], mujoco.mjtObj.mjOBJ_JOINT, bot.joint_names[0])
    q0, d0, joints = models[0].jnt_qposadr[first], models[0].jnt_dofadr[first], models[0].nu
    kp, kd = bot.pd_gains(models[0])
    limits = np.stack([bot.motor_limits(m) for m in models])
    drive = Drive(kp, kd, limits, slice(q0, q0 + joints), slice(d0, d0 + joints))
    q_des = np.tile(bot.default_joint_pos(), (2, 1)) + 0.3
    backend.set_state(_states(models, reference))
    step = backend.control(q_des, drive, 4)
    tau_sum = np.zeros_like(q_des)
    for _ in range(4):
        q = np.stack([d.qpos[drive.q] for d in reference])
        qd = np.stack([d.qvel[drive.qd] for d in reference])
        tau = drive.torque(q_des, q, qd)
        tau_sum += tau
        for m, d, row in zip(models, reference, tau, strict=True):
            d.ctrl[:] = row
            mujoco.mj_step(m, d)
    want = np.stack([d.qpos for d in reference])
    if not (np.array_equal(backend.qpos, want) and np.array_equal(step.tau, tau_sum / 4)):
        return ["control() does not step as the Drive law over mujoco.mj_step does"]
    return []


def _states(models, datas) -> np.ndarray:
    """Each simulation's ``mjSTATE_INTEGRATION`` row."""
    import mujoco

    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    rows = [np.empty(mujoco.mj_stateSize(m, kind)) for m in models]
    for m, d, row in zip(models, datas, rows, strict=True):
        mujoco.mj_getState(m, d, row, kind)
    return np.stack(rows)


CHECKS = {
    "robots": _check_robot,
    "design_parameters": _check_design_parameter,
    "terrains": _check_terrain,
    "objectives": _check_objective,
    "optimizers": _check_optimizer,
    "executors": _check_executor,
    "trainers": _check_trainer,
    "constraints": _check_constraint,
    "backends": _check_backend,
}


class KillWorker:
    """Fault injection for executors: a setup whose worker SIGKILLs itself.

    Wraps another setup. Tasks are numbered in the order they start, across all workers
    (by files claimed in the folder ``marks``); tasks ``first`` to ``first + times - 1``
    run to the end and then kill their worker before it can answer, so their work is lost
    and the executor must replace the worker and run the task again (as a new number).
    """

    def __init__(self, inner, marks: str | os.PathLike, times: int = 1, first: int = 0):
        self.inner, self.marks, self.times, self.first = inner, str(marks), times, first

    def _claim(self) -> int:
        j = 0
        while True:
            try:
                os.close(os.open(os.path.join(self.marks, f"task-{j}"), os.O_CREAT | os.O_EXCL))
                return j
            except FileExistsError:
                j += 1

    def __call__(self, threads: int):
        task = self.inner(threads)

        def run(item):
            j = self._claim()
            result = task(item)
            if self.first <= j < self.first + self.times:
                os.kill(os.getpid(), signal.SIGKILL)
            return result

        return run
