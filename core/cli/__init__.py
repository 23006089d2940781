"""The ``legforge`` command line."""

from __future__ import annotations

import json
import sys
import warnings
from pathlib import Path

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from legforge.api.errors import UserError, spell_options

# the flag of each option the core names in its errors (its Python keyword), where the
# flag is not ``--`` and the keyword with dashes
FLAGS = {"design_values": "--set"}


def flag(name: str) -> str:
    """The command-line flag of option ``name``."""
    return FLAGS.get(name, "--" + name.replace("_", "-"))


app = typer.Typer(
    help="legforge: optimal design of legged robots with meta reinforcement learning.",
    no_args_is_help=True,
    pretty_exceptions_show_locals=False,
    add_completion=False,
)
console = Console()
err_console = Console(stderr=True)


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """legforge's own warnings as one plain paragraph on stderr; others as Python shows them."""
    from legforge.api.errors import NumericPathWarning

    if issubclass(category, NumericPathWarning):
        err_console.print(f"[bold yellow]warning:[/] {escape(str(message))}", highlight=False)
    else:
        _python_show_warning(message, category, filename, lineno, file, line)


_python_show_warning = warnings.showwarning
warnings.showwarning = _show_warning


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
    from legforge import workflows

    try:
        listing = workflows.plugins()
    except UserError as exc:
        fail(exc)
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
    from legforge import workflows

    try:
        v = workflows.validate(file)
    except UserError as exc:
        fail(exc)
    space = ", ".join(
        f"{d['name']} [{d['low']:g}, {d['high']:g}] nominal {d['nominal']:g}" for d in v["design"]
    )
    scored = (
        f" Scored by policy {v['policy']}."
        if v["policy"]
        else f" No policy to score designs with ({v['no_policy']})"
    )
    typer.echo(
        f"{file}: valid. robot {v['robot']}, design ({space or 'nominal only'}), "
        f"terrain {v['terrain']}, objective {', '.join(v['objectives'])}, "
        f"optimizer {v['optimizer']}, executor {v['executor']}, seed {v['seed']}." + scored
    )


@app.command()
def schema(
    markdown: bool = typer.Option(
        False, "--markdown", help="The reference page instead (docs/experiment-files.md)."
    ),
):
    """Print the JSON schema of the experiment file format (every installed plugin)."""
    from legforge import workflows

    try:
        result = workflows.schema(markdown)
    except UserError as exc:
        fail(exc)
    if markdown:
        typer.echo(result, nl=False)
    else:
        typer.echo(json.dumps(result, indent=2))


@app.command()
def describe(
    robot: str = typer.Argument(
        ..., help="Robot plugin name, or an experiment file (its robot and design space)."
    ),
    sets: list[str] = typer.Option([], "--set", help="Design parameter NAME=VALUE (repeat)."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
):
    """The built design as a user checks it: masses, link lengths, joint limits."""
    from legforge import workflows

    try:
        info = workflows.describe(robot, set_values(sets))
    except UserError as exc:
        fail(exc)
    if as_json:
        typer.echo(json.dumps(info, indent=2))
    else:
        _print_description(info)


def _print_description(info: dict) -> None:
    console.print(
        f"[bold]{info['robot']}[/]  " + ", ".join(f"{k} = {v:g}" for k, v in info["design"].items())
    )
    console.print(
        f"total mass {info['total_mass_kg']:.2f} kg, base {info['base_mass_kg']:.2f} kg, "
        f"standing height {info['standing_height_m']:.3f} m (HAA joints above flat ground)"
    )
    keys = ("thigh_length_m", "shank_length_m", "hip_mass_kg", "thigh_mass_kg")
    keys += ("shank_mass_kg", "foot_mass_kg")
    legs = Table("leg", "thigh m", "shank m", "hip kg", "thigh kg", "shank kg", "foot kg")
    for leg, d in info["legs"].items():
        legs.add_row(leg, *(f"{d[k]:.3f}" for k in keys))
    console.print(legs)
    joints = Table(
        "joint", "torque limit N m", "stance torque N m", "speed limit rad/s", "gear",
        "armature kg m^2",
    )  # fmt: skip
    for name, d in info["joints"].items():
        joints.add_row(
            name,
            f"{d['torque_limit_nm']:.1f}",
            f"{d['stance_torque_nm']:+.1f}",
            f"{d['speed_limit_rad_s']:.2f}",
            f"{d['gear']:.2f}",
            f"{d['armature']:.5f}",
        )
    console.print(joints)
    _print_corners(info.get("corners") or [])


def _print_corners(corners: list[dict]) -> None:
    """The design box's corners, each judged by the stance_torque constraint."""
    if not corners:
        return
    names = list(corners[0]["design"])
    table = Table(
        *names, "stance torque / peak", "most loaded", "stands",
        title="the design box's corners (static torque holding the nominal stance)",
    )  # fmt: skip
    for c in corners:
        table.add_row(
            *(f"{v:g}" for v in c["design"].values()),
            f"{c['stance_torque_share']:.2f}",
            c["joint"],
            "yes" if c["stands"] else "[red]no[/]",
        )
    console.print(table)
    cannot = sum(not c["stands"] for c in corners)
    if cannot:
        console.print(
            f"{cannot} of {len(corners)} corners cannot hold the stance (a joint needs more than "
            "its peak torque); constraints: [{type: stance_torque, max: 1}] keeps a search off "
            "them",
            highlight=False,
        )


bench_app = typer.Typer(help="Benchmarks (medians of repeats, ratios from the same run).")
app.add_typer(bench_app, name="bench")


def set_values(sets: list[str], option: str = "--set") -> dict[str, float]:
    """``--set NAME=VALUE`` options (or ``option``'s) as a design ``{name: value}`` (checked
    against the robot's design space where it is used)."""
    design = {}
    for item in sets:
        name, sep, raw = item.partition("=")
        if not sep:
            raise UserError(f"{option} {item!r}: write NAME=VALUE, e.g. thigh_length_scale=1.2")
        try:
            design[name.strip()] = float(raw)
        except ValueError:
            raise UserError(f"{option} {name.strip()}={raw}: the value must be a number") from None
    return design


def experiment_file(file: Path):
    from legforge import workflows

    try:
        return workflows.load_experiment(file)
    except UserError as exc:
        fail(exc)


def _register() -> None:
    """Import the modules whose commands hang on ``app`` (kept apart to stay short)."""
    from legforge.cli import bench, design, learning, policies, reproduce, sensitivity  # noqa: F401


def main() -> None:
    # from here on (this process is the command line) errors name options by their flags
    spell_options(flag, lambda name, value: f"{flag(name)} {value}")
    _register()
    try:
        app()
    except UserError as exc:  # raised outside a command's own handler
        print_error(exc)
        sys.exit(2)
