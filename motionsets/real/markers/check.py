"""``python -m motionsets.real.markers check``: the UE_ADL angle files checked against the marker recordings
behind them, written as a :class:`schemas.reach_geometry.MarkerCheckReport` (JSON).

Per subject: the alignment of each marker trial with its angle file (the lag that best correlates the file's
finger velocity with the marker fingertip speed), the elbow flexion from the landmarks against the file's
(r, sign, slope, offset, RMSE; and the offset left once the file's zero is taken as the subject's static
posture), and the median distance between forward kinematics of the file's angles (converted from
``--convention``, with the subject's landmark segment lengths) and the measured elbow, wrist and fingertip
relative to the shoulder centre. Then ``convention_fit``: ``ue-adl-v2`` on the same frames, leave-subject-out
(:mod:`.convention_check`: its rotation sequences against the clusters, its forward kinematics with each
reference geometry). Medians over subjects close the report; the measured reach geometry (:mod:`.geometry`) is
part of it. Nothing is fitted to a subject's angle files: every subject's geometry comes from its own marker
files, the population's from the other subjects of the run, so the command runs unchanged on subjects this
project never saw.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from motionsets.conventions import UE_ADL_CONVENTION, UE_ADL_V2_REFERENCE, mean_reference
from motionsets.paths import ue_adl_dir
from motionsets.real.errors import ImportProblem, RealDataImportError
from motionsets.real.markers.angles import MIN_ALIGNMENT_R, align_to_angle_file, elbow_flexion_deg, pearson_r
from motionsets.real.markers.clusters import FINGERTIP, static_landmarks
from motionsets.real.markers.convention_check import (
    FIT_METHOD,
    FK_VARIANTS,
    AlignedTrial,
    check_convention,
    population_references,
)
from motionsets.real.markers.files import find_subject_files, ue_adl_markers_dir
from motionsets.real.markers.geometry import reach_geometry
from motionsets.real.markers.kinematics import forward_kinematics_m
from motionsets.real.markers.shoulder import GH_LANDMARK
from motionsets.real.markers.subject import SubjectRecording, load_subject
from motionsets.real.ue_adl import SubjectInfo, read_subjects, read_trial, trial_files
from schemas import dump_json
from schemas.reach_geometry import (
    ElbowFlexionCheck,
    ForwardKinematicsCheck,
    MarkerCheckReport,
    ReachGeometry,
    SubjectCheck,
)

__all__ = [
    "CheckConfig",
    "check_subject",
    "format_check_table",
    "format_geometry_table",
    "load_recordings",
    "run",
    "run_geometry",
]

_FK_POINTS = ("elbow_centre", "wrist_centre", FINGERTIP)


class CheckConfig(BaseModel):
    """Configuration of ``python -m motionsets.real.markers check`` (field descriptions are the CLI help)."""

    model_config = ConfigDict(extra="forbid")

    markers_dir: str | None = Field(
        default=None, description="marker recordings (default $MOTIONSETS_UE_ADL_MARKERS_DIR)"
    )
    angles_dir: str | None = Field(
        default=None,
        description="UE_ADLdatabase angle files and ADLinfo.xlsx (default $MOTIONSETS_UE_ADL_DIR)",
    )
    out: str = Field(default="marker_check.json", description="where to write the report (JSON)")
    convention: str = Field(default=UE_ADL_CONVENTION, description="angle convention of the angle files")


def _r(x: float, nd: int = 4) -> float:
    return round(float(x), nd)


def check_subject(
    rec: SubjectRecording,
    angle_files: Mapping[str, Path],
    subjects: Mapping[str, SubjectInfo],
    convention: str,
    problems: list[ImportProblem],
) -> tuple[SubjectCheck | None, list[AlignedTrial]]:
    """The check of one subject (None when none of its trials could be matched with an angle file), and its
    trials aligned with their angle files."""
    lengths = rec.segment_lengths_m()
    static_flexion = float(
        elbow_flexion_deg({k: v[None] for k, v in static_landmarks(rec.calibration).items()})[0]
    )
    ours, theirs, alignment_r, lags = [], [], [], []
    aligned: list[AlignedTrial] = []
    fk_dist: dict[str, list[np.ndarray]] = {p: [] for p in _FK_POINTS}
    for t in rec.trials:
        f = t.file
        name = f"{f.subject}{f.task_code}{f.side[0].upper()}{f.trial}angles.csv"
        path = angle_files.get(name)
        if path is None:
            problems.append(ImportProblem.at(f.path, f"no angle file {name} to compare with"))
            continue
        episode = read_trial(path, subjects, problems)
        if episode is None:
            continue
        n = len(episode.channels["elbow_flexion_deg"])
        start, r = align_to_angle_file(t.fingertip_speed_m_s, episode.channels["finger_speed"])
        if start < 0 or not r >= MIN_ALIGNMENT_R:
            problems.append(
                ImportProblem.at(
                    path, f"cannot align with {f.path.name}: best finger-speed correlation r = {r:.3f}"
                )
            )
            continue
        seg = slice(start, start + n)
        lm = {k: v[seg] for k, v in t.thorax_m.items()}
        if any(np.isnan(v).any() for v in lm.values()):
            problems.append(
                ImportProblem.at(f.path, f"landmarks missing in frames aligned with {name}; left out")
            )
            continue
        alignment_r.append(r)
        aligned.append(AlignedTrial(trial=t, channels=episode.channels, start=start))
        if t.bounds is not None:
            lags.append(start - t.bounds.onset)
        ours.append(elbow_flexion_deg(lm))
        theirs.append(np.asarray(episode.channels["elbow_flexion_deg"], dtype=float))
        fk = forward_kinematics_m(
            episode.channels, convention, lengths["upper_arm_m"], lengths["forearm_m"], lengths["hand_m"]
        )
        for p in _FK_POINTS:
            fk_dist[p].append(np.linalg.norm(fk[p] - (lm[p] - lm[GH_LANDMARK]), axis=1))
    if not ours:
        return None, aligned
    x, y = np.concatenate(ours), np.concatenate(theirs)
    slope = float(np.polyfit(x, y, 1)[0])
    offset = float(np.median(y - x))
    rel = y - (x - static_flexion)
    offset_static = float(np.median(rel))
    elbow = ElbowFlexionCheck(
        n_trials=len(ours),
        n_frames=len(x),
        r=_r(pearson_r(x, y)),
        sign=1 if slope >= 0 else -1,
        slope=_r(slope),
        offset_deg=_r(offset, 2),
        rmse_deg=_r(np.sqrt(np.mean((y - x) ** 2)), 2),
        rmse_after_offset_deg=_r(np.sqrt(np.mean((y - x - offset) ** 2)), 2),
        static_flexion_deg=_r(static_flexion, 2),
        offset_vs_static_deg=_r(offset_static, 2),
        rmse_vs_static_deg=_r(np.sqrt(np.mean(rel**2)), 2),
    )
    fk_check = ForwardKinematicsCheck(
        convention=convention,
        elbow_cm=_r(100 * np.median(np.concatenate(fk_dist["elbow_centre"])), 2),
        wrist_cm=_r(100 * np.median(np.concatenate(fk_dist["wrist_centre"])), 2),
        fingertip_cm=_r(100 * np.median(np.concatenate(fk_dist[FINGERTIP])), 2),
    )
    return (
        SubjectCheck(
            subject=rec.subject,
            n_trials_aligned=len(ours),
            alignment_median_r=_r(np.median(alignment_r)),
            alignment_lag_vs_onset_frames=float(np.median(lags)) if lags else 0.0,
            elbow_flexion=elbow,
            forward_kinematics=fk_check,
        ),
        aligned,
    )


def _medians(checks: list[SubjectCheck]) -> dict[str, float]:
    if not checks:
        return {}
    rows = {
        "elbow_flexion_r": [c.elbow_flexion.r for c in checks],
        "elbow_flexion_offset_deg": [c.elbow_flexion.offset_deg for c in checks],
        "elbow_flexion_rmse_deg": [c.elbow_flexion.rmse_deg for c in checks],
        "elbow_flexion_rmse_after_offset_deg": [c.elbow_flexion.rmse_after_offset_deg for c in checks],
        "elbow_flexion_offset_vs_static_deg": [c.elbow_flexion.offset_vs_static_deg for c in checks],
        "elbow_flexion_rmse_vs_static_deg": [c.elbow_flexion.rmse_vs_static_deg for c in checks],
        "alignment_r": [c.alignment_median_r for c in checks],
    }
    fks = [c.forward_kinematics for c in checks if c.forward_kinematics is not None]
    if fks:
        rows["fk_elbow_cm"] = [f.elbow_cm for f in fks]
        rows["fk_wrist_cm"] = [f.wrist_cm for f in fks]
        rows["fk_fingertip_cm"] = [f.fingertip_cm for f in fks]
    for c in checks:
        if c.convention_fit is None:
            continue
        rows.setdefault("v2_scapula_rotation_error_deg", []).append(
            c.convention_fit.scapula_rotation_error_deg
        )
        rows.setdefault("v2_humerus_rotation_error_deg", []).append(
            c.convention_fit.humerus_rotation_error_deg
        )
        for variant, f in c.convention_fit.forward_kinematics.items():
            for point in ("elbow", "wrist", "fingertip"):
                rows.setdefault(f"fk_v2_{variant}_{point}_cm", []).append(getattr(f, f"{point}_cm"))
    rows["elbow_flexion_r_min"] = rows["elbow_flexion_r"]
    out = {k: _r(np.nanmedian(v)) for k, v in rows.items()}
    out["elbow_flexion_r_min"] = _r(min(rows["elbow_flexion_r"]))
    return out


def load_recordings(markers_dir: Path) -> tuple[list[SubjectRecording], list[ImportProblem]]:
    """Every subject below ``markers_dir`` that can be calibrated, and every problem met (a subject that
    cannot be calibrated is reported and left out; :class:`RealDataImportError` when none can)."""
    files, problems = find_subject_files(markers_dir)
    recordings: list[SubjectRecording] = []
    for s in files.values():
        if s.static is None:
            continue  # reported by find_subject_files
        try:
            rec = load_subject(s)
        except RealDataImportError as err:
            problems.extend(err.problems)
            continue
        problems.extend(rec.problems)
        recordings.append(rec)
    if not recordings:
        raise RealDataImportError(
            problems or [ImportProblem.at(markers_dir, "no subject with a static trial")], "marker recordings"
        )
    return recordings, problems


def run_geometry(markers_dir: str | None, out: str | None) -> ReachGeometry:
    """The reach geometry alone (no angle files needed); written to ``out`` when given."""
    root = ue_adl_markers_dir(markers_dir)
    recordings, problems = load_recordings(root)
    geometry = reach_geometry(recordings, root.name, None, [str(p) for p in problems])
    if out is not None:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        Path(out).write_text(dump_json(geometry), encoding="utf-8")
    return geometry


def run(config: CheckConfig) -> MarkerCheckReport:
    """Run the check and write ``config.out``; returns the report."""
    markers_dir = ue_adl_markers_dir(config.markers_dir)
    angles_dir = ue_adl_dir(config.angles_dir)
    recordings, problems = load_recordings(markers_dir)
    subjects = read_subjects(angles_dir, problems)
    angle_files = {p.name: p for p in trial_files(angles_dir)}
    results = [
        (rec, *check_subject(rec, angle_files, subjects, config.convention, problems)) for rec in recordings
    ]
    table = {
        s: {"upper_arm_m": info.upper_arm_m("right"), "forearm_m": info.forearm_m("right")}
        for s, info in subjects.items()
    }
    own = population_references(recordings)
    checks = []
    for rec, c, aligned in results:
        if c is None:
            continue
        rest = [ref for name, ref in own.items() if name != rec.subject]
        others = mean_reference(rest) if rest else UE_ADL_V2_REFERENCE
        info = subjects.get(rec.subject)
        lengths = None if info is None else {**table[rec.subject], "hand_m": info.hand_m}
        fit = check_convention(rec, aligned, own[rec.subject], others, lengths)
        checks.append(c.model_copy(update={"convention_fit": fit}))
    geometry = reach_geometry(recordings, markers_dir.name, table, [str(p) for p in problems])
    report = MarkerCheckReport(
        markers_dir=str(markers_dir),
        angles_dir=str(angles_dir),
        subjects=checks,
        median=_medians(checks),
        reach_geometry=geometry,
        problems=[str(p) for p in problems],
        fit_method=FIT_METHOD,
        fk_variants=FK_VARIANTS,
        population_reference=mean_reference(list(own.values())).as_dict() if own else None,
    )
    out = Path(config.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(dump_json(report), encoding="utf-8")
    return report


def format_geometry_table(geometry: ReachGeometry) -> str:
    """A text table: per subject and task, the subject's forward laboratory axis and its median start and target
    (cm, thorax frame from the shoulder centre), table height below the shoulder, reach as a fraction of the
    arm, movement time, peak speed and its timing, path length / chord; then the population's spread."""
    head = (
        f"{'subject':8} {'task':13} {'fwd':>3} {'start x,y,z cm':>17} {'target x,y,z cm':>17} {'table cm':>8} "
        f"{'reach/arm':>9} {'MT s':>5} {'peak m/s':>8} {'t_pk/MT':>7} {'path/chord':>10}"
    )
    lines = [head, "-" * len(head)]

    def xyz(m: Mapping[str, float], name: str) -> str:
        return ",".join(f"{100 * m[f'{name}_{a}_m']:5.1f}" for a in "xyz")

    for s in geometry.subjects:
        for task, m in s.medians.items():
            lines.append(
                f"{s.subject:8} {task:13} {s.frame.forward_axis_lab:>3} {xyz(m, 'start'):>17} "
                f"{xyz(m, 'target'):>17} {100 * m['table_below_shoulder_m']:8.1f} "
                f"{m['reach_fraction_of_arm']:9.2f} {m['movement_time_s']:5.2f} {m['peak_speed_m_s']:8.2f} "
                f"{m['time_to_peak_fraction']:7.2f} {m['path_straightness']:10.2f}"
            )
    lines += ["", "population: median [q25, q75] (min - max) of the subjects' medians"]
    for p in geometry.population:
        lines.append(
            f"  {p.task:13} {p.metric:24} {p.median:8.3f} [{p.q25:.3f}, {p.q75:.3f}] ({p.min:.3f} - {p.max:.3f})"
        )
    return "\n".join(lines)


def format_check_table(report: MarkerCheckReport) -> str:
    """A text table of the check per subject, and the medians over subjects."""
    head = (
        f"{'subject':8} {'align r':>7} {'elbow r':>7} {'sign':>4} {'offset':>7} {'off-static':>10} "
        f"{'rmse-off':>8} {'FK elbow cm':>11} {'wrist':>6} {'tip':>6} | v2 elbow/wrist/tip cm: "
        f"{'population':>16} {'static':>16} {'subject':>16}"
    )
    lines = [head, "-" * len(head)]
    for c in report.subjects:
        e, fk = c.elbow_flexion, c.forward_kinematics
        v2 = c.convention_fit.forward_kinematics if c.convention_fit is not None else {}

        def cells(name: str, v2: dict = v2) -> str:
            f = v2.get(name)
            return "-" if f is None else f"{f.elbow_cm:.1f}/{f.wrist_cm:.1f}/{f.fingertip_cm:.1f}"

        lines.append(
            f"{c.subject:8} {c.alignment_median_r:7.3f} {e.r:7.4f} {e.sign:4d} {e.offset_deg:7.1f} "
            f"{e.offset_vs_static_deg:10.1f} {e.rmse_after_offset_deg:8.2f} "
            f"{fk.elbow_cm:11.1f} {fk.wrist_cm:6.1f} {fk.fingertip_cm:6.1f} |                       "
            f"{cells('population'):>16} {cells('static'):>16} {cells('subject'):>16}"
        )
    lines.append("median over subjects: " + ", ".join(f"{k} {v:g}" for k, v in report.median.items()))
    return "\n".join(lines)
