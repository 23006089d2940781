"""``legforge verify``: a specialised fine-tune at the best and at the nominal design,
both scored on fresh seeds; resumable, and refused on a folder that holds no optimum."""

import json

import yaml

from legforge.design.verdict import verify_seeds

from ..conftest import TRAIN, run_cli


def test_verify_fine_tunes_both_designs_and_reports_the_improvement(meta_policy, tmp_path):
    data = {**TRAIN, "optimizer": {**TRAIN["optimizer"], "generations": 1}}
    (tmp_path / "opt.yaml").write_text(yaml.safe_dump(data))
    run = tmp_path / "run"
    r = run_cli("optimize", tmp_path / "opt.yaml", "--policy", meta_policy, "--out", run)
    assert r.returncode == 0, r.stderr
    r = run_cli("verify", run, "--iterations", 2, "--seeds", 2)
    assert r.returncode == 0, r.stderr
    v = json.loads((run / "verify.json").read_text())
    summary = json.loads((run / "summary.json").read_text())
    assert v["best_design"] == list(summary["best_design"].values())
    assert v["nominal_design"] == [1.0, 1.0]
    assert v["seeds"] == verify_seeds(TRAIN["seed"], 2) and len(v["best_costs"]) == 2
    assert v["fine_tune"] == {"iterations": 2, "samples": 2 * 16 * 8, "from": str(meta_policy)}
    for label, design in (("best", v["best_design"]), ("nominal", [1.0, 1.0])):
        config = yaml.safe_load((run / "verify" / label / "config.yaml").read_text())
        assert config["training"]["type"] == "specialised"
        assert [d["nominal"] for d in config["robot"]["design"]] == design
        assert config["training"]["init_policy"] == str(meta_policy)
    assert "improvement" in r.stdout and "verify (" in r.stdout
    stamp = (run / "verify" / "best" / "checkpoints" / "last.pt").stat().st_mtime_ns
    r = run_cli("verify", run, "--iterations", 2, "--seeds", 2)  # finished: scored, not trained
    assert r.returncode == 0, r.stderr
    assert (run / "verify" / "best" / "checkpoints" / "last.pt").stat().st_mtime_ns == stamp
    assert json.loads((run / "verify.json").read_text())["best_costs"] == v["best_costs"]
    r = run_cli("report", run)
    assert r.returncode == 0 and "verify (" in r.stdout


def test_verify_refuses_a_folder_without_an_optimum(tmp_path):
    r = run_cli("verify", tmp_path)
    assert r.returncode == 2 and "no finished optimisation there" in r.stderr
