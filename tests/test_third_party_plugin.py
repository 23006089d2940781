"""A separate plugin package, pip-installed for real, extends legforge."""

import json
import subprocess
import sys
import textwrap

import pytest

from .conftest import VALID, run_cli

PYPROJECT = """\
[build-system]
requires = ["setuptools>=68"]
build-backend = "setuptools.build_meta"

[project]
name = "legforge-footscale"
version = "0.0.1"

[project.entry-points.legforge]
footscale = "legforge_footscale"
"""

MODULE = '''\
"""A third-party design parameter: the foot sphere radius."""

from legforge import hookimpl
from legforge.api import DesignParameter

LEGS = ("LF", "RF", "LH", "RH")


class FootRadiusScale(DesignParameter):
    """Foot sphere radius times this scale."""

    name = "foot_radius_scale"

    def apply(self, spec, robot, value):
        for leg in LEGS:
            geom = spec.geom(f"{leg}_foot")
            geom.size = [geom.size[0] * value, 0, 0]


@hookimpl
def register_design_parameters(register):
    register(FootRadiusScale)
'''


def pip(*args):
    return subprocess.run(
        [sys.executable, "-m", "pip", *args], capture_output=True, text=True, timeout=600
    )


@pytest.fixture
def installed_plugin(tmp_path):
    pkg = tmp_path / "legforge-footscale"
    pkg.mkdir()
    (pkg / "pyproject.toml").write_text(PYPROJECT)
    (pkg / "legforge_footscale.py").write_text(MODULE)
    result = pip("install", "--no-deps", "--no-build-isolation", "--quiet", str(pkg))
    assert result.returncode == 0, result.stderr
    yield
    result = pip("uninstall", "--yes", "--quiet", "legforge-footscale")
    assert result.returncode == 0, result.stderr


def test_pip_installed_plugin_is_listed_and_validates(installed_plugin, write_yaml):
    listing = json.loads(run_cli("plugins", "--json").stdout)
    rows = {row["name"]: row for row in listing["design_parameters"]}
    assert rows["foot_radius_scale"]["distribution"] == "legforge-footscale"
    assert rows["foot_radius_scale"]["description"] == "Foot sphere radius times this scale."

    text = VALID.replace(
        "    - type: shank_length_scale\n",
        "    - type: shank_length_scale\n"
        "    - {type: foot_radius_scale, low: 0.5, high: 2.0, nominal: 1.0}\n",
    )
    result = run_cli("validate", write_yaml(text))
    assert result.returncode == 0, result.stderr
    assert "foot_radius_scale [0.5, 2]" in result.stdout

    # the robot declares no default for it, so bounds are required
    bare = VALID.replace("    - type: shank_length_scale\n", "    - type: foot_radius_scale\n")
    result = run_cli("validate", write_yaml(bare, "bare.yaml"))
    assert result.returncode == 2 and "set low, high and nominal" in result.stderr

    check = textwrap.dedent("""
        from legforge_footscale import FootRadiusScale
        from legforge.testing import check_plugin
        check_plugin(FootRadiusScale)
        print("contract ok")
    """)
    result = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True)
    assert result.returncode == 0 and "contract ok" in result.stdout, result.stderr


def test_plugin_is_gone_after_uninstall():
    listing = json.loads(run_cli("plugins", "--json").stdout)
    assert "foot_radius_scale" not in {row["name"] for row in listing["design_parameters"]}
