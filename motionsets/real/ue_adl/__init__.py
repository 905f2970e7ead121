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
  reported with file and line and skipped; the other files are imported. Symbolic links (to subject folders
  or to files) are followed; a folder without any trial file is refused (:class:`NoTrialFilesError`).

Modules, each one concern: :mod:`.layout` (the database's file names, columns and source; the channels),
:mod:`.subjects` (``ADLinfo.xlsx``), :mod:`.trials` (finding and reading trial files), :mod:`.anomalies`
(sign anomalies: detection and treatment), :mod:`.importer` (:func:`import_ue_adl`: all of it, in memory),
:mod:`.publish` (:func:`run`: writes ``ue-adl@<version>``), :mod:`.cli` (``python -m motionsets.real.ue_adl``).
"""

from motionsets.real.ue_adl.anomalies import (
    ANOMALY_CHANNELS,
    SignAnomaly,
    SignScore,
    detect_sign_anomalies,
    sign_scores,
    treat_sign_anomalies,
)
from motionsets.real.ue_adl.cli import main
from motionsets.real.ue_adl.importer import NoTrialFilesError, UEADLImport, import_ue_adl
from motionsets.real.ue_adl.layout import (
    ANGLE_COLUMNS,
    DATASET_ID,
    EXTRA_COLUMNS,
    FINGER_SPEED_TO_M_S,
    FS_HZ,
    SCAPULA_CHANNELS,
    SIDES,
    SOURCE,
    SUBJECT_TABLE,
    TASKS,
    TRIAL_FILE_RE,
    channel_specs,
)
from motionsets.real.ue_adl.publish import UEADLConfig, run
from motionsets.real.ue_adl.subjects import HAND_PER_HEIGHT, SubjectInfo, read_subjects
from motionsets.real.ue_adl.trials import read_trial, trial_files

__all__ = [
    "ANGLE_COLUMNS",
    "ANOMALY_CHANNELS",
    "DATASET_ID",
    "EXTRA_COLUMNS",
    "FINGER_SPEED_TO_M_S",
    "FS_HZ",
    "HAND_PER_HEIGHT",
    "SCAPULA_CHANNELS",
    "SIDES",
    "SOURCE",
    "SUBJECT_TABLE",
    "TASKS",
    "TRIAL_FILE_RE",
    "NoTrialFilesError",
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
    "treat_sign_anomalies",
    "trial_files",
]
