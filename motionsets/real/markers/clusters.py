"""Calibrated anatomical systems: rigid cluster poses by least squares (Kabsch/SVD), calibrated on the static
trial, carry the anatomical landmarks through every frame of a trial.

The technique (Cappozzo et al. 1995, "Position and orientation in space of bones during movement: anatomical
frame definition and determination", Clin Biomech 10:171-178): in the static trial each landmark is expressed
relative to a cluster of markers on the same segment; in a trial the cluster's rigid pose, fitted to its
visible markers (Kabsch 1976 / Arun et al. 1987, least squares by SVD), puts the landmark back. The fit's
residual says how far the cluster deformed: skin motion is a few millimetres, a swapped or mislabelled marker
centimetres, so a frame with a residual above :data:`MAX_CLUSTER_RESIDUAL_M` is reported and its landmarks left
NaN rather than trusted.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from motionsets.real.errors import ImportProblem, RealDataImportError
from motionsets.real.markers.model import CLUSTERS, FINGERTIP_MARKER, LANDMARKS, STATIC_MARKERS
from motionsets.real.vicon import Trajectories

__all__ = [
    "FINGERTIP",
    "MAX_CLUSTER_RESIDUAL_M",
    "MIN_CLUSTER_MARKERS",
    "LandmarkTrajectories",
    "RigidPoses",
    "StaticCalibration",
    "calibrate",
    "fit_rigid",
    "reconstruct_landmarks",
]

#: RMS distance (m) between a cluster's markers and its fitted rigid pose above which a frame is not trusted.
#: The UE_ADL reaching trials stay below 6 mm in every frame; a marker swap in a 4-marker cluster gives several cm.
MAX_CLUSTER_RESIDUAL_M = 0.010
#: A rigid pose needs three non-collinear markers.
MIN_CLUSTER_MARKERS = 3
#: Name of the measured fingertip in :class:`LandmarkTrajectories`.
FINGERTIP = "fingertip"


@dataclass(frozen=True)
class RigidPoses:
    """Per frame, the rigid motion taking a cluster's static marker positions to the current ones:
    ``current ~= rotation @ reference + translation_m``. Frames with fewer than
    :data:`MIN_CLUSTER_MARKERS` visible markers are NaN."""

    rotation: np.ndarray  # (T, 3, 3)
    translation_m: np.ndarray  # (T, 3)
    rms_residual_m: np.ndarray  # (T,)

    def apply(self, points_m: np.ndarray) -> np.ndarray:
        """Static-frame points (..., 3) moved with the cluster: shape (T, ..., 3)."""
        p = np.asarray(points_m, dtype=float)
        moved = np.einsum("tij,...j->t...i", self.rotation, p)
        return moved + self.translation_m.reshape((-1,) + (1,) * (p.ndim - 1) + (3,))


def fit_rigid(reference_m: np.ndarray, current_m: np.ndarray) -> RigidPoses:
    """Least-squares rigid fit (Kabsch/SVD) of ``reference_m`` (N, 3) to each frame of ``current_m`` (T, N, 3),
    using the markers visible in that frame (NaN = not visible). Vectorised over frames."""
    ref = np.asarray(reference_m, dtype=float)
    cur = np.asarray(current_m, dtype=float)
    seen = ~np.isnan(cur).any(axis=-1)  # (T, N)
    w = seen.astype(float)
    n = w.sum(axis=1)
    ok = n >= MIN_CLUSTER_MARKERS
    safe_n = np.where(n > 0, n, 1.0)
    cur0 = np.where(seen[..., None], cur, 0.0)
    ref_c = (w @ ref) / safe_n[:, None]  # centroid of the reference markers visible in each frame
    cur_c = cur0.sum(axis=1) / safe_n[:, None]
    a = ref[None] - ref_c[:, None]
    b = cur0 - cur_c[:, None]
    h = np.einsum("tn,tni,tnj->tij", w, a, b)
    u, _, vt = np.linalg.svd(h)
    v = np.swapaxes(vt, 1, 2)
    ut = np.swapaxes(u, 1, 2)
    d = np.sign(np.linalg.det(v @ ut))  # -1: the best orthogonal fit is a reflection; flip the weakest axis
    d = np.where(d == 0, 1.0, d)
    v[:, :, 2] *= d[:, None]
    rot = v @ ut
    trans = cur_c - np.einsum("tij,tj->ti", rot, ref_c)
    fitted = np.einsum("tij,nj->tni", rot, ref) + trans[:, None]
    err = np.where(seen, np.linalg.norm(cur0 - fitted, axis=-1), 0.0)
    rms = np.sqrt((err**2).sum(axis=1) / safe_n)
    rot[~ok] = np.nan
    trans[~ok] = np.nan
    rms[~ok] = np.nan
    return RigidPoses(rotation=rot, translation_m=trans, rms_residual_m=rms)


@dataclass(frozen=True)
class StaticCalibration:
    """What the static trial fixes: each cluster's marker positions and each landmark's position, all in the
    laboratory frame of the static trial (m). ``landmark_cluster`` says which cluster carries each landmark."""

    path: Path
    subject: str | None
    cluster_reference_m: dict[str, np.ndarray]
    landmark_static_m: dict[str, np.ndarray]
    landmark_cluster: dict[str, str]
    marker_static_m: dict[str, np.ndarray]
    static_rms_residual_m: dict[str, float] = field(default_factory=dict)

    def with_landmark(self, name: str, cluster: str, position_m: np.ndarray) -> StaticCalibration:
        """A copy that also carries ``name`` (static-trial position ``position_m``) on ``cluster``."""
        return replace(
            self,
            landmark_static_m={**self.landmark_static_m, name: np.asarray(position_m, dtype=float)},
            landmark_cluster={**self.landmark_cluster, name: cluster},
        )


def _stack(trial: Trajectories, names: Iterable[str]) -> np.ndarray:
    return np.stack([trial.positions_m[n] for n in names], axis=1)


def calibrate(static: Trajectories) -> StaticCalibration:
    """Calibrate clusters and landmarks on a static trial: each marker's median position over the frames where
    every needed marker is seen. :class:`MissingMarkersError` lists every needed marker the file lacks."""
    static.require(STATIC_MARKERS, "the static calibration")
    all_markers = _stack(static, STATIC_MARKERS)
    complete = ~np.isnan(all_markers).any(axis=(1, 2))
    if not complete.any():
        raise RealDataImportError(
            [ImportProblem.at(static.path, "no frame of the static trial sees every calibration marker")],
            "the static calibration",
        )
    median = np.median(all_markers[complete], axis=0)
    marker_static = {m: median[k] for k, m in enumerate(STATIC_MARKERS)}
    refs = {c: np.stack([marker_static[m] for m in ms]) for c, ms in CLUSTERS.items()}
    residual = {
        c: float(np.nanmax(fit_rigid(refs[c], _stack(static, ms)[complete]).rms_residual_m))
        for c, ms in CLUSTERS.items()
    }
    landmarks = {name: np.mean([marker_static[m] for m in ms], axis=0) for name, (_, ms) in LANDMARKS.items()}
    return StaticCalibration(
        path=static.path,
        subject=static.subject,
        cluster_reference_m=refs,
        landmark_static_m=landmarks,
        landmark_cluster={name: c for name, (c, _) in LANDMARKS.items()},
        marker_static_m=marker_static,
        static_rms_residual_m=residual,
    )


@dataclass(frozen=True)
class LandmarkTrajectories:
    """Landmarks of one trial, laboratory frame (m), shape (T, 3) each, NaN where a cluster could not be fitted
    or deformed; ``rms_residual_m`` per cluster (T,); ``rotation`` per cluster (T, 3, 3): its rigid rotation
    since the static trial (laboratory axes, NaN where not trusted); ``problems`` name the file and frames of
    each such run."""

    path: Path
    rate_hz: float
    frames: np.ndarray
    positions_m: dict[str, np.ndarray]
    rms_residual_m: dict[str, np.ndarray]
    problems: tuple[ImportProblem, ...] = ()
    rotation: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def n_frames(self) -> int:
        return len(self.frames)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    d = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(d == 1).tolist(), np.flatnonzero(d == -1).tolist(), strict=True))


def _culprit(reference_m: np.ndarray, current_m: np.ndarray) -> int:
    """Index of the marker whose removal makes the rest of the cluster fit best over the frames given (a least-
    squares fit spreads one displaced marker's error over all of them, so its own residual does not say which);
    -1 when no single marker explains it (the others still do not fit) or too few markers are left."""
    n = reference_m.shape[0]
    if n - 1 < MIN_CLUSTER_MARKERS:
        return -1
    rest = []
    for k in range(n):
        keep = [j for j in range(n) if j != k]
        rest.append(np.nanmedian(fit_rigid(reference_m[keep], current_m[:, keep]).rms_residual_m))
    best = int(np.nanargmin(rest))
    return best if rest[best] <= MAX_CLUSTER_RESIDUAL_M / 2 else -1


def reconstruct_landmarks(
    calibration: StaticCalibration,
    trial: Trajectories,
    landmarks: Iterable[str] | None = None,
    max_residual_m: float = MAX_CLUSTER_RESIDUAL_M,
    optional_clusters: Iterable[str] = (),
) -> LandmarkTrajectories:
    """Every landmark of ``calibration`` (or those named) through ``trial``, plus the measured fingertip, and
    the rotation of each cluster fitted: those that carry a landmark and the ``optional_clusters`` whose
    markers the trial has (the hand's carries no landmark but orients the wrist).

    Raises :class:`MissingMarkersError` (naming the file and every missing marker) when the trial lacks a
    marker of a cluster it needs or the fingertip marker."""
    names = list(calibration.landmark_static_m) if landmarks is None else list(landmarks)
    needed = sorted({calibration.landmark_cluster[n] for n in names})
    trial.require(
        [m for c in needed for m in CLUSTERS[c]] + [FINGERTIP_MARKER], "the landmark reconstruction"
    )
    extra = [
        c for c in optional_clusters if c not in needed and all(m in trial.positions_m for m in CLUSTERS[c])
    ]
    clusters = needed + sorted(extra)
    rotations: dict[str, np.ndarray] = {}
    positions: dict[str, np.ndarray] = {}
    residuals: dict[str, np.ndarray] = {}
    problems: list[ImportProblem] = []
    for c in clusters:
        markers = _stack(trial, CLUSTERS[c])
        poses = fit_rigid(calibration.cluster_reference_m[c], markers)
        residuals[c] = poses.rms_residual_m
        bad = ~(poses.rms_residual_m <= max_residual_m)  # NaN (too few markers) counts as bad
        rotations[c] = np.where(bad[:, None, None], np.nan, poses.rotation)
        for start, stop in _runs(bad):
            if np.isfinite(poses.rms_residual_m[start:stop]).any():
                culprit = _culprit(calibration.cluster_reference_m[c], markers[start:stop])
                why = (
                    f"rigid-fit residual up to {1000 * np.nanmax(poses.rms_residual_m[start:stop]):.1f} mm "
                    f"(limit {1000 * max_residual_m:.0f} mm)"
                    + (
                        f", marker {CLUSTERS[c][culprit]} off the cluster (swapped or mislabelled?)"
                        if culprit >= 0
                        else ""
                    )
                )
            else:
                why = f"fewer than {MIN_CLUSTER_MARKERS} markers seen"
            problems.append(
                ImportProblem.at(
                    trial.path,
                    f"cluster {c}: frames {trial.frames[start]}-{trial.frames[stop - 1]}: {why}; landmarks left NaN",
                    trial.line_of(start),
                )
            )
        for n in names:
            if calibration.landmark_cluster[n] == c:
                p = poses.apply(calibration.landmark_static_m[n])
                p[bad] = np.nan
                positions[n] = p
    positions[FINGERTIP] = trial.positions_m[FINGERTIP_MARKER].copy()
    return LandmarkTrajectories(
        path=trial.path,
        rate_hz=trial.rate_hz,
        frames=trial.frames,
        positions_m=positions,
        rms_residual_m=residuals,
        problems=tuple(problems),
        rotation=rotations,
    )


def static_landmarks(calibration: StaticCalibration) -> Mapping[str, np.ndarray]:
    """The calibration's landmarks in the static trial (lab frame, m), with the fingertip."""
    return {**calibration.landmark_static_m, FINGERTIP: calibration.marker_static_m[FINGERTIP_MARKER]}
