"""The outputs the README shows are what the commands print (issue: a stale README).

Each shown block is compared with a fresh run after normalising what depends on the
machine: elapsed times and ETAs, the run folder's path, line wrapping.
"""

import json
import os
import re
import warnings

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


# The README's quickstart block was printed under the default numeric path (kernels pinned
# to AVX2, fp32) on a CPU without AVX-512, with the MuJoCo version the README names. Where
# this machine computes the same way it must be equal to the digit. Elsewhere
# (LEGFORGE_KERNELS=native, a CPU with AVX-512 whose pinned path is expected, not yet
# measured, to agree, another MuJoCo) every line must have the README's form and the answer
# lie within what a different numeric path was measured to move it (up to 0.105 in a scale
# and 4% in a cost: RELIABILITY.md, "Same seed, same answer"), with room to spare: 0.15 and
# 10%.
DESIGN_TOLERANCE = 0.15
COST_TOLERANCE = 0.10


def answer(text: str) -> tuple[list[float], float, float]:
    """The best design, its cost and the nominal design's cost, as the summary prints them."""
    design = re.search(r"best design: (.*?)\n", text).group(1)
    costs = re.search(r"C_v: ([\d.]+) \(nominal design ([\d.]+);", " ".join(text.split()))
    return [float(v) for v in re.findall(r"= ([\d.]+)", design)], *map(float, costs.groups())


def computes_as_the_readme() -> bool:
    import mujoco

    from legforge.numerics import cpu_flags, pin

    printed_under = re.search(r"with MuJoCo (\d+\.\d+\.\d+)", README).group(1)
    pinned = pin()["pinned"] and "avx512f" not in cpu_flags()
    return pinned and mujoco.__version__ == printed_under


def test_readme_quickstart_output_is_what_the_quickstart_prints(tmp_path):
    out = tmp_path / "quickstart"
    wide = {**os.environ, "COLUMNS": "400"}  # no wrapping inside the (long) temporary path
    r = run_cli("run", EXAMPLES / "quickstart.yaml", "--out", out, env=wide, timeout=900)
    assert r.returncode == 0, r.stderr
    _quickstart_sensitivity(out)
    shown = block_after("Its real output")
    got, want = normalise(r.stdout, str(out)), normalise(shown, "/root/legforge-runs/quickstart")
    if got == want:
        return
    stale = "README's quickstart block is stale; paste the new output:\n" + r.stdout
    assert not computes_as_the_readme(), stale
    digits = re.compile(r"\d+(\.\d+)?")
    assert digits.sub("#", got) == digits.sub("#", want), stale  # the same lines, in form
    (design, best, nominal), (design0, best0, nominal0) = answer(r.stdout), answer(shown)
    assert max(abs(a - b) for a, b in zip(design, design0, strict=True)) <= DESIGN_TOLERANCE
    assert abs(best - best0) <= COST_TOLERANCE * best0
    assert abs(nominal - nominal0) <= COST_TOLERANCE * nominal0
    warnings.warn(
        f"the quickstart's digits differ from the README's on this machine (best design "
        f"{design} against {design0}, C_v {best} against {best0}, nominal {nominal} against "
        f"{nominal0}), within the tolerance a different numeric path was measured to cause",
        stacklevel=1,
    )


def _quickstart_sensitivity(run) -> None:
    """The quickstart's answer under two changed assumptions (small: no adaptation, two
    seeds): each reaches the simulation, and the table says what became of the answer."""
    r = run_cli(
        "sensitivity", run, "--no-standard", "--vary", "robot.motor_speed_scale=0.5",
        "--vary", "design.mass_exponent=2", "--updates", "0", "--seeds", "2",
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    rows = json.loads((run / "sensitivity.json").read_text())["assumptions"]
    assert [a["label"] for a in rows][0] == "as run" and len(rows) == 3
    assert len({round(a["best_mean"], 6) for a in rows}) == 3  # every assumption applied
    assert "changed assumptions lose the answer" in " ".join(r.stdout.split())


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
