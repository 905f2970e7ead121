"""Write side of the store: validate, build the dataset folder aside, then rename it into place.

A version folder is complete or absent: it is built in a hidden temporary folder beside the final one
(``<root>/<id>/.tmp-<version>-<pid>-<token>``) and renamed in one ``os.rename``. A run that fails or is killed
leaves no version folder (the hidden temporary one of a killed run is removed by the next write of that id)
and never touches other versions. A published version is never overwritten.
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import shutil
import tempfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pydantic
from pydantic_core import PydanticSerializationError

from motionsets.channels import ANGLE_CONVENTION
from motionsets.episode import Episode
from motionsets.ids import parse_dataset_id, parse_version
from motionsets.paths import DATA_FILENAME, MANIFEST_FILENAME, TMP_PREFIX, dataset_dir
from motionsets.store.checksums import file_entries, sha256_file
from motionsets.store.errors import DatasetExistsError, DatasetValidationError, StoreNotWritableError
from motionsets.store.hdf5 import COMPRESSION, LAYOUT, write_h5
from motionsets.store.validate import validate_episodes, validate_splits
from schemas import ChannelSpec, Counts, DatasetManifest, FileEntry, ManifestEpisode, Provenance, dump_json


def write_dataset(
    dataset_id: str,
    version: str,
    episodes: Sequence[Episode],
    channels: Sequence[ChannelSpec],
    provenance: Provenance,
    variation: pydantic.BaseModel | Mapping[str, Any] | None = None,
    description: str = "",
    license: str = "MIT",
    splits: Mapping[str, Sequence[str]] | None = None,
    root: str | Path | None = None,
    *,
    angle_convention: str = ANGLE_CONVENTION,
    add_files: Callable[[Path], None] | None = None,
) -> Path:
    """Publish ``episodes`` as ``<root>/<dataset_id>/<version>/`` (manifest.json, data.h5) and return that
    folder.

    Raises :class:`DatasetExistsError` if the version exists (nothing is changed), and
    :class:`DatasetValidationError` listing every problem of the inputs (nothing is written). The same inputs
    give the same bytes: ``provenance.created_utc`` is the manifest's time (see
    :func:`motionsets.provenance.reproducible_time`).

    ``add_files(folder)``, if given, is called with the build folder once data.h5 and manifest.json are in it,
    before it is renamed into place: the files it adds (a card and its figures, see
    :func:`motionsets.publish.publish_dataset`) are listed in the manifest with their checksums, and a failure
    there publishes nothing. The store itself writes data and manifest only.
    """
    final = check_publishable(dataset_id, version, root)
    problems: list[str] = []
    episodes = list(episodes)
    channels = list(channels)
    problems += _type_problems(episodes, channels, provenance)
    if not problems:
        problems += validate_episodes(episodes, channels)
        problems += validate_splits(splits, [e.meta.episode_id for e in episodes])
    manifest = None
    if not problems:
        try:
            manifest = _manifest(
                dataset_id,
                version,
                episodes,
                channels,
                provenance,
                variation,
                description,
                license,
                splits,
                angle_convention,
                files={DATA_FILENAME: FileEntry(sha256="0" * 64, size=0)},
            )
            # Everything must serialise (provenance.config, episode extras) before the disk is touched.
            dump_json(manifest)
        except pydantic.ValidationError as err:
            problems += [f"{'.'.join(map(str, e['loc'])) or 'manifest'}: {e['msg']}" for e in err.errors()]
        except (TypeError, ValueError, PydanticSerializationError) as err:
            problems.append(f"manifest: cannot be written as JSON: {err}")
    if problems or manifest is None:
        raise DatasetValidationError(f"{dataset_id}@{version}", problems)

    id_dir = final.parent
    created_id_dir = not id_dir.exists()
    id_dir.mkdir(parents=True, exist_ok=True)
    _remove_stale_builds(id_dir)
    tmp = id_dir / f"{TMP_PREFIX}{version}-{os.getpid()}-{secrets.token_hex(4)}"
    tmp.mkdir()
    try:
        data_path = tmp / DATA_FILENAME
        write_h5(
            data_path,
            episodes,
            channels,
            dataset_id=dataset_id,
            version=version,
            angle_convention=angle_convention,
        )
        files = {DATA_FILENAME: FileEntry(sha256=sha256_file(data_path), size=data_path.stat().st_size)}
        manifest = manifest.model_copy(update={"files": files})
        _write_text(tmp / MANIFEST_FILENAME, dump_json(manifest))
        if add_files is not None:
            add_files(tmp)
            manifest = manifest.model_copy(update={"files": file_entries(tmp)})
            _write_text(tmp / MANIFEST_FILENAME, dump_json(manifest))
        _fsync_tree(tmp)
        if final.exists():  # another writer won the race while we built ours
            raise DatasetExistsError(f"{final} was published by another process meanwhile; nothing replaced")
        try:
            os.rename(tmp, final)
        except OSError as err:
            raise DatasetExistsError(f"{final} appeared meanwhile ({err}); nothing replaced") from None
        _fsync_dir(id_dir)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        if created_id_dir:
            with contextlib.suppress(OSError):  # not empty: other versions live there
                id_dir.rmdir()
        raise
    return final


def check_publishable(dataset_id: str, version: str, root: str | Path | None = None) -> Path:
    """Everything about *where* a dataset goes that can fail, checked before any work: a valid id and version,
    no published version of that id and version, and a data root this process can write. Returns the folder the
    dataset would be published as; writes nothing (a probe folder is made and removed at once).

    Raises :class:`DatasetValidationError` (id or version), :class:`DatasetExistsError` or
    :class:`StoreNotWritableError`, each naming what to do. A generator calls it before its rollout, so that a
    user's mistake costs under a second, not the minutes of a rollout; :func:`write_dataset` calls it again.
    """
    problems: list[str] = []
    for check, value in ((parse_dataset_id, dataset_id), (parse_version, version)):
        try:
            check(value)
        except ValueError as err:
            problems.append(str(err))
    if problems:
        raise DatasetValidationError(f"{dataset_id}@{version}", problems)
    final = dataset_dir(dataset_id, version, root)
    if final.exists():
        raise DatasetExistsError(
            f"{final} exists: {dataset_id}@{version} is published and immutable. Publish a new version "
            "(TFDS rule: patch = same data, minor = new fields, major = data changed) or use another root."
        )
    _probe_writable(final.parent)
    return final


def _probe_writable(folder: Path) -> None:
    """Make and remove a hidden folder in the nearest existing ancestor of ``folder`` (the first thing a write
    creates), so that a read-only root, or a root that is a file, is reported now."""
    existing = folder
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        raise StoreNotWritableError(
            f"cannot publish under {folder}: {existing} is a file, not a folder. Choose another data root "
            "(--out, or $MOTIONSETS_DATA_ROOT)."
        )
    try:
        probe = tempfile.mkdtemp(prefix=f"{TMP_PREFIX}probe-", dir=existing)
    except OSError as err:
        raise StoreNotWritableError(
            f"cannot publish under {folder}: {existing} is not writable ({err.strerror}). Choose another data "
            "root (--out, or $MOTIONSETS_DATA_ROOT)."
        ) from None
    os.rmdir(probe)


def _manifest(
    dataset_id,
    version,
    episodes,
    channels,
    provenance,
    variation,
    description,
    license,
    splits,
    angle_convention,
    files,
) -> DatasetManifest:
    listed = [
        ManifestEpisode(**e.meta.model_dump(), n_frames=len(next(iter(e.channels.values()))))
        for e in episodes
    ]
    # A round trip through JSON makes the variation plain JSON (tuples -> lists, NumPy scalars -> numbers,
    # pydantic models such as schemas.ArmGeometry -> their JSON) and fails on what cannot be JSON.
    if isinstance(variation, pydantic.BaseModel):  # a typed variation (schemas.variation)
        variation = variation.model_dump(mode="json")
    plain_variation = json.loads(json.dumps(dict(variation or {}), allow_nan=False, default=_plain))
    return DatasetManifest(
        dataset_id=dataset_id,
        version=version,
        description=description,
        license=license,
        created_utc=provenance.created_utc,
        angle_convention=angle_convention,
        variation=plain_variation,
        channels=channels,
        episodes=listed,
        counts=Counts.of(listed),
        splits={k: list(v) for k, v in splits.items()} if splits else None,
        storage={"format": "hdf5", "layout": LAYOUT, "data_file": DATA_FILENAME, "compression": COMPRESSION},
        files=files,
        provenance=provenance,
    )


def _plain(obj: Any) -> Any:
    """JSON form of the NumPy and pydantic values a generator's variation holds."""
    if isinstance(obj, pydantic.BaseModel):
        return obj.model_dump(mode="json")
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"{type(obj).__name__} {obj!r} is not JSON serialisable")


def _type_problems(episodes: list, channels: list, provenance: object) -> list[str]:
    problems = []
    bad_eps = [i for i, e in enumerate(episodes) if not isinstance(e, Episode)]
    if bad_eps:
        problems.append(f"episodes: items {bad_eps[:10]} are not motionsets.episode.Episode")
    bad_ch = [i for i, c in enumerate(channels) if not isinstance(c, ChannelSpec)]
    if bad_ch:
        problems.append(f"channels: items {bad_ch[:10]} are not schemas.ChannelSpec")
    for i, c in enumerate(channels):
        if isinstance(c, ChannelSpec):  # validated again: a spec may have been changed or model_construct-ed
            try:
                ChannelSpec.model_validate(c.model_dump())
            except pydantic.ValidationError as err:
                problems += [
                    f"channels[{i}] ({c.name!r}): {e['msg'].removeprefix('Value error, ')}"
                    for e in err.errors()
                ]
    if not isinstance(provenance, Provenance):
        problems.append(f"provenance: a schemas.Provenance is needed, not {type(provenance).__name__}")
    return problems


def _write_text(path: Path, text: str) -> None:
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)


def _fsync_tree(folder: Path) -> None:
    for path in folder.rglob("*"):
        if path.is_file():
            with open(path, "rb") as f:
                os.fsync(f.fileno())
    _fsync_dir(folder)


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _remove_stale_builds(id_dir: Path) -> None:
    """Remove temporary build folders left by killed writers (their process is gone)."""
    for path in id_dir.glob(f"{TMP_PREFIX}*"):
        parts = path.name[len(TMP_PREFIX) :].rsplit("-", 2)
        if len(parts) != 3 or not parts[1].isdigit():
            continue
        pid = int(parts[1])
        if pid == os.getpid():
            continue
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            shutil.rmtree(path, ignore_errors=True)
        except PermissionError:
            pass  # alive, someone else's
