"""The contracts of the plugin kinds other than robots (``legforge.api.robot``).

A plugin class sets ``name`` (what a user writes after ``type:``), documents
itself in its docstring (the first line is the one-line description that
``legforge plugins`` shows) and may narrow ``Config``, the pydantic model that
validates its section of an experiment file. ``legforge.testing.check_plugin``
checks a class against its contract.
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Sequence
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import Field

from legforge.api.drive import ControlStep, Drive, control_substeps
from legforge.api.learning import AdaptationContext, Stats, TrainingContext
from legforge.api.plugin import Plugin, PluginConfig

# --- terrains ---------------------------------------------------------------------------


class TerrainConfig(PluginConfig):
    """Difficulty of a terrain: a preset, or a number in [0, 1]."""

    preset: Literal["easy", "mid", "hard"] | None = Field(
        None, description="Named difficulty: easy, mid or hard (overrides difficulty)."
    )
    difficulty: float = Field(
        0.5, ge=0.0, le=1.0, description="Continuous difficulty in [0, 1] (0 = easiest)."
    )


class Terrain(Plugin):
    """A heightfield generator with a continuous difficulty and named presets."""

    Config: ClassVar[type[PluginConfig]] = TerrainConfig
    presets: ClassVar[dict[str, float]] = {"easy": 0.2, "mid": 0.5, "hard": 0.9}
    """Preset name -> difficulty."""
    has_relief: ClassVar[bool] = True
    """False for a terrain that is flat at every difficulty: a training only on such
    terrains has no curriculum (its rows would all be the same)."""

    @property
    def difficulty(self) -> float:
        preset = getattr(self.config, "preset", None)
        return self.presets[preset] if preset else getattr(self.config, "difficulty", 0.0)

    @abc.abstractmethod
    def heights(
        self, difficulty: float, shape: tuple[int, int], cell_m: float, rng: np.random.Generator
    ) -> np.ndarray:
        """Terrain heights in metres, ``shape`` (rows, cols), at ``cell_m`` spacing."""


# --- objectives, optimizers, executors ----------------------------------------------


class Objective(Plugin):
    """A cost computed from the per-step signals of a rollout (lower is better)."""

    signals: ClassVar[tuple[str, ...]] = ()
    """Names of the per-step signals the cost reads, from ``legforge.api.signals.SIGNALS``."""

    @abc.abstractmethod
    def __call__(self, signals: dict[str, np.ndarray]) -> np.ndarray:
        """Cost per environment, ``(num_envs,)``, from signals shaped ``(steps, num_envs, ...)``."""


class OptimizerConfig(PluginConfig):
    generations: int = Field(30, ge=1, description="Number of generations (ask / tell rounds).")
    population: int = Field(35, ge=1, description="Candidates asked per generation.")


class Optimizer(Plugin):
    """Ask / tell minimiser over a box of design parameters, some of them catalogues.

    ``choices[i]`` is None for a continuous parameter, else its allowed values (sorted);
    ``ask`` proposes only those for it. With ``multi_objective`` a ``tell`` may carry a
    vector of costs per design (several objectives; lower is better in each).

    ``violation(design)`` (None without constraints) is 0 for a design that meets the
    experiment's constraints and grows with how far it breaks them; it reads the compiled
    model only, so an optimiser may call it often to keep its proposals feasible (resample,
    repair). A proposal that is still infeasible is not simulated: legforge tells it back
    with ``INFEASIBLE_COST * (1 + violation)``. ``violation`` is not pickled with the
    optimiser.

    ``restarts`` lists where the optimiser began its search again, one
    ``{"generation": g, "why": [...]}`` each (``g`` the first generation of the new search);
    legforge keeps it in the run's summary.json and says it after the run.
    """

    Config: ClassVar[type[PluginConfig]] = OptimizerConfig
    multi_objective: ClassVar[bool] = False
    """True when ``tell`` accepts several costs per design."""

    def __init__(
        self,
        config: PluginConfig | None = None,
        *,
        low: Sequence[float] = (),
        high: Sequence[float] = (),
        nominal: Sequence[float] = (),
        seed: int = 0,
        choices: Sequence[Sequence[float] | None] | None = None,
        violation: Callable[[np.ndarray], float] | None = None,
    ):
        super().__init__(config)
        self.violation = violation
        self.low = np.asarray(low, dtype=float)
        self.high = np.asarray(high, dtype=float)
        self.nominal = np.asarray(nominal, dtype=float)
        self.seed = seed
        self.choices = list(choices) if choices is not None else [None] * len(self.low)
        self.restarts: list[dict] = []

    def __getstate__(self) -> dict:
        state = super().__getstate__()
        state["violation"] = None  # a closure over compiled models: rebuilt by the caller
        return state

    @abc.abstractmethod
    def ask(self) -> list[np.ndarray]:
        """The next generation's candidates, each ``(dims,)`` within [low, high]."""

    @abc.abstractmethod
    def tell(self, designs: list[np.ndarray], costs: Sequence[float | Sequence[float]]) -> None:
        """Report the costs of designs returned by the last ``ask`` (a vector each when
        several objectives are optimised)."""

    @abc.abstractmethod
    def recommend(self) -> np.ndarray:
        """The best design so far, ``(dims,)``."""


class Executor(Plugin):
    """Where a batch of independent design evaluations runs.

    ``start(setup)`` prepares the workers: each calls ``setup(threads)`` once (``threads``:
    the CPU threads it may use, 0 for the library defaults) and keeps the task function it
    returns, with whatever it loaded, between tasks. ``map(items)`` runs
    ``[task(item) for item in items]`` and returns the results in order; ``on_result(i,
    result)`` is called in the calling process as each one arrives, so that a caller can
    record it before the rest are done. A ``UserError`` raised by a task reaches the
    caller as it is.
    """

    @property
    def workers(self) -> int:
        """How many tasks run at once (a caller splits its work into this many tasks)."""
        return 1

    @abc.abstractmethod
    def start(self, setup: Callable[[int], Callable[[Any], Any]]) -> None:
        """Start the workers; each builds its task function with ``setup(threads)``."""

    @abc.abstractmethod
    def map(
        self, items: Sequence[Any], on_result: Callable[[int, Any], None] | None = None
    ) -> list[Any]:
        """``[task(item) for item in items]``, in order, wherever the executor runs them."""

    def close(self) -> None:
        """Release workers; the default holds none. A second call does nothing."""


DEFAULT_BACKEND = "mujoco_batch"
"""The backend of an experiment that names none (and of every run made before backends
were plugins)."""


class Backend(Plugin):
    """The physics engine under the environments: many simulations stepped together.

    ``start(model, num_envs, nthread)`` builds ``num_envs`` simulations of ``model``;
    ``set_models(models)`` then gives simulation i its own compiled model (one design
    each, all of one topology). Between calls the environment reads and writes the
    ``(num_envs, ...)`` arrays ``qpos``, ``qvel`` and ``ctrl`` in place; ``xpos`` and
    ``sensordata`` are outputs, current after every ``reset``/``forward``/``step``. States
    are MuJoCo's ``mjSTATE_INTEGRATION`` rows, so a checkpoint moves between backends.
    Each backend must step as ``mujoco.mj_step`` does (``legforge.testing.check_plugin``
    compares it, to the bit, with plain MuJoCo).

    The environment moves the robots one control step at a time with ``control(q_des,
    drive, substeps)``: the joint drives' PD and motor law (``legforge.api.Drive``) at
    every physics step. The default runs it in Python over ``step``; a GPU backend runs the
    whole control step in its kernels.
    """

    num_envs: int
    qpos: np.ndarray
    qvel: np.ndarray
    ctrl: np.ndarray
    xpos: np.ndarray
    sensordata: np.ndarray

    @abc.abstractmethod
    def start(self, model, num_envs: int, nthread: int = 0) -> None:
        """``num_envs`` simulations of ``model`` at its defaults (``nthread``: CPU threads,
        0 for the engine's default)."""

    @abc.abstractmethod
    def set_models(self, models: Sequence) -> None:
        """Simulation i runs ``models[i]``."""

    @abc.abstractmethod
    def reset(self, ids: np.ndarray) -> None:
        """Simulations ``ids`` back to their model's defaults (no forward pass)."""

    @abc.abstractmethod
    def forward(self, ids: np.ndarray | None = None) -> None:
        """``mj_forward`` of simulations ``ids`` (all by default) at their current state."""

    @abc.abstractmethod
    def step(self) -> np.ndarray:
        """One ``mj_step`` of every simulation under ``ctrl``; the mask ``(num_envs,)`` of
        those the engine could not step."""

    @abc.abstractmethod
    def diverged(self) -> np.ndarray:
        """Simulations that raised a bad-state warning (qpos, qvel, qacc) since the last
        call or hold a non-finite state, ``(num_envs,)``."""

    @abc.abstractmethod
    def sync_warnings(self) -> None:
        """Take the warning counts as they are now as the baseline (after ``set_state``)."""

    @abc.abstractmethod
    def get_state(self) -> np.ndarray:
        """Every simulation's ``mjSTATE_INTEGRATION`` row, ``(num_envs, nstate)`` (a copy)."""

    @abc.abstractmethod
    def set_state(self, state: np.ndarray) -> None:
        """Put every simulation at its row of ``state`` (as ``get_state`` gave it)."""

    def control(self, q_des: np.ndarray, drive: Drive, substeps: int, log=None) -> ControlStep:
        """``substeps`` physics steps with the torques of ``drive`` towards joint targets
        ``q_des (num_envs, joints)`` recomputed before each; the step's means. ``log`` (a
        list, benchmarks) receives each physics step's torques."""
        return control_substeps(self, q_des, drive, substeps, log)

    def rollout(self, steps: int, control: np.ndarray) -> None:
        """``steps`` steps under ``control (num_envs, steps, nu)`` (benchmarks: the raw
        physics rate); the default steps one at a time."""
        for k in range(steps):
            self.ctrl[:] = control[:, k]
            self.step()


class TrainingAlgorithm(Plugin):
    """How a policy is trained over the design space, and how it is adapted to one design.

    legforge builds the training (a ``TrainingContext``, ``legforge.api.learning``): the
    experiment ``exp``, the batched environments ``env`` over the training terrains (every
    robot at the nominal design), the ``learner`` on them, the run's random stream ``rng``,
    ``sample_designs(n)``, ``designs_at(u)`` and ``adapt(...)``. It calls ``start(run)`` once
    before the first iteration of a new run, ``resumed(run)`` after a checkpoint of an older
    legforge was restored (today's checkpoints hold every environment's state, so a resume
    goes on without it), then ``iteration(run)`` until the budget is spent, and checkpoints
    the learner and the random streams. The algorithm's options are its ``Config``, written
    beside the common training keys (``training: {type: NAME, iterations: ..., OPTION: ...}``).

    Wherever a policy it trained is adapted to a design (an optimisation's scoring,
    ``evaluate --adapt``, ``compare``, ``export``, ``verify``), legforge calls its
    ``adapt(ctx)`` (an ``AdaptationContext``): today's PPO updates unless it says otherwise.
    """

    cuts_episodes: ClassVar[bool] = False
    """True when iterations reset robots before their episodes end (meta-learning tasks do):
    the terrain curriculum, which moves robots at episode ends, then draws rows at random."""

    def start(self, run: TrainingContext) -> None:  # noqa: B027 - optional hook
        """Prepare a new run (draw the first designs, ...); the default does nothing."""

    def resumed(self, run: TrainingContext) -> None:  # noqa: B027 - optional hook
        """Carry on after a checkpoint was restored; the default does nothing."""

    def state_dict(self) -> dict:
        """What the algorithm has learned besides the weights (tensors, arrays, numbers),
        saved in every checkpoint so that a resume goes on as if never stopped; the
        default: nothing."""
        return {}

    def load_state_dict(self, state: dict) -> None:  # noqa: B027 - optional hook
        """Take back what ``state_dict`` saved (``{}`` from a checkpoint that holds none)."""

    @abc.abstractmethod
    def iteration(self, run: TrainingContext) -> Stats:
        """One iteration (rollouts and updates); returns what it measured."""

    def adapt(self, ctx: AdaptationContext) -> list[list[Stats]]:
        """Adapt every candidate's learner to its design (``ctx.learners``, each from the
        policy's weights); ``Stats`` per learner per update. The default: ``ctx.updates``
        PPO updates of what ``adaptation.parameters`` names."""
        return ctx.ppo()
