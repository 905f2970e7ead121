"""The card's quality: a warning at the top of a card whose dataset is below the thresholds, and a ``## Quality``
section whose numbers are recomputed from the data (:mod:`motionsets.quality`), not copied from the manifest."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from motionsets.quality import joint_limit_fractions, tracking_quality
from schemas import DatasetManifest, DatasetQuality

#: The first line of the quality section, by verdict (``card review`` compares it word for word).
VERDICT_PASSED = "Meets the quality thresholds."
VERDICT_KEPT = "**Below the quality thresholds: published on request (`--keep-poor-quality`).**"


@dataclass(frozen=True)
class QualityView:
    """What the card shows: the verdict, the problems, and rows of (measure, value, threshold); ``quality`` as
    the manifest records it and ``measured``, the same numbers recomputed from the data."""

    verdict: str
    problems: list[str]
    rows: list[tuple[str, str, str]]
    quality: DatasetQuality
    measured: dict[str, float | int | None]


def recorded_quality(manifest: DatasetManifest) -> DatasetQuality | None:
    """The quality a manifest records (synthetic datasets of the main command), else None."""
    return getattr(manifest.variation, "quality", None)


def measured(quality: DatasetQuality, episodes: Sequence) -> dict[str, float | int | None]:
    """The quality numbers of ``episodes``, recomputed from their channels."""
    numbers = tracking_quality(episodes)
    any_joint, per_joint = joint_limit_fractions(
        episodes, quality.joint_limits_deg, quality.joint_limit_margin_deg
    )
    return {
        **numbers,
        "joint_limit_fraction": any_joint,
        **{f"at_limit:{k}": v for k, v in per_joint.items()},
    }


def quality_view(manifest: DatasetManifest, episodes: Sequence) -> QualityView | None:
    quality = recorded_quality(manifest)
    if quality is None:
        return None
    m = measured(quality, episodes)
    t = quality.thresholds
    worst = (
        "none"
        if m["worst_target_id"] is None
        else f"target {m['worst_target_id']}, {m['worst_target_mean_error_cm']:.3f} cm"
    )
    rows = [
        (
            "mean fingertip-to-point distance",
            f"{m['mean_error_cm']:.3f} cm",
            f"at most {t.max_mean_error_cm:g} cm",
        ),
        (
            "95th percentile of that distance",
            f"{m['p95_error_cm']:.3f} cm",
            f"at most {t.max_p95_error_cm:g} cm",
        ),
        ("worst target (mean distance)", worst, ""),
        (
            f"frames with a joint within {quality.joint_limit_margin_deg:g} deg of a limit",
            f"{100 * m['joint_limit_fraction']:.1f}%",
            "",
        ),
    ]
    rows += [
        (f"  {name}", f"{100 * m[f'at_limit:{name}']:.1f}%", "")
        for name in quality.joint_limits_deg
        if m[f"at_limit:{name}"] > 0
    ]
    inside = (
        "inside"
        if not quality.outside_training_distribution
        else "outside: " + "; ".join(quality.outside_training_distribution)
    )
    rows.append(
        (
            "the policy's training distribution",
            f"{quality.training_distribution}: {inside}",
            "inside" if t.require_training_distribution else "not required",
        )
    )
    return QualityView(
        verdict=VERDICT_KEPT if quality.problems else VERDICT_PASSED,
        problems=list(quality.problems),
        rows=rows,
        quality=quality,
        measured=m,
    )


def recorded_vs_data(view: QualityView, tolerance: float = 1e-3) -> list[str]:
    """Each quality number the manifest records that the data do not give (an edited manifest)."""
    quality, m = view.quality, view.measured
    problems = []
    for name in ("mean_error_cm", "p95_error_cm", "worst_target_mean_error_cm", "joint_limit_fraction"):
        recorded = getattr(quality, name)
        if abs(recorded - float(m[name])) > tolerance:
            problems.append(f"manifest.json records quality {name} {recorded}, the data give {m[name]}")
    if quality.worst_target_id != m["worst_target_id"]:
        problems.append(
            f"manifest.json records the worst target {quality.worst_target_id}, the data give "
            f"{m['worst_target_id']}"
        )
    return problems
