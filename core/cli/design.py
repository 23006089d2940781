"""Commands of design optimisation: optimize, costmap, report, run."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import typer
from rich.table import Table

from legforge.api.errors import UserError
from legforge.cli import app, console, experiment_file, fail, set_values


def _print_front(summary: dict) -> None:
    names = summary["objectives"]
    table = Table(*summary["names"], *names, "generation", title="Pareto front")
    for member in summary["pareto_front"]:
        table.add_row(
            *(f"{v:.3f}" for v in member["design"].values()),
            *(f"{member['costs'][n]:.4g}" for n in names),
            str(member["generation"]),
        )
    console.print(table)
    hv = summary["hypervolume"]
    console.print(
        f"{len(summary['pareto_front'])} designs on the front of {summary['evaluations']} "
        f"evaluated; hypervolume against the nominal design's costs "
        f"({', '.join(f'{n} {v:.4g}' for n, v in summary['nominal_costs'].items())}): "
        f"{hv[0]:.4g} after the first generation, {hv[-1]:.4g} after all {len(hv)}",
        highlight=False,
    )


def _print_summary(summary: dict, run_dir: Path) -> None:
    if "pareto_front" in summary:
        _print_front(summary)
    best = ", ".join(f"{k} = {v:.3f}" for k, v in summary["best_design"].items())
    imp = summary["improvement_percent"]
    console.print(
        f"best design: {best}\n"
        f"{summary['objective']}: {summary['best_cost']:.4g} (nominal design "
        f"{summary['nominal_cost']:.4g}; improvement {imp:.1f}% under the same protocol and "
        f"seeds)\n"
        f"{summary['evaluations']} evaluations; results and plots in {run_dir}",
        highlight=False,
    )
    for edge in summary.get("at_bounds", []):
        side = "lower" if edge["bound"] == "low" else "upper"
        console.print(
            f"{edge['name']} is at its {side} bound ({edge['value']:g}): the cost may fall "
            f"further beyond it; to look, widen its `{edge['key']}` in the file's robot.design",
            highlight=False,
        )
    if summary.get("restarts"):
        said = ", ".join(f"{r['generation']} ({', '.join(r['why'])})" for r in summary["restarts"])
        plural = "s" if len(summary["restarts"]) > 1 else ""
        console.print(
            f"the optimiser began its search again before generation{plural} {said}; the run's "
            "legforge.log says why",
            highlight=False,
        )
    _print_verdict(summary)
    for c in summary.get("constraints", []):
        unit = f" {c['unit']}" if c["unit"] else ""
        console.print(
            f"constraint {c['constraint']}: {c['value']:.4g}{unit} at the best design (margin "
            f"{c['margin']:+.3g}{unit}, {'binds' if c['binds'] else 'slack'})",
            highlight=False,
        )
    if summary.get("constraints"):
        nominal = "meets" if summary["nominal_feasible"] else "breaks"
        console.print(
            f"{summary['infeasible_evaluations']} proposals broke a constraint and were not "
            f"simulated; the nominal design {nominal} the constraints",
            highlight=False,
        )


def _print_fall_gate_map(data: dict) -> None:
    """How many of a map's cells the policy does not walk (the fall gate)."""
    rates = [r for row in data.get("fall_rates") or [] for r in row if r is not None]
    gate = data.get("max_fall_rate")
    fallen = [r for r in rates if gate is not None and r > gate]
    if fallen:
        console.print(
            f"the policy does not walk at {len(fallen)} of {len(rates)} scored cells: it fell in "
            f"more than {gate:.0%} of their scoring episodes (up to {max(fallen):.0%}; "
            "evaluation.max_fall_rate), so their costs compare falls, not designs; the plots "
            "mark them with a red x",
            highlight=False,
        )


def not_walking(gate: dict, where: str) -> str:
    """The fall gate's line for ``gate`` (a summary's ``falls`` or a verdict)."""
    rates = gate.get("fall_rates", gate)
    said = " and ".join(
        f"{rates[k]:.0%} of the {k} design's"
        for k in ("best", "nominal")
        if rates.get(k) is not None and rates[k] > gate["max_fall_rate"]
    )
    return (
        f"the policy does not walk here ({where}): it fell in {said} scoring episodes, above "
        f"evaluation.max_fall_rate {gate['max_fall_rate']:.0%}, so the costs compare falls, "
        "not designs; the answer needs a policy that walks this terrain"
    )


def _print_verdict(summary: dict) -> None:
    falls = summary.get("falls")
    if falls and not falls["walks"]:
        console.print(not_walking(falls, "on the search's seed"), highlight=False)
    v = summary.get("verdict")
    if not v:
        return
    name, imp = summary["objective"], v["improvement_percent"]
    seeds = len(v["seeds"])
    if seeds < 2:
        said = f"improvement {imp['mean']:.1f}% (one seed: no interval)"
    else:
        said = (
            f"improvement {imp['mean']:.1f}% (95% interval {imp['low']:.1f}% to {imp['high']:.1f}%)"
        )
    search = summary.get("protocol", {}).get("adaptation", {}).get("updates")
    protocol = ""
    if v.get("adaptation_updates", search) != search:  # the search's cheaper protocol, checked
        protocol = f" with {v['adaptation_updates']} adaptation updates (the search's {search})"
    console.print(
        f"verdict on {seeds} fresh seeds{protocol}: {name} {v['best_mean']:.4g} against the "
        f"nominal design's {v['nominal_mean']:.4g}, {said}"
        + ("" if v["established"] else "; the improvement is not established"),
        highlight=False,
    )
    if not v.get("walks", True):
        console.print(not_walking(v, "on the fresh seeds"), highlight=False)
    for r in v["runners_up"]:
        d, more = r["design"], r["more_than_best"]
        where = ", ".join(f"{x:.3f}" for x in d)
        gap = f"{more['mean']:+.3g}" + (
            f" (95% interval {more['low']:+.3g} to {more['high']:+.3g})" if seeds > 1 else ""
        )
        console.print(
            f"runner-up ({where}): {name} {r['mean']:.4g}, {gap} against the best: "
            + ("the best is ahead beyond the interval" if r["separable"] else "not separable"),
            highlight=False,
        )


def _optimize(file: Path, policy, out, resume) -> tuple[Path, dict]:
    from legforge import workflows
    from legforge.cli.live import OptimizeView

    exp = experiment_file(file)

    def started(run_dir) -> None:  # after every check that can refuse the run
        target = " and ".join(exp.objective_names)
        console.print(f"optimising {exp.robot.type} for {target}; run folder {run_dir}")

    try:
        with OptimizeView(console, exp.design_names, exp.objective_names[0]) as view:
            summary = workflows.optimize(
                exp,
                out=resume or out,
                policy=policy,
                resume=resume is not None,
                progress=view.update,
                started=started,
                source=file,
            )
    except UserError as exc:
        fail(exc)
    return Path(summary["run_dir"]), {**summary, "evaluations": len(summary["evaluations"])}


@app.command()
def optimize(
    file: Path = typer.Argument(..., help="Experiment YAML file."),
    policy: str = typer.Option(None, help="Meta-policy (default: the file's policy:)."),
    out: Path = typer.Option(None, help="Run folder (default: under output.dir)."),
    resume: Path = typer.Option(None, help="Continue the run in this folder."),
):
    """Optimise the design: CMA-ES (or any optimizer plugin) over adapted-policy costs."""
    run_dir, summary = _optimize(file, policy, out, resume)
    _print_summary(summary, run_dir)


@app.command()
def costmap(
    file: Path = typer.Argument(..., help="Experiment YAML file (2-D design space)."),
    grid: str = typer.Option("12x12", help="Grid size NxM."),
    policy: str = typer.Option(None, help="Meta-policy (default: the file's policy:)."),
    objectives: str = typer.Option(
        "C_v,C_tau,C_p,mcot,torque,power", help="Objectives to map, comma-separated."
    ),
    out: Path = typer.Option(None, help="Run folder (default: under output.dir)."),
    resume: Path = typer.Option(None, help="Continue the cost map in this folder."),
):
    """Score every design of a grid for several objectives in one batch evaluation."""
    from legforge import workflows

    exp = experiment_file(file)
    try:
        nx, _, ny = grid.lower().partition("x")
        size = (int(nx), int(ny))
    except ValueError:
        fail(UserError(f"--grid {grid}: write NxM, e.g. 12x12."))
    names = [n.strip() for n in objectives.split(",") if n.strip()]
    try:
        data = workflows.costmap(
            exp,
            size,
            objectives=names,
            out=resume or out,
            policy=policy,
            progress=lambda d, t: console.print(f"{d}/{t} designs scored"),
            source=file,
            resume=resume is not None,
        )
        result = workflows.report(data["run_dir"])
    except UserError as exc:
        fail(exc)
    for name in data["objectives"]:
        values = np.array(data["costs"][name], dtype=float)  # null (not scored) -> NaN
        if np.isnan(values).all():
            console.print(f"{name}: no design of the grid was scored")
            continue
        iy, ix = np.unravel_index(np.nanargmin(values), values.shape)
        console.print(
            f"{name}: lowest {np.nanmin(values):.4g} at {data['names'][0]} = "
            f"{data['axes'][0][ix]:.3f}, {data['names'][1]} = {data['axes'][1][iy]:.3f}",
            highlight=False,
        )
    _print_fall_gate_map(data)
    for label, grid_margins in data.get("margins", {}).items():
        m = np.array(grid_margins)
        console.print(
            f"constraint {label}: met at {int((m >= 0).sum())} of {m.size} cells (margins "
            f"{m.min():+.3g} to {m.max():+.3g}); the others are masked, not simulated",
            highlight=False,
        )
    console.print(f"plots: {', '.join(result['plots'])}")


@app.command()
def report(
    run_dir: Path = typer.Argument(..., help="A run folder of optimize or costmap."),
    costmap_dir: Path = typer.Option(None, "--costmap", help="A costmap run to draw under."),
):
    """Tables and plots from a run folder."""
    from legforge import workflows

    try:
        result = workflows.report(run_dir, costmap_dir)
    except UserError as exc:
        fail(exc)
    if result["summary"]:
        _print_summary(result["summary"], run_dir)
    if result["top"]:
        names = result["summary"]["names"] if result["summary"] else result["top"][0]["names"]
        table = Table("rank", *names, "cost", "generation", title="best candidates")
        for i, r in enumerate(result["top"], 1):
            table.add_row(
                str(i), *(f"{v:.3f}" for v in r["design"]), f"{r['cost']:.4g}", str(r["generation"])
            )
        console.print(table)
    if result["verify"]:
        _print_verify(result["verify"])
    for pair in result["verify_pairs"]:
        _print_verify(pair)
    if result.get("sensitivity"):
        from legforge.cli.sensitivity import print_sensitivity

        print_sensitivity(result["sensitivity"])
    _print_provenance(result["provenance"])
    console.print(f"plots: {', '.join(result['plots'])}")


@app.command()
def verify(
    run_dir: Path = typer.Argument(
        ...,
        help="A finished optimisation's folder (with --design and --against: any run or map).",
    ),
    iterations: int = typer.Option(
        100, help="PPO updates of each fine-tune (training.num_envs x steps_per_env each)."
    ),
    seeds: int = typer.Option(None, help="Fresh seeds (default: evaluation.verify_seeds)."),
    design: list[str] = typer.Option(
        [], "--design", help="In the best's place: NAME=VALUE (repeat; the others nominal)."
    ),
    against: list[str] = typer.Option(
        [], "--against", help="In the nominal's place: NAME=VALUE (repeat; the others nominal)."
    ),
    objective: str = typer.Option(None, help="Score under this objective (default: the run's)."),
):
    """Fine-tune a policy at the best and at the nominal design and score both: does the
    optimum still win when each design has its own controller? With --design and
    --against, any two designs of a run or of a cost map's folder."""
    from legforge import workflows

    try:
        chosen = set_values(design, "--design") if design else None
        base = set_values(against, "--against") if against else None
    except UserError as exc:
        fail(exc)
    first = "the best" if chosen is None else f"({', '.join(f'{v:g}' for v in chosen.values())})"
    second = "the nominal" if base is None else f"({', '.join(f'{v:g}' for v in base.values())})"
    console.print(
        f"fine-tuning a specialised policy at {first} and at {second} design of {run_dir}, "
        f"{iterations} PPO updates each; then both on fresh seeds",
        highlight=False,
    )

    def progress(label, report):
        if report.iteration % 10 == 0 or report.iteration == report.total:
            console.print(
                f"{label}: update {report.iteration}/{report.total}, reward "
                f"{report.stats.mean_reward:.3f}",
                highlight=False,
            )

    try:
        result = workflows.verify(
            run_dir, iterations, seeds, progress, design=chosen, against=base, objective=objective
        )
    except UserError as exc:
        fail(exc)
    _print_verify(result)
    console.print(f"written to {result['written']}", highlight=False)


@app.command("export-design")
def export_design(
    run_dir: Path = typer.Argument(..., help="The folder of a finished optimisation."),
    design: str = typer.Option("best", help="Which design: best or nominal."),
    out: Path = typer.Option(..., help="The model file to write (MJCF, .xml)."),
):
    """The run's optimised (or nominal) robot as a standalone MJCF model file."""
    from legforge import workflows

    try:
        values = workflows.export_design(run_dir, out, design)
    except UserError as exc:
        fail(exc)
    text = ", ".join(f"{k} = {v:.4g}" for k, v in values.items())
    console.print(f"{design} design ({text}) written to {out}", highlight=False)


def _print_verify(v: dict) -> None:
    imp, name, seeds = v["improvement_percent"], v["objective"], len(v["seeds"])
    interval = (
        f" (95% interval {imp['low']:.1f}% to {imp['high']:.1f}%)" if seeds > 1 else " (one seed)"
    )
    best = ", ".join(f"{x:.3f}" for x in v["best_design"])
    if v.get("pair"):
        other = ", ".join(f"{x:.3f}" for x in v["nominal_design"])
        where = f"at ({best}) against {v['nominal_mean']:.4g} at ({other})"
        if v["established"]:
            said = "the first is better, each with its own controller"
        elif seeds > 1 and imp["high"] < 0:
            said = "the second is better, each with its own controller"
        else:
            said = "with their own controllers the difference is not established"
    else:
        where = f"at the best design ({best}) against {v['nominal_mean']:.4g} at the nominal design"
        said = (
            "the optimum still wins with its own controller"
            if v["established"]
            else "with its own controller the optimum's lead is not established"
        )
    console.print(
        f"verify ({v['fine_tune']['samples'] / 1e6:.2f}M samples of fine-tuning per design, "
        f"{seeds} fresh seeds): {name} {v['best_mean']:.4g} {where}, improvement "
        f"{imp['mean']:.1f}%{interval}: {said}",
        highlight=False,
    )
    if "halfway" in v:
        _print_halfway(v)
    for label, twin in v["fine_tune"].get("reused", {}).items():
        console.print(
            f"the {label} design's fine-tune was copied from {twin}, made there for the same "
            "design, policy, terrain and training",
            highlight=False,
        )


def _print_halfway(v: dict) -> None:
    """The pair scored at the fine-tunes' halfway checkpoints, and whether it ranks alike."""
    half, total = v["halfway"], v["fine_tune"]["iterations"]
    imp = half["improvement_percent"]
    interval = (
        f" (95% interval {imp['low']:.1f}% to {imp['high']:.1f}%)" if len(v["seeds"]) > 1 else ""
    )
    said = (
        f"the same ranking as at update {total}: settled"
        if v["settled"]
        else f"the ranking changed by update {total}, so it is not settled: it depends on "
        f"where the fine-tunes stop (try --iterations {2 * total}, or a policy that walks "
        "this terrain better)"
    )
    console.print(
        f"at update {half['iteration']} of the fine-tunes: {v['objective']} "
        f"{half['best_mean']:.4g} against {half['nominal_mean']:.4g}, improvement "
        f"{imp['mean']:.1f}%{interval}: {said}",
        highlight=False,
    )


def _print_provenance(record: dict | None) -> None:
    """Where the run was computed (run.json), and every resume that computed differently."""
    if not record or not record.get("started"):
        console.print("computed on: not recorded (the run predates run.json)")
        return
    p = record["started"]
    v = p.get("versions", {})
    console.print(
        f"computed on: {p['cpu']} ({p['cpu_count']} CPUs; {' '.join(p['isa'])}); kernels "
        f"{p['kernels']}, torch {p['torch_capability']}; precision adaptation "
        f"{p.get('adaptation_precision', '-')}, training {p.get('training_precision', '-')}; "
        f"torch threads {p['torch_threads']}, scoring {p['scoring_torch_threads']}\n"
        f"versions: " + ", ".join(f"{k} {x}" for k, x in v.items()),
        highlight=False,
    )
    for i, later in enumerate(record.get("resumed") or [], 1):
        said = "; ".join(later["differences"]) or "same numeric path"
        console.print(f"resume {i} on {later['cpu']}: {said}", highlight=False)


@app.command()
def run(
    file: Path = typer.Argument(..., help="Experiment YAML file."),
    policy: str = typer.Option(None, help="Meta-policy (default: the file's policy:)."),
    out: Path = typer.Option(None, help="Run folder (default: under output.dir)."),
):
    """Optimise, make the report, print the summary."""
    from legforge import workflows

    run_dir, summary = _optimize(file, policy, out, None)
    try:
        result = workflows.report(run_dir)
    except UserError as exc:
        fail(exc)
    _print_summary(summary, run_dir)
    console.print(f"plots: {', '.join(result['plots'])}")
