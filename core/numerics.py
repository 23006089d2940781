"""The numeric path: which CPU kernels torch, MKL, oneDNN and NumPy run.

An adapted policy's cost is chaotic in float rounding: a different instruction set for
one matrix product moves a quickstart cost by 5-8% and the optimiser's best design with
it (RELIABILITY.md, "Same seed, same answer"). So by default legforge pins every library
that picks its kernels from the CPU to the AVX2 kernels, which every x86-64 CPU of the
last ten years runs, and scoring to a fixed torch thread count. The pins are
environment variables that the libraries read when they load, so :func:`pin` runs when
``legforge`` is imported, before torch or NumPy (``legforge/__init__.py``).

``LEGFORGE_KERNELS=native`` leaves every library its own choice (AVX-512, AMX): faster
on such CPUs, with ``adaptation.precision: bf16`` above all, and costs that then depend
on the machine. A variable the user set himself is never overwritten.
"""

from __future__ import annotations

import os
import platform
import sys

KERNELS_VARIABLE = "LEGFORGE_KERNELS"

# What each library reads at load time, and the value that caps it at AVX2 (with FMA).
PINNED = {
    "ATEN_CPU_CAPABILITY": "avx2",  # torch's own vectorised kernels
    "MKL_CBWR": "AVX2,STRICT",  # MKL (torch's matrix products): conditional reproducibility
    "ONEDNN_MAX_CPU_ISA": "AVX2",  # oneDNN (torch's bf16 products)
    # NumPy's dispatched loops (names of NumPy 2.4 and of NumPy 1.26 to 2.3)
    "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR "
    "AVX512F AVX512CD AVX512_KNL AVX512_KNM AVX512_SKX AVX512_CLX AVX512_CNL",
    "OPENBLAS_CORETYPE": "Haswell",  # NumPy's OpenBLAS
    # torch's OpenMP threads sleep when idle instead of spinning: scoring's fixed threads
    # then cost nothing to MuJoCo's thread pool beside them, nor to other workers' threads
    # on the same cores (spinning threads of two jobs on 2 cores slow both about fivefold)
    "OMP_WAIT_POLICY": "PASSIVE",
}

# torch intra-op threads while scoring candidates: fixed, so that a reduction is split the
# same way on every machine (MuJoCo's threads run whole simulations and change nothing).
SCORING_TORCH_THREADS = 2

_state: dict = {}


def cpu_flags() -> set[str]:
    """The CPU's feature flags as Linux names them (empty where /proc/cpuinfo is absent)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    return set(line.split(":", 1)[1].split())
    except OSError:
        pass
    return set()


def pin() -> dict:
    """Set the pinned kernels' variables (once, before torch loads); returns :func:`state`."""
    if _state:
        return _state
    asked = os.environ.get(KERNELS_VARIABLE, "pinned").strip().lower() or "pinned"
    if asked not in ("pinned", "native"):
        asked = "pinned"  # state() reports the bad value; a typo must not switch pins off
    x86 = platform.machine().lower() in ("x86_64", "amd64")
    capable = x86 and {"avx2", "fma"} <= cpu_flags()
    ours: list[str] = []
    if asked == "native":
        kernels = "native"
    elif not capable:
        kernels = "native (no AVX2 and FMA on this CPU: nothing to pin to)"
    else:
        kernels = "pinned (AVX2)"
        for name, value in PINNED.items():
            if name == "NPY_DISABLE_CPU_FEATURES" and "NPY_ENABLE_CPU_FEATURES" in os.environ:
                continue  # NumPy refuses both at once; the user's choice stands
            if name not in os.environ:
                os.environ[name] = value
                ours.append(name)
    _state.update(
        kernels=kernels,
        pinned=kernels.startswith("pinned"),
        requested=os.environ.get(KERNELS_VARIABLE),
        late=[m for m in ("torch", "numpy") if m in sys.modules],
        variables={name: os.environ.get(name) for name in PINNED},
        set_here=ours,
    )
    return _state


def state() -> dict:
    """What :func:`pin` chose, and what the libraries report now that they are loaded.

    ``set_here`` lists the variables :func:`pin` set (a child process inherits them);
    ``late`` lists the libraries that were loaded before legforge (their pins may not have
    taken effect); ``torch_capability`` is the instruction set torch's kernels really use.
    """
    out = dict(pin())
    import torch

    out["torch_capability"] = torch.backends.cpu.get_cpu_capability()
    return out


def scoring_threads(executor_threads: int) -> int:
    """torch intra-op threads for scoring: fixed under pinned kernels, else the executor's
    (0: torch's default)."""
    return SCORING_TORCH_THREADS if pin()["pinned"] else executor_threads


def fix_scoring_threads(executor_threads: int = 0) -> None:
    """Set torch's intra-op threads for scoring in this process (:func:`scoring_threads`)."""
    threads = scoring_threads(executor_threads)
    if threads:
        import torch

        torch.set_num_threads(threads)


def resolve_device(name: str) -> str:
    """``auto``: CUDA where present, else the CPU (the tested path)."""
    import torch

    if name == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    return name


def bf16_is_fast(device: str) -> bool:
    """Whether bf16 arithmetic has hardware support on ``device``: a CUDA GPU with bf16, or
    a CPU with AMX tiles or AVX-512 bf16 whose kernels are not pinned to AVX2 (elsewhere
    bf16 is emulated and slower)."""
    import torch

    if torch.device(device).type == "cuda":
        return torch.cuda.is_bf16_supported()
    if pin()["pinned"]:
        return False
    return torch.cpu._is_amx_tile_supported() or torch.cpu._is_avx512_bf16_supported()


def resolve_precision(precision: str, device: str) -> str:
    """``auto``: bf16 where ``device`` computes it in hardware, else fp32."""
    if precision == "auto":
        return "bf16" if bf16_is_fast(device) else "fp32"
    return precision
