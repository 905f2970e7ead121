"""Thread discipline: a command sets its own torch and BLAS threads instead of taking every core.

A batch-of-48 policy call, a card's few thousand points or a ridge fit gains nothing from many threads, while
OpenMP threads that spin beside another CPU-bound job slow everything down: the main command took 26 s instead
of 9 s beside one other job with torch's default threads, the same bytes either way.
"""

from __future__ import annotations

import sys

from threadpoolctl import threadpool_limits

#: Threads a command's numerical libraries may use.
COMMAND_THREADS = 1


def limit_threads(threads: int = COMMAND_THREADS) -> None:
    """Cap BLAS/OpenMP (through threadpoolctl) and torch, if loaded or loaded later by this command, at
    ``threads``. Called by the commands' ``main``, never on import: a library user keeps their own settings."""
    threadpool_limits(limits=threads)
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.set_num_threads(threads)
