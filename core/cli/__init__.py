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
FLAGS = {"sets": "--set", "design_values": "--set"}


def flag(name: str) -> str:
    """The command-line flag of option ``name``."""
    return FLAGS.get(name, "--" + name.replace("_", "-"))


spell_options(flag, lambda name, value: f"{flag(name)} {value}")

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
    from legforge.runs.provenance import NumericPathWarning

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
    from legforge.api.registry import KINDS, get_registry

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
    from legforge.config.loader import load_experiment
    from legforge.learn.policy import AUTO, resolve

    scored = ""
    try:
        exp = load_experiment(file)
        try:  # the policy it names (or the one that fits) must fit it, and it the policy
            policy, _ = resolve(exp, source=str(file))
            scored = f" Scored by policy {Path(policy.path).stem}."
        except UserError as exc:
            if exp.policy not in (None, AUTO):
                raise UserError(f"{file}, key policy ({exp.policy}): {exc}") from None
            scored = f" No policy to score designs with ({exc})"
    except UserError as exc:
        fail(exc)
    space = ", ".join(
        f"{d.name} [{d.low:g}, {d.high:g}] nominal {d.nominal:g}" for d in exp.robot.design
    )
    typer.echo(
        f"{file}: valid. robot {exp.robot.type}, design ({space or 'nominal only'}), "
        f"terrain {exp.terrain.type}, objective {', '.join(exp.objective_names)}, "
        f"optimizer {exp.optimizer.type}, executor {exp.executor.type}, seed {exp.seed}." + scored
    )


@app.command()
def schema(
    markdown: bool = typer.Option(
        False, "--markdown", help="The reference page instead (docs/experiment-files.md)."
    ),
):
    """Print the JSON schema of the experiment file format (every installed plugin)."""
    from legforge.config.schema import experiment_model

    try:
        model = experiment_model()
    except UserError as exc:
        fail(exc)
    if markdown:
        from legforge.config.reference import markdown as reference

        typer.echo(reference(model.model_json_schema()), nl=False)
        return
    typer.echo(json.dumps(model.model_json_schema(), indent=2))


@app.command()
def describe(
    robot: str = typer.Argument(
        ..., help="Robot plugin name, or an experiment file (its robot and design space)."
    ),
    sets: list[str] = typer.Option([], "--set", help="Design parameter NAME=VALUE (repeat)."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
):
    """The built design as a user checks it: masses, link lengths, joint limits."""
    from legforge.config.loader import load_experiment
    from legforge.config.overrides import parse_sets
    from legforge.sim.builders import experiment_robot_dims, robot_dims

    try:
        if robot.endswith((".yaml", ".yml")):
            bot, dims = experiment_robot_dims(load_experiment(robot))
            robot = f"{bot.name} ({robot})"
        else:
            bot, dims = robot_dims(robot)
        values = parse_sets(sets, dims, robot)
    except UserError as exc:
        fail(exc)
    info = {"robot": robot, **_described(bot, dims, values)}
    if as_json:
        typer.echo(json.dumps(info, indent=2))
    else:
        _print_description(info)


def _described(bot, dims, values: dict) -> dict:
    """``legforge.sim.factory.describe`` of the design ``values`` (nominal where not given)."""
    import numpy as np

    from legforge.sim.factory import ModelFactory
    from legforge.sim.factory import describe as describe_model
    from legforge.sim.gait import LegGeometry

    factory = ModelFactory(bot, dims, ground=None)
    design = np.array([values.get(d.name, d.nominal) for d in dims])
    model = factory.model(design)
    pose = bot.default_joint_pos().reshape(1, len(bot.legs), 3)
    foot_radius = float(model.geom_size[model.geom(bot.legs[0].foot_geom).id, 0])
    geometry = LegGeometry.from_models([model], bot.legs)
    height = float(geometry.standing_height(pose, foot_radius)[0])
    return {
        "design": dict(zip([d.name for d in dims], design.tolist(), strict=True)),
        **describe_model(model, bot, standing_height_m=height),
    }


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
    joints = Table("joint", "torque limit N m", "speed limit rad/s", "gear", "armature kg m^2")
    for name, d in info["joints"].items():
        joints.add_row(
            name,
            f"{d['torque_limit_nm']:.1f}",
            f"{d['speed_limit_rad_s']:.2f}",
            f"{d['gear']:.2f}",
            f"{d['armature']:.5f}",
        )
    console.print(joints)


bench_app = typer.Typer(help="Benchmarks (medians of repeats, ratios from the same run).")
app.add_typer(bench_app, name="bench")


def experiment_file(file: Path):
    from legforge.config.loader import load_experiment

    try:
        return load_experiment(file)
    except UserError as exc:
        fail(exc)


def _register() -> None:
    """Import the modules whose commands hang on ``app`` (kept apart to stay short)."""
    from legforge.cli import bench, design, learning, policies, reproduce  # noqa: F401


def main() -> None:
    _register()
    try:
        app()
    except UserError as exc:  # raised outside a command's own handler
        print_error(exc)
        sys.exit(2)
