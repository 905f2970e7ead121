"""Measured reach geometry of real subjects (from their Vicon markers), and the check of an angle convention
against those markers: two artifacts written by ``python -m motionsets.real.markers``.

Frame of every position: the subject's thorax frame (x forward, y left, z up, metres), origin at the
glenohumeral centre at rest before the movement's onset (``motionsets.real.markers.frames``).

Version history of :class:`ReachGeometry`:

- 1.0: the first version.

Version history of :class:`MarkerCheckReport`:

- 1.0: the first version (``ue-adl-v1`` forward kinematics and elbow flexion per subject).
- 1.1: ``SubjectCheck.convention_fit`` (``ue-adl-v2``: its rotation sequences against the clusters and its
  forward kinematics, leave-subject-out, with each reference geometry), ``fk_variants``, ``fit_method``,
  ``population_reference``.
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field

from schemas._base import SCHEMA_VERSION_PATTERN, Artifact

__all__ = [
    "ConventionCheck",
    "ElbowFlexionCheck",
    "ForwardKinematicsCheck",
    "GlenohumeralInfo",
    "LabToThorax",
    "MarkerCheckReport",
    "PopulationStat",
    "ReachGeometry",
    "SegmentLengths",
    "SubjectCheck",
    "SubjectReachGeometry",
    "TrialReachGeometry",
]

#: :class:`ReachGeometry`'s format version (``Artifact``'s default field value is the same 1.0).
REACH_GEOMETRY_SCHEMA_VERSION = "1.0"
#: :class:`MarkerCheckReport`'s format version.
MARKER_CHECK_SCHEMA_VERSION = "1.1"

Vector3 = tuple[float, float, float]
_STRICT = ConfigDict(extra="forbid")


class TrialReachGeometry(BaseModel):
    """One trial, from movement onset to offset (fingertip speed at 3 % of its peak)."""

    model_config = _STRICT

    trial_id: str = Field(description="<subject>_<task code><side code><trial>, as the ue-adl episode ids")
    file: str = Field(description="<subject folder>/<file name> of the marker recording")
    task: Literal["reach_forward", "reach_across"]
    trial: int
    onset_frame: int = Field(description="file frame number of the onset")
    offset_frame: int = Field(description="file frame number of the offset")
    start_m: Vector3 = Field(description="fingertip at onset, thorax frame relative to the shoulder centre")
    target_m: Vector3 = Field(description="fingertip at offset, thorax frame relative to the shoulder centre")
    table_below_shoulder_m: float = Field(
        description="height of the fingertip marker at onset below the shoulder centre (the table surface is "
        "about a marker radius plus a fingertip lower)"
    )
    target_below_shoulder_m: float = Field(
        description="height of the fingertip marker at offset below the shoulder"
    )
    reach_heading_deg: float = Field(
        description="horizontal direction onset -> offset, from x (forward) to y (left)"
    )
    reach_distance_m: float = Field(
        description="fingertip to the shoulder centre at offset (the moving shoulder)"
    )
    reach_fraction_of_arm: float = Field(
        description="reach_distance_m / the arm's length (segment_lengths.arm_m)"
    )
    shoulder_displacement_m: Vector3 = Field(
        description="shoulder centre at offset minus at onset (trunk, scapula)"
    )
    movement_time_s: float
    peak_speed_m_s: float
    time_to_peak_s: float = Field(description="onset to peak fingertip speed")
    time_to_peak_fraction: float = Field(description="time_to_peak_s / movement_time_s")
    path_length_m: float
    path_straightness: float = Field(
        description="path length / straight-line distance onset -> offset (1 = straight)"
    )
    max_path_deviation_m: float = Field(description="largest distance of the path from the straight line")


class LabToThorax(BaseModel):
    """How the subject's laboratory frame maps to its thorax frame (found from its own data)."""

    model_config = _STRICT

    rotation: tuple[Vector3, Vector3, Vector3] = Field(
        description="rows: thorax x, y, z in laboratory coordinates; thorax = rotation @ (lab - origin)"
    )
    up_axis_lab: str = Field(description="signed laboratory axis pointing up, e.g. '+Z'")
    forward_axis_lab: str = Field(description="signed laboratory axis nearest the thorax x (forward)")
    forward_off_axis_deg: float = Field(description="angle between the thorax x and that laboratory axis")
    table_tilt_deg: float | None = Field(description="angle between the table plane's normal and the up axis")
    faces_other_way: bool = Field(
        default=False,
        description="forward_axis_lab is the opposite of the one most subjects of this run share",
    )


class GlenohumeralInfo(BaseModel):
    model_config = _STRICT

    method: Literal["score", "rab_offset"] = Field(
        description="score: SCoRE functional centre (Ehrig et al. 2006); rab_offset: 17 % of acromion-epicondyle "
        "below the acromion cluster (Rab et al. 2002)"
    )
    score_median_residual_m: float | None
    score_to_offset_m: float | None = Field(description="distance between the two estimates")
    frames_used: int
    note: str


class SegmentLengths(BaseModel):
    """From the static trial's landmarks: shoulder centre -> elbow centre (epicondyle midpoint) -> wrist centre
    (styloid midpoint) -> index fingertip marker."""

    model_config = _STRICT

    upper_arm_m: float
    forearm_m: float
    hand_m: float
    arm_m: float = Field(description="the sum: the arm's length to the fingertip")
    table_upper_arm_m: float | None = Field(
        default=None, description="ADLinfo.xlsx RUA (tape, acromion to elbow)"
    )
    table_forearm_m: float | None = Field(default=None, description="ADLinfo.xlsx RLA")


class SubjectReachGeometry(BaseModel):
    model_config = _STRICT

    subject: str
    static_file: str
    frame: LabToThorax
    glenohumeral: GlenohumeralInfo
    segment_lengths: SegmentLengths
    trials: list[TrialReachGeometry]
    medians: dict[str, dict[str, float]] = Field(
        default_factory=dict, description="task -> metric -> median over the subject's trials"
    )


class PopulationStat(BaseModel):
    """Spread over subjects of each subject's median."""

    model_config = _STRICT

    task: str
    metric: str
    n_subjects: int
    median: float
    q25: float
    q75: float
    min: float
    max: float


class ReachGeometry(Artifact):
    """Measured reach geometry of every subject and trial, and the population's medians and spreads."""

    SCHEMA_VERSION: ClassVar[str] = REACH_GEOMETRY_SCHEMA_VERSION

    source: str = Field(description="the marker folder read (its name; the data are never copied)")
    settings: dict[str, float] = Field(description="thresholds and filters used (units in the keys)")
    subjects: list[SubjectReachGeometry]
    population: list[PopulationStat]
    problems: list[str] = Field(
        default_factory=list, description="every input problem, with file and line/frames"
    )


class ElbowFlexionCheck(BaseModel):
    """Elbow flexion from the landmarks (angle between the humerus, shoulder -> elbow centre, and the forearm,
    elbow -> wrist centre) against the angle file's, over the frames the two share."""

    model_config = _STRICT

    n_trials: int
    n_frames: int
    r: float = Field(description="Pearson r over all frames of the subject")
    sign: Literal[1, -1] = Field(description="sign of the regression slope file ~ landmarks")
    slope: float
    offset_deg: float = Field(description="median of file - landmarks")
    rmse_deg: float = Field(description="RMS of file - landmarks, as given")
    rmse_after_offset_deg: float = Field(description="RMS after removing offset_deg")
    static_flexion_deg: float = Field(description="the landmarks' elbow flexion in the static trial")
    offset_vs_static_deg: float = Field(
        description="median of file - (landmarks - static_flexion_deg): the offset left when the file's zero is "
        "taken to be the subject's static posture"
    )
    rmse_vs_static_deg: float = Field(description="RMS of file - (landmarks - static_flexion_deg)")


class ForwardKinematicsCheck(BaseModel):
    """Forward kinematics of the file's angles (converted to the simulator's convention) with the subject's
    landmark segment lengths, against the measured landmarks relative to the shoulder centre, thorax frame."""

    model_config = _STRICT

    convention: str
    elbow_cm: float = Field(description="median over frames of the distance")
    wrist_cm: float
    fingertip_cm: float


class ConventionCheck(BaseModel):
    """A fitted convention (``ue-adl-v2``) checked on one subject: its rotation sequences against the rigid
    clusters, and forward kinematics of the files' angles with each reference geometry
    (:attr:`MarkerCheckReport.fk_variants`), fitted on the other subjects or measured from this one's markers,
    never from its angle files."""

    model_config = _STRICT

    convention: str
    lab_faces_other_way: bool = Field(
        description="the subject faces the laboratory's -Y: the files' rotations about horizontal laboratory axes "
        "and their pronation have the other sign (handled through the subject's thorax frame)"
    )
    scapula_rotation_error_deg: float = Field(
        description="median angle between the files' scapula rotation and the acromion cluster's, since the "
        "static trial"
    )
    humerus_rotation_error_deg: float = Field(
        description="median angle between scapula x shoulder rotation of the files and the upper-arm cluster's"
    )
    reference: dict[str, Any] = Field(description="the subject's reference geometry from its markers")
    forward_kinematics: dict[str, ForwardKinematicsCheck] = Field(
        description="variant (MarkerCheckReport.fk_variants) -> medians over frames"
    )


class SubjectCheck(BaseModel):
    model_config = _STRICT

    subject: str
    n_trials_aligned: int
    alignment_median_r: float = Field(
        description="median r of the file's finger velocity with the marker speed"
    )
    alignment_lag_vs_onset_frames: float = Field(
        description="median (file's first frame - our 3 % onset), frames: how the lab's cut differs from ours"
    )
    elbow_flexion: ElbowFlexionCheck
    forward_kinematics: ForwardKinematicsCheck = Field(description="of the --convention given (ue-adl-v1)")
    convention_fit: ConventionCheck | None = Field(default=None, description="ue-adl-v2, fitted")


class MarkerCheckReport(Artifact):
    """``python -m motionsets.real.markers check``: the angle files checked against the markers, per subject
    and as medians over subjects."""

    SCHEMA_VERSION: ClassVar[str] = MARKER_CHECK_SCHEMA_VERSION

    schema_version: str = Field(
        default=MARKER_CHECK_SCHEMA_VERSION,
        pattern=SCHEMA_VERSION_PATTERN,
        description="Format version of this artifact, MAJOR.MINOR. A reader refuses another major.",
    )

    markers_dir: str
    angles_dir: str
    subjects: list[SubjectCheck]
    median: dict[str, float] = Field(description="metric -> median over subjects")
    reach_geometry: ReachGeometry
    problems: list[str] = Field(default_factory=list)
    fit_method: str = Field(default="", description="how ue-adl-v2 was fitted and evaluated")
    fk_variants: dict[str, str] = Field(
        default_factory=dict, description="forward-kinematics variant -> what geometry it uses"
    )
    population_reference: dict[str, Any] | None = Field(
        default=None, description="ue-adl-v2 reference geometry: mean over this run's subjects"
    )
