"""The ``legforge`` command line."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from legforge.errors import UserError

app = typer.Typer(
    help="legforge: optimal design of legged robots with meta reinforcement learning.",
    no_args_is_help=True,
    pretty_exceptions_show_locals=False,
    add_completion=False,
)
console = Console()
err_console = Console(stderr=True)


def fail(exc: UserError) -> None:
    """Print a user error in a few lines, without a traceback, and exit 2."""
    print_error(exc)
    raise typer.Exit(2)


def print_error(exc: UserError) -> None:
    first, *rest = str(exc).splitlines() or [""]
    text = "\n".join([first, *(f"  {line}" for line in rest)])
    err_console.print(f"[bold red]error:[/] {escape(text)}", highlight=False, soft_wrap=True)


@app.command()
def plugins(as_json: bool = typer.Option(False, "--json", help="Print JSON.")):
    """List every installed plugin by kind: name, distribution, description."""
    from legforge.registry import KINDS, get_registry

    try:
        kinds = get_registry().kinds
    except UserError as exc:
        fail(exc)
    listing = {
        kind: [
            {"name": i.name, "distribution": i.distribution, "description": i.description}
            for i in sorted(kinds[kind].values(), key=lambda i: i.name)
        ]
        for kind in KINDS
    }
    if as_json:
        typer.echo(json.dumps(listing, indent=2))
        return
    table = Table("kind", "name", "distribution", "description", title="legforge plugins")
    for kind, rows in listing.items():
        for row in rows:
            table.add_row(kind, row["name"], row["distribution"], row["description"])
    console.print(table)


@app.command()
def validate(file: Path = typer.Argument(..., help="Experiment YAML file.")):
    """Check an experiment file; print a one-line summary or the errors (exit 2)."""
    from legforge.loader import load_experiment

    try:
        exp = load_experiment(file)
    except UserError as exc:
        fail(exc)
    space = ", ".join(
        f"{d.name} [{d.low:g}, {d.high:g}] nominal {d.nominal:g}" for d in exp.robot.design
    )
    typer.echo(
        f"{file}: valid. robot {exp.robot.type}, design ({space or 'nominal only'}), "
        f"terrain {exp.terrain.type}, objective {exp.objective.type}, "
        f"optimizer {exp.optimizer.type}, executor {exp.executor.type}, seed {exp.seed}."
    )


@app.command()
def schema():
    """Print the JSON schema of the experiment file format (every installed plugin)."""
    from legforge.config import experiment_model

    try:
        model = experiment_model()
    except UserError as exc:
        fail(exc)
    typer.echo(json.dumps(model.model_json_schema(), indent=2))


def main() -> None:
    try:
        app()
    except UserError as exc:  # raised outside a command's own handler
        print_error(exc)
        sys.exit(2)


if __name__ == "__main__":
    main()
