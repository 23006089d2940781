"""``legforge reproduce``: a folder of experiment files run to the end, in pieces."""

from __future__ import annotations

from pathlib import Path

import typer

from legforge.api.errors import UserError
from legforge.cli import app, console, fail


@app.command()
def reproduce(
    directory: Path = typer.Argument(..., help="A folder of experiment files (paper/experiments)."),
    out: Path = typer.Option(
        Path("~/legforge-runs/paper"), help="Where the matrix's folders and table go."
    ),
    budget: str = typer.Option(
        "paper", help="Optimiser budget: paper (each file's own) or GxP, e.g. 10x12."
    ),
    seeds: int = typer.Option(2, help="Seeds of each terrain's cost map."),
    grid: int = typer.Option(9, help="Cost map size per axis (2-D files)."),
    only: str = typer.Option("*", help="Files whose stem matches this pattern, e.g. 2d_*_flat."),
    maps: bool = typer.Option(True, help="Make the terrains' cost maps."),
    runs: bool = typer.Option(True, help="Run the files' optimisations."),
    unadapted: bool = typer.Option(
        False, help="Each map also without adaptation (updates 0), on the same seeds."
    ),
    quick: bool = typer.Option(
        False,
        help="Optimisations search without adaptation (2-4x faster) and their verdict adapts "
        "the designs as each file does; in runs/<stem>-quick.",
    ),
    dry_run: bool = typer.Option(False, "--list", help="List the jobs and what is done; run none."),
    report: bool = typer.Option(
        False,
        "--report",
        help="Run nothing: the paper's tables beside ours, one row per file, from the folders "
        "under --out (comparison.md, comparison.json).",
    ),
    record: Path = typer.Option(
        None,
        help="With --report: first keep each finished job under --out as a compact record "
        "here (experiment, answer, checks; no evaluations, logs or checkpoints) and compare "
        "from the records.",
    ),
    reference: Path = typer.Option(
        Path("paper/paper-results.yaml"),
        help="With --report: the paper's results (its Tables I-III); causes.yaml beside it "
        "gives the measured causes of disagreements.",
    ),
):
    """Run every file of a folder (cost maps per terrain, every optimisation), skipping what
    is finished and resuming what was killed; writes reproduce.md and reproduce.json."""
    from legforge import workflows

    if report:
        return _report(directory, out, reference, record)
    try:
        result = workflows.reproduce(
            directory, out, budget=budget, seeds=seeds, grid=grid, only=only, maps=maps,
            runs=runs, unadapted=unadapted, quick=quick, dry_run=dry_run, progress=_progress,
        )  # fmt: skip
    except UserError as exc:
        fail(exc)
    if dry_run:
        for job in result["jobs"]:
            console.print(f"{job['kind']} {job['name']}: {_state(job)}", highlight=False)
        return
    console.print(result["table"], highlight=False)
    console.print(f"table and results in {out.expanduser()} (reproduce.md, reproduce.json)")


def _progress(i: int, total: int, job, done: bool) -> None:
    state = "done" if done else "running"
    console.print(f"[{i + 1}/{total}] {job.kind} {job.name}: {state}", highlight=False)


def _report(directory: Path, out: Path, reference: Path, record: Path | None) -> None:
    """``--report``: the paper's tables beside ours, printed and written under ``out``."""
    from legforge import workflows

    try:
        result = workflows.paper_comparison(directory, out, reference=reference, record=record)
    except UserError as exc:
        fail(exc)
    console.print(result["table"], highlight=False)
    console.print(f"comparison in {result['out']} (comparison.md, comparison.json)")


def _state(job: dict) -> str:
    """done (its time), part-way (how far, its time) or to run."""
    wall = _minutes(job["wall_s"])
    if job["done"]:
        return (f"done ({wall})" if wall else "done") + _checked(job)
    if job["recorded"]:
        what = "cells" if job["kind"] == "map" else "evaluations"
        so_far = f", {wall}" if wall else ""
        left = _minutes(job["left_s"])
        to_go = f"; about {left} of {what} to go at the recent pace" if left else ""
        return f"part-way ({job['recorded']} of {job['planned']} {what}{so_far}{to_go})"
    return "to run"


def _minutes(seconds: float | None) -> str | None:
    if not seconds:
        return None
    return f"{seconds / 60:.0f} min" if seconds >= 60 else f"{seconds:.0f} s"


def _checked(job: dict) -> str:
    """What ``legforge verify`` said of a finished job, or that it is the next step."""
    checks = job["checks"]
    if not checks:
        return "; not verified yet (legforge verify)" if job["kind"] == "run" else ""
    said = [
        ("" if job["kind"] == "run" else c["file"].removeprefix("verify-")[:-5] + " ")
        + f"{c['improvement_percent']['mean']:.1f}% "
        + ("holds" if c["established"] else "not established")
        + (" (not settled)" if c["settled"] is False else "")
        for c in checks
    ]
    return "; verified: " + ", ".join(said)
