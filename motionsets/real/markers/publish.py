"""Publishing the marker recordings as the ``ue-adl-markers`` Real dataset (:mod:`.dataset`), with its card,
through :func:`motionsets.publish.publish_dataset`. The card shows the measured reach geometry
(:mod:`.geometry`) in its variation table; the full artifact is written with ``geometry``.

python -m motionsets.real.markers publish [--markers-dir DIR] [--angles-dir DIR] [--version V] [--root DIR]
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from motionsets.commands import command_line
from motionsets.episode import Episode
from motionsets.paths import ue_adl_dir
from motionsets.provenance import make_provenance
from motionsets.publish import publish_dataset
from motionsets.real.errors import ImportProblem, RealDataImportError
from motionsets.real.markers.check import load_recordings
from motionsets.real.markers.dataset import ALIGNED_SPLIT, WHOLE_SPLIT, channel_specs, trial_episodes
from motionsets.real.markers.files import ue_adl_markers_dir
from motionsets.real.markers.geometry import reach_geometry
from motionsets.real.markers.motion import LOWPASS_CUTOFF_HZ, ONSET_FRACTION_OF_PEAK
from motionsets.real.markers.reference import forearm_frames, static_landmarks_thorax
from motionsets.real.ue_adl import SOURCE, read_subjects, trial_files
from motionsets.real.vicon import find_csv_files
from motionsets.store import check_publishable
from motionsets.store.errors import MotionsetsError
from schemas import ReachGeometry, SourceInfo

__all__ = ["DATASET_ID", "MARKERS_SOURCE", "NoMarkerFilesError", "PublishConfig", "run"]

DATASET_ID = "ue-adl-markers"
MARKERS_SOURCE = SourceInfo(
    name="UE_ADLdatabase marker recordings (Vicon Nexus trajectories)",
    url=SOURCE.url,
    license=SOURCE.license,
    citation=SOURCE.citation,
)


class NoMarkerFilesError(MotionsetsError, FileNotFoundError):
    """The markers folder holds no CSV file: it is not the UE_ADL marker recordings."""


class PublishConfig(BaseModel):
    """Configuration of ``python -m motionsets.real.markers publish`` (descriptions are the CLI help)."""

    model_config = ConfigDict(extra="forbid")

    markers_dir: str | None = Field(
        default=None, description="marker recordings (default $MOTIONSETS_UE_ADL_MARKERS_DIR)"
    )
    angles_dir: str | None = Field(
        default=None,
        description="UE_ADLdatabase angle files and ADLinfo.xlsx, for the aligned episodes (default "
        "$MOTIONSETS_UE_ADL_DIR)",
    )
    version: str = Field(default="1.0.0", description="dataset version to publish")
    root: str | None = Field(default=None, description="data root (default $MOTIONSETS_DATA_ROOT)")
    strict: bool = Field(default=False, description="refuse to publish when any input file has a problem")


def _input_sha256(files: Iterable[Path], root: Path) -> str:
    digest = hashlib.sha256()
    for p in sorted(files):
        rel = p.relative_to(root).as_posix() if p.is_relative_to(root) else p.name
        digest.update(rel.encode() + b"\0" + p.read_bytes())
    return digest.hexdigest()


def _summary(geometry: ReachGeometry) -> dict[str, dict[str, str]]:
    """Population reach geometry as the card shows it: task -> metric -> "median [q25, q75] (min - max)"."""
    out: dict[str, dict[str, str]] = {}
    for p in geometry.population:
        out.setdefault(p.task, {})[p.metric] = (
            f"{p.median:.3f} [{p.q25:.3f}, {p.q75:.3f}] ({p.min:.3f} - {p.max:.3f}), {p.n_subjects} subjects"
        )
    return out


def run(config: PublishConfig) -> Path:
    """Import and publish ``ue-adl-markers@<version>``; returns the dataset folder. A bad or published version,
    an unwritable root and folders that are missing or hold no recordings are refused before any work."""
    check_publishable(DATASET_ID, config.version, config.root)
    markers_dir = ue_adl_markers_dir(config.markers_dir)
    angles_dir = ue_adl_dir(config.angles_dir)
    marker_files = find_csv_files(markers_dir)
    if not marker_files:
        raise NoMarkerFilesError(
            f"{markers_dir}: no *.csv marker files in this folder or below it; point --markers-dir or "
            "$MOTIONSETS_UE_ADL_MARKERS_DIR at the folder holding one folder of Vicon Nexus CSVs per subject"
        )
    recordings, problems = load_recordings(markers_dir)
    subjects = read_subjects(angles_dir, problems)
    angle_files = {p.name: p for p in trial_files(angles_dir)}
    episodes: list[Episode] = []
    whole: list[str] = []
    aligned: list[str] = []
    used_angle_files: list[Path] = []
    for rec in recordings:
        forearm_static = forearm_frames(static_landmarks_thorax(rec))
        for t in rec.trials:
            te = trial_episodes(rec, t, angle_files, subjects, problems, forearm_static)
            for ep, split in ((te.whole, whole), (te.aligned, aligned)):
                if ep is not None:
                    episodes.append(ep)
                    split.append(ep.meta.episode_id)
            if te.aligned is not None:
                used_angle_files.append(angle_files[Path(str(te.aligned.meta.extra["angle_file"])).name])
    if config.strict and problems:
        raise RealDataImportError(problems, f"{DATASET_ID} (strict)")
    if not episodes:
        raise RealDataImportError(
            problems or [ImportProblem.at(markers_dir, "no trial")], f"{DATASET_ID}: nothing to import"
        )
    table = {
        s: {"upper_arm_m": i.upper_arm_m("right"), "forearm_m": i.forearm_m("right")}
        for s, i in subjects.items()
    }
    geometry = reach_geometry(recordings, markers_dir.name, table, [str(p) for p in problems])
    inputs = [*marker_files, *used_angle_files]
    prov = make_provenance(
        command=command_line(
            "motionsets.real.markers",
            {"publish": True, "--version": config.version, "--strict": config.strict},
        ),
        config={
            # where the dataset goes is not part of what it is: a build elsewhere has the same bytes
            **config.model_dump(mode="json", exclude={"root"}),
            "markers_dir": str(markers_dir),
            "angles_dir": str(angles_dir),
            "input_sha256": _input_sha256(inputs, markers_dir.parent),
            "files_seen": len(inputs),
        },
        source=MARKERS_SOURCE,
        packages=("motionsets", "numpy", "scipy", "h5py", "pydantic", "openpyxl"),
    )
    return publish_dataset(
        dataset_id=DATASET_ID,
        version=config.version,
        episodes=episodes,
        channels=channel_specs(),
        provenance=prov,
        variation=_variation(geometry, len(aligned)),
        description=_description(len(whole), len(aligned), len(recordings)),
        license="MIT",
        splits={WHOLE_SPLIT: whole, ALIGNED_SPLIT: aligned},
        root=config.root,
    )


def _variation(geometry: ReachGeometry, n_aligned: int) -> dict:
    subjects = {
        s.subject: {
            "arm_m": s.segment_lengths.arm_m,
            "upper_arm_m": s.segment_lengths.upper_arm_m,
            "forearm_m": s.segment_lengths.forearm_m,
            "hand_m": s.segment_lengths.hand_m,
            "lab_forward_axis": s.frame.forward_axis_lab,
            "glenohumeral_centre": s.glenohumeral.method,
        }
        for s in geometry.subjects
    }
    return {
        "database": "UE_ADLdatabase marker recordings",
        "sampling_rate_hz": 100.0,
        "lowpass_cutoff_hz": LOWPASS_CUTOFF_HZ,
        "onset_fraction_of_peak_speed": ONSET_FRACTION_OF_PEAK,
        "aligned_episodes": n_aligned,
        "reach_geometry": _summary(geometry),
        "subjects": subjects,
        "import_problems": list(geometry.problems),
    }


def _description(n_whole: int, n_aligned: int, n_subjects: int) -> str:
    return (
        f"Measured landmark trajectories of the UE_ADLdatabase's right-arm reaching trials (reach forward, reach "
        f"across; Huang, San Francisco State University; MIT), {n_subjects} subjects: the glenohumeral centre "
        "(SCoRE functional centre), the elbow centre (epicondyle midpoint), the wrist centre (styloid midpoint) and "
        "the index fingertip marker, reconstructed from the Vicon clusters calibrated on each subject's static "
        "trial, in the subject's thorax frame (x forward, y left, z up, m; origin at the shoulder centre at rest "
        "before the movement), low-passed at 10 Hz like the database's angle files. "
        f"Split `{WHOLE_SPLIT}`: {n_whole} trials rest to rest (episode `<trial>_whole`; extras give the onset, "
        f"peak and offset frames at 3 % of peak fingertip speed). Split `{ALIGNED_SPLIT}`: {n_aligned} of them cut "
        "frame by frame like the matching `*angles.csv` episode of the `ue-adl` dataset (same episode id; the "
        "file's first row is the marker frame where its finger velocity correlates best with the marker speed). "
        "The five arm angles are measured from the landmarks in the simulated arm's convention motionsets-arm-v1. "
        "Variation `reach_geometry`: the population's measured reach geometry (median [quartiles] (range) of the "
        "subjects' medians; positions relative to the shoulder centre at rest, m)."
    )
