"""Property tests of the experiment loader: any mutation of a valid file gives either a
valid Experiment or the clear error (ExperimentError naming the file), never a traceback."""

import copy
import os
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from legforge.api.errors import ExperimentError
from legforge.config.loader import load_experiment
from legforge.config.schema import ExperimentBase

from ..conftest import EXAMPLES, ROOT

SOURCES = [
    EXAMPLES / "quickstart.yaml",
    EXAMPLES / "train_reptile_2d.yaml",
    ROOT / "paper" / "experiments" / "4d_C_v_hills_mid.yaml",
]
PARSED = [yaml.safe_load(p.read_text()) for p in SOURCES]
TEXTS = [p.read_text() for p in SOURCES]

SETTINGS = settings(
    max_examples=int(os.environ.get("LEGFORGE_HYPOTHESIS_EXAMPLES", 150)),
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(["flat", "hills", "cmaes", "C_v", "local", "ray", "1e400", "-.inf", "~"]),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=8), inner, max_size=3)
    ),
    max_leaves=6,
)


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


def _mutate(data, path, action, value):
    data = copy.deepcopy(data)
    if not path:
        return value if action == "replace" else data
    parent = data
    for part in path[:-1]:
        parent = parent[part]
    key = path[-1]
    if action == "replace":
        parent[key] = value
    elif action == "delete":
        del parent[key]
    elif action == "add" and isinstance(parent, dict):
        parent[f"{key}_extra"] = value
    elif action == "add":
        parent.append(value)
    return data


def _check(path: Path):
    try:
        exp = load_experiment(path)
    except ExperimentError as exc:
        message = str(exc)
        assert message.startswith(str(path)), message
        assert "Traceback" not in message and len(message.splitlines()) <= 12, message
    else:
        assert isinstance(exp, ExperimentBase)


@SETTINGS
@given(data=st.data())
def test_structural_mutations_validate_or_fail_clearly(data, tmp_path):
    source = data.draw(st.sampled_from(range(len(PARSED))))
    tree = PARSED[source]
    where = data.draw(st.sampled_from(list(_paths(tree))))
    action = data.draw(st.sampled_from(["replace", "delete", "add"]))
    value = data.draw(values)
    path = tmp_path / "mutated.yaml"
    path.write_text(yaml.safe_dump(_mutate(tree, where, action, value), allow_unicode=True))
    _check(path)


@SETTINGS
@given(data=st.data())
def test_text_mutations_validate_or_fail_clearly(data, tmp_path):
    text = TEXTS[data.draw(st.sampled_from(range(len(TEXTS))))]
    for _ in range(data.draw(st.integers(1, 4))):
        at = data.draw(st.integers(0, len(text)))
        cut = data.draw(st.integers(0, 8))
        insert = data.draw(st.text(alphabet=" \t\n:-[]{}#&*!|>'\"%@`,?0123456789abc", max_size=6))
        text = text[:at] + insert + text[at + cut :]
    path = tmp_path / "mutated.yaml"
    path.write_text(text)
    _check(path)


@pytest.mark.parametrize("raw", [b"\xff\xfe\x00bad", b"robot: !!python/object:os.system x\n"])
def test_binary_and_unsafe_yaml_fail_clearly(raw, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_bytes(raw)
    with pytest.raises(ExperimentError, match=str(path)):
        load_experiment(path)
