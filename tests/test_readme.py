"""The outputs the README shows are what the commands print (issue: a stale README).

Each shown block is compared with a fresh run after normalising what depends on the
machine: elapsed times and ETAs, the run folder's path, line wrapping.
"""

import os
import re

from .conftest import EXAMPLES, ROOT, VALID, run_cli

README = (ROOT / "README.md").read_text()


def block_after(marker: str) -> str:
    """The first fenced block after ``marker`` in the README."""
    rest = README[README.index(marker) :]
    start = rest.index("```\n") + 4
    return rest[start : rest.index("```", start)]


def normalise(text: str, run_dir: str = "") -> str:
    if run_dir:
        text = text.replace(run_dir, "RUN")
    text = re.sub(r"elapsed \d+:\d\d:\d\d, ETA \d+:\d\d:\d\d", "elapsed, ETA", text)
    return " ".join(text.split())


def test_readme_quickstart_output_is_what_the_quickstart_prints(tmp_path):
    out = tmp_path / "quickstart"
    wide = {**os.environ, "COLUMNS": "400"}  # no wrapping inside the (long) temporary path
    r = run_cli("run", EXAMPLES / "quickstart.yaml", "--out", out, env=wide, timeout=900)
    assert r.returncode == 0, r.stderr
    shown = block_after("Its real output")
    assert normalise(r.stdout, str(out)) == normalise(shown, "/root/legforge-runs/quickstart"), (
        "README's quickstart block is stale; paste the new output:\n" + r.stdout
    )


def test_readme_validate_error_is_what_validate_prints(tmp_path):
    (tmp_path / "bad.yaml").write_text(VALID.replace("type: hills", "type: hils"))
    r = run_cli("validate", "bad.yaml", cwd=tmp_path)
    assert r.returncode == 2
    shown = block_after("An invalid file gives").removeprefix("$ legforge validate bad.yaml\n")
    assert normalise(r.stderr) == normalise(shown)


def test_readme_describe_lines_are_what_describe_prints():
    r = run_cli("describe", "custom_quadruped", "--set", "thigh_length_scale=1.2")
    assert r.returncode == 0, r.stderr
    shown = block_after("A design as built").splitlines()[1:]  # past the command
    assert normalise("\n".join(shown)) in normalise(r.stdout)
