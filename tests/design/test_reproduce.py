"""``legforge reproduce``: a folder of files run to the end in pieces: a cost map per
terrain and seed, every optimisation, a table; a rerun skips what is finished."""

import json

import numpy as np
import yaml

from legforge.cli.reproduce import _state
from legforge.design.reproduce import (
    _checked,
    _verdict,
    listing,
    map_optima,
    plan,
    specialised,
    table,
)
from legforge.design.verdict import pair_file
from legforge.runs.folder import RunFolder

from ..conftest import ROOT, TRAIN, run_cli


def test_reproduce_runs_a_small_matrix_and_a_rerun_only_finishes_it(meta_policy, tmp_path):
    papers = tmp_path / "paper"
    papers.mkdir()
    for cost in ("C_v", "C_tau"):
        data = {**TRAIN, "objective": {"type": cost}, "policy": str(meta_policy)}
        (papers / f"2d_{cost}_flat.yaml").write_text(yaml.safe_dump(data))
    out = tmp_path / "matrix"
    args = ("reproduce", papers, "--out", out, "--budget", "1x3", "--seeds", 2, "--grid", 2)
    r = run_cli(*args)
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in (out / "maps").iterdir()) == [
        "custom_quadruped-flat-mean",
        "custom_quadruped-flat-seed2",
        "custom_quadruped-flat-seed3",
    ]
    mean = json.loads((out / "maps" / "custom_quadruped-flat-mean" / "costmap.json").read_text())
    seeds = [json.loads((out / "maps" / s / "costmap.json").read_text()) for s in mean["seeds"]]
    assert mean["seeds"] == ["custom_quadruped-flat-seed2", "custom_quadruped-flat-seed3"]
    assert mean["objectives"] == ["C_v", "C_tau"]  # what the terrain's files ask for
    for name in ("C_v", "C_tau"):  # each cell the mean of the seeds' costs
        pairs = zip(*(np.ravel(s["costs"][name]) for s in seeds), strict=True)
        assert np.allclose(np.ravel(mean["costs"][name]), [(a + b) / 2 for a, b in pairs])
        assert (out / "maps" / "custom_quadruped-flat-mean" / f"costmap_{name}.png").exists()
    result = json.loads((out / "reproduce.json").read_text())
    optima = result["maps"]["custom_quadruped-flat"]
    assert optima["seeds"] == 2 and optima["objectives"] == ["C_v", "C_tau"]
    assert set(result["runs"]) == {"2d_C_v_flat", "2d_C_tau_flat"}
    run = json.loads((out / "runs" / "2d_C_v_flat" / "summary.json").read_text())
    assert run["evaluations"] == 3  # the budget: 1 generation of 3
    assert (out / "runs" / "2d_C_v_flat" / "designs_on_costmap.png").exists()
    md = (out / "reproduce.md").read_text()
    assert "| custom_quadruped-flat (2 seeds) | C_v |" in md and "| 2d_C_tau_flat |" in md
    run = out / "runs" / "2d_C_tau_flat"
    first = json.loads((run / "wall.json").read_text())["wall_s"]
    assert result["runs"]["2d_C_tau_flat"]["wall_s"] == first > 0
    (run / "summary.json").unlink()  # as if killed at its end, before reproduce.json knew
    (out / "reproduce.json").write_text(json.dumps({**result, "wall_s": {}}))
    r = run_cli(*args, "--list")
    assert r.returncode == 0, r.stderr
    assert "map custom_quadruped-flat-seed2: done (" in r.stdout
    assert "run 2d_C_tau_flat: part-way (3 of 3 evaluations, " in r.stdout
    assert "run 2d_C_v_flat: done (" in r.stdout and "); not verified yet (legforge" in r.stdout
    r = run_cli(*args)
    assert r.returncode == 0, r.stderr
    assert r.stdout.count(": done") == 3 and "run 2d_C_tau_flat: running" in r.stdout
    assert (run / "summary.json").exists()
    walls = json.loads((out / "reproduce.json").read_text())["wall_s"]
    assert walls["2d_C_tau_flat"] > first  # both pieces' time
    run_v = json.loads((out / "reproduce.json").read_text())["runs"]["2d_C_v_flat"]
    saved = json.loads((out / "runs" / "2d_C_v_flat" / "wall.json").read_text())["wall_s"]
    assert run_v["wall_s"] == saved  # its folder's time, though reproduce.json had lost it
    r = run_cli(*args, "--unadapted", "--no-runs")  # the maps again without adaptation
    assert r.returncode == 0, r.stderr
    rho = json.loads((out / "reproduce.json").read_text())["adaptation"]["custom_quadruped-flat"]
    assert set(rho) == {"C_v", "C_tau"} and all(-1 <= v <= 1 for v in rho.values())
    md = (out / "reproduce.md").read_text()  # this piece ran maps only: the table keeps all
    assert "| 2d_C_tau_flat |" in md and "| custom_quadruped-flat (2 seeds) | C_v |" in md
    r = run_cli("reproduce", papers, "--out", out, "--budget", "lots")
    assert r.returncode == 2 and "GENERATIONSxPOPULATION" in r.stderr


def test_map_optima_pairs_the_seeds():
    def grid(scale):  # the cheapest cell is (1.0, 0.5); each seed scales every cell alike
        return {
            "names": ["a", "b"],
            "axes": [[0.5, 1.0], [0.5, 1.0]],
            "nominal": [1.0, 1.0],
            "objectives": ["C_v"],
            "costs": {"C_v": [[10 * scale, 8 * scale], [11 * scale, 10 * scale]]},
        }

    o = map_optima([grid(1.0), grid(1.3)])["C_v"]
    assert o["optimum"] == [1.0, 0.5] and o["nominal_cost"] == 11.5
    imp = o["improvement_percent"]  # paired by seed: the seeds' scale cancels
    assert abs(imp["mean"] - 20.0) < 1e-9 and abs(imp["low"] - 20.0) < 1e-9


def test_a_map_scores_what_its_terrains_files_ask_for(tmp_path):
    """ANYmal B's map scores torque, power and mcot (the Vitruvio comparison's objectives),
    and a map run with --only scores every objective of its terrain's files, not only the
    chosen file's."""
    for job in plan(ROOT / "paper" / "experiments", only="anymal_b_torque", runs=False):
        assert job.name.startswith("anymal_b-flat-seed")
        assert job.objectives == ("mcot", "torque", "power")
    files = {"a_power": ("power", "flat"), "b_C_v": ("C_v", "flat"), "c_mcot": ("mcot", "steps")}
    for stem, (cost, terrain) in files.items():
        data = {**TRAIN, "objective": {"type": cost}, "terrain": {"type": terrain}}
        (tmp_path / f"{stem}.yaml").write_text(yaml.safe_dump(data))
    (flat,) = plan(tmp_path, only="a_power", seeds=1, runs=False)
    assert flat.name == "custom_quadruped-flat-seed2" and flat.objectives == ("C_v", "power")


def test_a_quick_matrix_searches_unadapted_and_verifies_adapted(tmp_path):
    (tmp_path / "2d_C_v_flat.yaml").write_text(
        yaml.safe_dump({**TRAIN, "objective": {"type": "C_v"}})
    )
    (job,) = plan(tmp_path, maps=False, quick=True)
    assert job.name == "2d_C_v_flat-quick" and job.exp.adaptation.updates == 0
    assert job.exp.evaluation.verify_updates == TRAIN["adaptation"]["updates"]
    (job,) = plan(tmp_path, maps=False)
    assert job.name == "2d_C_v_flat" and job.exp.evaluation.verify_updates is None


def test_a_map_optimum_carries_its_specialised_policy_check(tmp_path):
    """The table reads the pair file `legforge verify MAP --design ... --against ...` wrote
    for the optimum and the nominal cell, under that objective only."""
    optima = {
        "objectives": ["C_v", "C_p"],
        "C_v": {"optimum": [0.7000000000000001, 0.9], "nominal": [1.0, 1.0]},
        "C_p": {"optimum": [1.0, 0.9], "nominal": [1.0, 1.0]},
    }
    folder = RunFolder(tmp_path / "map-seed0")
    check = {"improvement_percent": {"mean": 20.8, "low": 19.6, "high": 22.1}}
    folder.write_json(
        pair_file("C_v", [0.7, 0.9], [1.0, 1.0]),
        {**check, "established": True, "seeds": list(range(8))},
    )
    folder.write_json(
        pair_file("C_tau", [1.0, 0.9], [1.0, 1.0]), {**check, "established": True, "seeds": [0, 1]}
    )  # another objective's: not C_p's
    out = specialised(optima, [RunFolder(tmp_path / "map-seed1"), folder])
    assert out["C_v"]["verified"] == {**check, "established": True, "seeds": 8, "settled": None}
    assert out["C_p"]["verified"] is None
    assert _checked(out["C_v"]["verified"]) == "20.8% [19.6, 22.1], established (8 fresh seeds)"
    flipped = {**out["C_v"]["verified"], "settled": False}
    assert _checked(flipped).endswith("not settled (it changed from the fine-tunes' halfway)")


def test_the_run_table_says_whether_the_verdict_is_established():
    """A verdict's interval across zero reads "not established" in the words, not only in
    the numbers."""
    verdict = {
        "improvement_percent": {"mean": 2.915, "low": -1.648, "high": 7.479},
        "established": False,
        "seeds": list(range(100, 108)),
        "best_costs": [1.0] * 8,
    }
    run = {"best_design": {"thigh": 0.91, "shank": 1.022}, "improvement_percent": 14.0, "wall_s": 0}
    runs = {"2d_C_v_steps_hard": run | {"verdict": _verdict(verdict), "verified": None}}
    runs["no_verdict"] = run | {"verdict": _verdict(None), "verified": None}
    md = table({"maps": {}, "runs": runs})
    row = next(line for line in md.splitlines() if line.startswith("| 2d_C_v_steps_hard |"))
    assert "| 2.9% [-1.6, 7.5], not established (8 fresh seeds) |" in row
    assert "| (0.910, 1.022) | 14.0% |" in row
    said = {**verdict, "established": True, "improvement_percent": {"mean": 9.0, "low": 4.0}}
    said["improvement_percent"]["high"] = 14.0
    runs["2d_C_v_steps_hard"]["verdict"] = _verdict(said)
    assert "| 9.0% [4.0, 14.0], established (8 fresh seeds) |" in table({"maps": {}, "runs": runs})
    assert "| no_verdict | (0.910, 1.022) | 14.0% | - |" in table({"maps": {}, "runs": runs})


def test_the_list_says_what_verify_found_for_each_finished_job(tmp_path):
    (tmp_path / "2d_C_v_flat.yaml").write_text(
        yaml.safe_dump({**TRAIN, "objective": {"type": "C_v"}})
    )
    out = tmp_path / "out"
    mapped, run = plan(tmp_path, seeds=1)
    check = {"improvement_percent": {"mean": 20.8, "low": 19.6, "high": 22.1}}
    RunFolder(mapped.folder(out)).write_json(
        pair_file("C_v", [0.7, 0.9], [1.0, 1.0]), {**check, "established": True}
    )
    RunFolder(run.folder(out)).write_json("verify.json", {**check, "established": False})
    listed = {job["name"]: job["checks"] for job in listing([mapped, run], out)}
    assert listed[mapped.name] == [
        {"file": "verify-C_v-0.7-0.9-against-1-1.json", **check, "established": True,
         "settled": None}
    ]  # fmt: skip
    assert listed[run.name] == [
        {"file": "verify.json", **check, "established": False, "settled": None}
    ]


def test_the_list_says_how_long_a_part_way_job_has_to_go(tmp_path):
    (tmp_path / "2d_C_v_flat.yaml").write_text(
        yaml.safe_dump({**TRAIN, "objective": {"type": "C_v"}})  # 3 generations of 3
    )
    out = tmp_path / "out"
    (run,) = plan(tmp_path, maps=False)
    folder = run.folder(out)
    folder.mkdir(parents=True)
    walls = [50.0, 2.0, 3.0, 4.0]  # the first generation's slow start is not the pace
    lines = [json.dumps({"index": i, "cost": 1.0, "wall_s": w}) + "\n" for i, w in enumerate(walls)]
    damaged = "\x00\x00 not json\n"  # a damaged line is not a pace (resume reports it)
    lines = [damaged, *lines]
    (folder / "evaluations.jsonl").write_text("".join(lines) + '{"index": 4, "co')  # mid-write
    (job,) = listing([run], out)
    assert job["recorded"] == 5 and job["planned"] == 9
    assert job["left_s"] == 4 * 3.0  # 4 to go at the median of the last generation's 3
    assert _state(job) == (
        "part-way (5 of 9 evaluations; about 12 s of evaluations to go at the recent pace)"
    )
    (folder / "summary.json").write_text("{}")
    assert listing([run], out)[0]["left_s"] is None  # done: nothing to go
    (empty,) = listing([run], tmp_path / "elsewhere")
    assert empty["recorded"] == 0 and empty["left_s"] is None
