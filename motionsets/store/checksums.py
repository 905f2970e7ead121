"""SHA-256 of a dataset's files, verified on open; cheap on repeat opens through a small cache.

The cache (one JSON file per dataset folder under :func:`motionsets.paths.cache_dir`) remembers, per file,
``(size, mtime_ns, inode, sha256)``. A file whose size, mtime and inode are unchanged is not hashed again; any
write to it changes its mtime (or, if replaced, its inode), so it is hashed again on the next open.
``verify_files(..., use_cache=False)`` (``motionsets verify``) always hashes everything.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Mapping
from pathlib import Path

from motionsets.paths import MANIFEST_FILENAME, TMP_PREFIX, cache_dir
from schemas import FileEntry

_CHUNK = 1 << 20
CACHE_SUBDIR = "checksums"


def sha256_file(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while chunk := f.read(_CHUNK):
            h.update(chunk)
    return h.hexdigest()


def file_entries(folder: str | Path) -> dict[str, FileEntry]:
    """Checksum and size of every file under ``folder`` but ``manifest.json``, by relative POSIX path."""
    folder = Path(folder)
    out = {}
    for path in sorted(p for p in folder.rglob("*") if p.is_file()):
        rel = path.relative_to(folder).as_posix()
        if rel == MANIFEST_FILENAME:
            continue
        out[rel] = FileEntry(sha256=sha256_file(path), size=path.stat().st_size)
    return out


def _cache_file(folder: Path) -> Path:
    key = hashlib.sha1(str(folder.resolve()).encode()).hexdigest()[:20]
    return cache_dir() / CACHE_SUBDIR / f"{key}.json"


def _read_cache(path: Path) -> dict:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        return data if isinstance(data, dict) else {}
    except (OSError, ValueError):
        return {}


def _write_cache(path: Path, data: dict) -> None:
    # The cache is an optimisation: an unwritable cache dir just means hashing again next time.
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps(data, indent=1, sort_keys=True), encoding="utf-8")
        os.replace(tmp, path)
    except OSError:
        pass


def verify_files(
    folder: str | Path,
    files: Mapping[str, FileEntry],
    *,
    use_cache: bool = True,
    check_unlisted: bool = False,
) -> list[str]:
    """Problems between the files under ``folder`` and ``files`` (the manifest's checksums); empty when all
    match. ``check_unlisted`` also reports files the manifest does not list."""
    folder = Path(folder)
    cache_path = _cache_file(folder)
    cache = _read_cache(cache_path) if use_cache else {}
    new_cache: dict[str, dict] = {}
    problems = []
    for rel, entry in files.items():
        path = folder / rel
        try:
            st = path.stat()
        except FileNotFoundError:
            problems.append(f"{path}: missing (the manifest lists it)")
            continue
        if st.st_size != entry.size:
            problems.append(
                f"{path}: {st.st_size} bytes, the manifest recorded {entry.size} (truncated or altered)"
            )
            continue
        stamp = {"size": st.st_size, "mtime_ns": st.st_mtime_ns, "inode": st.st_ino}
        cached = cache.get(rel)
        if (
            cached
            and all(cached.get(k) == v for k, v in stamp.items())
            and isinstance(cached.get("sha256"), str)
        ):
            digest = cached["sha256"]
        else:
            digest = sha256_file(path)
        new_cache[rel] = {**stamp, "sha256": digest}
        if digest != entry.sha256:
            problems.append(
                f"{path}: sha256 {digest[:12]}... differs from the manifest's {entry.sha256[:12]}..."
            )
    if check_unlisted:
        for path in sorted(p for p in folder.rglob("*") if p.is_file()):
            rel = path.relative_to(folder).as_posix()
            if rel != MANIFEST_FILENAME and rel not in files and not rel.startswith(TMP_PREFIX):
                problems.append(f"{path}: not listed in the manifest")
    if new_cache != cache:
        _write_cache(cache_path, new_cache)
    return problems
