"""``policy: generator``: the fixed-gait baseline optimises and maps with no learning."""

import json

import yaml

from ..conftest import run_cli

GENERATOR = {
    "robot": {
        "type": "custom_quadruped",
        "design": [{"type": "thigh_length_scale"}, {"type": "shank_length_scale"}],
    },
    "terrain": {"type": "flat"},
    "objective": {"type": "C_v"},
    "environment": {"preset": "stride"},
    "optimizer": {"type": "cmaes", "generations": 2, "population": 3, "sigma": 0.3},
    "adaptation": {"num_envs": 8},  # updates left at the default: the generator has none
    "evaluation": {"steps": 40, "verify_seeds": 2},
    "policy": "generator",
    "seed": 2,
}


def test_the_trajectory_generator_alone_optimises_maps_and_is_not_fine_tuned(tmp_path):
    path = tmp_path / "gen.yaml"
    path.write_text(yaml.safe_dump(GENERATOR))
    r = run_cli("optimize", path, "--out", tmp_path / "run")
    assert r.returncode == 0, r.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["policy"] == "generator"
    assert summary["protocol"]["adaptation"]["updates"] == 0  # nothing adapts
    assert summary["verdict"]["adaptation_updates"] == 0
    lines = [json.loads(x) for x in (tmp_path / "run" / "evaluations.jsonl").open()]
    costs = {round(x["cost"], 6) for x in lines}
    assert len(costs) > 1 and all(x["metrics"]["adaptation_reward"] == [] for x in lines)
    r = run_cli("costmap", path, "--grid", "2x2", "--objectives", "C_v", "--out", tmp_path / "map")
    assert r.returncode == 0, r.stderr
    data = json.loads((tmp_path / "map" / "costmap.json").read_text())
    assert len({c for row in data["costs"]["C_v"] for c in row}) == 4
    r = run_cli("verify", tmp_path / "run", "--iterations", "1")
    assert r.returncode == 2 and "no controller to fine-tune" in r.stderr


def test_the_fixed_gait_files_of_the_reproduction_validate():
    from legforge.workflows import validate

    from ..conftest import ROOT

    files = sorted((ROOT / "paper" / "fixed-gait").glob("*.yaml"))
    assert len(files) == 2
    for f in files:
        assert validate(f)["policy"] == "generator"
