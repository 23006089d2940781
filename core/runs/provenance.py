"""Where a run's numbers came from: the CPU, the numeric path, the thread counts and the
versions of everything that computes, written to ``run.json`` in every run folder.

A resume on a machine whose numeric path differs from the run's is allowed (its earlier
evaluations are kept as they are), with a warning that names what differs: from there
on, its costs are not those the first machine would have computed.
"""

from __future__ import annotations

import os
import platform
import warnings
from importlib import metadata

from legforge import numerics
from legforge.api.errors import NumericPathWarning, given

# The CPU features that decide which kernels a library may pick.
ISA_FLAGS = (
    "sse4_2",
    "avx",
    "avx2",
    "fma",
    "avx512f",
    "avx512bw",
    "avx512vl",
    "avx512_vnni",
    "avx512_bf16",
    "amx_tile",
    "amx_bf16",
)
PACKAGES = ("legforge", "torch", "mujoco", "rsl-rl-lib", "nevergrad", "numpy")

# What decides a cost's digits: a resume whose values differ from the run's warns.
NUMERIC_PATH = (
    "kernels",
    "torch_capability",
    "adaptation_precision",
    "training_precision",
    "scoring_torch_threads",
    *(f"version:{p}" for p in PACKAGES),
)


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _version(package: str) -> str | None:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return None


def collect(config: dict | None = None) -> dict:
    """This process's provenance; ``config`` (a run's resolved experiment) gives the
    precisions the run asked for, resolved on this machine."""
    import torch

    state = numerics.state()
    flags = numerics.cpu_flags()
    out = {
        "cpu": cpu_model(),
        "cpu_count": os.cpu_count(),
        "isa": [f for f in ISA_FLAGS if f in flags],
        "machine": platform.machine(),
        "python": platform.python_version(),
        "kernels": state["kernels"],
        "torch_capability": state["torch_capability"],
        "kernel_variables": state["variables"],
        "loaded_before_legforge": state["late"],
        "torch_threads": torch.get_num_threads(),
        "scoring_torch_threads": numerics.scoring_threads(0) or "the executor's",
    }
    for section in ("adaptation", "training"):
        asked = ((config or {}).get(section) or {}).get("precision")
        if asked:
            device = numerics.resolve_device(
                ((config or {}).get("training") or {}).get("device", "auto")
            )
            out[f"{section}_precision"] = numerics.resolve_precision(asked, device)
    out["versions"] = {p: _version(p) for p in PACKAGES}
    return out


def numeric_path(prov: dict) -> dict:
    """The part of a provenance that decides the digits (``NUMERIC_PATH``)."""
    versions = prov.get("versions") or {}
    flat = {**prov, **{f"version:{p}": v for p, v in versions.items()}}
    return {k: flat.get(k) for k in NUMERIC_PATH}


def differences(saved: dict, now: dict) -> list[str]:
    """``key: then -> now`` for every part of the numeric path that differs."""
    a, b = numeric_path(saved), numeric_path(now)
    return [f"{k}: {a[k]} -> {b[k]}" for k in NUMERIC_PATH if a[k] != b[k]]


def warn_if_different(where: str, saved: dict | None, now: dict) -> list[str]:
    """Warn (``NumericPathWarning``) when ``now`` computes differently from ``saved``."""
    if not saved:
        return []
    diff = differences(saved, now)
    if diff:
        warnings.warn(
            f"{given('resume', where)}: this machine computes differently from the one the run was "
            f"started on ({'; '.join(diff)}; CPU then {saved.get('cpu')}, now {now.get('cpu')}). "
            "The evaluations already recorded are kept; from here on costs are not those the "
            "first machine would have computed (RELIABILITY.md, 'Same seed, same answer').",
            NumericPathWarning,
            stacklevel=2,
        )
    return diff
