"""The reader's fast id paths against brute force: rank tables and hashes against np.unique, the
packed sort against np.lexsort, and the whole reading against the reader as it was (np.unique keys,
one argsort, a search per wedge, a step-by-step walk over every row), on patches and broken ones."""

from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pinsym.geometry.backends import LoudFailure, rank_ids, row_ids, row_keys
from pinsym.geometry.patches import Window, build_patch
from pinsym.geometry import reader
from pinsym.geometry.reader import GeometryError, _sort_rows, read_patch
from pinsym.geometry.tiles import ANGLES, FULL_TURN, POINTS

INT64 = st.integers(-(2**63), 2**63 - 1)
_MULT_INVERSE = pow(0x9E3779B97F4A7C15, -1, 2**64)


def _same_bucket(bucket: int, low: int) -> int:
    """An int64 key whose Fibonacci hash lands in ``bucket`` (of 2^16): colliding keys on demand."""
    u = ((bucket << 48) | low) * _MULT_INVERSE % 2**64
    return u - 2**64 if u >= 2**63 else u


def keys_strategy():
    dense = st.lists(st.integers(-50, 50), max_size=300)
    wide = st.lists(st.sampled_from([-(2**63), 2**63 - 1, 0, 10**15, -(10**12), 7]), max_size=300)
    few = st.lists(INT64, min_size=1, max_size=40).flatmap(lambda pool: st.lists(st.sampled_from(pool), max_size=400))
    colliding = st.lists(st.tuples(st.integers(0, 3), st.integers(0, 2**20)), max_size=300).map(
        lambda pairs: [_same_bucket(b, low % 97) for b, low in pairs])
    many = st.lists(INT64, max_size=300)
    return st.one_of(dense, wide, few, colliding, many)


@settings(max_examples=300, deadline=None)
@given(keys_strategy())
def test_rank_ids_is_np_unique(keys):
    """As drawn, and repeated past the size from which the rank and hash tables are used."""
    for repeat in (1, 5000 // (len(keys) or 1) + 1):
        keys_repeated = np.array(keys * repeat, dtype=np.int64)
        ids, values = rank_ids(keys_repeated)
        want_values, want_ids = np.unique(keys_repeated, return_inverse=True)
        assert np.array_equal(values, want_values) and np.array_equal(ids, want_ids.ravel())


def test_rank_ids_resolves_hash_collisions_exactly():
    """Keys that all share a hash bucket, among others: every collision is settled by comparison."""
    rng = np.random.default_rng(5)
    colliding = [_same_bucket(int(b), int(low)) for b, low in zip(rng.integers(0, 2, 300), rng.integers(0, 9, 300))]
    keys = np.array(colliding + list(rng.integers(-(2**60), 2**60, 50)) * 100)  # fewer misses than n / 8
    ids, values = rank_ids(keys)
    want_values, want_ids = np.unique(keys, return_inverse=True)
    assert np.array_equal(values, want_values) and np.array_equal(ids, want_ids.ravel())


def tables():
    small = st.integers(-3, 3)
    cell = st.one_of(small, INT64, st.sampled_from([-(2**63), 2**63 - 1, 2**40, -(2**40)]))
    return st.integers(1, 7).flatmap(lambda width: st.lists(
        st.one_of(st.lists(small, min_size=width, max_size=width), st.lists(cell, min_size=width, max_size=width)),
        min_size=1, max_size=200).flatmap(lambda pool: st.lists(st.sampled_from(pool), min_size=1, max_size=300)))


@settings(max_examples=300, deadline=None)
@given(tables())
def test_row_ids_is_np_unique_on_rows(rows):
    for repeat in (1, 5000 // len(rows) + 1):
        table = np.array(rows * repeat, dtype=np.int64)
        ids, first = row_ids(table)
        _, want_first, want_ids = np.unique(table, axis=0, return_index=True, return_inverse=True)
        assert np.array_equal(ids, want_ids.ravel()) and np.array_equal(first, want_first)
        keys = row_keys(table)
        assert np.array_equal(np.unique(keys, return_inverse=True)[1].ravel(), want_ids.ravel())
        assert np.all(keys >= 0)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 2**62), st.integers(0, 200)), min_size=1, max_size=300),
       st.integers(0, 5), st.sampled_from([1, 3, 2**10, 2**61]))
def test_packed_sort_is_lexsort(rows, repeat, spread):
    """Points that share high bits (so the packed key must drop low ones) sort exactly as lexsort."""
    point = np.array([p // spread * spread for p, _ in rows] * (repeat + 1), dtype=np.int64)
    start = np.array([r for _, r in rows] * (repeat + 1), dtype=np.int64)
    order, start_s, point_s = _sort_rows(point, start, int(start.max()) + 1)
    want = np.lexsort((np.arange(len(point)), start, point))
    assert np.array_equal(order, want)
    assert np.array_equal(start_s, start[want]) and np.array_equal(point_s, point[want])


# The reader as it was, written plainly: the reference the fast reading must equal.

def _reference_ids(keys) -> np.ndarray:
    if keys.dtype == object:  # a deep window spans little: int64 after a shift
        shifted = keys - keys.min(axis=0)
        assert max(abs(int(v)) for v in shifted.ravel()) < 2**62
        keys = shifted.astype(np.int64)
    return np.unique(keys, axis=0, return_inverse=True)[1].ravel()


def reference_read(patch):
    n = patch.size
    pts = patch.points()
    chir = patch.chirality()
    a, b, c, d = (pts[:, k] for k in range(4))
    first = np.stack([b - a, c - b, a - c, a - d], axis=1)
    last = np.stack([c - a, a - b, b - c, c - d], axis=1)
    minus = chir < 0
    first[minus], last[minus] = last[minus].copy(), first[minus].copy()
    vectors = np.concatenate([first.reshape(-1, 2), last.reshape(-1, 2)])
    g = np.gcd(vectors[:, 0], vectors[:, 1])
    rays = _reference_ids(vectors // g[:, None])
    flat = pts.reshape(-1, 2)
    point = _reference_ids(flat)
    start, end = rays[: 4 * n], rays[4 * n:]
    letter = np.tile(np.arange(4), n) + np.repeat(np.where(minus, 4, 0), 4)
    complete = patch.complete(flat)
    quarters = np.array([ANGLES[p][0] for p in POINTS])[letter % 4]
    c_units = np.array([ANGLES[p][1] for p in POINTS])[letter % 4]
    npts = int(point.max()) + 1
    is_complete = np.zeros(npts, dtype=bool)
    is_complete[point[complete]] = True
    q_sum, c_sum = np.zeros(npts, dtype=np.int64), np.zeros(npts, dtype=np.int64)
    np.add.at(q_sum, point, quarters)
    np.add.at(c_sum, point, c_units)
    bad = is_complete & ((q_sum != FULL_TURN[0]) | (c_sum != FULL_TURN[1]))
    if bad.any():
        row = int(np.nonzero(bad[point])[0][0])
        raise GeometryError(f"angles at point {POINTS[row % 4]} of tile {row // 4} do not sum to 360 degrees")
    width = int(rays.max()) + 1
    key_start, key_end = point * width + start, point * width + end
    order = np.argsort(key_start, kind="stable")
    ordered = key_start[order]
    if np.any(ordered[1:] == ordered[:-1]):
        dup = order[np.nonzero(ordered[1:] == ordered[:-1])[0][0]]
        raise GeometryError(f"two wedges overlap at a point of tile {dup // 4}")
    pos = np.minimum(np.searchsorted(ordered, key_end), len(order) - 1)
    found = ordered[pos] == key_end
    nxt = np.where(found, order[pos], -1)
    prev = np.full(len(nxt), -1)
    for i in np.nonzero(found)[0]:  # in row order: the later row wins
        prev[nxt[i]] = i
    rows = np.arange(4 * n)
    forwards = np.repeat(chir, 4) > 0
    tile_complete = complete.reshape(-1, 4).all(axis=1)
    code = letter + 1
    steps, cur, running = [], rows.copy(), np.repeat(tile_complete, 4)
    for _ in range(16):
        safe = np.maximum(cur, 0)
        cur = np.where(running, np.where(forwards, nxt[safe], prev[safe]), cur)
        if np.any(running & (cur < 0)):
            row = int(np.nonzero(running & (cur < 0))[0][0])
            raise GeometryError(f"the wedges at point {POINTS[row % 4]} of tile {row // 4} do not close up")
        running &= cur != rows
        if not running.any():
            break
        steps.append(np.where(running, cur, -1))
        code = np.where(running, code * 9 + letter[cur] + 1, code)
    else:
        raise GeometryError("a point has more than 16 tiles")
    walks = np.stack(steps, axis=1) if steps else np.full((4 * n, 1), -1, dtype=np.int64)
    lists = code.reshape(-1, 4)[tile_complete]
    names, string_ids = np.unique(lists, axis=0, return_inverse=True)
    ids = np.full(n, -1, dtype=np.int64)
    ids[tile_complete] = string_ids.ravel()
    return {"lists": [tuple(r) for r in names.tolist()], "ids": ids, "walks": walks, "point": point,
            "rays": (start, end), "letter": letter, "complete": complete}


def _outcome(read, patch):
    try:
        return read(patch)
    except LoudFailure as error:
        return f"{type(error).__name__}: {error}"


def assert_reads_like_the_reference(patch):
    want, got = _outcome(reference_read, patch), _outcome(read_patch, patch)
    if isinstance(want, str) or isinstance(got, str):
        assert got == want
        return
    assert len(got.names) == len(want["lists"])
    assert np.array_equal(got.string_ids, want["ids"])  # lists sort as the strings' codes sort
    assert np.array_equal(got.walks, want["walks"])
    inc = got.incidences
    assert np.array_equal(inc.point, want["point"])
    assert np.array_equal(inc.letter, want["letter"]) and np.array_equal(inc.complete, want["complete"])
    for mine, theirs in zip((inc.start, inc.end), want["rays"]):  # ray ids are relabelled: same partition
        pairs = np.unique(np.stack([mine, theirs], axis=1), axis=0)
        assert len(pairs) == len(np.unique(mine)) == len(np.unique(theirs))


@pytest.mark.parametrize("depth", range(0, 6))
@pytest.mark.parametrize("seed", ["P", "rectangle"])
def test_patches_read_like_the_reference(depth, seed):
    patch = build_patch(depth, seed=seed)
    assert_reads_like_the_reference(patch)
    assert depth < 2 or read_patch(patch).wedges.step is None  # a tiling takes the run-wise path


def test_deep_window_reads_like_the_reference():
    """Depth 30: Python ints past int64, keyed after a shift."""
    side = F(33, 10**10)
    patch = build_patch(30, window=Window.box(F(1), F(1, 10), F(1) + side, F(1, 10) + side))
    assert patch.corners.dtype == object
    assert_reads_like_the_reference(patch)


MUTATIONS = ["delete", "duplicate", "mirror", "swap", "shift", "relabel", "fold short", "fold long"]


def _shuffled_rays(monkeypatch, seed: int):
    """Ray ids in an arbitrary order: runs no longer go round their points, so every walk is
    followed step by step."""
    rng = np.random.default_rng(seed)
    monkeypatch.setattr(reader, "_ccw_ranks", lambda backend, vectors: rng.permutation(len(vectors)))


@pytest.mark.parametrize("depth", [2, 4])
@pytest.mark.parametrize("windowed", [False, True])
def test_any_ray_numbering_reads_like_the_reference(monkeypatch, depth, windowed):
    _shuffled_rays(monkeypatch, depth)
    window = Window.box(F(1, 2), F(1, 10), F(3, 2), F(4, 5)) if windowed else None
    patch = build_patch(depth, window=window)
    assert_reads_like_the_reference(patch)
    assert read_patch(patch).wedges.step is not None


@settings(max_examples=150, deadline=None)
@given(st.integers(2, 4), st.sampled_from(["P", "rectangle"]), st.lists(
    st.tuples(st.sampled_from(MUTATIONS), st.integers(0, 10**6)), min_size=1, max_size=3), st.booleans(),
    st.booleans())
def test_broken_patches_fail_or_read_like_the_reference(depth, seed, mutations, windowed, shuffled):
    """Tiles deleted, doubled, mirrored onto their rectangle partner, folded over a leg, with
    corners swapped or relabelled, or moved: the same strings or the same refusal, word for word,
    whether the walks go by runs or step by step."""
    with pytest.MonkeyPatch.context() as patched:
        if shuffled:
            _shuffled_rays(patched, len(mutations))
        _check_broken(depth, seed, mutations, windowed)


def _check_broken(depth, seed, mutations, windowed):
    window = Window.box(F(1, 2), F(1, 10), F(3, 2), F(4, 5)) if windowed else None
    patch = build_patch(depth, seed=seed, window=window)
    corners = patch.corners.copy()
    for kind, where in mutations:
        if len(corners) < 2:
            break
        i = where % len(corners)
        tile = corners[i].copy()
        if kind == "delete":
            corners = np.delete(corners, i, axis=0)
        elif kind == "duplicate":
            corners = np.insert(corners, where % (len(corners) + 1), tile, axis=0)
        elif kind == "mirror":  # the point reflection through the hypotenuse's midpoint
            corners[i] = tile[1] + tile[2] - tile
        elif kind == "swap":
            corners[i] = tile[[0, 2, 1]]
        elif kind == "shift":
            corners[i] = tile + (tile[1] - tile[0])
        elif kind == "fold short":  # B reflected through A: the tile folded over its long leg
            corners[i, 1] = 2 * tile[0] - tile[1]
        elif kind == "fold long":
            corners[i, 2] = 2 * tile[0] - tile[2]
        else:
            corners[i] = tile[[1, 2, 0]]
    patch.corners = corners
    assert_reads_like_the_reference(patch)


