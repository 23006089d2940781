import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def run_cli(*args, env=None, cwd=None):
    """Run the real ``legforge`` command line in a subprocess."""
    return subprocess.run(
        [sys.executable, "-m", "legforge.cli", *map(str, args)],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
        timeout=300,
    )


@pytest.fixture
def write_yaml(tmp_path):
    def write(text, name="exp.yaml"):
        path = tmp_path / name
        path.write_text(text)
        return path

    return write


VALID = """\
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: hills, preset: mid}
objective: {type: C_tau}
optimizer: {type: cmaes, generations: 2, population: 4}
seed: 3
"""
