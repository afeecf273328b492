"""Collars: every tile touching a tile, written in that tile's own frame (where it is P).

Each tile of an exact patch is the affine image of P, x -> A + y (B - A) + (2 - x)/2 (C - A); undoing
that map sends its neighbours to exact rational coordinates. Two tiles have the same collar exactly
when those coordinates agree, which is how the string/neighbourhood bijection is checked.

>>> from pinsym.geometry.patches import build_patch
>>> c = collars(build_patch(4))
>>> c.collar_ids.shape
(625,)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .backends import row_ids
from .reader import read_patch

__all__ = ["Collars", "collars"]


@dataclass
class Collars:
    """Per complete tile a collar id: its chirality and its neighbours. ``shapes[k]`` lists collar k's
    neighbours (A, B, C corners as integer pairs over ``denominator``, in the tile's frame)."""

    collar_ids: np.ndarray  # per tile; -1 where the tile is incomplete
    shapes: list[tuple]
    denominator: int
    reading: object


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def collars(patch, reading=None) -> Collars:
    """The collar of every complete tile of an exact patch, as exact integers over one denominator."""
    reading = reading or read_patch(patch)
    n = patch.size
    rows = np.repeat(np.arange(4 * n), reading.walks.shape[1])
    others = reading.walks.ravel()
    keep = others >= 0
    flat = np.unique((rows[keep] // 4) * n + others[keep] // 4)
    pairs = np.stack([flat // n, flat % n], axis=1)
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    small = patch.corners.dtype != object and int(np.abs(patch.corners).max(initial=0)) < 2**20
    corners = patch.corners if small else patch.corners.astype(object)
    a = corners[pairs[:, 0], 0]
    s = corners[pairs[:, 0], 1] - a
    l = corners[pairs[:, 0], 2] - a
    det = _cross(s[:, 0], s[:, 1], l[:, 0], l[:, 1])
    sign = np.where(det > 0, 1, -1).astype(corners.dtype)
    den = abs(int(det[0])) if len(det) else 1
    if len(det) and np.any(np.abs(det) != den):
        raise ValueError("collars need a patch whose tiles all have one size")
    coords = []
    for k in range(3):
        d = corners[pairs[:, 1], k] - a
        x = sign * (2 * det - 2 * _cross(s[:, 0], s[:, 1], d[:, 0], d[:, 1]))
        y = sign * _cross(d[:, 0], d[:, 1], l[:, 0], l[:, 1])
        coords += [x, y]
    neighbour = np.stack(coords, axis=1)
    shape_ids, first = row_ids(neighbour.astype(np.int64) if _fits(neighbour) else neighbour.astype(str))
    shape_rows = neighbour[first]
    owner_chirality = np.where(det > 0, 0, 1)  # the tile's own chirality is part of its collar
    shape_ids = shape_ids * 2 + owner_chirality
    order = np.lexsort((shape_ids, pairs[:, 0]))
    owner, sid = pairs[order, 0], shape_ids[order]
    counts = np.bincount(owner, minlength=n)
    width = int(counts.max(initial=0))
    table = np.full((n, width), -1, dtype=np.int64)
    start = np.concatenate([[0], np.cumsum(counts)[:-1]])
    table[owner, np.arange(len(owner)) - start[owner]] = sid
    complete = reading.tile_complete
    collar_ids = np.full(n, -1, dtype=np.int64)
    inverse, first = row_ids(table[complete])
    unique = table[complete][first]
    collar_ids[complete] = inverse
    shapes = [tuple(tuple(int(v) for v in shape_rows[i // 2]) for i in row if i >= 0) for row in unique.tolist()]
    return Collars(collar_ids, shapes, den, reading)


def _fits(values: np.ndarray) -> bool:
    return len(values) == 0 or max(abs(int(values.max())), abs(int(values.min()))) < 2**62
