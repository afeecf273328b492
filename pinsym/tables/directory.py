"""Table directories: SHA256SUMS, replacement as one unit, and reading a table once per content.

Every table file (each system's ``NAME/configurations.json``, the pinwheel sampler's placements,
vectors and samples) lives in a directory with a SHA256SUMS in ``sha256sum`` format over its data
files; a writer replaces the directory whole, so an interrupt never leaves sums that do not match,
and a reader checks every listed file before trusting one.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from pathlib import Path

from pinsym.atomic import atomic_dir, write_bytes
from pinsym.tables.reading import MAX_FILE_BYTES, TableError, read_file

__all__ = [
    "JSON_NAME",
    "MAX_FILE_BYTES",
    "SUMS_NAME",
    "TableError",
    "check_sums",
    "load_cached",
    "read_file",
    "sums_state",
    "table_file",
    "unique_keys",
    "update_table_dir",
    "write_sums",
]

JSON_NAME = "configurations.json"
SUMS_NAME = "SHA256SUMS"
DATA_SUFFIXES = (".json",)  # the files SHA256SUMS covers


def _sha256(path: Path) -> str:
    return hashlib.sha256(read_file(path)).hexdigest()


def table_file(path) -> Path:
    """The table file a path names: the file itself, ``DIR/configurations.json``, or, for a table
    directory holding the pinwheel's (as ``tables/`` does), ``DIR/pinwheel/configurations.json``."""
    path = Path(path)
    if not path.is_dir():
        return path
    own = path / JSON_NAME
    return own if os.path.lexists(own) or not (path / "pinwheel" / JSON_NAME).is_file() else path / "pinwheel" / JSON_NAME


def update_table_dir(directory, files: dict) -> list[Path]:
    """Write ``files`` (name -> bytes) into a table directory and rewrite its SHA256SUMS, as one unit:
    the directory is rebuilt as a temporary sibling and swapped in (``pinsym.atomic.atomic_dir``),
    so an interrupt leaves it as it was, never with sums that no longer match. Returns the paths.
    """
    out = Path(directory)
    with atomic_dir(out) as tmp:
        for name, data in files.items():
            (tmp / name).write_bytes(data)
        write_sums(tmp)
    return [out / name for name in files] + [out / SUMS_NAME]


def write_sums(out_dir) -> Path:
    """Rewrite ``out_dir``/SHA256SUMS (atomically) over every data file there (``.json``, not
    dot-files), sorted by name, in ``sha256sum`` format; return its path.

    Every writer of a data file in the table directory calls this after writing, so the sums
    always cover the directory as it is (a reader checks every file listed). Documentation
    beside the data (a README) is not covered: editing it must not make the table unloadable.
    """
    out = Path(out_dir)
    names = sorted(p.name for p in out.iterdir()
                   if p.is_file() and p.suffix in DATA_SUFFIXES and not p.name.startswith("."))
    sums = "".join(f"{_sha256(out / name)}  {name}\n" for name in names)
    write_bytes(out / SUMS_NAME, sums.encode("utf-8"))
    return out / SUMS_NAME


def sums_state(table_path):
    """What changes when the SHA256SUMS beside a table file is edited, replaced, broken or removed
    (None when there is none): the key under which its check is remembered."""
    try:
        st = os.lstat(os.path.join(os.path.dirname(os.fspath(table_path)), SUMS_NAME))  # no pathlib: once a sample
    except FileNotFoundError:
        return None
    return (st.st_mode, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)


def load_cached(path, build, cache: dict, size: int = 8):
    """``build(data)`` of the table file at ``path``, once per content: read through ``read_file``
    (no FIFO, no device, bounded), keyed in ``cache`` by its sha256 (an edited file is built afresh,
    a byte-identical copy elsewhere is not), with the checksums in SHA256SUMS beside it checked once
    per place and state of that SHA256SUMS (one replaced, broken or removed is seen at once). The
    samplers' loaders, pinwheel and other systems alike."""
    path = Path(path)
    data = read_file(path)
    state = sums_state(path)
    sums_key = None if state is None else ("sums", os.path.realpath(path), *state)
    digest = hashlib.sha256(data).hexdigest()
    if len(cache) >= size:
        cache.clear()
    if sums_key is not None and (digest, sums_key) not in cache:  # a dangling link, a loop or a directory is no absence
        check_sums(path.parent, path.name)
        cache[(digest, sums_key)] = True
    if digest not in cache:
        cache[digest] = build(data)
    return cache[digest]


def check_sums(directory, name: str) -> None:
    """Raise ``TableError`` unless ``directory/SHA256SUMS`` lists ``name`` and every file it lists
    has its listed sha256."""
    directory = Path(directory)
    sums = directory / SUMS_NAME
    try:
        text = read_file(sums, name=SUMS_NAME).decode("utf-8")
    except UnicodeDecodeError:
        raise TableError(f"{SUMS_NAME} is not UTF-8 text") from None
    lines = text.split("\n")
    if lines[-1] == "":
        lines.pop()
    listed = {}
    for number, line in enumerate(lines, start=1):
        match = re.fullmatch(r"([0-9a-f]{64})  ([^/\\\x00]+)", line)
        if not match:
            raise TableError(f"{SUMS_NAME} line {number} is malformed")
        if match.group(2) in listed:
            raise TableError(f"{SUMS_NAME} lists {match.group(2)!r} twice")
        listed[match.group(2)] = match.group(1)
    if name not in listed:
        raise TableError(f"{SUMS_NAME} does not list {name}")
    for listed_name, digest in sorted(listed.items()):
        path = directory / listed_name
        if not os.path.lexists(path):
            raise TableError(f"{SUMS_NAME} lists {listed_name!r}, which is missing")
        actual = hashlib.sha256(read_file(path, name=f"{listed_name} (listed in {SUMS_NAME})")).hexdigest()
        if actual != digest:
            raise TableError(f"wrong checksum for {listed_name}{_damage(path)}")


def _damage(path: Path) -> str:
    """What else is wrong with a file whose checksum is wrong, when it is a JSON file cut short."""
    if path.suffix != ".json":
        return ""
    try:
        json.loads(read_file(path).decode("utf-8"))
    except UnicodeDecodeError:
        return " (and it is not UTF-8 text)"
    except json.JSONDecodeError as error:
        if error.pos >= len(error.doc.rstrip()) or error.msg.startswith("Unterminated string"):
            return f" (and it is truncated: its JSON stops at byte {len(error.doc.encode('utf-8'))})"
        return f" (and it is not valid JSON: {error.msg} at line {error.lineno})"
    except (ValueError, RecursionError):  # TableError included
        return " (and it is not valid JSON)"
    return ""


def unique_keys(pairs):
    """An ``object_pairs_hook`` refusing a key written twice in one JSON object (JSON allows it; a table must not)."""
    seen = set()
    for key, _ in pairs:  # linear: a 100,000-key object is checked in milliseconds
        if key in seen:
            raise TableError(f"key {key[:80]!r} appears twice in one object")
        seen.add(key)
    return dict(pairs)
