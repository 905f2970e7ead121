"""Causal windows of episodes: what every benchmark model is trained on and predicts from.

The window of sample ``t`` holds the ``window`` samples up to and including ``t``; before the episode's first
sample it is padded with that first sample (the arm at rest before movement onset), so every sample of every
episode, the first one included, gets a prediction and a per-episode curve can be rebuilt from the windows
(``Windows.episode``, ``Windows.t``). The target of a window is the output channels at *each* of its steps
(``Y`` is (N, W, C_out)); models that predict one value per window use ``Y[:, -1]``.

``reference="onset"`` subtracts from every input and output channel its value at the episode's first sample:
the model sees the change of the shoulder since movement onset and predicts the change of the elbow, which a
prosthesis can add to the elbow angle it knows when the reach starts. The real trials of UE_ADL start at
movement onset (3% of peak finger speed), the synthetic episodes at the start of the movement.

This module works from the store's episodes rather than ``Dataset.windows()`` because the benchmark needs
the window -> (episode, sample) map to score per subject, per reach end and per curve.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from motionsets.store.errors import MotionsetsError

__all__ = ["REFERENCES", "Windows", "WindowsError", "make_windows"]

REFERENCES = ("absolute", "onset")


class WindowsError(MotionsetsError, ValueError):
    """Episodes that cannot be windowed (a missing channel, an empty selection, NaN samples)."""


@dataclass(frozen=True)
class Windows:
    """N causal windows. ``X`` (N, W, C_in) and ``Y`` (N, W, C_out) float32, in degrees."""

    X: np.ndarray
    Y: np.ndarray
    episode: np.ndarray  # (N,) int index into episode_ids
    t: np.ndarray  # (N,) int index of the window's last sample in its episode
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    reference: str
    episode_ids: tuple[str, ...]
    subjects: tuple[str | None, ...]  # per episode
    tasks: tuple[str, ...] = field(default=())  # per episode

    def __len__(self) -> int:
        return int(self.X.shape[0])

    @property
    def y_last(self) -> np.ndarray:
        """(N, C_out): the target at each window's last sample."""
        return self.Y[:, -1]

    def subset(self, mask: np.ndarray) -> Windows:
        return Windows(
            self.X[mask],
            self.Y[mask],
            self.episode[mask],
            self.t[mask],
            self.inputs,
            self.outputs,
            self.reference,
            self.episode_ids,
            self.subjects,
            self.tasks,
        )


def _episode_array(ep, names: Sequence[str]) -> np.ndarray:
    missing = [n for n in names if n not in ep.channels]
    if missing:
        raise WindowsError(
            f"episode {ep.meta.episode_id!r} has no channel {', '.join(missing)} "
            f"(it has {', '.join(sorted(ep.channels))})"
        )
    cols = [np.asarray(ep.channels[n], dtype=np.float64).reshape(-1) for n in names]
    lengths = {len(c) for c in cols}
    if len(lengths) != 1:
        raise WindowsError(
            f"episode {ep.meta.episode_id!r}: channels {list(names)} differ in length {lengths}"
        )
    return np.stack(cols, axis=1)


def make_windows(
    episodes: Sequence,
    window: int,
    stride: int,
    inputs: Sequence[str],
    outputs: Sequence[str],
    reference: str = "absolute",
) -> Windows:
    """Causal windows of ``episodes`` (store ``Episode`` objects: ``.meta`` and ``.channels``).

    Windows end at the last sample of each episode and every ``stride`` samples before it, so the end of
    every reach is always scored. Raises :class:`WindowsError` naming the episode on a missing channel or a
    non-finite sample, and on an empty episode list.
    """
    if reference not in REFERENCES:
        raise WindowsError(f"reference must be one of {REFERENCES}, got {reference!r}")
    if window < 1 or stride < 1:
        raise WindowsError(f"window and stride must be >= 1, got {window}, {stride}")
    episodes = list(episodes)
    if not episodes:
        raise WindowsError("no episodes to window (empty split)")
    xs, ys, eps, ts = [], [], [], []
    problems = []
    for i, ep in enumerate(episodes):
        x = _episode_array(ep, inputs)
        y = _episode_array(ep, outputs)
        if len(x) == 0:
            problems.append(f"episode {ep.meta.episode_id!r} has no samples")
            continue
        if not (np.isfinite(x).all() and np.isfinite(y).all()):
            problems.append(f"episode {ep.meta.episode_id!r} has non-finite samples")
            continue
        if reference == "onset":
            x = x - x[0]
            y = y - y[0]
        xp = np.concatenate([np.repeat(x[:1], window - 1, axis=0), x])
        yp = np.concatenate([np.repeat(y[:1], window - 1, axis=0), y])
        ends = np.arange(len(x) - 1, -1, -stride)[::-1]
        idx = ends[:, None] + np.arange(window)[None, :]  # padded index of the window's samples
        xs.append(xp[idx])
        ys.append(yp[idx])
        eps.append(np.full(len(ends), i))
        ts.append(ends)
    if problems:
        raise WindowsError("cannot window:\n" + "\n".join(f"  - {p}" for p in problems))
    return Windows(
        X=np.concatenate(xs).astype(np.float32),
        Y=np.concatenate(ys).astype(np.float32),
        episode=np.concatenate(eps),
        t=np.concatenate(ts),
        inputs=tuple(inputs),
        outputs=tuple(outputs),
        reference=reference,
        episode_ids=tuple(ep.meta.episode_id for ep in episodes),
        subjects=tuple(ep.meta.subject for ep in episodes),
        tasks=tuple(ep.meta.task for ep in episodes),
    )
