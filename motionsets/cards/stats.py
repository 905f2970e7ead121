"""Statistics a dataset card shows, computed from the arrays (pure NumPy, no plotting, no I/O).

Groups: when every episode has a per-frame ``target_id`` channel (synthetic circle8 data: one episode holds
several centre-out-centre movements), frames are grouped by that channel's value (0 = the centre pauses).
Otherwise, when every episode's metadata names a ``target_id``, episodes are grouped by it. Otherwise
(real data) episodes are grouped by ``task``; a second table groups them by ``subject`` when they have one.

Per group: number of episodes touching it, movements (contiguous runs of frames of the group; for the whole
dataset of target-grouped data, the runs to a target, not the pauses between them), frames, duration
(frames x the sampling interval, s), mean/min/max of each joint angle (deg), and the fingertip tracking error
``|fingertip_pos_m - point_pos_m|`` (mean and max, cm) when both position channels exist.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from motionsets.channels import FINGERTIP_POS, JOINT_ANGLE_CHANNELS, POINT_POS, TARGET_ID, TIME
from motionsets.quality import tracking_error_m


@dataclass(frozen=True)
class ChannelStats:
    """Mean, min and max of one channel over a group's frames (the channel's unit)."""

    mean: float
    min: float
    max: float


@dataclass(frozen=True)
class GroupStats:
    """Statistics of one group of frames (one target, task or subject)."""

    key: str
    label: str
    n_episodes: int
    n_movements: int
    n_frames: int
    duration_s: float
    angles: dict[str, ChannelStats]
    tracking_error_cm: ChannelStats | None = None


@dataclass(frozen=True)
class DatasetStats:
    """Everything numeric the card shows about the data itself."""

    group_by: str  # "target" (frame channel), "target_id" (episode metadata), "task"
    sample_rate_hz: float
    n_episodes: int
    n_frames: int
    duration_s: float
    angle_channels: list[str]
    groups: list[GroupStats]
    overall: GroupStats
    subjects: list[GroupStats] = field(default_factory=list)
    synthetic: bool = False  # every episode's source is "synthetic"


def sample_interval_s(time_s: np.ndarray) -> float:
    """Median spacing of a time channel (s); NaN for fewer than 2 frames."""
    t = np.asarray(time_s, dtype=np.float64)
    if t.size < 2:
        return float("nan")
    return float(np.median(np.diff(t)))


def dataset_sample_interval_s(episodes: Sequence) -> float:
    """The sampling interval of a dataset: the median of its episodes' median spacings (s)."""
    dts = [sample_interval_s(ep.channels[TIME]) for ep in episodes if TIME in ep.channels]
    dts = [d for d in dts if np.isfinite(d)]
    if not dts:
        raise ValueError("no episode has a time_s channel with at least 2 frames: the sample rate is unknown")
    return float(np.median(dts))


def count_runs(mask: np.ndarray) -> int:
    """Number of contiguous runs of True in a boolean vector (``[0,1,1,0,1] -> 2``)."""
    m = np.asarray(mask, dtype=bool)
    if m.size == 0:
        return 0
    return int(m[0]) + int(np.count_nonzero(m[1:] & ~m[:-1]))


def _channel_stats(chunks: list[np.ndarray]) -> ChannelStats:
    x = np.concatenate(chunks) if chunks else np.empty(0)
    if x.size == 0:
        nan = float("nan")
        return ChannelStats(nan, nan, nan)
    return ChannelStats(float(np.mean(x)), float(np.min(x)), float(np.max(x)))


def _group(
    key: str,
    label: str,
    parts: Iterable[tuple[object, np.ndarray]],
    angle_channels: list[str],
    dt: float,
    with_tracking: bool,
) -> GroupStats:
    """``parts``: (episode, boolean frame mask) for every episode touching the group."""
    parts = [(ep, m) for ep, m in parts if np.any(m)]
    angles = {
        c: _channel_stats([np.asarray(ep.channels[c], float)[m] for ep, m in parts]) for c in angle_channels
    }
    n_frames = int(sum(np.count_nonzero(m) for _, m in parts))
    err = None
    if with_tracking:
        err_chunks = [
            tracking_error_m(ep.channels[FINGERTIP_POS], ep.channels[POINT_POS])[m] * 100.0 for ep, m in parts
        ]
        err = _channel_stats(err_chunks)
    return GroupStats(
        key=key,
        label=label,
        n_episodes=len(parts),
        n_movements=int(sum(count_runs(m) for _, m in parts)),
        n_frames=n_frames,
        duration_s=n_frames * dt,
        angles=angles,
        tracking_error_cm=err,
    )


def target_label(target_id: int) -> str:
    return "centre (pauses)" if target_id == 0 else f"target {target_id}"


def compute_stats(episodes: Sequence) -> DatasetStats:
    """Card statistics of ``episodes`` (objects with ``meta`` and ``channels``, as :class:`motionsets.episode.Episode`)."""
    if not episodes:
        raise ValueError("a dataset card needs at least one episode")
    dt = dataset_sample_interval_s(episodes)
    angle_channels = [c for c in JOINT_ANGLE_CHANNELS if all(c in ep.channels for ep in episodes)]
    with_tracking = all(FINGERTIP_POS in ep.channels and POINT_POS in ep.channels for ep in episodes)
    full = [(ep, np.ones(_n_frames(ep), dtype=bool)) for ep in episodes]

    groups: list[GroupStats] = []
    if all(TARGET_ID in ep.channels for ep in episodes):
        group_by = "target"
        ids = sorted({int(v) for ep in episodes for v in np.unique(np.asarray(ep.channels[TARGET_ID]))})
        for k in ids:
            parts = [(ep, np.asarray(ep.channels[TARGET_ID]) == k) for ep in episodes]
            groups.append(_group(f"target-{k}", target_label(k), parts, angle_channels, dt, with_tracking))
    elif all(ep.meta.target_id is not None for ep in episodes):
        group_by = "target_id"
        for k in sorted({ep.meta.target_id for ep in episodes}):
            parts = [(ep, m) for ep, m in full if ep.meta.target_id == k]
            groups.append(_group(f"target-{k}", target_label(k), parts, angle_channels, dt, with_tracking))
    else:
        group_by = "task"
        for task in sorted({ep.meta.task for ep in episodes}):
            parts = [(ep, m) for ep, m in full if ep.meta.task == task]
            groups.append(_group(f"task-{task}", task, parts, angle_channels, dt, with_tracking))

    subjects: list[GroupStats] = []
    names = {ep.meta.subject for ep in episodes}
    if names != {None}:
        for s in sorted(names, key=lambda v: (v is None, str(v))):
            parts = [(ep, m) for ep, m in full if ep.meta.subject == s]
            label = "none" if s is None else str(s)
            subjects.append(_group(f"subject-{label}", label, parts, angle_channels, dt, with_tracking))

    overall = _group("all", "all", full, angle_channels, dt, with_tracking)
    if group_by == "target":  # movements of the whole dataset: those to a target, not the pauses between them
        overall = replace(overall, n_movements=sum(g.n_movements for g in groups if g.key != "target-0"))
    return DatasetStats(
        group_by=group_by,
        sample_rate_hz=1.0 / dt,
        n_episodes=len(episodes),
        n_frames=overall.n_frames,
        duration_s=overall.duration_s,
        angle_channels=angle_channels,
        groups=groups,
        overall=overall,
        subjects=subjects,
        synthetic=all(ep.meta.source == "synthetic" for ep in episodes),
    )


def _n_frames(ep) -> int:
    return (
        int(np.asarray(ep.channels[TIME]).shape[0])
        if TIME in ep.channels
        else int(next(iter(ep.channels.values())).shape[0])
    )
