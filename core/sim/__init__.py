"""``legforge.sim``: designs to MuJoCo models, terrain, and the batched locomotion environment.

MuJoCo's warnings (an unstable simulation, a full contact buffer) go to the Python logger
``legforge.mujoco``, and from there to the run folder's ``legforge.log`` while a run
records one, never to a ``MUJOCO_LOG.TXT`` in the working folder.
"""

import logging

import mujoco

_log = logging.getLogger("legforge.mujoco")


def _warning(message: str) -> None:
    _log.warning("MuJoCo: %s", message)


mujoco.set_mju_user_warning(_warning)
