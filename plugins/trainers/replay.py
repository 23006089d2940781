"""Prioritised design replay: meta-training's tasks drawn where the policy falls.

Uniform tasks give every part of the design box equal attention, and a meta-policy ends up
falling most at the box's edges (short shanks, the longest legs), where a design
optimisation's optimum often sits. ``design_sampling: replay`` draws each outer update's
tasks as Prioritized Level Replay does for levels (Jiang et al., "Prioritized Level Replay",
ICML 2021): a buffer of designs seen before, each with its latest score (falls per
control step of its inner updates); a task replays a design from the buffer with probability
``replay_probability`` (rank prioritisation at ``replay_temperature``, mixed with the
staleness of each entry so that every design is measured again now and then), and is
otherwise a fresh uniform design, which enters the buffer in place of its lowest scorer.
"""

from __future__ import annotations

import numpy as np
import torch

from legforge.api import Stats

STALENESS_WEIGHT = 0.1  # PLR's rho: the share of the replay distribution given to staleness


class DesignReplay:
    """The buffer of designs with their scores, and the draws from it."""

    def __init__(self, size: int, probability: float, temperature: float):
        self.size, self.probability, self.temperature = size, probability, temperature
        self.designs = np.zeros((0, 0))
        self.scores = np.zeros(0)
        self.last_seen = np.zeros(0, dtype=np.int64)
        self.draws = 0  # tasks drawn so far

    def draw(self, rng: np.random.Generator, fresh: np.ndarray) -> tuple[np.ndarray, list[int]]:
        """The designs of one outer update's tasks: each task replays a buffer entry or
        takes the next row of ``fresh`` (uniform designs, ``(M, D)``); with each design the
        buffer slot it is scored into (-1: a fresh design, placed when scored)."""
        designs, slots = fresh.copy(), [-1] * len(fresh)
        full = len(self.scores) >= self.size
        for i in range(len(fresh)):
            if full and rng.random() < self.probability:
                slot = int(rng.choice(len(self.scores), p=self.priorities()))
                designs[i], slots[i] = self.designs[slot], slot
        return designs, slots

    def priorities(self) -> np.ndarray:
        """PLR's replay distribution: rank prioritisation mixed with staleness."""
        order = np.argsort(-self.scores, kind="stable")
        rank = np.empty(len(order))
        rank[order] = np.arange(1, len(order) + 1)
        by_score = (1.0 / rank) ** (1.0 / self.temperature)
        by_score /= by_score.sum()
        stale = (self.draws - self.last_seen).astype(float) + 1e-9  # never all zero
        by_staleness = stale / stale.sum()
        return (1 - STALENESS_WEIGHT) * by_score + STALENESS_WEIGHT * by_staleness

    def record(self, design: np.ndarray, slot: int, score: float) -> None:
        """A task's score: into its slot, or a fresh design into the buffer (in place of the
        lowest scorer once it is full, if it scored higher). A replayed design whose slot a
        fresh one took earlier in the same update counts as fresh."""
        self.draws += 1
        if slot >= 0 and not np.array_equal(self.designs[slot], design):
            slot = -1
        if slot < 0:
            if len(self.scores) < self.size:
                self.designs = np.vstack([self.designs.reshape(-1, len(design)), design])
                self.scores = np.append(self.scores, score)
                self.last_seen = np.append(self.last_seen, self.draws)
                return
            slot = int(np.argmin(self.scores))
            if score <= self.scores[slot]:
                return
            self.designs[slot] = design
        self.scores[slot], self.last_seen[slot] = score, self.draws

    def state_dict(self) -> dict:
        return {
            "designs": torch.as_tensor(self.designs),
            "scores": torch.as_tensor(self.scores),
            "last_seen": torch.as_tensor(self.last_seen),
            "draws": self.draws,
        }

    def load_state_dict(self, state: dict) -> None:
        if not state:
            return
        self.designs = state["designs"].numpy().copy()
        self.scores = state["scores"].numpy().copy()
        self.last_seen = state["last_seen"].numpy().copy()
        self.draws = int(state["draws"])


def fall_score(stats: list[Stats]) -> float:
    """A task's score: its falls per control step of one robot, over its inner updates'
    rollouts (only the ranks count)."""
    samples = sum(s.samples for s in stats)
    return sum(s.falls for s in stats) / samples if samples else 0.0
