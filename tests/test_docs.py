"""Documentation that is tested stays true (after datasette's test_docs)."""

import re
from pathlib import Path

from legforge.api import hookspecs
from legforge.api.registry import KINDS

from .conftest import ROOT


def test_every_hook_is_documented_in_readme():
    readme = (ROOT / "README.md").read_text()
    hooks = [name for name in dir(hookspecs) if name.startswith("register_")]
    assert len(hooks) == len(KINDS)  # one hook per plugin kind
    for hook in hooks:
        assert re.search(rf"`{hook}`", readme), f"README does not document hook {hook}"


def test_readme_shows_ci_test_command():
    assert "make test" in (ROOT / ".ci" / "run").read_text()
    assert "make test" in (ROOT / "README.md").read_text()


def test_every_command_in_the_readme_exists():
    from typer.testing import CliRunner

    from legforge import cli

    cli._register()
    readme = (ROOT / "README.md").read_text()
    table = readme.split("## Commands", 1)[1].split("\n\n", 2)[1]
    commands = re.findall(r"^\| `legforge ([a-z-]+)(?: ([a-z\\|]+))?", table, flags=re.M)
    registered = {c.name or c.callback.__name__ for c in cli.app.registered_commands}
    assert {name for name, _ in commands} == registered | {"bench"}  # each one, documented
    runner = CliRunner()
    checked = []
    for name, sub in commands:
        subs = [s for s in sub.split("\\|") if s] if name == "bench" else [""]
        for s in subs:
            args = [name, s, "--help"] if s else [name, "--help"]
            result = runner.invoke(cli.app, args)
            checked.append(args)
            assert result.exit_code == 0, (args, result.output)
    assert ["bench", "optimize", "--help"] in checked


def test_the_experiment_file_reference_is_the_schemas():
    """docs/experiment-files.md is what `legforge schema --markdown` prints: regenerate it
    with that command when a key, default or description changes."""
    from legforge.config.reference import markdown
    from legforge.config.schema import experiment_model

    text = (ROOT / "docs" / "experiment-files.md").read_text()
    assert text == markdown(experiment_model().model_json_schema())


def test_every_document_the_code_cites_is_in_the_repository():
    """A docstring or comment that names a Markdown document names one that is here (the
    files a run writes, such as comparison.md, aside)."""
    written = {"comparison.md", "reproduce.md", "sensitivity.md"}
    cited = {
        m
        for folder in ("core", "plugins")
        for p in (ROOT / folder).rglob("*.py")
        for m in re.findall(r"[A-Za-z0-9_./-]+\.md\b", p.read_text())
    }
    missing = sorted(c for c in cited - written if not (ROOT / c).exists())
    assert not missing, missing


def test_every_test_file_and_test_the_reliability_and_benchmark_pages_name_exists():
    """RELIABILITY.md and BENCHMARKS.md say which tests check what: each test file they
    name is here, and each ``test_...`` function they name is defined in the suite."""
    defined = {
        m for p in (ROOT / "tests").rglob("test_*.py")
        for m in re.findall(r"^def (test_\w+)", p.read_text(), flags=re.M)
    }  # fmt: skip
    for page in ("RELIABILITY.md", "BENCHMARKS.md"):
        text = (ROOT / page).read_text()
        files = set(re.findall(r"tests/[\w/]+\.py", text))
        assert files, page
        missing = sorted(f for f in files if not (ROOT / f).exists())
        assert not missing, (page, missing)
        named = set(re.findall(r"`(test_\w+)`", text)) - {Path(f).stem for f in files}
        assert named <= defined, (page, sorted(named - defined))
