"""Where things live: ONE resolver per location, ONE constant per path template.

- :func:`data_root`: datasets written and loaded by default, env ``MOTIONSETS_DATA_ROOT``,
  default ``~/.motionsets/datasets``.
- :func:`releases_dir`: the read-only releases shipped inside the package (``motionsets/releases/``);
  :func:`motionsets.load` searches it after the data root.
- :func:`cache_dir`: the checksum cache, env ``MOTIONSETS_CACHE_DIR``, default ``$XDG_CACHE_HOME/motionsets``
  (``~/.cache/motionsets``).
- :func:`ue_adl_dir`: the UE_ADLdatabase (real human motion capture), env ``MOTIONSETS_UE_ADL_DIR``, default
  ``<repo>/../shared/realdata/ue_adl``. It is never copied into the repository.
- :func:`ue_adl_markers_dir`: the raw Vicon marker trajectories behind it, env ``MOTIONSETS_UE_ADL_MARKERS_DIR``,
  default ``<repo>/../shared/realdata/ue_adl_markers``. Never copied into the repository either.
"""

from __future__ import annotations

import os
from pathlib import Path

from schemas import MotionsetsError

DATA_ROOT_ENV = "MOTIONSETS_DATA_ROOT"
CACHE_DIR_ENV = "MOTIONSETS_CACHE_DIR"
UE_ADL_DIR_ENV = "MOTIONSETS_UE_ADL_DIR"
MARKERS_DIR_ENV = "MOTIONSETS_UE_ADL_MARKERS_DIR"

DEFAULT_DATA_ROOT = "~/.motionsets/datasets"
UE_ADL_URL = "https://github.com/MiaH-kin/UE_ADLdatabase"

#: ``<root>/<dataset_id>/<version>/``: one folder per published version.
DATASET_DIR_TEMPLATE = "{dataset_id}/{version}"
MANIFEST_FILENAME = "manifest.json"
DATA_FILENAME = "data.h5"
CARD_FILENAME = "card.md"
FIGURES_DIRNAME = "figures"
#: HDF5 paths inside ``data.h5``.
H5_EPISODES_GROUP = "episodes"
H5_EPISODE_TEMPLATE = "episodes/{episode_id}"
H5_CHANNEL_TEMPLATE = "episodes/{episode_id}/{channel}"
#: Temporary build folders beside the final one start with this prefix (hidden; never listed or loaded).
TMP_PREFIX = ".tmp-"

REPO_ROOT = Path(__file__).resolve().parent.parent


class RealDataNotFoundError(MotionsetsError, FileNotFoundError):
    """The UE_ADLdatabase is not where motionsets looks for it."""


def data_root() -> Path:
    """The root under which datasets are written and first looked for (env ``MOTIONSETS_DATA_ROOT``)."""
    return Path(os.environ.get(DATA_ROOT_ENV) or DEFAULT_DATA_ROOT).expanduser()


def releases_dir() -> Path:
    """The read-only releases shipped with the package (may not exist)."""
    return Path(__file__).resolve().parent / "releases"


def cache_dir() -> Path:
    """The user cache (checksum cache) (env ``MOTIONSETS_CACHE_DIR``, else XDG cache)."""
    explicit = os.environ.get(CACHE_DIR_ENV)
    if explicit:
        return Path(explicit).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path("~/.cache").expanduser()) / "motionsets"


def dataset_dir(dataset_id: str, version: str, root: str | Path | None = None) -> Path:
    """``<root>/<dataset_id>/<version>`` (no check that it exists)."""
    base = Path(root).expanduser() if root is not None else data_root()
    return base / DATASET_DIR_TEMPLATE.format(dataset_id=dataset_id, version=version)


def ue_adl_dir(explicit: str | Path | None = None) -> Path:
    """The UE_ADLdatabase folder: ``explicit``, else env ``MOTIONSETS_UE_ADL_DIR``, else
    ``<repo>/../shared/realdata/ue_adl``. Raises :class:`RealDataNotFoundError` telling where to get it."""
    if explicit is not None:
        candidates = [("the path given", Path(explicit).expanduser())]
    elif os.environ.get(UE_ADL_DIR_ENV):
        candidates = [(f"${UE_ADL_DIR_ENV}", Path(os.environ[UE_ADL_DIR_ENV]).expanduser())]
    else:
        candidates = [("the default", REPO_ROOT.parent / "shared" / "realdata" / "ue_adl")]
    where, path = candidates[0]
    if path.is_dir():
        return path
    raise RealDataNotFoundError(
        f"UE_ADLdatabase not found at {path} ({where}). Download it from {UE_ADL_URL} "
        f"(git clone {UE_ADL_URL}.git) and point ${UE_ADL_DIR_ENV} at the folder holding ADLinfo.xlsx "
        "and the subject CSVs. It is never copied into this repository."
    )


def ue_adl_markers_dir(explicit: str | Path | None = None) -> Path:
    """The marker folder: ``explicit``, else ``$MOTIONSETS_UE_ADL_MARKERS_DIR``, else
    ``<repo>/../shared/realdata/ue_adl_markers``; :class:`RealDataNotFoundError` when it is not a folder."""
    if explicit is not None:
        where, path = "the path given", Path(explicit).expanduser()
    elif os.environ.get(MARKERS_DIR_ENV):
        where, path = f"${MARKERS_DIR_ENV}", Path(os.environ[MARKERS_DIR_ENV]).expanduser()
    else:
        where, path = "the default", REPO_ROOT.parent / "shared" / "realdata" / "ue_adl_markers"
    if path.is_dir():
        return path
    raise RealDataNotFoundError(
        f"UE_ADL marker recordings not found at {path} ({where}); point ${MARKERS_DIR_ENV} at the folder "
        "holding one folder per subject of Vicon Nexus trajectory CSVs. They are never copied into this repository."
    )
