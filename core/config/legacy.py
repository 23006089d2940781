"""Experiment files of older legforge versions, translated to today's form on load."""

from __future__ import annotations

from typing import Any

LEGACY_MODES = {"specialised": "specialised", "naive": "naive", "meta": "fomaml"}


DEFAULT_TRAINER = "fomaml"


def migrate(data: Any) -> Any:
    """``data`` with its training section in today's form: a legacy section (``mode``,
    ``meta``) translated, and a section without ``type`` given the default algorithm."""
    training = data.get("training") if isinstance(data, dict) else None
    if not isinstance(training, dict) or "type" in training:
        return data
    training = dict(training)
    mode = training.pop("mode", "meta")
    meta = training.pop("meta", None)
    training["type"] = LEGACY_MODES.get(mode, mode) if isinstance(mode, str) else mode
    # a naive or specialised run of old stored the (unused) MAML defaults: dropped
    if training["type"] == "fomaml" and isinstance(meta, dict):
        training.update({k: v for k, v in meta.items() if k != "first_order"})
    return {**data, "training": training}
