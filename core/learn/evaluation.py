"""``legforge evaluate``: a policy on one design, before and after adaptation, or the
trajectory generator alone (zero actions) under an experiment file."""

from __future__ import annotations

from legforge.api.errors import UserError, given, option
from legforge.config.loader import load_experiment
from legforge.config.overrides import checked_design, override, with_terrain
from legforge.learn.adaptation import Adapter, evaluate_policy
from legforge.learn.policy import design_with, load_policy, simulated
from legforge.learn.ppo import Learner, resolve_device
from legforge.sim.builders import model_factory
from legforge.sim.env import BatchEnv


def _what_walks(policy_name, robot, terrain, adapt, episodes, seconds, generator):
    """The policy (None: the generator alone) and the experiment it walks under, checked."""
    if (policy_name is None) == (generator is None):
        raise UserError(
            f"evaluate: give either {option('policy')} P or {option('generator')} FILE, not both."
        )
    if generator is not None:
        if adapt:
            raise UserError(
                f"{option('adapt')}: the trajectory generator alone ({option('generator')}) "
                "has no policy."
            )
        policy, exp = None, load_experiment(generator)
    else:
        policy = load_policy(policy_name)
        exp = simulated(policy)
    exp = with_terrain(exp, terrain)
    if robot is not None and robot != exp.robot.type:
        raise UserError(
            f"{given('robot', robot)}: policy {policy.path} was trained for robot "
            f"'{exp.robot.type}' "
            f"(its design vector is part of the observation)."
            if policy
            else f"{given('robot', robot)}: {generator} is for robot '{exp.robot.type}'."
        )
    if episodes < 1 or seconds <= 0:
        raise UserError(
            f"{given('episodes', episodes)}, {given('seconds', seconds)}: give at least 1 "
            "episode and a positive length."
        )
    return policy, exp


def evaluate_command(
    policy_name, robot, design: dict, terrain, adapt, episodes, seconds, seed, generator=None,
    where: str = "design_values",
) -> dict:  # fmt: skip
    """``legforge evaluate``: ``design`` ``{name: value}`` (the others nominal; ``where``
    names it in errors)."""
    policy, exp = _what_walks(policy_name, robot, terrain, adapt, episodes, seconds, generator)
    factory = model_factory(exp)
    design = design_with(factory.dims, checked_design(design, factory.dims, exp.robot.type, where))
    device = resolve_device(exp.training.device)
    commands = exp.evaluation.commands
    env = BatchEnv(
        factory,
        episodes,
        commands=commands,
        seed=seed,
        episode_s=seconds,
        backend=exp.backend,
        environment=exp.environment,
    )
    learner = Learner(env, exp.training, steps=1, device=device)
    if policy is None:
        learner.zero_actions()
    else:
        learner.load(policy.weights, optimizer=False)
    max_steps = env.max_episode_length
    result = {
        "policy": policy.path if policy else f"zero actions under {generator}",
        "robot": exp.robot.type,
        "terrain": exp.terrain.type,
        "design": dict(zip([d.name for d in factory.dims], design.tolist(), strict=True)),
        **evaluate_policy(learner, env, design, max_steps=max_steps, seed=seed),
    }
    if adapt > 0:
        result["adapted"] = _adapted(exp, factory, policy, learner, env, design, adapt, seed)
    return result


def _adapted(exp, factory, policy, learner, env, design, adapt: int, seed: int) -> dict:
    """The policy after ``adapt`` adaptation updates at ``design``, scored as before them."""
    adaptation = override(exp, {"adaptation": {"updates": adapt}}, ("adapt", adapt)).adaptation
    device = resolve_device(exp.training.device)
    adapter = Adapter(
        factory,
        exp.training,
        adaptation,
        exp.evaluation.commands,
        seed=seed,
        device=device,
        environment=exp.environment,
        backend=exp.backend,
    )
    adapted, stats = adapter.adapt(policy.weights, design, algorithm=policy.algorithm)
    learner.load(adapted, optimizer=False)
    return {
        **evaluate_policy(learner, env, design, max_steps=env.max_episode_length, seed=seed),
        "updates": adapt,
        "adaptation_reward": [s.mean_reward for s in stats],
    }
