"""``legforge sensitivity``: the answer rescored under each changed assumption."""

import json

import numpy as np
import pytest
import yaml

from legforge.config.overrides import override
from legforge.design.sensitivity import changes_of, standard_set
from legforge.sim.builders import model_factory
from legforge.workflows import load_experiment

from ..conftest import TRAIN, run_cli

STEPS = {**TRAIN, "terrain": {"type": "steps", "preset": "mid"}}
LONG = np.array([1.4, 1.4])


def _built(exp, design=LONG):
    factory = model_factory(exp)
    model = factory.model(design)
    return factory.robot.motor_limits(model), model


def _model_checks(before, after, v):
    (lim, model), (lim2, model2) = _built(before), _built(after)
    arm, arm2 = model.dof_armature[6:], model2.dof_armature[6:]
    return {
        "robot.motor_torque_scale": lambda: lim2[0] == pytest.approx(lim[0] * v),
        "robot.motor_speed_scale": lambda: lim2[2] == pytest.approx(lim[2] * v),
        "robot.rotor_inertia_scale": lambda: arm2 == pytest.approx(arm * v),
        # a 1.4 x leg: the leg's mass times 1.4^(e - 1)
        "design.mass_exponent": lambda: (model2.body_mass.sum() < model.body_mass.sum()) == (v < 1),
        "robot.physics_step_s": lambda: model2.opt.timestep == v,
    }


def _file_checks(before, after, v):
    c, c0 = after.evaluation.commands, before.evaluation.commands
    t, t0 = after.terrain, before.terrain
    return {
        "evaluation.foot_friction": lambda: after.evaluation.foot_friction == v,
        "evaluation.commands.range_scale": lambda: (
            c.v_x_mps[1] == pytest.approx(c0.v_x_mps[1] * v)
            and c.w_z_rad_s[0] == pytest.approx(c0.w_z_rad_s[0] * v)
        ),
        "evaluation.commands.resample_s": lambda: c.resample_s == v,
        "terrain.feature_scale": lambda: (
            t.step_width_m == pytest.approx(t0.step_width_m * v)
            and t.step_height_m == pytest.approx(t0.step_height_m * v)
        ),
    }


def test_every_standard_assumption_changes_what_is_simulated():
    exp = load_experiment(STEPS)
    chosen = standard_set(exp)
    for a in chosen:
        changed = override(exp, changes_of(exp, a), a.name)
        model_side = a.key.startswith(("robot.", "design."))
        checks = (_model_checks if model_side else _file_checks)(exp, changed, a.value)
        assert checks[a.key](), f"{a.name} is not applied"
    assert len({a.name for a in chosen}) == len(chosen) == 17
    flat = load_experiment(TRAIN)  # flat ground has no features to scale
    assert "terrain.feature_scale" not in {a.key for a in standard_set(flat)}


@pytest.fixture(scope="module")
def run_folder(meta_policy, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("sensitivity")
    data = {**TRAIN, "policy": str(meta_policy), "evaluation": {"steps": 10, "verify_seeds": 2}}
    path = tmp / "exp.yaml"
    path.write_text(yaml.safe_dump(data))
    r = run_cli("optimize", path, "--out", tmp / "run")
    assert r.returncode == 0, r.stderr
    return tmp / "run"


def test_sensitivity_applies_each_assumption_resumes_and_is_reported(run_folder, tmp_path):
    out = tmp_path / "s"
    args = ("sensitivity", run_folder, "--no-standard", "--out", out)
    weak = ("--vary", "robot.motor_torque_scale=0.05", "--vary", "design.mass_exponent=0")
    r = run_cli(*args, *weak)
    assert r.returncode == 0, r.stderr
    result = json.loads((out / "sensitivity.json").read_text())
    as_run, motors, mass = result["assumptions"]
    assert as_run["label"] == "as run" and motors["value"] == 0.05
    # each assumption reaches the simulation: a motor of a twentieth moves every cost
    assert motors["best_mean"] != pytest.approx(as_run["best_mean"], rel=1e-3)
    assert mass["nominal_mean"] == pytest.approx(as_run["nominal_mean"])  # nominal: 1.0^0 = 1
    assert mass["best_mean"] != pytest.approx(as_run["best_mean"], rel=1e-6)
    assert (out / "sensitivity.png").exists() and "under each assumption" in r.stdout
    lines = (out / "sensitivity.jsonl").read_text().splitlines()
    assert len(lines) == 3
    # killed after the second: the rerun scores only the third, and the same figures
    (out / "sensitivity.jsonl").write_text("\n".join(lines[:2]) + "\n")
    r = run_cli(*args, *weak)
    assert r.returncode == 0, r.stderr
    again = json.loads((out / "sensitivity.json").read_text())
    assert [a["best_mean"] for a in again["assumptions"]] == pytest.approx(
        [a["best_mean"] for a in result["assumptions"]]
    )
    assert len((out / "sensitivity.jsonl").read_text().splitlines()) == 3
    (run_folder / "sensitivity.json").write_text((out / "sensitivity.json").read_text())
    report = run_cli("report", run_folder)
    assert report.returncode == 0 and "under each assumption" in report.stdout


def test_a_bad_assumption_is_refused_before_anything_runs(run_folder, tmp_path):
    out = tmp_path / "s"
    r = run_cli("sensitivity", run_folder, "--no-standard", "--vary", "robot.nope=1", "--out", out)
    assert r.returncode == 2 and "has no option 'nope'" in r.stderr
    assert "motor_torque_scale" in r.stderr and not (out / "sensitivity.jsonl").exists()
    r = run_cli("sensitivity", run_folder, "--vary", "robot.motor_speed_scale=-1", "--out", out)
    assert r.returncode == 2 and "greater than 0" in r.stderr and "Traceback" not in r.stderr
    assert not (out / "sensitivity.jsonl").exists()
