"""Policy cards: what a shipped policy is for, how it was made and how well it does.

Each shipped policy ``core/policies/NAME.pt`` carries a card ``NAME.yaml`` (the Hugging
Face model-card convention). The card holds what the checkpoint cannot: its role, the
lineage of experiment files and commands that made it from scratch, and its measured
figures with the command beside each. The rest (robot, design ranges, terrains,
algorithm, environment, network, samples) is read from the checkpoint itself, so the two
cannot disagree. ``legforge policies`` lists them, MODELS.md's table is generated from
them, and an experiment without ``policy:`` takes the meta-policy whose card fits it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from legforge.api.errors import UserError
from legforge.learn.checkpoints import SHIPPED_DIR, load_checkpoint


class Card(BaseModel):
    model_config = ConfigDict(extra="forbid")

    role: Literal["meta", "naive", "specialised"] = Field(
        description="meta: scores designs (adapted per candidate); naive: its twin at equal "
        "samples for legforge compare; specialised: one design's own controller."
    )
    summary: str = Field(description="What the policy is for, in a sentence.")
    twin: str | None = Field(None, description="A meta-policy's naive twin at equal samples.")
    auto_terrains: list[str] | None = Field(
        None,
        description="The terrains on which ``policy: auto`` takes this meta-policy (by default "
        "every terrain it was trained on). Where two meta-policies share a design space, each "
        "names its own, so that one is taken on each terrain.",
    )
    lineage: list[Stage] = Field(description="The stages that made it, first to last.")
    logs: str | None = Field(
        None,
        description="Where the lineage's run folders and training logs were kept, as a path "
        "at a commit (`git show COMMIT:PATH`); the lineage's commands make them again.",
    )
    figures: list[Figure] = Field(default_factory=list, description="Measured figures.")


class Stage(BaseModel):
    model_config = ConfigDict(extra="forbid")

    command: str = Field(description="The command that ran this stage.")
    file: str | None = Field(None, description="Its experiment file, from the repository root.")
    samples: int = Field(0, ge=0, description="Samples this stage trained on.")


class Figure(BaseModel):
    model_config = ConfigDict(extra="forbid")

    what: str = Field(description="What was measured, where and on how many episodes.")
    value: str = Field(description="The figure, with its unit.")
    command: str = Field(description="The command that printed it.")


Card.model_rebuild()


def shipped_names() -> list[str]:
    return sorted(p.stem for p in SHIPPED_DIR.glob("*.pt"))


def load_card(name: str) -> Card:
    path = SHIPPED_DIR / f"{name}.yaml"
    if not path.exists():
        raise UserError(
            f"policy {name}: no card {path.name} in {SHIPPED_DIR} (shipped policies: "
            f"{', '.join(shipped_names())})."
        )
    try:
        return Card.model_validate(yaml.safe_load(path.read_text()))
    except (yaml.YAMLError, ValidationError) as exc:
        raise UserError(f"{path}: not a valid policy card ({exc}).") from None


def describe(name: str) -> dict:
    """A shipped policy's card with the facts its checkpoint holds, as plain data."""
    card = load_card(name)
    payload = load_checkpoint(name)
    exp = payload["experiment"]
    training = exp.get("training", {})
    robot = exp.get("robot", {})
    terrains = training.get("terrains") or [exp.get("terrain", {"type": "flat"})]
    return {
        "name": name,
        **card.model_dump(exclude_none=True),
        "robot": robot.get("type"),
        "robot_label": robot.get("type")
        + (f" ({Path(robot['file']).name})" if robot.get("file") else ""),
        "robot_options": {k: v for k, v in robot.items() if k not in ("type", "design")},
        "design_space": payload["design_space"],
        "terrains": list(  # once each, in training order
            dict.fromkeys(
                t["type"] + (f":{t['preset']}" if t.get("preset") else "") for t in terrains
            )
        ),
        "auto_terrains": card.auto_terrains or list(dict.fromkeys(t["type"] for t in terrains)),
        "algorithm": payload["algorithm"],
        "environment": exp.get("environment", {}),
        "network": list(training.get("hidden_dims", [])),
        "samples": sum(s.samples for s in card.lineage),
        "path": payload["path"],
    }


def fit_problems(card: dict, exp) -> list[str]:
    """Why a described policy cannot score ``exp``'s designs (empty: it fits)."""
    problems = []
    if card["robot"] != exp.robot.type:
        problems.append(f"it is for robot {card['robot']}")
    elif card["robot_options"].get("file", None) != getattr(exp.robot, "file", None):
        problems.append(f"it is for the model file {card['robot_options']['file']}")
    names = [d["name"] for d in card["design_space"]]
    if names != exp.design_names:
        problems.append(f"it was trained over ({', '.join(names)})")
    else:
        from legforge.learn.policy import outside, trained_over

        for entry, (low, high) in outside(trained_over(card["design_space"]), exp):
            problems.append(
                f"{entry.name} [{entry.low:g}, {entry.high:g}] reaches outside "
                f"its range [{low:g}, {high:g}]"
            )
    walked = {t.split(":")[0] for t in card["terrains"]}
    taken = card.get("auto_terrains", walked)
    if exp.terrain.type not in walked:
        problems.append(f"it was trained on {', '.join(sorted(walked))}, not {exp.terrain.type}")
    elif exp.terrain.type not in taken:
        problems.append(
            f"policy: auto takes it on {', '.join(taken)} only, as its card says (name it to use "
            f"it on {exp.terrain.type})"
        )
    return problems


def auto_policy(exp, source: str = "the experiment") -> str:
    """The shipped meta-policy whose robot, design space, ranges and terrains cover
    ``exp``; otherwise an error naming each candidate and why it does not fit."""
    carded = [n for n in shipped_names() if (SHIPPED_DIR / f"{n}.yaml").exists()]
    metas = [describe(n) for n in carded if load_card(n).role == "meta"]
    why = {c["name"]: fit_problems(c, exp) for c in metas}
    fits = [n for n, problems in why.items() if not problems]
    if fits:
        return fits[0]
    listed = "; ".join(f"{n}: {', '.join(p)}" for n, p in why.items()) or "none shipped"
    space = ", ".join(exp.design_names)
    raise UserError(
        f"{source}: policy: is left out (or auto), and no shipped meta-policy fits "
        f"{exp.robot.type} over ({space}) on {exp.terrain.type} ({listed}). Name a policy "
        "(policy: NAME, a checkpoint or a run folder), or train one for this design space "
        "(legforge train; README, Train a policy)."
    )


def markdown_table() -> str:
    """MODELS.md's table of shipped policies, one row per card."""
    rows = [
        "| policy | role | robot, design space | terrains | samples | what it is for | a figure |",
        "| --- | --- | --- | --- | ---: | --- | --- |",
    ]
    for name in shipped_names():
        c = describe(name)
        space = ", ".join(f"{d['name']} [{d['low']:g}, {d['high']:g}]" for d in c["design_space"])
        twin = f" Naive twin: `{c['twin']}`." if c.get("twin") else ""
        terrains = ", ".join(c["terrains"])
        if c["role"] == "meta" and load_card(name).auto_terrains:
            terrains += f" (auto: {', '.join(c['auto_terrains'])})"
        figure = next(iter(c.get("figures", [])), None)
        said = f"{figure['what']}: {figure['value']} (`{figure['command']}`)" if figure else ""
        rows.append(
            f"| `{name}` | {c['role']} | {c['robot_label']}: {space} | {terrains} "
            f"| {c['samples'] / 1e6:.1f}M | {c['summary']}{twin} | {said} |"
        )
    return "\n".join(rows) + "\n"
