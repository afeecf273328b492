"""A placement bound to the pinwheel's tiling (``_Layout``: offsets, rank digits, subtree tables),
tiles as arrays, the root drawn from the hull measure (SAMPLER.md section 7), and the descent from it,
by box, in path or rank order (sections 4 and 6): what uniform and density sampling both stand on."""

from __future__ import annotations

import itertools
import math
import weakref
from bisect import bisect_right
from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache

import numpy as np

from ..exact.text import shown as _shown
from .common import _check_n, _check_window, uniform_direction
from .offsets import AUTO, PLACEMENTS, placement_offsets
from .tiling import Tiling



MIN_HEIGHT = 8  # rank digits that are exactly uniform; the rest perturb a rank by < 5**-8



MAX_HEIGHT = 200  # levels a root may be drawn above the leaves



def child_order(tiling: Tiling, offsets: np.ndarray) -> np.ndarray:
    """``rank_digit[c, k]``: the position of child k in configuration c's progressive order.

    First the child whose point is nearest the parent's point (with a self-coincident placement,
    the child that keeps the parent's point), then greedily the child farthest from those chosen,
    measured in the parent's frame; ties go to the lower slot. Exact (SAMPLER.md, "Rank digits"):
    the offsets are taken as the exact values of their doubles, the child maps as the table's
    rationals, and squared distances compared as Fractions.
    """
    maps = [(m, o) for m, o in zip(tiling.exact["matrix"], tiling.exact["offset"])]
    exact = [(Fraction(float(x)), Fraction(float(y))) for x, y in offsets]

    def d2(p, q):
        return (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2

    digits = np.empty(tiling.children.shape, dtype=np.int64)
    for c in range(tiling.count):
        q = []
        for (m, o), child in zip(maps, tiling.children[c]):
            x, y = exact[child]
            q.append((m[0][0] * x + m[0][1] * y + o[0], m[1][0] * x + m[1][1] * y + o[1]))
        near = [d2(p, exact[c]) for p in q]
        order = [near.index(min(near))]
        while len(order) < 5:
            rest = [k for k in range(5) if k not in order]
            gap = [min(d2(q[k], q[j]) for j in order) for k in rest]
            order.append(rest[gap.index(max(gap))])
        digits[c, order] = np.arange(5)
    return digits



@dataclass(frozen=True, eq=False)
class _Layout:
    """A placement bound to a tiling: offsets, rank digits, and per-configuration tables of the
    descendants of a tile a few levels down (in the tile's frame)."""

    tiling: Tiling
    offsets: np.ndarray
    digits: np.ndarray
    tables: dict = field(default_factory=dict)
    contained: bool = False  # every offset in the closed prototile, so every leaf point in its tile

    def scalar_digits(self) -> list:
        """``digits`` as Python lists, for :func:`_descend_rows`."""
        if "digits" not in self.tables:
            self.tables["digits"] = self.digits.tolist()
        return self.tables["digits"]

    def _subtree(self, levels: int, trace: bool = False):
        """Per depth j = 0..levels: every configuration's depth-j descendants (in its own frame,
        configuration-major) and their integer rank keys ``K`` (c, 5**j): the digits of the slots
        below the tile, the finest digit most significant (``K = e_j 5**(j-1) + ... + e_1``)."""
        n = self.tiling.count
        tiles = _Tiles(*(np.full(n, v, dtype=float) for v in (1.0, 0.0, 0.0, 1.0, 0.0, 0.0)),
                       cfg=np.arange(n), rank=np.zeros(n),
                       path=np.zeros((n, 0), dtype=np.int8) if trace else None)
        ikey = np.zeros(n, dtype=np.int64)
        for j in range(levels + 1):
            yield tiles, ikey.reshape(n, -1)
            if j < levels:
                ikey = (self.digits[tiles.cfg] * 5**j + ikey[:, None]).ravel()
                tiles = tiles.children(self)

    def descendants(self, levels: int):
        """For every configuration c, all its descendants down to ``levels`` levels, in blocks by
        depth j (the tile itself first): points ``qx, qy`` (c, s) in its frame, ``key`` (c, s) the
        double ``K / 5**j`` of the integer rank key K inside the subtree, and the depth of each
        column ``depth`` (s,). Within a depth block, columns are in order of K, which is therefore
        the column's index in its block (the digits of each level are a permutation of 0..4)."""
        if levels not in self.tables:
            qx, qy, key, depth = [], [], [], []
            for j, (tiles, ikey) in enumerate(self._subtree(levels)):
                n = len(ikey)
                x, y = (v.reshape(n, -1) for v in tiles.points(self.offsets))
                order = np.argsort(ikey, axis=1)  # keys are distinct within a configuration
                qx.append(np.take_along_axis(x, order, 1))
                qy.append(np.take_along_axis(y, order, 1))
                key.append(np.take_along_axis(ikey, order, 1) / float(5**j))
                depth.append(np.full(x.shape[1], j))
            self.tables[levels] = tuple(np.ascontiguousarray(np.concatenate(v, axis=-1))
                                        for v in (qx, qy, key, depth))
        return self.tables[levels]

    def descendant_paths(self, levels: int):
        """For the depth-``levels`` columns of ``descendants(levels)`` (in that order), the child
        slots from the tile down to each descendant, ``(c, s, levels)`` int8, and the descendant's
        configuration ``(c, s)``: for tracing, not for sampling."""
        key = ("paths", levels)
        if key not in self.tables:
            *_, (tiles, ikey) = self._subtree(levels, trace=True)
            n = len(ikey)
            order = np.argsort(ikey, axis=1)  # as descendants()
            path = np.take_along_axis(tiles.path.reshape(n, -1, levels), order[:, :, None], 1)
            cfg = np.take_along_axis(tiles.cfg.reshape(n, -1), order, 1)
            self.tables[key] = (path, cfg)
        return self.tables[key]



_LAYOUTS: "weakref.WeakKeyDictionary[Tiling, dict]" = weakref.WeakKeyDictionary()



def _layout(tiling: Tiling, placement) -> _Layout:
    if isinstance(placement, str):
        offsets = placement_offsets(tiling, placement)
    else:
        offsets = np.asarray(placement, dtype=float)
        if offsets.shape != (tiling.count, 2):
            raise ValueError(f"offsets must have shape ({tiling.count}, 2), got {offsets.shape}")
    cache = _LAYOUTS.setdefault(tiling, {})
    key = offsets.tobytes()
    if key not in cache:
        cache[key] = _Layout(tiling, offsets, child_order(tiling, offsets),
                             contained=_in_prototile(tiling, offsets))
    return cache[key]



def _in_prototile(tiling: Tiling, points: np.ndarray, slack: float = 1e-12) -> bool:
    """Whether every point lies in the closed prototile, to ``slack``."""
    (ax, ay), (bx, by), (cx, cy) = tiling.prototile
    sign = 1.0 if _cross(bx - ax, by - ay, cx - ax, cy - ay) > 0 else -1.0
    x, y = points[:, 0], points[:, 1]
    return all(bool((sign * _cross(qx - px, qy - py, x - px, y - py) >= -slack).all())
               for (px, py), (qx, qy) in (((ax, ay), (bx, by)), ((bx, by), (cx, cy)), ((cx, cy), (ax, ay))))



@dataclass
class _Tiles:
    """Tiles as arrays: tile i is ``x -> [[a, b], [c, d]] @ x + (e, f)``, configuration, rank."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    e: np.ndarray
    f: np.ndarray
    cfg: np.ndarray
    rank: np.ndarray
    path: np.ndarray | None = None  # (tiles, depth) child slots from the root, only when tracing

    def __len__(self):
        return len(self.cfg)

    @staticmethod
    def from_rows(rows) -> "_Tiles":
        """Tiles from rows ``(a, b, c, d, e, f, cfg, rank)`` of Python numbers, in one conversion
        (an id is below 2**53, so exact as a double)."""
        v = np.array(rows, dtype=float).reshape(-1, 8).T
        return _Tiles(*v[:6], cfg=v[6].astype(np.int64), rank=v[7])

    def rows(self) -> list:
        return list(zip(*(v.tolist() for v in (self.a, self.b, self.c, self.d, self.e, self.f, self.cfg, self.rank))))

    def take(self, index) -> "_Tiles":
        return _Tiles(*(v[index] for v in (self.a, self.b, self.c, self.d, self.e, self.f,
                                            self.cfg, self.rank)),
                      path=None if self.path is None else self.path[index])

    def points(self, offsets):
        ox, oy = offsets[self.cfg, 0], offsets[self.cfg, 1]
        return self.a * ox + self.b * oy + self.e, self.c * ox + self.d * oy + self.f

    def boxes(self, tiling):
        V = tiling.prototile
        xs = [self.a * vx + self.b * vy + self.e for vx, vy in V]
        ys = [self.c * vx + self.d * vy + self.f for vx, vy in V]
        return (np.minimum(np.minimum(xs[0], xs[1]), xs[2]), np.minimum(np.minimum(ys[0], ys[1]), ys[2]),
                np.maximum(np.maximum(xs[0], xs[1]), xs[2]), np.maximum(np.maximum(ys[0], ys[1]), ys[2]))

    def children(self, layout) -> "_Tiles":
        t = layout.tiling
        L, O = t.lin, t.off
        a, b, c, d = (v[:, None] for v in (self.a, self.b, self.c, self.d))
        return _Tiles(
            (a * L[:, 0, 0] + b * L[:, 1, 0]).ravel(), (a * L[:, 0, 1] + b * L[:, 1, 1]).ravel(),
            (c * L[:, 0, 0] + d * L[:, 1, 0]).ravel(), (c * L[:, 0, 1] + d * L[:, 1, 1]).ravel(),
            (a * O[:, 0] + b * O[:, 1] + self.e[:, None]).ravel(),
            (c * O[:, 0] + d * O[:, 1] + self.f[:, None]).ravel(),
            t.children[self.cfg].ravel(),
            ((layout.digits[self.cfg] + self.rank[:, None]) / 5.0).ravel(),
            path=None if self.path is None else np.column_stack(
                [np.repeat(self.path, 5, axis=0), np.tile(np.arange(5, dtype=np.int8), len(self.cfg))]),
        )



def _cross(ux, uy, vx, vy):
    return ux * vy - uy * vx



def _contains(prototile, lin, off, window) -> bool:
    """Whether the tile ``x -> lin x + off`` holds the window's corners strictly inside, by a margin
    of 1e-9 of twice its area (SAMPLER.md, "Root"): edge cross products in doubles (``prototile``
    the corners A, B, C as Python floats)."""
    (l00, l01), (l10, l11) = lin
    V = [(l00 * px + l01 * py + off[0], l10 * px + l11 * py + off[1]) for px, py in prototile]
    (ax, ay), (bx, by), (cx, cy) = V
    area2 = _cross(bx - ax, by - ay, cx - ax, cy - ay)
    sign = 1.0 if area2 > 0 else -1.0
    margin = 1e-9 * abs(area2)
    x0, y0, x1, y1 = window
    edges = ((ax, ay, bx - ax, by - ay), (bx, by, cx - bx, cy - by), (cx, cy, ax - cx, ay - cy))
    for wx, wy in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)):
        for px, py, ux, uy in edges:  # _cross(u, w - p), written out: this runs a dozen times a call
            if not sign * (ux * (wy - py) - uy * (wx - px)) > margin:
                return False
    return True



@dataclass(frozen=True)
class _Scalars:
    """The table as Python numbers, for the per-call scalar work (the root's climb, the first levels
    of descent), where numpy's scalars make each operation ten times slower; the same doubles.
    ``start`` and each parent list's weights are cumulative, so a pick is a bisection."""

    start: list
    parents: list  # per configuration: (parent ids, slots, cumulative weights)
    inverses: list  # per slot: n00, n01, n10, n11, t0, t1
    maps: list  # per slot: m00, m01, m10, m11, o0, o1
    children: list
    chirality: list
    prototile: tuple  # (A, B, C), each (x, y)
    proto_area: float



@lru_cache(maxsize=8)
def _scalars(tiling: Tiling) -> _Scalars:
    return _Scalars(
        start=list(itertools.accumulate(tiling.weights)),
        parents=[tuple(np.asarray(v).tolist() for v in entry) for entry in tiling.parents],
        inverses=[(*np.asarray(m).ravel().tolist(), *np.asarray(o).tolist())
                  for m, o in zip(tiling.inv_lin, tiling.inv_off)],
        maps=[(*m.ravel().tolist(), *o.tolist()) for m, o in zip(tiling.lin, tiling.off)],
        children=tiling.children.tolist(),
        chirality=tiling.chirality.tolist(),
        prototile=tuple(map(tuple, tiling.prototile.tolist())),
        proto_area=float(tiling.proto_area))



def _draw_root(tiling: Tiling, stream, area: float, window, min_height: int, trace=None):
    """:func:`_draw_root_row`'s root as tiles (arrays of one)."""
    row, height = _draw_root_row(tiling, stream, area, window, min_height, trace)
    return _Tiles.from_rows([row]), height



def _draw_root_row(tiling: Tiling, stream, area: float, window, min_height: int, trace=None):
    """The supertile containing the window, drawn from the hull measure seen from the window centre
    (SAMPLER.md, "Root"): returns ``(row, height)``, the tile ``(a, b, c, d, e, f, cfg, rank)`` in
    Python numbers ``height`` levels above tiles of ``area``, its rank the stream's last draw. Every
    float operation is the one the spec names; a pick ("the first index whose cumulative weight
    exceeds z") is ``bisect_right``. ``trace`` (a dict) receives the intermediate values, for the
    conformance vectors."""
    t = _scalars(tiling)
    x0, y0, x1, y1 = window
    cfg = bisect_right(t.start, stream.below(t.start[-1]))
    co, si = uniform_direction(stream)
    a, b = stream.uniform(), stream.uniform()
    if a + b > 1.0:
        a, b = 1.0 - a, 1.0 - b
    (Ax, Ay), (Bx, By), (Cx, Cy) = t.prototile
    ux = Cx + a * (Ax - Cx) + b * (Bx - Cx)
    uy = Cy + a * (Ay - Cy) + b * (By - Cy)
    sigma = math.sqrt(area / t.proto_area)
    if t.chirality[cfg] > 0:
        lin = ((sigma * co, -(sigma * si)), (sigma * si, sigma * co))
    else:  # the rotation after the reflection y -> -y
        lin = ((sigma * co, sigma * si), (sigma * si, -(sigma * co)))
    cx, cy = (x0 + x1) / 2.0, (y0 + y1) / 2.0
    off = (cx - (lin[0][0] * ux + lin[0][1] * uy), cy - (lin[1][0] * ux + lin[1][1] * uy))
    if trace is not None:
        trace.update(start_cfg=cfg, direction=[co, si], point=[a, b], start_map=[*lin[0], *lin[1], *off], slots=[])
    height = 0
    while height < min_height or not _contains(t.prototile, lin, off, window):
        if height >= MAX_HEIGHT:
            raise ValueError(f"no supertile within {MAX_HEIGHT} levels contains the window")
        p_idx, k_idx, cum = t.parents[cfg]
        j = bisect_right(cum, stream.below(cum[-1]))
        k, cfg = k_idx[j], p_idx[j]
        if trace is not None:
            trace["slots"].append(k)
        g00, g01, g10, g11, tx, ty = t.inverses[k]
        (l00, l01), (l10, l11) = lin
        off = (off[0] + (l00 * tx + l01 * ty), off[1] + (l10 * tx + l11 * ty))
        lin = ((l00 * g00 + l01 * g10, l00 * g01 + l01 * g11), (l10 * g00 + l11 * g10, l10 * g01 + l11 * g11))
        height += 1
    rank = stream.uniform()
    if trace is not None:
        trace.update(height=height, root_cfg=cfg, root_map=[*lin[0], *lin[1], *off], root_rank=rank)
    return (*lin[0], *lin[1], *off, cfg, rank), height



def _draw_root_v1(tiling: Tiling, rng: np.random.Generator, area: float, window, min_height: int):
    """The root draw of pinsym before SAMPLER.md (numpy's generator, a trigonometric angle): kept for
    ``patch`` alone, the patches ``tables/placements.json`` was optimised over, so that
    ``pinsym placements`` regenerates it byte-identically. The sampler uses ``_draw_root``."""
    x0, y0, x1, y1 = window
    corners = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)
    cfg = int(np.searchsorted(np.cumsum(tiling.frequency), rng.random() * tiling.frequency.sum()))
    cfg = min(cfg, tiling.count - 1)
    theta = rng.uniform(0.0, 2.0 * math.pi)
    a, b = rng.random(2)
    if a + b > 1:
        a, b = 1 - a, 1 - b
    A, B, C = tiling.prototile
    u = C + a * (A - C) + b * (B - C)
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    proto_area = abs(np.linalg.det(np.array([A - C, B - C]))) / 2.0
    lin = math.sqrt(area / proto_area) * rot
    if tiling.chirality[cfg] < 0:
        lin = lin @ np.diag([1.0, -1.0])
    off = np.array([(x0 + x1) / 2, (y0 + y1) / 2]) - lin @ u
    height = 0

    def inside(lin, off, margin=1e-12):
        local = np.linalg.solve(lin, (corners - off).T).T
        x, y = local[:, 0], local[:, 1]
        return bool((y >= margin).all() and (x <= 2 - margin).all() and (y <= x / 2 - margin).all())

    cums = [np.cumsum([tiling.frequency[i] for i in p]) / tiling.frequency[p].sum() for p, _, _ in tiling.parents]
    while height < min_height or not inside(lin, off):
        if height > 200:
            raise ValueError("could not find a supertile containing the window")
        p_idx, k_idx, _ = tiling.parents[cfg]
        j = min(int(np.searchsorted(cums[cfg], rng.random())), len(p_idx) - 1)
        k = int(k_idx[j])
        g_inv = np.linalg.inv(tiling.lin[k])
        lin, off = lin @ g_inv, off - lin @ g_inv @ tiling.off[k]
        cfg = int(p_idx[j])
        height += 1
    tiles = _Tiles(*(np.array([v]) for v in (lin[0, 0], lin[0, 1], lin[1, 0], lin[1, 1], off[0], off[1])),
                   cfg=np.array([cfg]), rank=np.array([rng.random()]))
    return tiles, height



def _meets(box, window):
    x0, y0, x1, y1 = window
    lx, ly, hx, hy = box
    return (hx >= x0) & (lx <= x1) & (hy >= y0) & (ly <= y1)



def _in_window(x, y, window):
    x0, y0, x1, y1 = window
    return (x >= x0) & (x < x1) & (y >= y0) & (y < y1)



def _descend(layout, tiles, levels, window):
    """``levels`` subdivisions, keeping only tiles that meet the window."""
    for _ in range(levels):
        tiles = tiles.children(layout)
        tiles = tiles.take(_meets(tiles.boxes(layout.tiling), window))
    return tiles



def _descend_ranked(layout, tiles, levels, window):
    """``levels`` subdivisions keeping the tiles whose box meets the window, in rank order
    (ascending integer key): the children of tiles in rank order, sorted stably by their own digit,
    which is the new key's most significant one. While the list is short (a small sample's first
    levels), in Python floats (``_descend_rows``), then in arrays (``_descend_arrays``)."""
    if tiles.path is None and len(tiles) <= SHORT_LIST:
        rows, levels = _descend_rows(layout, tiles.rows(), levels, window)
        tiles = _Tiles.from_rows(rows)
    return _descend_arrays(layout, tiles, levels, window)



def _descend_arrays(layout, tiles, levels, window):
    """:func:`_descend_ranked`'s levels in numpy arrays."""
    for _ in range(levels):
        digit = layout.digits[tiles.cfg].ravel()
        tiles = tiles.children(layout)
        keep = np.flatnonzero(_meets(tiles.boxes(layout.tiling), window))
        tiles = tiles.take(keep[np.argsort(digit[keep], kind="stable")])
    return tiles



SHORT_LIST = 12  # tiles below which a level is cheaper in Python floats than in numpy calls



def _descend_rows(layout, rows, levels, window):
    """:func:`_descend_ranked`'s levels while at most ``SHORT_LIST`` tiles are kept, on rows
    ``(a, b, c, d, e, f, cfg, rank)`` of Python floats (SAMPLER.md section 6, every operation in its
    order; "the box meets the window" as "not all three corners beyond one side", the same test
    without forming the box); returns the rows reached, in rank order, and the levels left."""
    scalars = _scalars(layout.tiling)
    maps, kids, digits = list(enumerate(scalars.maps)), scalars.children, layout.scalar_digits()
    (ax, ay), (bx, by), (cx, cy) = scalars.prototile
    x0, y0, x1, y1 = window
    while levels and len(rows) <= SHORT_LIST:
        d0, d1, d2, d3, d4 = by_digit = ([], [], [], [], [])  # a stable sort by digit
        for a, b, c, d, e, f, cfg, r in rows:
            digit, child = digits[cfg], kids[cfg]
            for k, (m00, m01, m10, m11, o0, o1) in maps:
                na = a * m00 + b * m10
                nb = a * m01 + b * m11
                ne = a * o0 + b * o1 + e
                xa = na * ax + nb * ay + ne
                xb = na * bx + nb * by + ne
                xc = na * cx + nb * cy + ne
                if xa < x0 and xb < x0 and xc < x0 or xa > x1 and xb > x1 and xc > x1:
                    continue
                nc = c * m00 + d * m10
                nd = c * m01 + d * m11
                nf = c * o0 + d * o1 + f
                ya = nc * ax + nd * ay + nf
                yb = nc * bx + nd * by + nf
                yc = nc * cx + nd * cy + nf
                if ya < y0 and yb < y0 and yc < y0 or ya > y1 and yb > y1 and yc > y1:
                    continue
                g = digit[k]
                by_digit[g].append((na, nb, nc, nd, ne, nf, child[k], (g + r) / 5.0))
        rows = d0 + d1 + d2 + d3 + d4
        levels -= 1
    return rows, levels



def patch(tiling: Tiling, n: int, *, window=None, seed=None):
    """The leaf tiles meeting the window in one realisation with ``n`` tiles per window area.

    Returns ``(lin, off, cfg)``: tile k is ``x -> lin[k] @ x + off[k]`` of the prototile, with
    configuration ``cfg[k]``. Placement optimisation moves offsets over fixed patches like these.
    """
    window = _check_window(window)
    n = _check_n(n)
    x0, y0, x1, y1 = window
    rng = np.random.default_rng(seed)
    tiles, height = _draw_root_v1(tiling, rng, (x1 - x0) * (y1 - y0) / n, window, MIN_HEIGHT)
    layout = _Layout(tiling, np.zeros((tiling.count, 2)), np.tile(np.arange(5), (tiling.count, 1)))
    t = _descend(layout, tiles, height, window)
    lin = np.stack([np.column_stack([t.a, t.b]), np.column_stack([t.c, t.d])], axis=1)
    return lin, np.column_stack([t.e, t.f]), t.cfg



FRONTIER_CHUNK = 1 << 16  # candidates per vectorised pass: temporaries stay in cache



def _check_placement(placement):
    """A placement name, or an array of offsets: finite numbers (its shape is checked against the table)."""
    if isinstance(placement, str):
        if placement not in PLACEMENTS:
            raise ValueError(f"unknown placement {_shown(placement)}; choose one of {', '.join((AUTO, *PLACEMENTS))}")
        return placement
    try:
        offsets = np.asarray(placement, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"placement must be a name or an array of offsets, got {_shown(placement)}") from None
    if offsets.ndim != 2 or offsets.shape[1:] != (2,):
        raise ValueError(f"placement offsets must have shape (count, 2), got {offsets.shape}")
    if not np.isfinite(offsets).all():
        raise ValueError("placement offsets must be finite numbers (NaN or inf found)")
    return offsets
