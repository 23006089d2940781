"""The contracts a plugin implements: one base class per plugin kind.

A plugin class sets ``name`` (what a user writes after ``type:``), documents
itself in its docstring (the first line is the one-line description that
``legforge plugins`` shows) and may narrow ``Config``, the pydantic model that
validates its section of an experiment file. ``legforge.testing.check_plugin``
checks a class against its contract.
"""

from __future__ import annotations

import abc
import inspect
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

if TYPE_CHECKING:
    import mujoco


class PluginConfig(BaseModel):
    """Base of every plugin's Config: unknown keys are errors."""

    model_config = ConfigDict(extra="forbid")


class Plugin(abc.ABC):
    """Base of every plugin class."""

    name: ClassVar[str]
    Config: ClassVar[type[PluginConfig]] = PluginConfig

    def __init__(self, config: PluginConfig | None = None):
        self.config = config if config is not None else self.Config()

    def __getstate__(self):
        # Section models are built at run time from the registry and cannot be pickled by
        # reference; a pickled plugin (an optimiser's saved state) carries its config as data.
        state = self.__dict__.copy()
        state["config"] = self.config.model_dump(mode="json")
        return state

    def __setstate__(self, state):
        config = {k: v for k, v in state["config"].items() if k != "type"}
        self.__dict__.update({**state, "config": type(self).Config.model_validate(config)})

    @classmethod
    def description(cls) -> str:
        """First line of the class's own docstring (not inherited)."""
        doc = inspect.cleandoc(cls.__dict__.get("__doc__") or "")
        return doc.strip().splitlines()[0] if doc.strip() else ""


# --- robots and their design --------------------------------------------------------


class DesignDefault(BaseModel):
    """A robot's default range for one design parameter."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    nominal: float
    low: float
    high: float


class Robot(Plugin):
    """A legged robot built in code as a ``mujoco.MjSpec``."""

    design_defaults: ClassVar[dict[str, DesignDefault]] = {}
    """Design parameters this robot supports, by design-parameter plugin name."""

    @abc.abstractmethod
    def build_spec(self) -> mujoco.MjSpec:
        """A fresh spec of the robot at its nominal design (no terrain)."""


class DesignParameterConfig(PluginConfig):
    """Bounds and nominal value of one design parameter; defaults come from the robot."""

    low: float | None = Field(None, description="Lower bound (default: the robot's).")
    high: float | None = Field(None, description="Upper bound (default: the robot's).")
    nominal: float | None = Field(
        None, description="Nominal value, the optimiser's start (default: the robot's)."
    )

    @model_validator(mode="after")
    def _nominal_in_bounds(self):
        missing = [k for k in ("low", "high", "nominal") if getattr(self, k) is None]
        if missing:
            raise ValueError(
                f"the robot gives no default {', '.join(missing)} for this parameter; "
                "set low, high and nominal"
            )
        if not self.low < self.high:
            raise ValueError(f"low ({self.low}) must be below high ({self.high})")
        if not self.low <= self.nominal <= self.high:
            raise ValueError(
                f"nominal {self.nominal} is outside the bounds [{self.low}, {self.high}]"
            )
        return self


class DesignParameter(Plugin):
    """An editor that changes a robot's spec, before compilation, for one scalar value."""

    Config: ClassVar[type[PluginConfig]] = DesignParameterConfig
    unit: ClassVar[str] = ""
    """Unit of the value (empty for a dimensionless scale)."""

    @abc.abstractmethod
    def apply(self, spec: mujoco.MjSpec, robot: Robot, value: float) -> None:
        """Edit ``spec`` (built by ``robot``) in place for this parameter at ``value``."""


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
    """Names of the per-step signals the cost reads (see ``legforge.objectives``)."""

    @abc.abstractmethod
    def __call__(self, signals: dict[str, np.ndarray]) -> np.ndarray:
        """Cost per environment, ``(num_envs,)``, from signals shaped ``(steps, num_envs, ...)``."""


class OptimizerConfig(PluginConfig):
    generations: int = Field(30, ge=1, description="Number of generations (ask / tell rounds).")
    population: int = Field(35, ge=1, description="Candidates asked per generation.")


class Optimizer(Plugin):
    """Ask / tell minimiser over a box of design parameters."""

    Config: ClassVar[type[PluginConfig]] = OptimizerConfig

    def __init__(
        self,
        config: PluginConfig | None = None,
        *,
        low: Sequence[float] = (),
        high: Sequence[float] = (),
        nominal: Sequence[float] = (),
        seed: int = 0,
    ):
        super().__init__(config)
        self.low = np.asarray(low, dtype=float)
        self.high = np.asarray(high, dtype=float)
        self.nominal = np.asarray(nominal, dtype=float)
        self.seed = seed

    @abc.abstractmethod
    def ask(self) -> list[np.ndarray]:
        """The next generation's candidates, each ``(dims,)`` within [low, high]."""

    @abc.abstractmethod
    def tell(self, designs: list[np.ndarray], costs: Sequence[float]) -> None:
        """Report the costs of designs returned by the last ``ask``."""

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
        """Release workers; the default holds none."""
