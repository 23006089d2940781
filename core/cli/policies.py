"""``legforge policies``: the shipped policies and their cards."""

from __future__ import annotations

import json

import typer
from rich.table import Table

from legforge.api.errors import UserError
from legforge.cli import app, console, fail


@app.command()
def policies(
    name: str = typer.Argument(None, help="A shipped policy's name: show its whole card."),
    as_json: bool = typer.Option(False, "--json", help="Print the cards as JSON."),
    markdown: bool = typer.Option(
        False, "--markdown", help="Print MODELS.md's table of shipped policies."
    ),
):
    """The shipped policies: what each is for, how it was made and how well it does."""
    from legforge import workflows

    try:
        if markdown:
            typer.echo(workflows.policies_table(), nl=False)
            return
        cards = [workflows.policies(name)] if name else workflows.policies()
    except UserError as exc:
        fail(exc)
    if as_json:
        typer.echo(json.dumps(cards if not name else cards[0], indent=2))
    elif name:
        _show(cards[0])
    else:
        rows = [
            (
                c["name"],
                c["role"],
                c["robot_label"],
                f"{len(c['design_space'])}-D",
                ", ".join(dict.fromkeys(c["terrains"])),
                f"{c['samples'] / 1e6:.1f}M",
                c.get("twin", ""),
            )
            for c in cards
        ]
        header = ("policy", "role", "robot", "design", "terrains", "samples", "twin")
        widths = [max(len(cell) for cell in column) for column in zip(header, *rows, strict=True)]
        if sum(widths) + 3 * len(widths) + 1 <= console.width:  # the table, unwrapped
            table = Table(*header)
            for row in rows:
                table.add_row(*row)
            console.print(table)
            return
        for name, role, robot, design, terrains, samples, twin in rows:  # a narrow terminal
            twin = f", naive twin {twin}" if twin else ""
            console.print(
                f"[bold]{name}[/]: {role}, {robot}, {design}, {terrains}, {samples} samples{twin}",
                highlight=False,
            )


def _show(c: dict) -> None:
    say = lambda text: console.print(text, highlight=False)  # noqa: E731
    say(f"[bold]{c['name']}[/] ({c['role']}): {c['summary']}")
    if c.get("twin"):
        say(f"naive twin at equal samples: {c['twin']}")
    say(f"robot {c['robot']} ({', '.join(f'{k} {v}' for k, v in c['robot_options'].items())})")
    for d in c["design_space"]:
        say(f"  {d['name']} in [{d['low']:g}, {d['high']:g}], nominal {d['nominal']:g}")
    auto = f" (policy: auto on {', '.join(c['auto_terrains'])})" if c["role"] == "meta" else ""
    say(f"terrains {', '.join(c['terrains'])}{auto}; algorithm {c['algorithm']}")
    say(f"network {c['network']}")
    env = ", ".join(f"{k} {v}" for k, v in c["environment"].items())
    say(f"environment: {env}")
    say(f"lineage ({c['samples'] / 1e6:.2f}M samples in all):")
    for i, stage in enumerate(c["lineage"], 1):
        samples = f" ({stage['samples'] / 1e6:.2f}M samples)" if stage.get("samples") else ""
        say(f"  {i}. {stage['command']}{samples}")
    if c.get("logs"):
        say(f"  run folders and logs: {c['logs']}")
    if c.get("figures"):
        say("figures:")
        for f in c["figures"]:
            say(f"  {f['what']}: {f['value']}\n    ({f['command']})")
    say(f"file {c['path']}")
