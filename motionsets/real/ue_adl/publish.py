"""Publishing the import as the ``ue-adl`` Real dataset: its configuration, description, provenance and
variation, written with its card by :func:`motionsets.publish.publish_dataset`."""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from motionsets.commands import command_line
from motionsets.conventions import UE_ADL_CONVENTION
from motionsets.provenance import make_provenance
from motionsets.publish import publish_dataset
from motionsets.real.errors import RealDataImportError
from motionsets.real.ue_adl.anomalies import Treatment
from motionsets.real.ue_adl.importer import UEADLImport, import_ue_adl
from motionsets.real.ue_adl.layout import DATASET_ID, FS_HZ, SOURCE, channel_specs
from motionsets.store import check_publishable

#: How the description names each treatment of the anomalies.
_TREATMENT_TEXT = {
    "correct": "negated to the majority's sign (extra.sign_corrected)",
    "keep": "kept as recorded (extra.sign_anomaly)",
    "drop": "left out",
}


class UEADLConfig(BaseModel):
    """Configuration of ``python -m motionsets.real.ue_adl``."""

    model_config = ConfigDict(extra="forbid")

    real_dir: str | None = Field(
        default=None, description="UE_ADLdatabase folder (default $MOTIONSETS_UE_ADL_DIR)"
    )
    version: str = Field(default="1.0.0", description="dataset version to publish")
    root: str | None = Field(default=None, description="data root (default $MOTIONSETS_DATA_ROOT)")
    anomalies: Treatment = Field(
        default="correct", description="treatment of subjects whose channels have the opposite sign"
    )
    strict: bool = Field(default=False, description="refuse to publish when any input file has a problem")


def run(config: UEADLConfig) -> Path:
    """Import and publish ``ue-adl@<version>``; returns the dataset folder. A bad or published version and an
    unwritable root are refused before the import."""
    check_publishable(DATASET_ID, config.version, config.root)
    result = import_ue_adl(config.real_dir, config.anomalies)
    if config.strict and result.problems:
        raise RealDataImportError(result.problems, f"{DATASET_ID} (strict)")
    if not result.episodes:
        # every trial file gave a problem (import_ue_adl refuses a folder without trial files)
        raise RealDataImportError(result.problems, f"{DATASET_ID}: nothing to import")
    command = command_line(
        "motionsets.real.ue_adl",
        {"--version": config.version, "--anomalies": config.anomalies, "--strict": config.strict},
    )
    used = {e.meta.subject for e in result.episodes}
    prov = make_provenance(
        command=command,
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
    return publish_dataset(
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


def _description(result: UEADLImport, anomalies: Treatment) -> str:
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
        lines.append(f"Sign anomalies detected from the data: {desc}; {_TREATMENT_TEXT[anomalies]}.")
    if result.problems:
        lines.append(f"{len(result.problems)} input problem(s) left files out (variation.import_problems).")
    return " ".join(lines)
