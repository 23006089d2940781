"""Every run folder says where it was computed (run.json), `legforge report` shows it, and
a resume on a machine that computes differently warns, naming what differs."""

import json

import yaml

from legforge.runs.provenance import NUMERIC_PATH, collect, differences

from ..conftest import TRAIN, run_cli


def test_provenance_names_the_cpu_the_numeric_path_and_the_versions():
    p = collect({"adaptation": {"precision": "fp32"}, "training": {"precision": "auto"}})
    assert p["cpu"] and p["cpu_count"] >= 1 and isinstance(p["isa"], list)
    assert p["kernels"] and p["torch_capability"] and p["adaptation_precision"] == "fp32"
    assert p["training_precision"] in ("fp32", "bf16")
    assert set(p["versions"]) == {"legforge", "torch", "mujoco", "rsl-rl-lib", "nevergrad", "numpy"}
    assert all(p["versions"].values())
    assert differences(p, p) == []
    other = {**p, "torch_capability": "AVX512", "versions": {**p["versions"], "torch": "9.9"}}
    assert differences(p, other) == [
        f"torch_capability: {p['torch_capability']} -> AVX512",
        f"version:torch: {p['versions']['torch']} -> 9.9",
    ]
    assert len(NUMERIC_PATH) == len(set(NUMERIC_PATH))


def test_run_json_is_written_shown_and_checked_on_resume(tmp_path, meta_policy):
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump({**TRAIN, "policy": str(meta_policy)}))
    out = tmp_path / "run"
    r = run_cli("optimize", path, "--out", out)
    assert r.returncode == 0, r.stderr
    record = json.loads((out / "run.json").read_text())
    started = record["started"]
    assert record["resumed"] == [] and started["adaptation_precision"] == "fp32"
    # as if the run had been started on an AVX-512 machine with native kernels
    record["started"] = {**started, "kernels": "native", "torch_capability": "AVX512"}
    (out / "run.json").write_text(json.dumps(record))
    r = run_cli("optimize", path, "--resume", out)
    assert r.returncode == 0, r.stderr
    said = " ".join(r.stderr.split())
    assert (
        "warning:" in said and f"torch_capability: AVX512 -> {started['torch_capability']}" in said
    )
    assert f"kernels: native -> {started['kernels']}" in said
    assert len(json.loads((out / "run.json").read_text())["resumed"]) == 1
    r = run_cli("report", out)
    assert r.returncode == 0, r.stderr
    shown = " ".join(r.stdout.split())
    assert f"computed on: {started['cpu']}" in shown and "resume 1 on" in shown
    assert "torch_capability: AVX512" in shown
    # a resume where the run started says nothing
    (out / "run.json").write_text(json.dumps({"started": started, "resumed": []}))
    r = run_cli("optimize", path, "--resume", out)
    assert r.returncode == 0 and "warning" not in r.stderr
