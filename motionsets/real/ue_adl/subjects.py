"""The subject table ``ADLinfo.xlsx``: each subject's height, mass, segment lengths and starting hand."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from motionsets.real.errors import ImportProblem, RealDataImportError
from motionsets.real.ue_adl.layout import SIDES, SUBJECT_TABLE
from schemas.layout import WINTER_LENGTH_FRACTION

#: Wrist to middle-fingertip length per body height, for the hand the database does not measure (Winter 2009).
HAND_PER_HEIGHT = WINTER_LENGTH_FRACTION["hand"]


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
        """Wrist to middle-fingertip length (m), not measured by the database: :data:`HAND_PER_HEIGHT` x height."""
        return HAND_PER_HEIGHT * self.height_m


#: Header of the table (lowercase) -> field of :class:`SubjectInfo`.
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
_NUMERIC_FIELDS = (
    "age_years",
    "height_m",
    "mass_kg",
    "left_upper_arm_m",
    "left_forearm_m",
    "right_upper_arm_m",
    "right_forearm_m",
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
    out = _read_table(path, collect)
    if problems is None and len(collect) > n_before:
        raise RealDataImportError(collect, "read_subjects")
    return out


def _read_table(path: Path, collect: list[ImportProblem]) -> dict[str, SubjectInfo]:
    import openpyxl  # a dependency; imported here so that importing motionsets.real stays light

    wb = openpyxl.load_workbook(path, read_only=True, data_only=True)
    try:
        rows = list(wb.worksheets[0].iter_rows(values_only=True))
    finally:
        wb.close()
    if not rows:
        collect.append(ImportProblem.at(path, "empty sheet", 1))
        return {}
    header = [str(h).strip().lower() if h is not None else "" for h in rows[0]]
    idx = {_TABLE_COLUMNS[h]: i for i, h in enumerate(header) if h in _TABLE_COLUMNS}
    task_idx = [i for i, h in enumerate(header) if re.fullmatch(r"task\d+", h)]
    missing = [c for c in _REQUIRED_TABLE if c not in idx]
    if missing:
        inv = {v: k for k, v in _TABLE_COLUMNS.items()}
        collect.append(ImportProblem.at(path, f"missing column(s) {[inv[m] for m in missing]}", 1))
        return {}
    out: dict[str, SubjectInfo] = {}
    for rownum, row in enumerate(rows[1:], start=2):
        row = list(row) + [None] * (len(header) - len(row))
        sid = row[idx["subject"]]
        if sid is None or str(sid).strip() == "":
            continue
        sid = str(sid).strip()
        measured = [row[idx[c]] for c in _REQUIRED_TABLE if c not in ("subject", "start_hand")]
        if all(v is None or (isinstance(v, str) and not v.strip()) for v in measured):
            continue  # planned, not recorded
        rec, bad = _row_record(sid, row, idx, task_idx)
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
    return out


def _row_record(
    sid: str, row: list, idx: dict[str, int], task_idx: list[int]
) -> tuple[dict[str, object], list[str]]:
    """The :class:`SubjectInfo` fields of one table row (lengths mm -> m), and what is wrong with it."""
    rec: dict[str, object] = {"subject": sid}
    bad = []
    for key in _NUMERIC_FIELDS:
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
    return rec, bad
