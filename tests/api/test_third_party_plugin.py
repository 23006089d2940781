"""A separate plugin package, pip-installed for real, extends legforge.

The packages are installed into an environment of their own that sees this one's
packages (legforge included), so that the tests running beside these, in this process or
another, see only the plugins of this checkout."""

import json
import subprocess
import sys
import sysconfig
import textwrap
from pathlib import Path

import pytest

from ..conftest import VALID, run_cli


def run(python, *args):
    return run_cli(*args, python=python)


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


@pytest.fixture(scope="module")
def python(tmp_path_factory) -> Path:
    """The interpreter of a fresh environment that sees this one's packages."""
    root = tmp_path_factory.mktemp("plugin-env")
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(root)], check=True)
    exe = root / "bin" / "python"
    where = "import sysconfig; print(sysconfig.get_paths()['purelib'])"
    site = subprocess.run([exe, "-c", where], capture_output=True, text=True, check=True)
    ours = sysconfig.get_paths()["purelib"]  # its .pth files (an editable legforge) run too
    line = f"import site; site.addsitedir({ours!r})\n"
    (Path(site.stdout.strip()) / "zz-legforge-tests.pth").write_text(line)
    return exe


def pip(python, *args):
    return subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), *args],
        capture_output=True,
        text=True,
        timeout=600,
    )


def install(python, tmp_path, dist: str, module: str, source: str):
    pkg = tmp_path / dist
    pkg.mkdir()
    pyproject = PYPROJECT.replace("legforge-footscale", dist).replace("legforge_footscale", module)
    (pkg / "pyproject.toml").write_text(pyproject.replace("footscale = ", f"{module} = "))
    (pkg / f"{module}.py").write_text(source)
    result = pip(python, "install", "--no-deps", "--no-build-isolation", "--quiet", str(pkg))
    assert result.returncode == 0, result.stderr


def uninstall(python, dist: str):
    result = pip(python, "uninstall", "--yes", "--quiet", dist)
    assert result.returncode == 0, result.stderr


@pytest.fixture
def installed_plugin(python, tmp_path):
    install(python, tmp_path, "legforge-footscale", "legforge_footscale", MODULE)
    yield
    uninstall(python, "legforge-footscale")


TRAINER = '''\
"""A third-party training algorithm, written against legforge.api alone: plain PPO,
several updates per iteration, and a context adaptation (CAVIA-style)."""

from pydantic import Field

from legforge import hookimpl
from legforge.api import AdaptationContext, PluginConfig, Stats, TrainingAlgorithm


class RepeatedConfig(PluginConfig):
    repeats: int = Field(2, ge=1, description="PPO iterations per training iteration.")


class RepeatedPPO(TrainingAlgorithm):
    """PPO on the nominal design, several rollouts and updates per iteration."""

    name = "repeated_ppo"
    Config = RepeatedConfig

    def iteration(self, run):
        total = Stats()
        for _ in range(self.config.repeats):
            total.add(run.learner.iteration())
        return total.mean_over(self.config.repeats)

    def adapt(self, ctx: AdaptationContext):
        """Only the context (the first layer's bias) and the action std move, in one
        update whatever the experiment asks."""
        for learner in ctx.learners:
            learner.train_only("bias")
        return ctx.ppo(updates=1)


@hookimpl
def register_trainers(register):
    register(RepeatedPPO)
'''


@pytest.fixture
def installed_trainer(python, tmp_path):
    install(python, tmp_path, "legforge-repeated", "legforge_repeated", TRAINER)
    yield
    uninstall(python, "legforge-repeated")


def test_pip_installed_training_algorithm_trains(installed_trainer, python, write_yaml, tmp_path):
    listing = json.loads(run(python, "plugins", "--json").stdout)
    rows = {row["name"]: row for row in listing["trainers"]}
    assert rows["repeated_ppo"]["distribution"] == "legforge-repeated"
    assert {"specialised", "naive", "fomaml"} <= set(rows)
    tiny = (
        "training: {type: repeated_ppo, repeats: 3, iterations: 1, num_envs: 8, "
        "steps_per_env: 4, num_mini_batches: 1, num_learning_epochs: 1, hidden_dims: [8]}\n"
    )
    path = write_yaml(
        VALID.replace("terrain: {type: hills, preset: mid}", "terrain: {type: flat}") + tiny
    )
    result = run(python, "train", path, "--out", tmp_path / "run")
    assert result.returncode == 0, result.stderr
    row = json.loads((tmp_path / "run" / "train.jsonl").read_text())
    assert row["iteration"] == 1 and row["samples"] == 3 * 8 * 4  # three rollouts of 8 x 4
    bad = write_yaml(VALID + "training: {type: repeated_ppo, repeats: 0}\n", "bad.yaml")
    result = run(python, "validate", bad)
    assert result.returncode == 2 and "training.repeats" in result.stderr
    check = textwrap.dedent("""
        from legforge_repeated import RepeatedPPO
        from legforge.testing import check_plugin
        check_plugin(RepeatedPPO)
        print("contract ok")
    """)
    result = subprocess.run([python, "-c", check], capture_output=True, text=True)
    assert result.returncode == 0 and "contract ok" in result.stdout, result.stderr
    # its policy is adapted its own way wherever legforge adapts one: one update of the
    # context, though three were asked for
    adapt = textwrap.dedent(f"""
        import json, torch, legforge
        from legforge.learn.checkpoints import load_checkpoint
        before = load_checkpoint({str(tmp_path / "run")!r})["actor"]
        after = legforge.adapt({str(tmp_path / "run")!r}, updates=3)
        moved = sorted(k for k, v in after["actor"].items() if not torch.equal(v, before[k]))
        print(json.dumps({{"moved": moved, "updates": len(after["adaptation_reward"])}}))
    """)
    result = subprocess.run([python, "-c", adapt], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    adapted = json.loads(result.stdout.splitlines()[-1])
    assert adapted["updates"] == 1
    assert set(adapted["moved"]) == {"mlp.0.bias", "distribution.std_param"}, adapted
    result = run(
        python,
        "evaluate", "--policy", tmp_path / "run", "--adapt", "3", "--episodes", "2",
        "--seconds", "0.2", "--json",
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert len(json.loads(result.stdout)["adapted"]["adaptation_reward"]) == 1


def test_pip_installed_plugin_is_listed_and_validates(installed_plugin, python, write_yaml):
    listing = json.loads(run(python, "plugins", "--json").stdout)
    rows = {row["name"]: row for row in listing["design_parameters"]}
    assert rows["foot_radius_scale"]["distribution"] == "legforge-footscale"
    assert rows["foot_radius_scale"]["description"] == "Foot sphere radius times this scale."

    text = VALID.replace(
        "    - type: shank_length_scale\n",
        "    - type: shank_length_scale\n"
        "    - {type: foot_radius_scale, low: 0.5, high: 2.0, nominal: 1.0}\n",
    )
    result = run(python, "validate", write_yaml(text))
    assert result.returncode == 0, result.stderr
    assert "foot_radius_scale [0.5, 2]" in result.stdout

    # the robot declares no default for it, so bounds are required
    bare = VALID.replace("    - type: shank_length_scale\n", "    - type: foot_radius_scale\n")
    result = run(python, "validate", write_yaml(bare, "bare.yaml"))
    assert result.returncode == 2 and "set low, high and nominal" in result.stderr

    check = textwrap.dedent("""
        from legforge_footscale import FootRadiusScale
        from legforge.testing import check_plugin
        check_plugin(FootRadiusScale)
        print("contract ok")
    """)
    result = subprocess.run([python, "-c", check], capture_output=True, text=True)
    assert result.returncode == 0 and "contract ok" in result.stdout, result.stderr


def test_plugin_is_gone_after_uninstall(python):
    listing = json.loads(run(python, "plugins", "--json").stdout)
    assert "foot_radius_scale" not in {row["name"] for row in listing["design_parameters"]}
