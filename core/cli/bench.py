"""The benchmarks: ``legforge bench env | train | optimize``."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from legforge.api.errors import UserError
from legforge.cli import bench_app, console, experiment_file, fail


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

    def show(row):
        if not as_json:
            console.print(
                f"{row['num_sims']:5d} sims, {row['threads']} thread(s): "
                f"env {row['env_steps_per_s']:9.0f} steps/s, physics "
                f"{row['physics_steps_per_s']:9.0f} steps/s, ratio {row['ratio']:.2f}"
            )

    try:
        result = _api().bench(
            "env",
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

    if file is not None:
        exp = experiment_file(file)
    else:
        exp = _api().load_experiment(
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
        result = _api().bench("train", exp, iterations, repeats, progress=show)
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


def _api():
    """The Python API (``legforge.workflows``), loaded when a benchmark runs."""
    from legforge import workflows

    return workflows


_FORMS = {"batched": True, "sequential": False, "auto": "auto"}
_FORM_NAMES = {True: "batched", False: "sequential", "auto": "auto"}


def _variants(exp, updates: str | None, precisions: str | None) -> list[dict]:
    """--updates x --precisions as bench_optimize's variants (default: the file's)."""
    chosen = [u.strip() for u in (updates or "").split(",") if u.strip()]
    bad = [u for u in chosen if u not in _FORMS]
    if bad:
        raise UserError(f"--updates: {bad[0]!r} is not one of batched, sequential, auto.")
    batched = [_FORMS[u] for u in chosen] or [exp.adaptation.batched]
    precision = [p.strip() for p in (precisions or "").split(",") if p.strip()]
    precision = precision or [exp.adaptation.precision]
    return [{"batched": b, "precision": p} for p in precision for b in batched]


def _variant_label(m) -> str:
    """What was asked, and what auto resolved to here."""
    precision, form = m["precision"], _FORM_NAMES[m["batched"]]
    if precision == "auto":
        precision = f"auto ({m['precision_run']})"
    if form == "auto":
        form = f"auto ({_FORM_NAMES[m['batched_run']]})"
    return f"{precision} {form}"


@bench_app.command("optimize")
def bench_optimize_cmd(
    file: Path = typer.Argument(..., help="Experiment file (its protocol is measured)."),
    policy: str = typer.Option(None, help="Meta-policy (default: the file's policy:)."),
    population: int = typer.Option(35, help="Candidates in the measured generation."),
    generations: int = typer.Option(30, help="Generations to extrapolate to."),
    updates: str = typer.Option(
        None,
        help="Update forms to compare in this run: batched,sequential,auto (default: the file's).",
    ),
    precisions: str = typer.Option(
        None, help="Precisions to compare in this run: fp32,bf16,auto (default: the file's)."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
):
    """Wall time per candidate (sim / policy / PPO update), floor, full-run extrapolation;
    with --updates / --precisions one generation per combination, the same designs."""

    exp = experiment_file(file)
    try:
        variants = _variants(exp, updates, precisions)

        def show(m):
            if not as_json and len(variants) > 1:
                console.print(
                    f"{_variant_label(m)}: {m['per_candidate_s']:.2f} s per candidate, "
                    f"PPO update {m['per_candidate_split_s']['update']:.2f} s",
                    highlight=False,
                )

        r = _api().bench("optimize", exp, policy, population, generations, show, variants)
    except UserError as exc:
        fail(exc)
    if as_json:
        typer.echo(json.dumps(r, indent=2))
        return
    label = _variant_label
    for m in r["variants"] or []:
        ratio = m["update_vs_first"]  # None where the protocol adapts nothing
        update = f"PPO update {ratio:.2f}x" if ratio is not None else "no PPO update"
        console.print(
            f"{label(m)}: {m['vs_first']:.2f}x the first per candidate, "
            f"{update}; costs within {m['cost_change_vs_first']:.1e}",
            highlight=False,
        )
    s, f = r["per_candidate_split_s"], r["floor_per_candidate_s"]
    console.print(
        f"one generation of {r['population']} ({label(r)}): {r['generation_s']:.1f} s, "
        f"{r['per_candidate_s']:.2f} s per candidate (sim {s['sim']:.2f}, policy "
        f"{s['policy']:.2f}, PPO update {s['update']:.2f}); optimiser and bookkeeping "
        f"{r['bookkeeping_share']:.2%}\n"
        f"floor per candidate {f['total']:.2f} s (physics {f['physics']:.2f} at "
        f"{r['physics_steps_per_s']:.0f} steps/s, PPO update {f['ppo_update']:.2f}); "
        f"{r['above_floor']:.2f}x the floor, {r['above_physics_floor']:.2f}x the physics alone\n"
        f"{r['generations']} x {r['population']} candidates: {r['full_run_h']:.2f} h here",
        highlight=False,
    )


@bench_app.command("executors")
def bench_executors_cmd(
    file: Path = typer.Argument(..., help="Experiment file (its protocol is measured)."),
    policy: str = typer.Option(None, help="Meta-policy (default: the file's policy:)."),
    population: int = typer.Option(8, help="Candidates in the measured generation."),
    repeats: int = typer.Option(3, help="Timed generations per executor (median)."),
    workers: str = typer.Option("1,2", help="Worker counts."),
    executors: str = typer.Option("process,ray", help="Executors besides local."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
):
    """A generation on local, process and ray executors: time, overhead, same costs."""

    exp = experiment_file(file)

    def show(row):
        if not as_json:
            console.print(
                f"{row['executor']:8s} {row['workers']} worker(s): generation "
                f"{row['generation_s']:6.2f} s (start {row['start_s']:.1f} s)",
                highlight=False,
            )

    try:
        r = _api().bench(
            "executors",
            exp,
            policy,
            population,
            repeats,
            tuple(int(w) for w in workers.split(",")),
            tuple(e for e in executors.split(",") if e),
            progress=show,
        )
    except UserError as exc:
        fail(exc)
    if as_json:
        typer.echo(json.dumps(r, indent=2))
        return
    console.print(
        f"[bold]{r['population']} candidates, {r['per_candidate_s_local']:.2f} s each on local "
        f"({r['cpus']} CPUs):[/]"
    )
    for row in r["rows"]:
        extra = ""
        if "overhead_share" in row:
            extra = (
                f", overhead {row['overhead_per_candidate_s'] * 1000:+.0f} ms per candidate "
                f"({row['overhead_share']:+.1%})"
            )
        console.print(
            f"  {row['executor']:8s} x{row['workers']}: {row['speedup_vs_local']:.2f}x local"
            f"{extra}, same costs: {'yes' if row['same_costs_as_local'] else 'NO'}",
            highlight=False,
        )


@bench_app.command("learn")
def bench_learn_cmd(
    file: Path = typer.Argument(..., help="Experiment file whose training section is the recipe."),
    samples: int = typer.Option(10_000_000, help="Training samples to run from scratch."),
    points: int = typer.Option(10, help="Evenly spaced points of the curve that are scored."),
    episodes: int = typer.Option(32, help="Episodes scored at each point (nominal design)."),
    seconds: float = typer.Option(10.0, help="Episode length when scoring, s."),
    png: Path = typer.Option(None, help="Write the learning curve to this PNG."),
    out: Path = typer.Option(None, help="Keep the trained policy in this run folder."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
):
    """A training recipe's learning curve: tracking errors and falls against samples and time."""

    exp = experiment_file(file)
    if samples < 1 or points < 1 or episodes < 1 or seconds <= 0:
        fail(UserError("--samples, --points and --episodes must be positive, --seconds too."))

    def show(row):
        if not as_json:
            steady = row["steady_vel_error_mps"]
            console.print(
                f"{row['samples']:>11,d} samples, {row['train_wall_s']:7.0f} s: reward "
                f"{row['mean_reward']:.3f}, vel error {row['vel_error_mps']:.3f} m/s, steady "
                f"{'-' if steady is None else f'{steady:.3f}'} m/s, yaw "
                f"{row['yaw_rate_error_rad_s']:.3f} rad/s, falls {row['fall_rate']:.0%}",
                highlight=False,
            )

    try:
        result = _api().bench(
            "learn", exp, samples, points, episodes, seconds, png, out, progress=show
        )
    except UserError as exc:
        fail(exc)
    if as_json:
        typer.echo(json.dumps(result, indent=2))
        return
    for threshold, hit in result["reached_steady_error_mps"].items():
        console.print(
            f"steady error <= {threshold} m/s: "
            + (
                f"{hit['samples']:,d} samples, {hit['train_wall_s']:.0f} s"
                if hit
                else "not reached"
            ),
            highlight=False,
        )


@bench_app.command("numerics")
def bench_numerics_cmd(
    file: Path = typer.Argument(..., help="Experiment file (its protocol is measured)."),
    policy: str = typer.Option(None, help="Meta-policy (default: the file's policy:)."),
    population: int = typer.Option(8, help="Candidates in each measured generation."),
    repeats: int = typer.Option(3, help="Processes per path (the median is reported)."),
    paths: str = typer.Option(
        "pinned fp32,native fp32,native bf16",
        help="Numeric paths, comma-separated (also: pinned fp32 spinning, native fp32 1 thread).",
    ),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
):
    """Speed and costs of the numeric paths (kernels pinned to AVX2 or native; fp32 or
    bf16 adaptation), each in its own process, on the same designs and seed."""

    experiment_file(file)  # a clear error for a bad file, before any process starts

    def show(r, path, m):
        if not as_json:
            console.print(f"repeat {r}, {path}: {m['per_candidate_s']:.2f} s per candidate")

    try:
        chosen = tuple(p.strip() for p in paths.split(",") if p.strip())
        result = _api().bench("numerics", file, policy, population, repeats, chosen, show)
    except UserError as exc:
        fail(exc)
    if as_json:
        typer.echo(json.dumps(result, indent=2))
        return
    console.print(f"on {_api().cpu()}, {population} candidates, median of {repeats}:")
    for row in result["paths"]:
        same = "repeatable" if row["repeatable"] else "NOT repeatable"
        console.print(
            f"{row['path']}: {row['per_candidate_s']:.2f} s per candidate "
            f"({row['speed_vs_first']:.2f}x the first; PPO update {row['update_s']:.2f} s), "
            f"{same}, costs within {row['cost_change_vs_first']:.1e} of the first",
            highlight=False,
        )
