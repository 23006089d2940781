"""Prioritised design replay (``design_sampling: replay``) in the meta-learners."""

import numpy as np
import torch

from legforge.learn.checkpoints import load_checkpoint
from legforge.learn.training import open_run, train
from legforge.plugins.trainers.replay import DesignReplay

from .test_learning import resumed_after_one_update, tiny  # noqa: F401 - the fixture


def test_the_replay_favours_the_designs_that_fall_and_keeps_the_worst():
    replay = DesignReplay(size=3, probability=1.0, temperature=0.5)
    rng = np.random.default_rng(0)
    fresh = np.array([[0.7, 0.7], [1.0, 1.0], [1.3, 1.3]])
    designs, slots = replay.draw(rng, fresh)  # an empty buffer: every task is fresh
    assert slots == [-1, -1, -1] and np.array_equal(designs, fresh)
    for design, score in zip(designs, (0.5, 0.0, 0.1), strict=True):
        replay.record(design, -1, score)
    designs, slots = replay.draw(rng, np.zeros((200, 2)))  # full: every task replays
    picked = np.bincount(slots, minlength=3)
    assert picked[0] > 100 and picked[2] > picked[1] > 0  # the faller, then by rank
    # a fresh design enters in place of the lowest scorer only if it scores higher
    replay.record(np.array([0.6, 1.4]), -1, 0.0)
    assert [0.6, 1.4] not in replay.designs.tolist()
    replay.record(np.array([0.6, 1.4]), -1, 0.3)
    assert replay.designs.tolist() == [[0.7, 0.7], [0.6, 1.4], [1.3, 1.3]]
    replay.record(replay.designs[0], 0, 0.05)  # a replayed design keeps its latest score
    assert replay.scores.tolist() == [0.05, 0.3, 0.1]
    # a replayed design whose slot a fresh one took earlier in the same update is fresh:
    # its score does not land on the newcomer
    replayed = replay.designs[0].copy()  # (0.7, 0.7), drawn from slot 0 ...
    replay.record(np.array([1.2, 0.8]), -1, 0.4)  # ... which a fresh design takes first
    replay.record(replayed, 0, 0.01)
    assert replay.designs.tolist() == [[1.2, 0.8], [0.6, 1.4], [1.3, 1.3]]
    assert replay.scores.tolist() == [0.4, 0.3, 0.1]
    again = DesignReplay(size=3, probability=1.0, temperature=0.5)
    again.load_state_dict(replay.state_dict())
    assert np.array_equal(again.priorities(), replay.priorities())


def test_a_replay_training_resumes_bit_for_bit(tiny, tmp_path):  # noqa: F811
    options = {"type": "reptile", "meta_batch": 2, "inner_steps": 1, "iterations": 3}
    replay = {"design_sampling": "replay", "replay_buffer": 2, "replay_probability": 1.0}
    path, exp = tiny(training={**options, **replay})
    whole, _ = open_run(exp, path, tmp_path / "whole", None)
    train(exp, whole)
    state = load_checkpoint(whole / "checkpoints" / "model_1.pt")["algorithm_state"]["replay"]
    assert state["designs"].shape == (2, 2) and state["draws"] == 2  # full after one update
    # killed after update 1, resumed: the same weights and buffer at the end
    resumed = resumed_after_one_update(exp, path, tmp_path / "part")
    end = load_checkpoint(whole)
    for key, value in end["actor"].items():
        assert torch.equal(resumed.learner.state()["actor"][key], value), key
    designs = end["algorithm_state"]["replay"]["designs"]
    assert torch.equal(resumed.algorithm.replay.state_dict()["designs"], designs)
    # once full, every task replayed: updates 2 and 3 added no design to the buffer
    assert torch.equal(designs, state["designs"])
    assert end["algorithm_state"]["replay"]["draws"] == 6
