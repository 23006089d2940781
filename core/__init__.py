"""legforge: optimal design of legged robots with meta reinforcement learning."""

import os

# Headless by default: offscreen rendering through EGL unless the user chose a backend.
os.environ.setdefault("MUJOCO_GL", "egl")

from legforge.api.hookspecs import hookimpl  # noqa: E402

__version__ = "0.1.0"
__all__ = ["hookimpl", "__version__"]
