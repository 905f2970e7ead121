"""Read side of the store: find a dataset folder, read its manifest, verify its files."""

from __future__ import annotations

import json
import os
import re
import warnings
from pathlib import Path
from typing import NamedTuple

from motionsets.ids import InvalidReferenceError, parse_ref, parse_version
from motionsets.paths import MANIFEST_FILENAME, data_root, releases_dir
from motionsets.store.checksums import verify_files
from motionsets.store.errors import ChecksumError, DatasetNotFoundError
from schemas import SEMVER_PATTERN, DatasetManifest, read_json_artifact

_SEMVER_RE = re.compile(SEMVER_PATTERN)


class DatasetListing(NamedTuple):
    dataset_id: str
    version: str
    path: Path
    shipped: bool  # True for a release shipped inside the package


def search_roots(root: str | Path | None = None) -> list[Path]:
    """Where datasets are looked for: ``root`` alone if given, else the data root, then shipped releases."""
    if root is not None:
        return [Path(root).expanduser()]
    return [data_root(), releases_dir()]


def _versions_in(id_dir: Path) -> list[Path]:
    if not id_dir.is_dir():
        return []
    return sorted(
        (p for p in id_dir.iterdir() if _SEMVER_RE.match(p.name) and (p / MANIFEST_FILENAME).is_file()),
        key=lambda p: parse_version(p.name),
    )


def list_datasets(root: str | Path | None = None) -> list[DatasetListing]:
    """Every published version under the search roots, sorted by id then version (newest last).

    A version present in the data root hides the shipped one of the same id and version."""
    seen: dict[tuple[str, str], DatasetListing] = {}
    shipped_root = releases_dir().resolve()
    for base in search_roots(root):
        if not base.is_dir():
            continue
        for id_dir in sorted(p for p in base.iterdir() if p.is_dir() and not p.name.startswith(".")):
            for vdir in _versions_in(id_dir):
                key = (id_dir.name, vdir.name)
                if key not in seen:
                    shipped = base.resolve() == shipped_root
                    seen[key] = DatasetListing(id_dir.name, vdir.name, vdir, shipped)
    return sorted(seen.values(), key=lambda d: (d.dataset_id, parse_version(d.version)))


def _looks_like_path(x: str | os.PathLike) -> bool:
    """A PathLike, a string with a path separator or a leading dot, or the name of an existing folder."""
    text = str(x)
    return (
        isinstance(x, os.PathLike)
        or os.sep in text
        or "/" in text
        or text.startswith(".")
        or Path(text).is_dir()
    )


def resolve(
    id_or_path: str | os.PathLike, version: str | None = None, root: str | Path | None = None
) -> Path:
    """The folder of a dataset version.

    ``id_or_path``: a dataset id (``reaching-circle8-h0.90``), a reference (``...@1.0.0``), a version folder
    (holding ``manifest.json``), or a ``<root>/<id>`` folder. A string is a path when it is a ``PathLike``,
    holds a ``/``, starts with ``.``, or names an existing folder. ``version`` None means the newest. Raises
    :class:`DatasetNotFoundError` naming the places searched and the versions that exist.
    """
    if _looks_like_path(id_or_path):
        folder = Path(id_or_path).expanduser()
        if folder.name == MANIFEST_FILENAME:
            folder = folder.parent
        if (folder / MANIFEST_FILENAME).is_file():
            if version is not None and folder.name != version:
                raise DatasetNotFoundError(f"{folder} holds version {folder.name}, not {version}")
            return folder
        versions = _versions_in(folder)
        if versions:
            return _pick(versions, version, str(folder))
        raise DatasetNotFoundError(f"{folder}: no {MANIFEST_FILENAME} here (nor version folders holding one)")
    ref = parse_ref(str(id_or_path))
    if ref.version is not None and version is not None and ref.version != version:
        raise InvalidReferenceError(f"two versions asked for: {id_or_path!r} and version={version!r}")
    wanted = ref.version or version
    if wanted is not None:
        parse_version(wanted)
    roots = search_roots(root)
    found: list[Path] = []
    for base in roots:
        for vdir in _versions_in(base / ref.dataset_id):
            if all(v.name != vdir.name for v in found):
                found.append(vdir)
    if not found:
        where = ", ".join(str(r) for r in roots)
        raise DatasetNotFoundError(
            f"no dataset {ref.dataset_id!r} in {where}. `motionsets list` shows what is there; set "
            "$MOTIONSETS_DATA_ROOT to another root, or build it (e.g. python -m generators.reaching ...)."
        )
    found.sort(key=lambda p: parse_version(p.name))
    picked = _pick(found, wanted, ref.dataset_id)
    if root is None:
        _warn_if_shadowing(picked, releases_dir() / ref.dataset_id / picked.name)
    return picked


class ShadowedReleaseWarning(UserWarning):
    """A dataset in the data root has the id and version of a shipped release but other data."""


def _data_checksum(folder: Path) -> str | None:
    """The recorded sha256 of a dataset's data file (its card and figures may differ with the same data)."""
    try:
        manifest = json.loads((folder / MANIFEST_FILENAME).read_text(encoding="utf-8"))
        return manifest["files"][manifest["storage"]["data_file"]]["sha256"]
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _warn_if_shadowing(picked: Path, shipped: Path) -> None:
    """Say so when ``picked`` (in the data root) hides a shipped release of the same id and version that holds
    other data: e.g. ``python -m generators.reaching --height 0.9`` builds ``reaching-circle8-h0.90@1.0.0``
    locally, which is not the shipped release of that name."""
    if not (shipped / MANIFEST_FILENAME).is_file() or picked.resolve() == shipped.resolve():
        return
    if _data_checksum(picked) == _data_checksum(shipped):
        return
    warnings.warn(
        f"{picked.parent.name}@{picked.name}: loading the copy in the data root ({picked}), which holds other "
        f"data than the release of the same id and version shipped with the package ({shipped}); load the "
        "shipped one with motionsets.load(path) or root=motionsets.paths.releases_dir(), or give your build "
        "another version (--version)",
        ShadowedReleaseWarning,
        stacklevel=4,  # the caller of motionsets.load
    )


def _pick(versions: list[Path], wanted: str | None, what: str) -> Path:
    if wanted is None:
        return versions[-1]
    for v in versions:
        if v.name == wanted:
            return v
    raise DatasetNotFoundError(
        f"{what} has no version {wanted}; it has {', '.join(v.name for v in versions)}"
    )


def read_manifest(folder: str | Path) -> DatasetManifest:
    """The validated manifest of a dataset folder (schema-version check, one error listing every problem)."""
    path = Path(folder) / MANIFEST_FILENAME
    if not path.is_file():
        raise DatasetNotFoundError(f"{path}: no manifest")
    return read_json_artifact(DatasetManifest, path)


def verify_dataset(
    folder: str | Path, manifest: DatasetManifest | None = None, *, full: bool = True
) -> list[str]:
    """Problems with a dataset folder's files; empty when sound. ``full`` hashes every file (no cache) and
    also reports files the manifest does not list; otherwise the checksum cache is used."""
    folder = Path(folder)
    manifest = manifest if manifest is not None else read_manifest(folder)
    problems = verify_files(folder, manifest.files, use_cache=not full, check_unlisted=full)
    misplaced = folder.name != manifest.version or folder.parent.name != manifest.dataset_id
    if full and _SEMVER_RE.match(folder.name) and misplaced:
        problems.append(
            f"{folder}: folder name does not match the manifest ({manifest.dataset_id}/{manifest.version})"
        )
    return problems


def check_dataset(folder: str | Path, manifest: DatasetManifest) -> None:
    """Raise :class:`ChecksumError` unless every listed file matches (cached: cheap on repeat opens)."""
    problems = verify_files(folder, manifest.files, use_cache=True)
    if problems:
        raise ChecksumError(str(folder), problems)
