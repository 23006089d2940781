"""``legforge evaluate``: a policy on one design, before and after adaptation."""

from __future__ import annotations

from legforge.api.errors import UserError
from legforge.config.overrides import override, parse_sets, with_terrain
from legforge.learn.adaptation import Adapter, evaluate_policy
from legforge.learn.policy import design_with, load_policy
from legforge.learn.ppo import Learner, resolve_device
from legforge.sim.builders import model_factory
from legforge.sim.env import BatchEnv


def evaluate_command(policy_name, robot, sets, terrain, adapt, episodes, seconds, seed) -> dict:
    policy = load_policy(policy_name)
    exp = with_terrain(policy.experiment, terrain)
    if robot is not None and robot != exp.robot.type:
        raise UserError(
            f"--robot {robot}: policy {policy.path} was trained for robot '{exp.robot.type}' "
            f"(its design vector is part of the observation)."
        )
    if episodes < 1 or seconds <= 0:
        raise UserError("--episodes must be at least 1 and --seconds positive.")
    factory = model_factory(exp)
    design = design_with(factory.dims, parse_sets(sets, factory.dims, exp.robot.type))
    device = resolve_device(exp.training.device)
    commands = exp.evaluation.commands
    env = BatchEnv(
        factory,
        episodes,
        commands=commands,
        seed=seed,
        episode_s=seconds,
        environment=exp.environment,
    )
    learner = Learner(env, exp.training, steps=1, device=device)
    learner.load(policy.weights, optimizer=False)
    max_steps = env.max_episode_length
    result = {
        "policy": policy.path,
        "robot": exp.robot.type,
        "terrain": exp.terrain.type,
        "design": dict(zip([d.name for d in factory.dims], design.tolist(), strict=True)),
        **evaluate_policy(learner, env, design, max_steps=max_steps, seed=seed),
    }
    if adapt > 0:
        adapted_exp = override(exp, {"adaptation": {"updates": adapt}}, f"--adapt {adapt}")
        adaptation = adapted_exp.adaptation
        adapter = Adapter(
            factory,
            exp.training,
            adaptation,
            commands,
            seed=seed,
            device=device,
            environment=exp.environment,
        )
        adapted, stats = adapter.adapt(policy.weights, design)
        learner.load(adapted, optimizer=False)
        result["adapted"] = {
            **evaluate_policy(learner, env, design, max_steps=max_steps, seed=seed),
            "updates": adapt,
            "adaptation_reward": [s.mean_reward for s in stats],
        }
    return result
