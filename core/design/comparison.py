"""``legforge reproduce DIR --report``: the paper's tables beside ours, one row per experiment.

For each experiment file of ``DIR`` the row sets the paper's optimum and improvement (from a
reference file, the paper's Tables I-III) beside what the matrix's folders under ``out``
hold: the search's best and its verdict on fresh seeds, or, for a 2-D file that was not
searched, its terrain map's optimum (the mean over the map's seeds); the own-controller
check (``legforge verify``) where one ran; the share of the best design's scoring episodes
that ended in a fall; agreement per coordinate; and the cause of a disagreement, from a
file of causes kept beside the reference (each a measurement with where it was made).

Agreement, per coordinate: *side*, the same side of nominal as the paper's (longer,
shorter, or exactly nominal); *near*, within ``NEAR`` times the nominal value of the
paper's (0.1 in link scale; 0.56 in hip gear, 0.8 in knee gear).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml

from legforge.api.errors import UserError, given
from legforge.design.reproduce import _experiments, _pct, map_key, map_optima, terrain_key
from legforge.design.verdict import pair_file
from legforge.runs.folder import RunFolder

NEAR = 0.1
"""A coordinate agrees in value when within this share of its nominal value of the paper's."""

SHORT = {  # the reference file's coordinate names
    "thigh_length_scale": "thigh",
    "shank_length_scale": "shank",
    "hip_gear_ratio": "hip_gear",
    "knee_gear_ratio": "knee_gear",
}


def comparison(directory: Path, out: Path, reference: Path, causes: Path | None = None) -> dict:
    """Every experiment of ``directory`` beside the paper's (``reference``), from the
    folders under ``out``; ``causes``: the measured causes of disagreements (default:
    ``causes.yaml`` beside the reference)."""
    paper = _read_yaml(reference, "reference")
    causes = causes or Path(reference).with_name("causes.yaml")
    said = _read_yaml(causes, "causes") if Path(causes).exists() else {}
    out = Path(out).expanduser()
    rows = [
        _row(path.stem, exp, paper, out, said.get(path.stem))
        for path, exp in _experiments(directory)
    ]
    return {"rows": rows, "counts": _counts(rows), "near": NEAR}


def _read_yaml(path: Path, what: str) -> dict:
    try:
        data = yaml.safe_load(Path(path).expanduser().read_text())
    except OSError as exc:
        raise UserError(f"{given(what, path)}: cannot be read ({exc.strerror}).") from None
    except yaml.YAMLError as exc:
        raise UserError(f"{given(what, path)}: not valid YAML ({exc}).") from None
    if not isinstance(data, dict):
        raise UserError(f"{given(what, path)}: expected a mapping of sections.")
    return data


def _paper_row(exp, paper: dict) -> dict | None:
    """The paper's figures for ``exp``: its table's optimum and improvement, or None (the
    paper prints no numbers for it)."""
    table = {2: "two_d", 4: "four_d"}.get(len(exp.design_names))
    if exp.robot.type != "custom_quadruped" or table is None:
        return None
    terrain = terrain_key(exp).replace("-", "_")
    entry = (paper.get(table) or {}).get(exp.objective_names[0], {}).get(terrain)
    if entry is None:
        return None
    return {
        "design": [entry[SHORT[n]] for n in exp.design_names],
        "improvement_percent": entry["improvement_percent"],
    }


def _row(stem: str, exp, paper: dict, out: Path, cause: dict | None) -> dict:
    names = exp.design_names
    nominal = [d.nominal for d in exp.robot.design]
    row = {
        "experiment": stem,
        "names": names,
        "nominal": nominal,
        "paper": _paper_row(exp, paper),
        "ours": _searched(stem, out) or _mapped(exp, out),
        "max_fall_rate": exp.evaluation.max_fall_rate,
        "cause": cause,
    }
    if row["paper"] and row["ours"]:
        row["agreement"] = agreement(row["ours"]["design"], row["paper"]["design"], nominal)
    return row


def agreement(ours: list[float], theirs: list[float], nominal: list[float]) -> dict:
    """Per coordinate: the same side of nominal as the paper's, and within NEAR of it."""
    side = [
        bool(np.sign(round(o - n, 6)) == np.sign(round(t - n, 6)))
        for o, t, n in zip(ours, theirs, nominal, strict=True)
    ]
    near = [abs(o - t) <= NEAR * n + 1e-9 for o, t, n in zip(ours, theirs, nominal, strict=True)]
    return {"side": side, "near": near}


def job_files(path: Path) -> dict | None:
    """A finished job's results as ``{file name: contents}``: from its compact record
    ``PATH.json`` (``record``), else from its run folder ``PATH`` (JSON files parsed); None
    where neither holds a summary or a cost map."""
    if path.with_suffix(".json").is_file():
        return json.loads(path.with_suffix(".json").read_text())["files"]
    if not path.is_dir():
        return None
    folder = RunFolder(path)
    names = [n for n in KEPT_JSON if (path / n).exists()]
    files = {n: folder.read_json(n, derived=True) for n in [*names, *_pairs(path)]}
    files = {n: f for n, f in files.items() if f is not None}
    return files if ("summary.json" in files or "costmap.json" in files) else None


def _pairs(path: Path) -> list[str]:
    return sorted(p.name for p in path.glob("verify-*-against-*.json"))


def _searched(stem: str, out: Path) -> dict | None:
    """The experiment's optimisation (as the file has it, else its ``--quick`` search)."""
    for name in (stem, f"{stem}-quick"):
        files = job_files(out / "runs" / name) or {}
        summary = files.get("summary.json")
        if summary is None:
            continue
        v = summary.get("verdict") or {}
        check = files.get("verify.json")
        return {
            "source": f"runs/{name}",
            "design": [summary["best_design"][n] for n in summary["names"]],
            "verdict": _interval(v.get("improvement_percent")),
            "established": v.get("established"),
            "walks": v.get("walks"),
            "own_controller": _interval(check and check["improvement_percent"]),
            "fall_rate": (summary.get("falls") or {}).get("best"),
        }
    return None


def _best_fall_rate(path: Path, summary: dict) -> float | None:
    """The share of the best design's scoring episodes (the search's seed) that ended in a
    fall, for a run made before the fall gate counted episodes: from its evaluations, one
    episode per environment and one more per fall."""
    evaluations = path / "evaluations.jsonl"
    if not evaluations.exists():
        return None
    best = [summary["best_design"][n] for n in summary["names"]]
    for line in RunFolder(path).read_lines(evaluations):
        if np.allclose(line["design"], best) and line.get("metrics"):
            m, envs = line["metrics"], summary["protocol"]["num_envs"]
            return m["falls"] / m.get("episodes", envs + m["falls"])
    return None


def _mapped(exp, out: Path) -> dict | None:
    """A 2-D file's optimum read off its terrain's map (mean over the map's seeds)."""
    if len(exp.design_names) != 2:
        return None
    key, name = map_key(exp), exp.objective_names[0]
    seeds = sorted({p.name.removesuffix(".json") for p in (out / "maps").glob(f"{key}-seed*")})
    jobs = [f for f in (job_files(out / "maps" / s) for s in seeds) if f and "costmap.json" in f]
    maps = [f["costmap.json"] for f in jobs]
    if not maps or name not in maps[0]["objectives"]:
        return None
    o = map_optima(maps)[name]
    pair = pair_file(name, o["optimum"], o["nominal"])
    check = next((f[pair] for f in jobs if pair in f), None)
    rates = [_cell(m, "fall_rates", o["optimum"]) for m in maps]
    gate = exp.evaluation.max_fall_rate
    nx, ny = (len(a) for a in maps[0]["axes"])
    return {
        "source": f"maps/{key} ({len(maps)} seeds, {nx} x {ny})",
        "design": o["optimum"],
        "verdict": _interval(o["improvement_percent"]),
        "established": o["improvement_percent"]["low"] > 0,
        "walks": None if None in rates else all(r <= gate for r in rates),
        "own_controller": _interval(check and check["improvement_percent"]),
        "fall_rate": None if None in rates else float(np.mean(rates)),
    }


def _cell(costmap: dict, key: str, design: list[float]):
    """A map's ``key`` figure at ``design``'s cell (None where the map has none)."""
    rows = costmap.get(key)
    if rows is None:
        return None
    ix, iy = (
        int(np.argmin(np.abs(np.asarray(a) - v)))
        for a, v in zip(costmap["axes"], design, strict=True)
    )
    return rows[iy][ix]


def _interval(v: dict | None) -> dict | None:
    if not v:
        return None
    return {k: v.get(k) for k in ("mean", "low", "high")}


def _counts(rows: list[dict]) -> dict:
    """How many rows with both answers agree in every coordinate, by side and by value."""
    both = [r for r in rows if "agreement" in r]
    return {
        "compared": len(both),
        "side": sum(all(r["agreement"]["side"]) for r in both),
        "near": sum(all(r["agreement"]["near"]) for r in both),
        "without_paper": sum(r["paper"] is None for r in rows),
        "not_run": sum(r["ours"] is None for r in rows),
    }


KEPT_JSON = ("summary.json", "verify.json", "wall.json", "costmap.json")
"""What a finished job's compact record keeps beside its experiment (config.yaml) and its
pair checks (``verify-*-against-*.json``): its answer and its checks, never its
evaluations, logs, plots or checkpoints."""


def record(out: Path, dest: Path) -> list[str]:
    """Each finished job under ``out`` (``runs/*``, ``maps/*``) as one compact record file
    ``dest/<runs|maps>/<job>.json``: its experiment as simulated (``config.yaml``, as text)
    and ``KEPT_JSON`` and pair checks, parsed; a run made before the fall gate gains its
    best's fall share (``falls``), counted from its evaluations. Returns the records."""
    written = []
    for path in sorted([*Path(out).glob("runs/*"), *Path(out).glob("maps/*")]):
        files = job_files(path) if path.is_dir() and not path.name.endswith("-mean") else None
        if files is None:
            continue
        summary = files.get("summary.json")
        if summary is not None and "falls" not in summary:
            summary["falls"] = {
                "best": _best_fall_rate(path, summary),
                "counted": "from evaluations.jsonl, made before the fall gate: each "
                "environment's rollout one episode, and one more per fall",
            }
        config = path / "config.yaml"
        text = {"config.yaml": config.read_text()} if config.exists() else {}
        target = Path(dest) / path.relative_to(out).with_suffix(".json")
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(json.dumps({"record_of": path.name, "files": {**text, **files}}) + "\n")
        written.append(str(target))
    return written


def _design(values: list[float]) -> str:
    return "(" + ", ".join(f"{v:.2f}" for v in values) + ")"


def _marks(flags: list[bool]) -> str:
    return "".join("✓" if f else "✗" for f in flags)


def _falls(ours: dict, gate: float) -> str:
    rate = ours.get("fall_rate")
    if rate is None:
        return "not counted"
    return f"{rate:.0%}" + (" **does not walk**" if rate > gate else "")


def _cause(row: dict) -> str:
    ours, cause = row["ours"], row["cause"] or {}
    parts = []
    if ours and (ours.get("walks") is False or (ours.get("fall_rate") or 0) > row["max_fall_rate"]):
        parts.append("the policy does not walk here: no answer")
    agree = row.get("agreement")
    if cause.get("cause"):
        parts.append(cause["cause"] + (f" ({cause['where']})" if cause.get("where") else ""))
    elif agree and not (all(agree["side"]) and all(agree["near"])):
        parts.append("no cause measured yet")
    return "; ".join(parts) or "-"


def table(result: dict) -> str:
    """The comparison as Markdown: the agreement count, then one row per experiment."""
    c = result["counts"]
    near = result["near"]
    lines = [
        f"Agreement: of {c['compared']} experiments with a paper optimum, {c['side']} lie on "
        f"the paper's side of nominal in every coordinate and {c['near']} within "
        f"{near:g} x nominal of the paper's in every coordinate; {c['without_paper']} have "
        f"no numbers in the paper, {c['not_run']} not run.",
        "",
        "| experiment | paper: optimum | paper: gain | ours: optimum | ours: gain [95%] "
        "| own controller | falls | side | near | source | cause |",
        "| --- | --- | ---: | --- | --- | --- | --- | :-: | :-: | --- | --- |",
    ]
    for r in result["rows"]:
        p, o = r["paper"], r["ours"]
        a = r.get("agreement")
        lines.append(
            "| "
            + " | ".join(
                [
                    r["experiment"],
                    _design(p["design"]) if p else "figure only",
                    f"{p['improvement_percent']:.2f}%" if p else "-",
                    _design(o["design"]) if o else "not run",
                    _pct(o["verdict"]) if o else "-",
                    _pct(o["own_controller"]) if o else "-",
                    _falls(o, r["max_fall_rate"]) if o else "-",
                    _marks(a["side"]) if a else "-",
                    _marks(a["near"]) if a else "-",
                    o["source"] if o else "-",
                    _cause(r),
                ]
            )
            + " |"
        )
    return "\n".join(lines) + "\n"
