"""Built-in executors. ``local`` runs evaluations in this process, one after another.

Registered through the ``legforge`` entry-point group like any third-party plugin.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

from legforge import hookimpl
from legforge.api import Executor


class LocalExecutor(Executor):
    """Run evaluations in this process (the default)."""

    name = "local"

    def map(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> list[Any]:
        return [fn(item) for item in items]


@hookimpl
def register_executors(register):
    register(LocalExecutor)
