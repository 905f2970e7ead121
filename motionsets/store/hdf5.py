"""The HDF5 layout of ``data.h5`` (layout ``motionsets-hdf5-1.0``).

::

    /                               attrs: layout, dataset_id, version, angle_convention, channels (JSON list)
    /episodes/<episode_id>/         one group per episode, in manifest order;
                                    attrs: meta (EpisodeMeta as JSON), n_frames
    /episodes/<episode_id>/<channel>  dataset (T, *shape), chunked along T, gzip level 4 + shuffle;
                                    attrs: unit, convention (when set)

Channel descriptions are in the root's ``channels`` attribute (and the manifest) rather than repeated on
every dataset: each HDF5 attribute costs about a third of what creating a dataset costs.

Byte-reproducible: no timestamps (``track_times=False``), creation order tracked, fixed attribute order.
gzip (not lzf) so that any HDF5 reader (h5py, MATLAB, HDFView) opens it. File format of HDF5 1.10 (``libver``
v110): its chunk indexes make a file of many short episodes about 4x smaller than the 1.8 format; readers need
HDF5 >= 1.10 (2016).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import h5py
import numpy as np

from motionsets.episode import Episode
from motionsets.paths import H5_EPISODES_GROUP
from schemas import ChannelSpec

LAYOUT = "motionsets-hdf5-1.0"
COMPRESSION = "gzip"
COMPRESSION_LEVEL = 4
#: Frames per chunk (at most): 8192 frames x 3 float64 = 192 KiB.
CHUNK_FRAMES = 8192


def write_h5(
    path: str | Path,
    episodes: Sequence[Episode],
    channels: Sequence[ChannelSpec],
    *,
    dataset_id: str,
    version: str,
    angle_convention: str,
) -> None:
    """Write ``episodes`` to a new file ``path`` (validated before, by :mod:`motionsets.store.validate`)."""
    with h5py.File(path, "w", libver=("v110", "v110"), track_order=True) as f:
        f.attrs["layout"] = LAYOUT
        f.attrs["dataset_id"] = dataset_id
        f.attrs["version"] = version
        f.attrs["angle_convention"] = angle_convention
        f.attrs["channels"] = json.dumps([c.model_dump(mode="json") for c in channels])
        root = f.create_group(H5_EPISODES_GROUP, track_order=True)
        for ep in episodes:
            g = root.create_group(ep.meta.episode_id, track_order=True)
            meta = ep.meta.model_dump(mode="json")
            g.attrs["meta"] = json.dumps(meta)
            n_frames = None
            for spec in channels:
                arr = np.ascontiguousarray(np.asarray(ep.channels[spec.name]), dtype=spec.dtype)
                n_frames = arr.shape[0]
                d = g.create_dataset(
                    spec.name,
                    data=arr,
                    chunks=(min(arr.shape[0], CHUNK_FRAMES), *arr.shape[1:]),
                    compression=COMPRESSION,
                    compression_opts=COMPRESSION_LEVEL,
                    shuffle=True,
                    track_times=False,
                )
                d.attrs["unit"] = spec.unit
                if spec.convention is not None:
                    d.attrs["convention"] = spec.convention
            g.attrs["n_frames"] = int(n_frames or 0)


def read_array(f: h5py.File, episode_id: str, channel: str) -> np.ndarray:
    """One channel of one episode, read whole."""
    return f[H5_EPISODES_GROUP][episode_id][channel][()]
