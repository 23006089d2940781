"""The pinned numeric path (legforge.numerics): set before torch loads, opt-out by name,
never over a user's own setting, and scoring whose costs do not move with thread counts."""

import json
import os
import subprocess
import sys

import pytest
import yaml

from legforge.numerics import PINNED, cpu_flags

from .conftest import TRAIN, run_cli

CAN_PIN = {"avx2", "fma"} <= cpu_flags()

PROBE = """
import json, os
import legforge, torch
from legforge import numerics
print(json.dumps({"state": numerics.state(), "capability": torch.backends.cpu.get_cpu_capability(),
                  "env": {k: os.environ.get(k) for k in numerics.PINNED}}))
"""


def probe(**env) -> dict:
    clean = {k: v for k, v in os.environ.items() if k not in PINNED and k != "LEGFORGE_KERNELS"}
    done = subprocess.run(
        [sys.executable, "-c", PROBE], capture_output=True, text=True, env={**clean, **env}
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.mark.skipif(not CAN_PIN, reason="this CPU has no AVX2 and FMA: nothing to pin to")
def test_kernels_are_pinned_to_avx2_before_torch_loads():
    got = probe()
    assert got["state"]["kernels"] == "pinned (AVX2)" and got["state"]["late"] == []
    assert got["env"] == PINNED and got["capability"] == "AVX2"


def test_native_kernels_on_request_and_a_users_setting_is_kept():
    native = probe(LEGFORGE_KERNELS="native")
    assert native["state"]["kernels"] == "native" and not native["state"]["pinned"]
    assert all(v is None for v in native["env"].values())
    if CAN_PIN:
        own = probe(MKL_CBWR="COMPATIBLE", NPY_ENABLE_CPU_FEATURES="")
        assert own["env"]["MKL_CBWR"] == "COMPATIBLE"  # the user's, not ours
        assert own["env"]["NPY_DISABLE_CPU_FEATURES"] is None  # NumPy refuses both at once
        assert own["env"]["ATEN_CPU_CAPABILITY"] == "avx2"


def test_scoring_costs_do_not_depend_on_thread_settings(tmp_path, meta_policy):
    """The same cost map with torch, OpenMP and MuJoCo at 1 thread and at 2 (local and in a
    worker process): identical to the last digit."""
    exp = {**TRAIN, "policy": str(meta_policy)}
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(exp))
    two = {**exp, "executor": {"type": "process", "workers": 1, "threads_per_worker": 2}}
    (tmp_path / "two.yaml").write_text(yaml.safe_dump(two))
    maps = []
    for name, file, threads in (("one", path, "1"), ("two", tmp_path / "two.yaml", "2")):
        env = {**os.environ, "OMP_NUM_THREADS": threads, "MKL_NUM_THREADS": threads}
        out = tmp_path / name
        r = run_cli(
            "costmap", file, "--grid", "2x2", "--objectives", "C_v,C_tau", "--out", out, env=env
        )
        assert r.returncode == 0, r.stderr
        maps.append(json.loads((out / "costmap.json").read_text())["costs"])
    assert maps[0] == maps[1]
