"""``legforge sensitivity``: which assumption decides the design?"""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

from legforge.api.errors import UserError
from legforge.cli import app, console, fail


@app.command()
def sensitivity(
    run_dir: Path = typer.Argument(..., help="A finished optimisation's folder, or a cost map's."),
    vary: list[str] = typer.Option(
        [], "--vary", help="KEY=V1,V2: another key of the experiment to vary (repeat)."
    ),
    standard: bool = typer.Option(
        True, help="The standard set: motor torque, speed, rotor inertia, mass, friction, ..."
    ),
    out: Path = typer.Option(None, help="Where sensitivity.json goes (default: the run's folder)."),
    seeds: int = typer.Option(None, help="Fresh seeds (default: evaluation.verify_seeds)."),
    updates: int = typer.Option(None, help="Adaptation updates (default: the verdict's)."),
    objective: str = typer.Option(None, help="A cost map's objective to rescore."),
    grid: int = typer.Option(5, help="A cost map's coarse grid, points per axis."),
    step: float = typer.Option(0.05, help="The local search's step, a share of each range."),
):
    """Rescore the best, the nominal and the runner-up (and the best's neighbours) under
    each changed assumption, paired by seed: does the answer hold, and where does it go?"""
    from legforge import workflows
    from legforge.cli.live import SensitivityView

    try:
        with SensitivityView(console) as view:
            result = workflows.sensitivity(
                run_dir, vary=vary, standard=standard, out=out, seeds=seeds, updates=updates,
                objective=objective, grid=grid, step=step, progress=view.update,
            )  # fmt: skip
    except UserError as exc:
        fail(exc)
    print_sensitivity(result)


def print_sensitivity(result: dict) -> None:
    """The sensitivity's table, as `legforge sensitivity` and `legforge report` print it."""
    from legforge.cli.live import SENSITIVITY_COLUMNS, sensitivity_row

    best = ", ".join(f"{v:.3g}" for v in result["best"])
    table = Table(
        *SENSITIVITY_COLUMNS,
        title=f"{result['objective']}: the best ({best}) under each assumption, "
        f"{len(result['seeds'])} fresh seeds, {result['adaptation_updates']} adaptation updates",
    )
    for r in result["assumptions"]:
        table.add_row(*sensitivity_row(r))
    console.print(table)
    moved = [r for r in result["assumptions"] if not r["optimum"]["is_best"]]
    lost = [r for r in result["assumptions"][1:] if not r["holds"]]
    console.print(
        f"{len(lost)} of {len(result['assumptions']) - 1} changed assumptions lose the answer "
        f"(not established, or the runner-up ahead); the optimum moves under {len(moved)}"
        + (f"; chart: {result['chart']}" if result.get("chart") else ""),
        highlight=False,
    )
