"""The quality gate of every synthetic dataset: measure it, say whether the policy was asked something it was
trained for, and refuse to publish what falls short (unless told to keep it; the card then says so first).

The measured numbers come from :mod:`motionsets.quality` (so ``card review`` recomputes them from the data); the
training distribution from the policy's provenance (:class:`schemas.policy.TrainConfig`), which every policy this
package trains records.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from generators.arm import JOINT_NAMES, ArmIndex, build_model
from generators.envs.reaching_v0 import (
    FREE_POINTS_CENTRE_FORWARD_M,
    FREE_POINTS_CENTRE_LEFT_M,
    FREE_POINTS_REACH_FRACTION,
    FREE_POINTS_RISE_M,
    FREE_POINTS_SPREAD,
)
from generators.layouts import resolve_layout
from motionsets.quality import JOINT_LIMIT_MARGIN_DEG, joint_limit_fractions, tracking_quality
from schemas import MotionsetsError
from schemas.layout import ArmGeometry
from schemas.policy import TrainConfig
from schemas.quality import DatasetQuality, QualityThresholds
from schemas.task import ReachingTask

#: Slack on the trained ranges: the env quantises arm scales to 0.02 and rounds lengths to 0.1 mm.
RANGE_TOLERANCE = 0.011


class PoorQualityError(MotionsetsError):
    """A dataset below the quality thresholds, refused: nothing was written."""


def _inside(value: float, low: float, high: float, tolerance: float = 0.0) -> bool:
    return low - tolerance <= value <= high + tolerance


def describe_training(config: TrainConfig | None) -> str:
    """What a policy was trained on, in words (for the card)."""
    if config is None:
        return "unknown: the policy has no provenance"
    v = config.variation
    if v is None:
        return f"{config.layout} at a {config.desk_height_m:.2f} m desk, the default arm, only"
    return (
        f"desks {v.desk_height_m[0]:.2f}-{v.desk_height_m[1]:.2f} m (shoulder {config.arm.shoulder_height_m:.2f} m), "
        f"arms scaled {v.arm_scale[0]:.2f}-{v.arm_scale[1]:.2f}, movement times x{v.movement_time_scale[0]:.1f}-"
        f"{v.movement_time_scale[1]:.1f}; {config.layout}, random circles (diameter {v.circle_diameter_m[0]:.1f}-"
        f"{v.circle_diameter_m[1]:.1f} m) and free reaches from near the body"
    )


def training_distribution_problems(task: ReachingTask, config: TrainConfig | None) -> list[str]:
    """Each way ``task`` lies outside the distribution a policy trained with ``config`` saw (empty: inside)."""
    if config is None:
        return ["the policy has no provenance, so its training distribution is unknown"]
    base_layout = resolve_layout(config.layout)
    base_arm, base_timing = config.arm, config.timing
    v = config.variation
    if v is None:
        same = (
            task.layout == base_layout
            and task.arm == base_arm
            and task.timing == base_timing
            and math.isclose(task.desk_height_m, config.desk_height_m)
        )
        return [] if same else [f"the policy was trained on one task only ({describe_training(config)})"]
    problems = []
    # the desk relative to the shoulder is what the arm sees (training kept the shoulder at the base arm's height)
    below = task.arm.shoulder_height_m - task.desk_height_m - task.layout.centre_above_desk_m
    trained_below = (
        base_arm.shoulder_height_m - v.desk_height_m[1],
        base_arm.shoulder_height_m - v.desk_height_m[0],
    )
    if not _inside(below, *trained_below, tolerance=0.005):
        where = f"{abs(below):.3f} m {'below' if below >= 0 else 'above'}"
        problems.append(
            f"the desk is {where} the shoulder; trained {trained_below[0]:.2f}-{trained_below[1]:.2f} m"
        )
    for segment in ("upper_arm_m", "forearm_m", "hand_m"):
        scale = getattr(task.arm, segment) / getattr(base_arm, segment)
        if not _inside(scale, *v.arm_scale, tolerance=RANGE_TOLERANCE):
            problems.append(
                f"{segment} is {scale:.3f} x the trained arm's; trained x{v.arm_scale[0]:.2f}-"
                f"{v.arm_scale[1]:.2f}"
            )
    for phase in ("out_s", "back_s"):
        scale = getattr(task.timing, phase) / getattr(base_timing, phase)
        if not _inside(scale, *v.movement_time_scale, tolerance=RANGE_TOLERANCE):
            problems.append(
                f"timing.{phase} is {scale:.2f} x the trained one; trained x{v.movement_time_scale[0]:.1f}-"
                f"{v.movement_time_scale[1]:.1f}"
            )
    if task.timing.profile != base_timing.profile:
        problems.append(f"speed profile {task.timing.profile}; trained {base_timing.profile}")
    if task.layout.model_copy(update={"name": base_layout.name}) != base_layout:
        problems += _layout_problems(task, config)
    return problems


def _layout_problems(task: ReachingTask, config: TrainConfig) -> list[str]:
    """A layout other than the base one: inside the random circles' or the free reaches' ranges."""
    v = config.variation
    assert v is not None
    layout, problems = task.layout, []
    forward = (
        min(v.centre_forward_m[0], FREE_POINTS_CENTRE_FORWARD_M[0]),
        max(v.centre_forward_m[1], FREE_POINTS_CENTRE_FORWARD_M[1]),
    )
    left = (
        min(v.centre_left_m[0], FREE_POINTS_CENTRE_LEFT_M[0]),
        max(v.centre_left_m[1], FREE_POINTS_CENTRE_LEFT_M[1]),
    )
    if not _inside(layout.centre_forward_m, *forward, tolerance=0.005):
        problems.append(
            f"the centre is {layout.centre_forward_m:.3f} m forward; trained {forward[0]:.2f}-{forward[1]:.2f} m"
        )
    if not _inside(layout.centre_left_m, *left, tolerance=0.005):
        problems.append(
            f"the centre is {layout.centre_left_m:.3f} m left; trained {left[0]:.2f}-{left[1]:.2f} m"
        )
    farthest = max(
        v.circle_diameter_m[1] / 2, FREE_POINTS_REACH_FRACTION[1] * FREE_POINTS_SPREAD * task.arm.reach_m
    )
    for target in layout.targets:
        dx, dy, dz = target.offset_m
        if math.hypot(dx, dy) > farthest + 0.005:
            problems.append(
                f"target {target.id} is {math.hypot(dx, dy):.3f} m from the centre; trained up to "
                f"{farthest:.3f} m"
            )
        if not _inside(dz, *FREE_POINTS_RISE_M, tolerance=0.005):
            problems.append(
                f"target {target.id} rises {dz:.3f} m; trained {FREE_POINTS_RISE_M[0]:.2f}-"
                f"{FREE_POINTS_RISE_M[1]:.2f} m"
            )
    return problems


def joint_limits_deg(arm: ArmGeometry) -> dict[str, tuple[float, float]]:
    """The arm's joint ranges by angle channel (deg), as compiled by MuJoCo."""
    index = ArmIndex(build_model(arm))
    return {
        f"{name}_deg": (round(float(np.degrees(lo)), 4), round(float(np.degrees(hi)), 4))
        for name, lo, hi in zip(JOINT_NAMES, index.joint_low, index.joint_high, strict=True)
    }


def assess(
    episodes: Sequence,
    task: ReachingTask,
    policy_config: TrainConfig | None,
    thresholds: QualityThresholds,
    *,
    mean_palm_err_deg: float | None = None,
    keep: bool = False,
) -> DatasetQuality:
    """The quality of ``episodes`` (the dataset about to be published) of ``task``; raises
    :class:`PoorQualityError` listing every problem unless ``keep``."""
    tracking = tracking_quality(episodes)
    limits = joint_limits_deg(task.arm)
    any_joint, per_joint = joint_limit_fractions(episodes, limits)
    outside = training_distribution_problems(task, policy_config)
    problems = []
    if tracking["mean_error_cm"] > thresholds.max_mean_error_cm:
        problems.append(
            f"mean tracking error {tracking['mean_error_cm']:.2f} cm > {thresholds.max_mean_error_cm} cm"
        )
    if tracking["p95_error_cm"] > thresholds.max_p95_error_cm:
        problems.append(
            f"95th percentile tracking error {tracking['p95_error_cm']:.2f} cm > "
            f"{thresholds.max_p95_error_cm} cm"
        )
    if thresholds.require_training_distribution:
        problems += [f"outside the policy's training distribution: {p}" for p in outside]
    quality = DatasetQuality(
        **tracking,
        mean_palm_err_deg=None if mean_palm_err_deg is None else round(mean_palm_err_deg, 4),
        joint_limit_fraction=any_joint,
        joint_limit_fraction_per_joint=per_joint,
        joint_limits_deg=limits,
        joint_limit_margin_deg=JOINT_LIMIT_MARGIN_DEG,
        training_distribution=describe_training(policy_config),
        outside_training_distribution=outside,
        thresholds=thresholds,
        problems=problems,
        kept_despite_problems=bool(problems) and keep,
    )
    if problems and not keep:
        lines = "\n".join(f"  - {p}" for p in problems)
        raise PoorQualityError(
            f"the dataset does not meet the quality thresholds ({len(problems)} problem"
            f"{'s' if len(problems) != 1 else ''}), nothing written:\n{lines}\n"
            "Publish it anyway, marked as such in its manifest and card, with --keep-poor-quality."
        )
    return quality
