"""The architecture as contracts (pyproject's [tool.importlinter]), and function sizes."""

import ast
import shutil
import subprocess
import sys
from pathlib import Path

from .conftest import ROOT

LINT = Path(sys.executable).parent / "lint-imports"


def _tree(tmp_path) -> Path:
    """The import package as it installs (plugins/ inside legforge/), for the import graph:
    the editable install maps legforge.plugins from another folder, which the graph builder
    cannot walk."""
    tree = tmp_path / "tree"
    shutil.copytree(ROOT / "core", tree / "legforge", ignore=shutil.ignore_patterns("*.pt"))
    shutil.copytree(ROOT / "plugins", tree / "legforge" / "plugins")
    return tree


def _lint(tree: Path, tmp_path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(LINT), str(ROOT / "pyproject.toml"), "--no-cache"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env={"PYTHONPATH": str(tree), "PATH": "/usr/bin:/bin"},
        timeout=120,
    )


def test_the_layering_contracts_hold(tmp_path):
    r = _lint(_tree(tmp_path), tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "6 kept, 0 broken" in r.stdout


def test_the_contracts_catch_a_plugin_import_a_layer_upwards_internals_and_rsl_rl(
    tmp_path,
):
    """And a command that reaches past the Python API into the core."""
    tree = _tree(tmp_path)
    env = tree / "legforge" / "sim" / "env.py"
    env.write_text(env.read_text() + "\nimport legforge.plugins.robots, rsl_rl.env  # noqa\n")
    factory = tree / "legforge" / "api" / "registry.py"
    factory.write_text(factory.read_text() + "\nimport legforge.learn.ppo  # noqa\n")
    terrain = tree / "legforge" / "plugins" / "terrains" / "__init__.py"
    terrain.write_text(terrain.read_text() + "\nimport legforge.learn.rollout  # noqa\n")
    command = tree / "legforge" / "cli" / "design.py"
    command.write_text(command.read_text() + "\nimport legforge.design.report  # noqa\n")
    r = _lint(tree, tmp_path)
    assert r.returncode != 0
    assert "1 kept, 5 broken" in r.stdout, r.stdout
    assert "legforge.cli.design -> legforge.design.report" in r.stdout, r.stdout
    assert "legforge.sim.env -> rsl_rl" in r.stdout, r.stdout
    assert "legforge.plugins.terrains -> legforge.learn.rollout" in r.stdout, r.stdout


def test_no_function_over_60_lines():
    """With ruff's complexity limits (pyproject.toml): a function reads on one screen."""
    long = {
        f"{p.relative_to(ROOT)}:{node.lineno} {node.name}": n
        for folder in ("core", "plugins")
        for p in (ROOT / folder).rglob("*.py")
        for node in ast.walk(ast.parse(p.read_text()))
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
        and (n := node.end_lineno - node.lineno + 1) > 60
    }
    assert not long, long
