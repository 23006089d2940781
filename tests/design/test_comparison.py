"""``legforge reproduce DIR --report``: the paper's tables beside ours, kept in
REPRODUCTION.md as the command writes it."""

import json

import yaml

from legforge.design.comparison import agreement, comparison, record, table

from ..conftest import ROOT, run_cli

REFERENCE = ROOT / "paper" / "paper-results.yaml"
RECORDS = ROOT / "paper" / "results"  # the matrix's finished runs and maps, as recorded
EXPERIMENTS = ROOT / "paper" / "experiments"
START, END = "<!-- comparison: start -->", "<!-- comparison: end -->"


def test_agreement_is_per_coordinate_by_side_of_nominal_and_by_value():
    got = agreement([0.70, 0.89, 7.45], [1.02, 0.99, 7.05], [1.0, 1.0, 5.6])
    assert got == {"side": [False, True, True], "near": [False, True, True]}
    assert agreement([1.0], [1.02], [1.0]) == {"side": [False], "near": [True]}  # at nominal


def test_reproduction_opens_with_the_table_the_command_writes():
    text = (ROOT / "REPRODUCTION.md").read_text()
    assert START in text and END in text, "REPRODUCTION.md lost its generated comparison"
    written = text.split(START, 1)[1].split(END, 1)[0].strip()
    now = table(comparison(EXPERIMENTS, RECORDS, REFERENCE)).strip()
    assert written == now, (
        "REPRODUCTION.md's comparison differs from what `legforge reproduce paper/experiments "
        "--report --out paper/results` writes: paste paper/results/comparison.md between its "
        "markers"
    )
    assert text.split("\n## ")[1].startswith("The paper beside ours")  # it opens the file


def test_a_row_comes_from_the_search_its_verdict_and_its_falls(tmp_path):
    (tmp_path / "paper").mkdir()
    for f in ("2d_C_v_flat.yaml", "anymal_b_torque.yaml"):
        (tmp_path / "paper" / f).write_text((EXPERIMENTS / f).read_text())
    run = tmp_path / "out" / "runs" / "2d_C_v_flat"
    run.mkdir(parents=True)
    names = ["thigh_length_scale", "shank_length_scale"]
    summary = {
        "objective": "C_v",
        "names": names,
        "best_design": dict(zip(names, [1.1, 0.95], strict=True)),
        "protocol": {"num_envs": 300},
        "falls": {"best": 0.25, "nominal": 0.0, "max_fall_rate": 0.1, "walks": False},
        "verdict": {"improvement_percent": {"mean": 3.0, "low": 1.0, "high": 5.0}},
    }
    (run / "summary.json").write_text(json.dumps(summary))
    causes = tmp_path / "causes.yaml"
    causes.write_text(yaml.safe_dump({"2d_C_v_flat": {"cause": "measured X", "where": "here"}}))
    result = comparison(tmp_path / "paper", tmp_path / "out", REFERENCE, causes)
    rows = {r["experiment"]: r for r in result["rows"]}
    row = rows["2d_C_v_flat"]
    assert row["paper"]["design"] == [1.02, 0.99] and row["ours"]["design"] == [1.1, 0.95]
    assert row["agreement"] == {"side": [True, True], "near": [True, True]}
    assert rows["anymal_b_torque"]["paper"] is None and rows["anymal_b_torque"]["ours"] is None
    assert result["counts"] == {
        "compared": 1, "side": 1, "near": 1, "without_paper": 1, "not_run": 1
    }  # fmt: skip
    # its compact record (one file, no run outputs) gives the same rows
    (written,) = record(tmp_path / "out", tmp_path / "records")
    assert written.endswith("runs/2d_C_v_flat.json")
    assert comparison(tmp_path / "paper", tmp_path / "records", REFERENCE, causes) == result
    text = table(result)
    assert "25% **does not walk**" in text and "the policy does not walk here" in text
    assert "measured X (here)" in text


def test_a_missing_reference_is_named(tmp_path):
    r = run_cli(
        "reproduce", EXPERIMENTS, "--report", "--out", tmp_path,
        "--reference", tmp_path / "nope.yaml",
    )  # fmt: skip
    assert r.returncode == 2 and "nope.yaml" in r.stderr and "cannot be read" in r.stderr
    assert "Traceback" not in r.stderr
