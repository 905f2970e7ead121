"""Problems found while importing real recordings: each names its file and line; they are collected, not
raised one at a time, so that one bad file does not lose the import of the others."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from pydantic import BaseModel, ConfigDict

from schemas import MotionsetsError


class ImportProblem(BaseModel):
    """One problem of one input file. ``line`` is 1-based (the header is line 1); None for the whole file."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    file: str
    line: int | None = None
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line is not None else self.file
        return f"{where}: {self.message}"

    @classmethod
    def at(cls, file: str | Path, message: str, line: int | None = None) -> ImportProblem:
        return cls(file=str(file), line=line, message=message)


class RealDataImportError(MotionsetsError, ValueError):
    """One error listing every problem (each with file and line)."""

    def __init__(self, problems: Iterable[ImportProblem], what: str = "import"):
        self.problems = list(problems)
        n = len(self.problems)
        lines = "\n".join(f"  - {p}" for p in self.problems)
        super().__init__(f"{what}: {n} problem{'s' if n != 1 else ''}:\n{lines}")
