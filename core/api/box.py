"""A design space's box [low, high] per parameter, and the two maps into it that legforge
uses: the unit box [-1, 1] (how a policy observes a design, how optimisers search and how
the distance between designs is measured) and uniforms in [0, 1) (how designs are drawn).
Arrays map elementwise."""

from __future__ import annotations

import numpy as np


def to_unit(value, low, high):
    """``value`` in [low, high] mapped to [-1, 1]."""
    return 2.0 * (value - low) / (high - low) - 1.0


def from_unit(u, low, high):
    """The point of [low, high] at ``u`` in [-1, 1] (clipped into it)."""
    return low + (np.clip(u, -1.0, 1.0) + 1.0) * 0.5 * (high - low)


def from_uniform(u, low, high):
    """The point of [low, high] at uniforms ``u`` in [0, 1)."""
    return low + u * (high - low)
