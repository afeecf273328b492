"""One point per tile at its configuration's offset, for any tiling system's table: the sampler
``tables/SAMPLER.md`` section 13 specifies, so that another language replays it.

The table (``tables/<system>/configurations.json``) gives each configuration's children and exact
frequency, and the description gives the child maps. A realisation: a tile drawn by frequency times
area, turned uniformly (a point of the unit disc by rejection, no trigonometry) and placed so the
window's centre lands uniformly in it, is lifted through random parents (a parent p of c chosen
with probability proportional to f_p, the hull measure) until it holds the window, then subdivided,
keeping the tiles whose box meets the window, down to tiles of mean area (window area)/n. Exactly
``n`` points are returned, all in the window, in path order: the count's spread comes from the
border, so the surplus nearest the border is dropped or points just outside are reflected in. A
glued half-tile (a Robinson triangle of Penrose P2/P3) is a tile of its own and gets its own point.
The same points come in progressive order on request (13.11). Under a density (13.10) the pinwheel's
model is refined through the system's own substitution: n points in expectation, of intensity
proportional to the density. Every random number comes from the SplitMix64 stream of
``pinsym.sampling.stream``; the checks, border rules and output are ``pinsym.sampling.common``'s,
shared with the pinwheel's sampler.

>>> pts = sample_system("chair", 1000, seed=1)
>>> pts.shape, bool(((pts >= 0) & (pts <= 1)).all())
((1000, 2), True)
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import time
from dataclasses import dataclass, replace
from fractions import Fraction
from functools import lru_cache
from pathlib import Path

import numpy as np

from pinsym.exact.cyclotomic import SUPPORTED, field
from pinsym.exact.text import shown
from pinsym.limits import memory_budget
from pinsym.reading import parse_json, read_file
from pinsym.sampling.offsets import AUTO, by_size
from pinsym.sampling import density as _density
from pinsym.sampling.adaptive import MAX_LEVELS, _bound, _intensity, density_levels
from pinsym.sampling.common import (MAX_POINTS, _check_flag, _check_n, _check_seed, _check_window, _reflect, _smallest,
                                    check_border, uniform_direction, write_points)
from pinsym.sampling.descent import MAX_HEIGHT
from pinsym.tables.systems import _parse_real

__all__ = ["SystemSampler", "SystemDoubles", "SYSTEM_PLACEMENTS", "PLACEMENTS_SCHEMA", "ORDERS", "element_double",
           "sample_system", "system_child_order", "system_offsets", "system_sampler", "unit_roots"]

BASE_BYTES = 120 * 2**20  # the interpreter, numpy and the table
BYTES_PER_POINT = 400  # peak of a realisation, measured (ru_maxrss) at 10^6 points: 250 bytes a point
MAX_REALISATIONS = 100  # realisations tried (continuing the stream) before n is called too small


@dataclass
class SystemSampler:
    """One system's table as floats: ``doubles`` what the sampler uses (SAMPLER.md section 13), the
    other arrays the placement optimiser's (``system_placements``), made as before the spec so that
    the shipped placements regenerate byte-identically."""

    name: str
    frequency: np.ndarray      # (count,)
    child_lin: list            # per configuration: (k, 2, 2) child linear maps in the parent frame
    child_off: list            # per configuration: (k, 2)
    offset: np.ndarray         # (count, 2) sample offsets in the prototile frame
    polygon: list              # per configuration: (m, 2) prototile corners
    area: np.ndarray           # (count,) prototile areas
    scale: float               # linear inflation factor
    parents: list              # per configuration: (parent ids, slots, cumulative probabilities)
    proto: np.ndarray          # (count,) prototile index of each configuration
    by_maps: list              # per class of configurations placing their children alike (a prototile's, unless
                               # rows list child_maps): (child linear maps, child offsets, children table (count, k))
    map_class: np.ndarray      # (count,) the class of each configuration in ``by_maps``
    digest: str | None = None  # sha256 of the table file (None for a description enumerated in memory)
    directory: str | None = None  # the table's directory, where its placements.json lives
    doubles: "SystemDoubles | None" = None


def _matrix(w: complex, reflect: bool) -> np.ndarray:
    m = np.array([[w.real, -w.imag], [w.imag, w.real]])
    return m @ np.diag([1.0, -1.0]) if reflect else m


def _from_table(table: dict) -> SystemSampler:
    desc = table["system"]
    F = field(desc["field"])
    protos = {p["name"]: p for p in desc["prototiles"]}
    rows = table["configurations"]
    count = len(rows)

    def c(text):
        return complex(F.to_complex(np.array([float(x) for x in F.parse_fractions(text)])))

    d = F.d

    def real(text):
        x, y = _parse_real(text, d, "frequency")
        return float(x) + float(y) * math.sqrt(d)

    freq = np.array([real(r["frequency"]) for r in rows])
    lin, off, polys, areas, offsets = [], [], [], [], []
    for r in rows:
        p = protos[r["prototile"]]
        kids = r.get("child_maps") or desc["substitution"][r["prototile"]]  # where its children are placed
        lin.append(np.array([_matrix(c(k["linear"]), k["reflect"]) for k in kids]))
        off.append(np.array([[c(k["offset"]).real, c(k["offset"]).imag] for k in kids]))
        pts = np.array([[c(x).real, c(x).imag] for _, x in p["points"]])
        polys.append(pts)
        x, y = pts[:, 0], pts[:, 1]
        areas.append(0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))
        o = c(r["offset"])
        offsets.append([o.real, o.imag])
    first = desc["substitution"][rows[0]["prototile"]][0]["linear"]
    scale = 1.0 / abs(c(first))
    lam = scale * scale
    parent_lists = [[] for _ in range(count)]
    for i, r in enumerate(rows):
        for k, ch in enumerate(r["children"]):
            parent_lists[ch].append((i, k, freq[i] / (lam * freq[ch])))
    parents = []
    for lst in parent_lists:
        ids = np.array([x[0] for x in lst]); slots = np.array([x[1] for x in lst])
        cum = np.cumsum([x[2] for x in lst])
        parents.append((ids, slots, cum / cum[-1]))
    names = [p["name"] for p in desc["prototiles"]]
    proto = np.array([names.index(r["prototile"]) for r in rows])
    placing = [(int(proto[i]), json.dumps(r.get("child_maps"))) for i, r in enumerate(rows)]
    classes = {k: m for m, k in enumerate(sorted(set(placing), key=lambda k: (k[0], placing.index(k))))}
    map_class = np.array([classes[k] for k in placing])  # prototile order, then first seen
    by_maps = []
    for m in range(len(classes)):
        rows_m = np.flatnonzero(map_class == m)
        k = len(rows[rows_m[0]]["children"])
        table_m = np.zeros((count, k), dtype=np.int64)
        table_m[rows_m] = np.array([rows[i]["children"] for i in rows_m]).reshape(len(rows_m), k)
        by_maps.append((lin[rows_m[0]], off[rows_m[0]], table_m))
    return SystemSampler(desc["name"], freq, lin, off, np.array(offsets), polys, np.array(areas),
                         scale, parents, proto, by_maps, map_class, doubles=_doubles(table))


SYSTEM_PLACEMENTS = ("centroid", "optimized", "large-n")  # the optimised ones: the table directory's placements.json
PLACEMENTS_SCHEMA = "pinsym.system-placements/1"


def system_offsets(s: SystemSampler, placement: str) -> np.ndarray:
    """The ``(count, 2)`` offsets of ``placement`` in each configuration's prototile frame: the
    table's own (exact centroids) for ``centroid``; for ``optimized`` and ``large-n`` those of ``placements.json``
    beside the table (``pinsym placements --tiling NAME``), which must have been computed for this
    very table (its sha256 is checked)."""
    if placement not in SYSTEM_PLACEMENTS:
        raise ValueError(f"placement {shown(placement)} is not available for {s.name}; choose one of"
                         f" {', '.join(SYSTEM_PLACEMENTS)}")
    if placement == "centroid":
        return s.doubles.centroid
    path = os.path.join(s.directory or ".", "placements.json")
    if s.directory is None:  # a description read in memory: it has no table directory to hold placements
        raise ValueError(f"no optimised placement for a description file ({s.name}): run pinsym enumerate --tiling"
                         " FILE, then pinsym placements --tiling DIR on the table it writes, or use centroid")
    if not os.path.isfile(path):
        raise ValueError(f"no optimised placement for {s.name}: run pinsym placements --tiling {s.name}")
    doc = parse_json(read_file(path), path)
    if not isinstance(doc, dict) or doc.get("schema") != PLACEMENTS_SCHEMA:
        raise ValueError(f"{path} is not a {PLACEMENTS_SCHEMA} file")
    if doc.get("table_digest") != s.digest:
        raise ValueError(f"{path} was computed for another table: run pinsym placements --tiling {s.name}")
    if placement not in doc.get("placements", {}):
        raise ValueError(f"{path} has no {placement} placement: run pinsym placements --tiling {s.name}"
                         + (" --large-n-iterations K" if placement == "large-n" else ""))
    try:
        offsets = np.array([[float(v) for v in p] for p in doc["placements"][placement]["offsets"]])
    except (KeyError, TypeError, ValueError):
        raise ValueError(f"{path} has no valid {placement} offsets") from None
    if offsets.shape != s.offset.shape or not np.isfinite(offsets).all():
        raise ValueError(f"{path}: {placement} offsets are not {len(s.offset)} finite pairs")
    return offsets


_SAMPLERS: dict = {}  # sha256 of a table file -> its SystemSampler: each table is read and checked once


@lru_cache(maxsize=4)
def _from_description(path: str, mtime: float) -> SystemSampler:
    """A user's description file: enumerate it in memory, then sample from that table."""
    from pinsym.tables.systems import build_system_table, enumerate_system
    from pinsym.tilings import load

    return _from_table(build_system_table(enumerate_system(load(path))))


def system_sampler(name_or_path) -> SystemSampler:
    """The sampler of a shipped system (``"penrose-p3"``), a table file or directory, or a user's
    description file (enumerated in memory first)."""
    from pinsym.tables.shipped import shipped_table_dir

    if not isinstance(name_or_path, (str, os.PathLike)):
        raise TypeError(f"a tiling is a name, a table path or a description file, got {shown(name_or_path)}")
    if not str(name_or_path).strip():
        raise ValueError("a tiling is a name, a table path or a description file, got an empty name")
    text = str(name_or_path)
    path = Path(text)
    from pinsym.tables.systems import is_system_table

    if path.is_file() and not is_system_table(path):
        return _from_description(str(path), path.stat().st_mtime)
    if not path.exists():
        path = Path(shipped_table_dir()) / text
        if not path.exists():
            raise ValueError(f"no table for tiling {text!r}: run pinsym enumerate --tiling {text}")
    if path.is_dir():
        path = path / "configurations.json"
    from pinsym.tables.directory import load_cached
    from pinsym.tables.reading import parse_json
    from pinsym.tables.systems import check_system_table

    def checked(data: bytes) -> SystemSampler:  # only a table that passes every check is sampled
        check_system_table(path, derive=False)  # pinsym check-table derives it afresh too
        s = _from_table(parse_json(data, str(path)))
        s.digest = hashlib.sha256(data).hexdigest()
        return s

    # one build per content, shared by byte-identical copies; each keeps its own directory
    return replace(load_cached(path, checked, _SAMPLERS, size=16), directory=str(path.parent))


def _in_polygon(poly, p) -> bool:
    """Whether ``p`` lies inside the (possibly non-convex) polygon, by the even-odd rule."""
    x, y = poly[:, 0], poly[:, 1]
    x2, y2 = np.roll(x, -1), np.roll(y, -1)
    crosses = (y > p[1]) != (y2 > p[1])
    with np.errstate(divide="ignore", invalid="ignore"):
        at = x + (p[1] - y) * (x2 - x) / (y2 - y)
    return bool(np.count_nonzero(crosses & (p[0] < at)) % 2)


# ---------------------------------------------------------------------------------------------
# The sampler of SAMPLER.md section 13: every double made by the operation the spec names.

_TERM = re.compile(r"([+-]?)([^+-]+)")
_POWER = re.compile(r"(?:(.+)\*)?z(?:\^(\d+))?")


@lru_cache(maxsize=None)
def unit_roots(n: int) -> tuple:
    """``(C, S)``, the doubles nearest ``cos(2 pi k / n)`` and ``sin(2 pi k / n)``, k = 0..n-1, from
    60-digit values (``math.cos(2 * math.pi * k / n)`` is not always the nearest: its argument is
    rounded), so exact zeros, halves and ones come out exact.

    >>> unit_roots(4)
    ((1.0, 0.0, -1.0, 0.0), (0.0, 1.0, 0.0, -1.0))
    """
    from sympy import cos, pi, sin

    return (tuple(float(cos(2 * pi * k / n).evalf(60)) for k in range(n)),
            tuple(float(sin(2 * pi * k / n).evalf(60)) for k in range(n)))


def element_double(text: str, n: int) -> tuple:
    """``(re, im)`` of an element of Q(z), z = exp(2 pi i / n), written as a table writes it
    (``"1/2+1/3*z^3"``): from 0, term by term in text order, ``re = re + q * C[k]``,
    ``im = im + q * S[k]``, q the double of the term's signed rational coefficient.

    >>> element_double("1/2*z-1", 4)
    (-1.0, 0.5)
    """
    C, S = unit_roots(n)
    re = im = 0.0
    for sign, term in _TERM.findall(text.replace(" ", "")):
        power = _POWER.fullmatch(term)
        coeff, k = (power.group(1) or "1", int(power.group(2) or 1)) if power else (term, 0)
        q = float(Fraction(coeff))
        if sign == "-":
            q = -q
        re = re + q * C[k % n]
        im = im + q * S[k % n]
    return re, im


@dataclass
class SystemDoubles:
    """The doubles and integers SAMPLER.md section 13 samples with, from one system table."""

    polygon: list       # per prototile: corners [(x, y), ...] in the description's order
    orient: list        # per prototile: +1.0 if its shoelace sum is positive, else -1.0
    area: list          # per prototile: |shoelace sum| / 2
    lin: list           # per set of slot maps (each prototile's, then configurations' own), per slot k: M_k
    off: list           # per set, per slot: o_k (o0, o1)
    inv_lin: list       # per set, per slot: N_k, the inverse of M_k
    inv_off: list       # per set, per slot: t_k = -(N_k o_k)
    slot_tile: list     # per set, per slot: the child's prototile index
    proto: np.ndarray   # per configuration: prototile index
    reflected: list     # per configuration: bool
    children: np.ndarray  # per prototile: (count, K) children ids (rows of other prototiles unused)
    frequency: list     # per configuration
    start: list         # cumulative frequency x area, in id order
    parents: list       # per configuration: (parent ids, slots, cumulative parent frequencies)
    mean_area: float
    centroid: np.ndarray  # (count, 2): the table's offsets
    maps: np.ndarray    # per configuration: the set of slot maps its children are placed by
    area_factor: float = 0.0  # the table's area_factor (13.2): the inflation squared
    rank_prev: np.ndarray | None = None   # per configuration p and slot k: P_(j-1) of (p, k) in its child's parents
    rank_total: np.ndarray | None = None  # and that child's P_last (13.10, ranks)


def _real(text: str, d: int) -> float:
    """A real number ``a+b*sqrtd`` of the table: ``dbl(a) + dbl(b) * sqrt(d)``."""
    a, b = _parse_real(text, d, "a real number")
    return float(a) + float(b) * math.sqrt(d)


def _doubles(table: dict) -> SystemDoubles:
    desc = table["system"]
    n = desc["field"]
    d = SUPPORTED[n]
    names = [p["name"] for p in desc["prototiles"]]
    rows = table["configurations"]
    polygon, orient, area, lin, off, inv_lin, inv_off, slot_tile = ([] for _ in range(8))

    def add_maps(kids):  # one set of slot maps (13.3): M_k, o_k and their inverses N_k, t_k
        L, O, N, T = [], [], [], []
        for kid in kids:
            wr, wi = element_double(kid["linear"], n)
            (m00, m01), (m10, m11) = m = ((wr, wi), (wi, -wr)) if kid["reflect"] else ((wr, -wi), (wi, wr))
            o0, o1 = element_double(kid["offset"], n)
            det = m00 * m11 - m01 * m10
            n00, n01, n10, n11 = m11 / det, -m01 / det, -m10 / det, m00 / det
            L.append(m)
            O.append((o0, o1))
            N.append(((n00, n01), (n10, n11)))
            T.append((-(n00 * o0 + n01 * o1), -(n10 * o0 + n11 * o1)))
        lin.append(L), off.append(O), inv_lin.append(N), inv_off.append(T)

    for p in desc["prototiles"]:
        pts = [element_double(x, n) for _, x in p["points"]]
        s = 0.0
        for j, (xa, ya) in enumerate(pts):
            xb, yb = pts[(j + 1) % len(pts)]
            s = s + (xa * yb - xb * ya)
        polygon.append(pts)
        orient.append(1.0 if s > 0 else -1.0)
        area.append(abs(s) / 2.0)
        add_maps(desc["substitution"][p["name"]])
        slot_tile.append([names.index(kid["tile"]) for kid in desc["substitution"][p["name"]]])
    count = len(rows)
    proto = np.array([names.index(r["prototile"]) for r in rows])
    # the slot maps each configuration's children are placed by: its prototile's, or its own child_maps
    maps = proto.copy()
    for c, r in enumerate(rows):
        if "child_maps" in r and r["child_maps"] != desc["substitution"][names[proto[c]]]:
            maps[c] = len(lin)
            add_maps(r["child_maps"])
            slot_tile.append(slot_tile[proto[c]])
    children = []
    for m in range(len(lin)):
        tab = np.zeros((count, len(lin[m])), dtype=np.int64)
        for c in np.flatnonzero(maps == m):
            tab[c] = rows[c]["children"]
        children.append(tab)
    frequency = [_real(r["frequency"], d) for r in rows]
    start, total, fsum = [], 0.0, 0.0
    for c in range(count):
        total = total + frequency[c] * area[proto[c]]
        fsum = fsum + frequency[c]
        start.append(total)
    parent_lists = [[] for _ in range(count)]
    for p, r in enumerate(rows):
        for k, c in enumerate(r["children"]):
            parent_lists[c].append((p, k))
    parents = []
    for c, lst in enumerate(parent_lists):
        if not lst:
            raise ValueError(f"{desc['name']}: configuration {c} is no tile's child: the table cannot be sampled")
        cum, acc = [], 0.0
        for p, _ in lst:
            acc = acc + frequency[p]
            cum.append(acc)
        parents.append(([p for p, _ in lst], [k for _, k in lst], cum))
    centroid = np.array([element_double(r["offset"], n) for r in rows])
    width = max(len(r["children"]) for r in rows)
    rank_prev, rank_total = np.zeros((count, width)), np.ones((count, width))
    for c, (ids, slots, cum) in enumerate(parents):
        for j, (p, k) in enumerate(zip(ids, slots)):
            rank_prev[p, k] = cum[j - 1] if j else 0.0
            rank_total[p, k] = cum[-1]
    return SystemDoubles(polygon, orient, area, lin, off, inv_lin, inv_off, slot_tile, proto,
                         [bool(r["reflected"]) for r in rows], children, frequency, start, parents,
                         total / fsum, centroid, maps, _real(table["area_factor"], d), rank_prev, rank_total)


def _pick(cumulative, z) -> int:
    """The least index whose cumulative weight exceeds ``z`` (the last if none does)."""
    return next((i for i, w in enumerate(cumulative) if w > z), len(cumulative) - 1)


def _apply(F, x, y):
    a, b, c, d, e, f = F
    return (a * x + b * y) + e, (c * x + d * y) + f


def _contains(D: SystemDoubles, q: int, F, window) -> bool:
    """Whether the tile F of prototile q holds the window's corners strictly inside every edge's
    half-plane, by a margin of 1e-9 of |det F|: inside the tile if it is convex, inside its kernel
    (a convex part, so the whole window is inside) if not."""
    a, b, c, d = F[:4]
    det = a * d - b * c
    g = D.orient[q] * (1.0 if det > 0 else -1.0)
    margin = 1e-9 * abs(det)
    V = [_apply(F, px, py) for px, py in D.polygon[q]]
    x0, y0, x1, y1 = window
    for wx, wy in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)):
        for j, (px, py) in enumerate(V):
            qx, qy = V[(j + 1) % len(V)]
            if not g * ((qx - px) * (wy - py) - (qy - py) * (wx - px)) > margin:
                return False
    return True


def _draw_root(D: SystemDoubles, stream, sigma: float, window, trace=None, min_height: int = 0):
    """The supertile containing the window, at least ``min_height`` levels up (SAMPLER.md 13.5;
    13.10 under a density): ``(F, cfg, height)``."""
    x0, y0, x1, y1 = window
    cfg = _pick(D.start, stream.uniform() * D.start[-1])
    co, si = uniform_direction(stream)
    q = int(D.proto[cfg])
    poly = np.array(D.polygon[q])
    lx, ly = poly.min(axis=0).tolist()
    hx, hy = poly.max(axis=0).tolist()
    while True:  # the window centre's place in the start tile: uniform, by rejection in its box
        ux = lx + stream.uniform() * (hx - lx)
        uy = ly + stream.uniform() * (hy - ly)
        if _in_polygon(poly, (ux, uy)):
            break
    if D.reflected[cfg]:  # the rotation after the reflection y -> -y
        a, b, c, d = sigma * co, sigma * si, sigma * si, -(sigma * co)
    else:
        a, b, c, d = sigma * co, -(sigma * si), sigma * si, sigma * co
    cx, cy = (x0 + x1) / 2.0, (y0 + y1) / 2.0
    F = (a, b, c, d, cx - (a * ux + b * uy), cy - (c * ux + d * uy))
    if trace is not None:
        trace.update(start_cfg=cfg, direction=[co, si], point=[ux, uy], start_map=list(F), slots=[])
    height = 0
    while height < min_height or not _contains(D, q, F, window):
        if height >= MAX_HEIGHT:
            raise ValueError(f"no supertile within {MAX_HEIGHT} levels contains the window")
        ids, slots, cum = D.parents[cfg]
        j = _pick(cum, stream.uniform() * cum[-1])
        cfg, k = ids[j], slots[j]
        q, m = int(D.proto[cfg]), int(D.maps[cfg])
        (n00, n01), (n10, n11) = D.inv_lin[m][k]
        t0, t1 = D.inv_off[m][k]
        a, b, c, d, e, f = F
        F = (a * n00 + b * n10, a * n01 + b * n11, c * n00 + d * n10, c * n01 + d * n11,
             e + (a * t0 + b * t1), f + (c * t0 + d * t1))
        height += 1
        if trace is not None:
            trace["slots"].append(k)
    if trace is not None:
        trace.update(height=height, root_cfg=cfg, root_map=list(F))
    return F, cfg, height


def _subdivide(D: SystemDoubles, tiles, window, with_parents=False):
    """The children of ``tiles`` (columns a..f, cfg) whose box meets the window, in path order:
    by parent, then slot; ``with_parents`` adds each child's parent (its index in ``tiles``) and slot."""
    a, b, c, d, e, f, cfg = tiles
    x0, y0, x1, y1 = window
    parts = []
    for q, slots in enumerate(D.lin):
        sel = np.flatnonzero(D.maps[cfg] == q)
        if len(sel) == 0:
            continue
        pa, pb, pc, pd, pe, pf = a[sel], b[sel], c[sel], d[sel], e[sel], f[sel]
        for k, ((m00, m01), (m10, m11)) in enumerate(slots):
            o0, o1 = D.off[q][k]
            child = (pa * m00 + pb * m10, pa * m01 + pb * m11, pc * m00 + pd * m10, pc * m01 + pd * m11,
                     (pa * o0 + pb * o1) + pe, (pc * o0 + pd * o1) + pf)
            xs, ys = zip(*(_apply(child, px, py) for px, py in D.polygon[D.slot_tile[q][k]]))
            meets = ((np.max(xs, axis=0) >= x0) & (np.min(xs, axis=0) <= x1)
                     & (np.max(ys, axis=0) >= y0) & (np.min(ys, axis=0) <= y1))
            keep = np.flatnonzero(meets)
            parts.append((sel[keep], np.full(len(keep), k), *(v[keep] for v in child),
                          D.children[q][cfg[sel[keep]], k]))
    if not parts:  # boxes met the window, but none of their children's do
        parts = [(np.empty(0, dtype=np.int64),) * 2 + tuple(np.empty(0) for _ in range(6)) + (np.empty(0, dtype=np.int64),)]
    parent, slot, *columns = (np.concatenate(col) for col in zip(*parts))
    order = np.lexsort((slot, parent))
    if with_parents:
        return tuple(v[order] for v in columns), parent[order], slot[order]
    return tuple(v[order] for v in columns)


def system_child_order(D: SystemDoubles, offsets) -> list:
    """``digit[c][k]``: the place of slot k in configuration c's progressive order (SAMPLER.md 13.11),
    the pinwheel's rule (section 4) on c's own slot maps: first the child whose point is nearest c's
    point, then greedily the child farthest from those chosen, ties to the lower slot; exact, on the
    doubles of the maps and offsets taken as rationals."""
    exact = [(Fraction(float(x)), Fraction(float(y))) for x, y in np.asarray(offsets, dtype=float)]

    def d2(p, q):
        return (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2

    digits = []
    for c in range(len(D.proto)):
        m = int(D.maps[c])
        q = []
        for k, ((m00, m01), (m10, m11)) in enumerate(D.lin[m]):
            x, y = exact[int(D.children[m][c, k])]
            o0, o1 = D.off[m][k]
            q.append((Fraction(m00) * x + Fraction(m01) * y + Fraction(o0), Fraction(m10) * x + Fraction(m11) * y + Fraction(o1)))
        near = [d2(p, exact[c]) for p in q]
        order = [near.index(min(near))]
        while len(order) < len(q):
            rest = [k for k in range(len(q)) if k not in order]
            gap = [min(d2(q[k], q[j]) for j in order) for k in rest]
            order.append(rest[gap.index(max(gap))])
        digit = [0] * len(q)
        for place, k in enumerate(order):
            digit[k] = place
        digits.append(digit)
    return digits


def _fractions(digits) -> np.ndarray:
    """``digit[c][k] / K_c`` as doubles, (count, widest K): distinct rationals of small denominators
    are distinct doubles in the same order, so sorting by them is sorting by the exact fractions."""
    out = np.zeros((len(digits), max(len(d) for d in digits)))
    for c, d in enumerate(digits):
        out[c, :len(d)] = np.array(d) / len(d)
    return out


def _realisation(D: SystemDoubles, offsets, n: int, window, stream, trace=None, areas=False, digits=None):
    """Exactly ``n`` points of one realisation in the window, in leaf order (SAMPLER.md 13.6-13.7),
    or None if too few leaves lie near the window; with ``areas``, also each point's tile area. With
    ``digits`` (``system_child_order``), the same points in progressive order (13.11)."""
    x0, y0, x1, y1 = window
    sigma = math.sqrt((((x1 - x0) * (y1 - y0)) / n) / D.mean_area)
    F, cfg, height = _draw_root(D, stream, sigma, window, trace)
    tiles = (*(np.array([v]) for v in F), np.array([cfg]))
    place = np.zeros(1, dtype=np.int64)  # each tile's place in its level's progressive order
    fractions = None if digits is None else _fractions(digits)
    for _ in range(height):
        if fractions is None:
            tiles = _subdivide(D, tiles, window)
            continue
        parent_cfg = tiles[6]
        tiles, parent, slot = _subdivide(D, tiles, window, with_parents=True)
        order = np.lexsort((place[parent], fractions[parent_cfg[parent], slot]))
        place = np.empty(len(order), dtype=np.int64)
        place[order] = np.arange(len(order))
    a, b, c, d, e, f, C = tiles
    ox, oy = offsets[C, 0], offsets[C, 1]
    x, y = (a * ox + b * oy) + e, (c * ox + d * oy) + f
    inside = (x >= x0) & (x < x1) & (y >= y0) & (y < y1)
    surplus = int(np.count_nonzero(inside)) - n
    if surplus > 0:  # drop the leaves nearest the border; ties: the later in leaf order first
        idx = np.flatnonzero(inside)
        px, py = x[idx], y[idx]
        depth = np.minimum(np.minimum(px - x0, x1 - px), np.minimum(py - y0, y1 - py))
        inside[idx[_smallest(depth, surplus, later_first=True)]] = False
    elif surplus < 0:  # reflect in the leaves nearest outside; ties: the earlier in leaf order first
        idx = np.flatnonzero(~inside)
        if len(idx) < -surplus:
            return None
        px, py = x[idx], y[idx]
        gap = np.maximum(np.maximum(x0 - px, px - x1), np.maximum(y0 - py, py - y1))
        add = idx[_smallest(gap, -surplus, later_first=False)]
        x[add], y[add] = _reflect(x[add], x0, x1), _reflect(y[add], y0, y1)
        inside[add] = True
    keep = np.flatnonzero(inside)
    if fractions is not None:
        keep = keep[np.argsort(place[keep], kind="stable")]
    points = np.column_stack([x[keep], y[keep]])
    if not areas:
        return points
    proto_area = np.asarray(D.area)[D.proto[C[keep]]]
    return points, np.abs(a[keep] * d[keep] - b[keep] * c[keep]) * proto_area


def _powers(area_factor: float, levels: int) -> list:
    """``P(0) = 1``, ``P(l + 1) = P(l) * area_factor`` in doubles (13.10): the mean tile area at level
    l over the leaves'."""
    out = [1.0]
    for _ in range(levels):
        out.append(out[-1] * area_factor)
    return out


def _contained(D: SystemDoubles, offsets) -> bool:
    """Whether every configuration's offset lies in its closed prototile (to 1e-12 of its size), so
    every descendant's point lies in its ancestor's box: only then may density bounds over a tile's
    box skip its subtree."""
    for c, (ox, oy) in enumerate(np.asarray(offsets, dtype=float)):
        poly = np.array(D.polygon[D.proto[c]])
        size = float(np.ptp(poly, axis=0).max())
        if _in_polygon(poly, (ox, oy)):
            continue
        a, b = poly, np.roll(poly, -1, axis=0)
        t = np.clip(np.einsum("ij,ij->i", (ox, oy) - a, b - a) / np.einsum("ij,ij->i", b - a, b - a), 0, 1)
        if np.hypot(*((a + t[:, None] * (b - a)) - (ox, oy)).T).min() > 1e-12 * size:
            return False
    return True


def _density_realisation(D: SystemDoubles, offsets, dens, n: int, stream, trace=None) -> np.ndarray:
    """Points of intensity ``n rho / (mean * area)`` in the density's window (SAMPLER.md 13.10), level
    by level from the coarsest, each level in path order. A tile's rank is uniform on [0, 1) given its
    configuration (the parent pairs' cumulative weights split [0, 1) as the hull measure does), so a
    tile at level l kept iff its rank is below ``rho P(l)`` makes the kept points' intensity exact."""
    P = _powers(D.area_factor, MAX_LEVELS + 1)
    window, leaf, coarsest = density_levels(dens, n, P.__getitem__, f"{D.area_factor:.6g}")
    x0, y0, x1, y1 = window
    F, cfg, height = _draw_root(D, stream, math.sqrt(leaf / D.mean_area), window, trace, min_height=coarsest)
    rank0 = stream.uniform()
    if trace is not None:
        trace["root_rank"] = rank0
    skip = _contained(D, offsets)
    tiles = (*(np.array([v]) for v in F), np.array([cfg]))
    rank = np.array([rank0])
    out_x, out_y = [], []
    for h in range(height, -1, -1):
        a, b, c, d, e, f, C = tiles
        if h <= coarsest:
            ox, oy = offsets[C, 0], offsets[C, 1]
            x, y = (a * ox + b * oy) + e, (c * ox + d * oy) + f
            rho = np.minimum(dens.values(x, y), 1.0)
            v = rho * P[h]
            sel = ((x >= x0) & (x < x1) & (y >= y0) & (y < y1) & (v <= 1.0)
                   & ((rho * P[h + 1] > 1.0) | (h == coarsest)) & (rank < v))
            out_x.append(x[sel])
            out_y.append(y[sel])
        if h == 0:
            break
        if h <= coarsest and skip:  # below, points need rho P(h) > 1: none where the box's bound says not
            lx, ly, hx, hy = _boxes(D, tiles)
            g = 1e-9 * np.maximum(hx - lx, hy - ly)
            box = (lx - g, ly - g, hx + g, hy + g)
            keep = np.flatnonzero(_bound(dens, box, np.ones(len(C), dtype=bool)) * P[h] > 1.0 - 1e-9)
            tiles, rank = tuple(v[keep] for v in tiles), rank[keep]
        if len(rank) == 0:
            break
        parent_cfg = tiles[6]
        tiles, parent, slot = _subdivide(D, tiles, window, with_parents=True)
        rank = _child_ranks(D, parent_cfg[parent], slot, rank[parent])
    return np.column_stack([np.concatenate(out_x), np.concatenate(out_y)])


def _child_ranks(D: SystemDoubles, parent_cfg, slot, parent_rank):
    """The ranks of the children at ``slot`` of tiles of configuration ``parent_cfg`` with ranks
    ``parent_rank`` (13.10, step 3): ``(P_(j-1) + f[p] r) / P_last`` over the child's parent pairs."""
    return (D.rank_prev[parent_cfg, slot] + np.asarray(D.frequency)[parent_cfg] * parent_rank) / D.rank_total[parent_cfg, slot]


def _boxes(D: SystemDoubles, tiles):
    """Each tile's box: the least and greatest x and y of its prototile's corners."""
    a, b, c, d, e, f, C = tiles
    lx, ly = np.full(len(C), np.inf), np.full(len(C), np.inf)
    hx, hy = np.full(len(C), -np.inf), np.full(len(C), -np.inf)
    for q, poly in enumerate(D.polygon):
        sel = np.flatnonzero(D.proto[C] == q)
        xs, ys = zip(*((a[sel] * px + b[sel] * py + e[sel], c[sel] * px + d[sel] * py + f[sel]) for px, py in poly))
        lx[sel], hx[sel] = np.min(xs, axis=0), np.max(xs, axis=0)
        ly[sel], hy[sel] = np.min(ys, axis=0), np.max(ys, axis=0)
    return lx, ly, hx, hy


def sample_system(name, n: int, seed=None, window=None, placement="auto", root_trace=None,
                  weights: bool = False, density=None, invert: bool = False, order: str = "path") -> np.ndarray:
    """Points in ``window`` (X0, Y0, X1, Y1 inside the unit square; default the square) from the
    tiling system ``name`` (a shipped table name, a table file or directory, or a description file),
    one per tile at its configuration's ``placement`` offset (``centroid``, or ``optimized`` or
    ``large-n`` from the table directory's ``placements.json``; ``auto``, the default, is the
    pinwheel's rule where the directory has a ``placements.json``, else ``centroid``). An integer seed
    draws from SplitMix64 and ``tables/SAMPLER.md`` section 13 makes the result reproducible in any
    language; a numpy Generator (or a list of integers, numpy's seed) draws the same way from numpy.
    ``root_trace`` (a dict) receives the first root's intermediate values, for the vectors.

    Uniform (no ``density``): exactly ``n`` points, an ``(n, 2)`` float array, every point in the
    half-open box ``[X0, X1) x [Y0, Y1)``, in leaf order. ``weights=True`` also returns quadrature
    weights: each point's tile area, so ``sum(w * f(points))`` estimates the integral of f over the
    window (the weights sum to its area up to the tiles the border cuts; rescaling them to sum to it
    exactly would add that border noise everywhere). Where the prototiles differ in area (Penrose
    P2's half-kites and half-darts) this is the rule to use: the plain mean lets the points' density
    follow clusters of large or small tiles (``benchmarks/area_weights.py``: 73x lower RMSE on P2 at
    4,096 points). Tiles cut by the window's border still count whole, so a function that does not
    vanish there keeps a border error. ``order="progressive"`` returns the same points in progressive
    order (SAMPLER.md 13.11: the pinwheel's, each child's digit over its parent's child count), so
    that every prefix is spread over the window as the whole is, to a point or so per tile.

    With ``density`` (a callable ``f((m, 2)) -> (m,)``, a 2-D array with row 0 on top, or an image
    path; ``invert`` makes darker denser, as ``pinsym.sample``): ``n`` points in expectation, of
    intensity ``I(x) = n rho(x) / integral(rho)`` in the density's window (a grid spans the window,
    by default the box of its aspect), drawn as the pinwheel draws them with the system's area factor
    for 5 (SAMPLER.md 13.10); ``weights=True`` returns ``1 / I(x)``, the importance-sampling weights
    (``sum(w * g(points))`` is unbiased for the integral of g).

    Raises ValueError for an ``n`` that is no integer in 1..10**8, one whose subdivision would not fit in memory, a
    window that is no box inside the unit square, an unknown placement or system, an integer seed
    outside [0, 2**64), a bad density; TypeError for a seed that is no integer, Generator or numpy seed.

    >>> points, w = sample_system("penrose-p2", 1000, seed=1, weights=True)
    >>> points.shape, round(float(w.sum()), 2)
    ((1000, 2), 1.0)
    """
    n = _check_n(n)  # the pinwheel's check: an integer (or a whole float), 1 <= n <= MAX_POINTS
    need = BASE_BYTES + n * BYTES_PER_POINT
    if need > memory_budget():
        raise ValueError(f"n = {n:,} points would need about {need / 2**30:.1f} GiB (limit {MAX_POINTS:,} points,"
                         f" {memory_budget() / 2**30:.1f} GiB of memory here)")
    _check_flag(weights, "weights")
    _check_flag(invert, "invert")
    stream = _check_seed(seed)
    given = window
    window = _check_window(window)
    check_border(int(n), window)
    if order not in ORDERS:
        raise ValueError(f"order must be one of {', '.join(ORDERS)}, got {shown(order)}")
    dens = _density.as_density(density, window=None if given is None else window, invert_values=invert)
    if dens is not None and order != "path":
        raise ValueError("a density sample comes in path order, level by level (its count is random, so no"
                         " prefix is promised): order='progressive' is for uniform sampling")
    s = system_sampler(name)
    offsets = system_offsets(s, resolve_placement(s, placement, int(n)))
    digits = None if order == "path" else _digits(s, offsets)
    if dens is not None:
        points = _density_realisation(s.doubles, offsets, dens, int(n), stream, root_trace)
        return (points, 1.0 / _intensity(dens, points, int(n))) if weights else points
    for attempt in range(MAX_REALISATIONS):
        out = _realisation(s.doubles, offsets, int(n), window, stream, root_trace if attempt == 0 else None,
                           areas=bool(weights), digits=digits)
        if out is None:
            continue
        return out
    raise ValueError(f"n = {n} is too small for a realisation of {s.name}")


ORDERS = ("path", "progressive")
_DIGITS: dict = {}  # (table digest or name, offsets' bytes) -> system_child_order


def _digits(s: SystemSampler, offsets) -> list:
    """``system_child_order`` of a table and placement, computed once per process."""
    key = (s.digest or s.name, np.asarray(offsets, dtype=float).tobytes())
    if key not in _DIGITS:
        if len(_DIGITS) >= 16:
            _DIGITS.clear()
        _DIGITS[key] = system_child_order(s.doubles, offsets)
    return _DIGITS[key]


def resolve_placement(s: SystemSampler, placement, n: int):
    """``auto`` at ``n`` points: the pinwheel's rule (:func:`pinsym.sampling.offsets.by_size`) where the
    table's directory has a ``placements.json``, ``centroid`` where it has none; any other value as given."""
    if not (isinstance(placement, str) and placement == AUTO):
        return placement
    has = s.directory is not None and os.path.isfile(os.path.join(s.directory, "placements.json"))
    return by_size(n) if has else "centroid"


def sample_system_command(name, n: int, seed=None, output=None, window=None, placement="auto", density=None,
                          invert=False, order="path") -> dict:
    """The CLI's ``sample --tiling``: points, a one-line message, optional output file."""
    t0 = time.perf_counter()
    pts = sample_system(name, n, seed=seed, window=window, placement=placement, density=density, invert=invert,
                        order=order)
    seconds = time.perf_counter() - t0
    if output:
        write_points(pts, output)
    x0, y0, x1, y1 = _check_window(window)
    where = "" if window is None else f" in [{x0:g}, {x1:g}) x [{y0:g}, {y1:g})"
    s = system_sampler(name)  # cached: the one sample_system read
    what = (", density" if density is not None else "") + (", progressive order" if order == "progressive" else "")
    return {"points": pts, "rate": len(pts) / max(seconds, 1e-9), "output": output,
            "message": f"Generated {len(pts):,} samples of {s.name} ({resolve_placement(s, placement, n)}{what}){where}"
                       f" in {seconds:.2f} s"}


__all__ += ["sample_system_command"]
