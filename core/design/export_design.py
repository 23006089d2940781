"""``legforge export-design``: a run's optimised (or nominal) robot as a standalone model file.

The design's spec (the robot edited by each design parameter, before legforge adds its
ground and sensors) written as MJCF by ``MjSpec.to_xml``, its meshes referenced where the
robot's file has them, the design's values in a comment at the top. A user carries it to
CAD or to another simulator; ``legforge describe FILE.yaml --set ...`` shows the same
masses and lengths.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from legforge.api.errors import UserError, given
from legforge.api.registry import get_registry
from legforge.config.schema import experiment_model
from legforge.runs.atomic import atomic_write_bytes
from legforge.runs.folder import RunFolder
from legforge.sim.builders import design_dims

DESIGNS = ("best", "nominal")


def run_design(run_dir: Path, which: str = "best"):
    """The experiment of run folder ``run_dir`` and its ``which`` design ``{name: value}``."""
    if which not in DESIGNS:
        raise UserError(f"{given('design', which)}: give one of {', '.join(DESIGNS)}.")
    folder = RunFolder(run_dir)
    config = folder.path / "config.yaml"
    summary = folder.read_json("summary.json", derived=True)
    if not config.exists() or summary is None or f"{which}_design" not in summary:
        raise UserError(
            f"export-design {folder.path}: no finished optimisation there (config.yaml and "
            "summary.json with a best design); give the folder of a `legforge optimize` or "
            "`legforge run` that finished, or resume it first."
        )
    exp = experiment_model().model_validate(yaml.safe_load(config.read_text()))
    return exp, dict(summary[f"{which}_design"])


def export_design(run_dir: Path, out: Path, which: str = "best") -> dict:
    """Write the run's ``which`` design to ``out`` (MJCF); returns ``{name: value}``."""
    exp, values = run_design(run_dir, which)
    registry = get_registry()
    robot = registry.create("robots", exp.robot)
    dims = design_dims(exp, registry)
    design = np.array([values[d.name] for d in dims], float)
    spec = robot.build_spec()
    for dim, value in zip(dims, design, strict=True):
        dim.param.apply(spec, robot, float(value))
    source = getattr(robot, "path", None)  # a robot read from a file: its meshes stay there
    if source is not None:
        spec.meshdir = str((Path(source).parent / (spec.meshdir or "")).resolve())
    spec.compile()
    text = ", ".join(f"{k} = {v:.6g}" for k, v in values.items())
    header = (
        f"<!-- legforge export-design: the {which} design of {Path(run_dir).resolve()}\n"
        f"     robot {exp.robot.type}: {text} -->\n"
    )
    xml = spec.to_xml()
    data = (header + xml).encode()
    atomic_write_bytes(Path(out), lambda f: f.write(data))
    return values
