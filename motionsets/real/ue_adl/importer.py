"""The import of a whole database folder into memory: the subject table, every trial, the input checksum,
duplicates, and the sign anomalies found and treated. Nothing is written (see :mod:`.publish`)."""

from __future__ import annotations

import hashlib
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

from motionsets.episode import Episode
from motionsets.paths import ue_adl_dir
from motionsets.real.errors import ImportProblem
from motionsets.real.ue_adl.anomalies import (
    SignAnomaly,
    Treatment,
    detect_sign_anomalies,
    treat_sign_anomalies,
)
from motionsets.real.ue_adl.layout import SUBJECT_TABLE
from motionsets.real.ue_adl.subjects import SubjectInfo, read_subjects
from motionsets.real.ue_adl.trials import read_trial, trial_files
from motionsets.store.errors import MotionsetsError


class NoTrialFilesError(MotionsetsError, FileNotFoundError):
    """The folder holds no trial file at all: it is not (a copy of) the UE_ADLdatabase."""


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


def import_ue_adl(real_dir: str | Path | None = None, anomalies: Treatment = "correct") -> UEADLImport:
    """Read every trial under ``real_dir`` (default :func:`motionsets.paths.ue_adl_dir`) and the subject table;
    bad files are reported in ``problems`` and skipped; sign anomalies are detected and treated.

    Raises :class:`motionsets.paths.RealDataNotFoundError` when the folder does not exist and
    :class:`NoTrialFilesError` when it holds no trial file (an empty import would look like a success)."""
    root = ue_adl_dir(real_dir)
    files = trial_files(root)
    if not files:
        raise NoTrialFilesError(
            f"{root}: no trial files (<subject>/<subject><F|A|D|C><L|R><trial>angles.csv) in this folder or "
            f"below it; point --real-dir or $MOTIONSETS_UE_ADL_DIR at the UE_ADLdatabase folder that holds "
            f"{SUBJECT_TABLE} and one folder of trial files per subject"
        )
    problems: list[ImportProblem] = []
    subjects = read_subjects(root, problems)
    episodes = []
    for path in files:
        ep = read_trial(path, subjects, problems)
        if ep is not None:
            episodes.append(ep)
    unique = _drop_duplicates(episodes, problems)
    treated, found = treat_sign_anomalies(unique, detect_sign_anomalies(unique), anomalies)
    return UEADLImport(
        real_dir=root,
        episodes=treated,
        subjects=subjects,
        problems=problems,
        anomalies=found,
        files_seen=len(files),
        input_sha256=_input_sha256(root, files),
    )


def _input_sha256(root: Path, files: list[Path]) -> str:
    """Checksum of the inputs: each file's path relative to ``root`` and its bytes, the table first."""
    digest = hashlib.sha256()
    for p in [root / SUBJECT_TABLE, *files]:
        if p.is_file():
            digest.update(p.relative_to(root).as_posix().encode() + b"\0" + p.read_bytes())
    return digest.hexdigest()


def _drop_duplicates(episodes: list[Episode], problems: list[ImportProblem]) -> list[Episode]:
    """The first episode of each id; each later one (another file of the same trial) is a problem."""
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
    return unique
