"""Reading a table file safely: a regular file of bounded size, refused at once otherwise.

Kept apart from ``canonical`` (which needs the string road) so that the sampler's cold start can
read its table through the same guard without importing it.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

__all__ = ["MAX_FILE_BYTES", "TableError", "read_file"]

MAX_FILE_BYTES = 256 * 2**20  # the shipped table is 0.3 MB; a table file is read whole, so it is bounded


class TableError(ValueError):
    """A configuration table fails a check; the message names the first problem, on one line."""


def read_file(path, limit: int = MAX_FILE_BYTES, name: str | None = None, head: int | None = None) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes (or only its first ``head`` bytes,
    whatever its size); ``TableError`` (naming it ``name``, default its path) otherwise.

    Opened without blocking and checked on the open descriptor, so a FIFO, a device (``/dev/zero``)
    or a directory is refused at once, and a huge file before it is read.
    """
    path = Path(path)
    name = str(path) if name is None else name
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as error:
        dangling = error.errno == errno.ENOENT and os.path.islink(path)
        raise TableError(f"cannot read {name}: {error.strerror}"
                         + (" (a symbolic link to nothing)" if dangling else "")) from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise TableError(f"{name} is not a regular file")
        if head is not None:
            with os.fdopen(fd, "rb", closefd=False) as handle:
                return handle.read(head)
        if info.st_size > limit:
            raise TableError(f"{name} has {info.st_size:,} bytes, more than a table file may ({limit:,})")
        with os.fdopen(fd, "rb", closefd=False) as handle:
            data = handle.read(limit + 1)
    finally:
        os.close(fd)
    if len(data) > limit:
        raise TableError(f"{name} has more than {limit:,} bytes, more than a table file may")
    return data
