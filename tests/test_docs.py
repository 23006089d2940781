"""Documentation that is tested stays true (after datasette's test_docs)."""

import re

from legforge import hookspecs

from .conftest import ROOT


def test_every_hook_is_documented_in_readme():
    readme = (ROOT / "README.md").read_text()
    hooks = [name for name in dir(hookspecs) if name.startswith("register_")]
    assert len(hooks) == 6
    for hook in hooks:
        assert re.search(rf"`{hook}`", readme), f"README does not document hook {hook}"


def test_readme_shows_ci_test_command():
    assert "make test" in (ROOT / ".ci" / "run").read_text()
    assert "make test" in (ROOT / "README.md").read_text()
