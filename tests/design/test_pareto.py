"""Several objectives (a Pareto front) and catalogue design parameters (issue 17)."""

import json

import numpy as np
import pytest
import yaml

from legforge.api.errors import ExperimentError, UserError
from legforge.config.loader import load_experiment
from legforge.design.optimization import optimize
from legforge.design.pareto import cost_vector, dominates

from ..conftest import TRAIN, VALID
from .test_faults import _kill_and_resume

PARETO = {"objective": [{"type": "C_v"}, {"type": "torque"}]}


@pytest.fixture(scope="module")
def write_exp(meta_policy, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("pareto")

    def make(name, **changes):
        data = {**json.loads(json.dumps(TRAIN)), "policy": str(meta_policy), **changes}
        path = tmp / f"{name}.yaml"
        path.write_text(yaml.safe_dump(data))
        return path

    return make


@pytest.fixture(scope="module")
def front_run(write_exp, tmp_path_factory):
    out = tmp_path_factory.mktemp("front") / "run"
    summary = optimize(load_experiment(write_exp("front", **PARETO)), out)
    return out, summary


def test_the_front_is_non_dominated_and_complete(front_run):
    out, summary = front_run
    names = summary["objectives"]
    assert names == ["C_v", "torque"]
    records = [json.loads(x) for x in (out / "evaluations.jsonl").read_text().splitlines()]
    front = [np.array([m["costs"][n] for n in names]) for m in summary["pareto_front"]]
    assert front and len(summary["hypervolume"]) == 3  # one value per generation
    assert all(
        b >= a - 1e-12
        for a, b in zip(summary["hypervolume"], summary["hypervolume"][1:], strict=False)
    )
    for a in front:  # no member dominates another
        assert not any(dominates(b, a) for b in front)
    for r in records:  # every evaluated design is on the front or dominated by a member
        v = np.array(cost_vector(r, names))
        assert any(np.array_equal(v, a) for a in front) or any(dominates(a, v) for a in front)
    from legforge.design.report import report

    plots = report(out)["plots"]
    assert str(out / "pareto_front.png") in plots and (out / "pareto_front.png").stat().st_size


def test_a_killed_multi_objective_run_resumes_to_the_same_front(write_exp, front_run, tmp_path):
    _, reference = front_run
    out = tmp_path / "run"
    r = _kill_and_resume(write_exp("front-kill", **PARETO), out, delay=3.0)
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["pareto_front"] == reference["pareto_front"]
    assert summary["hypervolume"] == reference["hypervolume"]


def test_a_catalogue_parameter_is_only_ever_given_its_choices(write_exp, tmp_path):
    choices = [0.7, 1.0, 1.3]
    design = [{"type": "thigh_length_scale"}, {"type": "shank_length_scale", "choices": choices}]
    path = write_exp("catalogue", robot={"type": "custom_quadruped", "design": design})
    summary = optimize(load_experiment(path), tmp_path / "run")
    records = [
        json.loads(x) for x in (tmp_path / "run" / "evaluations.jsonl").read_text().splitlines()
    ]
    assert {r["design"][1] for r in records} <= set(choices)
    assert len({r["design"][0] for r in records}) > 3  # the other parameter stays continuous
    assert summary["best_design"]["shank_length_scale"] in choices


def test_the_grid_of_a_catalogue_axis_is_its_choices(tmp_path):
    from legforge.api.registry import get_registry

    grid = get_registry().get("optimizers", "grid").cls
    config = grid.Config(points=3)
    opt = grid(
        config,
        low=[0.6, 4.0],
        high=[1.4, 12.0],
        nominal=[1.0, 8.0],
        choices=[None, [4.0, 8.0, 12.0, 6.0]],
    )
    assert sorted({d[1] for d in opt.ask()}) == [4.0, 6.0, 8.0, 12.0]


BAD = {
    "empty choices": ("{type: knee_gear_ratio, choices: []}", "at least two values"),
    "duplicate choices": ("{type: knee_gear_ratio, choices: [6, 8, 8]}", "lists 8 twice"),
    "choices and bounds": (
        "{type: knee_gear_ratio, choices: [6, 8], low: 5}",
        "give choices or low, not both",
    ),
    "nominal not a choice": (
        "{type: knee_gear_ratio, choices: [6, 10], nominal: 8}",
        "nominal 8.0 is not one of the choices 6, 10",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_catalogues_are_clear_errors(case, write_yaml):
    entry, message = BAD[case]
    text = VALID.replace(
        "    - type: shank_length_scale\n", f"    - type: shank_length_scale\n    - {entry}\n"
    )
    with pytest.raises(ExperimentError, match=message) as info:
        load_experiment(write_yaml(text))
    assert "robot.design" in str(info.value)


def test_objectives_listed_twice_and_an_optimiser_that_takes_one(write_yaml):
    twice = VALID.replace("objective: {type: C_tau}", "objective: [{type: C_v}, {type: C_v}]")
    with pytest.raises(ExperimentError, match="objective lists C_v more than once"):
        load_experiment(write_yaml(twice))
    from legforge.api.registry import get_registry

    grid = get_registry().get("optimizers", "grid").cls
    try:
        grid.multi_objective = False  # as a third-party optimiser of one objective declares
        several = VALID.replace(
            "objective: {type: C_tau}", "objective: [{type: C_v}, {type: C_tau}]"
        )
        several = several.replace(
            "optimizer: {type: cmaes, generations: 2, population: 4}", "optimizer: {type: grid}"
        )
        with pytest.raises(ExperimentError, match="optimizer grid takes one objective"):
            load_experiment(write_yaml(several, "several.yaml"))
    finally:
        grid.multi_objective = True


def test_choices_outside_the_policys_training_range_are_refused(write_exp):
    from legforge.design.optimization import _setup

    design = [{"type": "thigh_length_scale"}, {"type": "shank_length_scale", "choices": [0.5, 1.0]}]
    data = {"type": "custom_quadruped", "design": design}
    exp = load_experiment(write_exp("wide-catalogue", robot=data))
    with pytest.raises(UserError, match=r"shank_length_scale: the bounds \[0.5, 1\] reach outside"):
        _setup(exp, None)


def test_validate_refuses_choices_outside_the_named_policys_range(write_yaml):
    from ..conftest import run_cli

    text = VALID.replace(
        "    - type: shank_length_scale\n",
        "    - {type: shank_length_scale, choices: [0.5, 1.0]}\npolicy: custom_quadruped-2d\n",
    )
    r = run_cli("validate", write_yaml(text))
    assert r.returncode == 2 and "key policy" in r.stderr and "reach outside [0.6, 1.4]" in r.stderr
