"""The dataset store: HDF5 data, a manifest with checksums, atomic immutable versions.

Write with :func:`write_dataset`; read with :func:`motionsets.load` (which uses :mod:`.reader`).
"""

from motionsets.store.checksums import file_entries, sha256_file, verify_files
from motionsets.store.errors import (
    ChecksumError,
    DatasetExistsError,
    DatasetNotFoundError,
    DatasetValidationError,
    MotionsetsError,
    StoreNotWritableError,
)
from motionsets.store.reader import (
    DatasetListing,
    check_dataset,
    list_datasets,
    read_manifest,
    resolve,
    search_roots,
    verify_dataset,
)
from motionsets.store.validate import validate_episodes, validate_splits
from motionsets.store.writer import check_publishable, write_dataset

__all__ = [
    "ChecksumError",
    "DatasetExistsError",
    "DatasetListing",
    "DatasetNotFoundError",
    "DatasetValidationError",
    "MotionsetsError",
    "StoreNotWritableError",
    "check_dataset",
    "check_publishable",
    "file_entries",
    "list_datasets",
    "read_manifest",
    "resolve",
    "search_roots",
    "sha256_file",
    "validate_episodes",
    "validate_splits",
    "verify_dataset",
    "verify_files",
    "write_dataset",
]
