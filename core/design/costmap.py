"""``legforge costmap``: every design of a 2-D grid scored for several objectives at once.

One set of rollouts per design gives every objective's cost. A design that breaks a
constraint is masked: recorded with its margins, never simulated.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from legforge.api.errors import UserError, given
from legforge.api.registry import get_registry
from legforge.config.schema import Experiment
from legforge.design.generation import designs_per_batch
from legforge.design.optimization import (
    _setup,
    _start,
    infeasible_record,
    recorded_config,
    run_config,
    run_tasks,
)
from legforge.runs.folder import RunFolder
from legforge.sim.builders import design_constraints, design_dims

OBJECTIVES = ("C_v", "C_tau", "C_p", "mcot", "torque", "power")  # a map's, unless asked


def costmap(
    exp: Experiment,
    run_dir: Path,
    grid: tuple[int, int],
    *,
    policy: str | None = None,
    objectives: list[str] | None = None,
    progress=None,
    resume: bool = False,
) -> dict:
    """Score every design of a grid for several objectives at once (one set of rollouts);
    each cell is recorded as it arrives (``cells.jsonl``), and ``resume`` scores only the
    cells a killed map had not recorded."""
    registry = get_registry()
    names = objectives or list(OBJECTIVES)
    for n in names:
        registry.get("objectives", n)  # an unknown name fails here, before any work
    as_given = run_config(exp, given=True) | ({"policy": policy} if policy else {})
    setup, _, exp = _setup(exp, policy, objectives=[{"type": n} for n in names])
    dims = design_dims(exp, registry)
    if len(dims) != 2:
        raise UserError("costmap needs a 2-D design space.")
    axes = [  # a catalogue's axis is its choices
        np.asarray(d.choices, float) if d.choices else np.linspace(d.low, d.high, n)
        for d, n in zip(dims, grid, strict=True)
    ]
    designs = [np.array([x, y]) for y in axes[1] for x in axes[0]]
    constraints = design_constraints(exp, registry)
    margins = [constraints.margins(d) for d in designs]
    feasible = [constraints.met(ms) for ms in margins]
    folder = RunFolder(run_dir)
    recorded = _opened(folder, exp, as_given, resume, designs, names)
    scored = [i for i, ok in enumerate(feasible) if ok]  # the rest: masked
    todo = [i for i in scored if i not in recorded]

    def arrived(k, result):
        recorded[todo[k]] = result
        folder.append_line(folder.cells, {"cell": todo[k], **result})
        if progress:
            progress(sum(i in recorded for i in scored), len(scored))

    if todo:
        executor = _start(exp, setup)
        try:
            batch = designs_per_batch(exp)
            run_tasks(executor, [designs[i] for i in todo], exp.seed, arrived, batch)
        finally:
            executor.close()
    results = [
        recorded[i] if ok else infeasible_record(exp, d, ms, constraints)
        for i, (d, ms, ok) in enumerate(zip(designs, margins, feasible, strict=True))
    ]
    data = _map(dims, axes, names, results, margins, constraints)
    data["max_fall_rate"] = exp.evaluation.max_fall_rate
    folder.write_json("costmap.json", data)
    return data


def _opened(folder: RunFolder, exp: Experiment, as_given: dict, resume: bool, designs, names):
    """A new map's folder made, or a killed one's recorded cells ``{index: result}``
    (checked against the experiment, the grid and the objectives asked now)."""
    config = run_config(exp)
    if not resume:
        folder.create(config, as_given)
        return {}
    if not folder.has_run():
        raise UserError(
            f"{given('resume', folder.path)}: no cost map was started there (no "
            "config.yaml); start it without --resume."
        )
    folder.check_config(config, resolved=recorded_config(folder))
    folder.record_resume(config)
    recorded = {}
    for line in folder.read_lines(folder.cells):
        i = line.pop("cell")
        same = i < len(designs) and np.allclose(line["design"], designs[i])
        if not same or any(n not in line["costs"] for n in names):
            raise UserError(
                f"{folder.cells}: cell {i} was scored on another grid or for other objectives "
                f"(at {line['design']}, costs {', '.join(line['costs'])}). Resume with the "
                "--grid and --objectives the map was started with, or start a new map."
            )
        recorded[i] = line
    return recorded


def _map(dims, axes, names: list[str], results: list[dict], margins: list, constraints) -> dict:
    """costmap.json: each objective's cost per cell, as rows of y (x fastest)."""

    def rows(cells: list) -> list[list]:
        return [cells[k : k + len(axes[0])] for k in range(0, len(cells), len(axes[0]))]

    data = {
        "names": [d.name for d in dims],
        "axes": [a.tolist() for a in axes],
        "objectives": names,
        "costs": {  # null where a design could not be scored (its reason says why)
            n: rows([None if r["reason"] else r["costs"][n] for r in results]) for n in names
        },
        "reasons": {str(r["design"]): r["reason"] for r in results if r["reason"]},
        # the fall gate's figure per cell: the share of its scoring episodes that ended in a
        # fall (null where not scored, or in a cell recorded before episodes were counted)
        "fall_rates": rows([(r.get("metrics") or {}).get("fall_rate") for r in results]),
        "nominal": [d.nominal for d in dims],
    }
    if constraints:  # each constraint's margin per cell, rows as the costs'
        data["margins"] = {
            label: rows([ms[label] for ms in margins]) for label in constraints.labels
        }
    return data
