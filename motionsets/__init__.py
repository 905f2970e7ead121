"""motionsets: versioned datasets of arm-reaching motion (synthetic by deep RL, and real), loaded in one line.

    import motionsets
    ds = motionsets.load("reaching-circle8-h0.90")
    X, Y = ds.windows(window=50, stride=5)     # shoulder angles -> elbow angles

Importing motionsets never imports mujoco, stable-baselines3, torch or the generators.
"""

from importlib import metadata as _metadata

from motionsets.dataset import Dataset, load, open_dataset
from motionsets.episode import Episode
from motionsets.store import (
    ChecksumError,
    DatasetExistsError,
    DatasetNotFoundError,
    DatasetValidationError,
    MotionsetsError,
    list_datasets,
    write_dataset,
)

try:
    __version__ = _metadata.version("motionsets")
except _metadata.PackageNotFoundError:  # running from a checkout that was never installed
    __version__ = "0+unknown"

__all__ = [
    "ChecksumError",
    "Dataset",
    "DatasetExistsError",
    "DatasetNotFoundError",
    "DatasetValidationError",
    "Episode",
    "MotionsetsError",
    "__version__",
    "list_datasets",
    "load",
    "open_dataset",
    "write_dataset",
]
