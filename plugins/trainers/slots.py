"""Meta-training's tasks with their episodes under way (``task_episodes: continue``).

A task that resets its robots onto its design trains on the first ``inner_steps x
steps_per_env`` control steps of an episode alone (5 x 50 at 50 Hz: 5 s), while the
scoring walks 20 s; the meta-policies trained so lost, stage by stage, the long-episode
stability of their naive start (docs/notes/models-notebook.md, "Why the meta-policies
fall more than their twins"). Here each of the ``meta_batch`` task slots keeps its design
for ``redraw_every`` outer updates and its robots' episodes go on from one outer update
to the next (the environments' whole state, ``env.state_dict()``, kept per slot): over a
design's life the inner updates see every part of the episode, as the scoring does. The
slots' ages start staggered, so that each outer update brings about ``meta_batch /
redraw_every`` new designs.
"""

from __future__ import annotations

import numpy as np
import torch


class TaskSlots:
    """The designs of the task slots, their ages (outer updates) and their robots' states."""

    def __init__(self, count: int, redraw_every: int):
        self.count, self.redraw_every = count, redraw_every
        self.designs: list[np.ndarray | None] = [None] * count
        self.ages = [(m * redraw_every) // count for m in range(count)]
        self.states: list[dict | None] = [None] * count

    def draw(self, fresh: np.ndarray) -> tuple[np.ndarray, list[dict | None]]:
        """This outer update's designs, and each slot's saved state to go on from (None: a
        new design, its robots reset onto it); a slot's design is renewed from its row of
        ``fresh`` (uniform designs, ``(M, D)``) once it has served ``redraw_every`` updates."""
        for m in range(self.count):
            if self.designs[m] is None:  # the first: its age stays at its staggered start
                self.designs[m] = fresh[m].copy()
            elif self.ages[m] >= self.redraw_every:
                self.designs[m], self.states[m], self.ages[m] = fresh[m].copy(), None, 0
        return np.stack(self.designs), list(self.states)

    def record(self, m: int, state: dict) -> None:
        """Slot ``m``'s robots as its task left them; its design served one more update."""
        self.states[m] = state
        self.ages[m] += 1

    def state_dict(self) -> dict:
        return {
            "designs": [None if d is None else torch.as_tensor(d) for d in self.designs],
            "ages": list(self.ages),
            "states": list(self.states),
        }

    def load_state_dict(self, state: dict) -> None:
        if not state:
            return
        self.designs = [None if d is None else d.numpy().copy() for d in state["designs"]]
        self.ages, self.states = list(state["ages"]), list(state["states"])
