"""Errors of the store. Each message names the dataset or file and says what to do."""

from __future__ import annotations

from schemas import MotionsetsError

__all__ = [
    "ChecksumError",
    "DatasetExistsError",
    "DatasetNotFoundError",
    "DatasetValidationError",
    "MotionsetsError",
    "StoreNotWritableError",
]


class StoreNotWritableError(MotionsetsError, PermissionError):
    """The data root (or the folder a dataset would go in) cannot be written."""


class DatasetExistsError(MotionsetsError, FileExistsError):
    """That (dataset_id, version) is published already; published versions are immutable."""


class DatasetNotFoundError(MotionsetsError, FileNotFoundError):
    """No dataset of that id/version/path."""


class ChecksumError(MotionsetsError):
    """A file of a dataset is missing, truncated or altered. ``problems`` names each file."""

    def __init__(self, folder: str, problems: list[str]):
        self.folder = folder
        self.problems = list(problems)
        lines = "\n".join(f"  - {p}" for p in self.problems)
        super().__init__(
            f"{folder}: checksum verification failed ({len(self.problems)} problem"
            f"{'s' if len(self.problems) != 1 else ''}):\n{lines}\n"
            "The files differ from what the manifest recorded when the dataset was published; "
            "rebuild or re-download this version."
        )


class DatasetValidationError(MotionsetsError, ValueError):
    """The episodes/channels given to :func:`write_dataset` are inconsistent. ``problems`` lists them all."""

    def __init__(self, what: str, problems: list[str]):
        self.what = what
        self.problems = list(problems)
        n = len(self.problems)
        lines = "\n".join(f"  - {p}" for p in self.problems)
        super().__init__(f"{what}: {n} problem{'s' if n != 1 else ''}, nothing written:\n{lines}")
