"""Provenance helpers: installed package versions, the code revision, a reproducible creation time."""

from __future__ import annotations

import os
import subprocess
from collections.abc import Iterable, Mapping
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

from motionsets.paths import REPO_ROOT
from schemas import Provenance, SourceInfo

#: Packages whose versions a dataset records by default.
DEFAULT_PACKAGES: tuple[str, ...] = (
    "motionsets",
    "numpy",
    "scipy",
    "h5py",
    "pydantic",
    "torch",
    "mujoco",
    "gymnasium",
    "stable-baselines3",
)


def package_versions(packages: Iterable[str] = DEFAULT_PACKAGES) -> dict[str, str]:
    """Installed version of each package (read from metadata, nothing imported); absent ones are skipped."""
    out = {}
    for name in packages:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return out


def _git(args: list[str], cwd: Path) -> str | None:
    try:
        done = subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip()


def code_revision(repo: str | Path | None = None) -> str:
    """The git commit of ``repo`` (default: the repository motionsets runs from), with ``-dirty`` when
    tracked files have uncommitted changes; ``"unknown"`` outside git."""
    cwd = Path(repo) if repo is not None else REPO_ROOT
    sha = _git(["rev-parse", "HEAD"], cwd)
    if not sha:
        return "unknown"
    dirty = _git(["status", "--porcelain", "--untracked-files=no"], cwd)
    return f"{sha}-dirty" if dirty else sha


def reproducible_time(repo: str | Path | None = None) -> datetime:
    """A creation time that the same inputs reproduce: ``$SOURCE_DATE_EPOCH`` (reproducible-builds.org) if
    set, else the commit time of HEAD, else the current time (then rebuilds differ in their timestamps)."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch:
        return datetime.fromtimestamp(int(epoch), tz=UTC)
    cwd = Path(repo) if repo is not None else REPO_ROOT
    ct = _git(["log", "-1", "--format=%ct"], cwd)
    if ct:
        return datetime.fromtimestamp(int(ct), tz=UTC)
    return datetime.now(tz=UTC).replace(microsecond=0)


def make_provenance(
    command: str,
    config: Mapping[str, Any] | None = None,
    seeds: Iterable[int] = (),
    *,
    policy: Mapping[str, Any] | None = None,
    source: SourceInfo | Mapping[str, Any] | None = None,
    packages: Iterable[str] = DEFAULT_PACKAGES,
    created_utc: datetime | None = None,
) -> Provenance:
    """A :class:`schemas.Provenance` with versions, revision and a reproducible time filled in."""
    return Provenance(
        command=command,
        config=dict(config or {}),
        seeds=[int(s) for s in seeds],
        policy=dict(policy) if policy is not None else None,
        package_versions=package_versions(packages),
        code_revision=code_revision(),
        created_utc=created_utc if created_utc is not None else reproducible_time(),
        source=source,
    )
