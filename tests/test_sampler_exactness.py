"""Floats where they are safe (issue 5, item 4): the sampler composes the table's child maps in float64;
here the same chains are composed exactly, with Fractions read from ``tables/pinwheel/configurations.json``
(its exact ``child_maps`` strings), and compared with the sampler's float points.

For each traced point (``uniform._trace_uniform``: the root the sampler drew, in floats, taken
exactly, and the child slots down to the point's tile) the exact point is
``root o G[k1] o ... o G[kd]`` applied to the configuration's offset, converted to float last.
Deviations are measured relative to the leaf tile's short leg, and in ulps of the larger coordinate.

What floats cost is ``eps`` times the size of the root supertile over the leaf (the chain is composed
upwards from the window's centre, then down): at the sampler's own heights (8 to about 14 levels) far
below an ulp of the tile; at depth 30 below the unit square the coordinates themselves resolve only
about 2e-6 of a leg (an ulp of 0.9 is 1.1e-16, a leg 3.3e-11), and a forced 30-level chain above
unit-scale tiles costs about as much. ``docs/sampler_performance.md`` has the measured figures.
"""

import json
import math
import os
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from pinsym.sampling import common, descent, sampler, tiling, uniform
from pinsym.sampling.offsets import exact_offsets
from pinsym.tables.pinwheel_view import pinwheel_view

TABLE = tiling.DEFAULT_TABLE
pytestmark = pytest.mark.skipif(not os.path.isfile(TABLE), reason="tables/pinwheel/configurations.json not generated yet")

PER_CASE = 120  # traced points per case, spread over the realisation
REPORT = {}  # case -> (max deviation / short leg, max deviation in ulps); printed with -s


@pytest.fixture(scope="module")
def exact_table():
    with open(TABLE, encoding="utf-8") as fh:
        table = pinwheel_view(json.load(fh))  # the sampler's numbering and child maps (SAMPLER.md 3)
    maps = [([[F(v) for v in row] for row in m["matrix"]], [F(v) for v in m["offset"]]) for m in table["child_maps"]]
    children = {c["id"]: c["children"] for c in table["configurations"]}
    return maps, children


def offsets_exact(placement):
    """The placement's offsets exactly: the fixed placements' exact points, the optimised one's
    float offsets (what the sampler uses) taken exactly."""
    tiling = sampler.load_tiling()
    if placement == "optimized":
        return [tuple(F(float(v)) for v in row) for row in descent._layout(tiling, placement).offsets]
    return [tuple(F(v) for v in p) for p in exact_offsets(tiling, placement)]


def compose(maps, children, lin, off, cfg, path):
    """The exact leaf map and configuration of ``path`` below the root ``(lin, off, cfg)``."""
    (a, b), (c, d) = lin
    e, f = off
    for k in path:
        (p, q), (r, s) = maps[k][0]
        u, v = maps[k][1]
        a, b, c, d, e, f = a * p + b * r, a * q + b * s, c * p + d * r, c * q + d * s, a * u + b * v + e, c * u + d * v + f
        cfg = children[cfg][k]
    return (a, b, c, d, e, f), cfg


def check(exact_table, name, n, *, placement="centroid", window=None, seed=1, min_height=descent.MIN_HEIGHT,
          legs_bound=1e-6, ulps_bound=None):
    maps, children = exact_table
    pts, tr = uniform._trace_uniform(n, window=window, placement=placement, seed=seed, min_height=min_height)
    x0, y0, x1, y1 = common._check_window(window)
    # the public API gives the same points when the height is the sampler's own
    if min_height == descent.MIN_HEIGHT:
        assert np.array_equal(pts, sampler.sample(n, window=window, placement=placement, seed=seed))
    assert pts.shape == (n, 2) and np.isfinite(pts).all()
    assert ((pts[:, 0] >= x0) & (pts[:, 0] < x1) & (pts[:, 1] >= y0) & (pts[:, 1] < y1)).all()
    if placement != "vertex":  # the vertex placement puts the points of tiles sharing a vertex together
        assert len(np.unique(pts, axis=0)) == n, "two sample points coincide"
    assert tr["path"].shape == (n, tr["height"])
    offsets = offsets_exact(placement)
    lin = [[F(float(v)) for v in row] for row in tr["root_lin"]]
    off = [F(float(v)) for v in tr["root_off"]]
    chosen = np.flatnonzero(~tr["reflected"])
    chosen = chosen[np.linspace(0, len(chosen) - 1, min(PER_CASE, len(chosen))).astype(int)]
    worst_legs = worst_ulps = 0.0
    for i in chosen:
        (a, b, c, d, e, f), cfg = compose(maps, children, lin, off, tr["root_cfg"], tr["path"][i].tolist())
        assert cfg == tr["cfg"][i], "the traced chain does not end in the sampler's configuration"
        ox, oy = offsets[cfg]
        ex, ey = a * ox + b * oy + e, c * ox + d * oy + f
        leg = math.sqrt(abs(float(a * d - b * c)))  # the prototile's short leg AB is 1
        dev = math.hypot(float(F(float(pts[i, 0])) - ex), float(F(float(pts[i, 1])) - ey))
        ulps = dev / float(np.spacing(max(abs(float(ex)), abs(float(ey)))))  # ulps of the larger coordinate
        worst_legs, worst_ulps = max(worst_legs, dev / leg), max(worst_ulps, ulps)
    REPORT[name] = (worst_legs, worst_ulps, tr["height"], len(chosen))
    print(f"\n{name}: height {tr['height']}, {len(chosen)} points, max |float - exact| = "
          f"{worst_legs:.2e} short legs, {worst_ulps:.1f} ulps")
    assert worst_legs < legs_bound, (name, worst_legs)
    if ulps_bound is not None:
        assert worst_ulps <= ulps_bound, (name, worst_ulps)
    return worst_legs


@pytest.mark.parametrize("placement", ["optimized", "centroid", "fixed-point", "vertex"])
def test_unit_square_points_are_the_exact_tile_points(exact_table, placement):
    """The sampler's own heights: under 1e-9 of a leg (about eps times the root's size: ~1e-13)."""
    check(exact_table, f"unit square, n = 20000, {placement}", 20000, placement=placement, legs_bound=1e-9)


def test_a_window_inside_the_square(exact_table):
    check(exact_table, "window (0.1, 0.25, 0.4, 0.9), n = 5000", 5000, window=(0.1, 0.25, 0.4, 0.9), seed=3,
          legs_bound=1e-9)


DEEP = 1.03e-9  # a window this wide with 1000 points has tiles of area 5**-30: depth 30 below unit tiles


@pytest.mark.parametrize("placement", ["optimized", "centroid", "vertex"])
def test_depth_30_window(exact_table, placement):
    """Tiles 5**-15 across at (0.7, 0.9): the float64 coordinates resolve ~3e-6 of a leg there, and
    the sampler stays within a few ulps of the exact point (so far below the tile size)."""
    assert abs(math.log(DEEP**2 / 1000, 5) + 30) < 0.05
    check(exact_table, f"depth-30 window at (0.7, 0.9), n = 1000, {placement}", 1000, placement=placement,
          window=(0.7, 0.9, 0.7 + DEEP, 0.9 + DEEP), seed=5, legs_bound=1e-4, ulps_bound=4)


def test_30_level_chain_far_from_the_root_origin_and_hugely_turned(exact_table):
    """The root forced 30 levels above the leaves: 30 child maps (30 turns of arctan 1/2 and their
    mirror images) composed in floats, the root's origin ~1e10 legs away. The error is eps times
    the root's size over the leaf's, about 5**15 * 1.1e-16 ~ 3e-6 legs, still far below the tile."""
    check(exact_table, "30-level chain, unit square, n = 1000", 1000, seed=7, min_height=30, legs_bound=1e-4)


def test_30_level_chain_in_a_depth_30_window(exact_table):
    check(exact_table, "30-level chain in the depth-30 window, n = 1000", 1000, seed=8, min_height=30,
          window=(0.7, 0.9, 0.7 + DEEP, 0.9 + DEEP), legs_bound=1e-4, ulps_bound=8)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**64 - 1), n=st.sampled_from([1, 7, 64, 500, 4096]))
def test_the_short_descent_computes_the_doubles_the_array_descent_does(seed, n):
    """The small-sample path (Python floats while few tiles are kept) against the numpy levels."""
    from pinsym.sampling import common as C, descent as S
    from pinsym.sampling.tiling import _as_tiling

    tiling = _as_tiling(None)
    layout = S._layout(tiling, "optimized")
    root, height = S._draw_root(tiling, C._check_seed(seed), 1 / n, C.UNIT_WINDOW, 8)
    rows, left = S._descend_rows(layout, root.rows(), height - 4, C.UNIT_WINDOW)
    short = S._Tiles.from_rows(rows)
    arrays = root
    for _ in range(height - 4 - left):
        digit = layout.digits[arrays.cfg].ravel()
        arrays = arrays.children(layout)
        keep = np.flatnonzero(S._meets(arrays.boxes(tiling), C.UNIT_WINDOW))
        arrays = arrays.take(keep[np.argsort(digit[keep], kind="stable")])
    for name in ("a", "b", "c", "d", "e", "f", "cfg", "rank"):
        assert np.array_equal(getattr(short, name), getattr(arrays, name)), name


@st.composite
def windows(draw):
    """None (the unit square) or a window at least 0.05 on a side somewhere inside it."""
    if draw(st.booleans()):
        return None
    x0, y0 = draw(st.floats(0, 0.9)), draw(st.floats(0, 0.9))
    return (x0, y0, x0 + draw(st.floats(0.05, 1 - x0)), y0 + draw(st.floats(0.05, 1 - y0)))


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 2**64 - 1), n=st.one_of(st.integers(1, 1300), st.sampled_from([1, 2, 64, 1249, 1250])),
       placement=st.sampled_from(sampler.PLACEMENTS), window=windows())
def test_a_small_sample_is_the_points_the_array_path_gives(seed, n, placement, window):
    """The small-sample path (the root and descent on Python floats, then below 1,250 points one
    pass over every leaf) against the traced path (arrays from the root, the two-pass fix-up of
    large samples): the same doubles in the same order."""
    fast = sampler.sample(n, seed=seed, placement=placement, window=window)
    arrays, _ = uniform._trace_uniform(n, seed=seed, placement=placement, window=window)
    assert fast.shape == arrays.shape and np.array_equal(fast, arrays)


@pytest.mark.parametrize("n", [5, 64])
def test_ties_are_broken_alike_on_both_paths(n):
    """With the vertex placement, tiles sharing a corner put their points on one spot, so depths and
    gaps tie: both paths break the ties as SAMPLER.md section 8 says (the later dropped first, the
    earlier reflected first)."""
    for seed in range(200):  # a tie among the reflected points' candidates is rare: seed 150 at n = 64
        fast = sampler.sample(n, seed=seed, placement="vertex")
        arrays, _ = uniform._trace_uniform(n, seed=seed, placement="vertex")
        assert np.array_equal(fast, arrays), seed
