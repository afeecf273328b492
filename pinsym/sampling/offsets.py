"""Where a tile's sample point goes, as data: the named placements' offsets per configuration.

Offsets are in prototile coordinates (P = A(2,0) B(2,1) C(0,0)); a tile with affine map F puts its
point at F(offset of its configuration). Three fixed placements, exact and the same for every
configuration (the paper's Figure 2):

- ``centroid``: (A + B + C) / 3 = (4/3, 1/3);
- ``fixed-point``: the point that coincides with its own image in child ``FIXED_POINT_CHILD``, the
  fixed point of that child map ``x = M x + o``, i.e. ``(I - M)^-1 o``; with this placement a
  tile's point is also its child's point, so every level's points contain the coarser level's;
- ``vertex``: the corner ``VERTEX`` of the prototile.

``optimized`` (blue noise at N ~ 4096) and ``large-n`` (low single-sample spikes at 10^5-10^6 points)
are read from ``tables/placements.json``, which ``pinsym.sampling.placements`` computes. This
module comes before the sampler, which only reads offsets.

>>> from pinsym.sampling.sampler import chirality_table, tiling_from_table
>>> exact_offsets(tiling_from_table(chirality_table()), "fixed-point")[0]
(Fraction(3, 2), Fraction(1, 2))
"""

from __future__ import annotations

import os
import stat
import time
from fractions import Fraction

import numpy as np

from ..reading import parse_json, read_file
from ..tables.shipped import shipped_file

__all__ = ["PLACEMENTS", "OPTIMISED", "SCHEMA", "FIXED_POINT_CHILD", "VERTEX", "DEFAULT_PLACEMENTS", "exact_offsets",
           "placement_offsets"]

PLACEMENTS = ("optimized", "large-n", "centroid", "fixed-point", "vertex")
OPTIMISED = ("optimized", "large-n")  # read from placements.json; the others are exact rules
#: The default placement, chosen by the size asked (tables/SAMPLER.md section 2): ``large-n`` meets
#: the single-sample spike goal from 65,536 points on (0.0041 N against optimized's 0.025 N), while
#: below that ``optimized`` keeps the lower low band (0.069 against 0.097 at 4,096; README).
AUTO = "auto"
LARGE_N_FROM = 65_536


def by_size(n: int) -> str:
    """The placement ``auto`` stands for at ``n`` points: ``optimized`` below 65,536, ``large-n`` from there."""
    return "large-n" if n >= LARGE_N_FROM else "optimized"
SCHEMA = "pinsym.placements/1"
FIXED_POINT_CHILD = 2  # c3: its fixed point (3/2, 1/2) is inside the prototile
VERTEX = "A"
DEFAULT_PLACEMENTS = shipped_file("placements.json")


def _fixed_point(matrix, offset):
    (a, b), (c, d) = matrix
    # (I - M) x = o, solved exactly by Cramer's rule.
    p, q, r, s = 1 - a, -b, -c, 1 - d
    det = p * s - q * r
    return ((s * offset[0] - q * offset[1]) / det, (p * offset[1] - r * offset[0]) / det)


def exact_offsets(tiling, name: str) -> list[tuple[Fraction, Fraction]]:
    """The exact offsets of a fixed placement, one per configuration."""
    proto = tiling.exact["prototile"]
    if name == "centroid":
        point = tuple(sum(proto[k][i] for k in "ABC") / 3 for i in range(2))
    elif name == "fixed-point":
        point = _fixed_point(tiling.exact["matrix"][FIXED_POINT_CHILD],
                             tiling.exact["offset"][FIXED_POINT_CHILD])
    elif name == "vertex":
        point = proto[VERTEX]
    else:
        raise ValueError(f"{name!r} is not a fixed placement")
    return [point] * tiling.count


SETTLED_SECONDS = 2.0


def file_signature(path):
    """What changes whenever a regular file's content may have: device, inode, size, and the
    modification and status-change times in ns (ctime cannot be set back by a user); None for
    anything but a regular file, and for a file changed in the last ``SETTLED_SECONDS`` (timestamps
    advance in clock ticks, so a second write within one tick could keep them: as git does with
    "racy" index entries, such a file is read again). Lets a reader skip re-reading a file it has
    already checked."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    if not stat.S_ISREG(st.st_mode) or time.time_ns() - max(st.st_mtime_ns, st.st_ctime_ns) < SETTLED_SECONDS * 1e9:
        return None
    return (os.fspath(path), st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)


_DOCUMENTS: dict = {}  # file_signature -> parsed placements document
_FIXED: dict = {}  # (table digest, fixed placement) -> its offsets


def _read_document(path) -> dict:
    key = file_signature(path)  # one stat a call: the only one when the file is unchanged
    if key is not None and key in _DOCUMENTS:
        return _DOCUMENTS[key]
    if not os.path.isfile(path):
        raise ValueError(f"no optimised placement at {path}; run `pinsym placements`")
    doc = parse_json(read_file(path), os.fspath(path))  # a FIFO or a device is refused, never read
    if not isinstance(doc, dict) or doc.get("schema") != SCHEMA:
        raise ValueError(f"{path} is not a {SCHEMA} file")
    if key is not None:
        if len(_DOCUMENTS) >= 8:
            _DOCUMENTS.clear()
        _DOCUMENTS[key] = doc
    return doc


def placement_offsets(tiling, name: str, path=None) -> np.ndarray:
    """The ``(count, 2)`` float offsets of a named placement for ``tiling``.

    ``optimized`` and ``large-n`` are read from ``tables/placements.json`` (or ``path``), which must
    have been computed for this very table (its digest is checked).
    """
    if name not in PLACEMENTS:
        raise ValueError(f"unknown placement {name!r}; choose one of {', '.join(PLACEMENTS)}")
    if name not in OPTIMISED:
        key = (tiling.digest, name)
        if key not in _FIXED:
            _FIXED[key] = np.array([[float(v) for v in p] for p in exact_offsets(tiling, name)])
        return _FIXED[key].copy()
    path = os.fspath(path or DEFAULT_PLACEMENTS)
    doc = _read_document(path)
    if doc.get("table_digest") != tiling.digest:
        raise ValueError(f"{path} was computed for another table; run `pinsym placements`")
    if name not in doc.get("placements", {}):
        raise ValueError(f"{path} has no {name} placement; run `pinsym placements`")
    parsed = doc.setdefault("_parsed", {})  # a cached document's offsets, parsed once
    if name not in parsed:
        parsed[name] = np.array([[float(v) for v in p] for p in doc["placements"][name]["offsets"]])
    return parsed[name].copy()

