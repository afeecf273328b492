"""Hard cases stay exact: deep windows, patches far from the origin or turned by huge powers of the
arctan(1/2) turn, tiny windows that cut tiles; float paths agree or fail loudly.

The reference is the shallow exact reading: the 108 strings of the table (all present in a depth-6
patch of P) and the string counts of an untransformed patch.
"""

import json
from fractions import Fraction as F
from pathlib import Path

import numpy as np
import pytest

from pinsym.exact import field
from pinsym.geometry.backends import FloatBackend, LoudFailure, PrecisionError
from pinsym.geometry.patches import SEEDS, Window, build_patch
from pinsym.geometry.reader import read_patch, read_strings, string_counts
from pinsym.symbolic.strings import mirror_string

TABLE = Path(__file__).resolve().parents[1] / "tables" / "pinwheel" / "configurations.json"
LOUD = LoudFailure
TOLERANCES = (1e-6, 1e-9, 1e-12, 1e-15)
SHALLOW = 5

# Places in P (0 < y < x/2, x < 2): generic points, points near P's corners and edges, and points
# that are vertices at every depth (child corners of the first subdivision).
PLACES = {
    "generic": (F(13, 10), F(3, 10)),
    "near A": (F(1999, 1000), F(1, 1000)),
    "near B": (F(1999, 1000), F(998, 1000)),
    "near C": (F(3, 1000), F(1, 1000)),
    "on the long leg": (F(7, 10), F(0)),
    "on the hypotenuse": (F(6, 5), F(3, 5)),
    "child vertex (4/5, 2/5)": (F(4, 5), F(2, 5)),
    "child vertex (8/5, 4/5)": (F(8, 5), F(4, 5)),
}


@pytest.fixture(scope="module")
def table_strings():
    return {c["string"] for c in json.loads(TABLE.read_text())["configurations"]}


@pytest.fixture(scope="module")
def shallow_counts():
    return string_counts(build_patch(SHALLOW))


def box(centre, side) -> Window:
    x, y = centre
    return Window.box(x - side / 2, y - side / 2, x + side / 2, y + side / 2)


def tiles_side(depth: int, tiles_across: int) -> F:
    """A rational length of about ``tiles_across`` short legs of a depth-``depth`` tile."""
    return F(tiles_across, 5 ** (depth // 2)) * (1 if depth % 2 == 0 else F(447, 1000))


def gaussian_power(re: int, im: int, k: int) -> tuple[int, int]:
    a, b = 1, 0
    for _ in range(k):
        a, b = a * re - b * im, a * im + b * re
    return a, b


def tile_keys(patch):
    """Each tile's corners as exact rationals (comparable across denominators)."""
    den = patch.denominator
    return [tuple(F(int(v), den) for p in t for v in p) for t in patch.corners.tolist()]


def float_agrees_or_fails_loudly(exact_counts, depth, **request):
    """Every float tolerance either reads exactly ``exact_counts`` or raises; returns how many agreed."""
    agreed = 0
    for tol in TOLERANCES:
        try:
            counts = string_counts(build_patch(depth, backend=FloatBackend(tol), **request))
        except LOUD:
            continue
        assert counts == exact_counts, f"float64 at tolerance {tol:g} silently read different strings"
        agreed += 1
    return agreed


class TestDeepWindows:
    @pytest.mark.parametrize("depth", [30, 60])
    @pytest.mark.parametrize("place", list(PLACES))
    def test_deep_windows_read_only_table_strings(self, table_strings, depth, place):
        """About 20 tiles across, anywhere in the supertile, 30 or 60 levels down: every complete
        point closes into 360 degrees and every string is one of the table's 108."""
        patch = build_patch(depth, window=box(PLACES[place], tiles_side(depth, 20)))
        counts = string_counts(patch)
        assert patch.size > 0 and sum(counts.values()) > 0
        assert set(counts) <= table_strings

    def test_a_depth_30_window_holds_all_108_strings(self, table_strings):
        """A window of about 10,000 tiles at depth 30 sees every configuration: the deep reading is
        the shallow one."""
        counts = string_counts(build_patch(30, window=box(PLACES["generic"], tiles_side(30, 100))))
        assert set(counts) == table_strings

    def test_deep_window_exact_equals_the_QQ_sqrt5_reference(self):
        """At depth 30 the integer backend (Python ints past int64) and sympy's QQ<sqrt5> read the
        same tiles with the same strings."""
        window = box(PLACES["near B"], tiles_side(30, 6))
        exact, reference = (build_patch(30, window=window, backend=b) for b in ("exact", "sympy"))
        assert exact.size == reference.size > 0
        assert string_counts(exact) == string_counts(reference)

    @pytest.mark.parametrize("depth", [30, 60])
    def test_nested_windows_give_each_tile_the_same_string(self, depth):
        """Windowing never changes a string: tiles complete in a small window carry the string they
        carry in a window four times as wide."""
        centre = PLACES["child vertex (4/5, 2/5)"]
        small, large = (build_patch(depth, window=box(centre, tiles_side(depth, k))) for k in (10, 40))
        big = dict(zip(tile_keys(large), read_strings(large)))
        seen = [(t, s) for t, s in zip(tile_keys(small), read_strings(small)) if s is not None]
        assert seen and all(big[t] == s for t, s in seen)

    def test_float_at_depth_30_agrees_or_fails_loudly(self):
        window = box(PLACES["generic"], tiles_side(30, 10))
        float_agrees_or_fails_loudly(string_counts(build_patch(30, window=window)), 30, window=window)


class TestFarFromTheOrigin:
    @pytest.mark.parametrize("offset", [10**9, 10**15, -(10**15) + F(1, 3)])
    def test_translated_patch_reads_the_same_strings(self, shallow_counts, offset):
        seed = SEEDS["P"].transformed(((1, 0), (0, 1)), (offset, -offset))
        assert string_counts(build_patch(SHALLOW, seed=seed)) == shallow_counts

    @pytest.mark.parametrize("offset", [10**9, 10**15])
    def test_translated_deep_window_reads_the_same_strings(self, offset):
        """Depth 30, 10^15 away: the window moved with the seed reads exactly the same."""
        centre, side = PLACES["generic"], tiles_side(30, 20)
        here = string_counts(build_patch(30, window=box(centre, side)))
        seed = SEEDS["P"].transformed(((1, 0), (0, 1)), (offset, offset))
        there = string_counts(build_patch(30, seed=seed, window=box((centre[0] + offset, centre[1] + offset), side)))
        assert there == here

    @pytest.mark.parametrize("offset", [10**6, 10**9, 10**15])
    def test_float_far_away_agrees_or_fails_loudly(self, offset):
        seed = SEEDS["P"].transformed(((1, 0), (0, 1)), (offset, offset))
        exact = string_counts(build_patch(4, seed=seed))
        float_agrees_or_fails_loudly(exact, 4, seed=seed)

    def test_float_at_10_to_the_15_refuses(self):
        """At 10^15 a float64 has a spacing of 1/8: no tolerance below it can key the points."""
        seed = SEEDS["P"].transformed(((1, 0), (0, 1)), (10**15, 10**15))
        for tol in TOLERANCES:
            with pytest.raises(LOUD):
                read_patch(build_patch(3, seed=seed, backend=FloatBackend(tol)))


class TestHugeTurns:
    @pytest.mark.parametrize("m", [101, 150, 1000])
    def test_even_powers_are_exact_rational_rotations(self, shallow_counts, m):
        """Turning by 2m arctan(1/2) is ((3 + 4i)/5)^m: rigid, rational, and no string changes
        (denominators 5^m). From m = 150 the integers' products pass 1e308 and from m = 1000 the
        integers themselves: the exact signs must not trust an overflowed float filter (they once
        did, and m = 150 silently read no complete tile at all)."""
        re, im = gaussian_power(3, 4, m)
        s = F(1, 5**m)
        seed = SEEDS["P"].transformed(((re * s, -im * s), (im * s, re * s)), (F(10**9, 7), F(-3)))
        assert string_counts(build_patch(SHALLOW, seed=seed)) == shallow_counts

    @pytest.mark.parametrize("k", [41, 401])
    def test_odd_powers_of_the_integer_similarity_change_no_string(self, shallow_counts, k):
        """[[2, -1], [1, 2]]^k turns by k arctan(1/2) and scales by sqrt5^k: integer corners of
        hundreds of digits, the same strings."""
        re, im = gaussian_power(2, 1, k)
        seed = SEEDS["P"].transformed(((re, -im), (im, re)), (10**15, 1))
        assert string_counts(build_patch(SHALLOW, seed=seed)) == shallow_counts

    def test_mirrored_huge_turn_swaps_cases(self, shallow_counts):
        re, im = gaussian_power(2, 1, 77)
        seed = SEEDS["P"].transformed(((re, -im), (-im, -re)), (0, 0))
        assert string_counts(build_patch(SHALLOW, seed=seed)) == {mirror_string(s): n for s, n in shallow_counts.items()}

    def test_odd_rigid_turn_needs_sqrt5_and_reads_the_same(self):
        """The rigid turn by 21 arctan(1/2) has entries in Q(sqrt5) (((2 + i)/sqrt5)^21): the sympy
        backend holds it exactly, a small patch reads the same strings."""
        re, im = gaussian_power(2, 1, 21)
        s = field.element(0, F(1, 5**11))  # 1 / sqrt5^21 = sqrt5 / 5^11
        rot = ((field.element(re) * s, field.element(-im) * s), (field.element(im) * s, field.element(re) * s))
        seed = SEEDS["P"].transformed(rot, (field.element(10**9, 3), field.element(0, -1)))
        assert string_counts(build_patch(3, seed=seed, backend="sympy")) == string_counts(build_patch(3))

    @pytest.mark.parametrize("k", [1, 11, 41])
    def test_float_on_turned_patches_agrees_or_fails_loudly(self, k):
        re, im = gaussian_power(2, 1, k)
        s = F(1, 5 ** (k // 2 + 1))  # bring the scale back near 1, still exact
        seed = SEEDS["P"].transformed(((re * s, -im * s), (im * s, re * s)), (F(1, 3), 0))
        assert float_agrees_or_fails_loudly(string_counts(build_patch(4, seed=seed)), 4, seed=seed) >= 1


class TestTinyWindows:
    """Windows smaller than one tile, cutting it, straddling an edge, around a vertex, a sliver."""

    DEPTH = 6

    @pytest.fixture(scope="class")
    @classmethod
    def full(cls):
        patch = build_patch(cls.DEPTH)
        return dict(zip(tile_keys(patch), read_strings(patch))), patch

    def windows(self):
        h = F(1, 5 ** (self.DEPTH // 2 + 2))  # a small fraction of a tile
        v = (F(4, 5), F(2, 5))  # a vertex at every depth
        return {
            "inside one tile": box((F(13, 10) + F(1, 7) * h, F(3, 10)), h / 100),
            "around a vertex": box(v, h),
            "corner on a vertex": Window.box(v[0], v[1], v[0] + h, v[1] + h),
            "sliver across tiles": Window.box(F(1, 2), F(1, 5), F(3, 2), F(1, 5) + F(1, 10**12)),
            "triangle through a vertex": Window.polygon([v, (v[0] + h, v[1]), (v[0], v[1] + h)]),
            "on P's long leg": Window.box(F(7, 10), -h, F(7, 10) + h, 0),
        }

    def test_tiny_windows_keep_the_full_patchs_tiles_and_strings(self, full):
        strings, patch = full
        for name, window in self.windows().items():
            part = build_patch(self.DEPTH, window=window)
            keys = tile_keys(part)
            assert keys and all(k in strings for k in keys), name
            for k, s in zip(keys, read_strings(part)):
                assert s is None or s == strings[k], name

    def test_a_window_around_a_vertex_keeps_its_whole_star(self, full):
        """Every tile containing the vertex (4/5, 2/5) meets a tiny box around it, and no other."""
        strings, _ = full
        v = (F(4, 5), F(2, 5))
        part = build_patch(self.DEPTH, window=self.windows()["around a vertex"])
        star = {k for k in strings if v in {(k[0], k[1]), (k[2], k[3]), (k[4], k[5])}}
        assert set(tile_keys(part)) == star and len(star) >= 3

    def test_deep_tiny_window_inside_one_tile(self):
        """A window a millionth of a tile, at depth 40: one tile, no complete one, no error."""
        side = tiles_side(40, 1) / 10**6
        patch = build_patch(40, window=box(PLACES["generic"], side))
        assert patch.size == 1
        assert read_strings(patch) == [None]

    def test_float_on_tiny_windows_agrees_or_fails_loudly(self):
        for name, window in self.windows().items():
            exact = string_counts(build_patch(self.DEPTH, window=window))
            assert float_agrees_or_fails_loudly(exact, self.DEPTH, window=window) >= 1, name


class TestFloatRefuses:
    def test_a_tolerance_coarser_than_the_tiles_is_refused(self):
        """At depth 20 the short legs are 1e-7: keys at 1e-6 would merge distinct points."""
        window = box(PLACES["generic"], tiles_side(20, 10))
        with pytest.raises(PrecisionError, match="cannot be keyed"):
            build_patch(20, window=window, backend=FloatBackend(1e-6))

    def test_a_tolerance_finer_than_the_float_noise_is_refused(self):
        seed = SEEDS["P"].transformed(((1, 0), (0, 1)), (10**6, 0))
        with pytest.raises(PrecisionError, match="float noise"):
            read_patch(build_patch(2, seed=seed, backend=FloatBackend(1e-12)))


def test_exact_keys_partition_like_the_reference_far_away():
    """The exact point keys of a patch 10^15 away partition its points exactly as at the origin."""
    here = build_patch(4)
    there = build_patch(4, seed=SEEDS["P"].transformed(((1, 0), (0, 1)), (10**15, 10**15)))
    a = here.backend.point_ids(here.points().reshape(-1, 2))
    b = there.backend.point_ids(there.points().reshape(-1, 2))
    pairs = len(np.unique(a * (int(b.max()) + 1) + b))
    assert pairs == len(np.unique(a)) == len(np.unique(b))


def _all_distinct(points: np.ndarray) -> bool:
    order = np.lexsort((points[:, 1], points[:, 0]))
    ordered = points[order]
    return not np.any(np.all(ordered[1:] == ordered[:-1], axis=1))


class TestSampler:
    """The table-driven sampler at the extremes: 10^7 points, densities spanning 10^6 : 1."""

    @pytest.fixture(scope="class")
    @classmethod
    def sample(cls):
        return pytest.importorskip("pinsym.sampling.sampler").sample

    def test_ten_million_points_are_finite_inside_and_distinct(self, sample):
        points = sample(10**7, seed=2)
        assert points.shape == (10**7, 2)
        assert np.isfinite(points).all() and ((points >= 0) & (points < 1)).all()
        assert _all_distinct(points)

    def test_a_density_spanning_a_million_to_one(self, sample):
        """Density 10^(6x): the densest tenth holds (1 - 10^-0.6) = 74.9% of the points, the
        sparsest 30% about 6.2e-5 of them (62 of 10^6); every point finite, inside, distinct."""
        points = sample(10**6, seed=1, density=lambda p: 10.0 ** (6 * p[:, 0]))
        n = len(points)
        assert np.isfinite(points).all() and ((points >= 0) & (points < 1)).all()
        assert _all_distinct(points)
        assert abs((points[:, 0] > 0.9).sum() / n - (1 - 10**-0.6)) < 0.005
        assert 20 < (points[:, 0] < 0.3).sum() < 120

    @pytest.mark.parametrize("side", [1e-2, 1e-4])
    def test_tiny_windows_keep_their_points_inside(self, sample, side):
        x0, y0 = 0.3141, 0.2718
        points = sample(10**4, seed=5, window=(x0, y0, x0 + side, y0 + side))
        assert len(points) == 10**4 and _all_distinct(points)
        assert ((points >= (x0, y0)) & (points < (x0 + side, y0 + side))).all()
