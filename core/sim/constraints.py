"""An experiment's constraints, checked on each design's compiled model before any simulation.

``DesignConstraints`` builds a ``BuiltDesign`` per design (the compiled model on no ground,
its standing height, link lengths and the joint torques that hold the nominal stance) and
gives each constraint's signed margin. A design meets them all when every margin is >= 0.
An infeasible design is told to the optimiser as ``INFEASIBLE_COST`` grown by its
violation (each margin over its bound's size), so that CMA-ES ranks every infeasible
design below every scored one and the less violating above the more.
"""

from __future__ import annotations

import mujoco
import numpy as np

from legforge.api import BuiltDesign, from_uniform
from legforge.api.constraints import INFEASIBLE_COST
from legforge.api.errors import UserError
from legforge.sim.factory import ModelFactory
from legforge.sim.gait import LegGeometry

BINDING_SHARE = 0.02  # a constraint binds at a design whose margin is within 2% of its bound
SPACE_SAMPLES = 512  # designs drawn to show a design space has a feasible point


def build(factory: ModelFactory, design) -> BuiltDesign:
    """The ``BuiltDesign`` of a checked design (``factory.check``)."""
    robot = factory.robot
    design = factory.check(design)
    model = factory.model(design)
    pose = robot.default_joint_pos().reshape(1, len(robot.legs), 3)
    foot_radius = float(model.geom_size[model.geom(robot.legs[0].foot_geom).id, 0])
    geometry = LegGeometry.from_models([model], robot.legs)
    height = float(geometry.standing_height(pose, foot_radius)[0])
    return BuiltDesign(
        model=model,
        robot=robot,
        design={d.name: float(v) for d, v in zip(factory.dims, design, strict=True)},
        standing_height_m=height,
        thigh_lengths_m=geometry.thigh[0].copy(),
        shank_lengths_m=geometry.shank[0].copy(),
        stance_torque_nm=stance_torques(model, robot, height),
        torque_limit_nm=np.asarray(robot.motor_limits(model)[0], dtype=float),
    )


def stance_torques(model: mujoco.MjModel, robot, height_m: float) -> np.ndarray:
    """Joint torques ``(actuators,)`` that hold the robot still at its nominal stance on
    flat ground, each foot pushing up with an equal share of the weight (our model: the
    base's centre of mass is near the middle of the feet, as in the built-in robots)."""
    data = mujoco.MjData(model)
    data.qpos[:3] = (0.0, 0.0, height_m)
    data.qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
    data.qpos[7 : 7 + len(robot.joint_names)] = robot.default_joint_pos()
    mujoco.mj_forward(model, data)
    weight_n = float(model.body_mass.sum() * -model.opt.gravity[2])
    force = np.array([0.0, 0.0, weight_n / len(robot.legs)])
    generalised = data.qfrc_bias.copy()  # gravity, at rest
    jacp = np.zeros((3, model.nv))
    for leg in robot.legs:
        foot = model.body(leg.foot_body).id
        mujoco.mj_jacBody(model, data, jacp, None, foot)
        generalised -= jacp.T @ force  # the ground's push on each foot
    dofs = model.jnt_dofadr[model.actuator_trnid[:, 0]]
    return generalised[dofs].copy()


class DesignConstraints:
    """The experiment's constraint plugins over one model factory."""

    def __init__(self, factory: ModelFactory, constraints: list):
        self.factory, self.constraints = factory, list(constraints)

    def __bool__(self) -> bool:
        return bool(self.constraints)

    @property
    def labels(self) -> list[str]:
        return [c.label for c in self.constraints]

    def margins(self, design) -> dict[str, float]:
        """Label -> signed margin (in the constraint's unit) of ``design``."""
        if not self.constraints:
            return {}
        built = build(self.factory, design)
        return {c.label: c.margin(built) for c in self.constraints}

    def values(self, design) -> dict[str, float]:
        built = build(self.factory, design)
        return {c.label: c.value(built) for c in self.constraints}

    @staticmethod
    def met(margins: dict[str, float]) -> bool:
        """Whether margins (``margins``' result) meet every constraint."""
        return all(m >= 0 for m in margins.values())

    def feasible(self, design) -> bool:
        return self.met(self.margins(design))

    def violation(self, margins: dict[str, float]) -> float:
        """Sum of the broken margins, each over its bound's size (0 for a feasible design)."""
        return float(sum(max(0.0, -margins[c.label]) / c.scale for c in self.constraints))

    def violation_of(self, design) -> float:
        """``violation`` of a design (what an optimiser's ``violation`` callable returns)."""
        return self.violation(self.margins(design))

    def penalty(self, margins: dict[str, float]) -> float:
        """What the optimiser is told for an infeasible design."""
        return INFEASIBLE_COST * (1.0 + self.violation(margins))

    def binding(self, design) -> list[dict]:
        """Each constraint at ``design``: its value, margin, and whether it binds."""
        built = build(self.factory, design)
        out = []
        for c in self.constraints:
            margin = c.margin(built)
            out.append(
                {
                    "constraint": c.label,
                    "value": c.value(built),
                    "margin": margin,
                    "unit": c.unit,
                    "binds": bool(margin <= BINDING_SHARE * c.scale),
                }
            )
        return out

    def check_space(self, seed: int = 0) -> None:
        """A UserError, naming the tightest margins found, when no design of the box (its
        nominal, its corners and ``SPACE_SAMPLES`` Latin-hypercube draws) meets them all."""
        if not self.constraints:
            return
        dims = self.factory.dims
        points = [self.factory.nominal]
        corners = np.array(np.meshgrid(*[(d.low, d.high) for d in dims])).reshape(len(dims), -1)
        points += list(corners.T)
        from scipy.stats import qmc

        unit = qmc.LatinHypercube(d=len(dims), seed=seed).random(SPACE_SAMPLES)
        for u in unit:
            point = []
            for d, x in zip(dims, u, strict=True):
                if d.choices:
                    point.append(d.choices[min(int(x * len(d.choices)), len(d.choices) - 1)])
                else:
                    point.append(from_uniform(x, d.low, d.high))
            points.append(np.array(point))
        best: dict[str, tuple[float, np.ndarray]] = {}
        for p in points:
            margins = self.margins(p)
            if self.met(margins):
                return
            for label, m in margins.items():
                if label not in best or m > best[label][0]:
                    best[label] = (m, p)
        names = [d.name for d in dims]
        lines = []
        for c in self.constraints:
            m, p = best[c.label]
            at = ", ".join(f"{n} = {v:.3g}" for n, v in zip(names, p, strict=True))
            unit = f" {c.unit}" if c.unit else ""
            lines.append(f"{c.label}: best margin {m:+.4g}{unit}, at {at}")
        raise UserError(
            f"constraints: no design in the box meets them all ({len(points)} designs "
            "checked: the nominal, the corners and a Latin hypercube). The tightest margins "
            "found, each at its best design:\n" + "\n".join(lines) + "\nWiden robot.design's "
            "bounds or loosen a constraint (a negative margin is by how much it is broken)."
        )
