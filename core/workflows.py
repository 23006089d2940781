"""legforge from Python: the command line's jobs as functions that return plain data.

    import legforge

    exp = legforge.load_experiment("examples/quickstart.yaml")  # or a dict
    result = legforge.optimize(exp, out="~/legforge-runs/qs")
    result["best_design"], result["best_cost"], len(result["evaluations"])

Every function validates what it is given exactly as the command line does, writes the
same run folder, and returns that folder's contents as Python objects. ``progress``
arguments take the callbacks the live views use (optional).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from legforge.api.errors import ExperimentError, UserError, given, option
from legforge.config.loader import load_experiment as _load_file
from legforge.config.loader import validate_experiment
from legforge.config.overrides import apply_training_options, checked_design, with_terrain
from legforge.config.schema import Experiment
from legforge.runs.folder import RunFolder


def load_experiment(source: str | Path | dict[str, Any]) -> Experiment:
    """An experiment from a YAML file or a dict with the same sections, validated."""
    if isinstance(source, dict):
        return validate_experiment(source, Path("<dict>"))
    return _load_file(Path(source).expanduser())


def _experiment(exp: Experiment | str | Path | dict) -> Experiment:
    return exp if isinstance(exp, Experiment) else load_experiment(exp)


def _run_dir(exp: Experiment, job: str, out, source=None) -> Path:
    """The job's run folder: ``out``, or under ``output.dir`` named after ``source`` (the
    experiment's file; ``python`` for an experiment made in Python), the job and the time."""
    where = Path(out).expanduser() if out else None
    return RunFolder.named(exp.output, Path(source or "python"), job, where).path


def optimize(
    exp: Experiment | str | Path | dict,
    *,
    out: str | Path | None = None,
    policy: str | None = None,
    resume: bool = False,
    progress=None,
    started=None,
    source: str | Path | None = None,
) -> dict:
    """The design optimisation; its ``summary.json`` with the run folder and every evaluation.
    ``resume``: go on with the run in ``out``; ``started(run_dir)``: called once every check
    that can refuse the run has passed; ``source``: the file the run folder is named after."""
    from legforge.design.optimization import optimize as run

    exp = _experiment(exp)
    run_dir = _run_dir(exp, "optimize", out, source)
    summary = run(
        exp,
        run_dir,
        policy=policy,
        resume=resume,
        progress=progress,
        started=(lambda: started(run_dir)) if started else None,
    )
    folder = RunFolder(run_dir)
    return {**summary, "run_dir": str(run_dir), "evaluations": folder.read_evaluations()}


def costmap(
    exp: Experiment | str | Path | dict,
    grid: tuple[int, int] = (12, 12),
    *,
    objectives: list[str] | None = None,
    out: str | Path | None = None,
    policy: str | None = None,
    progress=None,
    source: str | Path | None = None,
    resume: bool = False,
) -> dict:
    """Every design of a grid scored for several objectives; ``costmap.json``'s contents.
    ``resume``: go on with the map in ``out``, scoring only the cells it has not recorded."""
    from legforge.api.registry import get_registry
    from legforge.design.costmap import costmap as run

    exp = _experiment(exp)
    for name in objectives or ():
        get_registry().get("objectives", name)  # an unknown name: before any folder
    run_dir = _run_dir(exp, "costmap", out, source)
    data = run(
        exp, run_dir, grid, policy=policy, objectives=objectives, progress=progress, resume=resume
    )
    return {**data, "run_dir": str(run_dir)}


def compare(
    exp: Experiment | str | Path | dict,
    *,
    out: str | Path | None = None,
    resume: bool = False,
    terrain: str | None = None,
    progress=None,
    source: str | Path | None = None,
    **options,
) -> dict:
    """Meta against naive (and specialised) policies, as ``legforge compare``:
    ``compare.json``'s contents and the folder; ``resume`` keeps the seeds ``out`` holds.
    ``options``: keys of the ``compare`` section (``grid``, ``designs``, ``episodes``,
    ``seeds``); ``terrain``: ``NAME[:PRESET]`` instead of the file's."""
    from legforge.config.overrides import override
    from legforge.design.compare import run_compare

    exp = _experiment(exp)
    for key, value in options.items():
        if value is not None:
            exp = override(exp, {"compare": {key: value}}, (key, value))
    exp = with_terrain(exp, terrain)
    if resume and out is None:
        raise UserError(f"compare {option('resume')}: give the folder whose seeds to keep.")
    run_dir = _run_dir(exp, "compare", out, source)
    return {**run_compare(exp, run_dir, progress=progress, resume=resume), "run_dir": str(run_dir)}


def train(
    exp: Experiment | str | Path | dict,
    *,
    out: str | Path | None = None,
    mode: str | None = None,
    iterations: int | None = None,
    init_policy: str | None = None,
    design: dict[str, float] | None = None,
    resume: str | Path | None = None,
    progress=None,
    started=None,
    source: str | Path | None = None,
) -> dict:
    """Train a policy; the last checkpoint's path and the rows of ``train.jsonl``.
    ``mode``: another training algorithm; ``init_policy``: the policy to start from;
    ``design``: the nominal design ``{name: value}`` (a specialised policy's);
    ``resume``: a run folder to go on with; ``started(run_dir, algorithm)``: called once
    the run is built."""
    import json

    from legforge.learn.training import open_run
    from legforge.learn.training import train as run

    exp = apply_training_options(
        _experiment(exp), mode=mode, iterations=iterations, init_policy=init_policy, design=design
    )
    out = Path(out).expanduser() if out else None
    resume = Path(resume).expanduser() if resume else None
    run_dir, payload = open_run(exp, Path(source or "python"), out, resume)
    hook = (lambda: started(run_dir, exp.training.type)) if started else None
    last = run(exp, run_dir, resume=payload, progress=progress, started=hook)
    rows = [json.loads(line) for line in (run_dir / "train.jsonl").read_text().splitlines()]
    return {"run_dir": str(run_dir), "checkpoint": str(last), "rows": rows}


def _design(policy, design: dict[str, float] | None) -> np.ndarray:
    from legforge.learn.policy import design_with
    from legforge.sim.builders import design_dims

    exp = policy.experiment
    dims = design_dims(exp)
    return design_with(dims, checked_design(design or {}, dims, exp.robot.type, "design_values"))


def evaluate(
    policy: str | None,
    design: dict[str, float] | None = None,
    *,
    terrain: str | None = None,
    adapt: int = 0,
    episodes: int = 100,
    seconds: float = 20.0,
    seed: int = 0,
    robot: str | None = None,
    generator: str | Path | None = None,
) -> dict:
    """``legforge evaluate``: a policy on a design (default nominal), before and after
    ``adapt`` adaptation updates: reward, velocity errors, yaw-rate error, falls.
    ``generator``: instead of a policy, an experiment file whose trajectory generator
    walks alone (zero actions); ``robot``: the robot it must be for."""
    from legforge.learn.evaluation import evaluate_command

    return evaluate_command(
        policy, robot, design or {}, terrain, adapt, episodes, seconds, seed, generator,
        where="design_values",
    )  # fmt: skip


def adapt(policy: str, design: dict[str, float] | None = None, updates: int | None = None) -> dict:
    """The policy's weights adapted to ``design`` the way its training algorithm adapts
    (``TrainingAlgorithm.adapt``; the built-ins: ``updates`` PPO updates, default the
    policy's own); ``{"actor": ..., "critic": ...}`` and the reward of each update."""
    from legforge.learn.adaptation import Adapter
    from legforge.learn.policy import load_policy, simulated
    from legforge.sim.builders import model_factory

    pol = load_policy(policy)
    exp = simulated(pol)
    adapter = Adapter(
        model_factory(exp),
        exp.training,
        exp.adaptation,
        exp.evaluation.commands,
        environment=exp.environment,
        backend=exp.backend,
    )
    weights, stats = adapter.adapt(pol.weights, _design(pol, design), updates, pol.algorithm)
    return {
        "actor": weights["actor"],
        "critic": weights["critic"],
        "adaptation_reward": [s.mean_reward for s in stats],
    }


def export(
    policy: str, out: str | Path, design: dict[str, float] | None = None, adapt: int = 0
) -> dict:
    """``legforge export``: the actor as ONNX at ``out`` and its JSON sidecar (returned)."""
    from legforge.learn.export import export_onnx
    from legforge.learn.policy import load_policy

    pol = load_policy(policy)
    if adapt < 0:
        raise UserError(f"adapt {adapt}: give 0 (no adaptation) or more updates.")
    return export_onnx(pol, _design(pol, design), Path(out).expanduser(), adapt)


def verify(
    run: str | Path,
    iterations: int = 100,
    seeds: int | None = None,
    progress=None,
    *,
    design: dict[str, float] | None = None,
    against: dict[str, float] | None = None,
    objective: str | None = None,
) -> dict:
    """``legforge verify``: a policy fine-tuned at the run's best and at its nominal design
    (``iterations`` PPO updates each), both scored on fresh seeds (default
    ``evaluation.verify_seeds``); ``verify.json``'s contents. ``progress(label, report)``
    after each update of each fine-tune. ``design`` / ``against`` ``{name: value}`` (the
    others nominal): another design in the best's / the nominal's place (both: any two
    designs of a run or a cost map's folder); ``objective``: scored under it instead."""
    from legforge.design.verify import verify as run_verify

    return run_verify(
        Path(run).expanduser(), iterations, seeds, progress, design, against, objective
    )


def sensitivity(
    run: str | Path,
    *,
    vary: list[str] | None = None,
    standard: bool = True,
    out: str | Path | None = None,
    seeds: int | None = None,
    updates: int | None = None,
    objective: str | None = None,
    grid: int = 5,
    step: float = 0.05,
    progress=None,
) -> dict:
    """``legforge sensitivity``: the run's (or cost map's) best, nominal and runner-up
    designs and the best's neighbours (a map: a ``grid`` x ``grid`` grid) rescored under
    each changed assumption (the standard set, unless ``standard`` is False, and ``vary``:
    ``KEY=V1,V2`` options) on fresh seeds; ``sensitivity.json``'s contents, with the
    tornado chart (``chart``), written to ``out`` (default: the run's folder).
    ``progress(done, total, record)`` after each assumption."""
    from legforge.design.sensitivity import parse_vary, standard_set, subject
    from legforge.design.sensitivity import sensitivity as rescore

    folder = Path(run).expanduser()
    chosen = parse_vary(vary or [])
    if standard:
        exp = subject(folder, seeds=seeds, updates=updates, objective=objective, grid=grid).exp
        chosen = standard_set(exp) + chosen
    if not chosen:
        raise UserError("sensitivity: no assumption to vary; drop --no-standard or add --vary.")
    where = Path(out).expanduser() if out else folder
    return rescore(
        folder, chosen, where, progress, seeds=seeds, updates=updates, objective=objective,
        grid=grid, step=step,
    )  # fmt: skip


def export_design(run: str | Path, out: str | Path, design: str = "best") -> dict:
    """``legforge export-design``: the run's ``best`` (or ``nominal``) robot written to
    ``out`` as a standalone MJCF file; returns the design's values by name."""
    from legforge.design.export_design import export_design as write_design

    return write_design(Path(run).expanduser(), Path(out).expanduser(), design)


def average(checkpoints: list[str | Path], out: str | Path) -> dict:
    """``legforge average``: the mean of several checkpoints' networks saved at ``out``;
    returns where it came from (``out``, ``averaged_from``: each checkpoint's path and
    iteration)."""
    from legforge.learn.checkpoints import average_checkpoints, save_checkpoint

    averaged = average_checkpoints(list(checkpoints))
    path = Path(out).expanduser()
    path.parent.mkdir(parents=True, exist_ok=True)
    save_checkpoint(path, averaged)
    return {"out": str(path), "averaged_from": averaged["averaged_from"]}


def terrain(exp: Experiment, spec: str) -> Experiment:
    """The experiment on another terrain, ``NAME[:PRESET]`` (as ``--terrain``)."""
    return with_terrain(exp, spec)


def plugins() -> dict[str, list[dict]]:
    """Every installed plugin by kind: ``name``, ``distribution``, ``description``."""
    from legforge.api.registry import KINDS, get_registry

    kinds = get_registry().kinds
    return {
        kind: [
            {"name": i.name, "distribution": i.distribution, "description": i.description}
            for i in sorted(kinds[kind].values(), key=lambda i: i.name)
        ]
        for kind in KINDS
    }


def validate(file: str | Path) -> dict:
    """``legforge validate``: the file checked, what it optimises, and the policy that
    scores it (``policy``, or ``no_policy``: why none does, where the file names none)."""
    from legforge.learn.policy import AUTO, resolve

    exp = load_experiment(file)
    found = {"policy": None, "no_policy": None}
    try:  # the policy it names (or the one that fits) must fit it, and it the policy
        policy, _ = resolve(exp, source=str(file))
        found["policy"] = Path(policy.path).stem
    except UserError as exc:
        if exp.policy not in (None, AUTO):
            raise UserError(f"{file}, key policy ({exp.policy}): {exc}") from None
        found["no_policy"] = str(exc)
    return {
        "file": str(file),
        "robot": exp.robot.type,
        "design": [
            {"name": d.name, "low": d.low, "high": d.high, "nominal": d.nominal}
            for d in exp.robot.design
        ],
        "terrain": exp.terrain.type,
        "objectives": exp.objective_names,
        "optimizer": exp.optimizer.type,
        "executor": exp.executor.type,
        "seed": exp.seed,
        **found,
    }


def schema(markdown: bool = False) -> dict | str:
    """The experiment format as a JSON schema, every installed plugin's options included;
    ``markdown``: the reference page (docs/experiment-files.md) instead."""
    from legforge.config.schema import experiment_model

    schema = experiment_model().model_json_schema()
    if markdown:
        from legforge.config.reference import markdown as reference

        return reference(schema)
    return schema


def describe(robot: str, design: dict[str, float] | None = None) -> dict:
    """``legforge describe``: a design as built (masses, link lengths, joint limits,
    armature, standing height). ``robot``: a robot plugin's name, or an experiment file
    (its robot and design space); ``design``: ``{name: value}``, the others nominal."""
    from legforge.sim.builders import described, experiment_robot_dims, robot_dims

    if str(robot).endswith((".yaml", ".yml")):
        bot, dims = experiment_robot_dims(load_experiment(robot))
        label = f"{bot.name} ({robot})"
    else:
        (bot, dims), label = robot_dims(robot), robot
    values = checked_design(design or {}, dims, label, "design_values")
    return {"robot": label, **described(bot, dims, values)}


def policies(name: str | None = None) -> list[dict] | dict:
    """The shipped policies' cards (``name``: one whole card)."""
    from legforge.learn.cards import describe as card
    from legforge.learn.cards import shipped_names

    return card(name) if name else [card(n) for n in shipped_names()]


def policies_table() -> str:
    """MODELS.md's table of shipped policies, as markdown."""
    from legforge.learn.cards import markdown_table

    return markdown_table()


def report(run: str | Path, costmap: str | Path | None = None) -> dict:
    """``legforge report``: the run folder's plots made; its summary, best candidates,
    verification (``verify.json``, and ``verify_pairs``: the ``verify --design --against``
    checks) and provenance (``run.json``, with what each resume
    computed differently) returned."""
    from legforge.design.report import report as make_report
    from legforge.runs.provenance import differences

    run = Path(run).expanduser()
    result = make_report(run, Path(costmap).expanduser() if costmap else None)
    record = result["provenance"] or {}
    for later in record.get("resumed") or []:
        later["differences"] = differences(record.get("started") or {}, later)
    folder = RunFolder(run)
    verified = folder.read_json("verify.json", derived=True)
    pairs = [folder.read_json(f.name, derived=True) for f in sorted(run.glob("verify-*.json"))]
    return {**result, "verify": verified, "verify_pairs": [v for v in pairs if v]}


def render(
    out: str | Path,
    policy: str | None = None,
    *,
    run: str | Path | None = None,
    design: dict[str, float] | None = None,
    robot: str | None = None,
    terrain: str | None = None,
    seconds: float = 4.0,
    speed: float = 0.6,
    width: int = 480,
    height: int = 352,
    fps: int = 25,
) -> dict:
    """``legforge render``: an offscreen clip of a design walking at ``speed`` (``run``: an
    optimisation's nominal and best designs side by side, by its policy unless ``policy``
    is given); ``{"out": path, "side_by_side": bool}``."""
    from legforge.learn.policy import design_with, load_policy
    from legforge.learn.render import render_clip
    from legforge.sim.builders import design_dims

    summary = None
    if run is not None:
        summary = RunFolder(Path(run).expanduser()).read_json("summary.json")
        if summary is None:
            raise UserError(f"{given('run', run)}: no summary.json there; is the run finished?")
        policy = policy or summary["policy"]
    if policy is None:
        raise UserError(f"give {option('policy')} (or {option('run')}, which names its policy).")
    pol = load_policy(policy)
    if robot is not None and robot != pol.experiment.robot.type:
        raise UserError(
            f"{given('robot', robot)}: the policy is for '{pol.experiment.robot.type}'."
        )
    dims, labels = design_dims(pol.experiment), None
    if summary is None:
        designs = [_design(pol, design)]
    else:
        designs = [design_with(dims, summary[k]) for k in ("nominal_design", "best_design")]
        labels = ["nominal design", "best design"]
    path = render_clip(
        pol, designs, Path(out).expanduser(), seconds=seconds, command=(speed, 0.0, 0.0),
        width=width, height=height, fps=fps, terrain=terrain, labels=labels,
    )  # fmt: skip
    return {"out": str(path), "side_by_side": summary is not None}


def reproduce(
    directory: str | Path,
    out: str | Path = "~/legforge-runs/paper",
    *,
    budget: str = "paper",
    seeds: int = 2,
    grid: int = 9,
    only: str = "*",
    maps: bool = True,
    runs: bool = True,
    unadapted: bool = False,
    quick: bool = False,
    dry_run: bool = False,
    progress=None,
) -> dict:
    """``legforge reproduce``: every file of ``directory`` run to the end (a cost map per
    terrain and seed, every optimisation), skipping what is finished; ``reproduce.json``'s
    contents and ``table`` (reproduce.md). ``dry_run``: only ``jobs``, each with whether
    it is done, what it has recorded and its wall time so far."""
    from legforge.design.reproduce import listing, plan, run_matrix, table, whole_matrix

    jobs = plan(
        Path(directory), budget=budget, seeds=seeds, only=only, maps=maps, runs=runs,
        unadapted=unadapted, quick=quick,
    )  # fmt: skip
    root = Path(out).expanduser()
    if dry_run:
        return {"jobs": listing(jobs, root, grid)}
    reported = whole_matrix(Path(directory), budget=budget, seeds=seeds)  # earlier pieces too
    result = run_matrix(jobs, root, grid=grid, progress=progress, reported=reported)
    return {**result, "table": table(result), "out": str(root)}


def paper_comparison(
    directory: str | Path,
    out: str | Path = "~/legforge-runs/paper",
    *,
    reference: str | Path,
    causes: str | Path | None = None,
    record: str | Path | None = None,
) -> dict:
    """``legforge reproduce DIR --report``: the paper's optimum and gain beside ours for every
    file of ``directory``, from the matrix's folders under ``out`` (legforge.design.comparison);
    writes ``comparison.json`` and ``comparison.md`` there and returns them (``table``).
    ``record``: first keep each finished job as a compact record there (its experiment,
    answer and checks: ``legforge.design.comparison.record``) and compare from those."""
    from legforge.design.comparison import comparison, table
    from legforge.design.comparison import record as keep

    root = Path(out).expanduser()
    if not root.is_dir():
        raise UserError(
            f"{given('out', root)}: no such folder; give the folder `legforge reproduce` wrote "
            "its runs/ and maps/ in."
        )
    if record is not None:  # the compact records first: the comparison is made from them
        keep(root, Path(record).expanduser())
        root = Path(record).expanduser()
    result = comparison(
        Path(directory), root, Path(reference).expanduser(), causes and Path(causes)
    )
    text = table(result)
    RunFolder(root).write_json("comparison.json", result)
    (root / "comparison.md").write_text(text)
    return {**result, "table": text, "out": str(root)}


def bench(kind: str, *args, **kwargs) -> dict:
    """``legforge bench KIND``: the benchmark of that kind (``env``, ``train``, ``optimize``,
    ``executors``, ``learn``, ``numerics``) with its arguments (``legforge.bench``)."""
    import importlib

    where = {"learn": "legforge.bench.learn", "numerics": "legforge.bench.numerics"}
    module = importlib.import_module(where.get(kind, "legforge.bench.speed"))
    try:
        function = getattr(module, f"bench_{kind}")
    except AttributeError:
        raise UserError(f"bench {kind}: no such benchmark.") from None
    return function(*args, **kwargs)


def cpu() -> str:
    """This machine's CPU model, as run.json records it."""
    from legforge.runs.provenance import cpu_model

    return cpu_model()


__all__ = [
    "ExperimentError",
    "UserError",
    "adapt",
    "average",
    "bench",
    "compare",
    "costmap",
    "describe",
    "evaluate",
    "export",
    "export_design",
    "load_experiment",
    "optimize",
    "paper_comparison",
    "plugins",
    "policies",
    "render",
    "report",
    "reproduce",
    "schema",
    "sensitivity",
    "terrain",
    "train",
    "validate",
    "verify",
]
