"""The ``legforge`` command line."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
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


@app.command()
def describe(
    robot: str = typer.Argument(..., help="Robot plugin name."),
    sets: list[str] = typer.Option([], "--set", help="Design parameter NAME=VALUE (repeat)."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
):
    """The built design as a user checks it: masses, link lengths, joint limits."""
    import numpy as np

    from legforge.builders import parse_sets, robot_dims
    from legforge.gait import LegGeometry
    from legforge.model_factory import ModelFactory
    from legforge.model_factory import describe as describe_model

    try:
        bot, dims = robot_dims(robot)
        values = parse_sets(sets, dims, robot)
    except UserError as exc:
        fail(exc)
    factory = ModelFactory(bot, dims, ground=None)
    design = np.array([values.get(d.name, d.nominal) for d in dims])
    model = factory.model(design)
    pose = bot.default_joint_pos().reshape(1, 4, 3)
    foot_radius = float(model.geom_size[model.geom("LF_foot").id, 0])
    height = float(LegGeometry.from_models([model]).standing_height(pose, foot_radius)[0])
    info = describe_model(model, standing_height_m=height)
    info = {
        "robot": robot,
        "design": dict(zip([d.name for d in dims], design.tolist(), strict=True)),
        **info,
    }
    if as_json:
        typer.echo(json.dumps(info, indent=2))
        return
    console.print(
        f"[bold]{robot}[/]  " + ", ".join(f"{k} = {v:g}" for k, v in info["design"].items())
    )
    console.print(
        f"total mass {info['total_mass_kg']:.2f} kg, base {info['base_mass_kg']:.2f} kg, "
        f"standing height {height:.3f} m (HAA joints above flat ground)"
    )
    legs = Table("leg", "thigh m", "shank m", "hip kg", "thigh kg", "shank kg", "foot kg")
    for leg, d in info["legs"].items():
        legs.add_row(
            leg,
            *(
                f"{d[k]:.3f}"
                for k in (
                    "thigh_length_m",
                    "shank_length_m",
                    "hip_mass_kg",
                    "thigh_mass_kg",
                    "shank_mass_kg",
                    "foot_mass_kg",
                )
            ),
        )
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


@bench_app.command("env")
def bench_env_cmd(
    robot: str = typer.Option("custom_quadruped", help="Robot plugin name."),
    terrain: str = typer.Option("flat", help="Terrain plugin name."),
    sims: str = typer.Option("64,256,1024", help="Numbers of simulations."),
    threads: str = typer.Option("1,2", help="Thread counts."),
    steps: int = typer.Option(25, help="Control steps per repeat."),
    repeats: int = typer.Option(5, help="Repeats (the median is reported)."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
):
    """BatchEnv steps/s with random actions vs the raw physics rate of the same batch."""
    from legforge.bench import bench_env

    def show(row):
        if not as_json:
            console.print(
                f"{row['num_sims']:5d} sims, {row['threads']} thread(s): "
                f"env {row['env_steps_per_s']:9.0f} steps/s, physics "
                f"{row['physics_steps_per_s']:9.0f} steps/s, ratio {row['ratio']:.2f}"
            )

    try:
        result = bench_env(
            robot,
            terrain,
            tuple(int(s) for s in sims.split(",")),
            tuple(int(t) for t in threads.split(",")),
            steps,
            repeats,
            progress=show,
        )
    except UserError as exc:
        fail(exc)
    if as_json:
        typer.echo(json.dumps(result, indent=2))
    else:
        at = result["at"]
        console.print(
            f"[bold]{robot} on {terrain}, {at['num_sims']} sims, {at['threads']} threads:[/] "
            f"{result['env_steps_per_s']:.0f} env steps/s, "
            f"{result['physics_steps_per_s']:.0f} physics control steps/s "
            f"(4 substeps), ratio {result['ratio']:.2f}"
        )


@bench_app.command("train")
def bench_train_cmd(
    file: Path = typer.Argument(None, help="Experiment file (default: paper settings, flat)."),
    iterations: int = typer.Option(3, help="PPO iterations per naive repeat."),
    repeats: int = typer.Option(3, help="Repeats (the median is reported)."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
):
    """Training samples/s (naive, meta) split into sim / policy / update; one adaptation's time."""
    from legforge.bench import bench_train
    from legforge.config import experiment_model

    if file is not None:
        exp = _experiment(file)
    else:
        exp = experiment_model().model_validate(
            {
                "robot": {
                    "type": "custom_quadruped",
                    "design": [{"type": "thigh_length_scale"}, {"type": "shank_length_scale"}],
                },
                "terrain": {"type": "flat"},
                "objective": {"type": "C_v"},
            }
        )

    def show(mode, r):
        if not as_json:
            busy = r["sim_s"] + r["policy_s"] + r["update_s"]
            console.print(
                f"{mode:5s}: {r['samples_per_s']:7.0f} samples/s; sim {r['sim_s'] / busy:.0%}, "
                f"policy {r['policy_s'] / busy:.0%}, update {r['update_s'] / busy:.0%}"
            )

    try:
        result = bench_train(exp, iterations, repeats, progress=show)
    except UserError as exc:
        fail(exc)
    if as_json:
        typer.echo(json.dumps(result, indent=2))
        return
    a = result["adaptation"]
    console.print(
        f"env alone: {result['env_steps_per_s']:.0f} steps/s at {result['num_envs']} sims; "
        f"naive training {result['naive']['ratio_to_env']:.0%} of it, "
        f"meta {result['meta']['ratio_to_env']:.0%}\n"
        f"one adaptation (U={a['updates']}, T={a['steps_per_env']}, N={a['num_envs']}): "
        f"{a['wall_s']:.1f} s"
    )


@app.command()
def render(
    policy: str = typer.Option(..., help="Checkpoint path, run folder or shipped policy name."),
    robot: str = typer.Option(None, help="Robot (must be the policy's)."),
    sets: list[str] = typer.Option([], "--set", help="Design parameter NAME=VALUE (repeat)."),
    out: Path = typer.Option(..., help="Output GIF file."),
    seconds: float = typer.Option(4.0, help="Clip length, s."),
    speed: float = typer.Option(0.6, help="Forward command, m/s."),
):
    """Render a short clip of a design walking (offscreen, MuJoCo with EGL)."""
    from legforge.builders import parse_sets
    from legforge.policy import design_with, load_policy
    from legforge.render import render_gif

    try:
        pol = load_policy(policy)
        if robot is not None and robot != pol.experiment.robot.type:
            raise UserError(f"--robot {robot}: the policy is for '{pol.experiment.robot.type}'.")
        from legforge.builders import design_dims

        dims = design_dims(pol.experiment)
        design = design_with(dims, parse_sets(sets, dims, pol.experiment.robot.type))
        path = render_gif(pol, design, out, seconds=seconds, command=(speed, 0.0, 0.0))
    except UserError as exc:
        fail(exc)
    console.print(f"wrote {path}")


@app.command()
def compare(
    file: Path = typer.Argument(..., help="Experiment file with a compare: section."),
    out: Path = typer.Option(None, help="Run folder (default: under output.dir)."),
):
    """Meta vs naive (before and after adaptation) on a grid; meta vs specialised."""
    import time

    from legforge.compare import run_compare

    exp = _experiment(file)
    out = out or Path(exp.output.dir).expanduser() / (
        exp.output.name or f"{file.stem}-compare-{time.strftime('%Y%m%d-%H%M%S')}"
    )

    def show(i, n, row):
        console.print(
            f"[{i}/{n}] design {row['design']}: naive {row['naive']['mean_reward']:.3f} -> "
            f"{row['naive_adapted']['mean_reward']:.3f}, meta {row['meta']['mean_reward']:.3f} "
            f"-> {row['meta_adapted']['mean_reward']:.3f}",
            highlight=False,
        )

    try:
        result = run_compare(exp, out, progress=show)
    except UserError as exc:
        fail(exc)
    table = Table(
        "design", "naive", "naive adapted", "meta", "meta adapted", title="mean reward per step"
    )
    for row in result["grid"]:
        table.add_row(
            ", ".join(f"{v:.2f}" for v in row["design"]),
            *(
                f"{row[k]['mean_reward']:.3f}"
                for k in ("naive", "naive_adapted", "meta", "meta_adapted")
            ),
        )
    console.print(table)
    for s in result["specialised"]:
        console.print(
            f"at {s['design']}: specialised {s['specialised']['mean_reward']:.3f}, "
            f"meta adapted {s['meta_adapted']['mean_reward']:.3f}",
            highlight=False,
        )
    console.print(
        f"meta beats naive after adaptation at "
        f"{result['meta_beats_naive_after_adaptation']} designs; results in {out}"
    )


@bench_app.command("optimize")
def bench_optimize_cmd(
    file: Path = typer.Argument(..., help="Experiment file (its protocol is measured)."),
    policy: str = typer.Option(None, help="Meta-policy (default: the file's policy:)."),
    population: int = typer.Option(35, help="Candidates in the measured generation."),
    generations: int = typer.Option(30, help="Generations to extrapolate to."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
):
    """Wall time per candidate (sim / policy / PPO update), floor, full-run extrapolation."""
    from legforge.bench import bench_optimize

    exp = _experiment(file)
    try:
        r = bench_optimize(exp, policy, population, generations)
    except UserError as exc:
        fail(exc)
    if as_json:
        typer.echo(json.dumps(r, indent=2))
        return
    s, f = r["per_candidate_split_s"], r["floor_per_candidate_s"]
    console.print(
        f"one generation of {r['population']}: {r['generation_s']:.1f} s, "
        f"{r['per_candidate_s']:.2f} s per candidate (sim {s['sim']:.2f}, policy "
        f"{s['policy']:.2f}, PPO update {s['update']:.2f}); optimiser and bookkeeping "
        f"{r['bookkeeping_share']:.2%}\n"
        f"floor per candidate {f['total']:.2f} s (physics {f['physics']:.2f} at "
        f"{r['physics_steps_per_s']:.0f} steps/s, PPO update {f['ppo_update']:.2f}); "
        f"{r['above_floor']:.2f}x the floor\n"
        f"{r['generations']} x {r['population']} candidates: {r['full_run_h']:.2f} h here",
        highlight=False,
    )


def _print_summary(summary: dict, run_dir: Path) -> None:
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


def _optimize(file: Path, policy, out, resume) -> tuple[Path, dict]:
    from legforge.live import OptimizeView
    from legforge.optimization import default_run_dir
    from legforge.optimization import optimize as run_optimize

    exp = _experiment(file)
    run_dir = Path(resume) if resume else (out or default_run_dir(exp, file, "optimize"))
    console.print(f"optimising {exp.robot.type} for {exp.objective.type}; run folder {run_dir}")
    try:
        with OptimizeView(console, exp.design_names, exp.objective.type) as view:
            summary = run_optimize(
                exp, run_dir, policy=policy, resume=resume is not None, progress=view.update
            )
    except UserError as exc:
        fail(exc)
    return run_dir, summary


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
):
    """Score every design of a grid for several objectives in one batch evaluation."""
    from legforge.optimization import costmap as run_costmap
    from legforge.optimization import default_run_dir
    from legforge.report import report as make_report

    exp = _experiment(file)
    try:
        nx, _, ny = grid.lower().partition("x")
        size = (int(nx), int(ny))
    except ValueError:
        fail(UserError(f"--grid {grid}: write NxM, e.g. 12x12."))
    run_dir = out or default_run_dir(exp, file, "costmap")
    names = [n.strip() for n in objectives.split(",") if n.strip()]
    try:
        from legforge.registry import get_registry

        for n in names:
            get_registry().get("objectives", n)
        data = run_costmap(
            exp,
            run_dir,
            size,
            policy=policy,
            objectives=names,
            progress=lambda d, t: console.print(f"{d}/{t} designs scored"),
        )
        result = make_report(run_dir)
    except UserError as exc:
        fail(exc)
    for name in data["objectives"]:
        values = np.array(data["costs"][name])
        iy, ix = np.unravel_index(np.argmin(values), values.shape)
        console.print(
            f"{name}: lowest {values.min():.4g} at {data['names'][0]} = "
            f"{data['axes'][0][ix]:.3f}, {data['names'][1]} = {data['axes'][1][iy]:.3f}",
            highlight=False,
        )
    console.print(f"plots: {', '.join(result['plots'])}")


@app.command()
def report(
    run_dir: Path = typer.Argument(..., help="A run folder of optimize or costmap."),
    costmap_dir: Path = typer.Option(None, "--costmap", help="A costmap run to draw under."),
):
    """Tables and plots from a run folder."""
    from legforge.report import report as make_report

    try:
        result = make_report(run_dir, costmap_dir)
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
    console.print(f"plots: {', '.join(result['plots'])}")


@app.command()
def run(
    file: Path = typer.Argument(..., help="Experiment YAML file."),
    policy: str = typer.Option(None, help="Meta-policy (default: the file's policy:)."),
    out: Path = typer.Option(None, help="Run folder (default: under output.dir)."),
):
    """Optimise, make the report, print the summary."""
    from legforge.report import report as make_report

    run_dir, summary = _optimize(file, policy, out, None)
    try:
        result = make_report(run_dir)
    except UserError as exc:
        fail(exc)
    _print_summary(summary, run_dir)
    console.print(f"plots: {', '.join(result['plots'])}")


def _experiment(file: Path):
    from legforge.loader import load_experiment

    try:
        return load_experiment(file)
    except UserError as exc:
        fail(exc)


@app.command()
def train(
    file: Path = typer.Argument(..., help="Experiment YAML file."),
    mode: str = typer.Option(None, help="specialised, naive or meta (default: the file's)."),
    out: Path = typer.Option(None, help="Run folder (default: under output.dir)."),
    resume: Path = typer.Option(None, help="Continue the run in this folder."),
):
    """Train a policy (PPO from rsl-rl; MAML for meta), checkpointing as it goes."""
    from legforge.live import TrainingView
    from legforge.training import open_run
    from legforge.training import train as run_training

    exp = _experiment(file)
    mode = mode or exp.training.mode
    try:
        run_dir, payload = open_run(exp, mode, file, out, resume)
        console.print(f"training [bold]{mode}[/] policy, run folder {run_dir}")
        with TrainingView(console, mode) as view:
            last = run_training(exp, mode, run_dir, resume=payload, progress=view.update)
    except UserError as exc:
        fail(exc)
    console.print(f"done: {last}")


@app.command()
def evaluate(
    policy: str = typer.Option(..., help="Checkpoint path, run folder or shipped policy name."),
    robot: str = typer.Option(None, help="Robot (must be the policy's)."),
    sets: list[str] = typer.Option([], "--set", help="Design parameter NAME=VALUE (repeat)."),
    terrain: str = typer.Option(None, help="NAME[:PRESET], e.g. hills:mid (default: policy's)."),
    adapt: int = typer.Option(0, help="Also evaluate after this many adaptation updates."),
    episodes: int = typer.Option(100, help="Episodes (one per simulation)."),
    seconds: float = typer.Option(20.0, help="Episode length, s."),
    seed: int = typer.Option(0, help="Seed of commands, terrain and resets."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
):
    """Reward, velocity tracking error and fall rate of a policy on one design."""
    from legforge.evaluation import evaluate_command

    try:
        result = evaluate_command(policy, robot, sets, terrain, adapt, episodes, seconds, seed)
    except UserError as exc:
        fail(exc)
    if as_json:
        typer.echo(json.dumps(result, indent=2))
        return
    table = Table("policy", "mean reward", "vel error m/s", "fall rate", title=result["policy"])
    rows = [("as trained", result)]
    if "adapted" in result:
        rows.append((f"adapted ({adapt} updates)", result["adapted"]))
    for label, r in rows:
        table.add_row(
            label, f"{r['mean_reward']:.3f}", f"{r['vel_error_mps']:.3f}", f"{r['fall_rate']:.1%}"
        )
    console.print(table)


def main() -> None:
    try:
        app()
    except UserError as exc:  # raised outside a command's own handler
        print_error(exc)
        sys.exit(2)


if __name__ == "__main__":
    main()
