"""The ``environment`` section (the policy's MDP where it departs from fixed choices) and
the ranges of the velocity commands."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator


class Section(BaseModel):
    """Base of every section of an experiment file: unknown keys are errors."""

    model_config = ConfigDict(extra="forbid")


ENVIRONMENT_PRESETS: dict[str, dict[str, float | bool]] = {
    # the paper's action scaling (Lee et al. 2020's generator) and tracking kernels
    "paper": {
        "frequency_scale_hz": 1.0,
        "residual_scale_m": 0.05,
        "linear_tracking_k": 1.5,
        "yaw_tracking_k": 2.0,
        "stride": False,
    },
    # docs/notes/learning-pilot.md: finer frequency steps, larger residuals, kernels that pay
    # 70% (not 87%) at 0.3 m/s error; 0.33 m/s after 5M samples where paper took 20M
    "sharp": {
        "frequency_scale_hz": 0.3,
        "residual_scale_m": 0.1,
        "linear_tracking_k": 4.0,
        "yaw_tracking_k": 4.0,
        "stride": False,
    },
    # sharp, and the trajectory generator strides at the commanded velocity and yaw rate
    # (MODELS.md, Training recipe): the policy learns corrections, not walking itself
    "stride": {
        "frequency_scale_hz": 0.3,
        "residual_scale_m": 0.1,
        "linear_tracking_k": 4.0,
        "yaw_tracking_k": 4.0,
        "stride": True,
    },
}


class EnvironmentConfig(Section):
    """The policy's MDP where it departs from fixed choices: action scaling, tracking kernels.

    A policy is trained and scored under one environment: optimisation, evaluation and
    adaptation take this section from the policy's checkpoint. ``preset`` fills every key
    (``paper``: the paper's; ``sharp``: the learning pilot's; ``stride``: sharp with a
    striding generator), a key given beside it wins.
    """

    preset: Literal["paper", "sharp", "stride"] = Field(
        "paper",
        description="Named settings: paper (the paper's), sharp (the pilot's), stride "
        "(sharp with a striding trajectory generator).",
    )
    frequency_scale_hz: float = Field(
        1.0, gt=0, description="Gait frequency offset per unit of policy output, Hz."
    )
    residual_scale_m: float = Field(
        0.05, gt=0, description="Foot position residual per unit of policy output, m."
    )
    linear_tracking_k: float = Field(
        1.5, gt=0, description="r_v = exp(-k |v_xy_cmd - v_xy|^2), k in (m/s)^-2."
    )
    yaw_tracking_k: float = Field(
        2.0, gt=0, description="r_w = exp(-k (w_z_cmd - w_z)^2), k in (rad/s)^-2."
    )
    stride: bool = Field(
        False,
        description="The trajectory generator strides at the commanded velocity and yaw "
        "rate (the paper's only lifts the feet; the policy makes every stride).",
    )
    swing_clearance_share: float = Field(
        0.12,  # our choice, the same for every preset
        gt=0,
        le=0.5,
        description="The generator's swing height as a share of the leg (thigh + shank): "
        "0.12 lifts the nominal 0.7 m leg's feet 8.4 cm.",
    )
    follow_ground: bool = Field(
        False,
        description="The trajectory generator's feet follow the ground: each stance foot's "
        "target moves up or down by its ground's height over the four feet's mean ground, a "
        "swing foot's by the highest ground within 10 cm of it (so it lifts over a step's "
        "edge); 0 on flat ground. The paper's generator assumes flat ground.",
    )
    relief_lift: float = Field(
        0.0,
        ge=0,
        description="With follow_ground, each swing foot lifts higher by this times the "
        "relief under the robot (the highest less the lowest ground within 10 cm of its "
        "four feet), at most relief_lift_max_share of the leg; 0 on flat ground. 0.75 "
        "about halved the 2-D policies' falls on mid steps (MODELS.md).",
    )
    relief_lift_max_share: float = Field(
        0.14,
        gt=0,
        le=0.5,
        description="The largest extra swing height relief_lift adds, as a share of the leg "
        "(0.14: 10 cm on the nominal 0.7 m leg).",
    )
    terrain_scan: bool = Field(
        False,
        description="Add a terrain scan to the observation: the ground under a 7 x 5 grid "
        "of points 0.2 m apart around the base, turned with its heading, so the policy sees "
        "a step before its feet reach it (the height scan around each foot sees 10 cm).",
    )

    @model_validator(mode="before")
    @classmethod
    def _preset(cls, data: Any) -> Any:
        if not isinstance(data, dict) or not data:
            return data  # no section: the defaults, which are the paper preset's, none given
        preset = data.get("preset", "paper")  # a section without one: the paper's, given
        if not isinstance(preset, str):
            return data  # not a name: the field's validation says what is valid
        return {"preset": preset, **ENVIRONMENT_PRESETS.get(preset, {}), **data}


class CommandRanges(Section):
    """Ranges of the random velocity commands, in the base frame."""

    v_x_mps: tuple[float, float] = Field((-1.0, 1.0), description="Forward velocity range, m/s.")
    v_y_mps: tuple[float, float] = Field((-0.5, 0.5), description="Lateral velocity range, m/s.")
    w_z_rad_s: tuple[float, float] = Field((-1.0, 1.0), description="Yaw rate range, rad/s.")
    resample_s: float = Field(
        5.0, gt=0, description="Mean time between command resamples within an episode, s."
    )
