"""Commands of learning: train, evaluate, compare, render."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.table import Table

from legforge.api.errors import UserError
from legforge.cli import app, console, experiment_file, fail, set_values


@app.command()
def train(
    file: Path = typer.Argument(..., help="Experiment YAML file."),
    mode: str = typer.Option(
        None,
        help="Training algorithm: specialised, naive, fomaml, reptile or a "
        "plugin's (default: the file's training.type).",
    ),
    out: Path = typer.Option(None, help="Run folder (default: under output.dir)."),
    resume: Path = typer.Option(None, help="Continue the run in this folder."),
    iterations: int = typer.Option(None, help="Override training.iterations (e.g. to extend)."),
    sets: list[str] = typer.Option(
        [], "--set", help="Nominal design NAME=VALUE, the design a specialised policy trains on."
    ),
    init_policy: str = typer.Option(
        None, help="Start from this policy (name, checkpoint, run folder): overrides the file's."
    ),
):
    """Train a policy (PPO from rsl-rl; first-order MAML for fomaml), checkpointing as it goes."""
    from legforge import workflows
    from legforge.cli.live import TrainingView

    exp = experiment_file(file)

    def started(run_dir, algorithm) -> None:
        console.print(f"training [bold]{algorithm}[/] policy, run folder {run_dir}")

    try:
        with TrainingView(console, mode or exp.training.type) as view:
            result = workflows.train(
                exp,
                out=out,
                mode=mode,
                iterations=iterations,
                init_policy=init_policy,
                design=set_values(sets),
                resume=resume,
                progress=view.update,
                started=started,
                source=file,
            )
    except UserError as exc:
        fail(exc)
    console.print(f"done: {result['checkpoint']}")


@app.command()
def evaluate(
    policy: str = typer.Option(None, help="Checkpoint path, run folder or shipped policy name."),
    generator: Path = typer.Option(
        None,
        help="Instead of a policy: zero actions (the trajectory generator alone) under this "
        "experiment file's robot, design space and environment.",
    ),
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
    from legforge import workflows

    try:
        result = workflows.evaluate(
            policy,
            set_values(sets),
            terrain=terrain,
            adapt=adapt,
            episodes=episodes,
            seconds=seconds,
            seed=seed,
            robot=robot,
            generator=generator,
        )
    except UserError as exc:
        fail(exc)
    if as_json:
        typer.echo(json.dumps(result, indent=2))
        return
    table = Table(
        "policy",
        "mean reward",
        "vel error m/s",
        "steady vel error m/s",
        "yaw-rate error rad/s",
        "fall rate",
        title=result["policy"],
    )
    rows = [("as trained", result)]
    if "adapted" in result:
        rows.append((f"adapted ({adapt} updates)", result["adapted"]))
    for label, r in rows:
        steady = r["steady_vel_error_mps"]
        table.add_row(
            label,
            f"{r['mean_reward']:.3f}",
            f"{r['vel_error_mps']:.3f}",
            "-" if steady is None else f"{steady:.3f}",
            f"{r['yaw_rate_error_rad_s']:.3f}",
            f"{r['fall_rate']:.1%}",
        )
    console.print(table)
    _print_joints(rows)


def _print_joints(rows: list[tuple[str, dict]]) -> None:
    """How the joints worked, per row of ``evaluate``'s table."""
    for label, r in rows:
        roles = ", ".join(
            f"{role} {tau:.1f} N m, {r['joint_speed_rms_rad_s'][role]:.2f} rad/s"
            for role, tau in r["joint_torque_rms_nm"].items()
        )
        console.print(
            f"{label}: RMS joint torque and speed {roles}; mean positive mechanical power "
            f"{r['mech_power_w']:.0f} W",
            highlight=False,
        )


@app.command()
def compare(
    file: Path = typer.Argument(..., help="Experiment file with a compare: section."),
    out: Path = typer.Option(None, help="Run folder (default: under output.dir)."),
    grid: int = typer.Option(None, help="Grid points per design parameter (compare.grid)."),
    designs: int = typer.Option(
        None, help="Designs drawn by Latin hypercube instead of the grid (compare.designs)."
    ),
    episodes: int = typer.Option(None, help="Episodes per score (compare.episodes)."),
    seeds: int = typer.Option(None, help="Seeds, for intervals per design (compare.seeds)."),
    terrain: str = typer.Option(None, help="NAME[:PRESET], e.g. hills:mid (default: file's)."),
    resume: Path = typer.Option(
        None, help="A compare folder: keep the seeds its compare.json holds, score the rest."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print compare.json instead of tables."),
):
    """Meta vs naive (before and after adaptation) on a grid or drawn designs; meta vs
    specialised. compare.json is written after every seed."""
    from legforge import workflows

    exp = experiment_file(file)
    if resume is not None and out is not None and out != resume:
        fail(UserError(f"compare: --out {out} and --resume {resume} name two folders; give one."))

    def show(i, n, seed, row):
        if as_json:
            return
        last = {k: v[-1] for k, v in row.items() if k != "design"}
        console.print(
            f"[{i}/{n}] seed {seed} design {_design_text(row['design'])}: naive "
            f"{_score_text(last['naive'])} -> {_score_text(last['naive_adapted'])}, meta "
            f"{_score_text(last['meta'])} -> {_score_text(last['meta_adapted'])}",
            highlight=False,
        )

    try:
        result = workflows.compare(
            exp,
            out=resume or out,
            resume=resume is not None,
            terrain=terrain,
            progress=show,
            source=file,
            grid=grid,
            designs=designs,
            episodes=episodes,
            seeds=seeds,
        )
    except UserError as exc:
        fail(exc)
    if as_json:
        print(json.dumps({k: v for k, v in result.items() if k != "run_dir"}, indent=2))
    else:
        _print_compare(result, result["run_dir"])


def _design_text(values) -> str:
    return "(" + ", ".join(f"{v:.2f}" for v in values) + ")"


def _score_text(r) -> str:
    h = r.get("ci95", {}).get("mean_reward")
    pm = f" +- {h:.3f}" if h is not None else ""
    return f"{r['mean_reward']:.3f}{pm} ({r['fall_rate']:.0%} falls)"


def _print_compare(result: dict, out: Path) -> None:
    keys = ("naive", "naive_adapted", "meta", "meta_adapted")
    table = Table(
        "design",
        *(k.replace("_", " ") for k in keys),
        "adaptation gain naive / meta",
        "better",
        title=f"mean reward per step (share of episodes that fell), {len(result['seeds'])} "
        "seed(s), +- the 95% interval",
    )
    for row in result["grid"]:
        gain = " / ".join(
            f"{row['adaptation_gain'][k]['mean_reward']:+.3f}" for k in ("naive", "meta")
        )
        table.add_row(
            _design_text(row["design"]),
            *(_score_text(row[k]) for k in keys),
            gain,
            row["better_after_adaptation"],
        )
    console.print(table)
    for s in result["specialised"]:
        console.print(
            f"at {_design_text(s['design'])}: specialised {_score_text(s['specialised'])}, "
            f"meta adapted {_score_text(s['meta_adapted'])}",
            highlight=False,
        )
    console.print(
        f"after adaptation meta is better at {result['meta_beats_naive_after_adaptation']} "
        f"designs, naive at {result['naive_beats_meta_after_adaptation']} (beyond the interval); "
        f"results in {out}"
    )


@app.command()
def render(
    policy: str = typer.Option(None, help="Checkpoint path, run folder or shipped policy name."),
    robot: str = typer.Option(None, help="Robot (must be the policy's)."),
    sets: list[str] = typer.Option([], "--set", help="Design parameter NAME=VALUE (repeat)."),
    run: Path = typer.Option(
        None, help="An optimisation run folder: its nominal and best designs side by side."
    ),
    terrain: str = typer.Option(None, help="NAME[:PRESET], e.g. steps:mid (default: policy's)."),
    out: Path = typer.Option(..., help="Output file: .mp4 or .gif."),
    seconds: float = typer.Option(4.0, help="Clip length, s."),
    speed: float = typer.Option(0.6, help="Forward command, m/s."),
    width: int = typer.Option(480, help="Width of one clip, pixels (MP4: a multiple of 16)."),
    height: int = typer.Option(352, help="Height, pixels (MP4: a multiple of 16)."),
    fps: int = typer.Option(25, help="Frames per second."),
):
    """Render a clip of a design walking (offscreen, MuJoCo with EGL): a tracking camera,
    the command and the actual velocity on each frame."""
    from legforge import workflows

    try:
        result = workflows.render(
            out,
            policy,
            run=run,
            design=set_values(sets),
            robot=robot,
            terrain=terrain,
            seconds=seconds,
            speed=speed,
            width=width,
            height=height,
            fps=fps,
        )
    except UserError as exc:
        fail(exc)
    which = " (left: nominal, right: best design)" if result["side_by_side"] else ""
    console.print(f"wrote {result['out']}{which}")


@app.command()
def export(
    policy: str = typer.Option(..., help="Checkpoint path, run folder or shipped policy name."),
    sets: list[str] = typer.Option([], "--set", help="Design parameter NAME=VALUE (repeat)."),
    adapt: int = typer.Option(0, help="Adapt to the design with this many PPO updates first."),
    out: Path = typer.Option(..., help="Output ONNX file (its .json sidecar goes beside it)."),
):
    """The policy's actor (normaliser folded in) as ONNX, with a JSON sidecar of its layout."""
    from legforge import workflows

    try:
        sidecar = workflows.export(policy, out, set_values(sets), adapt)
    except UserError as exc:
        fail(exc)
    where = ", ".join(f"{k} = {v:g}" for k, v in sidecar["design"].items())
    adapted = f", adapted with {adapt} updates" if adapt else ""
    console.print(
        f"wrote {out} and {Path(out).with_suffix('.json')} ({sidecar['robot']} at {where}"
        f"{adapted}; {sidecar['observation'][-1]['start'] + sidecar['observation'][-1]['size']} "
        f"observations, {sidecar['action']['size']} actions at {sidecar['control_rate_hz']:g} Hz)",
        highlight=False,
    )


@app.command()
def average(
    checkpoints: list[str] = typer.Argument(
        ..., help="Two or more checkpoints of one training (paths, run folders or shipped names)."
    ),
    out: Path = typer.Option(..., help="Output checkpoint file."),
):
    """One policy from the mean of several checkpoints' networks (late checkpoints of one
    training: their mean earned more than any of them here, MODELS.md)."""
    from legforge import workflows

    try:
        result = workflows.average(checkpoints, out)
    except UserError as exc:
        fail(exc)
    its = [c["iteration"] for c in result["averaged_from"]]
    console.print(
        f"wrote {result['out']}: the mean of {len(its)} checkpoints (iterations "
        f"{min(its)} to {max(its)})",
        highlight=False,
    )
