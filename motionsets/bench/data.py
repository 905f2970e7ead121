"""Gather the benchmark's data: the real ``ue-adl`` episodes and the synthetic datasets, in one convention.

Real data come from ``--real-dir`` (imported in memory with :func:`motionsets.real.ue_adl.import_ue_adl`,
sign anomalies corrected as the importer does by default), else from the store's ``ue-adl``, else from the
default UE_ADL folder. Synthetic datasets come from the store; missing twins can be made by running the
generator's command as a subprocess (``motionsets`` never imports ``generators``).
"""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from motionsets.bench.scenarios import CIRCLE8_ID, REAL_TASKS, BenchData, Segments, twin_id
from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS, TIME
from motionsets.conventions import SIM_CONVENTION, UE_ADL_CONVENTION, ue_adl_to_sim
from motionsets.episode import Episode
from schemas import DatasetRef

__all__ = ["TWINS_COMMAND", "load_bench_data"]

#: The generator's command that makes the synthetic twins (run as a subprocess, never imported).
TWINS_COMMAND = ("-m", "generators.twins", "--real-dir")
#: Channels the benchmark reads (the rest stays on disk).
KEEP = (TIME, *SHOULDER_CHANNELS, *ELBOW_CHANNELS, "phase", "target_id")
#: Forearm + hand lengths of a UE_ADL subject: the hand is not measured; 0.108 x height (Winter 2009).
HAND_PER_HEIGHT = 0.108


def _in_sim_convention(ep: Episode, convention: str) -> Episode:
    ch = {k: np.asarray(ep.channels[k]) for k in KEEP if k in ep.channels}
    if convention == UE_ADL_CONVENTION:
        ch = ue_adl_to_sim(ch)
    elif convention != SIM_CONVENTION:
        raise ValueError(f"episode {ep.meta.episode_id}: unknown angle convention {convention!r}")
    return Episode(meta=ep.meta, channels={k: np.asarray(v) for k, v in ch.items()})


def _select_real(eps: Sequence[Episode], convention: str) -> list[Episode]:
    return [_in_sim_convention(e, convention) for e in eps
            if e.meta.side == "right" and e.meta.task in REAL_TASKS]


def _real_from_dir(real_dir: str | Path | None, notes: list[str]):
    from motionsets.real.ue_adl import DATASET_ID, import_ue_adl

    res = import_ue_adl(real_dir)
    segs = {s: Segments(i.upper_arm_m("right"), i.forearm_m("right"), i.hand_m) for s, i in res.subjects.items()}
    if res.problems:
        notes.append(f"{len(res.problems)} UE_ADL input problem(s) left files out: "
                     + "; ".join(str(p) for p in res.problems[:3]))
    # imported in memory, not a published version: 0.0.0 with the input checksum beside it
    ref = DatasetRef(dataset_id=DATASET_ID, version="0.0.0")
    notes.append(f"real data imported in memory from {res.real_dir} (sha256 {res.input_sha256[:12]})")
    return _select_real(res.episodes, UE_ADL_CONVENTION), ref, segs, res.input_sha256


def _checksum(ds) -> str:
    m = ds.manifest
    entry = m.files.get(m.storage.data_file) if m.files else None
    return entry.sha256 if entry is not None else "unknown"


def _real_from_store(ds):
    segs = {}
    for s, info in (ds.manifest.variation.get("subjects") or {}).items():
        segs[s] = Segments(float(info["right_upper_arm_m"]), float(info["right_forearm_m"]),
                           HAND_PER_HEIGHT * float(info["height_m"]))
    ref = DatasetRef(dataset_id=ds.dataset_id, version=ds.version)
    return _select_real(list(ds), ds.manifest.angle_convention), ref, segs, _checksum(ds)


def _synthetic(dataset_id: str):
    import motionsets

    try:
        ds = motionsets.load(dataset_id)
    except motionsets.DatasetNotFoundError:
        return None
    eps = [_in_sim_convention(e, ds.manifest.angle_convention) for e in ds]
    return DatasetRef(dataset_id=ds.dataset_id, version=ds.version), eps, _checksum(ds), ds.manifest.variation


def _arm_segments(variation: dict) -> Segments | None:
    arm = variation.get("arm") or {}
    try:
        return Segments(float(arm["upper_arm_m"]), float(arm["forearm_m"]), float(arm["hand_m"]))
    except (KeyError, TypeError, ValueError):
        return None


def make_twins(real_dir: Path, timeout_s: float = 1800) -> str:
    """Run the generator's twin command; returns a message (what happened)."""
    cmd = [sys.executable, *TWINS_COMMAND, str(real_dir)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s, check=False)
    except subprocess.TimeoutExpired:
        return f"`{' '.join(cmd[1:])}` timed out after {timeout_s:.0f} s"
    if p.returncode != 0:
        tail = (p.stderr or p.stdout).strip().splitlines()[-1:] or ["(no output)"]
        return f"`python {' '.join(cmd[1:])}` failed (exit {p.returncode}): {tail[0]}"
    return f"made the synthetic twins with `python {' '.join(cmd[1:])}`"


def load_bench_data(real_dir: str | Path | None = None, generate: bool = False) -> BenchData:
    """Real and synthetic episodes for the scenarios (see :mod:`motionsets.bench.scenarios`)."""
    import motionsets
    from motionsets.paths import ue_adl_dir

    notes: list[str] = []
    checks: dict[str, str] = {}
    store_real = None
    if real_dir is None:
        try:
            store_real = motionsets.load("ue-adl")
        except motionsets.DatasetNotFoundError:
            store_real = None
    if store_real is not None:
        real, ref, segs, sha = _real_from_store(store_real)
        notes.append(f"real data: {ref} from the store")
    else:
        real, ref, segs, sha = _real_from_dir(real_dir, notes)
    checks[str(ref)] = sha
    sign = {e.meta.subject: str(e.meta.extra["sign_corrected"]) for e in real if "sign_corrected" in e.meta.extra}
    subjects = sorted({e.meta.subject for e in real if e.meta.subject})
    twins = {}
    for attempt in range(2):
        missing = []
        for s in subjects:
            got = _synthetic(twin_id(s))
            if got is None:
                missing.append(s)
                continue
            tref, eps, tsha, _ = got
            twins[s] = (tref, eps)
            checks[str(tref)] = tsha
        if not missing or attempt == 1 or not generate:
            break
        notes.append(make_twins(ue_adl_dir(real_dir)))
    circle8 = None
    got = _synthetic(CIRCLE8_ID)
    if got is not None:
        cref, eps, csha, variation = got
        circle8 = (cref, eps)
        checks[str(cref)] = csha
        arm = _arm_segments(variation)
        if arm is not None:
            segs["synthetic"] = arm
    return BenchData(real=real, real_ref=ref, segments=segs, sign_corrected=sign, twins=twins, circle8=circle8,
                     checksums=checks, notes=notes)
