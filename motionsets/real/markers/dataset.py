"""The episodes of the ``ue-adl-markers`` Real dataset: the measured landmarks of every reaching trial in the
subject's thorax frame, whole (rest to rest, split ``whole``) and cut frame by frame like the matching
``*angles.csv`` episode of ``ue-adl`` (split ``aligned``, same episode id), with the joint angles measured from
the landmarks in the simulator's convention.

Alignment: the angle file's first row is the marker frame where the file's "Finger Velocity" correlates best
with the marker fingertip speed (:func:`motionsets.real.markers.angles.align_to_angle_file`); the lab's cut
starts a few frames before our own 3 %-of-peak onset (median -4 frames in UE_ADL: its velocity is not ours).
The elbow flexion from the landmarks, matched the same way, lands within 3 frames of it in every UE_ADL trial
(tested).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from motionsets import conventions as cv
from motionsets.channels import (
    ELBOW_CENTRE_POS,
    INDEX_FINGERTIP_POS,
    JOINT_ANGLE_CHANNELS,
    SHOULDER_CENTRE_POS,
    STANDARD_CHANNELS,
    TIME,
    WRIST_CENTRE_POS,
)
from motionsets.episode import Episode
from motionsets.real.errors import ImportProblem
from motionsets.real.markers.angles import MIN_ALIGNMENT_R, align_to_angle_file
from motionsets.real.markers.clusters import FINGERTIP
from motionsets.real.markers.model import HAND_CLUSTER
from motionsets.real.markers.motion import lowpass
from motionsets.real.markers.reference import forearm_frames, humerus_frames
from motionsets.real.markers.shoulder import GH_LANDMARK
from motionsets.real.markers.subject import SubjectRecording, TrialLandmarks
from motionsets.real.ue_adl import SubjectInfo, read_trial
from schemas import ChannelSpec, EpisodeMeta

__all__ = [
    "ALIGNED_SPLIT",
    "ANGLE_FILE_NAME",
    "CHANNELS",
    "MEASURED_ANGLE_CHANNELS",
    "WHOLE_SPLIT",
    "TrialEpisodes",
    "channel_specs",
    "measured_angles_deg",
    "trial_episodes",
]

WHOLE_SPLIT = "whole"
ALIGNED_SPLIT = "aligned"
#: Landmark -> channel, proximal to distal.
CHANNELS: dict[str, str] = {
    GH_LANDMARK: SHOULDER_CENTRE_POS,
    "elbow_centre": ELBOW_CENTRE_POS,
    "wrist_centre": WRIST_CENTRE_POS,
    FINGERTIP: INDEX_FINGERTIP_POS,
}
#: The arm angles measured from the landmarks and the hand cluster, in the simulator's convention.
MEASURED_ANGLE_CHANNELS: tuple[str, ...] = JOINT_ANGLE_CHANNELS
ANGLE_FILE_NAME = "{subject}{task}{side}{trial}angles.csv"
_RATE_HZ = 100.0


def channel_specs() -> list[ChannelSpec]:
    """The dataset's channels: time, the four landmarks, the seven measured angles."""
    measured = "measured from the landmarks (humerus: shoulder centre, epicondyles; forearm: styloids)"
    how = dict.fromkeys(MEASURED_ANGLE_CHANNELS, measured)
    hand = (
        "measured from the hand cluster against the humerus and the forearm axis (extra.pronation_from; the "
        "forearm cluster follows little of the radius' rotation; the static trial's wrist taken as straight)"
    )
    how.update(dict.fromkeys(("forearm_pronation_deg", "wrist_flexion_deg", "wrist_deviation_deg"), hand))
    out = [ChannelSpec(name=TIME, unit="s", description="time since the episode's first frame (100 Hz)")]
    out += [STANDARD_CHANNELS[c] for c in CHANNELS.values()]
    for name in MEASURED_ANGLE_CHANNELS:
        std = STANDARD_CHANNELS[name]
        out.append(std.model_copy(update={"description": f"{std.description}; {how[name]}"}))
    return out


def measured_angles_deg(
    landmarks: Mapping[str, np.ndarray], hand: np.ndarray | None = None
) -> dict[str, np.ndarray]:
    """The seven arm angles (deg) of landmarks (T, 3) in the thorax frame, simulator convention
    (:func:`motionsets.conventions.sim_angles_of_segments`): the humerus and forearm frames of :mod:`.reference`
    and ``hand`` (T, 3, 3: the static forearm frame carried by the hand cluster). The pronation is the hand's:
    the forearm cluster sits on soft tissue that follows little of the radius' rotation (in UE_ADL, hands flat
    on the table read 4-46 deg of pronation from the forearm cluster, 64-94 deg from the hand cluster).
    Without ``hand`` the forearm frame stands in for it (wrist angles 0)."""
    humerus = humerus_frames(landmarks)
    forearm = forearm_frames(landmarks)
    return cv.sim_angles_of_segments(humerus, forearm, forearm if hand is None else hand)


@dataclass(frozen=True)
class TrialEpisodes:
    """One trial's episodes: ``whole`` (None when it cannot be stored) and ``aligned`` (None without a
    matching angle file), and the alignment (first marker frame of the file, r)."""

    whole: Episode | None
    aligned: Episode | None
    start: int
    alignment_r: float


def _finite_run(values: list[np.ndarray], must_cover: tuple[int, int]) -> slice | None:
    """The longest run of frames where every array is finite, if it covers ``must_cover`` (inclusive)."""
    ok = np.ones(len(values[0]), dtype=bool)
    for v in values:
        ok &= np.isfinite(v.reshape(len(v), -1)).all(axis=1)
    d = np.diff(np.concatenate([[0], ok.astype(np.int8), [0]]))
    runs = list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1), strict=True))
    if not runs:
        return None
    a, b = max(runs, key=lambda r: r[1] - r[0])
    return slice(int(a), int(b)) if a <= must_cover[0] and must_cover[1] < b else None


def _hand_frames(t: TrialLandmarks, forearm_static: np.ndarray) -> np.ndarray | None:
    """The static forearm frame carried by the hand cluster (T, 3, 3), low-passed like the landmarks."""
    r = t.rotation_thorax.get(HAND_CLUSTER)
    if r is None:
        return None
    smooth = lowpass(r.reshape(len(r), 9), t.rate_hz).reshape(r.shape)
    u, _, vt = np.linalg.svd(smooth @ forearm_static)  # the nearest rotation again after the filter
    return u @ vt


def _channels(t: TrialLandmarks, frames: slice, hand: np.ndarray | None) -> dict[str, np.ndarray]:
    lm = {k: v[frames] for k, v in t.thorax_m.items()}
    out = {TIME: np.arange(len(lm[GH_LANDMARK])) / t.rate_hz}
    out.update({channel: lm[name] for name, channel in CHANNELS.items()})
    out.update(measured_angles_deg(lm, None if hand is None else hand[frames]))
    return out


def _meta(t: TrialLandmarks, rec: SubjectRecording, episode_id: str, extra: dict) -> EpisodeMeta:
    f = t.file
    return EpisodeMeta(
        episode_id=episode_id,
        task=f.task,
        subject=f.subject,
        side=f.side,
        trial=f.trial,
        source="real",
        extra={
            "file": f"{f.path.parent.name}/{f.path.name}",
            "task_code": f.task_code,
            "lab_forward_axis": rec.frame.forward_axis_lab,
            "pronation_from": "hand cluster" if HAND_CLUSTER in t.rotation_thorax else "forearm cluster",
            **extra,
        },
    )


def trial_episodes(
    rec: SubjectRecording,
    t: TrialLandmarks,
    angle_files: Mapping[str, Path],
    subjects: Mapping[str, SubjectInfo],
    problems: list[ImportProblem],
    forearm_static: np.ndarray,
) -> TrialEpisodes:
    """The episodes of one trial (see :class:`TrialEpisodes`); every reason to leave one out is a problem.
    ``forearm_static``: the subject's forearm frame in its static trial (thorax frame)."""
    f = t.file
    if t.bounds is None or not t.direction_ok:
        return TrialEpisodes(None, None, -1, float("nan"))  # reported by load_subject
    hand = _hand_frames(t, forearm_static)
    values = [t.thorax_m[name] for name in (*CHANNELS, "lateral_epicondyle", "medial_epicondyle")]
    values += [t.thorax_m[name] for name in ("radial_styloid", "ulnar_styloid")]
    if hand is not None:
        values.append(hand)
    run = _finite_run(values, (t.bounds.onset, t.bounds.offset))
    if run is None:
        problems.append(ImportProblem.at(f.path, "landmarks missing during the movement: no whole episode"))
        return TrialEpisodes(None, None, -1, float("nan"))
    if run != slice(0, len(values[0])):
        problems.append(
            ImportProblem.at(
                f.path,
                f"landmarks missing outside frames {run.start}-{run.stop - 1}: the whole episode is cut",
            )
        )
    b = t.bounds
    whole_id = f"{f.trial_id}_{WHOLE_SPLIT}"
    start, r, aligned = -1, float("nan"), None
    name = ANGLE_FILE_NAME.format(subject=f.subject, task=f.task_code, side=f.side[0].upper(), trial=f.trial)
    path = angle_files.get(name)
    if path is None:
        problems.append(ImportProblem.at(f.path, f"no angle file {name}: whole episode only"))
    elif (ep := read_trial(path, subjects, problems)) is not None:
        n = len(ep.channels["elbow_flexion_deg"])
        start, r = align_to_angle_file(t.fingertip_speed_m_s, ep.channels["finger_speed"])
        if start < 0 or not r >= MIN_ALIGNMENT_R:
            problems.append(ImportProblem.at(path, f"cannot align with {f.path.name}: best r = {r:.3f}"))
            start = -1
        elif start < run.start or start + n > run.stop:
            problems.append(
                ImportProblem.at(path, "landmarks missing in the aligned frames: no aligned episode")
            )
            start = -1
        else:
            aligned = Episode(
                meta=_meta(
                    t,
                    rec,
                    ep.meta.episode_id,
                    {
                        "angle_file": str(ep.meta.extra["file"]),
                        "whole_episode_id": whole_id,
                        "start_frame_in_whole": start - run.start,
                        "alignment_r": round(r, 4),
                    },
                ),
                channels=_channels(t, slice(start, start + n), hand),
            )
    whole = Episode(
        meta=_meta(
            t,
            rec,
            whole_id,
            {
                "first_file_frame": int(t.lab.frames[run.start]),
                "onset_frame": b.onset - run.start,
                "peak_frame": b.peak - run.start,
                "offset_frame": b.offset - run.start,
                "peak_speed_m_s": round(b.peak_speed_m_s, 4),
                "aligned_start_frame": start - run.start if start >= 0 else -1,
                "alignment_r": round(r, 4) if start >= 0 else -1.0,
            },
        ),
        channels=_channels(t, run, hand),
    )
    return TrialEpisodes(whole, aligned, start, r)
