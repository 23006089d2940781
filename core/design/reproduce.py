"""``legforge reproduce DIR``: a folder of experiment files (the paper's, paper/experiments)
run to the end, in pieces.

Two kinds of job, each with its own folder under ``out``:
- ``maps/<terrain>-seed<k>``: for the 2-D files, one cost map per robot, terrain and seed,
  which scores every objective of those files (C_v, C_tau and C_p for the paper's 2-D
  files; torque, power and mcot for ANYmal B's) in one set of rollouts, whichever of those
  files ``--only`` picks; the optimum of each objective is read off the mean over seeds,
  with the improvement over the nominal design paired by seed (95% interval);
- ``runs/<file stem>``: every file's optimisation, at its own budget or at ``budget``
  (generations x population), with its verdict; on 2-D, its path drawn on the terrain's map.
Each terrain's map averaged over its seeds goes to ``maps/<terrain>-mean`` (``costmap.json``
and one figure per objective). A job whose result file exists is skipped; an optimisation
killed part-way resumes from its evaluations, a map from its scored cells. So a rerun of
the same command continues the matrix where it stopped; each job's wall time (``wall.json``
in its folder) adds up its pieces. ``reproduce.json`` and ``reproduce.md`` (the table) are
written after every job.
"""

from __future__ import annotations

import fnmatch
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from legforge.api.errors import UserError, given
from legforge.config.loader import load_experiment
from legforge.config.overrides import override
from legforge.config.schema import Experiment
from legforge.design.costmap import OBJECTIVES
from legforge.design.verdict import interval, pair_file
from legforge.runs.folder import RunFolder


@dataclass
class Job:
    kind: str  # "map" or "run"
    name: str  # its folder under maps/ or runs/
    exp: Experiment
    terrain: str  # the robot's and terrain's key, e.g. custom_quadruped-steps-hard
    objectives: tuple[str, ...] = ()  # a map's: those of its terrain's files

    def folder(self, out: Path) -> Path:
        return out / ("maps" if self.kind == "map" else "runs") / self.name

    def done(self, out: Path) -> bool:
        """Its result file is there: ``costmap.json`` for a map, ``summary.json`` for a run."""
        return (
            self.folder(out) / ("costmap.json" if self.kind == "map" else "summary.json")
        ).exists()


def terrain_key(exp: Experiment) -> str:
    preset = getattr(exp.terrain, "preset", None)
    return exp.terrain.type + (f"-{preset}" if preset and exp.terrain.type != "flat" else "")


def plan(
    directory: Path,
    *,
    budget: str | None = None,
    seeds: int = 2,
    only: str = "*",
    maps: bool = True,
    runs: bool = True,
    unadapted: bool = False,
    quick: bool = False,
) -> list[Job]:
    """Every job of the matrix, maps first (a run's path is drawn on its map); with
    ``unadapted``, each map also without adaptation (``adaptation.updates: 0``) on the same
    seeds, to show whether adaptation changes the answer; with ``quick``, each optimisation
    searches without adaptation and its verdict adapts the designs as the file does
    (``evaluation.verify_updates``), in ``runs/<stem>-quick``."""
    every = _experiments(directory)
    exps = [(f, exp) for f, exp in every if fnmatch.fnmatchcase(f.name, f"{only}.yaml")]
    if not exps:
        raise UserError(f"reproduce {directory}: no experiment file matches {only}.yaml there.")
    asked = _map_objectives(every)  # a map scores all its terrain's files ask, --only or not
    return _jobs(exps, asked, budget, seeds, maps=maps, runs=runs, unadapted=unadapted, quick=quick)


def whole_matrix(directory: Path, *, budget: str | None = None, seeds: int = 2) -> list[Job]:
    """Every job whose results the table reports, whichever were run this time: each map
    with and without adaptation, each optimisation as the file has it and ``--quick``."""
    exps = _experiments(directory)
    asked = _map_objectives(exps)
    every = _jobs(exps, asked, budget, seeds, maps=True, runs=True, unadapted=True, quick=False)
    more = _jobs(exps, asked, budget, seeds, maps=False, runs=True, unadapted=False, quick=True)
    return every + more


def _experiments(directory: Path) -> list[tuple[Path, Experiment]]:
    files = sorted(Path(directory).expanduser().glob("*.yaml"))
    if not files:
        raise UserError(f"reproduce {directory}: no experiment file (*.yaml) there.")
    return [(f, load_experiment(f)) for f in files]


def map_key(exp: Experiment) -> str:
    """The map a 2-D file's optimum is read off: its robot's and terrain's."""
    return f"{exp.robot.type}-{terrain_key(exp)}"


def _map_objectives(exps) -> dict[str, tuple[str, ...]]:
    """Per map: every objective its terrain's 2-D files ask for, legforge's own in
    ``costmap.OBJECTIVES``' order (C_v, C_tau, C_p, ...), a plugin's after them."""
    asked: dict[str, list[str]] = {}
    for _, exp in exps:
        if len(exp.design_names) == 2:
            asked.setdefault(map_key(exp), []).extend(o.type for o in exp.objectives)
    order = {n: i for i, n in enumerate(OBJECTIVES)}  # sorted is stable: a plugin's as named
    return {
        key: tuple(sorted(dict.fromkeys(names), key=lambda n: order.get(n, len(order))))
        for key, names in asked.items()
    }


def _jobs(exps, asked, budget, seeds, *, maps, runs, unadapted, quick) -> list[Job]:
    jobs: list[Job] = []
    if maps:
        terrains: dict[str, Experiment] = {}
        for _, exp in exps:
            if len(exp.design_names) == 2:
                terrains.setdefault(map_key(exp), exp)
        for key, exp in terrains.items():
            names = asked[key]
            for k in range(seeds):
                seeded = override(exp, {"seed": exp.seed + k}, f"reproduce seed {k}")
                jobs.append(Job("map", f"{key}-seed{exp.seed + k}", seeded, key, names))
                if unadapted:
                    bare = override(seeded, {"adaptation": {"updates": 0}}, "reproduce")
                    name = f"{key}-unadapted-seed{exp.seed + k}"
                    jobs.append(Job("map", name, bare, f"{key}-unadapted", names))
    if runs:
        jobs += [_run_job(f, exp, budget, quick) for f, exp in exps]
    return jobs


def _run_job(path: Path, exp: Experiment, budget: str | None, quick: bool) -> Job:
    """A file's optimisation at ``budget``; ``quick``: searched without adaptation, its
    verdict adapted as the file adapts."""
    sized, name = _sized(exp, budget, path), path.stem
    if quick:
        updates = exp.adaptation.updates
        checked = {"adaptation": {"updates": 0}, "evaluation": {"verify_updates": updates}}
        sized, name = override(sized, checked, f"reproduce --quick ({path})"), f"{name}-quick"
    return Job("run", name, sized, map_key(exp))


def _sized(exp: Experiment, budget: str | None, path: Path) -> Experiment:
    if budget in (None, "paper"):
        return exp
    generations, _, population = budget.lower().partition("x")
    try:
        size = {"generations": int(generations), "population": int(population)}
    except ValueError:
        raise UserError(
            f"{given('budget', budget)}: write paper (each file's own) or GENERATIONSxPOPULATION, "
            "e.g. 10x12."
        ) from None
    return override(exp, {"optimizer": size}, f"{given('budget', budget)} ({path})")


def run_matrix(
    jobs: list[Job], out: Path, grid: int = 9, progress=None, reported: list[Job] | None = None
) -> dict:
    """Run every job not finished yet; returns (and writes) the results of ``reported``
    (default ``jobs``; ``whole_matrix``: whatever the folder holds, run in earlier pieces
    too)."""
    reported = jobs if reported is None else reported
    from legforge.design.costmap import costmap
    from legforge.design.optimization import optimize
    from legforge.design.report import report

    out = Path(out).expanduser()
    out.mkdir(parents=True, exist_ok=True)
    state = RunFolder(out)
    walls = (state.read_json("reproduce.json", derived=True) or {}).get("wall_s", {})
    for i, job in enumerate(jobs):
        folder, done = job.folder(out), job.done(out)
        if progress:
            progress(i, len(jobs), job, done)
        if done:
            continue
        clock = JobClock(folder, walls.get(job.name, 0.0))
        resume = (folder / "config.yaml").exists()  # killed part-way: it goes on
        if job.kind == "map":
            names = list(job.objectives)
            costmap(
                job.exp, folder, (grid, grid), objectives=names, resume=resume, progress=clock.tick
            )
        else:
            optimize(job.exp, folder, resume=resume, progress=clock.tick)
            report(folder, mean_map(out, job.terrain))  # its path on the terrain's map
        walls[job.name] = clock.tick()
        state.write_json("reproduce.json", collect(reported, out, walls))
    for key in dict.fromkeys(j.terrain for j in reported if j.kind == "map"):
        if (mean := mean_map(out, key)) is not None:
            report(mean)  # the map whose optima the table reads, drawn per objective
    result = collect(reported, out, walls)
    state.write_json("reproduce.json", result)
    state.write_text("reproduce.md", table(result))
    return result


class JobClock:
    """A job's wall time, kept in its folder (``wall.json``) at every candidate or cell it
    records, so that a job run in pieces, each killed, adds up its pieces' time."""

    def __init__(self, folder: Path, before: float = 0.0):
        self.folder = RunFolder(folder)
        saved = self.folder.read_json("wall.json", derived=True) or {}
        self.base = saved.get("wall_s", before)  # before: what reproduce.json kept
        self.start = time.perf_counter()

    def tick(self, *_) -> float:
        wall = self.base + time.perf_counter() - self.start
        if self.folder.path.is_dir():
            self.folder.write_json("wall.json", {"wall_s": wall})
        return wall


def job_wall(folder: RunFolder, before: float | None = None) -> float | None:
    """The job's wall time as its folder keeps it (``wall.json``, which travels with the
    folder when it is copied elsewhere); ``before`` where the folder has none."""
    return (folder.read_json("wall.json", derived=True) or {}).get("wall_s", before)


def mean_map(out: Path, key: str) -> Path | None:
    """The terrain's map averaged over every seed the folder holds, in
    ``maps/<terrain>-mean/costmap.json`` (remade from the seeds' maps each time; ``seeds``
    names them), or None before any seed's map is finished."""
    maps = [
        (path.parent.name, RunFolder(path.parent).read_json("costmap.json", derived=True))
        for path in sorted((out / "maps").glob(f"{key}-seed*/costmap.json"))
    ]
    maps = [(name, data) for name, data in maps if data is not None]
    if not maps:
        return None
    maps = [m for m in maps if m[1]["axes"] == maps[0][1]["axes"]]  # one grid: the first's
    costs = {}
    for name in maps[0][1]["objectives"]:
        seeds = np.array([data["costs"][name] for _, data in maps], dtype=float)  # null: NaN
        scored = ~np.isnan(seeds).all(axis=0)  # a cell no seed scored stays null
        mean = np.where(scored, np.nanmean(np.where(scored, seeds, 0.0), axis=0), np.nan)
        costs[name] = np.where(np.isnan(mean), None, mean).tolist()
    folder = RunFolder(out / "maps" / f"{key}-mean")
    folder.path.mkdir(parents=True, exist_ok=True)
    folder.write_json("costmap.json", {**maps[0][1], "costs": costs, "seeds": [n for n, _ in maps]})
    return folder.path


def listing(jobs: list[Job], out: Path, grid: int = 9) -> list[dict]:
    """Each job, whether it is done, how much of it is recorded (evaluations or cells, of
    how many), its wall time so far and, part-way, about how long its remaining
    evaluations or cells take at the recent ones' pace (``left_s``)."""
    listed = []
    for job in jobs:
        folder = RunFolder(job.folder(out))
        if job.kind == "map":
            lines, planned, recent = folder.cells, grid * grid, grid  # recent: a row
        else:
            lines, recent = folder.evaluations, job.exp.optimizer.population  # a generation
            planned = job.exp.optimizer.generations * recent
        # whole lines only, the file untouched: the job may be running
        records = lines.read_text().splitlines(keepends=True) if lines.exists() else []
        records = [line for line in records if line.endswith("\n")]
        done = job.done(out)
        listed.append({
            "kind": job.kind,
            "name": job.name,
            "done": done,
            "recorded": len(records),
            "planned": planned,
            "wall_s": job_wall(folder),
            "left_s": None if done else time_left(records, planned, recent),
            "checks": _checks(job, folder),
        })  # fmt: skip
    return listed


def time_left(records: list[str], planned: int, recent: int) -> float | None:
    """The time the ``planned - len(records)`` evaluations or cells still to do take at the
    median pace of the last ``recent`` recorded (their own ``wall_s``: a pause between
    pieces does not count), or None before any is recorded."""
    walls = [_wall(line) for line in records[-recent:]]
    walls = [w for w in walls if w is not None]
    if not walls:
        return None
    return max(planned - len(records), 0) * float(np.median(walls))


def _wall(line: str) -> float | None:
    """A record's own ``wall_s``; None for a damaged line (the run's resume reports it)."""
    try:
        return json.loads(line).get("wall_s")
    except (json.JSONDecodeError, AttributeError):
        return None


def _checks(job: Job, folder: RunFolder) -> list[dict]:
    """The specialised-policy checks (``legforge verify``) the job's folder holds: a run's
    ``verify.json``, a map's pair files."""
    names = ["verify.json"] if job.kind == "run" else sorted(
        p.name for p in folder.path.glob("verify-*-against-*.json")
    )  # fmt: skip
    found = ((n, folder.read_json(n, derived=True)) for n in names)
    return [
        {"file": n, **{k: v.get(k) for k in ("improvement_percent", "established", "settled")}}
        for n, v in found
        if v is not None
    ]


def collect(jobs: list[Job], out: Path, walls: dict) -> dict:
    """What is finished so far: each terrain's map optima, each run's answer."""
    maps: dict[str, list[dict]] = {}
    folders: dict[str, list[RunFolder]] = {}
    for key in dict.fromkeys(j.terrain for j in jobs if j.kind == "map"):
        for path in sorted((out / "maps").glob(f"{key}-seed*/costmap.json")):  # every seed run
            folder = RunFolder(path.parent)
            data = folder.read_json("costmap.json", derived=True)
            if data is not None:
                maps.setdefault(key, []).append(data)
                folders.setdefault(key, []).append(folder)
    runs = {}
    for job in (j for j in jobs if j.kind == "run"):
        folder = RunFolder(job.folder(out))
        summary = folder.read_json("summary.json", derived=True)
        if summary is not None:
            verify = folder.read_json("verify.json", derived=True)
            runs[job.name] = {
                "terrain": job.terrain,
                "objective": summary["objective"],
                "best_design": summary.get("best_design"),
                "improvement_percent": summary.get("improvement_percent"),
                "verdict": _verdict(summary.get("verdict")),
                "verified": None if verify is None else verify["established"],
                "wall_s": job_wall(folder, walls.get(job.name)),
            }
    return {
        "maps": {key: specialised(map_optima(data), folders[key]) for key, data in maps.items()},
        "adaptation": {  # does adaptation change the answer: the maps' rank correlation
            key: rank_agreement(maps[key], maps[f"{key}-unadapted"])
            for key in maps
            if f"{key}-unadapted" in maps
        },
        "runs": runs,
        "wall_s": walls,
    }


def rank_agreement(adapted: list[dict], unadapted: list[dict]) -> dict:
    """Per objective, Spearman's rank correlation of the two maps' means over seeds."""
    from scipy import stats

    out = {}
    for name in adapted[0]["objectives"]:
        a, b = (np.nanmean([m["costs"][name] for m in ms], axis=0) for ms in (adapted, unadapted))
        ok = ~(np.isnan(a) | np.isnan(b))
        out[name] = float(stats.spearmanr(a[ok], b[ok]).statistic)
    return out


def map_optima(maps: list[dict]) -> dict:
    """Per objective: the cell of the lowest mean over the maps' seeds, and its improvement
    over the nominal cell, paired by seed (mean and 95% interval, percent)."""
    first = maps[0]
    axes = [np.asarray(a) for a in first["axes"]]
    nominal = [int(np.argmin(np.abs(a - n))) for a, n in zip(axes, first["nominal"], strict=True)]
    out = {"seeds": len(maps), "names": first["names"], "objectives": first["objectives"]}
    for name in first["objectives"]:
        costs = np.array([m["costs"][name] for m in maps], dtype=float)  # (seeds, ny, nx)
        mean = np.nanmean(costs, axis=0)
        iy, ix = np.unravel_index(np.nanargmin(mean), mean.shape)
        at_nominal = costs[:, nominal[1], nominal[0]]
        gain = 100.0 * (at_nominal - costs[:, iy, ix]) / at_nominal
        m, low, high = interval(gain)
        out[name] = {
            "optimum": [float(axes[0][ix]), float(axes[1][iy])],
            "nominal": [float(axes[0][nominal[0]]), float(axes[1][nominal[1]])],
            "cost": float(mean[iy, ix]),
            "nominal_cost": float(np.mean(at_nominal)),
            "improvement_percent": {"mean": m, "low": low, "high": high},
            "seed_std_at_nominal": float(np.std(at_nominal, ddof=1)) if len(maps) > 1 else None,
            "spread_over_designs": float(np.nanmax(mean) - np.nanmin(mean)),
        }
    return out


def specialised(optima: dict, folders: list[RunFolder]) -> dict:
    """Each objective's optimum with its specialised-policy check against the nominal cell,
    where one of the map's folders holds it (``legforge verify MAP --design ... --against
    ... --objective NAME`` writes ``verify-<objective>-<optimum>-against-<nominal>.json``)."""
    for name in optima["objectives"]:
        o = optima[name]
        pair = pair_file(name, o["optimum"], o["nominal"])
        found = (f.read_json(pair, derived=True) for f in folders)
        check = next((v for v in found if v is not None), None)
        o["verified"] = (
            None
            if check is None
            else {
                "improvement_percent": check["improvement_percent"],
                "established": check["established"],
                "seeds": len(check["seeds"]),
                "settled": check.get("settled"),  # None: no halfway checkpoints scored
            }
        )
    return optima


def _pct(v: dict | None) -> str:
    if not v:
        return "-"
    if v.get("low") is None or np.isnan(v["low"]):
        return f"{v['mean']:.1f}%"
    return f"{v['mean']:.1f}% [{v['low']:.1f}, {v['high']:.1f}]"


def _checked(v: dict | None) -> str:
    """A map optimum's specialised-policy check, as the table says it."""
    if v is None:
        return "not yet"
    said = "established" if v["established"] else "not established"
    unsettled = ", not settled (it changed from the fine-tunes' halfway)" * (
        v.get("settled") is False
    )
    return f"{_pct(v['improvement_percent'])}, {said} ({v['seeds']} fresh seeds){unsettled}"


def _verdict(v: dict | None) -> dict | None:
    """A run's verdict as the table says it (``_checked``): improvement, whether
    established, seeds."""
    if not v:
        return None
    said = {k: v.get(k) for k in ("improvement_percent", "established")}
    return said | {"seeds": len(v.get("seeds") or [])}


def table(result: dict) -> str:
    """reproduce.md: the maps' optima per terrain, then one row per experiment."""
    lines = [
        "| terrain | objective | map optimum | improvement over nominal (seed interval) "
        "| seed std at nominal | spread over designs | each with its own controller |",
        "| --- | --- | --- | --- | ---: | ---: | --- |",
    ]
    for key, optima in result["maps"].items():
        for name in optima["objectives"]:
            o = optima[name]
            std = o["seed_std_at_nominal"]
            lines.append(
                f"| {key} ({optima['seeds']} seeds) | {name} | ({o['optimum'][0]:.2f}, "
                f"{o['optimum'][1]:.2f}) | {_pct(o['improvement_percent'])} | "
                f"{'-' if std is None else f'{std:.3g}'} | {o['spread_over_designs']:.3g} | "
                f"{_checked(o.get('verified'))} |"
            )
    for key, rho in result.get("adaptation", {}).items():
        said = ", ".join(f"{n} {r:.2f}" for n, r in rho.items())
        lines.append(f"\n{key}: rank correlation of the maps with and without adaptation: {said}")
    lines += [
        "",
        "| experiment | optimum | improvement (its seed) | verdict on fresh seeds | verified "
        "| wall time |",
        "| --- | --- | ---: | --- | --- | ---: |",
    ]
    for name, r in result["runs"].items():
        best = ", ".join(f"{v:.3f}" for v in (r["best_design"] or {}).values())
        verified = {None: "not yet", True: "yes", False: "no"}[r["verified"]]
        wall = f"{r['wall_s'] / 60:.0f} min" if r["wall_s"] else "-"
        imp = r["improvement_percent"]
        lines.append(
            f"| {name} | ({best}) | {'-' if imp is None else f'{imp:.1f}%'} | "
            f"{_checked(r['verdict']) if r['verdict'] else '-'} | {verified} | {wall} |"
        )
    return "\n".join(lines) + "\n"
