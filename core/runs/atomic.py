"""Atomic file writes: a temporary file in the same folder, synced, renamed into place.

A run killed at any moment, or a full disk, leaves either the old file or the new one,
never half of one.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from legforge.api.errors import UserError


def atomic_write_bytes(path: Path, write) -> None:
    """Write through a temporary file renamed into place: the old file survives any failure."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise _unwritable(path, exc) from None
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual permissions
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise _unwritable(path, exc) from None
        raise


def _unwritable(path: Path, exc: OSError) -> UserError:
    kept = " (its previous version is intact)" if path.exists() else ""
    return UserError(
        f"cannot write {path}{kept}: {exc.strerror or exc}. Free space or fix the folder's "
        "permissions."
    )


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
