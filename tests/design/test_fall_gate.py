"""The fall gate: a design the policy does not walk is marked, and a verdict over it is never
established (summary.json, the command line, cost map cells)."""

import json

import numpy as np
import pytest
import yaml

from legforge.design.generation import fall_count, walks_summary
from legforge.design.verdict import verdict

from ..conftest import TRAIN, run_cli


def test_episodes_are_one_per_environment_and_one_more_per_ending_before_the_last_step():
    ended = np.zeros((5, 3), bool)
    fell = np.zeros((5, 3), bool)
    ended[1, 0] = fell[1, 0] = True  # a fall: the robot starts again
    ended[3, 2] = True  # a time-out: a new episode too
    ended[4, 1] = fell[4, 1] = True  # on the last step: no episode after it
    assert fall_count(ended, fell) == (2, 5)
    gate = walks_summary([{"metrics": {"falls": 2, "episodes": 5}}], 0.1)
    assert gate == {"fall_rate": 0.4, "walks": False, "max_fall_rate": 0.1}
    assert walks_summary([{"metrics": {"falls": 2}}], 0.1)["walks"] is None  # not counted


def test_a_verdict_over_designs_the_policy_falls_on_is_never_established():
    def score(designs, seed):  # the best is 20% cheaper, paired by seed, but falls half the time
        return [
            {
                "cost": 10.0 + seed if d[0] < 0.5 else 12.5 + seed,
                "metrics": {"falls": 5 if d[0] < 0.5 else 0, "episodes": 10},
            }
            for d in designs
        ]

    v = verdict(score, [0.4], [1.0], [], list(range(4)), max_fall_rate=0.1)
    assert v["improvement_percent"]["low"] > 0  # it would be established on its costs alone
    assert not v["walks"] and not v["established"]
    assert v["fall_rates"] == {"best": 0.5, "nominal": 0.0}
    assert verdict(score, [0.4], [1.0], [], list(range(4)), max_fall_rate=0.6)["established"]


@pytest.fixture(scope="module")
def limp_policy(tmp_path_factory):
    """A robot whose joints hold nothing (kp 1 N m/rad): it collapses in any scoring."""
    tmp = tmp_path_factory.mktemp("limp")
    data = {**TRAIN, "robot": {**TRAIN["robot"], "kp_nm_rad": 1.0, "kd_nms_rad": 0.1}}
    data["evaluation"] = {"steps": 60, "verify_seeds": 2}
    path = tmp / "exp.yaml"
    path.write_text(yaml.safe_dump(data))
    r = run_cli("train", path, "--out", tmp / "policy")
    assert r.returncode == 0, r.stderr
    data["policy"] = str(tmp / "policy")
    path.write_text(yaml.safe_dump(data))
    return path


def test_an_optimisation_says_the_policy_does_not_walk_and_establishes_nothing(
    limp_policy, tmp_path
):
    out = tmp_path / "run"
    r = run_cli("optimize", limp_policy, "--out", out)
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["falls"]["best"] > 0.1 and not summary["falls"]["walks"]
    v = summary["verdict"]
    assert not v["walks"] and not v["established"] and v["fall_rates"]["best"] > 0.1
    assert "the policy does not walk here (on the fresh seeds)" in r.stdout.replace("\n", " ")
    report = run_cli("report", out)
    assert "does not walk" in report.stdout


def test_cost_map_cells_the_policy_falls_on_are_marked(limp_policy, tmp_path):
    out = tmp_path / "map"
    r = run_cli("costmap", limp_policy, "--grid", "2x2", "--objectives", "C_v", "--out", out)
    assert r.returncode == 0, r.stderr
    data = json.loads((out / "costmap.json").read_text())
    assert data["max_fall_rate"] == 0.1
    assert all(rate > 0.1 for row in data["fall_rates"] for rate in row)
    assert "the policy does not walk at 4 of 4 scored cells" in r.stdout.replace("\n", " ")
