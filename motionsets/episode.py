"""One episode in memory: its metadata and its arrays by channel."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from schemas import EpisodeMeta


@dataclass(frozen=True)
class Episode:
    """``meta`` plus ``channels`` (name -> array of shape ``(T, *shape)``, the same T for every channel)."""

    meta: EpisodeMeta
    channels: Mapping[str, np.ndarray]

    @property
    def episode_id(self) -> str:
        return self.meta.episode_id

    @property
    def n_frames(self) -> int:
        """T, the length of the channels (0 for an episode without channels); from the metadata when it
        records it (a loaded episode's ``meta.n_frames``), so nothing is read."""
        recorded = getattr(self.meta, "n_frames", None)
        if recorded is not None:
            return int(recorded)
        return int(next(iter(self.channels.values())).shape[0]) if self.channels else 0

    def __getitem__(self, channel: str) -> np.ndarray:
        try:
            return self.channels[channel]
        except KeyError:
            raise KeyError(
                f"episode {self.meta.episode_id!r} has no channel {channel!r}; it has {sorted(self.channels)}"
            ) from None
