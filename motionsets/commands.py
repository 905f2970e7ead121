"""Command lines as text: the one way every command records how to remake what it wrote (a provenance's
``command``) and every message says what to run."""

from __future__ import annotations

import shlex
from collections.abc import Mapping


def command_line(module: str, options: Mapping[str, object] | None = None) -> str:
    """``python -m <module> --flag value ...``: the options in the order given, ``None`` and ``False`` left out,
    ``True`` as a bare flag, a list or tuple as comma-separated values, every word quoted for a POSIX shell.

    >>> command_line("generators.reaching", {"--height": "0.90", "--reps": 2, "--policy": None})
    'python -m generators.reaching --height 0.90 --reps 2'
    """
    words = ["python", "-m", module]
    for flag, value in (options or {}).items():
        if value is None or value is False:
            continue
        words.append(flag)
        if value is True:
            continue
        words.append(",".join(map(str, value)) if isinstance(value, (list, tuple)) else str(value))
    return shlex.join(words)
