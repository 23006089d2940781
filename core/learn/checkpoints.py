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


def average_checkpoints(names_or_paths: list[str | Path]) -> dict:
    """One policy whose actor and critic are the mean of several checkpoints' (weights and
    observation normalisers; the last one's integer counts), the rest of its payload the
    last checkpoint's. A mean of checkpoints late in one training (Izmailov et al. 2018,
    "Averaging weights leads to wider optima") earned more than any one of them in every
    case measured, and fell less where they already walked the terrain: MODELS.md,
    ``custom_quadruped-2d-naive-relief``. The result is a policy, not a run to
    resume: no optimiser, environment, observation or algorithm state."""
    if len(names_or_paths) < 2:
        raise UserError(
            f"average: {len(names_or_paths)} checkpoint(s) given; give two or more of one "
            f"training, e.g. run/checkpoints/model_{{300..500..10}}.pt."
        )
    payloads = [load_checkpoint(p) for p in names_or_paths]
    last = payloads[-1]
    for other in payloads[:-1]:
        _check_same_networks(other, last)
    run_state = ("env", "obs", "path", "algorithm_state")  # e.g. continued tasks' episodes
    averaged = {k: v for k, v in last.items() if k not in run_state}
    for part in ("actor", "critic"):
        averaged[part] = {
            key: torch.stack([p[part][key] for p in payloads]).mean(0)
            if torch.is_floating_point(value)
            else value
            for key, value in last[part].items()
        }
    averaged["optimizer"] = None  # Adam's moments belong to no averaged weights
    averaged["averaged_from"] = [
        {"path": p["path"], "iteration": int(p["iteration"])} for p in payloads
    ]
    return averaged


def _check_same_networks(one: dict, other: dict) -> None:
    robots = [p["experiment"].get("robot", {}).get("type") for p in (one, other)]
    if robots[0] != robots[1]:
        raise UserError(
            f"average: {one['path']} is a policy for robot '{robots[0]}' and {other['path']} "
            f"for '{robots[1]}'; average checkpoints of one training."
        )
    for part in ("actor", "critic"):
        shapes = [{k: tuple(v.shape) for k, v in p[part].items()} for p in (one, other)]
        if shapes[0] != shapes[1]:
            key = next(
                k for k in {**shapes[0], **shapes[1]} if shapes[0].get(k) != shapes[1].get(k)
            )
            raise UserError(
                f"average: the {part} networks of {one['path']} and {other['path']} differ "
                f"({key}: {shapes[0].get(key)} against {shapes[1].get(key)}); average "
                f"checkpoints of one training."
            )
