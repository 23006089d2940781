"""Physics backends: every installed one steps as plain MuJoCo does, the environment runs on
any of them through the protocol alone, and an experiment picks one by name."""

from pathlib import Path

import mujoco
import numpy as np
import pytest
import torch
import yaml

from legforge.api import Drive
from legforge.api.errors import ExperimentError
from legforge.api.registry import get_registry
from legforge.config.loader import validate_experiment
from legforge.config.schema import experiment_model
from legforge.sim.backend import make_backend
from legforge.testing import check_plugin

from ..conftest import VALID
from .test_sim import make_env


@pytest.mark.parametrize("name", sorted(get_registry().kinds["backends"]))
def test_every_installed_backend_steps_as_mujoco_does(name):
    check_plugin(get_registry().get("backends", name).cls)


def test_a_backend_that_does_not_step_as_mujoco_is_refused():
    serial = get_registry().get("backends", "mujoco_serial").cls

    class Twice(serial):
        """Steps twice per call."""

        name = "twice"

        def step(self):
            super().step()
            return super().step()

    with pytest.raises(AssertionError) as info:
        check_plugin(Twice)
    assert "differs from mujoco.mj_step" in str(info.value)


def test_a_backend_whose_drive_law_differs_is_refused():
    """A backend that runs its own control step (as a GPU kernel would) must follow the
    Drive law: one that ignores the speed envelope is caught."""
    serial = get_registry().get("backends", "mujoco_serial").cls

    class Unlimited(serial):
        """PD without the motor envelope."""

        name = "unlimited"

        def control(self, q_des, drive, substeps, log=None):
            loose = Drive(
                drive.kp, drive.kd, drive.limits * [[1e3], [1e3], [1e3]], drive.q, drive.qd
            )
            return super().control(q_des, loose, substeps, log)

    with pytest.raises(AssertionError) as info:
        check_plugin(Unlimited)
    assert "Drive law" in str(info.value)


def test_the_environment_gives_the_same_episodes_on_either_backend():
    """Observations, rewards and resets read the backend's arrays only: the reference
    backend reproduces the default one to the bit, falls and redraws included."""
    runs = {}
    for name in ("mujoco_batch", "mujoco_serial"):
        env = make_env(num_envs=4, seed=3, terrain="hills", backend={"type": name})
        torch.manual_seed(0)
        rewards, dones = [], []
        for _ in range(60):
            _, r, d, _ = env.step(torch.randn(4, env.num_actions))
            rewards.append(r.clone())
            dones.append(d.clone())
        runs[name] = (torch.stack(rewards), torch.stack(dones), env.qpos.copy(), env.state_dict())
    (r1, d1, q1, s1), (r2, d2, q2, s2) = runs.values()
    assert torch.equal(r1, r2) and torch.equal(d1, d2) and np.array_equal(q1, q2)
    assert d1.any()  # random actions end some episodes: resets were compared too
    assert torch.equal(s1["physics"], s2["physics"])  # a checkpoint moves between them


@pytest.mark.parametrize("name", ["mujoco_batch", "mujoco_serial"])
def test_an_environment_put_back_from_its_state_goes_on_as_it_did(name):
    """``load_state_dict(state_dict())`` restores what the next steps read (feet positions
    and contact sensors included, which lag the physics state by one step): on hills, under
    the ground-following generator, the same actions give the same episodes to the bit."""
    from legforge.config.environment import EnvironmentConfig

    env = make_env(num_envs=4, seed=3, terrain="hills", backend={"type": name})
    env.environment = EnvironmentConfig(preset="stride", follow_ground=True)
    torch.manual_seed(0)
    for _ in range(15):
        env.step(torch.randn(4, env.num_actions))
    saved, actions = env.state_dict(), torch.randn(20, 4, env.num_actions)

    def episodes():
        out = [env.get_observations()["policy"].clone()]
        for a in actions:
            obs, r, d, _ = env.step(a)
            out += [obs["policy"].clone(), r.clone(), d.clone()]
        return out

    first = episodes()
    env.load_state_dict(saved)
    for a, b in zip(first, episodes(), strict=True):
        assert torch.equal(a, b)


def test_an_experiment_names_its_backend():
    exp = experiment_model().model_validate({**_valid(), "backend": {"type": "mujoco_serial"}})
    model = mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")
    assert make_backend(exp.backend, model, 2).name == "mujoco_serial"
    assert experiment_model().model_validate(_valid()).backend.type == "mujoco_batch"
    with pytest.raises(ExperimentError) as info:
        validate_experiment({**_valid(), "backend": {"type": "warp"}}, Path("bad.yaml"))
    assert "backend" in str(info.value) and "mujoco_batch" in str(info.value)


def _valid() -> dict:
    return yaml.safe_load(VALID)
