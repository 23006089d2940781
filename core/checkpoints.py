"""Checkpoints: weights, normalisers, optimiser and RNG state, iteration and experiment.

Written atomically (a temporary file renamed into place), read with
``torch.load(weights_only=True)``: a checkpoint holds tensors and plain data only.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

import torch

from legforge.errors import UserError

FORMAT = "legforge-policy/1"
SHIPPED_DIR = Path(__file__).parent / "policies"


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


def save_checkpoint(path: Path, payload: dict) -> None:
    payload = {"format": FORMAT, **payload}
    atomic_write_bytes(path, lambda f: torch.save(payload, f))


def resolve_policy(name_or_path: str) -> Path:
    """A shipped policy's short name, or a path to a checkpoint file or run folder."""
    path = Path(name_or_path).expanduser()
    if path.is_dir():
        path = path / "checkpoints" / "last.pt"
    if path.exists():
        return path
    shipped = SHIPPED_DIR / f"{name_or_path}.pt"
    if shipped.exists():
        return shipped
    names = sorted(p.stem for p in SHIPPED_DIR.glob("*.pt")) if SHIPPED_DIR.exists() else []
    raise UserError(
        f"policy '{name_or_path}': no such checkpoint file or run folder, and no shipped "
        f"policy of that name (shipped: {', '.join(names) or 'none yet'})."
    )


def load_checkpoint(name_or_path: str | Path) -> dict:
    path = resolve_policy(str(name_or_path))
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # noqa: BLE001 - any unreadable file is the user's to fix
        raise UserError(
            f"{path}: not a readable legforge checkpoint ({type(exc).__name__}: "
            f"{str(exc).splitlines()[0][:160]}). Use another checkpoint, e.g. an earlier "
            f"model_<iteration>.pt of the same run."
        ) from None
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise UserError(f"{path}: not a legforge checkpoint (format {FORMAT} expected).")
    payload["path"] = str(path)
    return payload
