"""``legforge report``: tables and plots from a run folder (PNG, matplotlib)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from legforge.api.errors import UserError
from legforge.design.generation import WORST_COST
from legforge.design.pareto import cost_vector
from legforge.runs.atomic import atomic_write_bytes
from legforge.runs.folder import RunFolder


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> Path:
    atomic_write_bytes(path, lambda f: fig.savefig(f, format="png", dpi=100))
    _plt().close(fig)
    return path


def plot_costs(evaluations: list[dict], nominal_cost: float | None, path: Path, label: str):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    gens = np.array([r["generation"] for r in evaluations])
    costs = np.array([r["cost"] for r in evaluations])
    ax.scatter(gens, costs, s=12, alpha=0.5, label="candidates")
    best = np.minimum.accumulate([costs[gens == g].min() for g in np.unique(gens)])
    ax.plot(np.unique(gens), best, "k-", lw=2, label="best so far")
    if nominal_cost is not None:
        ax.axhline(nominal_cost, color="r", ls="--", label="nominal design")
    ax.set_xlabel("generation")
    ax.set_ylabel(label)
    ax.legend()
    return _save(fig, path)


REGION_POINTS = 41  # grid points per axis on which a run's feasible region is drawn


def draw_region(ax, region: dict | None) -> None:
    """Hatch where a design breaks a constraint and draw each constraint's boundary
    (``region``: ``axes`` (x, y) and ``margins``, label -> grid ``(len(y), len(x))``)."""
    if not region or not region.get("margins"):
        return
    (x, y) = region["axes"]
    grids = {k: np.asarray(v, dtype=float) for k, v in region["margins"].items()}
    worst = np.min(np.stack(list(grids.values())), axis=0)
    if worst.min() < 0:
        ax.contourf(
            x, y, (worst < 0).astype(float), levels=[0.5, 1.5], colors="none", hatches=["///"]
        )
    for (label, grid), colour in zip(grids.items(), ("r", "m", "c", "orange", "w"), strict=False):
        if grid.min() < 0 < grid.max():
            lines = ax.contour(x, y, grid, levels=[0.0], colors=colour, linewidths=1.5)
            ax.clabel(lines, fmt={0.0: label}, fontsize=7)


def feasible_region(folder: RunFolder, names: list[str]) -> dict | None:
    """The margins of the run's constraints over its 2-D box (``draw_region``), from its
    config.yaml; None where it has no constraints."""
    import yaml

    from legforge.config.schema import experiment_model
    from legforge.sim.builders import design_constraints

    try:
        exp = experiment_model().model_validate(
            yaml.safe_load((folder.path / "config.yaml").read_text())
        )
    except Exception:  # noqa: BLE001 - an older or damaged config: no region drawn
        return None
    constraints = design_constraints(exp)
    if not constraints or len(names) != 2:
        return None
    axes = [np.linspace(e.low, e.high, REGION_POINTS) for e in exp.robot.design]
    margins = [[constraints.margins([x, y]) for x in axes[0]] for y in axes[1]]
    return {
        "axes": [a.tolist() for a in axes],
        "margins": {
            label: [[cell[label] for cell in row] for row in margins]
            for label in constraints.labels
        },
    }


def plot_costmap(
    costmap: dict, name: str, path: Path, evaluations=None, best=None, nominal=None, region=None
) -> Path:
    """``region``: the run's own constraints (``feasible_region``), drawn where the cost map
    was made without them."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.5, 4.5), constrained_layout=True)
    (x, y) = costmap["axes"]
    values = np.array(costmap["costs"][name], dtype=float)  # null (not scored) -> NaN, blank
    im = ax.imshow(
        values, origin="lower", aspect="auto", cmap="viridis", extent=[x[0], x[-1], y[0], y[-1]]
    )
    fig.colorbar(im, ax=ax, label=name)
    draw_region(
        ax,
        {"axes": costmap["axes"], "margins": costmap.get("margins")}
        if costmap.get("margins")
        else region,
    )
    fallen = _not_walking(costmap)
    if fallen:
        ax.scatter(
            *zip(*fallen, strict=True),
            s=60,
            marker="x",
            c="r",
            lw=1.2,
            label="the policy does not walk",
        )
    if evaluations:
        pts = np.array([r["design"] for r in evaluations])
        ax.scatter(pts[:, 0], pts[:, 1], s=10, c="w", edgecolors="k", lw=0.3, label="evaluated")
    iy, ix = np.unravel_index(np.nanargmin(values), values.shape)
    star = best if best is not None else (x[ix], y[iy])
    ax.plot(*star, "r*", ms=16, label="best")
    nominal = nominal if nominal is not None else costmap.get("nominal")
    if nominal is not None:
        ax.plot(*nominal, "wx", ms=10, mew=2, label="nominal")
    ax.set_xlabel(costmap["names"][0])
    ax.set_ylabel(costmap["names"][1])
    ax.legend(loc="upper right", fontsize=8)
    return _save(fig, path)


def _not_walking(costmap: dict) -> list[tuple[float, float]]:
    """The cells of a map whose scoring fell in more than ``max_fall_rate`` of its episodes."""
    gate = costmap.get("max_fall_rate")
    (x, y), rates = costmap["axes"], costmap.get("fall_rates")
    if gate is None or rates is None:
        return []
    return [
        (x[i], y[j])
        for j, row in enumerate(rates)
        for i, rate in enumerate(row)
        if rate is not None and rate > gate
    ]


def plot_designs(evaluations, names, best, nominal, path: Path, region=None, infeasible=()):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.5, 4.5), constrained_layout=True)
    pts = np.array([r["design"] for r in evaluations])
    costs = np.array([r["cost"] for r in evaluations])
    sc = ax.scatter(pts[:, 0], pts[:, 1], c=costs, cmap="viridis", s=18)
    fig.colorbar(sc, ax=ax, label="cost")
    draw_region(ax, region)
    if infeasible:
        bad = np.array([r["design"] for r in infeasible])
        ax.plot(bad[:, 0], bad[:, 1], "r+", ms=6, label="infeasible (not simulated)")
    ax.plot(*best, "r*", ms=16, label="best")
    ax.plot(*nominal, "kx", ms=10, mew=2, label="nominal")
    ax.set_xlabel(names[0])
    ax.set_ylabel(names[1])
    ax.legend(fontsize=8)
    return _save(fig, path)


def plot_front(evaluations: list[dict], summary: dict, path: Path) -> Path:
    """Two objectives: every evaluated design's costs, the front, the nominal design."""
    plt = _plt()
    x_name, y_name = summary["objectives"]
    fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
    points = np.array([cost_vector(r, [x_name, y_name]) for r in evaluations])
    gens = np.array([r["generation"] for r in evaluations])
    sc = ax.scatter(points[:, 0], points[:, 1], c=gens, cmap="viridis", s=14, alpha=0.7)
    fig.colorbar(sc, ax=ax, label="generation")
    front = np.array(
        sorted((m["costs"][x_name], m["costs"][y_name]) for m in summary["pareto_front"])
    )
    ax.step(front[:, 0], front[:, 1], "r-", where="post", lw=1.5, label="Pareto front")
    ax.plot(front[:, 0], front[:, 1], "r*", ms=10)
    nominal = summary["nominal_costs"]
    ax.plot(nominal[x_name], nominal[y_name], "kx", ms=10, mew=2, label="nominal design")
    ax.set_xlabel(x_name)
    ax.set_ylabel(y_name)
    ax.legend(fontsize=8)
    return _save(fig, path)


def _run_plots(folder, summary: dict, costmap, evaluations: list, infeasible: list) -> list:
    """An optimisation's plots: its cost per generation and, in a 2-D space, its designs
    (on the cost map where there is one for its objective)."""
    names, label = summary["names"], summary["objective"]
    plots = [
        plot_costs(
            evaluations, summary["nominal_cost"], folder.path / "cost_vs_generation.png", label
        )
    ]
    if len(names) != 2:
        return plots
    best = [summary["best_design"][n] for n in names]
    nominal = [summary["nominal_design"][n] for n in names]
    region = feasible_region(folder, names) if summary.get("constraints") else None
    if costmap is not None and label in costmap["costs"]:
        out = folder.path / "designs_on_costmap.png"
        plots.append(plot_costmap(costmap, label, out, evaluations, best, nominal, region))
    else:
        out = folder.path / "designs.png"
        plots.append(plot_designs(evaluations, names, best, nominal, out, region, infeasible))
    return plots


def report(run_dir: Path, costmap_dir: Path | None = None) -> dict:
    """Make the run folder's plots; return what the tables show."""
    folder = RunFolder(run_dir)
    if not folder.path.is_dir():
        raise UserError(f"{folder.path}: no such run folder.")
    plots = []
    summary = folder.read_json("summary.json")
    costmap = folder.read_json("costmap.json")
    if costmap is None and costmap_dir is not None:
        costmap = RunFolder(costmap_dir).read_json("costmap.json")
    evaluations = folder.read_evaluations()
    if not evaluations and costmap is None:
        raise UserError(f"{folder.path}: neither evaluations.jsonl nor costmap.json holds results.")
    infeasible = [r for r in evaluations if r.get("feasible") is False]
    # a candidate that could not be scored carries the worst cost: plotted by its reason only
    evaluations = [r for r in evaluations if r["cost"] < WORST_COST] or evaluations
    if evaluations and summary is not None and len(summary.get("objectives", [])) == 2:
        plots.append(plot_front(evaluations, summary, folder.path / "pareto_front.png"))
    if evaluations and summary is not None:
        plots += _run_plots(folder, summary, costmap, evaluations, infeasible)
    elif costmap is not None:
        for name in costmap["objectives"]:
            plots.append(plot_costmap(costmap, name, folder.path / f"costmap_{name}.png"))
    top = sorted(evaluations, key=lambda r: r["cost"])[:5]
    return {
        "summary": summary,
        "top": top,
        "plots": [str(p) for p in plots],
        "costmap": costmap,
        "provenance": folder.read_json("run.json", derived=True),
        "sensitivity": folder.read_json("sensitivity.json", derived=True),
    }
