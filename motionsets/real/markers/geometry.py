"""Measured reach geometry: per trial (start, target, table height, reach distance, timing, speed, straightness)
from the landmarks in the thorax frame, per subject (medians) and over the population (median, quartiles,
range of the subjects' medians). Lengths are from the static trial's landmarks, not from ``ADLinfo.xlsx``
(whose tape lengths run acromion to epicondyle and leave out the hand); both are reported."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping, Sequence

import numpy as np

from motionsets.real.markers.clusters import FINGERTIP, MAX_CLUSTER_RESIDUAL_M
from motionsets.real.markers.frames import MAX_REACH_HEADING_ERROR_DEG
from motionsets.real.markers.motion import LOWPASS_CUTOFF_HZ, ONSET_FRACTION_OF_PEAK
from motionsets.real.markers.shoulder import GH_LANDMARK
from motionsets.real.markers.subject import SubjectRecording, TrialLandmarks
from motionsets.real.vicon import MAX_FILL_GAP_FRAMES
from schemas.reach_geometry import (
    GlenohumeralInfo,
    LabToThorax,
    PopulationStat,
    ReachGeometry,
    SegmentLengths,
    SubjectReachGeometry,
    TrialReachGeometry,
)

__all__ = [
    "SUMMARY_METRICS",
    "path_metrics",
    "population_stats",
    "reach_geometry",
    "subject_geometry",
    "trial_geometry",
]

#: Scalar metrics summarised per subject and over the population (``start_m`` etc. by component).
SUMMARY_METRICS: tuple[str, ...] = (
    "start_x_m",
    "start_y_m",
    "start_z_m",
    "target_x_m",
    "target_y_m",
    "target_z_m",
    "table_below_shoulder_m",
    "reach_distance_m",
    "reach_fraction_of_arm",
    "reach_heading_deg",
    "movement_time_s",
    "peak_speed_m_s",
    "time_to_peak_s",
    "time_to_peak_fraction",
    "path_straightness",
    "max_path_deviation_m",
)


def _vec(v: np.ndarray) -> tuple[float, float, float]:
    return (round(float(v[0]), 4), round(float(v[1]), 4), round(float(v[2]), 4))


def path_metrics(path_m: np.ndarray) -> tuple[float, float, float]:
    """(path length, path length / chord, largest distance from the chord) of a path (T, 3) in metres.

    Straightness 1 is a straight line; the chord joins the first and last points."""
    p = np.asarray(path_m, dtype=float)
    length = float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())
    chord = p[-1] - p[0]
    chord_len = float(np.linalg.norm(chord))
    if chord_len == 0:
        return length, float("inf"), 0.0
    u = chord / chord_len
    rel = p - p[0]
    dev = np.linalg.norm(rel - np.outer(rel @ u, u), axis=1)
    return length, length / chord_len, float(dev.max())


def trial_geometry(trial: TrialLandmarks, arm_m: float) -> TrialReachGeometry | None:
    """The geometry of one trial (None when it has no movement, a reach in the wrong direction, or gaps in
    the fingertip or shoulder between onset and offset)."""
    b, heading = trial.bounds, trial.reach_heading_deg
    if b is None or heading is None or not trial.direction_ok:
        return None
    tip = trial.thorax_m[FINGERTIP]
    gh = trial.thorax_m[GH_LANDMARK]
    seg = slice(b.onset, b.offset + 1)
    if np.isnan(tip[seg]).any() or np.isnan(gh[[b.onset, b.offset]]).any():
        return None
    rate = trial.rate_hz
    start, target = tip[b.onset], tip[b.offset]
    length, straightness, deviation = path_metrics(tip[seg])
    movement_time = (b.offset - b.onset) / rate
    to_peak = (b.peak - b.onset) / rate
    distance = float(np.linalg.norm(target - gh[b.offset]))
    f = trial.file
    return TrialReachGeometry(
        trial_id=f.trial_id,
        file=f"{f.path.parent.name}/{f.path.name}",
        task=f.task,
        trial=f.trial,
        onset_frame=int(trial.lab.frames[b.onset]),
        offset_frame=int(trial.lab.frames[b.offset]),
        start_m=_vec(start),
        target_m=_vec(target),
        table_below_shoulder_m=round(-float(start[2]), 4),
        target_below_shoulder_m=round(-float(target[2]), 4),
        reach_heading_deg=round(heading, 2),
        reach_distance_m=round(distance, 4),
        reach_fraction_of_arm=round(distance / arm_m, 4),
        shoulder_displacement_m=_vec(gh[b.offset] - gh[b.onset]),
        movement_time_s=round(movement_time, 3),
        peak_speed_m_s=round(b.peak_speed_m_s, 4),
        time_to_peak_s=round(to_peak, 3),
        time_to_peak_fraction=round(to_peak / movement_time, 4) if movement_time > 0 else 0.0,
        path_length_m=round(length, 4),
        path_straightness=round(straightness, 4),
        max_path_deviation_m=round(deviation, 4),
    )


def _scalars(t: TrialReachGeometry) -> dict[str, float]:
    d = t.model_dump()
    out = {k: float(d[k]) for k in SUMMARY_METRICS if k in d}
    for name in ("start", "target"):
        for axis, v in zip("xyz", d[f"{name}_m"], strict=True):
            out[f"{name}_{axis}_m"] = float(v)
    return out


def subject_geometry(
    rec: SubjectRecording, table_lengths_m: Mapping[str, float] | None = None, faces_other_way: bool = False
) -> SubjectReachGeometry:
    """One subject's geometry; ``table_lengths_m`` ({"upper_arm_m", "forearm_m"} from ADLinfo.xlsx) is only
    reported beside the landmark lengths."""
    lengths = rec.segment_lengths_m()
    trials = [g for t in rec.trials if (g := trial_geometry(t, lengths["arm_m"])) is not None]
    by_task: dict[str, list[dict[str, float]]] = defaultdict(list)
    for g in trials:
        by_task[g.task].append(_scalars(g))
    medians = {
        task: {k: round(float(np.median([r[k] for r in rows])), 4) for k in SUMMARY_METRICS}
        for task, rows in sorted(by_task.items())
    }
    fr, gh = rec.frame, rec.glenohumeral
    table = dict(table_lengths_m or {})
    return SubjectReachGeometry(
        subject=rec.subject,
        static_file=f"{rec.static_path.parent.name}/{rec.static_path.name}",
        frame=LabToThorax(
            rotation=tuple(_vec(row) for row in fr.rotation),
            up_axis_lab=fr.up_axis_lab,
            forward_axis_lab=fr.forward_axis_lab,
            forward_off_axis_deg=round(fr.forward_off_axis_deg, 2),
            table_tilt_deg=None if fr.table_tilt_deg is None else round(fr.table_tilt_deg, 2),
            faces_other_way=faces_other_way,
        ),
        glenohumeral=GlenohumeralInfo(
            method=gh.method,
            score_median_residual_m=None
            if gh.score_median_residual_m is None
            else round(gh.score_median_residual_m, 4),
            score_to_offset_m=None if gh.score_to_offset_m is None else round(gh.score_to_offset_m, 4),
            frames_used=gh.frames_used,
            note=gh.note,
        ),
        segment_lengths=SegmentLengths(
            **{k: round(v, 4) for k, v in lengths.items()},
            table_upper_arm_m=table.get("upper_arm_m"),
            table_forearm_m=table.get("forearm_m"),
        ),
        trials=trials,
        medians=medians,
    )


def population_stats(subjects: Sequence[SubjectReachGeometry]) -> list[PopulationStat]:
    """Median, quartiles and range over subjects of each subject's median, per task and metric."""
    out = []
    tasks = sorted({t for s in subjects for t in s.medians})
    for task in tasks:
        for metric in SUMMARY_METRICS:
            values = np.array([s.medians[task][metric] for s in subjects if task in s.medians])
            if not len(values):
                continue
            q25, med, q75 = np.percentile(values, [25, 50, 75])
            out.append(
                PopulationStat(
                    task=task,
                    metric=metric,
                    n_subjects=len(values),
                    median=round(float(med), 4),
                    q25=round(float(q25), 4),
                    q75=round(float(q75), 4),
                    min=round(float(values.min()), 4),
                    max=round(float(values.max()), 4),
                )
            )
    return out


def reach_geometry(
    recordings: Sequence[SubjectRecording],
    source: str,
    table_lengths_m: Mapping[str, Mapping[str, float]] | None = None,
    problems: Sequence[str] = (),
) -> ReachGeometry:
    """The artifact over all subjects. A subject facing the other way is one whose forward laboratory axis is
    the opposite of the most common one in this run (reported, it is handled by its own thorax frame)."""
    axes = [r.frame.forward_axis_lab for r in recordings]
    common = max(set(axes), key=axes.count) if axes else None
    opposite = None if common is None else ("-" if common[0] == "+" else "+") + common[1]
    subjects = [
        subject_geometry(r, (table_lengths_m or {}).get(r.subject), r.frame.forward_axis_lab == opposite)
        for r in recordings
    ]
    return ReachGeometry(
        source=source,
        settings={
            "onset_fraction_of_peak_speed": ONSET_FRACTION_OF_PEAK,
            "lowpass_cutoff_hz": LOWPASS_CUTOFF_HZ,
            "max_fill_gap_frames": float(MAX_FILL_GAP_FRAMES),
            "max_cluster_residual_m": MAX_CLUSTER_RESIDUAL_M,
            "max_reach_heading_error_deg": MAX_REACH_HEADING_ERROR_DEG,
        },
        subjects=subjects,
        population=population_stats(subjects),
        problems=list(problems),
    )
