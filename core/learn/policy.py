"""A trained policy as a user addresses it: its checkpoint and the experiment it came from."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydantic import ValidationError

from legforge.api.errors import UserError
from legforge.config.schema import Experiment, experiment_model
from legforge.learn.checkpoints import load_checkpoint


@dataclass
class Policy:
    payload: dict
    experiment: Experiment  # the experiment the policy was trained with

    @property
    def weights(self) -> dict:
        return {"actor": self.payload["actor"], "critic": self.payload["critic"]}

    @property
    def path(self) -> str:
        return self.payload["path"]


def load_policy(name_or_path) -> Policy:
    payload = load_checkpoint(name_or_path)
    # policies from before the environment section were all trained under the paper's
    stored = {"environment": {"preset": "paper"}, **payload["experiment"]}
    try:
        exp = experiment_model().model_validate(stored)
    except ValidationError as exc:
        raise UserError(
            f"{payload['path']}: its experiment no longer validates with the installed plugins "
            f"({exc.error_count()} errors, first: {exc.errors()[0]['msg']})."
        ) from None
    return Policy(payload, exp)


def design_with(dims, values: dict[str, float]) -> np.ndarray:
    return np.array([values.get(d.name, d.nominal) for d in dims])
