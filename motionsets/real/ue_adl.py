"""Importer of the UE_ADLdatabase (Huang, San Francisco State University; MIT licence;
https://github.com/MiaH-kin/UE_ADLdatabase) into the ``ue-adl`` Real dataset.

The database: Vicon at 100 Hz, trials trimmed onset to offset (3 % of peak finger velocity) and low-passed at
10 Hz; tasks F (reach forward), A (reach across), D (drink), C (comb hair), left and right arm, 5 trials each;
one CSV per trial, ``<subject><task><side><trial>angles.csv`` (e.g. ``ADL001FR1angles.csv``) in a folder per
subject, and ``ADLinfo.xlsx`` with each subject's height (m), mass (kg), upper-arm and lower-arm lengths (mm)
per side and the hand that started. The data are never copied into this repository: point
``$MOTIONSETS_UE_ADL_DIR`` (or ``--real-dir``) at a clone of the database.

What the import does (each is recorded in the manifest):

- Angles are kept in the database's own convention, declared as ``ue-adl-v1`` (estimated from the data, see
  :mod:`motionsets.conventions`), under the standard channel names; ``shoulder_abduction_deg`` there holds the
  *horizontal* ab-adduction (adduction positive). Use :func:`motionsets.conventions.sim_to_ue_adl` to bring
  synthetic data into this convention. Extra channels: ``finger_speed`` (the "Finger Velocity" column, unit not
  stated by the database; its sums match mm per frame) and the three scapula angles.
- Left-arm trials are kept, with ``side="left"``, not mirrored: the database's angles are anatomical, with the
  same signs for both arms (their start and target postures agree between sides to a few degrees), so they
  already read as their mirror-image right arm. Filter ``side="right"`` for right arms only.
- Convention anomalies are detected statistically (:func:`detect_sign_anomalies`): a subject whose curves of a
  channel match the other subjects' median much better negated than as given, in most (task, side) groups
  (subject-wide), or, within one task, negated in value and mirrored in shape on both sides. In this database
  that finds one subject (ADL009) with shoulder flexion, forearm pronation and scapula-Y of the opposite sign
  in every task, its shoulder rotation opposite in both reaching tasks and its wrist deviation opposite in
  drinking and combing. The default treatment (``anomalies="correct"``) negates those channels of that subject
  in those tasks and records ``extra["sign_corrected"]`` on each episode concerned; ``"keep"`` leaves the
  values and records ``extra["sign_anomaly"]``; ``"drop"`` leaves the subject out.
- Bad files (missing column, unknown subject, non-numeric or empty cell, empty trial, unexpected name) are
  reported with file and line and skipped; the other files are imported.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import re
import sys
from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from motionsets.channels import JOINT_ANGLE_CHANNELS, TIME
from motionsets.conventions import UE_ADL_CONVENTION
from motionsets.episode import Episode
from motionsets.real.errors import ImportProblem, RealDataImportError
from schemas import ChannelSpec, EpisodeMeta, SourceInfo

__all__ = [
    "ANGLE_COLUMNS",
    "DATASET_ID",
    "EXTRA_COLUMNS",
    "FS_HZ",
    "SIDES",
    "SOURCE",
    "TASKS",
    "SignAnomaly",
    "SignScore",
    "SubjectInfo",
    "UEADLConfig",
    "UEADLImport",
    "channel_specs",
    "detect_sign_anomalies",
    "import_ue_adl",
    "main",
    "read_subjects",
    "read_trial",
    "run",
    "sign_scores",
]

DATASET_ID = "ue-adl"
FS_HZ = 100.0
SUBJECT_TABLE = "ADLinfo.xlsx"
TASKS: dict[str, str] = {"F": "reach_forward", "A": "reach_across", "D": "drink", "C": "comb_hair"}
SIDES: dict[str, Literal["right", "left"]] = {"R": "right", "L": "left"}
TRIAL_FILE_RE = re.compile(
    r"^(?P<subject>[A-Za-z]+\d+)(?P<task>[FADC])(?P<side>[LR])(?P<trial>\d+)angles\.csv$"
)

#: Database column -> channel. Values stay in the database's convention (``ue-adl-v1``).
ANGLE_COLUMNS: dict[str, str] = {
    "Shoulder flexion-extension": "shoulder_flexion_deg",
    "Shoulder horiz abd-adduction": "shoulder_abduction_deg",
    "Shoulder internal-external rotation": "shoulder_rotation_deg",
    "elbow flexion-extension": "elbow_flexion_deg",
    "forearm pronation-supination": "forearm_pronation_deg",
    "wrist flexion-extension": "wrist_flexion_deg",
    "wrist radial-ulnar deviation": "wrist_deviation_deg",
}
EXTRA_COLUMNS: dict[str, str] = {
    "Finger Velocity": "finger_speed",
    "Scap_X": "scapula_x_deg",
    "Scap_Y": "scapula_y_deg",
    "Scap_Z": "scapula_z_deg",
}
#: Channels searched for sign anomalies.
ANOMALY_CHANNELS: tuple[str, ...] = JOINT_ANGLE_CHANNELS + ("scapula_x_deg", "scapula_y_deg", "scapula_z_deg")

SOURCE = SourceInfo(
    name="UE_ADLdatabase",
    url="https://github.com/MiaH-kin/UE_ADLdatabase",
    license="MIT",
    citation=(
        "Huang M. (2021) UE_ADLdatabase: an open-access upper limb kinematic database of activities of daily "
        "living. San Francisco State University. https://github.com/MiaH-kin/UE_ADLdatabase"
    ),
)

_DESCRIPTIONS = {
    "shoulder_flexion_deg": "UE_ADL 'Shoulder flexion-extension': elevation above the horizontal (arm forward "
    "horizontal = 0, raising = +; reaching postures read negative)",
    "shoulder_abduction_deg": "UE_ADL 'Shoulder horiz abd-adduction': horizontal plane, adduction (towards the "
    "midline) +",
    "shoulder_rotation_deg": "UE_ADL 'Shoulder internal-external rotation': external + (estimated)",
    "elbow_flexion_deg": "UE_ADL 'elbow flexion-extension': flexion +, 0 = straight",
    "forearm_pronation_deg": "UE_ADL 'forearm pronation-supination': supination + (hands flat on the table read "
    "negative)",
    "wrist_flexion_deg": "UE_ADL 'wrist flexion-extension' as given",
    "wrist_deviation_deg": "UE_ADL 'wrist radial-ulnar deviation' as given",
    "scapula_x_deg": "UE_ADL 'Scap_X' as given",
    "scapula_y_deg": "UE_ADL 'Scap_Y' as given",
    "scapula_z_deg": "UE_ADL 'Scap_Z' as given",
}


def channel_specs() -> list[ChannelSpec]:
    """The channels of the ``ue-adl`` dataset, in order."""
    out = [ChannelSpec(name=TIME, unit="s", description="time since the trial's onset (100 Hz)")]
    for name in JOINT_ANGLE_CHANNELS + ("scapula_x_deg", "scapula_y_deg", "scapula_z_deg"):
        out.append(
            ChannelSpec(name=name, unit="deg", description=_DESCRIPTIONS[name], convention=UE_ADL_CONVENTION)
        )
    out.append(
        ChannelSpec(
            name="finger_speed",
            unit="1",
            description="UE_ADL 'Finger Velocity' as given; unit not stated by the database (its integral matches "
            "mm per frame, i.e. 0.1 m/s per unit)",
        )
    )
    return out


# --- subjects --------------------------------------------------------------------------------------------


class SubjectInfo(BaseModel):
    """One row of ``ADLinfo.xlsx``, lengths converted to metres."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    subject: str = Field(pattern=r"^[A-Za-z]+\d+$")
    age_years: float | None = None
    gender: str | None = None
    height_m: float = Field(gt=0.5, lt=2.6)
    mass_kg: float = Field(gt=10, lt=300)
    left_upper_arm_m: float = Field(gt=0.1, lt=0.6)
    left_forearm_m: float = Field(gt=0.1, lt=0.5)
    right_upper_arm_m: float = Field(gt=0.1, lt=0.6)
    right_forearm_m: float = Field(gt=0.1, lt=0.5)
    start_hand: Literal["right", "left"]
    task_order: list[str] = Field(default_factory=list, description="task names in the order performed")

    def upper_arm_m(self, side: str = "right") -> float:
        """Upper-arm length (m) of ``side``."""
        return self.right_upper_arm_m if side == "right" else self.left_upper_arm_m

    def forearm_m(self, side: str = "right") -> float:
        """Lower-arm (elbow to wrist) length (m) of ``side``."""
        return self.right_forearm_m if side == "right" else self.left_forearm_m

    @property
    def hand_m(self) -> float:
        """Wrist to middle-fingertip length (m), not measured by the database: 0.108 x height (Winter 2009)."""
        return 0.108 * self.height_m


_TABLE_COLUMNS = {
    "participant": "subject",
    "age": "age_years",
    "gender": "gender",
    "height": "height_m",
    "weight": "mass_kg",
    "lua": "left_upper_arm_m",
    "lla": "left_forearm_m",
    "rua": "right_upper_arm_m",
    "rla": "right_forearm_m",
    "handtostart": "start_hand",
}
_REQUIRED_TABLE = (
    "subject",
    "height_m",
    "mass_kg",
    "left_upper_arm_m",
    "left_forearm_m",
    "right_upper_arm_m",
    "right_forearm_m",
    "start_hand",
)
_TASK_NAMES = {"forward": "reach_forward", "across": "reach_across", "drink": "drink", "comb": "comb_hair"}


def read_subjects(
    real_dir: str | Path, problems: list[ImportProblem] | None = None
) -> dict[str, SubjectInfo]:
    """Subjects of ``<real_dir>/ADLinfo.xlsx`` by id. Rows without any measurement (subjects planned but not
    recorded) are skipped. With ``problems`` given, bad rows are reported there (file and Excel row) and left
    out; without it, any problem raises :class:`RealDataImportError` listing them all."""
    collect: list[ImportProblem] = [] if problems is None else problems
    n_before = len(collect)
    path = Path(real_dir) / SUBJECT_TABLE
    if not path.is_file():
        collect.append(ImportProblem.at(path, "subject table not found"))
        if problems is None:
            raise RealDataImportError(collect, "read_subjects")
        return {}
    import openpyxl  # a dependency; imported here so that importing motionsets.real stays light

    wb = openpyxl.load_workbook(path, read_only=True, data_only=True)
    try:
        rows = list(wb.worksheets[0].iter_rows(values_only=True))
    finally:
        wb.close()
    out: dict[str, SubjectInfo] = {}
    if not rows:
        collect.append(ImportProblem.at(path, "empty sheet", 1))
    else:
        header = [str(h).strip().lower() if h is not None else "" for h in rows[0]]
        idx = {_TABLE_COLUMNS[h]: i for i, h in enumerate(header) if h in _TABLE_COLUMNS}
        task_idx = [i for i, h in enumerate(header) if re.fullmatch(r"task\d+", h)]
        missing = [c for c in _REQUIRED_TABLE if c not in idx]
        if missing:
            inv = {v: k for k, v in _TABLE_COLUMNS.items()}
            collect.append(ImportProblem.at(path, f"missing column(s) {[inv[m] for m in missing]}", 1))
        else:
            for rownum, row in enumerate(rows[1:], start=2):
                row = list(row) + [None] * (len(header) - len(row))
                sid = row[idx["subject"]]
                if sid is None or str(sid).strip() == "":
                    continue
                sid = str(sid).strip()
                measured = [row[idx[c]] for c in _REQUIRED_TABLE if c not in ("subject", "start_hand")]
                if all(v is None or (isinstance(v, str) and not v.strip()) for v in measured):
                    continue  # planned, not recorded
                rec: dict[str, object] = {"subject": sid}
                bad = []
                for key in (
                    "age_years",
                    "height_m",
                    "mass_kg",
                    "left_upper_arm_m",
                    "left_forearm_m",
                    "right_upper_arm_m",
                    "right_forearm_m",
                ):
                    if key not in idx:
                        continue
                    v = row[idx[key]]
                    try:
                        x = float(v)
                        if not np.isfinite(x):
                            raise ValueError
                    except (TypeError, ValueError):
                        bad.append(f"{key}: not a number ({v!r})")
                        continue
                    rec[key] = x / 1000.0 if key.endswith(("_arm_m", "forearm_m")) else x
                hand = str(row[idx["start_hand"]] or "").strip().upper()[:1]
                if hand not in SIDES:
                    bad.append(f"start_hand: expected R or L, got {row[idx['start_hand']]!r}")
                else:
                    rec["start_hand"] = SIDES[hand]
                if "gender" in idx and row[idx["gender"]] is not None:
                    rec["gender"] = str(row[idx["gender"]]).strip()
                rec["task_order"] = [
                    _TASK_NAMES.get(str(row[i]).strip().lower(), str(row[i]).strip())
                    for i in task_idx
                    if row[i] is not None
                ]
                if bad:
                    collect.append(ImportProblem.at(path, f"subject {sid}: " + "; ".join(bad), rownum))
                    continue
                try:
                    out[sid] = SubjectInfo(**rec)
                except ValueError as err:
                    msgs = "; ".join(
                        f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in getattr(err, "errors", list)()
                    ) or str(err)
                    collect.append(ImportProblem.at(path, f"subject {sid}: {msgs}", rownum))
    if problems is None and len(collect) > n_before:
        raise RealDataImportError(collect, "read_subjects")
    return out


# --- trials ----------------------------------------------------------------------------------------------

_MAX_CELL_PROBLEMS = 10


def _norm(col: str) -> str:
    return re.sub(r"\s+", " ", col.strip().lower())


def read_trial(
    path: str | Path, subjects: Mapping[str, SubjectInfo], problems: list[ImportProblem] | None = None
) -> Episode | None:
    """One trial file as an :class:`Episode` (angles in ``ue-adl-v1``). Problems (with file and line) go to
    ``problems`` and the file gives None; without ``problems`` they raise :class:`RealDataImportError`."""
    collect: list[ImportProblem] = []
    path = Path(path)
    ep = _read_trial(path, subjects, collect)
    if collect:
        if problems is None:
            raise RealDataImportError(collect, f"read_trial {path.name}")
        problems.extend(collect)
        return None
    return ep


def _read_trial(path: Path, subjects: Mapping[str, SubjectInfo], out: list[ImportProblem]) -> Episode | None:
    m = TRIAL_FILE_RE.match(path.name)
    if not m:
        out.append(ImportProblem.at(path, "file name is not <subject><F|A|D|C><L|R><trial>angles.csv"))
        return None
    sid = m["subject"]
    if sid not in subjects:
        out.append(
            ImportProblem.at(path, f"subject {sid} is not in {SUBJECT_TABLE} (or has no measurements)")
        )
    try:
        with path.open(newline="", encoding="utf-8-sig") as fh:
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError) as err:
        out.append(ImportProblem.at(path, f"cannot read: {err}"))
        return None
    if not rows or not any(c.strip() for c in rows[0]):
        out.append(ImportProblem.at(path, "empty file (no header)", 1))
        return None
    header = [_norm(c) for c in rows[0]]
    wanted = {**ANGLE_COLUMNS, **EXTRA_COLUMNS}
    col_idx: dict[str, int] = {}
    missing = []
    for col, channel in wanted.items():
        if _norm(col) in header:
            col_idx[channel] = header.index(_norm(col))
        else:
            missing.append(col)
    if missing:
        out.append(ImportProblem.at(path, f"missing column(s) {missing}; the header has {rows[0]}", 1))
        return None
    data = [(n, r) for n, r in enumerate(rows[1:], start=2) if any(c.strip() for c in r)]
    if not data:
        out.append(ImportProblem.at(path, "empty trial: no data rows after the header"))
        return None
    values = np.full((len(data), len(col_idx)), np.nan)
    n_bad = 0
    for k, (line, row) in enumerate(data):
        for j, (channel, i) in enumerate(col_idx.items()):
            cell = row[i].strip() if i < len(row) else ""
            try:
                x = float(cell)
                if not np.isfinite(x):
                    raise ValueError
                values[k, j] = x
            except ValueError:
                n_bad += 1
                if n_bad <= _MAX_CELL_PROBLEMS:
                    what = "empty cell" if cell == "" else f"non-numeric value {cell!r}"
                    col = rows[0][i] if i < len(rows[0]) else channel
                    out.append(ImportProblem.at(path, f"column {col!r}: {what}", line))
    if n_bad > _MAX_CELL_PROBLEMS:
        out.append(ImportProblem.at(path, f"... {n_bad - _MAX_CELL_PROBLEMS} more bad cells"))
    if out:
        return None
    channels = {TIME: np.arange(len(data)) / FS_HZ}
    for j, channel in enumerate(col_idx):
        channels[channel] = values[:, j].copy()
    meta = EpisodeMeta(
        episode_id=f"{sid}_{m['task']}{m['side']}{int(m['trial'])}",
        task=TASKS[m["task"]],
        subject=sid,
        side=SIDES[m["side"]],
        trial=int(m["trial"]),
        source="real",
        extra={"file": f"{path.parent.name}/{path.name}", "task_code": m["task"]},
    )
    return Episode(meta=meta, channels=channels)


# --- anomalies -------------------------------------------------------------------------------------------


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


def _pearson(a: np.ndarray, b: np.ndarray) -> float:
    da, db = a - a.mean(), b - b.mean()
    den = np.sqrt(np.sum(da**2) * np.sum(db**2))
    return float(np.sum(da * db) / den) if den > 0 else 0.0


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
                            shape_r=_pearson(x, ref),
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


# --- the import ------------------------------------------------------------------------------------------


@dataclass
class UEADLImport:
    """Result of :func:`import_ue_adl`: what was imported, what was wrong, what was found."""

    real_dir: Path
    episodes: list[Episode]
    subjects: dict[str, SubjectInfo]
    problems: list[ImportProblem] = field(default_factory=list)
    anomalies: list[SignAnomaly] = field(default_factory=list)
    files_seen: int = 0
    input_sha256: str = ""

    def counts(self) -> dict[str, dict[str, int]]:
        """Episodes per subject and task code + side (e.g. ``{"ADL001": {"FR": 5, ...}}``)."""
        out: dict[str, dict[str, int]] = defaultdict(lambda: defaultdict(int))
        for ep in self.episodes:
            out[ep.meta.subject][f"{ep.meta.extra['task_code']}{ep.meta.side[0].upper()}"] += 1
        return {s: dict(sorted(v.items())) for s, v in sorted(out.items())}


def _trial_files(real_dir: Path) -> list[Path]:
    return sorted(p for p in real_dir.rglob("*.csv") if p.is_file())


def import_ue_adl(
    real_dir: str | Path | None = None,
    anomalies: Literal["correct", "keep", "drop"] = "correct",
) -> UEADLImport:
    """Read every trial under ``real_dir`` (default :func:`motionsets.paths.ue_adl_dir`) and the subject table;
    bad files are reported in ``problems`` and skipped; sign anomalies are detected and treated."""
    from motionsets.paths import ue_adl_dir

    root = ue_adl_dir(real_dir)
    problems: list[ImportProblem] = []
    subjects = read_subjects(root, problems)
    files = _trial_files(root)
    digest = hashlib.sha256()
    for p in [root / SUBJECT_TABLE, *files]:
        if p.is_file():
            digest.update(p.relative_to(root).as_posix().encode() + b"\0" + p.read_bytes())
    episodes = []
    for path in files:
        ep = read_trial(path, subjects, problems)
        if ep is not None:
            episodes.append(ep)
    seen: dict[str, str] = {}
    unique = []
    for ep in episodes:
        if ep.meta.episode_id in seen:
            problems.append(
                ImportProblem.at(ep.meta.extra["file"], f"duplicate trial of {seen[ep.meta.episode_id]}")
            )
            continue
        seen[ep.meta.episode_id] = str(ep.meta.extra["file"])
        unique.append(ep)
    found = detect_sign_anomalies(unique)
    treatment = {"correct": "corrected", "keep": "kept", "drop": "dropped"}[anomalies]
    found = [a.model_copy(update={"treatment": treatment}) for a in found]
    by_subject: dict[str, list[SignAnomaly]] = defaultdict(list)
    for a in found:
        by_subject[a.subject].append(a)
    dropped = {a.subject for a in found}
    treated = []
    for ep in unique:
        flagged = [a.channel for a in by_subject.get(ep.meta.subject or "", []) if a.applies_to(ep.meta.task)]
        if anomalies == "drop" and ep.meta.subject in dropped:
            continue
        if not flagged:
            treated.append(ep)
            continue
        extra = dict(ep.meta.extra)
        channels = dict(ep.channels)
        if anomalies == "correct":
            for c in flagged:
                channels[c] = -channels[c]
            extra["sign_corrected"] = ",".join(flagged)
        else:
            extra["sign_anomaly"] = ",".join(flagged)
        treated.append(Episode(meta=ep.meta.model_copy(update={"extra": extra}), channels=channels))
    return UEADLImport(
        real_dir=root,
        episodes=treated,
        subjects=subjects,
        problems=problems,
        anomalies=found,
        files_seen=len(files),
        input_sha256=digest.hexdigest(),
    )


class UEADLConfig(BaseModel):
    """Configuration of ``python -m motionsets.real.ue_adl``."""

    model_config = ConfigDict(extra="forbid")

    real_dir: str | None = Field(
        default=None, description="UE_ADLdatabase folder (default $MOTIONSETS_UE_ADL_DIR)"
    )
    version: str = Field(default="1.0.0", description="dataset version to publish")
    root: str | None = Field(default=None, description="data root (default $MOTIONSETS_DATA_ROOT)")
    anomalies: Literal["correct", "keep", "drop"] = Field(
        default="correct", description="treatment of subjects whose channels have the opposite sign"
    )
    strict: bool = Field(default=False, description="refuse to publish when any input file has a problem")


def _description(result: UEADLImport, anomalies: str) -> str:
    n_sub = len({e.meta.subject for e in result.episodes})
    lines = [
        (
            f"UE_ADLdatabase (Huang, San Francisco State University; MIT): {len(result.episodes)} trials of "
            f"{n_sub} subjects, Vicon 100 Hz, onset to offset, 10 Hz low-pass; tasks reach_forward, reach_across, "
            "drink, comb_hair; both arms (left arms kept with side='left', not mirrored: the angles are "
            "anatomical with the same signs for both sides)."
        ),
        (
            "Angles in the database's convention ue-adl-v1 (see motionsets.conventions): shoulder_flexion_deg = "
            "elevation above the horizontal, shoulder_abduction_deg = horizontal adduction (+), shoulder_rotation_deg "
            "= external rotation (+), forearm_pronation_deg = supination (+)."
        ),
    ]
    if result.anomalies:
        desc = ", ".join(
            f"{a.subject} {a.channel} ({'all tasks' if a.tasks is None else ', '.join(a.tasks)}; score "
            f"{a.log_rms_ratio}, shape r {a.shape_r})"
            for a in result.anomalies
        )
        how = {
            "correct": "negated to the majority's sign (extra.sign_corrected)",
            "keep": "kept as recorded (extra.sign_anomaly)",
            "drop": "left out",
        }[anomalies]
        lines.append(f"Sign anomalies detected from the data: {desc}; {how}.")
    if result.problems:
        lines.append(f"{len(result.problems)} input problem(s) left files out (variation.import_problems).")
    return " ".join(lines)


def run(config: UEADLConfig) -> Path:
    """Import and publish ``ue-adl@<version>``; returns the dataset folder."""
    from motionsets.provenance import make_provenance
    from motionsets.store import write_dataset

    result = import_ue_adl(config.real_dir, config.anomalies)
    if config.strict and result.problems:
        raise RealDataImportError(result.problems, f"{DATASET_ID} (strict)")
    if not result.episodes:
        raise RealDataImportError(
            result.problems or [ImportProblem.at(result.real_dir, "no trial files")],
            f"{DATASET_ID}: nothing to import",
        )
    argv = [
        "python -m motionsets.real.ue_adl",
        f"--version {config.version}",
        f"--anomalies {config.anomalies}",
    ]
    if config.strict:
        argv.append("--strict")
    used = {e.meta.subject for e in result.episodes}
    prov = make_provenance(
        command=" ".join(argv),
        config={
            **config.model_dump(mode="json"),
            "real_dir": str(result.real_dir),
            "input_sha256": result.input_sha256,
            "files_seen": result.files_seen,
        },
        source=SOURCE,
        packages=("motionsets", "numpy", "scipy", "h5py", "pydantic", "openpyxl"),
    )
    variation = {
        "database": "UE_ADLdatabase",
        "sampling_rate_hz": FS_HZ,
        "angle_convention": UE_ADL_CONVENTION,
        "left_arm": "kept, side='left', angles not mirrored (anatomical, same signs as the right arm)",
        "subjects": {
            s: result.subjects[s].model_dump(mode="json") for s in sorted(used) if s in result.subjects
        },
        "convention_anomalies": [a.model_dump(mode="json") for a in result.anomalies],
        "anomaly_treatment": config.anomalies,
        "import_problems": [str(p) for p in result.problems],
    }
    return write_dataset(
        dataset_id=DATASET_ID,
        version=config.version,
        episodes=result.episodes,
        channels=channel_specs(),
        provenance=prov,
        variation=variation,
        description=_description(result, config.anomalies),
        license="MIT",
        root=config.root,
        angle_convention=UE_ADL_CONVENTION,
    )


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m motionsets.real.ue_adl", description=__doc__.split("\n\n")[0]
    )
    for name, f in UEADLConfig.model_fields.items():
        flag = "--" + name.replace("_", "-")
        if f.annotation is bool:
            parser.add_argument(flag, action="store_true", help=f.description)
        else:
            parser.add_argument(flag, default=f.default, help=f"{f.description} (default: {f.default})")
    args = parser.parse_args(argv)
    config = UEADLConfig(**vars(args))
    print(json.dumps({"config": config.model_dump(mode="json")}), flush=True)
    try:
        path = run(config)
    except RealDataImportError as err:
        print(err, file=sys.stderr)
        return 1
    from motionsets.store import read_manifest

    manifest = read_manifest(path)
    print(f"wrote {path}: {manifest.counts.n_episodes} episodes, {manifest.counts.n_frames} frames")
    for a in manifest.variation.get("convention_anomalies", []):
        where = "all tasks" if a["tasks"] is None else ",".join(a["tasks"])
        print(
            f"anomaly: {a['subject']} {a['channel']} ({where}) score {a['log_rms_ratio']} -> {a['treatment']}"
        )
    for p in manifest.variation.get("import_problems", []):
        print(f"problem: {p}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
