"""``legforge verify``: a specialised fine-tune at the best and at the nominal design,
both scored on fresh seeds; resumable, and refused on a folder that holds no optimum."""

import json
import re

import yaml

from legforge.config.loader import load_experiment
from legforge.config.overrides import override
from legforge.design.verdict import verify_seeds
from legforge.design.verify import made_before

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
    # the fine-tunes' halfway checkpoints (update 1 of 2) scored on the same seeds
    assert v["halfway"]["iteration"] == 1 and isinstance(v["settled"], bool)
    assert v["halfway"]["best_mean"] != v["best_mean"]  # other weights: other costs
    assert (run / "verify" / "best" / "checkpoints" / "model_1.pt").exists()
    assert "at update 1 of the fine-tunes: C_tau " in " ".join(r.stdout.split())
    # the README's verify output (a long run) has the form this one has, numbers aside
    readme = (ROOT / "README.md").read_text()
    shown = readme[readme.index("```\nverify (") + 4 :].split("```")[0]
    printed = r.stdout[r.stdout.index("verify (") :].split("\nat update")[0]
    assert _form(shown) == _form(printed)
    stamp = (run / "verify" / "best" / "checkpoints" / "last.pt").stat().st_mtime_ns
    r = run_cli("verify", run, "--iterations", 2, "--seeds", 2)  # finished: scored, not trained
    assert r.returncode == 0, r.stderr
    assert (run / "verify" / "best" / "checkpoints" / "last.pt").stat().st_mtime_ns == stamp
    assert json.loads((run / "verify.json").read_text())["best_costs"] == v["best_costs"]
    r = run_cli("report", run)
    assert r.returncode == 0 and "verify (" in r.stdout
    # any two designs: the best and the nominal given by value reproduce verify.json's
    # figures to the digit (the same fine-tunes, trained again in folders of their own)
    best = dict(summary["best_design"])
    pair = [f"--design={k}={x!r}" for k, x in best.items()]
    r = run_cli("verify", run, *pair, "--against", "shank_length_scale=1", "--iterations", 2,
                "--seeds", 2, "--objective", "C_tau")  # fmt: skip
    assert r.returncode == 0, r.stderr
    cells = "-".join(f"{x:g}" for x in best.values())
    again = json.loads((run / f"verify-C_tau-{cells}-against-1-1.json").read_text())
    assert again["best_costs"] == v["best_costs"] and again["nominal_costs"] == v["nominal_costs"]
    assert again["pair"] and (run / "verify" / "1-1" / "checkpoints" / "last.pt").exists()
    r = run_cli("report", run)  # both checks, the run's and the pair's
    assert r.returncode == 0 and " ".join(r.stdout.split()).count("verify (") == 2
    # a folder with only a config.yaml (a cost map's) takes a pair, not a best design
    only = tmp_path / "map"
    only.mkdir()
    (only / "config.yaml").write_text((run / "config.yaml").read_text())
    r = run_cli("verify", only, "--design", "thigh_length_scale=0.8", "--iterations", 1)
    assert r.returncode == 2 and "give both --design and --against" in r.stderr
    r = run_cli("verify", only, "--design", "thigh_length_scale=1.6", "--against",
                "thigh_length_scale=1", "--iterations", 1)  # fmt: skip
    assert r.returncode == 2 and "thigh_length_scale=1.6" in r.stderr
    assert "outside its bounds [0.6, 1.4]" in r.stderr and "Traceback" not in r.stderr
    r = run_cli("verify", only, "--design", "thigh_length_scale=0.8", "--against",
                "thigh_length_scale=1", "--objective", "C_tua")  # fmt: skip
    assert r.returncode == 2 and "Did you mean 'C_tau'" in r.stderr, r.stderr
    pair = ["--design", "thigh_length_scale=0.8", "--against", "thigh_length_scale=1"]
    (only / "costmap.json").write_text(json.dumps({"objectives": ["C_v", "C_tau"]}))
    r = run_cli("verify", only, *pair, "--iterations", 1)
    assert r.returncode == 2 and "several objectives (C_v, C_tau)" in r.stderr
    r = run_cli("verify", only, *pair, "--iterations", 1, "--seeds", 2, "--objective", "C_v")
    assert r.returncode == 0, r.stderr
    assert "at (0.800, 1.000) against" in " ".join(r.stdout.split())
    assert (only / "verify-C_v-0.8-1-against-1-1.json").exists()


def test_a_fine_tune_made_beside_the_run_for_the_same_training_is_copied(meta_policy, tmp_path):
    runs = {}
    for cost in ("C_v", "C_tau"):  # two files of one matrix: only the objective differs
        data = {
            **TRAIN,
            "objective": {"type": cost},
            "optimizer": {**TRAIN["optimizer"], "generations": 1},
        }
        (tmp_path / f"{cost}.yaml").write_text(yaml.safe_dump(data))
        runs[cost] = tmp_path / "runs" / cost
        r = run_cli(
            "optimize", tmp_path / f"{cost}.yaml", "--policy", meta_policy, "--out", runs[cost]
        )
        assert r.returncode == 0, r.stderr
    r = run_cli("verify", runs["C_v"], "--iterations", 2, "--seeds", 2)
    assert r.returncode == 0, r.stderr
    assert "reused" not in json.loads((runs["C_v"] / "verify.json").read_text())["fine_tune"]
    r = run_cli("verify", runs["C_tau"], "--iterations", 2, "--seeds", 2)
    assert r.returncode == 0, r.stderr
    v = json.loads((runs["C_tau"] / "verify.json").read_text())
    first = runs["C_v"] / "verify" / "nominal"
    assert v["fine_tune"]["reused"]["nominal"] == str(first)
    assert "nominal design's fine-tune was copied from" in " ".join(r.stdout.split())
    copied = runs["C_tau"] / "verify" / "nominal" / "checkpoints"
    for name in ("last.pt", "model_1.pt"):  # the halfway checkpoint too
        assert (copied / name).read_bytes() == (first / "checkpoints" / name).read_bytes()
    # anything that changes the training makes a fine-tune of its own
    exp = load_experiment(copied.parent / "config.yaml")
    elsewhere = tmp_path / "runs" / "other" / "verify" / "nominal"
    assert made_before(exp, elsewhere) in {first, copied.parent}  # either run's
    for change in ({"seed": 1}, {"training": {"iterations": 3}}, {"terrain": {"type": "hills"}}):
        assert made_before(override(exp, change, "test"), elsewhere) is None


def test_verify_refuses_a_folder_without_an_optimum(tmp_path):
    r = run_cli("verify", tmp_path)
    assert r.returncode == 2 and "no finished optimisation there" in r.stderr
    r = run_cli("verify", tmp_path, "--design", "thigh_length_scale=1", "--against", "a=1")
    assert r.returncode == 2 and "no config.yaml there" in r.stderr


def test_a_ranking_that_changes_between_the_halfway_and_the_last_checkpoints_is_not_settled():
    from legforge.cli import console
    from legforge.cli.design import _print_halfway
    from legforge.design.verify import halfway, outcome

    def said(mean, low, high):
        return {"improvement_percent": {"mean": mean, "low": low, "high": high},
                "established": low > 0}  # fmt: skip

    assert [outcome(said(*x)) for x in ((5, 1, 9), (0, -3, 3), (-25, -28, -21))] == [
        "better",
        "tie",
        "worse",
    ]
    assert (halfway(100), halfway(2), halfway(1)) == (50, 1, 1)
    v = {
        "objective": "C_v", "seeds": list(range(8)), "fine_tune": {"iterations": 100},
        "settled": outcome(said(-24.7, -27.9, -21.5)) == outcome(said(-0.05, -3.1, 3.0)),
        "halfway": {"iteration": 50, "best_mean": 105.4, "nominal_mean": 105.4,
                    **said(-0.05, -3.1, 3.0)},
    }  # fmt: skip
    with console.capture() as out:
        _print_halfway(v)
    text = " ".join(out.get().split())
    assert "at update 50 of the fine-tunes: C_v 105.4 against 105.4" in text
    assert "the ranking changed by update 100, so it is not settled" in text
