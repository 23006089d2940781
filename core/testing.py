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
        return cls.Config(low=0.8, high=1.2, nominal=1.0)
    return cls.Config()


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


def _check_robot(cls, config, robot):
    problems = []
    bot = cls(config)
    spec = bot.build_spec()
    model = spec.compile()
    if model.nu == 0:
        problems.append("the robot has no actuators")
    pose = np.asarray(bot.default_joint_pos())
    if pose.shape != (model.nu,):
        problems.append(f"default_joint_pos() is {pose.shape}, expected ({model.nu},)")
    for pname, default in cls.design_defaults.items():
        if not default.low <= default.nominal <= default.high:
            problems.append(f"design default {pname}: nominal outside [low, high]")
    return problems


def _check_design_parameter(cls, config, robot):
    if robot is None:
        from legforge.plugins.robots.robots import CustomQuadruped

        robot = CustomQuadruped()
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
    rng = np.random.default_rng(seed)
    return {
        "vel_error_mps": np.abs(rng.normal(size=(steps, envs))),
        "yaw_rate_error_rad_s": np.abs(rng.normal(size=(steps, envs))),
        "joint_torque_nm": rng.normal(size=(steps, envs, joints)) * 20,
        "joint_speed_rad_s": rng.normal(size=(steps, envs, joints)) * 3,
        "base_speed_mps": np.abs(rng.normal(size=(steps, envs))),
        "total_mass_kg": np.full(envs, 50.0),
    }


def _check_objective(cls, config, robot):
    signals = _signals()
    unknown = set(cls.signals) - set(signals)
    if unknown:
        return [f"signals names unknown signals: {sorted(unknown)}"]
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
    if list(out) != [2, 4, 6, 8, 10]:
        problems.append(f"map([1, 2, 3, 4, 5]) after start(x -> 2x) gave {out}")
    if arrived != {i: 2 * (i + 1) for i in range(5)}:
        problems.append(f"on_result saw {arrived}, not each (index, result) once")
    if not (isinstance(executor.workers, int) and executor.workers >= 1):
        problems.append(f"workers is {executor.workers!r}, not a positive int")
    return problems


CHECKS = {
    "robots": _check_robot,
    "design_parameters": _check_design_parameter,
    "terrains": _check_terrain,
    "objectives": _check_objective,
    "optimizers": _check_optimizer,
    "executors": _check_executor,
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
