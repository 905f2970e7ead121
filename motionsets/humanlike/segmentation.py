"""Segmentation: the movements (onset to offset) of a real or synthetic dataset, with their joint angles in one
convention, their fingertip speed and, where known, the fingertip path (see :mod:`motionsets.humanlike`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from motionsets import kinematics as kin
from motionsets.conventions import SIM_CONVENTION, convert, fingertip_position
from motionsets.real.ue_adl.layout import FINGER_SPEED_TO_M_S
from motionsets.real.ue_adl.subjects import HAND_PER_HEIGHT

DEFAULT_JOINTS: tuple[str, ...] = (
    "shoulder_flexion_deg",
    "shoulder_abduction_deg",
    "shoulder_rotation_deg",
    "elbow_flexion_deg",
    "forearm_pronation_deg",
)
DEFAULT_TASKS: tuple[str, ...] = ("reach_forward", "reach_across")
#: target_id -> task of the synthetic twins of the UE_ADL protocol (target 1 forward, 2 across).
DEFAULT_TASK_MAP: dict[int, str] = {1: "reach_forward", 2: "reach_across"}
#: Shortest movement (frames) kept: shorter ``phase == 1`` runs are not reaches.
MIN_MOVEMENT_FRAMES = 5


@dataclass
class Movement:
    """One movement (onset to offset) of one episode."""

    source: Literal["real", "synthetic"]
    task: str
    subject: str | None
    episode_id: str
    fs: float
    angles: dict[str, np.ndarray]  # in the real dataset's convention
    speed: np.ndarray  # m/s (real: finger_speed x FINGER_SPEED_TO_M_S)
    fingertip: np.ndarray | None  # (T, 3) m, shoulder-centred (real: from FK, estimated)


def _fs(time_s: np.ndarray) -> float:
    dt = np.median(np.diff(np.asarray(time_s, dtype=float)))
    return float(1.0 / dt)


def _synthetic_task(meta, real_tasks: set[str], task_map: Mapping[int, str]) -> str | None:
    if meta.task in real_tasks:
        return meta.task
    t = meta.extra.get("ue_adl_task") if meta.extra else None
    if isinstance(t, str):
        return t
    if meta.target_id is not None and meta.target_id in task_map:
        return task_map[meta.target_id]
    return None


def _runs(mask: np.ndarray, min_len: int) -> list[tuple[int, int]]:
    """(start, stop) of each run of True in ``mask`` at least ``min_len`` frames long."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts, stops = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
    return [(int(a), int(b)) for a, b in zip(starts, stops, strict=True) if b - a >= min_len]


def movements(
    ds,
    joints: Sequence[str] = DEFAULT_JOINTS,
    side: str | None = "right",
    to_convention: str | None = None,
    real_tasks: set[str] | None = None,
    task_map: Mapping[int, str] | None = None,
    real_fk: bool = False,
) -> list[Movement]:
    """The movements of a dataset (see :mod:`motionsets.humanlike`), angles in ``to_convention`` (default: the
    dataset's); ``real_fk`` computes real fingertip paths by forward kinematics (an estimate)."""
    manifest = ds.manifest
    conv = manifest.angle_convention
    target_conv = to_convention or conv
    is_real = any(e.meta.source == "real" for e in ds.episodes)
    variation = manifest.variation if isinstance(manifest.variation, dict) else {}
    subjects = variation.get("subjects", {})
    if task_map is None:
        task_map = DEFAULT_TASK_MAP if str(variation.get("layout", "")).replace("_", "-") == "ue-adl" else {}
    view = ds.filter(side=side) if side is not None and is_real else ds
    out: list[Movement] = []
    for ep in view.episodes:
        meta = ep.meta
        ch = ep.channels
        if meta.source == "real":
            task = meta.task
            if real_tasks is not None and task not in real_tasks:
                continue
            spans = [(0, meta.n_frames)]
        else:
            task = _synthetic_task(meta, real_tasks or set(DEFAULT_TASKS), task_map)
            if task is None:
                continue
            spans = (
                _runs(np.asarray(ch["phase"]) == 1, MIN_MOVEMENT_FRAMES)
                if "phase" in ch
                else [(0, meta.n_frames)]
            )
        fs = _fs(ch["time_s"])
        raw = {j: np.asarray(ch[j], dtype=float) for j in joints if j in ch}
        # conversion needs all five arm angles; with fewer, the dataset's own convention is kept
        angles_all = convert(raw, conv, target_conv) if set(DEFAULT_JOINTS) <= set(raw) else raw
        for a, b in spans:
            if b - a < MIN_MOVEMENT_FRAMES:
                continue
            angles = {j: np.asarray(angles_all[j])[a:b] for j in joints if j in angles_all}
            tip = None
            if "fingertip_pos_m" in ch:
                tip = np.asarray(ch["fingertip_pos_m"], dtype=float)[a:b]
                speed = kin.speed(tip, fs)
            elif "finger_speed" in ch:
                speed = np.asarray(ch["finger_speed"], dtype=float)[a:b] * FINGER_SPEED_TO_M_S
                info = subjects.get(meta.subject or "")
                if real_fk and info and set(DEFAULT_JOINTS) <= set(raw):
                    sim = convert(raw, conv, SIM_CONVENTION)
                    s = meta.side or "right"
                    tip = fingertip_position(
                        {k: np.asarray(v)[a:b] for k, v in sim.items()},
                        info[f"{s}_upper_arm_m"],
                        info[f"{s}_forearm_m"],
                        HAND_PER_HEIGHT * info["height_m"],
                    )
            else:
                continue
            out.append(Movement(meta.source, task, meta.subject, meta.episode_id, fs, angles, speed, tip))
    return out
