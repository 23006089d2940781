"""Built-in optimizers on ask / tell: CMA-ES, any nevergrad optimizer by name, and a grid.

Candidates are searched in the design box scaled to [-1, 1]; the nominal design is
the starting point. Designs handed out and taken back are in the user's units. A
catalogue parameter (``choices``) is nevergrad's ordered ``TransitionChoice``, so only its
values are proposed. Under constraints a proposal that breaks them is repaired onto the
boundary toward the best feasible design so far (told the repaired design's cost, so that
an optimum on the boundary is reached), or, before any feasible design is known, drawn
again (up to ``RESAMPLES`` times), each one set aside told its penalty. Several
objectives go to nevergrad's multi-objective mode: ``tell`` takes the vector of costs,
which nevergrad turns into a hypervolume-based pseudo-loss for the optimiser (CMA-ES among
them) and keeps the Pareto front of.
"""

from __future__ import annotations

import abc
import itertools
import logging
from typing import TYPE_CHECKING

import numpy as np
from pydantic import Field

from legforge import hookimpl
from legforge.api import INFEASIBLE_COST, Optimizer, OptimizerConfig, from_unit, to_unit

if TYPE_CHECKING:
    import nevergrad as ng


def _nevergrad():
    """nevergrad, imported when an optimiser is made: its import takes seconds, which every
    process that loads the plugins without optimising (a scoring worker, ``legforge
    validate``) is spared."""
    import nevergrad

    return nevergrad


_log = logging.getLogger("legforge.optimizers")

RESAMPLES = 50  # proposals drawn per slot, at most, before an infeasible one is handed out
REPAIR_STEPS = 20  # bisection steps of a repair: to 1e-6 of the segment


class _Nevergrad(Optimizer):
    """Shared ask / tell over a nevergrad optimizer in the normalised box."""

    multi_objective = True

    @abc.abstractmethod
    def _make(self, parametrization) -> ng.optimizers.base.Optimizer:
        """The nevergrad optimizer over ``parametrization``."""

    def __init__(self, config=None, **kwargs):
        super().__init__(config, **kwargs)
        param = self._parametrization()
        param.random_state = np.random.RandomState(self.seed)
        self._opt = self._make(param)
        self._asked: list = []
        self._best = (np.inf, self.nominal.copy())

    def _parametrization(self, bounded: bool = True):
        ng = _nevergrad()
        if all(c is None for c in self.choices):
            unit = self._to_unit(self.nominal)
            return (
                ng.p.Array(init=unit, lower=-1.0, upper=1.0) if bounded else ng.p.Array(init=unit)
            )
        parts = []
        for i, choices in enumerate(self.choices):
            if choices is None:
                unit = float(self._to_unit(self.nominal)[i])
                parts.append(
                    ng.p.Scalar(init=unit, lower=-1.0, upper=1.0)
                    if bounded
                    else ng.p.Scalar(init=unit)
                )
            else:
                choice = ng.p.TransitionChoice(list(choices))
                choice.value = float(self.nominal[i])
                parts.append(choice)
        return ng.p.Tuple(*parts)

    def _design(self, value) -> np.ndarray:
        """A candidate's value in the user's units (catalogue values as they are)."""
        if not isinstance(value, tuple):
            return self._from_unit(value)
        unit = np.array(
            [0.0 if c is not None else v for v, c in zip(value, self.choices, strict=True)]
        )
        design = self._from_unit(unit)
        for i, (v, c) in enumerate(zip(value, self.choices, strict=True)):
            if c is not None:
                design[i] = float(v)
        return design

    def _to_unit(self, x):
        return to_unit(np.asarray(x, float), self.low, self.high)

    def _from_unit(self, u):
        return from_unit(u, self.low, self.high)

    def ask(self):
        self._asked, self._discarded, designs = [], [], []
        for _ in range(self.config.population):
            cand = self._opt.ask()
            design = self._design(cand.value)
            if self.violation is not None and self.violation(design) > 0:
                cand, design = self._feasible(cand, design)
            self._asked.append(cand)
            designs.append(design)
        return designs

    def _feasible(self, cand, design):
        """A proposal that breaks the constraints, made feasible: repaired onto the
        boundary between it and the best feasible design so far (the candidate is told the
        repaired design's cost, so the search learns that the boundary is where to go), or,
        with no feasible design known yet or a catalogue in the space, drawn again up to
        RESAMPLES times, each one set aside told its penalty with the generation."""
        anchor = self._anchor()
        if anchor is not None and all(c is None for c in self.choices):
            return cand, repair(design, anchor, self.violation)
        for _ in range(RESAMPLES):
            self._discarded.append((cand, self.violation(design)))
            cand = self._opt.ask()
            design = self._design(cand.value)
            if self.violation(design) <= 0:
                break
        return cand, design

    def _anchor(self):
        """The best feasible design told so far, else the nominal design if feasible."""
        if self._best[0] < INFEASIBLE_COST:
            return self._best[1]
        return self.nominal if self.violation(self.nominal) <= 0 else None

    def tell(self, designs, costs):
        if len(costs) != len(self._asked):
            raise ValueError(f"told {len(costs)} costs for {len(self._asked)} asked designs")
        size = 1
        for cand, design, cost in zip(self._asked, designs, costs, strict=True):
            vector = np.atleast_1d(np.asarray(cost, dtype=float))
            size = vector.size
            self._opt.tell(cand, float(vector[0]) if vector.size == 1 else vector.tolist())
            if vector[0] < self._best[0]:  # the first objective's best (recommend)
                self._best = (float(vector[0]), np.asarray(design, float))
        for cand, broken in getattr(self, "_discarded", []):
            penalty = INFEASIBLE_COST * (1.0 + broken)
            self._opt.tell(cand, penalty if size == 1 else [penalty] * size)
        self._asked, self._discarded = [], []

    def recommend(self):
        return self._best[1].copy()


def repair(design: np.ndarray, anchor: np.ndarray, violation, steps: int = REPAIR_STEPS):
    """The feasible point nearest ``design`` on the segment to the feasible ``anchor``
    (bisection on the constraints' violation, to 2^-steps of the segment)."""
    inside, outside = 1.0, 0.0  # fractions of the way from design to anchor
    for _ in range(steps):
        middle = 0.5 * (inside + outside)
        if violation(design + middle * (anchor - design)) <= 0:
            inside = middle
        else:
            outside = middle
    return design + inside * (anchor - design)


class CMAESConfig(OptimizerConfig):
    sigma: float = Field(
        0.3, gt=0, description="Initial step of CMA-ES, in units of the half-width of the box."
    )


class CMAES(_Nevergrad):
    """CMA-ES (nevergrad ParametrizedCMA) with a set population and initial step."""

    name = "cmaes"
    Config = CMAESConfig

    def _parametrization(self):
        # Unbounded, so that the initial step is sigma times the half-width of the box
        # (nevergrad's bounded arrays shrink it about threefold); proposals outside the
        # box are clipped to it when evaluated, and told with the clipped design's cost.
        return super()._parametrization(bounded=False)

    def _make(self, param):
        family = _nevergrad().families.ParametrizedCMA(
            popsize=self.config.population, scale=self.config.sigma
        )
        budget = self.config.generations * self.config.population
        return family(param, budget=budget, num_workers=self.config.population)

    def tell(self, designs, costs):
        super().tell(designs, costs)
        self._told = getattr(self, "_told", 0) + 1
        # nevergrad builds a new pycma instance, at the nominal design with the initial
        # step, once its stop() is true: say so. stop() tests once per iteration, so
        # asking here changes nothing the search does.
        es = getattr(self._opt, "_es", None)
        stopped = dict(es.stop()) if hasattr(es, "stop") else {}
        if stopped and self._told < self.config.generations:  # another generation follows
            self.restarts.append({"generation": self._told, "why": sorted(stopped)})
            _log.warning(
                "CMA-ES stopped after generation %d (pycma: %s) and starts again from the "
                "nominal design with the initial step. Flat fitness most often means that "
                "most of a generation was clipped onto one corner of the design box; if the "
                "best design lies on that corner, widen robot.design there.",
                self._told - 1,
                ", ".join(stopped),
            )


class NevergradConfig(OptimizerConfig):
    name: str = Field(
        "DE", description="A nevergrad registry name: DE, TwoPointsDE, PSO, NGOpt, ..."
    )


class NevergradOptimizer(_Nevergrad):
    """Any optimizer of nevergrad's registry, by name."""

    name = "nevergrad"
    Config = NevergradConfig

    def _make(self, param):
        from legforge.api.errors import PluginError
        from legforge.api.registry import did_you_mean

        registry = _nevergrad().optimizers.registry
        if self.config.name not in registry:
            raise PluginError(
                f"optimizer.name: '{self.config.name}' is not a nevergrad optimizer."
                f"{did_you_mean(self.config.name, registry)} See "
                "nevergrad.optimizers.registry for the names."
            )
        budget = self.config.generations * self.config.population
        return registry[self.config.name](param, budget=budget, num_workers=self.config.population)


class GridConfig(OptimizerConfig):
    points: list[int] | int = Field(
        12, description="Grid points per design parameter (one number for all, or one each)."
    )
    generations: int = Field(1, ge=1, description="Unused by grid: the whole grid is one round.")
    population: int = Field(1, ge=1, description="Unused by grid: every point is asked at once.")


class Grid(Optimizer):
    """Every point of a regular grid over the box (cost maps)."""

    name = "grid"
    Config = GridConfig
    multi_objective = True  # it only asks: every cost vector is recorded, none steers it

    def __init__(self, config=None, **kwargs):
        super().__init__(config, **kwargs)
        dims = len(self.low)
        points = self.config.points
        counts = [points] * dims if isinstance(points, int) else list(points)
        if len(counts) != dims:
            raise ValueError(f"grid.points has {len(counts)} entries for {dims} parameters")
        bounds = zip(self.low, self.high, counts, self.choices, strict=True)
        axes = [
            np.asarray(c, float) if c is not None else np.linspace(lo, hi, n)
            for lo, hi, n, c in bounds
        ]
        self.points = [np.array(p) for p in itertools.product(*axes)]
        self._done = False
        self._best = (np.inf, self.nominal.copy())

    def ask(self):
        return [] if self._done else [p.copy() for p in self.points]

    def tell(self, designs, costs):
        self._done = True
        for design, cost in zip(designs, costs, strict=True):
            first = float(np.atleast_1d(cost)[0])
            if first < self._best[0]:
                self._best = (first, np.asarray(design, float))

    def recommend(self):
        return self._best[1].copy()


@hookimpl
def register_optimizers(register):
    for cls in (CMAES, NevergradOptimizer, Grid):
        register(cls)


__all__ = ["CMAES", "Grid", "NevergradOptimizer"]
