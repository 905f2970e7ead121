"""One subject, from files to landmarks in its thorax frame: static calibration, glenohumeral centre, lab ->
thorax frame, landmarks of every reaching trial, movement onset and offset. Each step's problems (with file,
line or frames) are collected; a bad trial is left out and the others are kept."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from motionsets.real.errors import ImportProblem, RealDataImportError
from motionsets.real.markers.clusters import (
    FINGERTIP,
    LandmarkTrajectories,
    StaticCalibration,
    calibrate,
    fit_rigid,
    reconstruct_landmarks,
)
from motionsets.real.markers.files import MarkerTrialFile, SubjectFiles
from motionsets.real.markers.frames import (
    EXPECTED_REACH_HEADING_DEG,
    MAX_REACH_HEADING_ERROR_DEG,
    ThoraxFrame,
    heading_deg,
    lab_up_axis,
    thorax_frame,
)
from motionsets.real.markers.model import (
    CLUSTERS,
    FINGERTIP_MARKER,
    HAND_CLUSTER,
    LANDMARKS,
    SHOULDER_CLUSTER,
    UPPER_ARM_CLUSTER,
)
from motionsets.real.markers.motion import MovementBounds, lowpass, movement_bounds, speed_m_s
from motionsets.real.markers.shoulder import GH_LANDMARK, GlenohumeralEstimate, estimate_glenohumeral_centre
from motionsets.real.vicon import Trajectories, read_trajectories

__all__ = ["SubjectRecording", "TrialLandmarks", "load_subject"]

#: What every reaching trial must hold: the clusters that carry a landmark (the glenohumeral centre rides on
#: the acromion cluster) and the fingertip; checked up front so that one message lists every missing marker.
_TRIAL_MARKERS: tuple[str, ...] = (
    *[m for c in sorted({c for c, _ in LANDMARKS.values()} | {SHOULDER_CLUSTER}) for m in CLUSTERS[c]],
    FINGERTIP_MARKER,
)


@dataclass(frozen=True)
class TrialLandmarks:
    """One trial's landmarks. ``thorax_m[name]`` (T, 3): thorax frame, metres, relative to ``origin_lab_m``
    (the glenohumeral centre at rest before onset), low-passed at 10 Hz as the database's angle files.
    ``rotation_thorax[cluster]`` (T, 3, 3): each fitted cluster's rotation since the static trial in thorax
    axes (not filtered). ``bounds``: onset / peak / offset of the fingertip speed (None: no movement found)."""

    file: MarkerTrialFile
    lab: LandmarkTrajectories
    thorax_m: dict[str, np.ndarray]
    origin_lab_m: np.ndarray
    fingertip_speed_m_s: np.ndarray
    bounds: MovementBounds | None
    reach_heading_deg: float | None
    direction_ok: bool
    rotation_thorax: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def rate_hz(self) -> float:
        return self.lab.rate_hz


@dataclass
class SubjectRecording:
    subject: str
    static_path: Path
    calibration: StaticCalibration
    glenohumeral: GlenohumeralEstimate
    frame: ThoraxFrame
    trials: list[TrialLandmarks]
    problems: list[ImportProblem] = field(default_factory=list)

    def segment_lengths_m(self) -> dict[str, float]:
        """Upper arm (GH -> elbow centre), forearm (elbow -> wrist centre), hand (wrist centre -> fingertip)
        from the static trial's landmarks, and their sum (the arm's length to the fingertip)."""
        lm = self.calibration.landmark_static_m
        tip = self.calibration.marker_static_m[FINGERTIP_MARKER]
        upper = float(np.linalg.norm(lm["elbow_centre"] - lm[GH_LANDMARK]))
        fore = float(np.linalg.norm(lm["wrist_centre"] - lm["elbow_centre"]))
        hand = float(np.linalg.norm(tip - lm["wrist_centre"]))
        return {"upper_arm_m": upper, "forearm_m": fore, "hand_m": hand, "arm_m": upper + fore + hand}


def _fingertip_motion(trial: Trajectories) -> tuple[np.ndarray, np.ndarray, MovementBounds | None]:
    tip = lowpass(trial.positions_m[FINGERTIP_MARKER], trial.rate_hz)
    speed = speed_m_s(tip, trial.rate_hz)
    return tip, speed, movement_bounds(speed)


def load_subject(files: SubjectFiles) -> SubjectRecording:
    """Everything of one subject (see the module doc). Raises :class:`RealDataImportError` when the subject
    cannot be calibrated at all (static trial missing or unreadable, or lacking a marker it needs)."""
    if files.static is None:
        folder = files.trials[0].path.parent if files.trials else Path(files.subject)
        raise RealDataImportError(
            [
                ImportProblem.at(
                    folder / f"{files.subject}_static.csv", f"static trial of {files.subject} missing"
                )
            ],
            f"subject {files.subject}",
        )
    problems: list[ImportProblem] = []
    static = read_trajectories(files.static)
    calibration = calibrate(static)
    readable: list[tuple[MarkerTrialFile, Trajectories]] = []
    for f in files.trials:
        try:
            trial = read_trajectories(f.path)
            trial.require(_TRIAL_MARKERS, "the landmarks of a reach")
        except RealDataImportError as err:
            problems.extend(err.problems)
            continue
        for gap in trial.unfilled_gaps():
            if gap.marker in _TRIAL_MARKERS:
                problems.append(ImportProblem.at(f.path, str(gap), gap.first_line))
        readable.append((f, trial))

    motion = [_fingertip_motion(t) for _, t in readable]
    rest = [tip[[b.onset, b.offset]] for tip, _, b in motion if b is not None]
    shoulder_static = calibration.cluster_reference_m[SHOULDER_CLUSTER].mean(axis=0)
    up, up_name, tilt = lab_up_axis(np.concatenate(rest) if rest else np.empty((0, 3)), shoulder_static)

    def poses(cluster: str, t: Trajectories):
        markers = np.stack([t.positions_m[m] for m in CLUSTERS[cluster]], axis=1)
        return fit_rigid(calibration.cluster_reference_m[cluster], markers)

    dynamic = [t for _, t in readable]
    gh = estimate_glenohumeral_centre(
        calibration,
        up,
        [poses(SHOULDER_CLUSTER, t) for t in dynamic],
        [poses(UPPER_ARM_CLUSTER, t) for t in dynamic],
    )
    calibration = calibration.with_landmark(GH_LANDMARK, SHOULDER_CLUSTER, gh.position_m)
    frame = thorax_frame(calibration, up, up_name, tilt)

    trials = []
    for (f, trial), (_, speed, bounds) in zip(readable, motion, strict=True):
        try:
            lab = reconstruct_landmarks(calibration, trial, optional_clusters=(HAND_CLUSTER,))
        except RealDataImportError as err:
            problems.extend(err.problems)
            continue
        problems.extend(lab.problems)
        rest_end = bounds.onset if bounds is not None else 0
        origin = np.nanmedian(lab.positions_m[GH_LANDMARK][: rest_end + 1], axis=0)
        thorax = {
            name: lowpass(frame.to_thorax(p, origin), trial.rate_hz) for name, p in lab.positions_m.items()
        }
        heading, ok = None, True
        if bounds is None:
            problems.append(ImportProblem.at(f.path, "no movement of the fingertip found"))
            ok = False
        else:
            tip = thorax[FINGERTIP]
            heading = heading_deg(tip[bounds.offset] - tip[bounds.onset])
            expected = EXPECTED_REACH_HEADING_DEG[f.task]
            error = (heading - expected + 180.0) % 360.0 - 180.0
            if abs(error) > MAX_REACH_HEADING_ERROR_DEG:
                ok = False
                problems.append(
                    ImportProblem.at(
                        f.path,
                        f"reach direction disagrees with the static trial ({files.static.name}): heading "
                        f"{heading:.0f} deg in its thorax frame, {f.task} expects {expected:.0f} +- "
                        f"{MAX_REACH_HEADING_ERROR_DEG:.0f} deg (frames {trial.frames[bounds.onset]}-"
                        f"{trial.frames[bounds.offset]})",
                        trial.line_of(bounds.onset),
                    )
                )
        trials.append(
            TrialLandmarks(
                file=f,
                lab=lab,
                thorax_m=thorax,
                origin_lab_m=origin,
                fingertip_speed_m_s=speed,
                bounds=bounds,
                reach_heading_deg=heading,
                direction_ok=ok,
                rotation_thorax={
                    c: np.einsum("ij,tjk,lk->til", frame.rotation, r, frame.rotation)
                    for c, r in lab.rotation.items()
                },
            )
        )
    return SubjectRecording(
        subject=files.subject,
        static_path=files.static,
        calibration=calibration,
        glenohumeral=gh,
        frame=frame,
        trials=trials,
        problems=problems,
    )
