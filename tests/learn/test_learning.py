import json
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml

from legforge.api.errors import ExperimentError, UserError
from legforge.config.loader import load_experiment
from legforge.config.overrides import with_algorithm
from legforge.learn.adaptation import Adapter, evaluate_policy
from legforge.learn.checkpoints import SHIPPED_DIR, load_checkpoint, save_checkpoint
from legforge.learn.policy import load_policy, resolve
from legforge.learn.ppo import Learner
from legforge.learn.training import TrainingRun, fit_inputs, open_run, train
from legforge.sim.builders import model_factory
from legforge.sim.env import BatchEnv

from ..conftest import example_files, run_cli

TINY = {
    "robot": {
        "type": "custom_quadruped",
        "design": [{"type": "thigh_length_scale"}, {"type": "shank_length_scale"}],
    },
    "terrain": {"type": "flat"},
    "objective": {"type": "C_v"},
    "training": {
        "iterations": 2,
        "num_envs": 24,
        "steps_per_env": 12,
        "num_mini_batches": 2,
        "num_learning_epochs": 2,
        "hidden_dims": [32, 32],
        "checkpoint_every": 1,
        "type": "fomaml",
        "meta_batch": 2,
    },
    "adaptation": {"updates": 2, "steps_per_env": 12, "num_envs": 24},
    "seed": 3,
}


@pytest.fixture
def tiny(tmp_path):
    def make(**changes):
        data = json.loads(json.dumps(TINY))
        for key, value in changes.items():
            data[key] = {**data.get(key, {}), **value} if isinstance(value, dict) else value
        if data["training"]["type"] not in ("fomaml", "reptile"):  # their option only
            data["training"].pop("meta_batch", None)
        path = tmp_path / "tiny.yaml"
        path.write_text(yaml.safe_dump(data))
        return path, load_experiment(path)

    return make


def resumed_after_one_update(exp, path, folder: Path) -> TrainingRun:
    """A training killed after its first update and resumed from its checkpoint, then
    stepped to ``exp.training.iterations`` (to compare with the run never killed)."""
    part, _ = open_run(exp, path, folder, None)
    run = TrainingRun(exp, part)
    run.step()
    run.save()
    _, payload = open_run(exp, path, None, part)
    resumed = TrainingRun(exp, part, resume=payload)
    while resumed.iteration < exp.training.iterations:
        resumed.step()
    return resumed


@pytest.mark.parametrize("mode", ["specialised", "naive", "fomaml"])
def test_each_mode_trains_and_checkpoints(mode, tiny, tmp_path):
    path, exp = tiny()
    run_dir, _ = open_run(with_algorithm(exp, mode), path, tmp_path / "run", None)
    last = train(with_algorithm(exp, mode), run_dir)
    payload = load_checkpoint(last)
    assert payload["iteration"] == 2 and payload["algorithm"] == mode
    assert payload["samples"] > 0
    rows = [json.loads(line) for line in (run_dir / "train.jsonl").read_text().splitlines()]
    assert [r["iteration"] for r in rows] == [1, 2]
    assert all(np.isfinite(r["mean_reward"]) for r in rows)
    assert (run_dir / "checkpoints" / "model_1.pt").exists()
    assert any((run_dir / "tb").iterdir())


def test_meta_update_moves_theta_by_the_post_adaptation_step(tiny, tmp_path):
    _, exp = tiny(training={"type": "fomaml", "meta_batch": 2, "outer_step": 0.5})
    trainer = TrainingRun(with_algorithm(exp, "fomaml"), tmp_path)
    before = trainer.learner.state()
    trainer.step()
    after = trainer.learner.state()
    changed = [
        k
        for k, v in before["actor"].items()
        if "normalizer" not in k and not torch.equal(v, after["actor"][k])
    ]
    assert changed, "the outer update left every actor parameter unchanged"


def test_resume_continues_from_the_saved_iteration_with_identical_weights(tiny, tmp_path):
    path, exp = tiny()
    run_dir, _ = open_run(with_algorithm(exp, "naive"), path, tmp_path / "run", None)
    train(with_algorithm(exp, "naive"), run_dir)
    saved = load_checkpoint(run_dir / "checkpoints" / "last.pt")
    path, other = tiny(training={**TINY["training"], "learning_rate": 1e-3})
    with pytest.raises(UserError, match="different experiment"):
        open_run(with_algorithm(other, "naive"), path, None, run_dir)
    # the same experiment resumes: weights equal the checkpoint's, iterations continue
    _, same = tiny()
    run_dir2, payload = open_run(with_algorithm(same, "naive"), path, None, run_dir)
    trainer = TrainingRun(with_algorithm(same, "naive"), run_dir2, resume=payload)
    assert trainer.iteration == 2
    for key, value in saved["actor"].items():
        assert torch.equal(trainer.learner.state()["actor"][key], value)
    trainer.step()
    assert trainer.iteration == 3
    with pytest.raises(UserError, match="trains with 'naive', not 'fomaml'"):
        open_run(with_algorithm(same, "fomaml"), path, None, run_dir)
    # a resume may extend the budget; rows logged past the checkpoint are dropped
    log = run_dir / "train.jsonl"
    log.write_text(log.read_text() + json.dumps({"iteration": 3}) + "\n" + '{"iter')
    path, longer = tiny(training={**TINY["training"], "iterations": 3})
    train(
        with_algorithm(longer, "naive"),
        run_dir,
        resume=open_run(with_algorithm(longer, "naive"), path, None, run_dir)[1],
    )
    assert load_checkpoint(run_dir)["iteration"] == 3
    rows = [json.loads(line) for line in log.read_text().splitlines()]
    assert [r["iteration"] for r in rows] == [1, 2, 3] and "mean_reward" in rows[-1]


def test_cli_resume_after_training_finishes_the_plan(tiny, tmp_path):
    path, _ = tiny()
    run = tmp_path / "cli-run"
    at = ("--set", "thigh_length_scale=0.7")  # the design the specialised policy trains on
    r = run_cli("train", path, "--mode", "specialised", *at, "--out", run)
    assert r.returncode == 0, r.stderr
    assert load_checkpoint(run)["design_space"][0]["nominal"] == 0.7
    r = run_cli("train", path, "--mode", "specialised", "--resume", run)
    assert r.returncode == 2 and "config.yaml" in r.stderr and "--set" in r.stderr
    r = run_cli("train", path, "--mode", "specialised", *at, "--resume", run)
    assert r.returncode == 0, r.stderr
    assert load_checkpoint(run)["iteration"] == 2
    r = run_cli("train", path, "--set", "thigh_length_scale=1.6", "--out", tmp_path / "x")
    assert r.returncode == 2 and "outside its bounds [0.6, 1.4]" in r.stderr
    assert not (tmp_path / "x").exists()
    r = run_cli("train", path, "--init-policy", run, "--iterations", "1", "--out", tmp_path / "y")
    assert r.returncode == 0, r.stderr  # a new run that starts from the first one's weights
    saved = yaml.safe_load((tmp_path / "y" / "config.yaml").read_text())["training"]
    assert saved["init_policy"] == str(run) and saved["iterations"] == 1
    r = run_cli("train", path, "--mode", "specialised", "--out", run)
    assert r.returncode == 2 and "already holds a run" in r.stderr


def test_adaptation_improves_a_mismatched_design(tiny, tmp_path):
    """A policy trained on long legs, adapted to short ones, walks them better."""
    _, exp = tiny(
        robot={
            "type": "custom_quadruped",
            "design": [
                {"type": "thigh_length_scale", "nominal": 1.3},
                {"type": "shank_length_scale", "nominal": 1.3},
            ],
        },
        training={
            **TINY["training"],
            "num_envs": 64,
            "steps_per_env": 24,
            "hidden_dims": [64, 64],
            "num_mini_batches": 4,
            "num_learning_epochs": 4,
        },
        adaptation={"updates": 6, "steps_per_env": 24, "num_envs": 64},
    )
    trainer = TrainingRun(with_algorithm(exp, "specialised"), tmp_path)
    for _ in range(6):
        trainer.step()
    weights = trainer.learner.state()
    factory = model_factory(exp)
    mismatched = np.array([0.6, 0.6])
    adapter = Adapter(factory, exp.training, exp.adaptation, exp.evaluation.commands, seed=0)
    adapted, stats = adapter.adapt(weights, mismatched)
    changed = sum(
        not torch.equal(weights["actor"][k], adapted["actor"][k]) for k in weights["actor"]
    )
    assert changed > 0 and len(stats) == 6
    env = BatchEnv(factory, 48, commands=exp.evaluation.commands, seed=7, episode_s=4.0)
    learner = Learner(env, exp.training, steps=1)
    learner.load(weights, optimizer=False)
    before = evaluate_policy(learner, env, mismatched, max_steps=env.max_episode_length, seed=7)
    learner.load(adapted, optimizer=False)
    after = evaluate_policy(learner, env, mismatched, max_steps=env.max_episode_length, seed=7)
    assert after["mean_reward"] > before["mean_reward"] + 0.005, (before, after)


def test_evaluate_cli_json_and_bad_checkpoints(tiny, tmp_path):
    path, exp = tiny()
    run_dir, _ = open_run(with_algorithm(exp, "specialised"), path, tmp_path / "run", None)
    train(with_algorithm(exp, "specialised"), run_dir)
    r = run_cli(
        "evaluate",
        "--policy",
        run_dir,
        "--robot",
        "custom_quadruped",
        "--set",
        "thigh_length_scale=0.8",
        "--episodes",
        "8",
        "--seconds",
        "2",
        "--adapt",
        "1",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    keys = ("mean_reward", "vel_error_mps", "steady_vel_error_mps", "yaw_rate_error_rad_s")
    for key in (*keys, "fall_rate"):
        assert isinstance(out[key], float) and isinstance(out["adapted"][key], float), key
    assert out["vel_error_mps"] > 0 and out["yaw_rate_error_rad_s"] > 0
    for r in (out, out["adapted"]):  # how the joints worked, per role over the 4 legs
        tau, speed = r["joint_torque_rms_nm"], r["joint_speed_rms_rad_s"]
        assert list(tau) == list(speed) == ["haa", "hfe", "kfe"]
        assert all(0 < tau[k] < limit for k, limit in (("haa", 84), ("hfe", 84), ("kfe", 120)))
        # mean positive power <= sum over joints of E|tau qd| <= sum of rms(tau) rms(qd)
        assert 0 < r["mech_power_w"] <= 4 * sum(tau[k] * speed[k] for k in tau) + 1e-9
    corrupt = tmp_path / "corrupt.pt"
    corrupt.write_bytes((run_dir / "checkpoints" / "last.pt").read_bytes()[:200])
    for bad in (corrupt, tmp_path / "missing.pt"):
        r = run_cli("evaluate", "--policy", bad, "--episodes", "2")
        assert r.returncode == 2 and "Traceback" not in r.stderr
        assert str(bad) in r.stderr
    r = run_cli("evaluate", "--policy", run_dir, "--robot", "anymal_b")
    assert r.returncode == 2 and "trained for robot 'custom_quadruped'" in r.stderr


def test_compare_draws_designs_by_latin_hypercube_in_any_dimension():
    from types import SimpleNamespace

    from legforge.config.schema import CompareConfig
    from legforge.design.compare import compared_designs

    dims = [SimpleNamespace(name=f"p{i}", low=0.5 * i, high=0.5 * i + 1.0) for i in range(4)]
    with pytest.raises(UserError, match="compare.designs"):
        compared_designs(dims, CompareConfig(), seed=0)
    axes, designs = compared_designs(dims, CompareConfig(designs=8), seed=0)
    assert axes is None and len(designs) == 8
    for i, d in enumerate(dims):  # one design in each eighth of every parameter's range
        unit = (np.array([x[i] for x in designs]) - d.low) / (d.high - d.low)
        assert sorted((unit * 8).astype(int)) == list(range(8))
    again = compared_designs(dims, CompareConfig(designs=8), seed=0)[1]
    assert all(np.array_equal(a, b) for a, b in zip(designs, again, strict=True))
    axes, grid = compared_designs(dims[:2], CompareConfig(grid=3), seed=0)
    assert len(grid) == 9 and np.allclose(axes[0], [0.0, 0.5, 1.0])


def test_compare_and_render_from_tiny_policies(tiny, tmp_path):
    runs = {}
    for mode, algorithm in (("naive", "naive"), ("meta", "fomaml"), ("specialised", "specialised")):
        path, exp = tiny(training={**TINY["training"], "iterations": 1})
        runs[mode], _ = open_run(with_algorithm(exp, algorithm), path, tmp_path / mode, None)
        train(with_algorithm(exp, algorithm), runs[mode])
    compare = {
        "meta": str(runs["meta"]),
        "naive": str(runs["naive"]),
        "specialised": [str(runs["specialised"])],
        "grid": 3,
        "episodes": 3,
        "seconds": 0.3,
    }
    adaptation = {"updates": 1, "steps_per_env": 8, "num_envs": 12}
    path, exp = tiny(adaptation=adaptation, compare=compare)
    out = tmp_path / "cmp"
    r = run_cli("compare", path, "--out", out, "--grid", "2", "--seeds", "2", "--json")
    assert r.returncode == 0, r.stderr
    result = json.loads((out / "compare.json").read_text())
    assert json.loads(r.stdout) == result
    assert len(result["grid"]) == 4 and len(result["specialised"]) == 1
    assert result["seeds"] == [3, 4]  # the file's seed and the next
    wins = {"meta": 0, "naive": 0}
    for row in result["grid"]:
        for key in ("naive", "naive_adapted", "meta", "meta_adapted"):
            per_seed = [s["mean_reward"] for s in row[key]["per_seed"]]
            assert len(per_seed) == 2 and row[key]["mean_reward"] == pytest.approx(
                np.mean(per_seed)
            )
            assert row[key]["ci95"]["mean_reward"] >= 0
        diff = row["meta_minus_naive_adapted"]
        d = [
            m["mean_reward"] - n["mean_reward"]
            for m, n in zip(
                row["meta_adapted"]["per_seed"], row["naive_adapted"]["per_seed"], strict=True
            )
        ]
        assert diff["mean_reward"] == pytest.approx(np.mean(d))
        # two seeds: t(0.975, 1) = 12.706 times the standard error
        assert diff["ci95"] == pytest.approx(12.706 * np.std(d, ddof=1) / np.sqrt(2), rel=1e-3)
        gain = row["adaptation_gain"]["meta"]["mean_reward"]
        assert gain == pytest.approx(
            row["meta_adapted"]["mean_reward"] - row["meta"]["mean_reward"]
        )
        beyond = abs(diff["mean_reward"]) > diff["ci95"]
        assert row["better_after_adaptation"] == (
            ("meta" if diff["mean_reward"] > 0 else "naive") if beyond else "tie"
        )
        wins[row["better_after_adaptation"]] = wins.get(row["better_after_adaptation"], 0) + 1
    assert result["meta_beats_naive_after_adaptation"] == f"{wins['meta']}/4"
    assert result["naive_beats_meta_after_adaptation"] == f"{wins['naive']}/4"
    # compare.json is kept: a second run into the folder is refused, --resume keeps its seeds
    r = run_cli("compare", path, "--out", out, "--grid", "2", "--seeds", "2")
    assert r.returncode == 2 and f"--resume {out}" in r.stderr
    r = run_cli("compare", path, "--resume", out, "--grid", "2", "--seeds", "3", "--json")
    assert r.returncode == 0, r.stderr
    more = json.loads(r.stdout)
    assert more["seeds"] == [3, 4, 5] and more["complete"]
    for old, new in zip(result["grid"], more["grid"], strict=True):
        assert new["meta_adapted"]["per_seed"][:2] == old["meta_adapted"]["per_seed"]
        assert len(new["naive"]["per_seed"]) == 3
    assert len(more["specialised"][0]["specialised"]["per_seed"]) == 3
    r = run_cli("compare", path, "--resume", out, "--grid", "2", "--episodes", "2")
    assert r.returncode == 2 and "other settings (episodes differ)" in r.stderr, r.stderr
    r = run_cli("compare", path, "--out", tmp_path / "bad", "--seeds", "0")
    assert r.returncode == 2 and "--seeds 0" in r.stderr and "compare.seeds" in r.stderr
    assert (out / "compare.png").stat().st_size > 1000
    drawn = tmp_path / "drawn"
    r = run_cli("compare", path, "--out", drawn, "--designs", "3", "--json")
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)["grid"]
    assert len(rows) == 3 and (drawn / "compare.png").stat().st_size > 1000
    assert len({tuple(row["design"]) for row in rows}) == 3
    # a specialised policy of another environment is refused, as meta and naive would be
    sharp_path, sharp = tiny(environment={"preset": "sharp"}, training={"iterations": 1})
    other, _ = open_run(with_algorithm(sharp, "specialised"), sharp_path, tmp_path / "sharp", None)
    train(with_algorithm(sharp, "specialised"), other)
    path, _ = tiny(adaptation=adaptation, compare={**compare, "specialised": [str(other)]})
    r = run_cli("compare", path, "--out", tmp_path / "mixed", "--grid", "2")
    assert r.returncode == 2 and "was trained with environment.preset 'sharp'" in r.stderr
    assert "compared under the one MDP" in r.stderr
    gif = tmp_path / "clip.gif"
    r = run_cli(
        "render",
        "--policy",
        runs["meta"],
        "--set",
        "shank_length_scale=0.7",
        "--out",
        gif,
        "--seconds",
        "0.4",
    )
    assert r.returncode == 0, r.stderr
    import imageio.v2 as imageio

    frames = imageio.mimread(gif)
    assert len(frames) >= 5 and frames[0].shape[2] in (3, 4)
    assert np.ptp(np.asarray(frames[0], float)) > 0  # not a blank image
    mp4 = tmp_path / "clip.mp4"
    size = ("--width", "160", "--height", "96", "--seconds", "0.4")
    r = run_cli("render", "--policy", runs["meta"], "--terrain", "steps:mid", "--out", mp4, *size)
    assert r.returncode == 0, r.stderr
    reader = imageio.get_reader(mp4)
    first = reader.get_data(0)
    assert first.shape == (96, 160, 3) and reader.get_meta_data()["fps"] == 25
    assert first[:12].max() > 200  # the caption's white text on the top rows
    r = run_cli("render", "--policy", runs["meta"], "--out", tmp_path / "clip.avi")
    assert r.returncode == 2 and ".gif or an .mp4" in r.stderr


def test_shipped_policy_loads_by_name():
    r = run_cli(
        "evaluate",
        "--policy",
        "custom_quadruped-2d",
        "--episodes",
        "2",
        "--seconds",
        "0.5",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["policy"].endswith("custom_quadruped-2d.pt") and out["episodes"] == 2
    r = run_cli("evaluate", "--policy", "custom_quadruped-2d-flt")
    shipped = "shipped: anymal_b, anymal_b-naive, custom_quadruped-2d, "
    assert r.returncode == 2 and shipped in r.stderr


@pytest.mark.parametrize("path", example_files())
def test_every_policy_an_example_names_ships_and_fits_it(path):
    """An example's policies are shipped (a training may start from an earlier stage's run
    folder, its lineage); those it scores with fit it and none of its keys contradicts them
    (a training's start policy may be another's: fit_inputs, the anymal_b run); one that
    names none resolves to a shipped meta-policy."""
    data = yaml.safe_load(path.read_text())
    compare = data.get("compare") or {}
    scored = [data.get("policy"), compare.get("meta"), compare.get("naive")]
    at_own_design = compare.get("specialised", [])
    start = (data.get("training") or {}).get("init_policy")
    exp = load_experiment(path)
    for name in filter(None, scored + at_own_design):
        policy = load_policy(name)
        assert Path(policy.path).parent == SHIPPED_DIR, name
        assert policy.experiment.robot.type == data["robot"]["type"], name
        if name in scored:
            resolve(exp, name, str(path))  # fits, and no key contradicts it
    if not any(scored) and "training" not in data:
        resolve(exp, None, str(path))  # policy: left out, the shipped meta-policy that fits
    if start and not start.startswith("~"):
        assert Path(load_policy(start).path).parent == SHIPPED_DIR, start


def test_training_mixes_terrains_and_starts_from_another_policy(tiny, tmp_path):
    path, exp = tiny(training={"iterations": 1})
    run_dir, _ = open_run(with_algorithm(exp, "specialised"), path, tmp_path / "flat", None)
    first = load_checkpoint(train(with_algorithm(exp, "specialised"), run_dir))

    mixed = {"terrains": [{"type": "flat"}, {"type": "hills"}, {"type": "steps"}]}
    _, exp = tiny(training={**mixed, "init_policy": str(run_dir)})
    trainer = TrainingRun(with_algorithm(exp, "specialised"), tmp_path / "mixed")
    assert [t.name for t in trainer.factory.ground.terrains] == ["flat", "hills", "steps"]
    assert trainer.factory.ground.columns % 3 == 0 and trainer.env.curriculum
    for key, value in first["actor"].items():  # the weights it starts from
        assert torch.equal(trainer.learner.alg.actor.state_dict()[key], value)
    assert not trainer.env.level.any()  # a flat policy: the curriculum starts at row 0

    # a policy that reached rows 6 and 7: a fine-tune's robots start on those rows
    trainer.env.level[:] = np.arange(trainer.env.num_envs) % 2 + 6
    save_checkpoint(tmp_path / "rows.pt", trainer.payload())
    _, again = tiny(training={**mixed, "init_policy": str(tmp_path / "rows.pt")})
    fine = TrainingRun(with_algorithm(again, "specialised"), tmp_path / "again")
    assert set(fine.env.level.tolist()) == {6, 7}
    row_y = fine.factory.ground.tile_centre(fine.env.level, fine.env.level * 0)[:, 1]
    assert np.all(np.abs(fine.env.qpos[:, 1] - row_y) <= 1.0 + 1e-9)

    _, other = tiny(training={"hidden_dims": [16], "init_policy": str(run_dir)})
    with pytest.raises(UserError, match="init_policy"):
        TrainingRun(with_algorithm(other, "specialised"), tmp_path / "other")

    # a 2-D policy starts a run over other design dimensions: shared inputs keep their
    # weights (in the new order), a new dimension's input starts at zero
    dims = ["knee_gear_ratio", "shank_length_scale", "thigh_length_scale"]
    robot = {"type": "custom_quadruped", "design": [{"type": d} for d in dims]}
    _, wider = tiny(robot=robot, training={"init_policy": str(run_dir)})
    trainer = TrainingRun(with_algorithm(wider, "specialised"), tmp_path / "wider")
    for part, net in (("actor", trainer.learner.alg.actor), ("critic", trainer.learner.alg.critic)):
        w0, w = first[part]["mlp.0.weight"], net.state_dict()["mlp.0.weight"]
        base = w0.shape[1] - 2  # thigh, shank last
        assert w.shape[1] == base + 3 and torch.equal(w[:, :base], w0[:, :base])
        assert not w[:, base].any()
        assert torch.equal(w[:, base + 1], w0[:, base + 1])
        assert torch.equal(w[:, base + 2], w0[:, base])
        var = net.state_dict()["obs_normalizer._var"][0]
        assert (
            var[base] == pytest.approx(1 / 3)
            and var[base + 2] == first[part]["obs_normalizer._var"][0, base]
        )

    # a policy without the terrain scan starts a run with it: the scan's 35 inputs (before
    # the design's) start at zero, every other input keeps its weight
    _, scanned = tiny(environment={"terrain_scan": True}, training={"init_policy": str(run_dir)})
    trainer = TrainingRun(with_algorithm(scanned, "specialised"), tmp_path / "scanned")
    for part, net in (("actor", trainer.learner.alg.actor), ("critic", trainer.learner.alg.critic)):
        w0, w = first[part]["mlp.0.weight"], net.state_dict()["mlp.0.weight"]
        base = w0.shape[1] - 2
        assert w.shape[1] == w0.shape[1] + 35
        assert torch.equal(w[:, :base], w0[:, :base]) and torch.equal(w[:, -2:], w0[:, -2:])
        assert not w[:, base : base + 35].any()
    back = fit_inputs(trainer.payload(), [d.name for d in trainer.factory.dims], 0)
    assert torch.equal(back["actor"]["mlp.0.weight"], first["actor"]["mlp.0.weight"])


def test_resume_keeps_each_robots_curriculum_row(tiny, tmp_path):
    _, exp = tiny(training={"terrains": [{"type": "hills"}, {"type": "steps"}]})
    trainer = TrainingRun(with_algorithm(exp, "specialised"), tmp_path / "run")
    rows = np.arange(trainer.env.num_envs) % len(trainer.factory.ground.levels)
    trainer.env.level[:] = rows
    trainer.env.reset()  # every robot on its row
    trainer.step()  # and walking
    payload = trainer.payload()
    resumed = TrainingRun(with_algorithm(exp, "specialised"), tmp_path / "run", resume=payload)
    assert np.array_equal(resumed.env.level, trainer.env.level)
    # each robot where it was, mid-episode, not respawned
    np.testing.assert_array_equal(resumed.env.qpos, trainer.env.qpos)
    assert torch.equal(resumed.env.episode_length_buf, trainer.env.episode_length_buf)
    assert resumed.env.episode_length_buf.min() > 0


def test_cut_episodes_do_not_move_the_curriculum_and_meta_draws_rows(tiny, tmp_path):
    _, exp = tiny(training={"terrains": [{"type": "hills"}]})
    env = TrainingRun(with_algorithm(exp, "specialised"), tmp_path / "spec").env
    env.level[:] = 4
    env.set_designs(env.designs)  # a reset that cuts every episode short
    env.reset()
    assert np.all(env.level == 4)
    meta = TrainingRun(with_algorithm(exp, "fomaml"), tmp_path / "meta").env
    assert not meta.curriculum and len(np.unique(meta.level)) > 3  # uniform over rows


def test_a_training_section_of_the_pre_0_1_form_is_an_error_naming_its_key(tiny, tmp_path):
    """training.mode (specialised, naive, meta) was replaced by training.type before 0.1:
    such a file is refused with the key and the algorithms installed, and --mode takes
    only their names."""
    path, exp = tiny()
    old = tmp_path / "old.yaml"
    old.write_text(yaml.safe_dump({**TINY, "training": {"mode": "meta", "iterations": 2}}))
    with pytest.raises(ExperimentError, match="mode") as err:
        load_experiment(old)
    assert str(old) in str(err.value)
    with pytest.raises(UserError, match="mode=meta: no training algorithm.*fomaml"):
        with_algorithm(exp, "meta")


def test_bench_learn_prints_a_learning_curve_and_keeps_the_policy(tiny, tmp_path):
    path, _ = tiny(training={"type": "naive"}, environment={"preset": "sharp"})
    png, out = tmp_path / "curve.png", tmp_path / "policy"
    args = ("--samples", "576", "--points", "2", "--episodes", "4", "--seconds", "2")
    r = run_cli("bench", "learn", path, *args, "--png", png, "--out", out, "--json")
    assert r.returncode == 0, r.stderr
    result = json.loads(r.stdout)
    curve = result["curve"]
    assert [row["samples"] for row in curve] == [288, 576]  # 24 envs x 12 steps an iteration
    assert all(row["steady_vel_error_mps"] > 0 for row in curve)
    assert set(result["reached_steady_error_mps"]) == {"0.2", "0.1"}
    assert result["environment"]["frequency_scale_hz"] == 0.3  # the sharp preset
    assert png.stat().st_size > 0 and load_checkpoint(out)["samples"] == 576


def test_recipe_settings_reach_rsl_rl_and_the_environment(tiny, tmp_path):
    from legforge.api.registry import get_registry

    settings = {
        "schedule": "adaptive",
        "desired_kl": 0.02,
        "precision": "bf16",
        "clip_value_loss": False,
    }
    _, exp = tiny(
        training={"type": "naive", **settings},
        environment={"preset": "sharp", "yaw_tracking_k": 3.0},
        robot={**TINY["robot"], "pd_gains": "scaled"},
    )
    run = TrainingRun(exp, tmp_path)
    alg = run.learner.alg
    assert (alg.schedule, alg.desired_kl, alg.use_mixed_precision) == ("adaptive", 0.02, True)
    assert alg.use_clipped_value_loss is False
    env = run.env
    assert env.environment.residual_scale_m == 0.1 and env.environment.yaw_tracking_k == 3.0
    lengths = env.geometry.thigh + env.geometry.shank  # (n, 4): each design's legs
    np.testing.assert_allclose(env.kp.reshape(-1, 4, 3)[..., 0], 80.0 * lengths / 0.7)
    run.step()  # trains under them
    robot = get_registry().get("robots", "custom_quadruped").cls()
    assert robot.pd_gains(run.env.models[0]) == (80.0, 2.0)  # fixed: the default


def test_precision_auto_is_bf16_where_the_hardware_has_it(tiny, tmp_path):
    from legforge.learn.ppo import bf16_is_fast, ppo_config, resolve_precision

    _, exp = tiny(training={"type": "naive", "precision": "auto"})
    fast = bf16_is_fast("cpu")
    assert resolve_precision("auto", "cpu") == ("bf16" if fast else "fp32")
    assert resolve_precision("fp32", "cpu") == "fp32" and resolve_precision("bf16", "cpu") == "bf16"
    assert ppo_config(exp.training, 8)["algorithm"]["use_mixed_precision"] is fast
    _, default = tiny(training={"type": "naive"})
    assert default.training.precision == "fp32"  # until two seeds per precision agree
    assert ppo_config(default.training, 8)["algorithm"]["use_mixed_precision"] is False


@pytest.mark.parametrize("precision", ["fp32", "bf16", "auto"])
def test_adaptation_runs_under_its_own_precision(tiny, precision):
    from legforge.learn.adaptation import Adapter
    from legforge.learn.ppo import bf16_is_fast

    adaptation = {"updates": 1, "steps_per_env": 4, "num_envs": 4, "precision": precision}
    _, exp = tiny(training={"type": "naive", "precision": "fp32"}, adaptation=adaptation)
    assert tiny(training={"type": "naive"})[1].adaptation.precision == "fp32"  # the default
    adapter = Adapter(model_factory(exp), exp.training, exp.adaptation, exp.evaluation.commands)
    bf16 = precision == "bf16" or (precision == "auto" and bf16_is_fast("cpu"))
    assert adapter.learner.alg.use_mixed_precision is bf16  # training's fp32 does not apply
    assert exp.training.precision == "fp32"  # the experiment is left as it was
    weights = adapter.learner.state()
    adapted, stats = adapter.adapt(weights, [1.0, 1.0])
    assert len(stats) == 1 and not torch.equal(
        adapted["actor"]["mlp.0.weight"], weights["actor"]["mlp.0.weight"]
    )


def test_a_policy_is_scored_under_the_environment_and_gains_it_was_trained_with(tiny, tmp_path):
    from legforge.design.optimization import _setup

    sharp = {"environment": {"preset": "sharp"}, "robot": {**TINY["robot"], "pd_gains": "scaled"}}
    path, exp = tiny(training={"type": "specialised", "iterations": 1}, **sharp)
    run_dir, _ = open_run(exp, path, tmp_path / "run", None)
    train(exp, run_dir)
    _, plain = tiny()  # an optimisation file: the paper's environment, fixed gains
    setup, _, _ = _setup(plain, str(run_dir))
    assert setup.experiment["environment"]["preset"] == "sharp"
    assert setup.experiment["robot"]["pd_gains"] == "scaled"
    assert setup.experiment["robot"]["design"] == plain.model_dump(mode="json")["robot"]["design"]


def test_random_episode_starts_spread_the_first_time_outs(tiny, tmp_path):
    _, exp = tiny(training={"type": "specialised", "random_episode_starts": True})
    starts = TrainingRun(exp, tmp_path).env.episode_length_buf.numpy()
    assert len(np.unique(starts)) > 12 and starts.max() < 1000  # 24 envs, 20 s at 50 Hz
    _, plain = tiny(training={"type": "specialised"})
    assert not TrainingRun(plain, tmp_path / "plain").env.episode_length_buf.any()


@pytest.mark.parametrize(
    ("parameters", "adapted"),
    [("head", {"mlp.4.weight", "mlp.4.bias"}), ("bias", {"mlp.0.bias"})],
)
def test_adapting_a_subset_leaves_the_rest_of_the_actor_as_it_was(
    parameters, adapted, tiny, tmp_path
):
    """``adaptation.parameters``: only those actor tensors (and the std) move, the actor's
    normaliser stays, the critic adapts; a meta update still moves every actor tensor."""
    _, exp = tiny(
        training={"type": "reptile", "meta_batch": 1, "inner_steps": 2, "hidden_dims": [16, 16]},
        adaptation={"updates": 2, "steps_per_env": 12, "num_envs": 24, "parameters": parameters},
    )
    run = TrainingRun(exp, tmp_path / parameters)
    theta = run.learner.state()
    adapter = Adapter(run.factory, exp.training, exp.adaptation, exp.evaluation.commands, seed=0)
    weights, _ = adapter.adapt(theta, np.array([0.7, 1.3]))
    moved = {k for k in theta["actor"] if not torch.equal(theta["actor"][k], weights["actor"][k])}
    assert moved == adapted | {"distribution.std_param"}
    assert any(not torch.equal(theta["critic"][k], weights["critic"][k]) for k in theta["critic"])
    run.step()  # the inner loop adapts the subset, theta moves towards it
    after = run.learner.state()["actor"]
    assert {k for k in theta["actor"] if not torch.equal(theta["actor"][k], after[k])} == moved
    fomaml = TrainingRun(with_algorithm(exp, "fomaml"), tmp_path / f"{parameters}-fomaml")
    start = fomaml.learner.state()["actor"]
    fomaml.step()  # its outer step is the post-adaptation step of every tensor
    end = fomaml.learner.state()["actor"]
    assert {"mlp.0.weight", "mlp.2.weight"} <= {
        k for k in start if not torch.equal(start[k], end[k])
    }


def test_reptile_with_one_design_and_a_full_step_lands_on_the_adapted_weights(tiny, tmp_path):
    _, exp = tiny(
        training={"type": "reptile", "meta_batch": 1, "inner_steps": 2, "outer_step": 1.0}
    )
    run = TrainingRun(exp, tmp_path)
    theta = run.learner.state()
    seen = {}

    inner = run.adapt

    def adapt_and_record(*args, **options):  # the context's inner loop, watched
        out = inner(*args, **options)
        seen["adapted"] = run.learner.state()
        return out

    run.adapt = adapt_and_record
    stats = run.step()
    after = run.learner.state()
    weights = [k for k in theta["actor"] if "normalizer" not in k]
    bad = [k for k in weights if not torch.allclose(after["actor"][k], seen["adapted"]["actor"][k])]
    assert not bad, bad
    assert any(not torch.equal(after["actor"][k], theta["actor"][k]) for k in weights)
    assert stats.samples == 2 * 24 * 12  # K = 2 inner rollouts of 24 envs x 12 steps


def test_evaluate_the_generator_alone(tiny):
    """``evaluate --generator FILE``: zero actions under the file's robot and environment; a
    striding generator walks a forward command, one that only lifts the feet does not."""
    forward = {"v_x_mps": [0.5, 0.5], "v_y_mps": [0, 0], "w_z_rad_s": [0, 0], "resample_s": 1e9}
    stiff = {**TINY["robot"], "kp_nm_rad": 300.0, "kd_nms_rad": 6.0}
    errors = {}
    for stride in (False, True):
        path, _ = tiny(
            robot=stiff,
            environment={"preset": "sharp", "stride": stride},
            evaluation={"commands": forward},
        )
        r = run_cli("evaluate", "--generator", path, "--episodes", 4, "--seconds", 4, "--json")
        assert r.returncode == 0, r.stderr
        result = json.loads(r.stdout)
        assert result["policy"].startswith("zero actions under") and "adapted" not in result
        errors[stride] = result["steady_vel_error_mps"]
    assert errors[False] > 0.45 and errors[True] < 0.35, errors  # 0.5 m/s commanded
    r = run_cli("evaluate", "--generator", path, "--policy", "custom_quadruped-2d")
    assert r.returncode == 2 and "either --policy P or --generator FILE" in r.stderr
