"""Meta-training's tasks with their episodes under way (``task_episodes: continue``)."""

import numpy as np
import pytest
import torch

from legforge.api.errors import UserError
from legforge.learn.checkpoints import load_checkpoint
from legforge.learn.training import TrainingRun, open_run
from legforge.plugins.trainers.slots import TaskSlots

from .test_learning import resumed_after_one_update, tiny  # noqa: F401


def test_a_slot_keeps_its_design_for_its_updates_and_staggers_the_renewals():
    slots = TaskSlots(count=2, redraw_every=2)
    fresh = lambda k: np.full((2, 2), float(k))  # noqa: E731
    designs, starts = slots.draw(fresh(1))
    assert designs.tolist() == [[1, 1], [1, 1]] and starts == [None, None]
    for m in range(2):
        slots.record(m, {"update": 1, "slot": m})
    designs, starts = slots.draw(fresh(2))  # slot 1 started one update old: renewed
    assert designs.tolist() == [[1, 1], [2, 2]]
    assert starts == [{"update": 1, "slot": 0}, None]
    for m in range(2):
        slots.record(m, {"update": 2, "slot": m})
    designs, starts = slots.draw(fresh(3))  # slot 0 has served two updates
    assert designs.tolist() == [[3, 3], [2, 2]] and starts == [None, {"update": 2, "slot": 1}]
    again = TaskSlots(count=2, redraw_every=2)
    again.load_state_dict(slots.state_dict())
    assert again.draw(fresh(4))[0].tolist() == [[3, 3], [2, 2]] and again.ages == slots.ages


def test_continued_tasks_go_on_with_their_episodes_and_resume_bit_for_bit(tiny, tmp_path):  # noqa: F811
    options = {"type": "reptile", "meta_batch": 2, "inner_steps": 1, "iterations": 3}
    path, exp = tiny(training={**options, "task_episodes": "continue", "redraw_every": 3})
    whole, _ = open_run(exp, path, tmp_path / "whole", None)
    run = TrainingRun(exp, whole)
    clocks = []
    for _ in range(3):
        run.step()
        clocks.append([int(s["episode_length"].max()) for s in run.algorithm.slots.states])
    steps = exp.training.steps_per_env
    assert clocks[0] == [steps, steps]  # every slot's robots reset at its first task
    assert clocks[1] == [2 * steps, 2 * steps]  # both went on: two rollouts old
    assert clocks[2] == [3 * steps, steps]  # slot 1 (staggered: one update old at its
    # start) renewed at update 3, its robots reset onto a new design
    run.save()
    # killed after update 1, resumed: the same weights and slots at the end
    resumed = resumed_after_one_update(exp, path, tmp_path / "part")
    end = load_checkpoint(whole)
    for key, value in end["actor"].items():
        assert torch.equal(resumed.learner.state()["actor"][key], value), key
    assert resumed.algorithm.slots.ages == run.algorithm.slots.ages


def test_continued_tasks_do_not_combine_with_design_replay(tiny):  # noqa: F811
    options = {"type": "reptile", "task_episodes": "continue", "design_sampling": "replay"}
    with pytest.raises(UserError, match="does not combine with design_sampling: replay"):
        tiny(training=options)
