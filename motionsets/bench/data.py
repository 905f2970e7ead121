"""Gather the benchmark's data: the real ``ue-adl`` episodes and the synthetic datasets, in one convention.

Real data come from ``real_dir`` (imported in memory with :func:`motionsets.real.ue_adl.import_ue_adl`,
sign anomalies corrected as the importer does by default; version ``0.0.0``, its input checksum beside it),
else from the store's ``ue-adl``, else from the default UE_ADL folder. Synthetic datasets come from the store.

Versions are resolved once, here (:class:`DataVersions`: pinned, or the newest present), and never mixed:
twins of two versions, or a dataset present only at another version than the pinned one, raise
:class:`BenchDataError`. The benchmark never makes data: a missing twin is reported with the command that makes
it (``BenchData.twins_command``), which the user runs (``motionsets`` never imports or starts ``generators``).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

import motionsets
from motionsets.bench.scenarios import CIRCLE8_ID, REAL_TASKS, BenchData, Segments, twin_id
from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS, TIME
from motionsets.commands import command_line
from motionsets.conventions import SIM_CONVENTION, UE_ADL_CONVENTION, ue_adl_to_sim
from motionsets.episode import Episode
from motionsets.ids import parse_version
from motionsets.real.ue_adl import DATASET_ID as REAL_ID
from motionsets.real.ue_adl import import_ue_adl
from motionsets.real.ue_adl.subjects import HAND_PER_HEIGHT  # the hand is not measured: a fraction of height
from motionsets.store import list_datasets, read_manifest, resolve
from motionsets.store.errors import MotionsetsError
from schemas import SEMVER_PATTERN, DatasetManifest, DatasetRef

__all__ = [
    "HAND_PER_HEIGHT",
    "IN_MEMORY_VERSION",
    "REAL_ID",
    "BenchDataError",
    "DataVersions",
    "data_versions",
    "load_bench_data",
    "manifests_of",
]

#: The version of real data imported in memory (not a published dataset): its input checksum identifies it.
IN_MEMORY_VERSION = "0.0.0"
#: Channels the benchmark reads (the rest stays on disk).
KEEP = (TIME, *SHOULDER_CHANNELS, *ELBOW_CHANNELS, "phase", "target_id")


class BenchDataError(MotionsetsError):
    """The data the benchmark needs is not there, or is there in versions it must not mix."""


class DataVersions(BaseModel):
    """The dataset versions a run reads; None: the newest present (resolved once, at the start)."""

    model_config = ConfigDict(extra="forbid")

    real: str | None = Field(
        default=None,
        pattern=SEMVER_PATTERN,
        description=(
            f"version of the store's {REAL_ID} ({IN_MEMORY_VERSION}: imported in memory from the UE_ADL folder, "
            "as --real-dir does)"
        ),
    )
    twins: str | None = Field(
        default=None,
        pattern=SEMVER_PATTERN,
        description="version of every synthetic twin reaching-ue-adl-<subject>",
    )
    circle8: str | None = Field(default=None, pattern=SEMVER_PATTERN, description=f"version of {CIRCLE8_ID}")


def _in_sim_convention(ep: Episode, convention: str) -> Episode:
    ch = {k: np.asarray(ep.channels[k]) for k in KEEP if k in ep.channels}
    if convention == UE_ADL_CONVENTION:
        ch = ue_adl_to_sim(ch)
    elif convention != SIM_CONVENTION:
        raise BenchDataError(f"episode {ep.meta.episode_id}: unknown angle convention {convention!r}")
    return Episode(meta=ep.meta, channels={k: np.asarray(v) for k, v in ch.items()})


def _select_real(eps: Sequence[Episode], convention: str) -> list[Episode]:
    return [
        _in_sim_convention(e, convention) for e in eps if e.meta.side == "right" and e.meta.task in REAL_TASKS
    ]


def _real_from_dir(real_dir: str | Path | None, notes: list[str]):
    res = import_ue_adl(real_dir)  # RealDataNotFoundError (a MotionsetsError) says where to get the database
    real = _select_real(res.episodes, UE_ADL_CONVENTION)
    if not real:
        found = (
            "; ".join(str(p) for p in res.problems[:3])
            or f"{res.files_seen} CSV file(s), none of them usable"
        )
        raise BenchDataError(
            f"no right-arm {' or '.join(REAL_TASKS)} trial could be read from {res.real_dir}: "
            f"{found}. Point --real-dir (or $MOTIONSETS_UE_ADL_DIR) at the UE_ADLdatabase folder "
            "holding ADLinfo.xlsx and the subject folders."
        )
    segs = {
        s: Segments(i.upper_arm_m("right"), i.forearm_m("right"), i.hand_m) for s, i in res.subjects.items()
    }
    if res.problems:
        notes.append(
            f"{len(res.problems)} UE_ADL input problem(s) left files out: "
            + "; ".join(str(p) for p in res.problems[:3])
        )
    notes.append(f"real data imported in memory from {res.real_dir} (sha256 {res.input_sha256[:12]})")
    return (
        real,
        DatasetRef(dataset_id=REAL_ID, version=IN_MEMORY_VERSION),
        segs,
        res.input_sha256,
        res.real_dir,
    )


def _checksum(ds) -> str:
    m = ds.manifest
    entry = m.files.get(m.storage.data_file) if m.files else None
    return entry.sha256 if entry is not None else "unknown"


def _real_from_store(ds):
    segs = {}
    for s, info in (ds.manifest.variation_mapping().get("subjects") or {}).items():
        segs[s] = Segments(
            float(info["right_upper_arm_m"]),
            float(info["right_forearm_m"]),
            HAND_PER_HEIGHT * float(info["height_m"]),
        )
    ref = DatasetRef(dataset_id=ds.dataset_id, version=ds.version)
    return _select_real(list(ds), ds.manifest.angle_convention), ref, segs, _checksum(ds)


def _present_versions() -> dict[str, list[str]]:
    """dataset id -> the versions in the store (data root and shipped releases), oldest first."""
    out: dict[str, list[str]] = defaultdict(list)
    for d in list_datasets():
        out[d.dataset_id].append(d.version)
    return out


def _pick(dataset_id: str, present: list[str], pinned: str | None, how_to_make: str) -> str | None:
    """The version to read: ``pinned``, else the newest present; None when there is none. A dataset present
    only at other versions than the pinned one is an error, not a silent fallback."""
    if pinned is None:
        return present[-1] if present else None
    if present and pinned not in present:
        raise BenchDataError(
            f"{dataset_id}@{pinned} is pinned but the store has {dataset_id} only at "
            f"{', '.join(present)}: pin one of those, or {how_to_make} at {pinned}"
        )
    return pinned if present else None


def _twins_version(subjects: Sequence[str], present: dict[str, list[str]], pinned: str | None) -> str | None:
    """One version for every subject's twin: ``pinned``, else the newest, which every twin present must have."""
    if pinned is not None:
        for s in subjects:
            _pick(twin_id(s), present.get(twin_id(s), []), pinned, "make its twin")
        return pinned
    newest: dict[str, list[str]] = defaultdict(list)
    for s in subjects:
        if present.get(twin_id(s)):
            newest[present[twin_id(s)][-1]].append(s)
    if len(newest) > 1:
        listed = "; ".join(
            f"{v}: {', '.join(ss)}" for v, ss in sorted(newest.items(), key=lambda x: parse_version(x[0]))
        )
        raise BenchDataError(
            f"the synthetic twins are of several versions (newest of each: {listed}); the "
            "benchmark does not mix them: pin one with --twins-version, or remake the others at "
            "one version"
        )
    return next(iter(newest), None)


def _load(dataset_id: str, version: str):
    ds = motionsets.load(dataset_id, version=version)
    eps = [_in_sim_convention(e, ds.manifest.angle_convention) for e in ds]
    return (
        DatasetRef(dataset_id=ds.dataset_id, version=ds.version),
        eps,
        _checksum(ds),
        ds.manifest.variation_mapping(),
    )


def _arm_segments(variation: dict) -> Segments | None:
    arm = variation.get("arm") or {}
    try:
        return Segments(float(arm["upper_arm_m"]), float(arm["forearm_m"]), float(arm["hand_m"]))
    except (KeyError, TypeError, ValueError):
        return None


def _real(real_dir: str | Path | None, pinned: str | None, notes: list[str]):
    if real_dir is not None:
        if pinned not in (None, IN_MEMORY_VERSION):
            raise BenchDataError(
                f"--real-dir imports the real data in memory ({REAL_ID}@{IN_MEMORY_VERSION}); "
                f"{REAL_ID}@{pinned} names the store's: give one or the other"
            )
        return _real_from_dir(real_dir, notes)
    if pinned != IN_MEMORY_VERSION:
        publish = "publish it (python -m motionsets.real.ue_adl --real-dir DIR)"
        version = _pick(REAL_ID, _present_versions().get(REAL_ID, []), pinned, publish)
        if version is not None:
            real, ref, segs, sha = _real_from_store(motionsets.load(REAL_ID, version=version))
            notes.append(f"real data: {ref} from the store")
            return real, ref, segs, sha, None
        if pinned is not None:
            raise BenchDataError(
                f"{REAL_ID}@{pinned} is pinned but the store has no {REAL_ID}: {publish}, or "
                "give --real-dir to import the database in memory"
            )
    return _real_from_dir(None, notes)


def load_bench_data(
    real_dir: str | Path | None = None, versions: DataVersions | None = None, synthetic: bool = True
) -> BenchData:
    """Real and synthetic episodes for the scenarios (see :mod:`motionsets.bench.scenarios`).

    ``versions`` pins dataset versions (default: the newest present); ``synthetic`` False reads the real data
    only. Missing synthetic datasets are left out (the scenarios that need them raise
    :class:`~motionsets.bench.scenarios.ScenarioUnavailable`, naming the command that makes them). Raises
    :class:`BenchDataError` (or the importer's :class:`~motionsets.paths.RealDataNotFoundError`) when the real
    data cannot be read or versions would be mixed.
    """
    versions = versions or DataVersions()
    notes: list[str] = []
    real, ref, segs, sha, folder = _real(real_dir, versions.real, notes)
    # the generator reads the store's ue-adl itself when there is one, else the folder the data came from
    command = command_line("generators.twins", {"--real-dir": str(folder) if folder else None})
    data = BenchData(
        real=real,
        real_ref=ref,
        segments=segs,
        checksums={str(ref): sha},
        notes=notes,
        twins_command=command,
        sign_corrected={
            e.meta.subject: str(e.meta.extra["sign_corrected"])
            for e in real
            if "sign_corrected" in e.meta.extra
        },
    )
    if not synthetic:
        return data
    present = _present_versions()
    data.twins_version = _twins_version(data.subjects, present, versions.twins)
    for s in data.subjects:
        if data.twins_version is None or data.twins_version not in present.get(twin_id(s), []):
            continue  # missing: the scenarios that need it say so
        tref, eps, tsha, _ = _load(twin_id(s), data.twins_version)
        data.twins[s] = (tref, eps)
        data.checksums[str(tref)] = tsha
    circle8 = _pick(
        CIRCLE8_ID,
        present.get(CIRCLE8_ID, []),
        versions.circle8,
        "build it (python -m generators.reaching --height 0.90)",
    )
    if circle8 is not None:
        cref, eps, csha, variation = _load(CIRCLE8_ID, circle8)
        data.circle8 = (cref, eps)
        data.checksums[str(cref)] = csha
        arm = _arm_segments(variation)
        if arm is not None:
            data.segments["synthetic"] = arm
    return data


def data_versions(data: BenchData) -> DataVersions:
    """The versions ``data`` was read at (twins: the pinned or newest version, None when there is none)."""
    return DataVersions(
        real=data.real_ref.version,
        twins=data.twins_version,
        circle8=data.circle8[0].version if data.circle8 else None,
    )


def manifests_of(refs: Sequence[DatasetRef]) -> dict[str, DatasetManifest]:
    """``str(ref)`` -> manifest, for the refs whose exact version is in the store (data files are not read)."""
    out = {}
    for ref in refs:
        try:
            out[str(ref)] = read_manifest(resolve(ref.dataset_id, ref.version))
        except motionsets.DatasetNotFoundError:
            continue
    return out
