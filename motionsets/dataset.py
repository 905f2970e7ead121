"""The Dataset object: one published version, lazy over its HDF5 file, with filters and windows.

::

    ds = motionsets.load("reaching-circle8-h0.90")          # newest version; verified against its checksums
    ds.manifest, ds.episodes        # DatasetManifest; list of Episode (meta + channels read on first access)
    right = ds.filter(side="right", target_id=[1, 2, 3])    # a view: same file, fewer episodes
    X, Y = right.windows(window=50, stride=5)               # shoulder angles -> elbow angles (NumPy, float32)
    loader = right.dataloader(window=50, stride=5, batch_size=256)   # PyTorch, whole batches per fetch

Arrays are read from ``data.h5`` when first asked for and kept in memory (shared by the views of one open
dataset); nothing is read on open but the manifest.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any, Literal, Self

import h5py
import numpy as np

from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS
from motionsets.episode import Episode
from motionsets.paths import H5_CHANNEL_TEMPLATE
from motionsets.store.errors import ChecksumError, MotionsetsError
from motionsets.store.hdf5 import LAYOUT
from motionsets.store.reader import check_dataset, read_manifest, resolve, verify_dataset
from schemas import ChannelSpec, DatasetManifest, ManifestEpisode

log = logging.getLogger("motionsets")

Reference = Literal["absolute", "onset"]

_ANY: Any = object()  # "no constraint" in filter(): None is a value one may filter on (no target, no subject)


class _H5Source:
    """The open file and the arrays read so far, shared by a dataset and its views."""

    def __init__(self, path: Path):
        self.path = path
        self._file: h5py.File | None = None
        self._arrays: dict[tuple[str, str], np.ndarray] = {}

    def read(self, episode_id: str, channel: str) -> np.ndarray:
        key = (episode_id, channel)
        arr = self._arrays.get(key)
        if arr is None:
            if self._file is None:
                self._file = h5py.File(self.path, "r")
            file = self._file
            try:
                # h5py's low-level calls: a third of the time of f[...][()] per dataset, which counts when
                # a dataset has thousands of short episodes.
                dset = h5py.h5d.open(
                    file.id, H5_CHANNEL_TEMPLATE.format(episode_id=episode_id, channel=channel).encode()
                )
            except KeyError:
                raise KeyError(f"{self.path}: no {channel!r} in episode {episode_id!r}") from None
            arr = np.empty(dset.shape, dtype=dset.dtype)
            dset.read(h5py.h5s.ALL, h5py.h5s.ALL, arr)
            arr.setflags(write=False)
            self._arrays[key] = arr
        return arr

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None

    def __getstate__(self):  # h5py handles do not pickle; a copy reopens the file when it reads
        return {"path": self.path, "_file": None, "_arrays": self._arrays}


class _LazyChannels(Mapping):
    """An episode's channels, read from the file when first looked up (``name in channels`` reads nothing)."""

    def __init__(self, source: _H5Source, episode_id: str, names: Sequence[str]):
        self._source, self._episode_id, self._names = source, episode_id, tuple(names)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self._names:
            raise KeyError(name)
        return self._source.read(self._episode_id, name)

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)

    def __contains__(self, name: object) -> bool:
        return name in self._names

    def __repr__(self) -> str:
        return f"<channels of {self._episode_id!r}: {', '.join(self._names)} (read on access)>"


class Dataset:
    """One dataset version (or a filtered view of it). Create with :func:`motionsets.load`.

    ``episodes`` is a list of :class:`~motionsets.episode.Episode` whose ``meta`` is the manifest's entry
    (:class:`schemas.ManifestEpisode`, with ``n_frames``) and whose ``channels`` are read on first access.
    """

    def __init__(
        self,
        path: str | Path,
        manifest: DatasetManifest,
        *,
        episodes: Sequence[ManifestEpisode] | None = None,
        _source: _H5Source | None = None,
    ):
        self.path = Path(path)
        self.manifest = manifest
        self._source = _source or _H5Source(self.path / manifest.storage.data_file)
        self._channels = {c.name: c for c in manifest.channels}
        metas = list(manifest.episodes if episodes is None else episodes)
        self.episodes: list[Episode] = [
            Episode(meta=m, channels=_LazyChannels(self._source, m.episode_id, list(self._channels)))
            for m in metas
        ]

    def _metas(self) -> list[ManifestEpisode]:
        """The manifest entries of this view's episodes (a loaded episode's ``meta`` is its manifest entry)."""
        return [e.meta for e in self.episodes]  # type: ignore[misc]

    # -- identity --------------------------------------------------------------------------------------------
    @property
    def dataset_id(self) -> str:
        return self.manifest.dataset_id

    @property
    def version(self) -> str:
        return self.manifest.version

    @property
    def channels(self) -> dict[str, ChannelSpec]:
        """Channel descriptions by name (unit, shape, dtype, convention)."""
        return dict(self._channels)

    @property
    def n_frames(self) -> int:
        """Frames in this view."""
        return sum(e.n_frames for e in self.episodes)

    def __len__(self) -> int:
        return len(self.episodes)

    def __repr__(self) -> str:
        whole = len(self.episodes) == len(self.manifest.episodes)
        view = "" if whole else f" (view of {len(self.manifest.episodes)})"
        return (
            f"Dataset({self.dataset_id}@{self.version}: {len(self.episodes)} episodes{view}, "
            f"{self.n_frames} frames, {len(self._channels)} channels, {self.path})"
        )

    # -- episodes and arrays ---------------------------------------------------------------------------------
    def _check_channel(self, name: str) -> None:
        if name not in self._channels:
            raise KeyError(
                f"{self.dataset_id}@{self.version} has no channel {name!r}; "
                f"it has {', '.join(self._channels)}"
            )

    def episode(self, episode_id: str) -> Episode:
        """The episode of that id (channels read on access, read-only arrays)."""
        for ep in self.episodes:
            if ep.meta.episode_id == episode_id:
                return ep
        raise KeyError(f"no episode {episode_id!r} in this {'view' if self._is_view else 'dataset'}")

    @property
    def _is_view(self) -> bool:
        return len(self.episodes) != len(self.manifest.episodes)

    def __iter__(self) -> Iterator[Episode]:
        return iter(self.episodes)

    def __getitem__(self, index: int) -> Episode:
        return self.episodes[index]

    def arrays(self, channel: str) -> list[np.ndarray]:
        """``channel`` of every episode of the view, in order: arrays ``(T_i, *shape)``, read-only."""
        self._check_channel(channel)
        return [self._source.read(e.meta.episode_id, channel) for e in self.episodes]

    def features(self, channels: Sequence[str], episode_id: str) -> np.ndarray:
        """``(T, n)`` float array of ``channels`` of one episode side by side (a ``(T, 3)`` channel gives 3
        columns)."""
        for c in channels:
            self._check_channel(c)
        cols = [self._source.read(episode_id, c) for c in channels]
        return np.concatenate([np.asarray(a, dtype=np.float64).reshape(len(a), -1) for a in cols], axis=1)

    # -- filters ---------------------------------------------------------------------------------------------
    def filter(
        self,
        *,
        episode_id=_ANY,
        task=_ANY,
        target_id=_ANY,
        subject=_ANY,
        side=_ANY,
        trial=_ANY,
        rep=_ANY,
        source=_ANY,
        split: str | Iterable[str] | None = None,
        where: Callable[[ManifestEpisode], bool] | None = None,
    ) -> Dataset:
        """A view of the episodes matching every criterion given.

        Each criterion is a value or a collection (list/tuple/set/range) of accepted values; ``None`` is a
        value (``subject=None``: synthetic episodes). ``split`` names one or more of ``manifest.splits``;
        ``where`` is any predicate on the episode metadata. The view shares the open file and read arrays.
        """
        given = {
            "episode_id": episode_id,
            "task": task,
            "target_id": target_id,
            "subject": subject,
            "side": side,
            "trial": trial,
            "rep": rep,
            "source": source,
        }
        criteria = {k: _accepted(v) for k, v in given.items() if v is not _ANY}
        members: set[str] | None = None
        if split is not None:
            splits = self.manifest.splits or {}
            names = [split] if isinstance(split, str) else list(split)
            unknown = [s for s in names if s not in splits]
            if unknown:
                raise KeyError(
                    f"{self.dataset_id}@{self.version} has no split {unknown}; "
                    f"it has {sorted(splits) or 'no splits'}"
                )
            members = {m for s in names for m in splits[s]}
        kept = [
            m
            for m in self._metas()
            if all(getattr(m, k) in accepted for k, accepted in criteria.items())
            and (members is None or m.episode_id in members)
            and (where is None or where(m))
        ]
        return Dataset(self.path, self.manifest, episodes=kept, _source=self._source)

    # -- windows ---------------------------------------------------------------------------------------------
    def windows(
        self,
        window: int,
        stride: int = 1,
        inputs: Sequence[str] = SHOULDER_CHANNELS,
        outputs: Sequence[str] = ELBOW_CHANNELS,
        reference: Reference = "absolute",
        *,
        dtype: Any = np.float32,
        return_episode: bool = False,
    ):
        """Sliding windows for sequence-to-one prediction, over every episode of the view.

        Window ``i`` of an episode covers frames ``s .. s+window-1`` with ``s = i*stride``; its target is the
        outputs at the window's LAST frame ``s+window-1`` (predict the current elbow angles from the recent
        shoulder history). An episode of T frames gives ``(T - window) // stride + 1`` windows (none if
        ``T < window``); windows never cross episodes.

        ``reference="onset"`` subtracts each episode's first frame (inputs and outputs alike) before
        windowing, so angles are relative to the movement's start; ``"absolute"`` leaves them as stored.

        Returns ``X`` of shape ``(N, window, n_in)`` and ``Y`` of shape ``(N, n_out)`` (``dtype``), plus with
        ``return_episode`` an ``(N,)`` int array: each window's position in :attr:`episodes`.
        """
        if int(window) != window or window < 1:
            raise ValueError(f"window must be a positive integer, not {window!r}")
        if int(stride) != stride or stride < 1:
            raise ValueError(f"stride must be a positive integer, not {stride!r}")
        if reference not in ("absolute", "onset"):
            raise ValueError(f"reference must be 'absolute' or 'onset', not {reference!r}")
        inputs, outputs = list(inputs), list(outputs)
        if not inputs or not outputs:
            raise ValueError("inputs and outputs must each name at least one channel")
        for c in inputs + outputs:
            self._check_channel(c)
        xs, ys, idx = [], [], []
        for k, ep in enumerate(self.episodes):
            x = self.features(inputs, ep.meta.episode_id)
            y = self.features(outputs, ep.meta.episode_id)
            xw, yw = make_windows(x, y, int(window), int(stride), reference)
            xs.append(xw.astype(dtype, copy=False))
            ys.append(yw.astype(dtype, copy=False))
            idx.append(np.full(len(xw), k, dtype=np.int64))
        n_in = xs[0].shape[2] if xs else len(inputs)
        n_out = ys[0].shape[1] if ys else len(outputs)
        X = np.concatenate(xs) if xs else np.empty((0, int(window), n_in), dtype=dtype)
        Y = np.concatenate(ys) if ys else np.empty((0, n_out), dtype=dtype)
        if return_episode:
            return X, Y, (np.concatenate(idx) if idx else np.empty(0, dtype=np.int64))
        return X, Y

    def torch_dataset(
        self,
        window: int,
        stride: int = 1,
        inputs: Sequence[str] = SHOULDER_CHANNELS,
        outputs: Sequence[str] = ELBOW_CHANNELS,
        reference: Reference = "absolute",
    ):
        """:meth:`windows` as a PyTorch map-style dataset of float32 tensors.

        ``ds[i]`` is one ``(x, y)`` pair; ``ds[list_of_indices]`` is a whole batch ``(B, window, n_in),
        (B, n_out)`` in one indexing operation, which is what :meth:`dataloader` uses.
        """
        from motionsets.torch_data import WindowDataset  # torch is an extra, for PyTorch users only

        X, Y = self.windows(window, stride, inputs, outputs, reference, dtype=np.float32)
        return WindowDataset(X, Y)

    def dataloader(
        self,
        window: int,
        stride: int = 1,
        inputs: Sequence[str] = SHOULDER_CHANNELS,
        outputs: Sequence[str] = ELBOW_CHANNELS,
        reference: Reference = "absolute",
        *,
        batch_size: int = 256,
        shuffle: bool = True,
        drop_last: bool = False,
        seed: int = 0,
        num_workers: int = 0,
    ):
        """A ``torch.utils.data.DataLoader`` of ``(x, y)`` batches over :meth:`torch_dataset`.

        Batches are fetched whole (a batch sampler feeds the dataset index lists; no per-item collation), so
        it runs at the speed of indexing the tensors. ``shuffle`` draws a new order each epoch from a
        generator seeded with ``seed``.
        """
        from motionsets.torch_data import window_dataloader

        return window_dataloader(
            self.torch_dataset(window, stride, inputs, outputs, reference),
            batch_size=batch_size,
            shuffle=shuffle,
            drop_last=drop_last,
            seed=seed,
            num_workers=num_workers,
        )

    # -- integrity -------------------------------------------------------------------------------------------
    def verify(self, full: bool = True) -> None:
        """Re-check every file against the manifest (``full``: hash everything, report unlisted files);
        raise :class:`ChecksumError` on any problem."""
        problems = verify_dataset(self.path, self.manifest, full=full)
        if problems:
            raise ChecksumError(str(self.path), problems)

    def close(self) -> None:
        """Close the HDF5 file (arrays already read stay usable)."""
        self._source.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _accepted(value) -> tuple:
    if isinstance(value, (list, tuple, set, frozenset, range)):
        return tuple(value)
    return (value,)


def make_windows(
    x: np.ndarray, y: np.ndarray, window: int, stride: int, reference: Reference = "absolute"
) -> tuple[np.ndarray, np.ndarray]:
    """Windows of one episode: ``x`` ``(T, n_in)``, ``y`` ``(T, n_out)`` -> ``(N, window, n_in)``,
    ``(N, n_out)``
    with ``N = (T - window) // stride + 1`` (0 if ``T < window``); target = ``y`` at each window's last frame.
    See :meth:`Dataset.windows`."""
    if reference == "onset":
        x = x - x[:1]
        y = y - y[:1]
    n_frames = x.shape[0]
    if n_frames < window:
        return np.empty((0, window, x.shape[1]), x.dtype), np.empty((0, y.shape[1]), y.dtype)
    view = np.lib.stride_tricks.sliding_window_view(x, window, axis=0)[::stride]  # (N, n_in, window)
    return view.transpose(0, 2, 1), y[window - 1 :: stride]


def open_dataset(folder: str | os.PathLike, *, verify: bool = True) -> Dataset:
    """Open the dataset in ``folder`` (holding manifest.json). ``verify`` checks every file's SHA-256 against
    the manifest (cached: a repeat open only stats the files) and raises :class:`ChecksumError`."""
    folder = Path(folder)
    manifest = read_manifest(folder)
    if manifest.storage.layout.rsplit(".", 1)[0] != LAYOUT.rsplit(".", 1)[0]:
        raise MotionsetsError(
            f"{folder}: data layout {manifest.storage.layout!r} is not one this motionsets reads ({LAYOUT}); "
            "upgrade motionsets"
        )
    if verify:
        check_dataset(folder, manifest)
    return Dataset(folder, manifest)


def load(
    id_or_path: str | os.PathLike,
    version: str | None = None,
    *,
    root: str | Path | None = None,
    verify: bool = True,
) -> Dataset:
    """Open a dataset by id (``"reaching-circle8-h0.90"``, ``"...@1.0.0"``) or folder path.

    ``version`` None takes the newest version found; pin one (``"id@2.0.0"`` or ``version=``) for results that
    must not change when a newer version is built. Ids are looked up in ``root`` if given, else in
    :func:`motionsets.paths.data_root` then in the releases shipped with the package. The version and folder it
    resolved to are logged (logger ``motionsets``, level INFO) and are ``ds.version`` and ``ds.path``. Never
    imports mujoco, torch or stable-baselines3.
    """
    folder = resolve(id_or_path, version, root)
    log.info("motionsets.load(%r): %s@%s from %s", str(id_or_path), folder.parent.name, folder.name, folder)
    return open_dataset(folder, verify=verify)
