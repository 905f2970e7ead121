"""Leave-subject-out reach statistics for synthetic twins: what the twin of subject S takes from recordings is
computed, at run time, from the marker trials of the *other* subjects given, never from S's own.

Per trial (:func:`measured_reaches`, from :mod:`motionsets.real.markers`): start and target of the fingertip
(thorax frame, from the shoulder centre at rest), reach to the moving shoulder, movement time, peak speed and
its timing, and the path's shape (:mod:`motionsets.reach_paths`), lengths divided by that subject's arm
(shoulder centre -> elbow -> wrist -> fingertip, from its static trial), so that a twin scales them to its own
arm. :func:`leave_subject_out` gives the start (pooled over the tasks: the protocol's hands rest at one place)
and, per task, the target, timing and path: each donor's median over its trials (its mean path, pointwise),
then the median over the donors; spreads are each donor's within-subject standard deviation (ddof 1), median
over the donors (:data:`schemas.variation.TWIN_STATISTIC`). The twin writes them into its manifest.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from motionsets.reach_paths import path_shape
from motionsets.real.errors import ImportProblem
from motionsets.real.markers.check import load_recordings
from motionsets.real.markers.clusters import FINGERTIP
from motionsets.real.markers.files import ue_adl_markers_dir
from motionsets.real.markers.geometry import trial_geometry
from motionsets.real.markers.subject import SubjectRecording
from schemas import MotionsetsError
from schemas.variation import TwinStartSource, TwinTaskSource

__all__ = [
    "PATH_POINTS",
    "LeaveSubjectOut",
    "MeasuredReach",
    "NoDonorsError",
    "leave_subject_out",
    "measured_reaches",
    "read_measured_reaches",
]

#: Samples of a path's shape (every 2 % of the movement time).
PATH_POINTS = 51
_DECIMALS = 4
#: A path shape as stored and compared: rows of (along, left, up).
Shape = tuple[tuple[float, float, float], ...]


class NoDonorsError(MotionsetsError, ValueError):
    """No other subject has a usable trial of a task: a twin would have to take it from its own subject."""


@dataclass(frozen=True)
class MeasuredReach:
    """One marker trial, reduced to what a twin may take from it."""

    subject: str
    task: str
    trial: int
    trial_id: str  # <subject>_<task code><side code><trial>, as the ue-adl episode ids
    arm_m: float
    start_m: np.ndarray  # (3,)
    target_m: np.ndarray  # (3,)
    reach_fraction_of_arm: float  # fingertip at offset to the moving shoulder / arm
    movement_time_s: float
    peak_speed_m_s: float
    time_to_peak_fraction: float
    shape: np.ndarray  # (PATH_POINTS, 3), see motionsets.reach_paths

    @property
    def target_heading_deg(self) -> float:
        return float(np.degrees(np.arctan2(self.target_m[1], self.target_m[0])))


def measured_reaches(
    recordings: Iterable[SubjectRecording], side: str = "right", n_points: int = PATH_POINTS
) -> list[MeasuredReach]:
    """Every usable trial of ``side`` (those :func:`motionsets.real.markers.geometry.trial_geometry` accepts)."""
    out = []
    for rec in recordings:
        arm_m = rec.segment_lengths_m()["arm_m"]
        for trial in rec.trials:
            if trial.file.side != side:
                continue
            g = trial_geometry(trial, arm_m)
            if g is None or trial.bounds is None:
                continue
            b = trial.bounds
            out.append(
                MeasuredReach(
                    subject=rec.subject,
                    task=g.task,
                    trial=g.trial,
                    trial_id=g.trial_id,
                    arm_m=arm_m,
                    start_m=np.array(g.start_m),
                    target_m=np.array(g.target_m),
                    reach_fraction_of_arm=g.reach_fraction_of_arm,
                    movement_time_s=g.movement_time_s,
                    peak_speed_m_s=g.peak_speed_m_s,
                    time_to_peak_fraction=g.time_to_peak_fraction,
                    shape=path_shape(trial.thorax_m[FINGERTIP][b.onset : b.offset + 1], n_points),
                )
            )
    return out


def read_measured_reaches(
    markers_dir: str | Path | None = None, side: str = "right"
) -> tuple[list[MeasuredReach], list[ImportProblem], str]:
    """(the usable trials, the problems met, the folder's name) of a marker folder (default
    :func:`motionsets.paths.ue_adl_markers_dir`). Each subject is read from its own files only."""
    root = ue_adl_markers_dir(markers_dir)
    recordings, problems = load_recordings(root)
    return measured_reaches(recordings, side), problems, root.name


def _median(values: Iterable[float]) -> float:
    return float(np.median(list(values)))


def _vector(v: np.ndarray) -> tuple[float, float, float]:
    return (round(float(v[0]), _DECIMALS), round(float(v[1]), _DECIMALS), round(float(v[2]), _DECIMALS))


class _Donors:
    """Trials grouped by donor, and the two statistics of :data:`schemas.variation.TWIN_STATISTIC`."""

    def __init__(self, trials: Sequence[MeasuredReach]):
        self.n_trials = len(trials)
        self.by_donor: dict[str, list[MeasuredReach]] = defaultdict(list)
        for t in trials:
            self.by_donor[t.subject].append(t)
        self.donors = sorted(self.by_donor)

    def value(self, metric: Callable[[MeasuredReach], Any]) -> np.ndarray:
        """Median over the donors of each donor's median of ``metric`` (a number or an array of one trial)."""
        per_donor = [np.median([metric(t) for t in self.by_donor[d]], axis=0) for d in self.donors]
        return np.median(per_donor, axis=0)

    def spread(self, metric: Callable[[MeasuredReach], Any]) -> np.ndarray:
        """Median over the donors with 2 trials or more of each one's within-subject sd (ddof 1) of ``metric``
        (zeros when no donor has 2 trials)."""
        repeated = [d for d in self.donors if len(self.by_donor[d]) > 1]
        if not repeated:
            return np.zeros(np.shape(metric(self.by_donor[self.donors[0]][0])))
        return np.median(
            [np.std([metric(t) for t in self.by_donor[d]], axis=0, ddof=1) for d in repeated], axis=0
        )

    def cv(self, metric: Callable[[MeasuredReach], float]) -> float:
        """Median over the donors with 2 trials or more of each one's sd / mean of ``metric`` (0 when none)."""
        repeated = [d for d in self.donors if len(self.by_donor[d]) > 1]
        values = {d: np.array([metric(t) for t in self.by_donor[d]]) for d in repeated}
        return _median(float(np.std(v, ddof=1) / np.mean(v)) for v in values.values()) if repeated else 0.0

    def mean_path_median(self) -> np.ndarray:
        """Pointwise median over the donors of each donor's mean path shape (ends exact)."""
        shape = np.median([self.mean_path(d) for d in self.donors], axis=0)
        shape[0], shape[-1] = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0)
        return shape

    def mean_path(self, donor: str) -> np.ndarray:
        return np.mean([t.shape for t in self.by_donor[donor]], axis=0)

    def path_residuals(self) -> tuple[tuple[str, Shape], ...]:
        """(trial id, the trial's shape minus its donor's mean shape) of every trial of a donor with 2 or more:
        how one person's paths differ from repetition to repetition."""
        out = []
        for d in self.donors:
            if len(self.by_donor[d]) > 1:
                mean = self.mean_path(d)
                out += [(t.trial_id, _shape_tuple(t.shape - mean)) for t in self.by_donor[d]]
        return tuple(out)


def _shape_tuple(shape: np.ndarray, decimals: int = 6) -> Shape:
    return tuple(
        (round(float(a), decimals), round(float(b), decimals), round(float(c), decimals)) for a, b, c in shape
    )


def _start_source(trials: Sequence[MeasuredReach]) -> TwinStartSource:
    """The start pooled over the tasks; its spread within each task (the hand rests a little apart before the
    two tasks, which is no trial-to-trial variation), median over the tasks."""
    d = _Donors(trials)
    start = d.value(lambda t: t.start_m / t.arm_m)
    tasks = sorted({t.task for t in trials})
    per_task = [
        _Donors([t for t in trials if t.task == task]).spread(lambda t: t.start_m / t.arm_m) for task in tasks
    ]
    return TwinStartSource(
        n_trials=d.n_trials,
        start_fraction_of_arm=_vector(start),
        table_below_shoulder_fraction_of_arm=round(-float(start[2]), _DECIMALS),
        start_sd_fraction_of_arm=_vector(np.median(per_task, axis=0)),
    )


def _task_source(trials: Sequence[MeasuredReach]) -> TwinTaskSource:
    d = _Donors(trials)
    return TwinTaskSource(
        n_trials=d.n_trials,
        target_heading_deg=round(float(d.value(lambda t: t.target_heading_deg)), 2),
        target_reach_fraction_of_arm=round(float(d.value(lambda t: t.reach_fraction_of_arm)), _DECIMALS),
        target_sd_fraction_of_arm=_vector(d.spread(lambda t: t.target_m / t.arm_m)),
        movement_time_s=round(float(d.value(lambda t: t.movement_time_s)), 3),
        movement_time_cv=round(d.cv(lambda t: t.movement_time_s), _DECIMALS),
        peak_speed_fraction_of_arm_per_s=round(
            float(d.value(lambda t: t.peak_speed_m_s / t.arm_m)), _DECIMALS
        ),
        time_to_peak_fraction=round(float(d.value(lambda t: t.time_to_peak_fraction)), _DECIMALS),
        path_shape=tuple(_vector(row) for row in d.mean_path_median()),
    )


@dataclass(frozen=True)
class LeaveSubjectOut:
    """What the twin of ``subject`` takes from the other subjects' markers."""

    subject: str
    donors: tuple[str, ...]
    start: TwinStartSource
    tasks: dict[str, TwinTaskSource]
    #: per task, (trial id, path shape minus that donor's mean shape) of every donor trial: what a repetition's
    #: path may be jittered with (:meth:`_Donors.path_residuals`)
    path_residuals: dict[str, tuple[tuple[str, Shape], ...]]


def leave_subject_out(
    reaches: Sequence[MeasuredReach], subject: str, tasks: Iterable[str]
) -> LeaveSubjectOut:
    """The start (pooled over ``tasks``) and each task's statistics of every subject's trials but
    ``subject``'s (see the module doc). Raises :class:`NoDonorsError` naming the tasks no other subject has."""
    tasks = list(tasks)
    others = [r for r in reaches if r.subject != subject and r.task in tasks]
    missing = [task for task in tasks if not any(r.task == task for r in others)]
    if missing:
        have = sorted({r.subject for r in reaches})
        raise NoDonorsError(
            f"the twin of {subject} needs other subjects' marker trials of {missing}; the marker folder has usable "
            f"trials of {', '.join(have) or 'no subject'}"
        )
    return LeaveSubjectOut(
        subject=subject,
        donors=tuple(sorted({r.subject for r in others})),
        start=_start_source(others),
        tasks={task: _task_source([r for r in others if r.task == task]) for task in tasks},
        path_residuals={
            task: _Donors([r for r in others if r.task == task]).path_residuals() for task in tasks
        },
    )
