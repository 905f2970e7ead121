"""Checks of the episodes and channels given to the writer: every problem is collected, nothing is written."""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence

import numpy as np

from motionsets.channels import TIME
from motionsets.episode import Episode
from schemas import ChannelSpec

#: At most this many problems of one kind are listed (the count says how many there were).
_MAX_LISTED = 20


def _dtype_problem(arr: np.ndarray, spec: ChannelSpec) -> str | None:
    """None if ``arr`` can be stored as ``spec.dtype`` without losing meaning."""
    kind = arr.dtype.kind
    if spec.is_float:
        return None if kind in "fiub" else f"dtype {arr.dtype} cannot be stored as {spec.dtype}"
    if kind in "iub":
        info = np.iinfo(spec.dtype)
        if arr.size and (arr.min() < info.min or arr.max() > info.max):
            return f"values outside the range of {spec.dtype}"
        return None
    return f"dtype {arr.dtype} is not an integer type, as {spec.dtype} needs"


def validate_episodes(episodes: Sequence[Episode], channels: Sequence[ChannelSpec]) -> list[str]:
    """Every problem with ``episodes`` against the declared ``channels``; empty when they can be written.

    Checked: channel names unique; episode ids unique; each episode has exactly the declared channels; each
    array is ``(T, *spec.shape)`` with the same T >= 1 across the episode; dtypes castable; no NaN/inf in
    float channels; ``time_s`` strictly increasing. (Units: :class:`schemas.ChannelSpec` checks them.)
    """
    problems: list[str] = []
    specs: Mapping[str, ChannelSpec] = {c.name: c for c in channels}
    dup_ch = sorted(n for n, k in Counter(c.name for c in channels).items() if k > 1)
    if dup_ch:
        problems.append(f"channels: declared more than once: {dup_ch}")
    if not episodes:
        problems.append("episodes: none given")
    dup_ep = sorted(n for n, k in Counter(e.meta.episode_id for e in episodes).items() if k > 1)
    if dup_ep:
        problems.append(f"episodes: duplicate episode_id {dup_ep[:_MAX_LISTED]}")
    per_episode: list[str] = []
    for ep in episodes:
        eid = ep.meta.episode_id
        missing = [n for n in specs if n not in ep.channels]
        undeclared = [n for n in ep.channels if n not in specs]
        if missing:
            per_episode.append(f"episode {eid!r}: missing channel(s) {missing}")
        if undeclared:
            per_episode.append(f"episode {eid!r}: channel(s) {undeclared} not declared in `channels`")
        lengths = {}
        for name, raw in ep.channels.items():
            spec = specs.get(name)
            if spec is None:
                continue
            arr = np.asarray(raw)
            where = f"episode {eid!r}, channel {name!r}"
            expected = ("T", *spec.shape)
            if arr.ndim != 1 + len(spec.shape) or list(arr.shape[1:]) != list(spec.shape):
                per_episode.append(f"{where}: shape {arr.shape}, declared {expected}")
                continue
            lengths[name] = arr.shape[0]
            if arr.shape[0] == 0:
                per_episode.append(f"{where}: no frames")
            dtype_problem = _dtype_problem(arr, spec)
            if dtype_problem:
                per_episode.append(f"{where}: {dtype_problem}")
                continue
            if spec.is_float and arr.dtype.kind == "f":
                bad = ~np.isfinite(arr)
                if bad.any():
                    first = int(np.argwhere(bad)[0][0])
                    per_episode.append(f"{where}: {int(bad.sum())} NaN/inf value(s), first at frame {first}")
            increasing = (
                arr.ndim != 1 or arr.shape[0] < 2 or not np.all(np.isfinite(arr)) or np.all(np.diff(arr) > 0)
            )
            if name == TIME and not increasing:
                per_episode.append(f"{where}: time is not strictly increasing")
        if len(set(lengths.values())) > 1:
            per_episode.append(f"episode {eid!r}: channels differ in length T: {lengths}")
    if len(per_episode) > _MAX_LISTED:
        extra = len(per_episode) - _MAX_LISTED
        per_episode = [*per_episode[:_MAX_LISTED], f"... and {extra} more problem(s) of the episodes"]
    return problems + per_episode


def validate_splits(splits: Mapping[str, Sequence[str]] | None, episode_ids: Sequence[str]) -> list[str]:
    """Splits must name known episodes and be disjoint."""
    if not splits:
        return []
    problems = []
    known = set(episode_ids)
    owner: dict[str, str] = {}
    for split, members in splits.items():
        unknown = [m for m in members if m not in known]
        if unknown:
            problems.append(f"splits[{split!r}]: unknown episode ids {unknown[:_MAX_LISTED]}")
        for m in members:
            if m in owner and owner[m] != split:
                problems.append(f"splits: episode {m!r} is in both {owner[m]!r} and {split!r}")
            owner[m] = split
    return problems
