"""What every exporter shares: errors, the atomic output folder, the channel mapping, the frame rate."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np

from motionsets.channels import (
    ACTION,
    ELBOW_CHANNELS,
    FINGERTIP_POS,
    JOINT_ANGLE_CHANNELS,
    POINT_POS,
    TIME,
)
from motionsets.paths import TMP_PREFIX
from schemas import MotionsetsError


class ExportError(MotionsetsError, ValueError):
    """An export cannot be made (unknown format, missing library, data the format cannot hold)."""


class ExportExistsError(MotionsetsError, FileExistsError):
    """The export's output exists and ``overwrite`` was not given."""


@contextlib.contextmanager
def staged_dir(dest: Path, *, overwrite: bool) -> Iterator[Path]:
    """Yield an empty hidden folder beside ``dest``; on success rename it to ``dest`` (atomically on POSIX).

    ``dest`` existing raises :class:`ExportExistsError` unless ``overwrite``; with ``overwrite`` the old folder
    is moved aside first and deleted only after the new one is in place. On any error the staged folder is
    removed and ``dest`` is left as it was.
    """
    dest = Path(dest)
    if dest.exists() and not overwrite:
        raise ExportExistsError(f"{dest} exists; pass overwrite=True (CLI: --overwrite) to replace it")
    dest.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f"{TMP_PREFIX}{dest.name}-", dir=dest.parent))
    umask = os.umask(0)
    os.umask(umask)
    stage.chmod(0o777 & ~umask)  # mkdtemp makes it 0700; the export gets the permissions of a plain mkdir
    try:
        yield stage
        old = None
        if dest.exists():
            old = dest.with_name(f"{TMP_PREFIX}{dest.name}-old-{os.getpid()}")
            os.replace(dest, old)
        os.replace(stage, dest)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise


def require(module: str, extra: str, why: str):
    """Import an optional library or raise :class:`ExportError` saying how to install it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as err:
        raise ExportError(f"{why} needs the '{module}' package ({err}); install it with {extra}") from None


def common_channels(episodes: Sequence) -> set[str]:
    """Channels every episode has."""
    names = set(episodes[0].channels)
    for ep in episodes[1:]:
        names &= set(ep.channels)
    return names


def joint_channels(episodes: Sequence, exclude: Sequence[str] = ()) -> list[str]:
    """The joint-angle channels every episode has, proximal to distal, less ``exclude``."""
    have = common_channels(episodes)
    return [c for c in JOINT_ANGLE_CHANNELS if c in have and c not in exclude]


def frame_rate_hz(episodes: Sequence) -> int:
    """The integer frame rate of the dataset from ``time_s`` (LeRobot and the card need one rate).

    Raises :class:`ExportError` when the spacing is irregular (beyond 1 %) or not an integer rate.
    """
    dts = []
    for ep in episodes:
        t = np.asarray(ep.channels[TIME], dtype=np.float64)
        if t.size >= 2:
            d = np.diff(t)
            dts.append(d)
    if not dts:
        raise ExportError("no episode has 2 frames or more: the frame rate is unknown")
    d = np.concatenate(dts)
    dt = float(np.median(d))
    if dt <= 0 or np.max(np.abs(d - dt)) > 0.01 * dt:
        raise ExportError(
            f"time_s is not evenly spaced (median step {dt:g} s, extremes {d.min():g}..{d.max():g} s)"
        )
    fps = 1.0 / dt
    if abs(fps - round(fps)) > 0.01:
        raise ExportError(f"frame rate {fps:g} Hz is not an integer")
    return round(fps)


def has_positions(episodes: Sequence) -> bool:
    have = common_channels(episodes)
    return FINGERTIP_POS in have and POINT_POS in have


def has_action(episodes: Sequence) -> bool:
    return ACTION in common_channels(episodes)


#: What a dataset without an ``action`` channel exports as its action: the elbow's two angles.
ACTION_FALLBACK_CHANNELS: tuple[str, ...] = ELBOW_CHANNELS
