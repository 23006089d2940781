import json

import imageio.v2 as imageio
import numpy as np
import pytest
import yaml

from legforge.api.errors import PluginError
from legforge.api.registry import get_registry
from legforge.config.loader import load_experiment
from legforge.design.optimization import _evaluator, at_bounds
from legforge.plugins import objectives as obj

from ..conftest import TRAIN, run_cli


@pytest.fixture
def experiment(tmp_path, meta_policy):
    def make(**changes):
        data = json.loads(json.dumps({**TRAIN, "policy": str(meta_policy)}))
        data.update(changes)
        path = tmp_path / f"opt-{len(list(tmp_path.glob('opt-*')))}.yaml"
        path.write_text(yaml.safe_dump(data))
        return path

    return make


# --- objectives, by hand ----------------------------------------------------------------


def hand_rollout():
    # 2 steps, 1 environment, 2 joints
    return {
        "vel_error_mps": np.array([[0.5], [1.0]]),
        "yaw_rate_error_rad_s": np.array([[0.0], [2.0]]),
        "joint_torque_nm": np.array([[[2.0, -1.0]], [[3.0, 1.0]]]),
        "joint_speed_rad_s": np.array([[[1.0, 1.0]], [[-1.0, 2.0]]]),
        "base_speed_mps": np.array([[0.4], [0.6]]),
        "total_mass_kg": np.array([10.0]),
    }


def test_objectives_against_hand_computation():
    s = hand_rollout()
    e2 = [0.25, 5.0]  # e_v^2 + e_w^2 per step
    w = [np.exp(1.5 * 0.25), min(np.exp(1.5 * 5.0), 100.0)]  # the second clips at 100
    assert w[1] == 100.0
    tau2 = [4 + 1, 9 + 1]
    power = [2.0 + 0.0, 0.0 + 2.0]  # max(qdot * tau, 0) summed over joints
    assert obj.c_v(s)[0] == pytest.approx(sum(e2))
    assert obj.c_tau(s)[0] == pytest.approx(w[0] * tau2[0] + w[1] * tau2[1])
    assert obj.c_p(s)[0] == pytest.approx(w[0] * power[0] + w[1] * power[1])
    assert obj.mcot(s)[0] == pytest.approx(np.mean(power) / (10.0 * 9.81 * 0.5))
    registry = get_registry()
    by_name = {
        n: registry.get("objectives", n).cls()
        for n in ("C_v", "C_tau", "C_p", "mcot", "torque", "power")
    }
    assert by_name["torque"](s)[0] == pytest.approx(sum(tau2))
    assert by_name["power"](s)[0] == pytest.approx(sum(power))
    assert by_name["C_tau"](s)[0] == pytest.approx(obj.c_tau(s)[0])
    clipped = registry.get("objectives", "C_tau").cls
    assert clipped(clipped.Config(clip=2.0))(s)[0] == pytest.approx(np.exp(0.375) * 5 + 2.0 * 10)


# --- optimizers -------------------------------------------------------------------------


def make_opt(plugin, **config):
    cls = get_registry().get("optimizers", plugin).cls
    return cls(cls.Config(**config), low=[0.6, 0.6], high=[1.4, 1.4], nominal=[1.0, 1.0], seed=0)


@pytest.mark.parametrize(
    ("name", "config"),
    [
        ("cmaes", {"population": 6, "generations": 8, "sigma": 0.4}),
        ("nevergrad", {"name": "DE", "population": 6, "generations": 8}),
    ],
)
def test_optimizers_minimise_in_bounds(name, config):
    opt = make_opt(name, **config)
    target = np.array([0.75, 1.25])
    first = None
    for _ in range(config["generations"]):
        designs = opt.ask()
        assert len(designs) == config["population"]
        assert all(np.all(d >= 0.6) and np.all(d <= 1.4) for d in designs)
        costs = [float(np.sum((d - target) ** 2)) for d in designs]
        first = min(costs) if first is None else first
        opt.tell(designs, costs)
    best = opt.recommend()
    assert np.sum((best - target) ** 2) < first


def test_cmaes_starts_at_the_nominal_design_with_the_set_step():
    designs = np.array(make_opt("cmaes", population=400, generations=1, sigma=0.25).ask())
    assert np.linalg.norm(designs.mean(axis=0) - 1.0) < 0.03
    # sigma is in units of the box's half-width (0.4 here)
    np.testing.assert_allclose(designs.std(axis=0), 0.25 * 0.4, rtol=0.15)


def test_a_cmaes_restart_is_said(caplog):
    """Proposals beyond a corner are clipped onto it and cost the same: pycma stops on flat
    fitness and nevergrad starts it again from the nominal design, which the log says."""
    opt = make_opt("cmaes", population=8, generations=12, sigma=0.5)
    restarted, es = [], None
    with caplog.at_level("WARNING", logger="legforge.optimizers"):
        for generation in range(12):
            designs = opt.ask()
            if es is not None and opt._opt._es is not es:  # nevergrad's pycma instance
                restarted.append(generation)
            es = opt._opt._es
            opt.tell(designs, [float(np.sum((d - [0.3, 1.7]) ** 2)) for d in designs])
    said = [r.getMessage() for r in caplog.records if "CMA-ES stopped" in r.getMessage()]
    assert restarted and len(said) == len(restarted)
    assert said[0].startswith(f"CMA-ES stopped after generation {restarted[0] - 1} (pycma: ")
    assert "tolflatfitness" in said[0] and "widen robot.design" in said[0]
    assert [r["generation"] for r in opt.restarts] == restarted  # for summary.json
    assert "tolflatfitness" in opt.restarts[0]["why"]


def test_a_pickled_optimizer_carries_on():
    import pickle

    opt = make_opt("cmaes", population=4, generations=3, sigma=0.3)
    designs = opt.ask()
    opt.tell(designs, [float(np.sum(d)) for d in designs])
    copy = pickle.loads(pickle.dumps(opt))
    assert copy.config.population == 4
    np.testing.assert_allclose(np.array(copy.ask()), np.array(opt.ask()))


def test_grid_asks_every_point_once():
    opt = make_opt("grid", points=[3, 4])
    designs = opt.ask()
    assert len(designs) == 12
    xs, ys = sorted({d[0] for d in designs}), sorted({d[1] for d in designs})
    assert xs == pytest.approx([0.6, 1.0, 1.4]) and len(ys) == 4
    opt.tell(designs, [abs(d[0] - 1.0) + abs(d[1] - 0.6) for d in designs])
    assert opt.recommend() == pytest.approx([1.0, 0.6])
    assert opt.ask() == []


def test_unknown_nevergrad_name_is_a_clear_error():
    with pytest.raises(PluginError, match="not a nevergrad optimizer"):
        make_opt("nevergrad", name="CMAA")


# --- the loop -------------------------------------------------------------------------


@pytest.mark.parametrize("batched, precision", [(False, "fp32"), (True, "fp32"), (True, "bf16")])
def test_candidate_cost_does_not_depend_on_its_batch(experiment, batched, precision):
    adaptation = {**TRAIN["adaptation"], "batched": batched, "precision": precision}
    exp = load_experiment(experiment(adaptation=adaptation))
    evaluator, _ = _evaluator(exp, None)
    a, b = np.array([0.8, 1.1]), np.array([1.3, 0.7])
    together = evaluator.evaluate([a, b], seed=5)
    alone = evaluator.evaluate([a], seed=5)
    swapped = evaluator.evaluate([b, a], seed=5)
    assert together[0]["cost"] == alone[0]["cost"] == swapped[1]["cost"]
    assert together[1]["cost"] == swapped[0]["cost"] != together[0]["cost"]


def test_optimize_records_every_evaluation_and_summarises(experiment, tmp_path):
    out = tmp_path / "run"
    r = run_cli("run", experiment(), "--out", out)
    assert r.returncode == 0, r.stderr
    lines = [json.loads(line) for line in (out / "evaluations.jsonl").read_text().splitlines()]
    assert len(lines) == 9 and {(x["generation"], x["index"]) for x in lines} == {
        (g, i) for g in range(3) for i in range(3)
    }
    for line in lines:
        assert {"design", "cost", "metrics", "seed", "wall_s"} <= set(line)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["best_cost"] == min(x["cost"] for x in lines)
    assert summary["improvement_percent"] == pytest.approx(
        100 * (summary["nominal_cost"] - summary["best_cost"]) / summary["nominal_cost"]
    )
    assert "best design" in r.stdout and "improvement" in r.stdout
    assert not (out / "optimizer").exists()  # a resume replays evaluations.jsonl
    assert (out / "cost_vs_generation.png").exists() and (out / "designs.png").exists()
    gif = tmp_path / "side_by_side.gif"
    r = run_cli("render", "--run", out, "--out", gif, "--seconds", "0.3")
    assert r.returncode == 0, r.stderr
    assert imageio.mimread(gif)[0].shape[:2] == (352, 960)  # nominal | best, 480 x 352 each


def test_a_best_design_on_the_box_edge_is_named(experiment, tmp_path):
    """A coordinate at a bound may be cut short by the box: the summary and the run say so."""
    thigh = {"type": "thigh_length_scale", "low": 0.9, "high": 1.0, "nominal": 1.0}
    robot = {**TRAIN["robot"], "design": [thigh, {"type": "shank_length_scale"}]}
    exp = load_experiment(experiment(robot=robot))
    assert at_bounds(exp, [0.9005, 1.0]) == [
        {"name": "thigh_length_scale", "bound": "low", "value": 0.9, "key": "low"}
    ]
    assert at_bounds(exp, [0.95, 1.0]) == []
    assert [e["bound"] for e in at_bounds(exp, [1.0, 1.4])] == ["high", "high"]
    gears = {"type": "knee_gear_ratio", "choices": [6.0, 8.0, 10.0]}
    cat = load_experiment(experiment(robot={**TRAIN["robot"], "design": [thigh, gears]}))
    assert at_bounds(cat, [0.95, 10.0]) == [
        {"name": "knee_gear_ratio", "bound": "high", "value": 10.0, "key": "choices"}
    ]
    out = tmp_path / "edge"
    r = run_cli("run", experiment(robot=robot), "--out", out)
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    best = [summary["best_design"][n] for n in summary["names"]]
    assert summary["at_bounds"] == at_bounds(exp, best) != []
    for edge in summary["at_bounds"]:
        assert f"{edge['name']} is at its" in r.stdout


def test_a_design_scored_before_is_not_simulated_again(experiment, tmp_path):
    """Proposals far outside the box clip onto its corners: a corner scored in an earlier
    generation is recorded with that score, which a fresh evaluation repeats to the digit."""
    optimizer = {**TRAIN["optimizer"], "sigma": 20.0}
    path = experiment(optimizer=optimizer)
    out = tmp_path / "corners"
    r = run_cli("optimize", path, "--out", out)
    assert r.returncode == 0, r.stderr
    lines = [json.loads(line) for line in (out / "evaluations.jsonl").read_text().splitlines()]
    repeats = [x for x in lines if "repeat_of" in x]
    assert len(lines) == 9 and repeats
    # every proposal on one corner: pycma stops, which the summary and the run say
    restarts = json.loads((out / "summary.json").read_text())["restarts"]
    assert restarts == [{"generation": 2, "why": ["tolfun"]}]
    assert "began its search again before generation 2 (tolfun)" in " ".join(r.stdout.split())
    first = {(x["generation"], x["index"]): x for x in lines}
    evaluator, _ = _evaluator(load_experiment(path), None)
    for x in repeats:
        g, i = x["repeat_of"]
        assert g < x["generation"] and "repeat_of" not in first[(g, i)]
        assert x["design"] == first[(g, i)]["design"] and x["wall_s"] == 0.0
        again = evaluator.evaluate([np.array(x["design"])], seed=TRAIN["seed"])[0]
        assert x["cost"] == first[(g, i)]["cost"] == again["cost"]


def test_truncated_last_line_is_dropped_and_re_evaluated(experiment, tmp_path):
    path = experiment()
    out = tmp_path / "run"
    assert run_cli("optimize", path, "--out", out).returncode == 0
    text = (out / "evaluations.jsonl").read_text().splitlines()
    (out / "evaluations.jsonl").write_text("\n".join(text[:7]) + "\n" + text[7][:25])
    r = run_cli("optimize", path, "--resume", out)
    assert r.returncode == 0, r.stderr
    lines = (out / "evaluations.jsonl").read_text().splitlines()
    assert len(lines) == 9 and lines[:7] == text[:7]


def test_mismatched_resume_is_refused(experiment, tmp_path):
    out = tmp_path / "run"
    assert run_cli("optimize", experiment(), "--out", out).returncode == 0
    before = (out / "evaluations.jsonl").read_text()
    r = run_cli("optimize", experiment(objective={"type": "C_v"}), "--resume", out)
    assert r.returncode == 2 and "different experiment" in r.stderr and "objective" in r.stderr
    assert (out / "evaluations.jsonl").read_text() == before
    # a folder recorded before backends were plugins ran on the default one: it resumes
    config = yaml.safe_load((out / "config.yaml").read_text())
    assert config.pop("backend") == {"type": "mujoco_batch"}
    # and one recorded before an option was added (here robot.physics_step_s) ran at its
    # default: it resumes too
    assert config["robot"].pop("physics_step_s") == 0.005
    (out / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    r = run_cli("optimize", experiment(), "--resume", out)
    assert r.returncode == 0, r.stderr
    assert (out / "evaluations.jsonl").read_text() == before
    config["robot"]["physics_step_s"] = 0.001  # recorded at another step: refused
    (out / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    r = run_cli("optimize", experiment(), "--resume", out)
    assert r.returncode == 2 and "different experiment" in r.stderr and "robot" in r.stderr


def test_costmap_scores_a_grid_for_several_objectives(experiment, tmp_path):
    out = tmp_path / "map"
    r = run_cli(
        "costmap", experiment(), "--grid", "3x2", "--objectives", "C_v,torque", "--out", out
    )
    assert r.returncode == 0, r.stderr
    data = json.loads((out / "costmap.json").read_text())
    assert np.array(data["costs"]["C_v"]).shape == (2, 3)
    assert (out / "costmap_C_v.png").exists() and (out / "costmap_torque.png").exists()
    r = run_cli("report", out)
    assert r.returncode == 0, r.stderr


def test_a_killed_costmap_resumes_scoring_only_the_cells_it_lacks(experiment, tmp_path):
    path, out = experiment(), tmp_path / "map"
    args = ("costmap", path, "--grid", "3x2", "--objectives", "C_v,torque")
    assert run_cli(*args, "--out", out).returncode == 0
    whole = json.loads((out / "costmap.json").read_text())
    cells = (out / "cells.jsonl").read_text().splitlines()
    assert len(cells) == 6
    # as if killed after two cells, the third cut mid-write
    (out / "cells.jsonl").write_text("\n".join(cells[:2]) + "\n" + cells[2][:40])
    (out / "costmap.json").unlink()
    r = run_cli(*args, "--out", out)
    assert r.returncode == 2 and "--resume" in r.stderr  # a folder with cells is not overwritten
    r = run_cli(*args, "--resume", out)
    assert r.returncode == 0, r.stderr
    assert "3/6 designs scored" in r.stdout and "1/6" not in r.stdout
    assert json.loads((out / "costmap.json").read_text()) == whole  # as if never killed
    r = run_cli("costmap", path, "--grid", "2x2", "--objectives", "C_v,torque", "--resume", out)
    assert r.returncode == 2 and "cells.jsonl" in r.stderr and "another grid" in r.stderr


def test_a_map_records_its_cells_a_batch_at_a_time(experiment, tmp_path, monkeypatch):
    """A map larger than one simulation batch is scored in tasks of a batch each, so a
    map killed in its second batch keeps the first batch's cells (it once kept none)."""
    from legforge.design import generation
    from legforge.design.costmap import costmap

    exp = load_experiment(experiment())
    monkeypatch.setattr(generation, "MAX_BATCH_SIMS", 2 * exp.adaptation.num_envs)
    batch, batches = generation.GenerationEvaluator._evaluate_batch, []

    def killed_in_the_second(self, designs, seed):
        batches.append(len(designs))
        if len(batches) == 2:
            raise KeyboardInterrupt  # as if the machine stopped here
        return batch(self, designs, seed)

    monkeypatch.setattr(generation.GenerationEvaluator, "_evaluate_batch", killed_in_the_second)
    out = tmp_path / "map"
    with pytest.raises(KeyboardInterrupt):
        costmap(exp, out, (3, 2), objectives=["C_v"])
    lines = (out / "cells.jsonl").read_text().splitlines()
    assert batches == [2, 2] and [json.loads(line)["cell"] for line in lines] == [0, 1]
    monkeypatch.setattr(generation.GenerationEvaluator, "_evaluate_batch", batch)
    data = costmap(exp, out, (3, 2), objectives=["C_v"], resume=True)
    assert len((out / "cells.jsonl").read_text().splitlines()) == 6
    assert np.isfinite(np.asarray(data["costs"]["C_v"], float)).all()


def test_bench_optimize_and_train_commands(experiment):
    path = experiment()
    r = run_cli("bench", "optimize", path, "--population", "2", "--generations", "3", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["per_candidate_s"] > 0 and out["floor_per_candidate_s"]["total"] > 0
    assert set(out["per_candidate_split_s"]) == {"sim", "policy", "update"}
    assert out["full_run_h"] == pytest.approx((3 * 2 + 1) * out["per_candidate_s"] / 3600)
    assert out["variants"] is None
    r = run_cli(
        "bench", "optimize", path, "--population", "2", "--updates", "sequential,batched",
        "--precisions", "fp32", "--json",
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    first, second = json.loads(r.stdout)["variants"]
    assert (first["batched"], second["batched"]) == (False, True)
    assert first["precision_run"] == second["precision_run"] == "fp32"
    assert second["vs_first"] == pytest.approx(first["per_candidate_s"] / second["per_candidate_s"])
    # the same designs, updates equal to float rounding: costs equal or nearly
    assert second["cost_change_vs_first"] < 1e-3
    # a protocol without adaptation (the quick search's) has no update time to compare
    unadapted = experiment(adaptation={**TRAIN["adaptation"], "updates": 0})
    r = run_cli("bench", "optimize", unadapted, "--population", "2", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["per_candidate_split_s"]["update"] == 0 and out["update_vs_first"] is None
    r = run_cli(
        "bench", "optimize", unadapted, "--population", "2", "--updates", "sequential,batched",
        "--precisions", "fp32",
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "no PPO update" in r.stdout
    r = run_cli("bench", "optimize", path, "--updates", "both")
    assert r.returncode == 2 and "'both' is not one of batched, sequential, auto" in r.stderr
    r = run_cli("bench", "train", path, "--iterations", "1", "--repeats", "1", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    for mode in ("naive", "meta"):
        assert out[mode]["samples_per_s"] > 0 and out[mode]["ratio_to_env"] > 0
    assert out["adaptation"]["wall_s"] > 0


def test_bench_executors_command(experiment):
    r = run_cli(
        "bench", "executors", experiment(), "--population", "2", "--repeats", "1",
        "--workers", "2", "--executors", "process", "--json",
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)["rows"]
    assert [(x["executor"], x["workers"]) for x in rows] == [("local", 1), ("process", 2)]
    assert all(x["same_costs_as_local"] and x["generation_s"] > 0 for x in rows)


def test_a_policy_that_does_not_fit_is_refused_before_anything_is_made(tmp_path):
    from ..conftest import EXAMPLES

    out = tmp_path / "r1"
    r = run_cli(
        "optimize", EXAMPLES / "quickstart.yaml", "--policy", "custom_quadruped-4d", "--out", out
    )
    assert r.returncode == 2 and "was trained for custom_quadruped over" in r.stderr
    assert "run folder" not in r.stdout and not out.exists()


def test_a_narrower_box_is_observed_on_the_policys_training_scale(experiment, tmp_path):
    """Narrowing the optimisation's bounds must not move the design the policy observes."""
    from legforge.api.errors import UserError
    from legforge.config.overrides import override
    from legforge.design.optimization import _setup

    experiment = load_experiment(experiment())
    policy = experiment.policy
    narrow = override(
        experiment,
        {
            "robot": {
                "design": [
                    {"type": "thigh_length_scale", "low": 0.9, "high": 1.1},
                    {"type": "shank_length_scale"},
                ]
            }
        },
        "test",
    )
    wide_eval = _setup(experiment, policy)[0]().evaluator
    narrow_eval = _setup(narrow, policy)[0]().evaluator
    design = np.array([1.05, 0.8])
    np.testing.assert_allclose(
        narrow_eval.factory.to_unit(design), wide_eval.factory.to_unit(design)
    )
    wider = override(
        experiment,
        {
            "robot": {
                "design": [
                    {"type": "thigh_length_scale", "low": 0.5, "high": 1.4},
                    {"type": "shank_length_scale"},
                ]
            }
        },
        "test",
    )
    with pytest.raises(UserError, match=r"reach outside \[0.6, 1.4\], the range policy"):
        _setup(wider, policy)


def test_scoring_without_adaptation(experiment):
    """``adaptation.updates: 0`` scores the policy as trained, with no PPO update."""
    data = {"adaptation": {**TRAIN["adaptation"], "updates": 0}}
    evaluator, _ = _evaluator(load_experiment(experiment(**data)), None)
    results = evaluator.evaluate([np.array([1.0, 1.0]), np.array([0.8, 1.2])], seed=2)
    for r in results:
        assert np.isfinite(r["cost"]) and r["metrics"]["adaptation_reward"] == []
        assert r["timing_s"]["update"] == 0.0
