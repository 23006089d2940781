"""Checkpoints: weights, normalisers, optimiser and RNG state, iteration and experiment.

Written atomically (a temporary file renamed into place), read with
``torch.load(weights_only=True)``: a checkpoint holds tensors and plain data only.
"""

from __future__ import annotations

from pathlib import Path

import torch

from legforge.api.errors import UserError
from legforge.runs.atomic import atomic_write_bytes

FORMAT = "legforge-policy/1"
SHIPPED_DIR = Path(__file__).parents[1] / "policies"  # core/policies: package data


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
