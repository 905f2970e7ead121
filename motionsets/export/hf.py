"""Hugging Face ``datasets`` export: parquet, one row per frame, plus a ``README.md`` dataset card.

Layout of ``out``::

    README.md                       the dataset card with the Hub's YAML front matter (license, task_categories,
                                    tags, size_categories, configs -> data_files of each split)
    figures/joint_angles_*.png      the card's figures
    data/<split>-00000-of-00001.parquet

Columns: ``episode_id``, ``frame_index`` (0-based within the episode), the episode metadata (``task``,
``episode_target_id`` (the episode's target; ``target_id`` is the per-frame channel), ``subject``, ``side``, ``trial``, ``rep``, ``source``, and ``extra`` as a JSON string), then
every channel by its motionsets name (scalars as columns of their dtype, ``(T, n)`` channels as fixed-length
lists). Splits are the manifest's splits (episodes in none of them go to a split ``other``); a dataset without
splits has one split, ``train``. Read it back with ``datasets.load_dataset(str(out))``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from motionsets.export._common import ExportError, staged_dir

#: Episode metadata columns, in order. The episode's ``target_id`` is ``episode_target_id``: ``target_id`` is the
#: per-frame channel of synthetic data.
META_COLUMNS: tuple[str, ...] = ("task", "episode_target_id", "subject", "side", "trial", "rep", "source")
DATA_DIRNAME = "data"
#: One file per split (the Hub's own naming).
PARQUET_TEMPLATE = "{split}-00000-of-00001.parquet"
README_FILENAME = "README.md"


def _splits(manifest, ids: list[str]) -> dict[str, list[str]]:
    """Split name -> episode ids, for the episodes ``ids`` (all of a dataset, or those of a filtered view)."""
    if not manifest.splits:
        return {"train": ids}
    present = set(ids)
    out = {}
    for name, members in manifest.splits.items():
        kept = [m for m in members if m in present]
        if kept:
            out[name] = kept
    assigned = {m for members in out.values() for m in members}
    rest = [i for i in ids if i not in assigned]
    if rest:
        if "other" in out:
            raise ExportError("episodes outside every split and a split named 'other': rename that split")
        out["other"] = rest
    bad = [s for s in out if not s.replace("_", "").isalnum()]
    if bad:
        raise ExportError(f"split names {bad} are not valid Hugging Face split names (letters, digits, _)")
    return out


def _table(episodes, channels):
    """A pyarrow Table of ``episodes``, one row per frame."""
    import pyarrow as pa

    columns: dict[str, list] = {"episode_id": [], "frame_index": []}
    for c in META_COLUMNS:
        columns[c] = []
    columns["extra"] = []
    clash = sorted(set(columns) & {c.name for c in channels})
    if clash:
        raise ExportError(f"channels {clash} have the names of metadata columns")
    arrays: dict[str, list[np.ndarray]] = {c.name: [] for c in channels}
    for ep in episodes:
        n = ep.n_frames
        meta = ep.meta
        columns["episode_id"].append(pa.array([meta.episode_id] * n, pa.string()))
        columns["frame_index"].append(pa.array(np.arange(n, dtype=np.int32)))
        columns["task"].append(pa.array([meta.task] * n, pa.string()))
        columns["episode_target_id"].append(pa.array([meta.target_id] * n, pa.int32()))
        for name in ("trial", "rep"):
            columns[name].append(pa.array([getattr(meta, name)] * n, pa.int32()))
        for name in ("subject", "side", "source"):
            columns[name].append(pa.array([getattr(meta, name)] * n, pa.string()))
        columns["extra"].append(pa.array([json.dumps(meta.extra, sort_keys=True)] * n, pa.string()))
        for c in channels:
            arrays[c.name].append(np.asarray(ep.channels[c.name], dtype=c.dtype))
    fields = {k: pa.concat_arrays(v) for k, v in columns.items()}
    for c in channels:
        x = np.concatenate(arrays[c.name]) if arrays[c.name] else np.empty((0, *c.shape), c.dtype)
        if c.shape:
            width = int(np.prod(c.shape))
            flat = pa.array(x.reshape(-1), type=pa.from_numpy_dtype(x.dtype))
            fields[c.name] = pa.FixedSizeListArray.from_arrays(flat, width)
        else:
            fields[c.name] = pa.array(x)
    return pa.table(fields)


def export_hf(ds, out: Path, *, overwrite: bool = False, card: bool = True) -> Path:
    """Write ``ds`` as a Hugging Face dataset folder at ``out`` (see the module docstring); returns ``out``.

    ``card``: write ``README.md`` and its figures (default). Channels with more than one dimension per frame
    (none in the contract) are refused.
    """
    import pyarrow.parquet as pq

    from motionsets import cards

    manifest = ds.manifest
    episodes = list(ds.episodes)
    by_id = {ep.meta.episode_id: ep for ep in episodes}
    channels = list(manifest.channels)
    deep = [c.name for c in channels if len(c.shape) > 1]
    if deep:
        raise ExportError(f"channels {deep} have more than one dimension per frame: parquet lists hold one")
    splits = _splits(manifest, [ep.meta.episode_id for ep in episodes])
    with staged_dir(out, overwrite=overwrite) as stage:
        (stage / DATA_DIRNAME).mkdir()
        data_files = []
        for split, ids in splits.items():
            rel = f"{DATA_DIRNAME}/{PARQUET_TEMPLATE.format(split=split)}"
            table = _table([by_id[i] for i in ids], channels)
            pq.write_table(table, stage / rel, compression="zstd")
            data_files.append({"split": split, "path": f"{DATA_DIRNAME}/{split}-*.parquet"})
        if card:
            configs = [{"config_name": "default", "data_files": data_files, "default": True}]
            cards.render_parts(manifest, episodes, stage, configs=configs, filename=README_FILENAME)
    return out
