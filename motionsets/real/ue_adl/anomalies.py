"""Convention anomalies: channels of a subject recorded with the opposite sign to the other subjects', found
from the data alone (:func:`detect_sign_anomalies`) and then corrected, kept or dropped
(:func:`treat_sign_anomalies`)."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from motionsets.channels import JOINT_ANGLE_CHANNELS
from motionsets.correlation import pearson_r
from motionsets.episode import Episode
from motionsets.real.ue_adl.layout import SCAPULA_CHANNELS

#: Channels searched for sign anomalies.
ANOMALY_CHANNELS: tuple[str, ...] = JOINT_ANGLE_CHANNELS + SCAPULA_CHANNELS

Treatment = Literal["correct", "keep", "drop"]
#: What :func:`treat_sign_anomalies` records in :attr:`SignAnomaly.treatment` for each treatment.
_TREATED = {"correct": "corrected", "keep": "kept", "drop": "dropped"}


class SignAnomaly(BaseModel):
    """A subject whose channel has the opposite sign to the other subjects', in every task (``tasks`` None) or in
    the tasks listed. ``log_rms_ratio`` is the mean over the (task, side) groups concerned of
    ``ln(RMS(x - ref) / RMS(-x - ref))``, ``shape_r`` the median Pearson r of x with ref (x = the subject's mean
    time-normalised curve, ref = the median of the other subjects' mean curves)."""

    model_config = ConfigDict(extra="forbid")

    subject: str
    channel: str
    tasks: list[str] | None = Field(default=None, description="None: all tasks (a subject-wide sign)")
    log_rms_ratio: float
    shape_r: float
    groups_flipped: int
    groups: int
    treatment: Literal["corrected", "kept", "dropped"] = "corrected"

    def applies_to(self, task: str) -> bool:
        return self.tasks is None or task in self.tasks


class SignScore(BaseModel):
    """Sign evidence of one subject's channel in one (task, side) group (see :class:`SignAnomaly`)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    task: str
    side: str | None
    log_rms_ratio: float
    shape_r: float


def _mean_curve(episodes: Sequence[Episode], channel: str, n_points: int) -> np.ndarray:
    grid = np.linspace(0.0, 1.0, n_points)
    curves = []
    for ep in episodes:
        x = np.asarray(ep.channels[channel], dtype=float)
        curves.append(np.interp(grid, np.linspace(0.0, 1.0, len(x)), x))
    return np.mean(curves, axis=0)


def _shape_r(a: np.ndarray, b: np.ndarray) -> float:
    # a constant curve carries no evidence of a flipped sign either way: 0, not NaN, so the scores stay numbers
    r = pearson_r(a, b)
    return 0.0 if np.isnan(r) else r


def sign_scores(
    episodes: Sequence[Episode], channels: Sequence[str] = ANOMALY_CHANNELS, n_points: int = 101
) -> dict[tuple[str, str], list[SignScore]]:
    """Per (subject, channel): one :class:`SignScore` per (task, side) group that has at least 4 subjects."""
    groups: dict[tuple[str, str | None], dict[str, list[Episode]]] = defaultdict(lambda: defaultdict(list))
    for ep in episodes:
        if ep.meta.subject is not None:
            groups[(ep.meta.task, ep.meta.side)][ep.meta.subject].append(ep)
    scores: dict[tuple[str, str], list[SignScore]] = defaultdict(list)
    for (task, side), by_subject in sorted(groups.items(), key=lambda kv: (kv[0][0], str(kv[0][1]))):
        if len(by_subject) < 4:
            continue
        for channel in channels:
            if not all(channel in eps[0].channels for eps in by_subject.values()):
                continue
            means = {s: _mean_curve(eps, channel, n_points) for s, eps in by_subject.items()}
            for s, x in means.items():
                ref = np.median([v for o, v in means.items() if o != s], axis=0)
                same = np.sqrt(np.mean((x - ref) ** 2))
                flip = np.sqrt(np.mean((-x - ref) ** 2))
                if same > 0 and flip > 0:
                    scores[(s, channel)].append(
                        SignScore(
                            task=task,
                            side=side,
                            log_rms_ratio=float(np.log(same / flip)),
                            shape_r=_shape_r(x, ref),
                        )
                    )
    return dict(scores)


def detect_sign_anomalies(
    episodes: Sequence[Episode],
    channels: Sequence[str] = ANOMALY_CHANNELS,
    threshold: float = 1.0,
    min_fraction: float = 0.75,
    task_threshold: float = 0.25,
    task_shape_r: float = -0.5,
) -> list[SignAnomaly]:
    """Channels of a subject with the opposite sign to the other subjects, from the data alone.

    - subject-wide: the mean ``log_rms_ratio`` over all groups is above ``threshold`` (the negated curve is e
      times closer) and positive in at least ``min_fraction`` of them;
    - in one task: otherwise, every side of that task has ``log_rms_ratio > task_threshold`` and a shape
      correlation below ``task_shape_r`` (values and shape both mirrored).
    In UE_ADL the other eleven subjects' largest subject-wide score is 0.1 (the flagged ones ~2) and no other
    subject meets the task criterion in any task."""
    out = []
    for (subject, channel), sc in sorted(sign_scores(episodes, channels).items()):
        ratios = [g.log_rms_ratio for g in sc]
        flipped = sum(r > 0 for r in ratios)
        if np.mean(ratios) > threshold and flipped >= min_fraction * len(sc):
            out.append(
                SignAnomaly(
                    subject=subject,
                    channel=channel,
                    log_rms_ratio=round(float(np.mean(ratios)), 3),
                    shape_r=round(float(np.median([g.shape_r for g in sc])), 3),
                    groups_flipped=flipped,
                    groups=len(sc),
                )
            )
            continue
        by_task: dict[str, list[SignScore]] = defaultdict(list)
        for g in sc:
            by_task[g.task].append(g)
        tasks = sorted(
            t
            for t, gs in by_task.items()
            if all(g.log_rms_ratio > task_threshold and g.shape_r < task_shape_r for g in gs)
        )
        if tasks:
            gs = [g for t in tasks for g in by_task[t]]
            out.append(
                SignAnomaly(
                    subject=subject,
                    channel=channel,
                    tasks=tasks,
                    log_rms_ratio=round(float(np.mean([g.log_rms_ratio for g in gs])), 3),
                    shape_r=round(float(np.median([g.shape_r for g in gs])), 3),
                    groups_flipped=len(gs),
                    groups=len(gs),
                )
            )
    return out


def treat_sign_anomalies(
    episodes: Sequence[Episode], found: Sequence[SignAnomaly], treatment: Treatment = "correct"
) -> tuple[list[Episode], list[SignAnomaly]]:
    """The episodes after ``treatment`` of the anomalies ``found``, and those anomalies with their treatment.

    ``"correct"`` negates each flagged channel of the subject in the tasks concerned and records
    ``extra["sign_corrected"]``; ``"keep"`` leaves the values and records ``extra["sign_anomaly"]``;
    ``"drop"`` leaves every flagged subject out."""
    treated_anomalies = [a.model_copy(update={"treatment": _TREATED[treatment]}) for a in found]
    by_subject: dict[str, list[SignAnomaly]] = defaultdict(list)
    for a in treated_anomalies:
        by_subject[a.subject].append(a)
    out = []
    for ep in episodes:
        if treatment == "drop" and ep.meta.subject in by_subject:
            continue
        flagged = [a.channel for a in by_subject.get(ep.meta.subject or "", []) if a.applies_to(ep.meta.task)]
        if not flagged:
            out.append(ep)
            continue
        extra = dict(ep.meta.extra)
        channels = dict(ep.channels)
        if treatment == "correct":
            for c in flagged:
                channels[c] = -channels[c]
            extra["sign_corrected"] = ",".join(flagged)
        else:
            extra["sign_anomaly"] = ",".join(flagged)
        out.append(Episode(meta=ep.meta.model_copy(update={"extra": extra}), channels=channels))
    return out, treated_anomalies
