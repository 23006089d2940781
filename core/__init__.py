"""legforge: optimal design of legged robots with meta reinforcement learning."""

from legforge.hookspecs import hookimpl

__version__ = "0.1.0"
__all__ = ["hookimpl", "__version__"]
