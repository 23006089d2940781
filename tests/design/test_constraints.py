"""Design constraints: margins read off the compiled model (as `legforge describe` prints
them), no simulation spent on an infeasible design, masked cost maps, clear refusals."""

import json

import numpy as np
import pytest
import yaml

from legforge.api.registry import get_registry
from legforge.config.loader import load_experiment
from legforge.sim.builders import design_constraints

from ..conftest import TRAIN, run_cli

ALL = [
    {"type": "standing_height", "min": 0.6},
    {"type": "total_mass", "max": 52},
    {"type": "leg_length", "max": 0.8},
    {"type": "thigh_shank_ratio", "min": 0.8, "max": 1.25},
    {"type": "stance_torque", "max": 0.5},
]


def experiment(tmp_path, **changes) -> object:
    data = {**json.loads(json.dumps(TRAIN)), **changes}
    path = tmp_path / f"exp-{len(list(tmp_path.glob('exp-*')))}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def describe(**design) -> dict:
    sets = [a for k, v in design.items() for a in ("--set", f"{k}={v}")]
    r = run_cli("describe", "custom_quadruped", *sets, "--json")
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


@pytest.mark.parametrize("thigh,shank", [(1.0, 1.0), (1.2, 0.8), (0.6, 1.4)])
def test_every_built_in_margin_agrees_with_describe(tmp_path, thigh, shank):
    exp = load_experiment(experiment(tmp_path, constraints=ALL))
    constraints = design_constraints(exp)
    assert {c.name for c in constraints.constraints} == set(
        get_registry().kinds["constraints"]
    )  # every built-in is checked here
    values = constraints.values([thigh, shank])
    margins = constraints.margins([thigh, shank])
    info = describe(thigh_length_scale=thigh, shank_length_scale=shank)
    leg = next(iter(info["legs"].values()))
    reach = leg["thigh_length_m"] + leg["shank_length_m"]
    ratio = leg["thigh_length_m"] / leg["shank_length_m"]
    expected = {
        "standing_height >= 0.6 m": info["standing_height_m"],
        "total_mass <= 52 kg": info["total_mass_kg"],
        "leg_length <= 0.8 m": reach,
        "0.8 <= thigh_shank_ratio <= 1.25": ratio,
    }
    for label, value in expected.items():
        assert values[label] == pytest.approx(value, rel=1e-9)
    assert margins["standing_height >= 0.6 m"] == pytest.approx(info["standing_height_m"] - 0.6)
    assert margins["total_mass <= 52 kg"] == pytest.approx(52 - info["total_mass_kg"])
    assert margins["leg_length <= 0.8 m"] == pytest.approx(0.8 - reach)
    assert margins["0.8 <= thigh_shank_ratio <= 1.25"] == pytest.approx(
        min(ratio - 0.8, 1.25 - ratio)
    )
    # the stance torque share: the most loaded joint's static torque over its peak torque
    limits = {name: j["torque_limit_nm"] for name, j in info["joints"].items()}
    share = values["stance_torque <= 0.5"]
    assert 0 < share < 1 and min(limits.values()) * share <= max(limits.values())


def test_stance_torques_hold_the_robot_up():
    """The knees carry more of the stance the longer the legs (their lever grows with the
    links)."""
    from legforge.sim.builders import robot_dims
    from legforge.sim.constraints import build
    from legforge.sim.factory import ModelFactory

    robot, dims = robot_dims("custom_quadruped")
    factory = ModelFactory(robot, dims, ground=None)
    short, long = (build(factory, [s, s, 5.6, 8.0]).stance_torque_nm for s in (0.7, 1.3))
    knees = [2, 5, 8, 11]
    assert np.all(np.abs(long[knees]) > np.abs(short[knees]) * 1.5)


@pytest.mark.parametrize(
    "optimizer",
    [
        {"type": "cmaes", "generations": 3, "population": 4, "sigma": 0.6},  # resamples
        {"type": "grid", "points": 3},  # cannot: its infeasible points are recorded
    ],
)
def test_an_optimisation_never_simulates_an_infeasible_design(tmp_path, meta_policy, optimizer):
    # the nominal design stands at 0.675 m: it breaks the constraint, the search starts there
    path = experiment(
        tmp_path,
        policy=str(meta_policy),
        constraints=[{"type": "standing_height", "min": 0.68}],
        optimizer=optimizer,
    )
    out = tmp_path / "run"
    r = run_cli("optimize", path, "--out", out)
    assert r.returncode == 0, r.stderr
    lines = [json.loads(x) for x in (out / "evaluations.jsonl").read_text().splitlines()]
    exp = load_experiment(path)
    constraints = design_constraints(exp)
    for line in lines:
        feasible = constraints.feasible(line["design"])
        assert line["feasible"] is feasible
        assert line["margins"] == pytest.approx(constraints.margins(line["design"]))
        if not feasible:  # recorded, never simulated
            assert line["metrics"] == {} and line["reason"].startswith("infeasible:")
            assert line["cost"] >= 2e12
        else:
            assert "vel_error_mps" in line["metrics"]
    summary = json.loads((out / "summary.json").read_text())
    infeasible = sum(not x["feasible"] for x in lines)
    assert summary["infeasible_evaluations"] == infeasible and not summary["nominal_feasible"]
    if optimizer["type"] == "grid":
        assert 0 < infeasible < 9  # the short-legged corner, nominal included
    else:
        assert infeasible <= 1  # resampled away (what remains is told its penalty)
    assert constraints.feasible(list(summary["best_design"].values()))
    (bound,) = summary["constraints"]
    assert bound["constraint"] == "standing_height >= 0.68 m" and bound["margin"] >= 0
    assert "constraint standing_height >= 0.68 m:" in " ".join(r.stdout.split())
    # resume: every line kept, infeasible ones included, none evaluated again
    cut = lines[:-4]
    (out / "evaluations.jsonl").write_text("".join(json.dumps(x) + "\n" for x in cut))
    r = run_cli("optimize", path, "--resume", out)
    assert r.returncode == 0, r.stderr
    again = [json.loads(x) for x in (out / "evaluations.jsonl").read_text().splitlines()]
    assert again[: len(cut)] == cut and len(again) == len(lines)
    assert [x["design"] for x in again] == [x["design"] for x in lines]


def test_a_box_with_no_feasible_design_is_refused_before_the_run(tmp_path, meta_policy):
    path = experiment(
        tmp_path,
        policy=str(meta_policy),
        constraints=[{"type": "total_mass", "max": 30}, {"type": "standing_height", "min": 0.5}],
    )
    out = tmp_path / "run"
    r = run_cli("optimize", path, "--out", out)
    assert r.returncode == 2
    said = " ".join(r.stderr.split())
    assert "no design in the box meets them all" in said
    assert "total_mass <= 30 kg: best margin -" in said and "standing_height >= 0.5 m" in said
    assert "Traceback" not in r.stderr and not out.exists()


def test_a_cost_map_masks_infeasible_cells(tmp_path, meta_policy):
    path = experiment(
        tmp_path, policy=str(meta_policy), constraints=[{"type": "leg_length", "max": 0.7}]
    )
    out = tmp_path / "map"
    r = run_cli("costmap", path, "--grid", "3x3", "--objectives", "C_v", "--out", out)
    assert r.returncode == 0, r.stderr
    data = json.loads((out / "costmap.json").read_text())
    margins = np.array(data["margins"]["leg_length <= 0.7 m"])
    costs = np.array(data["costs"]["C_v"], dtype=float)
    assert (margins < 0).any() and (margins >= 0).any()
    assert np.isnan(costs[margins < 0]).all() and np.isfinite(costs[margins >= 0]).all()
    assert "met at" in r.stdout and (out / "costmap_C_v.png").exists()


def test_a_constraint_without_bounds_is_a_clear_error(tmp_path):
    path = experiment(tmp_path, constraints=[{"type": "total_mass"}])
    r = run_cli("validate", path)
    assert r.returncode == 2 and "constraints" in r.stderr and "give min, max or both" in r.stderr
    path = experiment(tmp_path, constraints=[{"type": "total_mas", "max": 4}])
    r = run_cli("validate", path)
    assert r.returncode == 2 and "total_mass" in r.stderr


def test_repair_lands_on_the_boundary_toward_the_anchor():
    from legforge.plugins.optimizers import repair

    def violation(x):  # feasible where x[0] <= 0.5
        return max(0.0, x[0] - 0.5)

    fixed = repair(np.array([1.0, 1.0]), np.array([0.0, 0.0]), violation)
    assert violation(fixed) == 0 and fixed == pytest.approx([0.5, 0.5], abs=1e-5)


def test_cmaes_reaches_a_binding_constraint(tmp_path):
    """On a cost that falls toward a corner the constraint cuts off, the repaired search
    ends on the boundary (no simulation: the cost is the design's distance to the corner)."""
    exp = load_experiment(
        experiment(tmp_path, constraints=[{"type": "standing_height", "min": 0.6}])
    )
    from legforge.design.optimization import make_optimizer

    constraints = design_constraints(exp)
    opt = make_optimizer(exp, constraints=constraints)
    for _ in range(12):
        designs = opt.ask()
        assert all(constraints.feasible(d) for d in designs)
        opt.tell(designs, [float(np.sum((np.asarray(d) - 0.6) ** 2)) for d in designs])
    (binding,) = constraints.binding(opt.recommend())
    assert binding["binds"] and 0 <= binding["margin"] < 0.012
