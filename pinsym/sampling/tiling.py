"""The pinwheel's table as the sampler reads it: ``pinwheel/configurations.json`` (schema
``pinsym.system/1``, as every system's) checked and turned into arrays (``Tiling``), once per table
per process, in the paper's numbering (:mod:`pinsym.tables.pinwheel_view`). The sampler reads the
table, never the geometry code. A tile is an affine map F of the prototile P and a configuration id;
child k of a tile is F composed with the table's child map k, with the configuration the table names."""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from ..exact.text import shown as _shown
from .offsets import file_signature
from ..tables.pinwheel_view import SYSTEM_TABLE, pinwheel_view
from ..tables.shipped import shipped_file



TABLE_SCHEMA = "pinsym.system/1"



DEFAULT_TABLE = shipped_file(SYSTEM_TABLE)



def _fraction(text) -> Fraction:
    try:
        return Fraction(str(text))
    except (ValueError, ZeroDivisionError):
        raise ValueError(f"table value {text!r} is not an exact number") from None



@dataclass(frozen=True, eq=False)
class Tiling:
    """The table as arrays: child maps ``x -> lin[k] @ x + off[k]``, ``children[c, k]``, frequencies,
    chirality (+1/-1) and the prototile's corners A, B, C; ``exact`` keeps the maps as Fractions."""

    lin: np.ndarray
    off: np.ndarray
    children: np.ndarray
    frequency: np.ndarray
    chirality: np.ndarray
    prototile: np.ndarray
    proto_area: float
    exact: dict = field(repr=False)
    parents: tuple = field(repr=False)  # per child c: (parent ids, slots, cumulative integer weights)
    weights: tuple = field(repr=False)  # frequency(c) * denominator, integers; their sum is the denominator
    inv_lin: np.ndarray = field(repr=False, default=None)  # exact inverse of each child map's matrix
    inv_off: np.ndarray = field(repr=False, default=None)  # and -inverse @ offset: parent = child o inverse
    digest: str = ""

    @property
    def count(self) -> int:
        return len(self.children)



def tiling_from_table(table: dict) -> Tiling:
    """Check and convert a parsed ``pinsym.system/1`` table of the pinwheel.

    >>> tiling_from_table(chirality_table()).count
    2
    """
    if not isinstance(table, dict) or table.get("schema") != TABLE_SCHEMA:
        raise ValueError(f"not a {TABLE_SCHEMA} table")
    table = pinwheel_view(table)
    proto = {k: tuple(_fraction(v) for v in table["prototile"][k]) for k in "ABC"}
    maps = table["child_maps"]
    if len(maps) != 5:
        raise ValueError(f"table has {len(maps)} child maps, expected 5")
    mats = [[[_fraction(v) for v in row] for row in m["matrix"]] for m in maps]
    offs = [[_fraction(v) for v in m["offset"]] for m in maps]
    for m, mat in zip(maps, mats):
        det = mat[0][0] * mat[1][1] - mat[0][1] * mat[1][0]
        if (det < 0) != bool(m["mirrored"]):
            raise ValueError(f"child map {m['child']}: mirrored flag disagrees with its determinant")
    configs = sorted(table["configurations"], key=lambda c: c["id"])
    n = len(configs)
    if [c["id"] for c in configs] != list(range(n)):
        raise ValueError("configuration ids must be 0..count-1")
    children = np.array([c["children"] for c in configs], dtype=np.int64)
    if children.shape != (n, 5) or children.min() < 0 or children.max() >= n:
        raise ValueError("every configuration needs 5 children with valid ids")
    chir = np.array([1 if c["chirality"] == "+" else -1 for c in configs], dtype=np.int64)
    mirrored = np.array([bool(m["mirrored"]) for m in maps])
    expect = np.where(mirrored[None, :], -chir[:, None], chir[:, None])
    if (chir[children] != expect).any():
        raise ValueError("a child's chirality disagrees with its child map")
    freq = [_fraction(c["frequency"]) for c in configs]
    if sum(freq) != 1 or min(freq) <= 0:
        raise ValueError("frequencies must be positive and sum to 1")
    inflow = [Fraction(0)] * n
    for p in range(n):
        for c in children[p]:
            inflow[c] += freq[p]
    if any(inflow[c] != 5 * freq[c] for c in range(n)):
        raise ValueError("frequencies are not the Perron-Frobenius vector of the children")
    denominator = math.lcm(*(f.denominator for f in freq))
    weights = tuple(int(f * denominator) for f in freq)
    parents = []
    for c in range(n):
        p, k = np.nonzero(children == c)  # pairs in order of parent id, then slot
        parents.append((p, k, tuple(itertools.accumulate(weights[i] for i in p))))
    inverse = []
    for mat, o in zip(mats, offs):
        (a, b), (c, d) = mat
        det = a * d - b * c
        inv = ((d / det, -b / det), (-c / det, a / det))
        inverse.append((inv, (-(inv[0][0] * o[0] + inv[0][1] * o[1]), -(inv[1][0] * o[0] + inv[1][1] * o[1]))))
    return Tiling(
        lin=np.array([[[float(v) for v in row] for row in mat] for mat in mats]),
        off=np.array([[float(v) for v in o] for o in offs]),
        children=children,
        frequency=np.array([float(f) for f in freq]),
        chirality=chir,
        prototile=np.array([[float(v) for v in proto[k]] for k in "ABC"]),
        proto_area=float(abs((proto["A"][0] - proto["C"][0]) * (proto["B"][1] - proto["C"][1])
                             - (proto["A"][1] - proto["C"][1]) * (proto["B"][0] - proto["C"][0])) / 2),
        exact={"prototile": proto, "matrix": mats, "offset": offs},
        parents=tuple(parents),
        weights=weights,
        inv_lin=np.array([[[float(v) for v in row] for row in inv] for inv, _ in inverse]),
        inv_off=np.array([[float(v) for v in t] for _, t in inverse]),
        digest=_digest(table, configs),
    )



def _digest(table: dict, configs: list) -> str:
    """sha256 of what the sampler reads (prototile, child maps, children, chirality, frequency, in
    the paper's numbering), so placements can tell which table they were computed for."""
    core = {
        "prototile": table["prototile"],
        "child_maps": table["child_maps"],
        "configurations": [[c["id"], c["children"], c["chirality"], c["frequency"]] for c in configs],
    }
    text = json.dumps(core, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()



def chirality_table() -> dict:
    """The coarsest table of the format: configurations told apart by chirality alone.

    It is a valid substitution (2 configurations, frequencies 1/2) and is what the tests run on
    when the real table is absent.
    """
    from ..tilings.pinwheel import DESCRIPTION

    return {
        "schema": TABLE_SCHEMA,
        "conventions": {"note": "synthetic: chirality only"},
        "system": DESCRIPTION,
        "count": 2,
        "configurations": [
            {"id": 0, "string": "A", "prototile": "P", "reflected": False, "children": [1, 1, 0, 0, 1],
             "frequency": "1/2"},
            {"id": 1, "string": "a", "prototile": "P", "reflected": True, "children": [0, 0, 1, 1, 0],
             "frequency": "1/2"},
        ],
    }



_TILINGS: dict = {}  # sha256 of a table file -> its Tiling: each table is read and checked once



_TILINGS_SEEN: dict = {}  # offsets.file_signature of a table file -> its Tiling, to skip re-reading it



TABLE_CACHE = 8



def load_tiling(path=None) -> Tiling:
    """The tiling of the shipped ``pinwheel/configurations.json`` (or of ``path``: a table file, its
    directory, or a directory holding ``pinwheel/configurations.json``).

    Checked once per table per process, cached under the file's sha256 (an edited file is checked
    afresh; a file whose inode, size, mtime and ctime are unchanged since it was checked is not
    read again): the checksums in SHA256SUMS beside it, when there is one, and everything the sampler
    reads, exactly (``tiling_from_table``). What the sampler does not read (strings against the
    rules, collars) is checked by ``pinsym check-table``, which costs more than sampling.
    """
    try:
        path = os.fspath(DEFAULT_TABLE if path is None else path)
    except TypeError:
        raise TypeError(f"table must be a path to a table file or its directory, got {_shown(path)}") from None
    from ..tables.directory import load_cached, sums_state, table_file  # a FIFO or a device is refused, never read

    signature = file_signature(path)  # unchanged since it was last checked: not read again
    if signature is None and os.path.isdir(path):  # a directory has no signature: one stat for a file
        path = str(table_file(path))  # its own table, or the pinwheel's in it (as tables/ holds it)
        signature = file_signature(path)
    if signature is not None:
        signature = (signature, sums_state(path))  # nor the SHA256SUMS beside it
    if signature is not None and signature in _TILINGS_SEEN:
        return _TILINGS_SEEN[signature]
    def build(data):
        from ..tables.reading import parse_json

        try:
            return tiling_from_table(parse_json(data, "the table"))
        except ValueError as error:  # JSONDecodeError, UnicodeDecodeError, or the table's checks
            raise ValueError(f"{path}: {error}") from None
        except (KeyError, TypeError, IndexError, AttributeError) as error:
            raise ValueError(f"{path}: not a {TABLE_SCHEMA} table ({type(error).__name__}: {error})") from None

    tiling = load_cached(path, build, _TILINGS, size=TABLE_CACHE)
    if signature is not None and signature == (file_signature(path), sums_state(path)):
        if len(_TILINGS_SEEN) >= TABLE_CACHE:
            _TILINGS_SEEN.clear()
        _TILINGS_SEEN[signature] = tiling
    return tiling



def _as_tiling(table) -> Tiling:
    if isinstance(table, Tiling):
        return table
    if isinstance(table, dict):
        return tiling_from_table(table)
    return load_tiling(table)
