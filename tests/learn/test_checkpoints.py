import torch

import legforge
from legforge.learn.checkpoints import load_checkpoint
from legforge.learn.training import open_run, train

from ..conftest import run_cli
from .test_learning import tiny  # noqa: F401 - the fixture


def test_average_is_the_mean_of_the_networks_and_refuses_other_trainings(tiny, tmp_path):  # noqa: F811
    path, exp = tiny(training={"type": "naive"})
    run_dir, _ = open_run(exp, path, tmp_path / "run", None)
    train(exp, run_dir)
    ckpts = [run_dir / "checkpoints" / f"model_{i}.pt" for i in (1, 2)]
    out = tmp_path / "averaged.pt"
    r = run_cli("average", *ckpts, "--out", out)
    assert r.returncode == 0 and "the mean of 2 checkpoints" in r.stdout, r.stderr
    one, two, avg = (load_checkpoint(p) for p in (*ckpts, out))
    assert not torch.equal(one["actor"]["mlp.0.weight"], two["actor"]["mlp.0.weight"])
    for part in ("actor", "critic"):
        for key, value in avg[part].items():
            if torch.is_floating_point(value):  # weights and the normaliser's statistics
                torch.testing.assert_close(value, (one[part][key] + two[part][key]) / 2)
            else:  # the normaliser's count: the last checkpoint's
                assert torch.equal(value, two[part][key]), key
    assert avg["optimizer"] is None and "env" not in avg and "obs" not in avg
    assert "algorithm_state" in two and "algorithm_state" not in avg
    assert [c["iteration"] for c in avg["averaged_from"]] == [1, 2]
    assert avg["experiment"] == two["experiment"] and avg["samples"] == two["samples"]
    # a policy like any other: it evaluates, and the Python API writes the same file
    r = run_cli("evaluate", "--policy", out, "--episodes", "2", "--seconds", "1", "--json")
    assert r.returncode == 0, r.stderr
    again = legforge.average([str(p) for p in ckpts], tmp_path / "again.pt")
    assert torch.equal(
        load_checkpoint(again["out"])["actor"]["mlp.0.weight"], avg["actor"]["mlp.0.weight"]
    )

    small_path, small_exp = tiny(
        training={"type": "naive", "hidden_dims": [16, 16], "iterations": 1}
    )
    small = open_run(small_exp, small_path, tmp_path / "small", None)[0]
    train(small_exp, small)
    bad = tmp_path / "bad.pt"
    for args, says in (
        ((ckpts[0],), "1 checkpoint(s) given; give two or more"),
        ((ckpts[0], "anymal_b-naive"), "for 'anymal_b'; average checkpoints of one training"),
        ((ckpts[0], tmp_path / "missing.pt"), "missing.pt"),
        ((ckpts[0], small), "the actor networks of"),
    ):
        r = run_cli("average", *args, "--out", bad)
        assert r.returncode == 2 and says in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert not bad.exists()
