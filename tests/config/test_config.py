import json

import pytest

from legforge.api.errors import ExperimentError
from legforge.config.loader import load_experiment

from ..conftest import VALID, example_files, run_cli


def test_valid_file_resolves_design_defaults(write_yaml):
    exp = load_experiment(write_yaml(VALID))
    assert [d.name for d in exp.robot.design] == ["thigh_length_scale", "shank_length_scale"]
    thigh = exp.robot.design[0]
    assert (thigh.low, thigh.nominal, thigh.high) == (0.6, 1.0, 1.4)
    assert exp.terrain.type == "hills" and exp.terrain.preset == "mid"
    assert exp.optimizer.population == 4 and exp.executor.type == "local"
    assert exp.training.gamma == 0.993 and exp.adaptation.updates == 5


def test_validate_prints_one_line_summary(write_yaml):
    result = run_cli("validate", write_yaml(VALID))
    assert result.returncode == 0, result.stderr
    assert len(result.stdout.strip().splitlines()) == 1
    assert "valid" in result.stdout and "custom_quadruped" in result.stdout


@pytest.mark.parametrize("path", example_files())
def test_examples_validate(path):
    load_experiment(path)


BAD = {
    "unknown plugin": (
        VALID.replace("type: hills", "type: hils"),
        ["line 6", "terrain.type", "unknown terrain 'hils'", "Did you mean 'hills'", "flat"],
    ),
    "unknown key": (
        VALID.replace("seed: 3", "seed: 3\ntraining: {iteratons: 3}"),
        ["line 10", "training.iteratons", "Did you mean 'iterations'"],
    ),
    "unknown plugin option": (
        VALID.replace("preset: mid", "preset: mid, amplitud_m: 1"),
        ["line 6", "terrain.amplitud_m", "Did you mean 'amplitude_m'"],
    ),
    "wrong type": (
        VALID.replace("population: 4", "population: many"),
        ["line 8", "optimizer.population", "valid integer", "'many'"],
    ),
    "nominal out of bounds": (
        VALID.replace("- type: shank_length_scale", "- {type: shank_length_scale, nominal: 2}"),
        ["line 5", "robot.design.1", "outside the bounds [0.6, 1.4]"],
    ),
    "malformed YAML": ("robot: {type: custom_quadruped\nterrain: [\n", ["line 2", "malformed"]),
    "not a mapping": ("- 1\n- 2\n", ["mapping of sections"]),
    "duplicate key": (VALID + "seed: 4\n", ["line 10", "'seed' appears twice"]),
    "missing section": (VALID.replace("objective: {type: C_tau}\n", ""), ["objective", "missing"]),
    "a physics step that does not divide the control step": (
        VALID.replace("type: custom_quadruped", "type: custom_quadruped\n  physics_step_s: 0.003"),
        ["line 3", "robot.physics_step_s", "does not divide the 0.02 s control step", "0.001"],
    ),
    "a preset that is not a name": (  # once a TypeError from the preset lookup
        VALID + "environment: {preset: []}\n",
        ["line 10", "environment.preset", "'paper', 'sharp' or 'stride'"],
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_invalid_files_give_clear_errors(case, write_yaml):
    text, expected = BAD[case]
    path = write_yaml(text)
    with pytest.raises(ExperimentError) as info:
        load_experiment(path)
    msg = str(info.value)
    assert str(path) in msg
    for part in expected:
        assert part in msg, (part, msg)


@pytest.mark.parametrize("case", ["unknown plugin", "malformed YAML"])
def test_cli_exit_code_2_without_traceback(case, write_yaml):
    result = run_cli("validate", write_yaml(BAD[case][0]))
    assert result.returncode == 2
    assert "Traceback" not in result.stderr + result.stdout
    assert "error:" in result.stderr
    assert len(result.stderr.strip().splitlines()) <= 6


def test_missing_file(tmp_path):
    result = run_cli("validate", tmp_path / "nope.yaml")
    assert result.returncode == 2
    assert "no such file" in result.stderr and "Traceback" not in result.stderr


def test_schema_includes_every_plugin_config():
    result = run_cli("schema")
    assert result.returncode == 0, result.stderr
    schema = json.loads(result.stdout)
    text = json.dumps(schema)
    for option in ("amplitude_m", "step_width_m", "sigma", "min_speed_mps", "points"):
        assert option in text
    assert set(schema["properties"]) >= {
        "robot",
        "terrain",
        "objective",
        "optimizer",
        "training",
        "adaptation",
        "evaluation",
        "executor",
        "seed",
        "output",
    }
    assert "thigh_length_scale" in text
