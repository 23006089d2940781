"""legforge from Python, as a notebook would use it: no shell, plain data back."""

import json

import numpy as np
import onnxruntime
import pytest
import torch
import yaml

import legforge
from legforge.api.errors import UserError
from legforge.learn.policy import load_policy
from legforge.learn.ppo import Learner
from legforge.sim.builders import model_factory
from legforge.sim.env import BatchEnv

from .conftest import TRAIN, run_cli


def test_a_tiny_optimisation_through_the_python_api(meta_policy, tmp_path):
    exp = legforge.load_experiment({**TRAIN, "optimizer": {**TRAIN["optimizer"], "generations": 2}})
    result = legforge.optimize(exp, out=tmp_path / "run", policy=str(meta_policy))
    costs = [r["cost"] for r in result["evaluations"]]
    assert len(costs) == 6 and result["best_cost"] == min(costs)
    best = result["evaluations"][int(np.argmin(costs))]["design"]
    assert list(result["best_design"].values()) == best
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["best_cost"] == min(costs)
    scored = legforge.evaluate(
        str(meta_policy), result["best_design"], adapt=1, episodes=4, seconds=1
    )
    assert scored["design"] == result["best_design"] and "adapted" in scored
    adapted = legforge.adapt(str(meta_policy), {"thigh_length_scale": 0.8}, updates=1)
    assert set(adapted) == {"actor", "critic", "adaptation_reward"}


def test_compare_through_the_python_api_keeps_its_seeds(meta_policy, tmp_path):
    compare = {"meta": str(meta_policy), "naive": str(meta_policy), "grid": 2, "episodes": 2}
    exp = {**TRAIN, "compare": {**compare, "seconds": 0.2}}
    first = legforge.compare(exp, out=tmp_path / "cmp")
    assert first["seeds"] == [2] and len(first["grid"]) == 4 and first["complete"]
    # one policy against itself: the same scores, so no design can separate them
    assert first["meta_beats_naive_after_adaptation"] == "0/4"
    exp["compare"]["seeds"] = 2
    more = legforge.compare(exp, out=tmp_path / "cmp", resume=True)
    assert more["seeds"] == [2, 3] and more["run_dir"] == str(tmp_path / "cmp")
    assert more["grid"][0]["meta"]["per_seed"][0] == first["grid"][0]["meta"]["per_seed"][0]
    with pytest.raises(UserError, match=f"resume={tmp_path / 'cmp'}"):
        legforge.compare(exp, out=tmp_path / "cmp")


def test_export_round_trip_onnxruntime_matches_the_torch_actor(meta_policy, tmp_path):
    out = tmp_path / "policy.onnx"
    design = {"thigh_length_scale": 1.2, "shank_length_scale": 0.8}
    sidecar = legforge.export(str(meta_policy), out, design, adapt=1)
    assert json.loads(out.with_suffix(".json").read_text()) == sidecar
    assert sidecar["design"] == design and sidecar["adapted_updates"] == 1
    assert sidecar["control_rate_hz"] == 50.0 and len(sidecar["pd_gains"]["kp_nm_rad"]) == 12
    sets = [a for k, v in design.items() for a in ("--set", f"{k}={v}")]
    r = run_cli(
        "export", "--policy", meta_policy, *sets, "--adapt", "1", "--out", tmp_path / "c.onnx"
    )
    assert r.returncode == 0, r.stderr  # the command line gives the same file
    assert json.loads((tmp_path / "c.json").read_text()) == sidecar
    # the torch actor adapted the same way, on observations of the same design
    pol = load_policy(str(meta_policy))
    exp = pol.experiment
    env = BatchEnv(
        model_factory(exp), 4, commands=exp.evaluation.commands, designs=np.tile([1.2, 0.8], (4, 1))
    )
    learner = Learner(env, exp.training, steps=1)
    learner.load(legforge.adapt(str(meta_policy), design, updates=1), optimizer=False)
    for _ in range(5):
        obs = env.get_observations()
        env.step(learner.alg.actor(obs).detach())
    obs = env.get_observations()["policy"].numpy()
    size = sidecar["observation"][-1]["start"] + sidecar["observation"][-1]["size"]
    assert obs.shape[1] == size
    session = onnxruntime.InferenceSession(str(out))
    with torch.inference_mode():
        expected = learner.alg.actor(env.get_observations()).numpy()
    for i in range(4):
        (actions,) = session.run(["actions"], {"obs": obs[i : i + 1]})
        np.testing.assert_allclose(actions[0], expected[i], atol=1e-5)


def test_an_error_names_the_option_as_the_caller_wrote_it(tmp_path):
    """The core names options by their Python keyword; the command line spells its flags."""
    with pytest.raises(UserError, match="design=nope: robot custom_quadruped has no design"):
        legforge.train(TRAIN, out=tmp_path / "t", design={"nope": 1.0})
    with pytest.raises(UserError, match="iterations=0: .*greater than or equal to 1"):
        legforge.train(TRAIN, out=tmp_path / "t", iterations=0)
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(TRAIN))
    r = run_cli("train", path, "--set", "nope=1", "--out", tmp_path / "t")
    assert r.returncode == 2 and "--set nope: robot custom_quadruped has no design" in r.stderr
    r = run_cli("train", path, "--iterations", "0", "--out", tmp_path / "t")
    assert r.returncode == 2 and "--iterations 0:" in r.stderr
    assert not (tmp_path / "t").exists()  # refused before any run folder
