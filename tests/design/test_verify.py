"""``legforge verify``: a specialised fine-tune at the best and at the nominal design,
both scored on fresh seeds; resumable, and refused on a folder that holds no optimum."""

import json
import re

import yaml

from legforge.design.verdict import verify_seeds

from ..conftest import ROOT, TRAIN, run_cli


def _form(text: str) -> str:
    """A verify line with its numbers blanked and its closing verdict in one of its two
    wordings."""
    line = re.sub(r"-?\d+(\.\d+)?(e[+-]?\d+)?", "#", " ".join(text.split()))
    line = re.sub(r"\bC_\w+", "COST", line)  # the README's run is C_v's, this one C_tau's
    head, _, verdict = line.partition("): ")
    head2, _, verdict = verdict.partition("): ")
    said = {
        "the optimum still wins with its own controller": "said",
        "with its own controller the optimum's lead is not established": "said",
    }
    return f"{head}): {head2}): {said.get(verdict.strip(), verdict)}"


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
    # the README's verify output (a long run) has the form this one has, numbers aside
    readme = (ROOT / "README.md").read_text()
    shown = readme[readme.index("```\nverify (") + 4 :].split("```")[0]
    printed = r.stdout[r.stdout.index("verify (") :].split("\nwritten to")[0]
    assert _form(shown) == _form(printed)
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
