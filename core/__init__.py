"""legforge: optimal design of legged robots with meta reinforcement learning."""

import os

# Headless by default: offscreen rendering through EGL unless the user chose a backend.
os.environ.setdefault("MUJOCO_GL", "egl")

# The same costs on every x86-64 CPU: torch's, MKL's and NumPy's kernels pinned to AVX2
# before those libraries load (legforge.numerics; LEGFORGE_KERNELS=native opts out).
from legforge.numerics import pin  # noqa: E402

pin()

from legforge.api.hookspecs import hookimpl  # noqa: E402

__version__ = "0.2.0"

# The Python API (``legforge.workflows``), loaded on first use so that a plugin's
# ``from legforge import hookimpl`` stays light.
_API = (
    "load_experiment",
    "optimize",
    "costmap",
    "compare",
    "train",
    "evaluate",
    "adapt",
    "export",
    "average",
    "verify",
    "export_design",
    "plugins",
    "validate",
    "schema",
    "describe",
    "policies",
    "report",
    "render",
    "reproduce",
    "paper_comparison",
    "sensitivity",
)


def __getattr__(name: str):
    if name in _API:
        import importlib

        return getattr(importlib.import_module("legforge.workflows"), name)
    raise AttributeError(f"module 'legforge' has no attribute {name!r}")


__all__ = ["hookimpl", "__version__", *_API]
