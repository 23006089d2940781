"""Executors and faults: same costs on every executor, workers killed mid-candidate,
diverging simulations, kills of the main process, damaged files, full and read-only disks."""

import contextlib
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import torch
import yaml

from legforge.api.errors import UserError
from legforge.config.loader import load_experiment
from legforge.design import optimization
from legforge.design.generation import WORST_COST, GenerationEvaluator
from legforge.design.optimization import optimize
from legforge.testing import KillWorker

from ..conftest import TRAIN, run_cli

EXECUTORS = {
    "process": {"type": "process", "workers": 2},
    "ray": {"type": "ray", "workers": 2},
}


@pytest.fixture(scope="module")
def ray_instance():
    """One local Ray instance for the module's ray tests (the executor reuses a running
    instance and leaves it running)."""
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=os.cpu_count(), include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


@pytest.fixture
def executor(request):
    """The executor section of the test's ``name`` parameter (starting Ray for ray)."""

    def section(name, **changes):
        if name == "ray":
            request.getfixturevalue("ray_instance")
        return {**EXECUTORS[name], **changes}

    return section


@pytest.fixture(scope="module")
def write(meta_policy, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("experiments")

    def make(name="exp", **changes):
        data = {**json.loads(json.dumps(TRAIN)), "policy": str(meta_policy), **changes}
        path = tmp / f"{name}.yaml"
        path.write_text(yaml.safe_dump(data))
        return path

    return make


def costs(run_dir) -> dict:
    lines = (run_dir / "evaluations.jsonl").read_text().splitlines()
    records = [json.loads(x) for x in lines]
    keys = [(r["generation"], r["index"]) for r in records]
    assert len(keys) == len(set(keys)), "an evaluation was recorded twice"
    return {k: r["cost"] for k, r in zip(keys, records, strict=True)}


@pytest.fixture(scope="module")
def reference_dir(write, tmp_path_factory):
    """The local executor's run: every other executor and every fault must reproduce it."""
    out = tmp_path_factory.mktemp("reference") / "run"
    optimize(load_experiment(write()), out)
    return out


@pytest.fixture(scope="module")
def reference(reference_dir):
    return costs(reference_dir)


def _with_faults(monkeypatch, marks, times, first=0):
    real = optimization._setup

    def faulty(*args, **kwargs):
        setup, policy, exp = real(*args, **kwargs)
        return KillWorker(setup, marks, times, first), policy, exp

    monkeypatch.setattr(optimization, "_setup", faulty)


# --- executors ------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(EXECUTORS))
def test_every_executor_gives_the_local_costs(name, executor, write, reference, tmp_path):
    out = tmp_path / "run"
    optimize(load_experiment(write(name, executor=executor(name))), out)
    assert costs(out) == reference  # to the last digit


@pytest.mark.parametrize("name", list(EXECUTORS))
def test_a_worker_killed_mid_candidate_is_replaced_and_the_task_rerun(
    name, executor, write, reference, tmp_path, monkeypatch
):
    marks = tmp_path / "marks"
    marks.mkdir()
    _with_faults(monkeypatch, marks, times=2)
    out = tmp_path / "run"
    optimize(load_experiment(write(name, executor=executor(name))), out)
    # 3 generations of 2 tasks and the nominal design: 7 tasks, 2 of them run twice
    assert len(list(marks.iterdir())) == 9
    assert costs(out) == reference


@pytest.mark.parametrize("name", list(EXECUTORS))
def test_workers_dying_past_the_retry_limit_stop_a_resumable_run(
    name, executor, write, reference, tmp_path, monkeypatch
):
    path = write(f"{name}-retries", executor=executor(name, workers=1, retries=1))
    marks = tmp_path / "marks"
    marks.mkdir()
    _with_faults(monkeypatch, marks, times=1000, first=1)  # generation 0's one task passes
    out = tmp_path / "run"
    with pytest.raises(UserError) as err:
        optimize(load_experiment(path), out)
    message = str(err.value)
    assert "lost its worker 2 times" in message and "retries is 1" in message
    assert f"resume={out}" in message  # as the Python API names it
    assert set(costs(out)) == {(0, 0), (0, 1), (0, 2)}  # what was done is kept
    monkeypatch.undo()
    optimize(load_experiment(path), out, resume=True)
    assert costs(out) == reference


def test_a_diverging_simulation_gives_the_worst_cost_with_its_reason(
    write, reference, reference_dir, tmp_path, monkeypatch
):
    first = json.loads((reference_dir / "evaluations.jsonl").read_text().splitlines()[0])
    victim, blown = np.array(first["design"]), []
    real = GenerationEvaluator._score

    def blow_up(self, env, learners, steps, n, seed, timing):
        original = env.step

        def step(actions):
            out = original(actions)
            if len(blown) < 3 and np.allclose(env.designs[0], victim):
                env.qvel[0] = 1e30  # the first simulation of the first candidate
                blown.append(1)
            return out

        env.step = step
        return real(self, env, learners, steps, n, seed, timing)

    monkeypatch.setattr(GenerationEvaluator, "_score", blow_up)
    out = tmp_path / "run"
    optimize(load_experiment(write()), out)
    records = [json.loads(x) for x in (out / "evaluations.jsonl").read_text().splitlines()]
    hit = records[0]
    assert hit["cost"] == WORST_COST and "diverged while scoring" in hit["reason"], hit
    assert all(v is None or np.isfinite(v) for r in records for v in r["costs"].values())
    # the other candidates of its batch, and the later generations, are untouched
    assert {(r["generation"], r["index"]): r["cost"] for r in records[1:3]} == {
        k: v for k, v in reference.items() if k in {(0, 1), (0, 2)}
    }
    summary = json.loads((out / "summary.json").read_text())
    assert summary["best_cost"] < WORST_COST


# --- the main process killed, damaged files ---------------------------------------------


def _kill_and_resume(path, out, delay, env=None, between=None, ready=None):
    """Start an optimisation, SIGKILL it ``delay`` seconds after its run folder exists (and,
    given ``ready``, after ``ready()`` turns true), then resume it."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "legforge.cli", "optimize", str(path), "--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
    )
    deadline = time.time() + 120
    started = ready or (lambda: True)
    while not ((out / "config.yaml").exists() and started()) and time.time() < deadline:
        time.sleep(0.05)
    time.sleep(delay)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    if between is not None:
        between()
    return run_cli("optimize", path, "--resume", out, env=env)


def test_sigkill_with_ray_workers_then_resume_leaves_no_ray_daemon(write, reference, tmp_path):
    """The killed run's local Ray instance is stopped by the resume, which ends with the
    reference's costs."""
    pytest.importorskip("ray")
    from legforge.plugins.executors.ray import _alive, _session_pids

    records = tmp_path / "ray-records"
    env = {**os.environ, "LEGFORGE_RAY_RECORDS": str(records)}
    path = write("ray-kill", executor=EXECUTORS["ray"])
    out = tmp_path / "run"
    left = {}

    def look():  # what the killed run left
        found = [json.loads(f.read_text()) for f in records.glob("*.json")]
        left["sessions"] = [r["session"] for r in found]
        left["pids"] = [p for r in found for p in r["pids"]]
        left["alive"] = [p for p in left["pids"] if _alive(p)]
        left["alive"] += [p for s in left["sessions"] for p in _session_pids(s) if _alive(p)]

    # killed once its Ray instance is recorded (slow machines take well over 10 s to start
    # Ray) and its workers had a few seconds to start candidates
    recorded = lambda: any(records.glob("*.json"))  # noqa: E731
    r = _kill_and_resume(path, out, delay=4.0, env=env, between=look, ready=recorded)
    assert r.returncode == 0, r.stderr
    assert costs(out) == reference
    assert left["pids"], "the killed run recorded no Ray instance"
    survivors = [p for p in left["pids"] if _alive(p)]
    survivors += [p for s in left["sessions"] for p in _session_pids(s) if _alive(p)]
    assert not survivors  # none of its daemons or workers outlived the resume
    assert not list(records.glob("*.json"))  # the resumed run's own instance shut down


@pytest.mark.parametrize("seed", [5, 17, 29])
def test_sigkill_of_the_main_process_then_resume(seed, write, reference, tmp_path):
    path = write()
    out = tmp_path / "run"
    r = _kill_and_resume(path, out, delay=random.Random(seed).uniform(0.5, 8.0))
    assert r.returncode == 0, r.stderr
    assert costs(out) == reference


def test_sigkill_with_process_workers_then_resume(write, reference, tmp_path):
    path = write("process-kill", executor=EXECUTORS["process"])
    out = tmp_path / "run"
    r = _kill_and_resume(path, out, delay=4.0)
    assert r.returncode == 0, r.stderr
    assert costs(out) == reference


def test_damaged_run_files_at_resume(write, tmp_path):
    path = write()
    out = tmp_path / "run"
    assert run_cli("optimize", path, "--out", out).returncode == 0
    before = (out / "evaluations.jsonl").read_text()
    # a damaged derived file is made again
    (out / "nominal.json").write_text('{"design": [1.0, ')
    assert run_cli("optimize", path, "--resume", out).returncode == 0
    assert json.loads((out / "nominal.json").read_text())["design"] == [1.0, 1.0]
    # a damaged line inside evaluations.jsonl is an error naming the line, not a loss
    lines = before.splitlines()
    (out / "evaluations.jsonl").write_text("\n".join([lines[0], "{oops", *lines[2:]]) + "\n")
    r = run_cli("optimize", path, "--resume", out)
    assert r.returncode == 2 and "line 2" in r.stderr and "Traceback" not in r.stderr
    # a damaged config.yaml
    (out / "config.yaml").write_text("robot: [\n")
    r = run_cli("optimize", path, "--resume", out)
    assert r.returncode == 2 and "config.yaml is damaged" in r.stderr


def test_corrupt_training_checkpoint_at_resume(write, tmp_path):
    path = write()
    out = tmp_path / "train"
    assert run_cli("train", path, "--mode", "specialised", "--out", out).returncode == 0
    last = out / "checkpoints" / "last.pt"
    good = last.read_bytes()
    last.write_bytes(good[: len(good) // 2])
    r = run_cli("train", path, "--mode", "specialised", "--resume", out)
    assert r.returncode == 2 and "not a readable legforge checkpoint" in r.stderr
    assert "model_" in r.stderr and "Traceback" not in r.stderr
    assert (out / "checkpoints" / "model_1.pt").exists()  # nothing else was touched
    torch.load(out / "checkpoints" / "model_1.pt", weights_only=True)


# --- full and read-only disks (a real small filesystem; needs root to mount) -----------


@contextlib.contextmanager
def small_disk(path, size):
    path.mkdir()
    try:
        subprocess.run(
            ["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)],
            check=True,
            capture_output=True,
        )
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("mounting a small tmpfs needs root")
    try:
        yield path
    finally:
        subprocess.run(["umount", "-l", str(path)], check=False)


def test_a_full_disk_stops_the_run_and_loses_nothing(write, reference, tmp_path):
    path = write()
    with small_disk(tmp_path / "disk", "20k") as disk:
        out = disk / "run"
        r = run_cli("optimize", path, "--out", out)
        assert r.returncode == 2, r.stderr
        assert "No space left on device" in r.stderr and f"--resume {out}" in r.stderr
        assert "Traceback" not in r.stderr
        kept = tmp_path / "kept"
        shutil.copytree(out, kept)
    lines = (kept / "evaluations.jsonl").read_text().split("\n")
    whole = [json.loads(x) for x in lines[:-1]]  # every complete line is intact
    assert whole and {(x["generation"], x["index"]): x["cost"] for x in whole}.items() <= (
        reference.items()
    )
    r = run_cli("optimize", path, "--resume", kept)
    assert r.returncode == 0, r.stderr
    assert costs(kept) == reference


def test_a_read_only_folder_is_a_clear_error_and_nothing_changes(write, tmp_path):
    path = write()
    with small_disk(tmp_path / "disk", "4m") as disk:
        out = disk / "run"
        assert run_cli("optimize", path, "--out", out).returncode == 0
        lines = (out / "evaluations.jsonl").read_text().splitlines()
        (out / "evaluations.jsonl").write_text("\n".join(lines[:4]) + "\n")  # as if killed
        before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
        subprocess.run(["mount", "-o", "remount,ro", str(disk)], check=True)
        r = run_cli("optimize", path, "--resume", out)
        assert r.returncode == 2 and "Read-only file system" in r.stderr, r.stderr
        assert "Traceback" not in r.stderr
        assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == before
    assert os.path.exists(tmp_path)
