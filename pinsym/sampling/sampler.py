"""A table-driven pinwheel point sampler: one point per tile, at its configuration's offset. This
module is its public face (``sample``, ``sample_intensity``, the CLI's ``sample_command``); the
table is read by ``tiling``, the root and descent are ``descent``'s, uniform sampling ``uniform``'s,
density sampling ``adaptive``'s, and the checks it shares with every other system ``common``'s.

>>> pts = sample(1000, seed=1, table=chirality_table(), placement="centroid")
>>> pts.shape, bool(((pts >= 0) & (pts < 1)).all())
((1000, 2), True)

How a realisation is drawn (and why the estimators are unbiased):

1. A rigid motion and a scale: a uniform angle, and tiles of area ``1/lambda`` where ``lambda`` is
   the intensity asked for.
2. The tile containing the window's centre: its configuration drawn by frequency, the centre
   uniform inside it. Parents are then drawn upwards, each from ``P(parent p, slot k | child c)``
   proportional to ``frequency(p) [children(p)[k] == c]``, until a supertile contains the window.
   This is exactly the tiling's translation-invariant (hull) measure seen from the window's centre,
   rotated uniformly; every tile is refined top-down only where the window (and density) need it.
3. A progressive rank per tile: the digits of its slots in its ancestors, finest digit first, with
   the children of each configuration ordered so that the first child's point is nearest to the
   parent's point and each next one is farthest from those before (``child_order``). The leaves
   sorted by rank are a progressive sequence: any prefix is balanced in every supertile (floor or
   ceiling of its share), so a uniform ``n`` between levels leaves no seams.

With a density (divided by its peak, so rho <= 1, and mapped onto the window), the intensity is
``I(x) = n rho(x) / integral(rho)``; the point of a tile at level h (area ``a_h = 5^h a_0``, with
``I a_0 = rho``) is considered iff ``I(x) a_h <= 1 < I(x) a_(h+1)`` (or at the coarsest level used),
each side evaluated as the same double product ``rho * dbl(5^l)``, so every value of rho has
exactly one level, and kept iff its rank is below ``I(x) a_h``. Ranks of a typical tile are uniform, so the kept points
have intensity exactly ``I``: ``sum g(x_i) / I(x_i)`` estimates ``integral(g)`` without bias, and the
expected count is ``n``. For uniform sampling the first ``n`` leaves in the window by rank are
returned (exactly ``n`` points), from leaves slightly denser than ``n`` per window area.
"""

from __future__ import annotations

import os
import time

import numpy as np

from . import density as _density
from ..atomic import check_output
from ..exact.text import shown as _shown
from ..limits import memory_budget
from .adaptive import _adaptive, _intensity
from .common import (BYTES_PER_POINT, MAX_POINTS, UNIT_WINDOW, _check_flag, _check_n, _check_seed, _check_window,
                     check_border, write_points)
from .descent import _Layout, _check_placement, _layout, child_order, patch
from .offsets import AUTO, PLACEMENTS, by_size
from .tiling import DEFAULT_TABLE, Tiling, _as_tiling, chirality_table, load_tiling, tiling_from_table
from .uniform import _uniform_exact

__all__ = [
    "DEFAULT_TABLE",
    "MAX_POINTS",
    "PLACEMENTS",
    "Tiling",
    "tiling_from_table",
    "chirality_table",
    "load_tiling",
    "child_order",
    "sample",
    "sample_intensity",
    "patch",
    "write_points",
    "sample_command",
]



def sample(n, *, density=None, window=None, placement="auto", seed=None, table=None,
           invert=False, weights=False):
    """Pinwheel sample points: exactly ``n`` for uniform sampling, ``n`` in expectation with a density.

    Parameters
    ----------
    n : int, 1 <= n <= 10**8
    density : None, callable ``f((m, 2)) -> (m,)``, 2-D array (row 0 on top), or image path
    window : (x0, y0, x1, y1) inside the unit square; default the unit square
    placement : "auto" (``optimized`` below 65,536 points, ``large-n`` from there), "optimized",
        "large-n", "centroid", "fixed-point", "vertex", or an array of offsets (count, 2)
    seed : an integer in [0, 2**64) (the SplitMix64 stream of ``tables/SAMPLER.md``, reproducible in
        any language), None (a fresh seed), or a ``numpy.random.Generator`` (numpy's draws instead)
    table : a parsed table dict, a ``Tiling``, a path, or None for the table shipped with pinsym
    invert : darker is denser: ``1 - v`` for images and arrays alike (values in [0, 1])
    weights : also return each point's quadrature weight, ``1 / I(x)`` with ``I`` the sampling
        intensity (``window area / n`` for uniform points), so that ``sum(weights * f(points))``
        estimates the integral of f over the window (unbiased for a density; for uniform points
        ``pinsym.integrate`` is the better rule). The weights sum to the window's area in expectation
        (exactly, for uniform points).

    Returns
    -------
    (m, 2) float array, or ``(points, weights)`` with ``weights`` an (m,) array. Uniform points come
    in progressive order (every prefix is evenly spread).

    Raises
    ------
    ValueError : bad n, window, placement, density or table (one-line message).

    >>> sample(5, seed=0, table=chirality_table(), placement="vertex").shape
    (5, 2)
    """
    n = _check_n(n)
    window = None if window is None else _check_window(window)
    placement = _check_placement(by_size(n) if isinstance(placement, str) and placement == AUTO else placement)
    stream = _check_seed(seed)
    _check_flag(invert, "invert")
    _check_flag(weights, "weights")
    budget = memory_budget()  # two system calls: asked once
    if n * BYTES_PER_POINT > budget:
        raise ValueError(f"{n:,} points need about {n * BYTES_PER_POINT / 2**30:,.1f} GiB while sampling,"
                         f" more than the {budget / 2**30:,.1f} GiB of memory here")
    check_border(n, window or UNIT_WINDOW, budget)
    dens = _density.as_density(density, window=window, invert_values=invert)
    tiling = _as_tiling(table)
    layout = _layout(tiling, placement)
    points = _draw(layout, dens, n, window or UNIT_WINDOW, stream)
    if not weights:
        return points
    if dens is None:
        x0, y0, x1, y1 = window or UNIT_WINDOW
        return points, np.full(len(points), ((x1 - x0) * (y1 - y0)) / n)
    return points, 1.0 / _intensity(dens, points, n)


def _draw(layout: _Layout, dens, n: int, window, stream, root_trace=None) -> np.ndarray:
    """``sample`` after its checks: the realisation ``stream`` gives (SAMPLER.md); under a density,
    in the density's window."""
    if dens is None:
        return _uniform_exact(layout, n, window, stream, root_trace)
    return _adaptive(layout, dens, n, stream, root_trace)


def sample_intensity(points: np.ndarray, n, *, density=None, window=None, invert=False) -> np.ndarray:
    """The intensity ``I(x)`` the sampler used at ``points`` (``n`` per window for uniform), so that
    ``np.sum(g(x) / sample_intensity(x, n, ...))`` is an unbiased estimate of the integral of g
    over the window (for a grid, by default the window its aspect gives, ``density.aspect_box``)."""
    window = None if window is None else _check_window(window)
    dens = _density.as_density(density, window=window, invert_values=invert)
    points = np.asarray(points, dtype=float)
    if dens is None:
        x0, y0, x1, y1 = window or UNIT_WINDOW
        return np.full(len(points), n / ((x1 - x0) * (y1 - y0)))
    return _intensity(dens, points, n)


def sample_command(n, *, seed=None, density=None, window=None, placement="auto", output=None,
                   invert=False, table=None) -> dict:
    """What ``pinsym sample`` does: sample, write ``output`` (if given), and summarise.

    Returns ``{"points": m, "seconds": t, "rate": m/t, "output": path or None, "placement": ...,
    "message": "Generated m samples in t s"}``. Raises ``ValueError`` before writing anything.
    """
    if output is not None and os.path.splitext(os.fspath(output))[1].lower() not in (".txt", ".csv", ".npy"):
        raise ValueError(f"output {_shown(os.fspath(output))} must end in .txt, .csv or .npy")
    if output is not None:
        check_output(output, inputs=[density] if isinstance(density, (str, os.PathLike)) else [], what="output")
    start = time.perf_counter()
    pts = sample(n, density=density, window=window, placement=placement, seed=seed, table=table,
                 invert=invert)
    seconds = time.perf_counter() - start
    if output is not None:
        write_points(pts, output)
    return {
        "points": int(len(pts)),
        "seconds": seconds,
        "rate": len(pts) / seconds if seconds > 0 else float("inf"),
        "output": None if output is None else os.fspath(output),
        "placement": by_size(len(pts)) if isinstance(placement, str) and placement == AUTO else placement,
        "message": f"Generated {len(pts)} samples in {seconds:.3f} s",
    }
