"""``legforge sensitivity RUN|MAP``: an answer checked against the model's own assumptions.

Each assumption is a documented override of the experiment (a motor's peak torque, the
foot friction, the physics step, ...). Under each, the run's best, nominal and runner-up
designs and the best's neighbours (a cost map: a coarse grid of its box, with the map's
optimum and the nominal design) are scored again on the same fresh seeds, paired by seed,
with the adaptation the run's verdict used. For each it says whether the best still beats
the nominal design and the runner-up (95% intervals) and where the optimum goes (the
cheapest scored design: the local search's answer, or the grid's argmin). The first
assumption is the run as it was ("as run"), so every change is read against the same
seeds. Each finished assumption is a line of ``sensitivity.jsonl``: a killed sensitivity
resumes with the next one.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from legforge.api.errors import UserError, given
from legforge.config.overrides import override
from legforge.config.schema import Experiment
from legforge.design.optimization import _setup, _start, run_tasks
from legforge.design.verdict import verdict, verify_seeds
from legforge.runs.folder import RunFolder

RESULTS = "sensitivity.jsonl"


@dataclass(frozen=True)
class Assumption:
    """One changed assumption: ``key`` set to ``value`` (a key of the experiment file, or
    one of the named scalings of ``SCALINGS``)."""

    group: str  # the tornado chart's bar, e.g. "motor peak torque"
    key: str
    value: object
    label: str = ""

    @property
    def name(self) -> str:
        return self.label or f"{self.key}={self.value}"


STANDARD = [  # (group, key, values): the standard set, each a documented override
    ("motor peak torque", "robot.motor_torque_scale", (0.8, 1.2)),
    ("motor speed limit", "robot.motor_speed_scale", (0.8, 1.2)),
    ("rotor inertia", "robot.rotor_inertia_scale", (0.5, 2.0)),
    ("mass against length", "design.mass_exponent", (0.0, 2.0)),
    ("foot friction", "evaluation.foot_friction", ((0.3, 0.75), (0.7, 1.75))),
    ("command range", "evaluation.commands.range_scale", (0.8, 1.2)),
    ("command resampling", "evaluation.commands.resample_s", (2.5, 10.0)),
    ("physics step", "robot.physics_step_s", (0.001,)),
    ("terrain feature size", "terrain.feature_scale", (0.8, 1.2)),
]
"""What each changes: the motors' peak and saturation torque, their speed limit and their
rotor inertia (so the armature at every gear) times the value; the mass of a stretched link
as its scale to the value's power (0: the mass stays, 2: a link that thickens; 1 as run);
the range of foot friction the scoring draws from (training's 0.5-1.25); every command
range times the value; the mean time between command resamples (5 s as run); the physics
step (5 ms as run); every length of the terrain's features times the value (a frequency per
metre divided by it; flat ground has none)."""

SCALINGS = {"design.mass_exponent", "evaluation.commands.range_scale", "terrain.feature_scale"}


def standard_set(exp: Experiment) -> list[Assumption]:
    """The standard assumptions that apply to ``exp`` (a robot without motor options, or
    flat ground, has fewer)."""
    out = []
    for group, key, values in STANDARD:
        for value in values:
            a = Assumption(group, key, value, f"{group} {_said(key, value)}")
            if changes_of(exp, a) is not None:
                out.append(a)
    return out


def _said(key: str, value) -> str:
    if isinstance(value, tuple | list):
        return "[" + ", ".join(f"{v:g}" for v in value) + "]"
    if key.endswith(("_scale", "scale")):
        return f"x{value:g}"
    if key == "design.mass_exponent":
        return f"length^{value:g}"
    return f"{value:g}" + (" s" if key.endswith("_s") else "")


def parse_vary(specs: list[str]) -> list[Assumption]:
    """``KEY=V1,V2`` options (values as YAML: ``evaluation.foot_friction=[0.4,0.9]`` needs
    its brackets) as assumptions."""
    out = []
    for spec in specs:
        key, sep, values = spec.partition("=")
        if not sep or not key or not values:
            raise UserError(f"{given('vary', spec)}: write KEY=V1,V2, e.g. robot.kp_nm_rad=60,100.")
        parsed = yaml.safe_load(f"[{values}]")
        for value in parsed:
            value = tuple(value) if isinstance(value, list) else value
            out.append(Assumption(key, key, value, f"{key}={_said(key, value)}"))
    return out


def changes_of(exp: Experiment, a: Assumption) -> dict | None:
    """The override that makes assumption ``a`` (None: it does not apply to ``exp``)."""
    data = exp.model_dump(mode="json")
    if a.key == "design.mass_exponent":
        design = [dict(d) for d in data["robot"]["design"]]
        touched = [d for d in design if "length_scale" in d["type"]]
        for d in touched:
            d["mass_exponent"] = a.value
        return {"robot": {"design": design}} if touched else None
    if a.key == "evaluation.commands.range_scale":
        ranges = data["evaluation"]["commands"]
        scaled = {k: [v * a.value for v in r] for k, r in ranges.items() if isinstance(r, list)}
        return {"evaluation": {"commands": scaled}}
    if a.key == "terrain.feature_scale":
        scaled = {
            k: v * a.value if k.endswith("_m") else v / a.value
            for k, v in data["terrain"].items()
            if k.endswith(("_m", "_per_m")) and isinstance(v, float | int)
        }
        return {"terrain": scaled} if scaled else None
    section, _, rest = a.key.partition(".")
    if section == "robot" and rest and rest not in data["robot"]:
        return None  # this robot has no such option (a standard key, e.g. motor scales)
    return _nested(a.key, list(a.value) if isinstance(a.value, tuple) else a.value)


def _nested(key: str, value) -> dict:
    out: dict = {}
    node = out
    *parents, last = key.split(".")
    for p in parents:
        node = node.setdefault(p, {})
    node[last] = value
    return out


@dataclass
class Subject:
    """What is rescored: the run's (or map's) experiment, its designs and the seeds."""

    exp: Experiment
    policy: str
    best: list[float]
    nominal: list[float]
    others: list[list[float]]  # runner-up first (a run's), then the neighbours or the grid
    runner_up: bool
    seeds: list[int]
    kind: str  # "run" or "map"
    names: list[str] = field(default_factory=list)


def subject(folder: Path, *, seeds=None, updates=None, objective=None, grid=5, step=0.05):
    """The run's or map's experiment (adaptation as its verdict's, or ``updates``), its
    designs and the fresh seeds."""
    from legforge.design.verify import _run, _scored_under

    run = RunFolder(folder)
    costmap = run.read_json("costmap.json", derived=True)
    summary = run.read_json("summary.json", derived=True) or {}
    if not (run.path / "config.yaml").exists() or not (costmap or "best_design" in summary):
        raise UserError(
            f"sensitivity {run.path}: no finished run or cost map there (config.yaml with "
            "summary.json or costmap.json); give the folder of a `legforge optimize`, `legforge "
            "run` or `legforge costmap` that finished."
        )
    if costmap and objective is None and len(costmap["objectives"]) > 1:
        raise UserError(
            f"sensitivity {run.path}: a cost map scores several objectives "
            f"({', '.join(costmap['objectives'])}); name the one to rescore with --objective."
        )
    exp, summary = _run(run, optimised=costmap is None)
    exp = _scored_under(run, exp, objective)
    if costmap:  # the map's other objectives ride along, from the same rollouts
        if exp.objective_names[0] not in costmap["objectives"]:
            raise UserError(
                f"{given('objective', exp.objective_names[0])}: the map at {run.path} scores "
                f"{', '.join(costmap['objectives'])}."
            )
        names = [
            exp.objective_names[0],
            *(n for n in costmap["objectives"] if n not in exp.objective_names),
        ]
        exp = override(exp, {"objective": [{"type": n} for n in names]}, "the map's objectives")
    u = exp.evaluation.verify_updates if updates is None else updates
    u = exp.adaptation.updates if u is None else u
    exp = override(exp, {"adaptation": {"updates": u}}, ("updates", u))
    count = exp.evaluation.verify_seeds if seeds is None else seeds
    if count < 1:
        raise UserError(f"{given('seeds', count)}: give at least 1 fresh seed (2 for intervals).")
    low = np.array([d.low for d in exp.robot.design])
    high = np.array([d.high for d in exp.robot.design])
    nominal = [d.nominal for d in exp.robot.design]
    fresh = verify_seeds(exp.seed, count)
    if costmap is None:
        best = [summary["best_design"][n] for n in exp.design_names]
        ups = [r["design"] for r in (summary.get("verdict") or {}).get("runners_up", [])][:1]
        others = ups + _neighbours(best, low, high, step, [best, nominal, *ups])
        return Subject(exp, exp.policy, best, nominal, others, bool(ups), fresh, "run")
    name = exp.objective_names[0]
    values = np.array(costmap["costs"][name], dtype=float)
    iy, ix = np.unravel_index(np.nanargmin(values), values.shape)
    best = [costmap["axes"][0][ix], costmap["axes"][1][iy]]
    cells = [
        list(c)
        for c in itertools.product(
            *(np.linspace(lo, hi, grid) for lo, hi in zip(low, high, strict=True))
        )
    ]
    others = [c for c in cells if not (np.allclose(c, best) or np.allclose(c, nominal))]
    return Subject(exp, exp.policy, best, nominal, others, False, fresh, "map")


def _neighbours(best, low, high, step: float, taken: list) -> list[list[float]]:
    """The best's neighbours one ``step`` of each coordinate's range away, inside the box."""
    out = []
    for i, sign in itertools.product(range(len(best)), (-1, 1)):
        d = np.array(best, float)
        d[i] = np.clip(d[i] + sign * step * (high[i] - low[i]), low[i], high[i])
        if not any(np.allclose(d, t) for t in [*taken, *out]):
            out.append(d.tolist())
    return out


def checked(subj: Subject, assumptions: list[Assumption]) -> list[tuple[Assumption, Experiment]]:
    """Every assumption's experiment, validated and fitted to the policy before any runs:
    an unknown key or a value the options refuse is named here."""
    out = [(Assumption("as run", "as run", None, "as run"), subj.exp)]
    for a in assumptions:
        changes = changes_of(subj.exp, a)
        if changes is None:
            raise UserError(f"{given('vary', a.name)}: {_not_applied(subj.exp, a.key)}")
        exp = override(subj.exp, changes, ("vary", a.name))
        try:
            _setup(exp, subj.policy)  # a key the policy fixes is refused here, with its reason
        except UserError as exc:
            raise UserError(f"{given('vary', a.name)}: {exc}") from None
        out.append((a, exp))
    return out


def _not_applied(exp: Experiment, key: str) -> str:
    section, _, rest = key.partition(".")
    if section == "robot":
        known = sorted(
            k for k in exp.model_dump(mode="json")["robot"] if k not in ("type", "design")
        )
        return f"robot {exp.robot.type} has no option '{rest}'; its options: {', '.join(known)}."
    if key == "terrain.feature_scale":
        return f"terrain {exp.terrain.type} has no feature sizes to scale."
    return "does not apply to this experiment."


def sensitivity(
    folder: Path, assumptions: list[Assumption], out: Path, progress=None, **kw
) -> dict:
    """Score the subject under each assumption (``progress(done, total, record)`` after
    each); ``sensitivity.json`` and the tornado chart in ``out``."""
    subj = subject(folder, **kw)
    plan = checked(subj, assumptions)
    out_folder = RunFolder(out)
    out.mkdir(parents=True, exist_ok=True)
    done = _recorded(out_folder, subj)
    records = []
    for i, (a, exp) in enumerate(plan):
        record = done.get(a.name) or _score(subj, a, exp)
        if a.name not in done:
            out_folder.append_line(out / RESULTS, record)
        records.append(record)
        if progress:
            progress(i + 1, len(plan), record)
    result = _summarise(subj, records)
    out_folder.write_json("sensitivity.json", result)
    (out / "sensitivity.md").write_text(markdown(result))
    result["chart"] = str(tornado(result, out / "sensitivity.png"))
    return result


def markdown(result: dict) -> str:
    """The sensitivity as a Markdown table: per assumption the best's gain over nominal,
    whether it holds, and where each objective's optimum goes."""
    names = list(result["assumptions"][0].get("objectives") or {})
    head = ["assumption", "best vs nominal", "holds", *(f"{n} optimum (gain)" for n in names)]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for r in result["assumptions"]:
        imp = r["improvement_percent"]
        gain = f"{imp['mean']:.1f}%" + (
            f" [{imp['low']:.1f}, {imp['high']:.1f}]" if imp.get("low") == imp.get("low") else ""
        )
        holds = "yes" if r.get("holds") else ("no walk" if r.get("walks") is False else "no")
        cells = [
            "(" + ", ".join(f"{v:.2f}" for v in o["optimum"]) + f") {o['improvement_percent']:.1f}%"
            for o in (r["objectives"][n] for n in names)
        ]
        lines.append("| " + " | ".join([r["label"], gain, holds, *cells]) + " |")
    return "\n".join(lines) + "\n"


def _identity(subj: Subject) -> dict:
    return {"designs": [subj.best, subj.nominal, *subj.others], "seeds": subj.seeds}


def _recorded(folder: RunFolder, subj: Subject) -> dict[str, dict]:
    """Finished assumptions of a killed sensitivity of the same designs and seeds."""
    path = folder.path / RESULTS
    if not path.exists():
        return {}
    same = _identity(subj)
    return {r["label"]: r for r in folder.read_lines(path) if {k: r.get(k) for k in same} == same}


def _score(subj: Subject, a: Assumption, exp: Experiment) -> dict:
    start = time.perf_counter()
    setup, _, exp = _setup(exp, subj.policy)
    executor = _start(exp, setup)
    try:
        scored: list[list[dict]] = []

        def score(designs, seed):
            scored.append(run_tasks(executor, [np.array(d) for d in designs], seed))
            return scored[-1]

        v = verdict(
            score, subj.best, subj.nominal, subj.others, subj.seeds, exp.evaluation.max_fall_rate
        )
    finally:
        executor.close()
    means = [v["best_mean"], *(r["mean"] for r in v["runners_up"])]
    designs = [subj.best, *subj.others]
    k = int(np.argmin(means))
    return {
        "label": a.name,
        "group": a.group,
        "key": a.key,
        "value": list(a.value) if isinstance(a.value, tuple) else a.value,
        **_identity(subj),
        "improvement_percent": v["improvement_percent"],
        "established": v["established"],
        "walks": v["walks"],
        "fall_rates": v["fall_rates"],
        "best_mean": v["best_mean"],
        "nominal_mean": v["nominal_mean"],
        "runner_up": v["runners_up"][0] if subj.runner_up else None,
        "optimum": {"design": designs[k], "mean": means[k], "is_best": k == 0},
        "objectives": _per_objective(scored, exp.objective_names),
        "wall_s": time.perf_counter() - start,
    }


def _per_objective(scored: list[list[dict]], names: list[str]) -> dict:
    """Every objective's cheapest design among those scored (best, nominal, others) and its
    gain over the nominal design (index 1), from the same rollouts, means over the seeds."""
    out = {}
    for name in names:
        costs = np.array([[r["costs"].get(name) or np.nan for r in rs] for rs in scored])
        means = np.nanmean(costs, axis=0)
        k = int(np.nanargmin(means))
        out[name] = {
            "optimum": scored[0][k]["design"],
            "mean": float(means[k]),
            "nominal_mean": float(means[1]),
            "improvement_percent": float(100.0 * (means[1] - means[k]) / means[1]),
        }
    return out


def _summarise(subj: Subject, records: list[dict]) -> dict:
    base = records[0]["improvement_percent"]["mean"]
    for r in records:
        r["moves_improvement_by"] = r["improvement_percent"]["mean"] - base
        r["holds"] = bool(r["established"]) and (
            r["runner_up"] is None or r["runner_up"]["more_than_best"]["mean"] >= 0
        )
    return {
        "kind": subj.kind,
        "objective": subj.exp.objective_names[0],
        "names": subj.exp.design_names,
        "best": subj.best,
        "nominal": subj.nominal,
        "seeds": subj.seeds,
        "adaptation_updates": subj.exp.adaptation.updates,
        "assumptions": records,
    }


def tornado(result: dict, path: Path) -> Path:
    """How far each assumption moves the best's improvement over nominal, one bar per
    group from its lowest to its highest variant, around the run as it was."""
    from legforge.design.report import _plt, _save

    rows = result["assumptions"]
    base = rows[0]["improvement_percent"]["mean"]
    groups: dict[str, list[dict]] = {}
    for r in rows[1:]:
        groups.setdefault(r["group"], []).append(r)
    order = sorted(groups, key=lambda g: max(abs(r["moves_improvement_by"]) for r in groups[g]))
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 0.5 * len(order) + 1.5), constrained_layout=True)
    for y, g in enumerate(order):
        values = [r["improvement_percent"]["mean"] for r in groups[g]]
        lo, hi = min(values + [base]), max(values + [base])
        ax.barh(y, hi - lo, left=lo, color="tab:blue", alpha=0.6)
        for k, r in enumerate(groups[g]):
            mark = "o" if r["holds"] else "x"
            ax.plot(r["improvement_percent"]["mean"], y, mark, color="k")
            ax.annotate(
                r["label"].removeprefix(g).strip(),
                (r["improvement_percent"]["mean"], y),
                textcoords="offset points",
                xytext=(0, 6 if k % 2 == 0 else -11),
                ha="center",
                fontsize=7,
            )
    ax.axvline(base, color="r", lw=1, label=f"as run: {base:.1f}%")
    ax.axvline(0, color="grey", lw=0.5)
    ax.set_yticks(range(len(order)), order)
    ax.set_xlabel(
        f"{result['objective']} improvement of the best over nominal, % (x: not established)"
    )
    ax.legend(loc="lower right", fontsize=8)
    return _save(fig, path)
