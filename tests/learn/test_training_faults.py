"""A training killed at any point resumes to exactly the uninterrupted run (issue 19)."""

import json
import random
import shutil
import signal
import subprocess
import sys
import time

import pytest
import torch
import yaml

from ..conftest import run_cli

EXPERIMENT = {
    "robot": {
        "type": "custom_quadruped",
        "design": [{"type": "thigh_length_scale"}, {"type": "shank_length_scale"}],
    },
    "terrain": {"type": "flat"},
    "objective": {"type": "C_v"},
    "training": {
        "iterations": 8,
        "num_envs": 32,
        "steps_per_env": 24,
        "checkpoint_every": 2,
        "num_mini_batches": 2,
        "num_learning_epochs": 1,
        "hidden_dims": [32, 32],
        "terrains": [{"type": "flat"}, {"type": "hills"}],  # curriculum rows move too
        "meta_batch": 2,
    },
    "seed": 4,
}


def rows(run) -> list[dict]:
    lines = (run / "train.jsonl").read_text().splitlines()
    return [{k: v for k, v in json.loads(x).items() if not k.endswith("_s")} for x in lines]


def weights(run) -> dict:
    return torch.load(run / "checkpoints" / "last.pt", weights_only=True)["actor"]


def killed_then_resumed(path, mode: str, run, after_s: float) -> str:
    """Start the training, SIGKILL it after ``after_s``, then finish it as a user would."""
    cmd = [sys.executable, "-m", "legforge.cli", "train", str(path), "--mode", mode]
    proc = subprocess.Popen(
        [*cmd, "--out", str(run)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    time.sleep(after_s)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    r = run_cli("train", path, "--mode", mode, "--resume", run)
    if r.returncode == 0:
        return "resumed"
    # killed before its first checkpoint: the message says so, and how to start again
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert "holds no checkpoint yet" in r.stderr or "no such folder" in r.stderr, r.stderr
    shutil.rmtree(run, ignore_errors=True)
    r = run_cli("train", path, "--mode", mode, "--out", run)
    assert r.returncode == 0, r.stderr
    return "restarted"


@pytest.mark.parametrize("mode", ["naive", "fomaml"])
def test_sigkill_at_random_points_then_resume_gives_the_uninterrupted_run(mode, tmp_path):
    path = tmp_path / "train.yaml"
    path.write_text(yaml.safe_dump(EXPERIMENT))
    reference = tmp_path / "reference"
    t0 = time.perf_counter()
    r = run_cli("train", path, "--mode", mode, "--out", reference)
    assert r.returncode == 0, r.stderr
    duration = time.perf_counter() - t0
    rng = random.Random(f"{mode}-kills")
    outcomes = []
    for k, after in enumerate([0.3, *(rng.uniform(0.5, duration) for _ in range(2))]):
        run = tmp_path / f"killed-{k}"
        outcomes.append(killed_then_resumed(path, mode, run, after))
        assert rows(run) == rows(reference), (k, after)  # every row, to the last digit
        final, expected = weights(run), weights(reference)
        assert all(torch.equal(final[key], expected[key]) for key in expected), (k, after)
    assert outcomes[0] == "restarted"  # killed while starting: nothing to resume yet


def test_a_resume_of_a_folder_that_never_was_says_so(tmp_path):
    path = tmp_path / "train.yaml"
    path.write_text(yaml.safe_dump(EXPERIMENT))
    r = run_cli("train", path, "--resume", tmp_path / "nowhere")
    assert r.returncode == 2 and "no such folder; the run was never started there" in r.stderr
    (tmp_path / "empty").mkdir()
    r = run_cli("train", path, "--resume", tmp_path / "empty")
    assert r.returncode == 2 and "holds no checkpoint yet" in r.stderr
    assert "policy" not in r.stderr  # not mistaken for a policy name


def test_a_training_refused_while_it_is_built_leaves_no_run_folder(tmp_path):
    path = tmp_path / "train.yaml"
    path.write_text(yaml.safe_dump(EXPERIMENT))  # 32 x 32 networks
    out = tmp_path / "run"
    r = run_cli("train", path, "--init-policy", "custom_quadruped-2d-naive", "--out", out)
    assert r.returncode == 2 and "its networks do not fit this experiment" in r.stderr
    assert "run folder" not in r.stdout and not out.exists()


def test_a_resume_compares_the_experiment_not_where_it_started():
    """init_policy says where a run started; a resume goes on from its checkpoint, so a
    stage file that names its start (a run folder) resumes a run started with --init-policy."""
    from legforge.learn.training import _identity

    def exp(init, lr=0.001):
        return {"training": {"init_policy": init, "iterations": 5, "learning_rate": lr}}

    assert _identity(exp("~/runs/stage1")) == _identity(exp("/root/runs/stage1"))
    assert _identity(exp("a")) != _identity(exp("a", lr=0.002))
