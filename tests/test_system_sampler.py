"""The system sampler: exact n, windows and placements for every shipped tiling system."""

import json
import random
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from pinsym.cli import main
from pinsym.sampling.system_placements import _edge_weights, moment_kernel_basis, moment_map, system_placements_command
from pinsym.sampling.systems import sample_system, system_offsets, system_sampler

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = ("penrose-p3", "penrose-p2", "chair", "pinwheel")
WINDOW = (0.2, 0.3, 0.45, 0.9)


def _in_window(pts, window):
    x0, y0, x1, y1 = window
    return (pts[:, 0] >= x0) & (pts[:, 0] < x1) & (pts[:, 1] >= y0) & (pts[:, 1] < y1)


@pytest.mark.parametrize("name", SYSTEMS)
def test_exactly_n_points_all_inside_the_window(name):
    pts = sample_system(name, 777, seed=4, window=WINDOW)
    assert pts.shape == (777, 2)
    assert _in_window(pts, WINDOW).all()
    assert len(np.unique(pts, axis=0)) == 777


@pytest.mark.parametrize("name", SYSTEMS)
def test_a_seed_gives_the_same_points_and_another_seed_others(name):
    a = sample_system(name, 300, seed=9, window=WINDOW)
    assert np.array_equal(a, sample_system(name, 300, seed=9, window=WINDOW))
    assert not np.array_equal(a, sample_system(name, 300, seed=10, window=WINDOW))


def test_the_window_is_filled_at_its_own_density():
    """A window's points are a patch of tiles of mean area (window area)/n: every quarter of the
    window holds about a quarter of them (a window ignored would leave most outside)."""
    pts = sample_system("penrose-p3", 4000, seed=1, window=WINDOW)
    x0, y0, x1, y1 = WINDOW
    left = np.count_nonzero(pts[:, 0] < (x0 + x1) / 2)
    low = np.count_nonzero(pts[:, 1] < (y0 + y1) / 2)
    assert abs(left - 2000) < 100 and abs(low - 2000) < 100


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(name=st.sampled_from(SYSTEMS), n=st.integers(1, 400), seed=st.integers(0, 2**64 - 1),
       corner=st.tuples(st.floats(0, 0.9), st.floats(0, 0.9)),
       size=st.tuples(st.floats(0.01, 1), st.floats(0.01, 1)))
def test_every_window_gets_exactly_n_points_inside_it(name, n, seed, corner, size):
    x0, y0 = corner
    window = (x0, y0, min(1.0, x0 + size[0]), min(1.0, y0 + size[1]))
    pts = sample_system(name, n, seed=seed, window=window)
    assert pts.shape == (n, 2)
    assert _in_window(pts, window).all()


def test_a_window_outside_the_unit_square_is_refused():
    with pytest.raises(ValueError, match="not a non-empty rectangle"):
        sample_system("chair", 10, seed=1, window=(0.5, 0.5, 0.4, 0.9))


def test_an_unknown_placement_is_refused_naming_it():
    with pytest.raises(ValueError, match="'vertex' is not available for chair"):
        sample_system("chair", 10, seed=1, placement="vertex")


def test_the_cli_honours_the_window(tmp_path, capsys):
    out = tmp_path / "p.npy"
    assert main(["sample", "--tiling", "penrose-p3", "-n", "777", "--window", *map(str, WINDOW),
                 "-o", str(out)]) == 0
    pts = np.load(out)
    assert pts.shape == (777, 2) and _in_window(pts, WINDOW).all()
    assert "in [0.2, 0.45) x [0.3, 0.9)" in capsys.readouterr().out


def test_the_centroid_placement_is_the_tables_own_offsets():
    s = system_sampler("chair")
    assert np.allclose(system_offsets(s, "centroid"), [[5 / 6, 5 / 6]] * s.frequency.size)


def test_the_float_kernel_has_the_exact_dimension_on_the_pinwheels_description():
    """The pinwheel's own table gives dim ker A = 76 exactly over QQ (pinsym.sampling.placements);
    the system optimiser's SVD kernel of the pinwheel's Q(i) description must agree."""
    assert moment_kernel_basis(system_sampler("pinwheel")).shape[1] == 76


def test_every_kernel_displacement_keeps_every_supertiles_first_moment():
    s = system_sampler("penrose-p3")
    K = moment_kernel_basis(s)
    assert K.shape[1] > 0
    assert np.abs(moment_map(s) @ K).max() < 1e-9


def test_edge_weights_are_barycentric_on_a_triangle_and_hold_the_centroid():
    s = system_sampler("penrose-p2")
    W, w0 = _edge_weights(s)
    w = np.einsum("cj,cje->ce", s.offset, W) + w0
    assert np.allclose(w[:, :3], 1 / 3)


def test_a_short_optimisation_writes_placements_and_sums_as_one_unit(tmp_path):
    import shutil

    from pinsym.tables.directory import check_sums, write_sums

    table = tmp_path / "chair"
    shutil.copytree(system_sampler("chair").directory, table)
    (table / "placements.json").unlink(missing_ok=True)
    write_sums(table)
    done = system_placements_command(str(table), iterations=3, points=256, patches=1)
    check_sums(table, "placements.json")
    s = system_sampler(str(table))
    opt = system_offsets(s, "optimized")
    assert not np.allclose(opt, s.offset)
    W, w0 = _edge_weights(s)
    assert (np.einsum("cj,cje->ce", opt, W) + w0).min() >= 0.02 - 1e-9
    assert np.abs(moment_map(s) @ (opt - s.offset).ravel()).max() < 1e-8
    pts = sample_system(str(table), 500, seed=1, placement="optimized", window=WINDOW)
    assert pts.shape == (500, 2) and _in_window(pts, WINDOW).all()
    first = (table / "placements.json").read_bytes()
    system_placements_command(str(table), iterations=3, points=256, patches=1)
    assert (table / "placements.json").read_bytes() == first
    assert done["count"] == 14


def test_placements_of_another_table_are_refused(tmp_path):
    import json
    import shutil

    from pinsym.tables.directory import write_sums

    table = tmp_path / "chair"
    shutil.copytree(system_sampler("chair").directory, table)
    doc = {"schema": "pinsym.system-placements/1", "table_digest": "0" * 64, "placements": {}}
    (table / "placements.json").write_text(json.dumps(doc))
    write_sums(table)
    with pytest.raises(ValueError, match="computed for another table"):
        sample_system(str(table), 10, seed=1, placement="optimized")


@pytest.mark.parametrize("placement", ("optimized", "large-n"))
@pytest.mark.parametrize("name", ("penrose-p3", "penrose-p2", "chair", "ammann-beenker", "pinwheel-1-3"))
def test_the_shipped_optimised_placements_move_the_points(name, placement):
    s = system_sampler(name)
    assert not np.allclose(system_offsets(s, placement), s.offset)
    a = sample_system(name, 1000, seed=3, placement=placement)
    b = sample_system(name, 1000, seed=3, placement="centroid")
    assert a.shape == b.shape == (1000, 2) and not np.allclose(a, b)


def test_system_placements_refuse_what_they_cannot_honour(capsys):
    assert main(["placements", "--tiling", "chair", "-o", "x.json"]) == 2
    assert "-o cannot be used with --tiling" in capsys.readouterr().err


def test_a_placement_the_file_lacks_is_refused_naming_the_command(tmp_path):
    import json
    import shutil

    from pinsym.tables.directory import write_sums

    table = tmp_path / "chair"
    shutil.copytree(system_sampler("chair").directory, table)
    doc = json.loads((table / "placements.json").read_text())
    del doc["placements"]["large-n"]
    (table / "placements.json").write_text(json.dumps(doc))
    write_sums(table)
    with pytest.raises(ValueError, match="has no large-n placement: run pinsym placements --tiling chair"):
        sample_system(str(table), 10, seed=1, placement="large-n")


JS_SAMPLE = r'''
import { sampleSystem } from "./consumers/js/sample-system.mjs";
const out = JSON.parse(process.argv[1]).map(([tiling, n, seed, window, placement]) => {
  const r = sampleSystem(n, BigInt(seed), { tiling, window, placement });
  return Array.from(r.x, (x, i) => [x, r.y[i]]);
});
console.log(JSON.stringify(out));
'''


@pytest.mark.skipif(shutil.which("node") is None, reason="node (v18+) is not installed: the JS consumer cannot run")
def test_the_javascript_system_sampler_reproduces_python_on_cases_not_in_the_vectors():
    """consumers/js/sample-system.mjs, written from SAMPLER.md section 13, against sample_system on
    fresh random cases each run (n, seed, window, placement; penrose-p3 and the chair twice each):
    the same number of points, in the same order, every coordinate within 1e-12."""
    draw = random.randrange(2**32)
    rng = random.Random(draw)
    cases = []
    for name in ("penrose-p3", "chair", "penrose-p3", "chair", "penrose-p2", "ammann-beenker", "pinwheel-1-3"):
        x0, x1 = sorted(round(rng.uniform(0, 1), 6) for _ in range(2))
        y0, y1 = sorted(round(rng.uniform(0, 1), 6) for _ in range(2))
        window = [x0, y0, x1, y1] if x1 - x0 > 0.01 and y1 - y0 > 0.01 and rng.random() < 0.7 else [0.0, 0.0, 1.0, 1.0]
        placement = rng.choice(("centroid", "optimized", "large-n")) if name in ("penrose-p3", "chair", "penrose-p2") \
            else "centroid"
        cases.append([name, rng.randint(1, 3000), str(rng.getrandbits(64)), window, placement])
    result = subprocess.run(["node", "--input-type=module", "-e", JS_SAMPLE, json.dumps(cases)], cwd=ROOT,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    worst = 0.0
    for case, js in zip(cases, json.loads(result.stdout), strict=True):
        name, n, seed, window, placement = case
        py = sample_system(name, n, seed=int(seed), window=tuple(window), placement=placement)
        assert len(js) == len(py) == n, (draw, case)
        worst = max(worst, float(np.abs(np.array(js) - py).max()))
        assert worst <= 1e-12, (draw, case, worst)


@pytest.mark.parametrize("name", ("penrose-p3", "chair", "ammann-beenker"))
def test_an_integer_seed_draws_from_splitmix64_and_a_generator_from_numpy(name):
    """The same integer seed gives the points of the SplitMix64 stream of that seed (what another
    language replays); a numpy Generator is still taken, and draws from numpy instead."""
    from pinsym.sampling.stream import SplitMix64

    a = sample_system(name, 200, seed=17, window=WINDOW)
    assert np.array_equal(a, sample_system(name, 200, seed=SplitMix64(17), window=WINDOW))
    b = sample_system(name, 200, seed=np.random.default_rng(17), window=WINDOW)
    assert b.shape == (200, 2) and _in_window(b, WINDOW).all() and not np.array_equal(a, b)


def test_the_unit_roots_are_the_nearest_doubles_sampler_md_lists():
    """SAMPLER.md 13.2 lists the magnitudes every C[k], S[k] takes; they must be the doubles
    unit_roots computes (nearest to the exact cosines), for every field pinsym supports."""
    import re as _re

    from pinsym.exact.cyclotomic import SUPPORTED
    from pinsym.sampling.systems import unit_roots

    text = (ROOT / "tables" / "SAMPLER.md").read_text(encoding="utf-8")
    section = text[text.index("### 13.2"):text.index("### 13.3")]
    listed = {float(v) for v in _re.findall(r"`(0\.[0-9]{10,})`", section)} | {0.0, 0.5, 1.0}
    seen = {abs(v) for n in SUPPORTED for part in unit_roots(n) for v in part}
    assert seen == listed
    C, S = unit_roots(10)
    # cos(pi/5) = (1 + sqrt 5)/4 = 0.80901699437494742410...: this double is nearer than either neighbour
    assert C[1] == float.fromhex("0x1.9e3779b97f4a8p-1") and S[0] == 0.0 and C[5] == -1.0


@pytest.mark.parametrize("name", ("penrose-p3", "pinwheel"))
def test_the_start_tile_is_reflected_exactly_when_its_configuration_is(name):
    """A reflected configuration's tile has a map of negative determinant (its children's parities
    follow from it), so the start tile of a realisation must be reflected exactly when its
    configuration is: else the realised patch would be the mirror image of the tiling."""
    D = system_sampler(name).doubles
    seen = set()
    for seed in range(40):
        trace = {}
        sample_system(name, 50, seed=seed, root_trace=trace)
        a, b, c, d = trace["start_map"][:4]
        seen.add(D.reflected[trace["start_cfg"]])
        assert (a * d - b * c < 0) == D.reflected[trace["start_cfg"]]
    assert seen == {False, True}


def test_the_default_placement_is_chosen_by_the_size_asked(tmp_path):
    """``auto``: optimized below 65,536 points, large-n from there (the pinwheel, and a system with a
    placements.json); centroid for a system without one."""
    import shutil

    import pinsym
    from pinsym.tables.directory import write_sums
    from pinsym.sampling.offsets import LARGE_N_FROM

    for n in (LARGE_N_FROM - 1, LARGE_N_FROM):
        wanted = "large-n" if n >= LARGE_N_FROM else "optimized"
        assert np.array_equal(pinsym.sample(n, seed=3), pinsym.sample(n, seed=3, placement=wanted))
        assert np.array_equal(sample_system("penrose-p3", n, seed=3), sample_system("penrose-p3", n, seed=3, placement=wanted))
    assert not np.array_equal(pinsym.sample(LARGE_N_FROM, seed=3), pinsym.sample(LARGE_N_FROM, seed=3, placement="optimized"))
    bare = tmp_path / "ammann-beenker"  # the table without its placements.json
    shutil.copytree(system_sampler("ammann-beenker").directory, bare)
    (bare / "placements.json").unlink()
    write_sums(bare)
    assert np.array_equal(sample_system(str(bare), 500, seed=3), sample_system(str(bare), 500, seed=3, placement="centroid"))


def test_area_weights_are_the_tiles_areas_and_cure_p2s_equal_weights():
    """P2's half-kites and half-darts differ in area (golden ratio); weighted by area its bump error
    falls to P3's level (benchmarks/area_weights.py), and the points are the unweighted call's."""
    from pinsym.analysis.integration import integrands

    bump = integrands()["gaussian"]
    plain, weighted = [], []
    for seed in range(8):
        points, w = sample_system("penrose-p2", 1024, seed=seed, weights=True)
        assert np.array_equal(points, sample_system("penrose-p2", 1024, seed=seed))
        assert abs(w.sum() - 1) < 0.02 and len(np.unique(np.round(w / w.min(), 9))) == 2
        assert np.isclose(w.max() / w.min(), (1 + 5 ** 0.5) / 2)
        f = bump.function(points)
        plain.append(f.mean() - bump.exact)
        weighted.append(np.dot(w, f) - bump.exact)
    assert np.sqrt(np.mean(np.square(weighted))) < np.sqrt(np.mean(np.square(plain))) / 5
    with pytest.raises(TypeError, match="weights must be True or False"):
        sample_system("chair", 10, seed=1, weights="yes")


@pytest.mark.parametrize("name", ["ammann-beenker", "penrose-p3", "penrose-p2", "chair"])
def test_every_tile_a_realisation_draws_is_surrounded_by_its_configurations_collar(name):
    """The configuration id the sampler gives each tile is the tile's: its table collar, placed by
    the tile's map, is what surrounds it. (Before child_maps, Ammann-Beenker failed this for about
    half of the tiles: its rhomb's children were placed in their slots' frames, not in the frames
    their strings are read in.)"""
    import json
    import math

    from pinsym.sampling import systems as S
    from pinsym.sampling.stream import make_stream

    D = S.system_sampler(name).doubles
    table = json.loads((ROOT / "tables" / name / "configurations.json").read_text(encoding="utf-8"))
    n_field, names = table["system"]["field"], [p["name"] for p in table["system"]["prototiles"]]
    F, cfg, height = S._draw_root(D, make_stream(7), math.sqrt((1 / 2000) / D.mean_area), (0.0, 0.0, 1.0, 1.0))
    tiles = (*(np.array([v]) for v in F), np.array([cfg]))
    for _ in range(height):
        tiles = S._subdivide(D, tiles, (0.3, 0.3, 0.7, 0.7))

    def corners(q, G):
        return frozenset((round(x, 7), round(y, 7)) for x, y in (S._apply(G, px, py) for px, py in D.polygon[q]))

    maps = list(zip(*tiles[:6]))
    present = {(int(D.proto[c]), corners(int(D.proto[c]), G)) for G, c in zip(maps, tiles[6])}
    checked = 0
    for G, c in zip(maps, tiles[6]):
        row = table["configurations"][int(c)]
        cx, cy = np.mean(list(corners(int(D.proto[c]), G)), axis=0)
        if not (0.45 < cx < 0.55 and 0.45 < cy < 0.55):
            continue
        for t in row["collar"]:  # in the tile's frame; a reflected tile's frame is x -> conj(x) first
            (wr, wi), (o0, o1) = S.element_double(t["linear"], n_field), S.element_double(t["offset"], n_field)
            reflect = t["reflect"]
            if row["reflected"]:
                wi, o1, reflect = -wi, -o1, not reflect
            (m00, m01), (m10, m11) = ((wr, wi), (wi, -wr)) if reflect else ((wr, -wi), (wi, wr))
            a, b, cc, d, e, f = G
            H = (a * m00 + b * m10, a * m01 + b * m11, cc * m00 + d * m10, cc * m01 + d * m11,
                 a * o0 + b * o1 + e, cc * o0 + d * o1 + f)
            q = names.index(t["prototile"])
            assert (q, corners(q, H)) in present, f"configuration {int(c)}: a collar tile is not where its table puts it"
        checked += 1
    assert checked > 10


@pytest.mark.parametrize("bad, error", [(3, TypeError), (None, TypeError), (["chair"], TypeError), ("", ValueError),
                                        ("no-such-tiling", ValueError)])
def test_a_tiling_that_is_no_name_is_refused_naming_it(bad, error):
    with pytest.raises(error, match="tiling"):
        sample_system(bad, 10, seed=1)


@pytest.mark.parametrize("name", ["ammann-beenker", "penrose-p3", "chair"])
def test_the_optimisers_training_patches_give_each_tile_its_configuration(name):
    """The placement optimiser trains on its own patches (``system_patch``): each tile there must be
    of the configuration it is said to be (its table collar, placed by the tile's map, surrounds it),
    so Ammann-Beenker's children are placed by its rows' child_maps there too."""
    import json

    from pinsym.sampling import systems as S
    from pinsym.sampling.system_placements import system_patch

    s = S.system_sampler(name)
    table = json.loads((ROOT / "tables" / name / "configurations.json").read_text(encoding="utf-8"))
    n_field, names = table["system"]["field"], [p["name"] for p in table["system"]["prototiles"]]
    lin, off, cfg = system_patch(s, 3000, seed=5)

    def corners(q, L, o):
        return frozenset((round(x, 7), round(y, 7)) for x, y in (s.polygon[q] @ L.T + o))

    present = {(int(s.proto[c]), corners(int(s.proto[c]), L, o)) for L, o, c in zip(lin, off, cfg)}
    checked = 0
    for L, o, c in zip(lin, off, cfg):
        row = table["configurations"][int(c)]
        if not np.all(np.abs(s.polygon[int(s.proto[c])].mean(axis=0) @ L.T + o - 0.5) < 0.1):
            continue
        frame = L @ np.diag([1.0, -1.0]) if row["reflected"] else L  # the collar's frame: x -> conj(x) first
        for t in row["collar"]:
            (wr, wi), (o0, o1) = S.element_double(t["linear"], n_field), S.element_double(t["offset"], n_field)
            M = np.array([[wr, wi], [wi, -wr]]) if t["reflect"] else np.array([[wr, -wi], [wi, wr]])
            q = names.index(t["prototile"])
            assert (q, corners(q, frame @ M, frame @ np.array([o0, o1]) + o)) in present, \
                f"configuration {int(c)}: a collar tile is not where its table puts it"
        checked += 1
    assert checked > 10


@pytest.mark.parametrize("call", [
    lambda w: sample_system("chair", 100, seed=1, window=w),
    lambda w: sample_system("penrose-p3", 100, seed=1, window=w, density=np.ones((2, 2))),
    lambda w: __import__("pinsym").sample(100, seed=1, window=w),
    lambda w: __import__("pinsym").sample(100, seed=1, window=w, density=np.ones((2, 2))),
], ids=["system", "system-density", "pinwheel", "pinwheel-density"])
def test_a_window_whose_area_per_point_underflows_is_refused_in_one_line(call):
    """A 1e-300 square has no area in doubles: refused as too small (it was a ZeroDivisionError),
    while 1e-150 squares still sample."""
    with pytest.raises(ValueError, match="below the smallest double"):
        call((0.0, 0.0, 1e-300, 1e-300))
    assert len(call((0.0, 0.0, 1e-150, 1e-150))) > 0
