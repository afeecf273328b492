"""A small progress bar on stderr, for steps that run longer than a couple of seconds.

It draws only when enabled and stderr is a terminal (or ``PINSYM_PROGRESS=1``), so logs and CI
output stay clean.

>>> list(progress(range(3), "steps"))
[0, 1, 2]
"""

from __future__ import annotations

import os
import sys
import time

__all__ = ["progress"]


def progress(iterable, label: str, *, enabled: bool = True, total: int | None = None):
    """Yield from ``iterable`` while drawing ``label [#####     ] k/n  t s`` on stderr."""
    items = list(iterable) if total is None else iterable
    total = len(items) if total is None else total
    draw = enabled and (sys.stderr.isatty() or os.environ.get("PINSYM_PROGRESS") == "1")
    start = time.perf_counter()
    for k, item in enumerate(items, 1):
        yield item
        if draw:
            filled = int(30 * k / max(total, 1))
            sys.stderr.write(f"\r{label:<14} [{'#' * filled}{' ' * (30 - filled)}] {k}/{total} "
                             f"{time.perf_counter() - start:6.1f} s")
            sys.stderr.flush()
    if draw:
        sys.stderr.write("\n")
