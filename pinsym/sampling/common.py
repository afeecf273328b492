"""What both samplers share (the pinwheel's, ``sampler``, and every other system's, ``systems``):
their argument checks, the uniform direction of a root, the exact-n rule's border choices, and
writing points. A check or a rule written here is written once for every system."""

from __future__ import annotations

import math
import os

import numpy as np

from ..atomic import atomic_path, check_output
from ..exact.text import shown as _shown
from ..limits import memory_budget
from .stream import make_stream



MAX_POINTS = 10**8



BYTES_PER_POINT = 64  # peak while sampling uniformly, about 50 bytes a point (16 for the result)



def uniform_direction(stream) -> tuple[float, float]:
    """A uniform direction (cos, sin): a uniform point of the unit disc by rejection, normalised
    (SAMPLER.md section 7, step 2; the other systems' root draws it the same way)."""
    while True:
        dx = 2.0 * stream.uniform() - 1.0
        dy = 2.0 * stream.uniform() - 1.0
        r2 = dx * dx + dy * dy
        if 0.0 < r2 < 1.0:
            r = math.sqrt(r2)
            return dx / r, dy / r



SORT_BELOW = 512  # values up to which a stable sort costs less than a partition and a lexsort



def _smallest(values, count, later_first, order=None):
    """Positions of the ``count`` smallest ``values``; equal values ordered by position (or by
    ``order(positions)``, integer keys, when the array is not laid out in the order that breaks
    ties), the later first if ``later_first``: a total order, so every implementation picks the
    same ones. A short array is sorted stably (reversed, for ``later_first``), a long one partitioned
    first; the positions are the same."""
    if order is None and len(values) <= SORT_BELOW:
        rank = np.argsort(values[::-1] if later_first else values, kind="stable")[:count]
        return len(values) - 1 - rank if later_first else rank
    threshold = np.partition(values, count - 1)[count - 1]
    cand = np.flatnonzero(values <= threshold)
    key = cand if order is None else order(cand)
    rank = np.lexsort((-key if later_first else key, values[cand]))
    return cand[rank[:count]]



def _reflect(v, lo, hi):
    """``v`` reflected into ``[lo, hi)`` across the nearer violated edge."""
    v = np.where(v < lo, 2 * lo - v, v)
    v = np.where(v >= hi, np.nextafter(2 * hi - v, lo), v)
    return np.clip(v, lo, np.nextafter(hi, lo))



def _check_window(window):
    if window is None:
        return (0.0, 0.0, 1.0, 1.0)
    try:
        x0, y0, x1, y1 = (float(v) for v in window)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"window must be four numbers X0 Y0 X1 Y1, got {_shown(window)}") from None
    if not (0 <= x0 < x1 <= 1 and 0 <= y0 < y1 <= 1):
        raise ValueError(f"window {_shown(window)} is not a non-empty rectangle inside the unit square")
    return (x0, y0, x1, y1)



#: tiles cut by a window's border, per leaf side of its perimeter (both sides, elongated tiles):
#: measured below 3 for every shipped system; only thin windows make it matter
BORDER_TILES_PER_SIDE = 4.0



def check_border(n: int, window, budget=None) -> None:
    """Refuse (ValueError, one line) a window so thin for ``n`` points that the tiles its border cuts
    would not fit: a realisation visits every leaf meeting the window's box, about ``n`` plus
    ``BORDER_TILES_PER_SIDE`` for each leaf side of the perimeter, and a window 1e-16 wide has
    billions of them at 100 points. ``budget``: ``memory_budget()``, when the caller has it."""
    x0, y0, x1, y1 = window
    side = math.sqrt(((x1 - x0) * (y1 - y0)) / n)
    if side == 0:  # the area per point underflows in doubles: no leaf could be formed (SAMPLER.md section 2)
        raise ValueError(f"a {x1 - x0:.3g} x {y1 - y0:.3g} window at {n:,} points has an area per point below the"
                         f" smallest double: too small to sample (widen it)")
    visited = n + BORDER_TILES_PER_SIDE * 2 * ((x1 - x0) + (y1 - y0)) / side
    if visited > 2 * MAX_POINTS or visited * BYTES_PER_POINT > (memory_budget() if budget is None else budget):
        raise ValueError(f"a {x1 - x0:.3g} x {y1 - y0:.3g} window at {n:,} points would cut about {visited:.2g}"
                         f" tiles at its border: too thin for this many points (widen it or ask for more points)")



def _check_n(n) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        if isinstance(n, float) and n.is_integer():
            n = int(n)
        else:
            raise ValueError(f"number of points must be an integer, got {_shown(n)}")
    if n < 1:
        raise ValueError(f"number of points must be at least 1, got {n}")
    if n > MAX_POINTS:
        raise ValueError(f"number of points {n} exceeds the limit of {MAX_POINTS}")
    return int(n)



def _check_seed(seed):
    """The random stream for ``seed`` (``make_stream``): an integer in [0, 2**64), None, a stream, or
    what ``numpy.random.default_rng`` takes; anything else a TypeError/ValueError naming ``seed``."""
    what = f"seed must be None, an integer in [0, 2**64) or a numpy seed, got {_shown(seed)}"
    if isinstance(seed, bool):
        raise TypeError(what)
    if isinstance(seed, (int, np.integer)) and not 0 <= seed < 2**64:
        raise ValueError(what)
    try:
        return make_stream(seed)
    except TypeError:
        raise TypeError(what) from None
    except ValueError:
        raise ValueError(what) from None



UNIT_WINDOW = (0.0, 0.0, 1.0, 1.0)



def _check_flag(value, name):
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {_shown(value)}")



def write_points(points: np.ndarray, path) -> None:
    """Write points by extension: ``.txt`` (one ``x y`` per line), ``.csv`` (``x,y``) or ``.npy``.
    The file appears whole or not at all (``pinsym.atomic``); missing parent directories are made.

    ``points`` must be an ``(m, 2)`` array of real numbers (TypeError/ValueError naming it otherwise).
    """
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"path must be a file name, got {_shown(path)}")
    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    if ext not in (".txt", ".csv", ".npy"):
        raise ValueError(f"output {_shown(path)} must end in .txt, .csv or .npy")
    array = np.asarray(points) if points is not None else None
    if array is None or array.dtype.kind not in "iuf":
        raise TypeError(f"points must be an (m, 2) array of numbers, got {_shown(points)}")
    if array.ndim != 2 or array.shape[1] != 2:
        raise ValueError(f"points must have shape (m, 2), got {array.shape}")
    check_output(path, what="output")
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        if ext == ".npy":
            np.save(fh, array, allow_pickle=False)
        else:
            np.savetxt(fh, array, fmt="%.17g", delimiter="," if ext == ".csv" else " ")
