"""The verdict: best against nominal (and runners-up) on fresh seeds, paired by seed."""

import json

import numpy as np
import pytest
import yaml

from legforge.design.verdict import runners_up, verdict, verify_seeds

from ..conftest import TRAIN, run_cli


def test_verdict_pairs_by_seed_and_says_when_an_improvement_is_not_established():
    rng = np.random.default_rng(0)
    noise = {s: rng.normal(0, 1.0) for s in range(8)}

    def score(designs, seed):  # every design moves with its seed; the best is 5% cheaper
        base = 20.0 + 3.0 * noise[seed]
        return [base * (1 - 0.05 * (d[0] < 0.5)) for d in designs]

    v = verdict(score, [0.4], [1.0], [[0.45]], list(range(8)))
    imp = v["improvement_percent"]
    assert imp["mean"] == pytest.approx(5.0) and imp["low"] == pytest.approx(5.0)
    assert v["established"]  # paired by seed: the seed's noise cancels
    (runner,) = v["runners_up"]
    assert runner["more_than_best"]["mean"] == pytest.approx(0.0) and not runner["separable"]

    def unpaired(designs, seed):  # no real difference: which design gains flips by seed
        return [20.0 if (i == 0) == (seed % 2 == 0) else 24.0 for i, _ in enumerate(designs)]

    v = verdict(unpaired, [0.4], [1.0], [], list(range(8)))
    assert v["improvement_percent"]["low"] < 0 < v["improvement_percent"]["high"]
    assert not v["established"]


def test_runners_up_are_distinct_scored_and_feasible():
    history = [
        {"design": [0.50, 0.50], "cost": 1.0},  # the best
        {"design": [0.52, 0.50], "cost": 1.1},  # too close to it
        {"design": [0.90, 0.50], "cost": 1.2, "feasible": False},
        {"design": [0.70, 0.50], "cost": 1.3},
        {"design": [0.71, 0.50], "cost": 1.4},  # too close to the first runner-up
        {"design": [0.20, 0.90], "cost": 1e12},  # not scored
        {"design": [0.20, 0.20], "cost": 1.5},
    ]
    got = runners_up(history, [0.5, 0.5], [0.0, 0.0], [1.0, 1.0], 3)
    assert got == [[0.70, 0.50], [0.20, 0.20]]


def test_an_optimisation_ends_with_its_verdict(tmp_path, meta_policy):
    data = {**TRAIN, "policy": str(meta_policy), "evaluation": {"steps": 10, "verify_seeds": 3}}
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "run"
    r = run_cli("optimize", path, "--out", out)
    assert r.returncode == 0, r.stderr
    v = json.loads((out / "summary.json").read_text())["verdict"]
    assert v["seeds"] == verify_seeds(TRAIN["seed"], 3)
    assert not {TRAIN["seed"], TRAIN["seed"] + 1} & set(v["seeds"])  # never the optimiser's
    assert len(v["best_costs"]) == len(v["nominal_costs"]) == 3 and len(v["runners_up"]) == 1
    said = " ".join(r.stdout.split())
    assert "verdict on 3 fresh seeds:" in said and "95% interval" in said
    assert "runner-up (" in said
    # a resume of the finished run keeps the verdict (nothing scored again)
    before = (out / "summary.json").read_text()
    assert run_cli("optimize", path, "--resume", out).returncode == 0
    assert (
        json.loads((out / "summary.json").read_text())["verdict"] == json.loads(before)["verdict"]
    )


def test_a_search_without_adaptation_is_checked_by_an_adapted_verdict(tmp_path, meta_policy):
    """``adaptation.updates: 0`` with ``evaluation.verify_updates``: the verdict's designs
    are adapted as a search with those updates adapts them (the same nominal costs)."""

    def run(name, updates, verify_updates=None):
        evaluation = {"steps": 10, "verify_seeds": 2, "verify_updates": verify_updates}
        adaptation = {**TRAIN["adaptation"], "updates": updates}
        data = {**TRAIN, "policy": str(meta_policy), "evaluation": evaluation}
        path = tmp_path / f"{name}.yaml"
        path.write_text(yaml.safe_dump({**data, "adaptation": adaptation}))
        r = run_cli("optimize", path, "--out", tmp_path / name)
        assert r.returncode == 0, r.stderr
        return json.loads((tmp_path / name / "summary.json").read_text())["verdict"], r.stdout

    adapted, _ = run("adapted", 1)
    unadapted, _ = run("unadapted", 0)
    checked, said = run("checked", 0, verify_updates=1)
    assert unadapted["nominal_costs"] != adapted["nominal_costs"]  # adaptation moves costs
    assert checked["nominal_costs"] == adapted["nominal_costs"]
    assert checked["adaptation_updates"] == 1 and unadapted["adaptation_updates"] == 0
    assert "with 1 adaptation updates (the search's 0)" in " ".join(said.split())
