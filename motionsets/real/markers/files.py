"""Where the UE_ADL marker recordings are and how their files are named.

``<markers_dir>/<subject>/<subject><F|A><R|L><trial>.csv`` (reach forward / across, e.g. ``ADL001FR1.csv``) and
``<subject>_static.csv`` (the static calibration trial), Vicon Nexus Trajectories exports. The folder is
``$MOTIONSETS_UE_ADL_MARKERS_DIR``, else ``<repo>/../shared/realdata/ue_adl_markers``; it is never copied
into the repository. Symbolic links (to subject folders or files) are followed.
"""

from __future__ import annotations

import re
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

from motionsets.paths import MARKERS_DIR_ENV, ue_adl_markers_dir
from motionsets.real.errors import ImportProblem, RealDataImportError
from motionsets.real.ue_adl import SIDES, TASKS
from motionsets.real.vicon import find_csv_files

__all__ = [
    "MARKERS_DIR_ENV",
    "MARKER_TASKS",
    "STATIC_FILE_RE",
    "TRIAL_FILE_RE",
    "MarkerTrialFile",
    "SubjectFiles",
    "find_subject_files",
    "ue_adl_markers_dir",
]

#: The tasks recorded in the marker folder (a subset of the angle database's tasks).
MARKER_TASKS: dict[str, str] = {code: TASKS[code] for code in ("F", "A")}
TRIAL_FILE_RE = re.compile(r"^(?P<subject>[A-Za-z]+\d+)(?P<task>[FA])(?P<side>[LR])(?P<trial>\d+)\.csv$")
STATIC_FILE_RE = re.compile(r"^(?P<subject>[A-Za-z]+\d+)_static\.csv$", re.IGNORECASE)


@dataclass(frozen=True)
class MarkerTrialFile:
    path: Path
    subject: str
    task: str  # reach_forward | reach_across
    task_code: str
    side: str  # right | left
    trial: int

    @property
    def trial_id(self) -> str:
        """``<subject>_<task code><side code><trial>``, as the ``ue-adl`` episode ids (``ADL001_FR1``)."""
        return f"{self.subject}_{self.task_code}{self.side[0].upper()}{self.trial}"


@dataclass
class SubjectFiles:
    """One subject's files: its static trial (None when missing) and its reaching trials."""

    subject: str
    static: Path | None = None
    trials: list[MarkerTrialFile] = field(default_factory=list)


def find_subject_files(markers_dir: str | Path) -> tuple[dict[str, SubjectFiles], list[ImportProblem]]:
    """The subjects below ``markers_dir`` and the problems of the folder: a file whose name is neither a trial
    nor a static trial, a second static trial, a subject without a static trial (its trials cannot be
    calibrated). A folder without any CSV file raises :class:`RealDataImportError`."""
    root = Path(markers_dir)
    files = find_csv_files(root)
    if not files:
        raise RealDataImportError(
            [ImportProblem.at(root, "no *.csv marker files in this folder or below it")], "marker recordings"
        )
    subjects: dict[str, SubjectFiles] = defaultdict(lambda: SubjectFiles(subject=""))
    problems: list[ImportProblem] = []
    for p in files:
        if m := STATIC_FILE_RE.match(p.name):
            s = subjects[m["subject"]]
            s.subject = m["subject"]
            if s.static is not None:
                problems.append(
                    ImportProblem.at(p, f"a second static trial of {s.subject} (using {s.static.name})")
                )
                continue
            s.static = p
        elif m := TRIAL_FILE_RE.match(p.name):
            s = subjects[m["subject"]]
            s.subject = m["subject"]
            s.trials.append(
                MarkerTrialFile(
                    path=p,
                    subject=m["subject"],
                    task=MARKER_TASKS[m["task"]],
                    task_code=m["task"],
                    side=SIDES[m["side"]],
                    trial=int(m["trial"]),
                )
            )
        else:
            problems.append(
                ImportProblem.at(
                    p, "file name is neither <subject><F|A><R|L><trial>.csv nor <subject>_static.csv"
                )
            )
    for s in subjects.values():
        s.trials.sort(key=lambda t: (t.task_code, t.side, t.trial))
        if s.static is None and s.trials:
            folder = s.trials[0].path.parent
            problems.append(
                ImportProblem.at(
                    folder / f"{s.subject}_static.csv",
                    f"static trial missing: the {len(s.trials)} trial(s) of {s.subject} cannot be calibrated",
                )
            )
    return dict(sorted(subjects.items())), problems
