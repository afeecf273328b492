"""The Anderson-Putnam complex, its cohomology and direct limits, the frequency module."""

import copy
import json
import random
import string
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from pinsym.cli import main
from pinsym.geometry.substitution import Level, build, parse_description
from pinsym.geometry.symmetries import Motion, symmetry_groups
from pinsym.tilings import description, load
from pinsym.topology import cohomology
from pinsym.topology.collared import forget_labels
from pinsym.topology.complex import build_complex
from pinsym.topology.frequency import module
from pinsym.topology.limits import describe
from pinsym.topology.smith import cohomology_groups, smith

from test_invariance import relabel

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def chair():
    return cohomology("chair")


@pytest.fixture(scope="module")
def penrose_p2():
    return cohomology("penrose-p2")


@pytest.fixture(scope="module")
def ammann_beenker():
    return cohomology("ammann-beenker")


@pytest.fixture(scope="module")
def pinwheel_rotation():
    """Omega/S^1 of the pinwheel: collared tiles up to rotation, four pieces folded."""
    return cohomology("pinwheel", up_to_rotation=True)


def _groups(result):
    return [h["group"] for h in result.groups]


def test_chair_translation_hull_is_the_literatures(chair):
    assert _groups(chair) == ["Z", "Z[1/2]^2", "Z[1/4] ⊕ Z[1/2]^2"]


def test_penrose_kites_and_darts_translation_hull_is_anderson_putnams(penrose_p2):
    assert _groups(penrose_p2) == ["Z", "Z^5", "Z^8"]


def test_ammann_beenker_translation_hull_is_gaehler_hunton_kellendonks(ammann_beenker):
    """Gähler-Hunton-Kellendonk 2013: Z, Z^5, Z^9, with tiles compared up to the symmetries the
    substitution respects (the rhomb's four; the half-square triangle's chirality is kept)."""
    assert _groups(ammann_beenker) == ["Z", "Z^5", "Z^9"]


@pytest.mark.parametrize("name", ["chair", "penrose_p2", "ammann_beenker", "pinwheel_rotation"])
def test_euler_characteristic_of_cells_cochains_and_cohomology_agree(name, request):
    result = request.getfixturevalue(name)
    ap = result.complex
    assert (ap.d1.shape, ap.d2.shape) == ((ap.vertices, ap.edges), (ap.edges, ap.faces))
    ranks = [h["rank"] for h in result.complex_groups]
    assert ap.vertices - ap.edges + ap.faces == ranks[0] - ranks[1] + ranks[2] == ap.euler


@pytest.mark.parametrize("name", ["chair", "penrose_p2", "ammann_beenker", "pinwheel_rotation"])
def test_cellular_map_commutes_with_coboundaries(name, request):
    ap = request.getfixturevalue(name).complex
    d0, d1 = ap.d1.T, ap.d2.T
    g0, g1, g2 = ap.f0.T, ap.f1.T, ap.f2.T
    assert (d0 @ g0 - g1 @ d0).count_nonzero() == 0 and (d1 @ g1 - g2 @ d1).count_nonzero() == 0
    assert (d1 @ d0).count_nonzero() == 0 and (d0 @ g0).count_nonzero() > 0


@pytest.mark.parametrize("name, area", [("chair", "4"), ("penrose_p2", "3/2+1/2*sqrt5"),
                                        ("ammann_beenker", "3+2*sqrt2"), ("pinwheel_rotation", "5")])
def test_area_factor_is_an_eigenvalue_of_the_map_on_h2(name, area, request):
    """Perron-Frobenius: the frequencies are H^2's eigen-functional for the area factor."""
    result = request.getfixturevalue(name)
    assert any(e.split(" ")[0] == area for e in result.groups[2]["eigenvalues"])


def test_each_collared_tile_has_its_children_in_the_complex(chair):
    ap = chair.complex
    children = ap.f2.sum(axis=0)
    assert (children == 4).all()  # the chair has four children


def _relabelled(name, letters, shifts, reverse_order):
    data = copy.deepcopy(description(name))
    old = [s for p in data["prototiles"] for s, _ in p["points"]]
    mapping = dict(zip(old, letters))
    for p, shift in zip(data["prototiles"], shifts):
        pts = [[mapping[s], x] for s, x in p["points"]]
        k = shift % len(pts)
        p["points"] = pts[k:] + pts[:k]
        if "glue" in p:
            p["glue"] = [mapping[s] for s in p["glue"]]
    if reverse_order:
        data["seed"] = data["prototiles"][0]["name"]
        data["prototiles"] = data["prototiles"][::-1]
    return parse_description(data, "relabelled")


@settings(max_examples=2)
@given(letters=st.permutations(list(string.ascii_uppercase)), shifts=st.lists(st.integers(0, 7), min_size=1, max_size=1))
def test_relabelled_chair_has_the_same_cohomology(letters, shifts, chair):
    """Relabelling symbols and starting corners changes no figure."""
    other = cohomology(_relabelled("chair", letters, shifts, False))
    assert other.groups == chair.groups
    assert other.frequency_module == chair.frequency_module
    assert (other.complex.vertices, other.complex.edges, other.complex.faces) == (
        chair.complex.vertices, chair.complex.edges, chair.complex.faces)


def test_relabelled_penrose_with_prototiles_swapped_has_the_same_cohomology(penrose_p2):
    other = cohomology(_relabelled("penrose-p2", list("QWERTY"), [1, 2], True))
    assert other.groups == penrose_p2.groups
    assert other.frequency_module == penrose_p2.frequency_module


def _same_figures(result, other):
    assert other.groups == result.groups
    assert other.frequency_module == result.frequency_module
    assert (other.complex.vertices, other.complex.edges, other.complex.faces) == (
        result.complex.vertices, result.complex.edges, result.complex.faces)


def _other_corner_called_a(name: str, proto: str) -> dict:
    """The description with every child of prototile ``proto`` placed from the other end of a
    half-turn symmetry (for the Ammann-Beenker rhomb: its other acute corner is its A): the same
    tiles, each labelled differently."""
    data = copy.deepcopy(description(name))
    system = parse_description(data, name)
    F, q = system.F, [p.name for p in system.prototiles].index(proto)
    turn = next(s.motion for s in symmetry_groups(system)[q] if not s.reflect and s.perm[0] != 0)
    for p, kids in zip(system.prototiles, system.children):
        moved = [Motion(c.linear, c.offset, c.reflect).after(F, turn) if c.tile == q else
                 Motion(c.linear, c.offset, c.reflect) for c in kids]
        data["substitution"][p.name] = [{"tile": spec["tile"], "linear": F.text(m.linear), "offset": F.text(m.offset),
                                         "reflect": m.reflect} for spec, m in zip(data["substitution"][p.name], moved)]
    return data


def test_ammann_beenker_with_the_other_acute_corner_called_a_has_the_same_cohomology(ammann_beenker):
    """A rhomb and the rhomb turned half round are one tile: labelling every rhomb child from its
    other acute corner changes no figure (the labelled construction gave another H^2 here)."""
    _same_figures(ammann_beenker, cohomology(parse_description(_other_corner_called_a("ammann-beenker", "rhomb"),
                                                               "relabelled")))


@settings(max_examples=2, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**32 - 1))
def test_randomly_relabelled_ammann_beenker_has_the_same_cohomology(seed, ammann_beenker):
    """Symbols renamed, first points rotated, child slots shuffled, each child map composed with a
    symmetry of its prototile (``test_invariance.relabel``): the same groups, module and complex."""
    _same_figures(ammann_beenker, cohomology(parse_description(relabel(description("ammann-beenker"),
                                                                       random.Random(seed)), "relabelled")))


def _relabel_tiles(system, level, rng):
    """Each tile of a level placed by its map composed with a random symmetry of its prototile."""
    F, groups = system.F, symmetry_groups(system)
    protos, pars, As, Bs = [], [], [], []
    for q, par, a, b in zip(level.proto.tolist(), level.parity.tolist(), level.A.tolist(), level.B.tolist()):
        m = Motion(tuple(Fraction(x, level.scale) for x in a), tuple(Fraction(x, level.scale) for x in b), bool(par))
        m = m.after(F, rng.choice(groups[q]).motion)
        protos.append(q)
        pars.append(int(m.reflect))
        As.append([x * level.scale for x in m.linear])
        Bs.append([x * level.scale for x in m.offset])
    assert all(x.denominator == 1 for row in As + Bs for x in row)
    ints = [[int(x) for x in row] for row in As], [[int(x) for x in row] for row in Bs]
    return Level(level.proto, np.array(pars), np.array(ints[0], dtype=np.int64), np.array(ints[1], dtype=np.int64),
                 level.scale, level.parent, level.slot)


@settings(max_examples=6, deadline=None)
@given(st.sampled_from(["ammann-beenker", "chair"]), st.integers(0, 2**32 - 1))
def test_forgotten_labels_do_not_depend_on_the_labels(name, seed):
    """Every tile relabelled by a symmetry of its prototile: forget_labels gives every tile the
    same placement as before (one tile, one placement)."""
    system = load(name)
    level = build(system, 3).levels[-1]
    groups = symmetry_groups(system)
    one = forget_labels(system, level, groups)
    two = forget_labels(system, _relabel_tiles(system, level, random.Random(seed)), groups)
    assert one.scale == two.scale and np.array_equal(one.parity, two.parity)
    assert np.array_equal(one.A, two.A) and np.array_equal(one.B, two.B)
    assert any(len(g) > 1 for g in groups)


def test_chair_moved_off_the_lattice_has_the_chairs_cohomology(chair):
    """The chair's prototile translated by 1/3 (its mirror's offset then has denominator 3, so the
    relabelled placements need a finer scale): the same groups, module and complex."""
    data = copy.deepcopy(description("chair"))
    system = parse_description(data, "chair")
    F = system.F
    third = tuple(Fraction(int(k == 0), 3) for k in range(F.deg))
    one = tuple(Fraction(int(k == 0)) for k in range(F.deg))
    there, back = Motion(one, third, False), Motion(one, tuple(-x for x in third), False)
    for p in data["prototiles"]:
        p["points"] = [[name, F.text(there.image(F, F.parse_fractions(x)))] for name, x in p["points"]]
    data["substitution"]["L"] = [
        {"tile": "L", "linear": F.text(m.linear), "offset": F.text(m.offset), "reflect": m.reflect}
        for m in (there.after(F, Motion(c.linear, c.offset, c.reflect).after(F, back)) for c in system.children[0])]
    moved = parse_description(data, "moved")
    assert any(q.denominator == 3 for s in symmetry_groups(moved)[0] for q in s.motion.offset)
    _same_figures(chair, cohomology(moved))


def test_tiles_up_to_rotation_with_a_turn_symmetric_prototile_are_refused():
    with pytest.raises(ValueError, match="rotation symmetry"):
        cohomology("ammann-beenker", up_to_rotation=True)


@settings(max_examples=40)
@given(st.lists(st.lists(st.integers(-3, 3), min_size=4, max_size=4), min_size=3, max_size=5))
def test_smith_form_is_a_unimodular_diagonalisation(rows):
    M = np.array(rows, dtype=object)
    U, Ui, diag, V, Vi = smith(M)
    assert np.array_equal(U.dot(Ui), np.eye(len(rows), dtype=np.int64).astype(object))
    assert np.array_equal(V.dot(Vi), np.eye(4, dtype=np.int64).astype(object))
    D = U.dot(M).dot(V)
    expect = np.zeros_like(D)
    for i, d in enumerate(diag):
        expect[i, i] = d
    assert np.array_equal(D, expect) and all(d > 0 for d in diag)


def test_smith_form_chooses_pivots_among_entries_past_float_range():
    """Pivots are chosen by exact absolute value: entries past 1e308 (which a float cannot hold,
    met in the eventual range of a large complex) are no error, and the least one is taken."""
    big = 10**400
    M = np.array([[big, 3], [6, big + 1]], dtype=object)
    U, Ui, diag, V, Vi = smith(M)
    assert diag[0] * diag[1] == abs(big * (big + 1) - 18)  # |det|, unchanged by unimodular U, V
    assert np.array_equal(U.dot(M).dot(V), np.diag(diag).astype(object))


def test_cohomology_of_a_circle_and_of_a_torus():
    one = np.array([[1]], dtype=object)
    circle = cohomology_groups(np.zeros((1, 1), dtype=object), np.zeros((0, 1), dtype=object),
                               one, one, np.zeros((0, 0), dtype=object))
    assert [h.rank for h in circle] == [1, 1, 0]
    torus = cohomology_groups(np.zeros((2, 1), dtype=object), np.zeros((1, 2), dtype=object),
                              one, np.eye(2, dtype=np.int64).astype(object), one)
    assert [h.rank for h in torus] == [1, 2, 1]


def test_projective_plane_has_torsion_in_h2():
    # one vertex, one edge, one face glued along a twice
    rp2 = cohomology_groups(np.zeros((1, 1), dtype=object), np.array([[2]], dtype=object),
                            np.array([[1]], dtype=object), np.array([[1]], dtype=object), np.array([[1]], dtype=object))
    assert [h.rank for h in rp2] == [1, 0, 0] and rp2[2].torsion == [2]


@pytest.mark.parametrize("matrix, group", [
    ([[2, 0], [0, 2]], "Z[1/2]^2"),
    ([[4, 0, 0], [0, 2, 1], [0, 0, 2]], "Z[1/4] ⊕ Z[1/2]^2"),
    ([[1, 1], [1, 0]], "Z^2"),
    ([[1, 1], [0, 2]], "Z ⊕ Z[1/2]"),
    ([[0, 1], [0, 0]], "0"),
    ([[3, 0], [0, 0]], "Z[1/3]"),
    # eigenspace lattices of index 2, yet the group is the sum: the Z[1/3] part is pure, the rest free
    ([[3, 0], [1, 1]], "Z ⊕ Z[1/3]"),
    ([[2, 0], [1, 7]], "lim(Z^2, M)"),  # Z[1/2] and Z[1/7] glued by an element of order 5: no sum
])
def test_direct_limits_are_named_only_where_exact(matrix, group):
    assert describe(np.array(matrix, dtype=object))["group"] == group


def test_pinwheel_table_frequencies_give_moustafas_module():
    """Moustafa, arXiv:0906.2107: the pinwheel's gap-labelling group is (1/264)Z[1/5]."""
    table = json.loads((ROOT / "tables" / "pinwheel" / "configurations.json").read_text())
    values = [(Fraction(c["frequency"]), Fraction(0)) for c in table["configurations"]]
    assert module(values, (Fraction(5), Fraction(0)), 1)["text"] == "(1/264)Z[1/5]"


def test_quadratic_frequency_module_is_a_rational_multiple_of_the_ring():
    phi2 = (Fraction(3, 2), Fraction(1, 2))
    assert module([(Fraction(1, 4), Fraction(0))], phi2, 5)["text"] == "(1/4)Z[3/2+1/2*sqrt5]"


def test_translation_complex_of_the_pinwheel_is_refused():
    with pytest.raises(ValueError, match="infinitely many orientations"):
        build_complex(load("pinwheel"))


def test_cli_prints_groups_eigenvalues_size_and_time(capsys):
    assert main(["cohomology", "--tiling", "chair"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[:3] == ["H^0 = Z", "H^1 = Z[1/2]^2", "H^2 = Z[1/4] ⊕ Z[1/2]^2"]
    assert out[3].startswith("literature: H^0, H^1, H^2 = Z, Z[1/2]^2, Z[1/4] ⊕ Z[1/2]^2 (Anderson-Putnam 1998")
    assert out[4].startswith("eigenvalues on H^0: 1") and out[6] == "eigenvalues on H^2: 2 (x2), 4"
    assert any(line.startswith("complex: V = 50, E = 100, F = 56") for line in out)
    assert out[-1].startswith("time: ")


@pytest.mark.parametrize("argv, message", [
    (["cohomology", "--tiling", "nosuch"], "unknown tiling"),
    (["cohomology", "--tiling", "pinwheel"], "infinitely many orientations"),
    (["cohomology", "--tiling", "ammann-beenker", "--up-to-rotation"], "rotation symmetry"),
])
def test_cli_refuses_with_one_line(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_reduced_complex_has_the_full_complexs_cohomology_and_maps(chair):
    """The fast road (unit-pivot reduction, then Smith form) against Smith form on every cell."""
    from pinsym.topology.reduction import reduce_complex

    ap = chair.complex
    full = cohomology_groups(*(m.T.toarray().astype(object) for m in (ap.d1, ap.d2, ap.f0, ap.f1, ap.f2)))
    small = reduce_complex([ap.d1.T, ap.d2.T], [ap.f0.T, ap.f1.T, ap.f2.T])
    fast = cohomology_groups(*small.differentials, *small.maps)
    assert sum(d.shape[1] for d in small.differentials) < ap.vertices + ap.edges
    for h, g in zip(full, fast):
        assert (h.rank, h.torsion) == (g.rank, g.torsion)
        assert describe(h.free_map) == describe(g.free_map)


@pytest.mark.parametrize("matrix, text", [
    ([[2, -1], [1, 2]], ["2+i", "2-i"]),
    ([[0, -1], [1, -1]], ["-1/2+1/2*i*sqrt3", "-1/2-1/2*i*sqrt3"]),
    ([[1, 1], [1, 0]], ["1/2+1/2*sqrt5", "1/2-1/2*sqrt5"]),
    ([[2, 0], [0, 2]], ["2 (x2)"]),
])
def test_eigenvalues_are_printed_exactly(matrix, text):
    from pinsym.topology.limits import eigenvalue_text

    assert eigenvalue_text(np.array(matrix, dtype=object)) == text


def test_pinwheel_collared_tiles_up_to_rotation_give_moustafas_module(pinwheel_rotation):
    """pinsym's own 108 collared tiles up to rotation (the 108 configurations), their exact
    frequencies: (1/264)Z[1/5] (Moustafa, arXiv:0906.2107)."""
    assert pinwheel_rotation.complex.faces == 108
    assert pinwheel_rotation.frequency_module["text"] == "(1/264)Z[1/5]"


def test_pinwheel_omega_mod_rotation_is_computed(pinwheel_rotation):
    """Ȟ*(Omega/S^1) as computed (proofs/cohomology.md: it differs from the one value found in
    the literature by five unimodular eigenvalues on H^2 and the torsion Z/5)."""
    groups = pinwheel_rotation.groups
    assert _groups(pinwheel_rotation) == ["Z", "Z", "lim(Z^8, M) ⊕ Z/2"]
    assert groups[2]["eigenvalues"] == ["-1 (x3)", "1 (x2)", "5", "sqrt3", "-sqrt3"]
    assert (groups[2]["sum"], groups[2]["index"]) == ("Z^5 ⊕ Z[1/5] ⊕ Z[1/3]^2", 264)
    assert (groups[2]["glue"], groups[2]["decomposable"]) == ([11], False)


def test_folded_pieces_are_half_edges_to_a_midpoint_vertex(pinwheel_rotation):
    """A piece a half-turn maps onto itself reversed is one half-edge, from its (identified) ends
    to a vertex of its own at the midpoint, and every tile runs along it and back (no boundary)."""
    ap = pinwheel_rotation.complex
    d1, d2 = ap.d1.toarray(), ap.d2.toarray()
    half_edges = [e for e in range(ap.edges) if not d2[e].any()]
    assert ap.folded == len(half_edges) == 4
    midpoints = set()
    for e in half_edges:
        column = d1[:, e]
        assert sorted(column[column != 0].tolist()) == [-1, 1]
        mid = int(np.flatnonzero(column == 1)[0])
        assert np.count_nonzero(d1[mid]) == 1  # nothing else ends at a midpoint
        midpoints.add(mid)
    assert len(midpoints) == 4


def test_relabelled_pinwheel_has_the_same_omega_mod_rotation(pinwheel_rotation):
    other = cohomology(_relabelled("pinwheel", list("WXYZ"), [2], False), up_to_rotation=True)
    assert other.groups == pinwheel_rotation.groups
    ap, bp = other.complex, pinwheel_rotation.complex
    assert (ap.vertices, ap.edges, ap.faces, ap.folded) == (bp.vertices, bp.edges, bp.faces, bp.folded)


@pytest.mark.parametrize("orders, matrix, limit", [
    ([2], [[1]], [2]), ([2], [[0]], []), ([4], [[2]], []), ([6], [[1]], [2, 3]), ([9], [[2]], [9]),
    ([4, 2], [[1, 0], [0, 1]], [2, 4]), ([2, 2], [[0, 1], [0, 0]], []),
])
def test_torsion_limit_is_the_eventual_image(orders, matrix, limit):
    from pinsym.topology.limits import torsion_limit

    assert torsion_limit(orders, matrix) == limit


def test_glued_pieces_are_named_as_contained_with_their_index_and_not_a_sum():
    """M = [[2, 0], [1, 7]] on Z^2 = {(x, y) : x = y mod 5} in its eigenbasis: the limit holds
    Z[1/2](5, 0) + Z[1/7](0, 5) with index 5 and the element (1, 1), so it is no sum of rank-one
    groups (its 2- and 7-divisible parts would be summands, and their sum is not pure)."""
    out = describe(np.array([[2, 0], [1, 7]], dtype=object))
    assert (out["group"], out["sum"], out["index"], out["glue"], out["decomposable"]) == (
        "lim(Z^2, M)", "Z[1/7] ⊕ Z[1/2]", 5, [5], False)


def test_pinwheel_cells_up_to_rotation_are_those_its_tiles_meet_in(pinwheel_rotation):
    """Independently of the closure under substitution: the vertices and pieces of the complete
    tiles of a depth-6 patch, identified wherever two of them meet there (with the direction of
    each piece), fall into the same classes, and the same four pieces are folded."""
    from pinsym.topology.collared import Registry, read_level
    from pinsym.topology.complex import _UnionFind

    system = load("pinwheel")
    patch = build(system, 6)
    level = forget_labels(system, patch.levels[-1], symmetry_groups(system), False)
    cells = read_level(system, level, Registry(system.F, True), int(patch.levels[0].proto[0]))
    vertices, pieces = _UnionFind(), _UnionFind()
    first_at_point, first_on_segment = {}, {}
    for t in np.flatnonzero(cells.tile_type >= 0).tolist():
        T = int(cells.tile_type[t])
        points = [j for j in range(len(system.prototiles[int(level.proto[t])].points))
                  if cells.group_vertex[cells.point_group[t, j]]]
        for j in points:
            g = int(cells.point_group[t, j])
            vertices.add((T, j))
            vertices.union((T, j), first_at_point.setdefault(g, (T, j)))
        for k, (ja, jb) in enumerate(zip(points, points[1:] + points[:1])):
            ga, gb = int(cells.point_group[t, ja]), int(cells.point_group[t, jb])
            pieces.add((T, k))
            other, start = first_on_segment.setdefault((min(ga, gb), max(ga, gb)), ((T, k), ga))
            pieces.union((T, k), other, 1 if start == ga else -1)
    ap = pinwheel_rotation.complex
    assert len({vertices.find(x)[0] for x in vertices.parent}) == ap.vertices - ap.folded
    assert len({pieces.find(x)[0] for x in pieces.parent}) == ap.edges
    assert len(pieces.folded) == ap.folded


@settings(max_examples=30, deadline=None)
@given(diagonal=st.lists(st.sampled_from([1, -1, 2, 3, 5, 6, 7]), min_size=2, max_size=3),
       below=st.lists(st.integers(-3, 3), min_size=3, max_size=3),
       moves=st.lists(st.tuples(st.integers(0, 2), st.integers(0, 2), st.integers(-2, 2)), max_size=6))
def test_a_direct_limits_name_does_not_depend_on_the_basis(diagonal, below, moves):
    """lim(Z^r, M) and lim(Z^r, P M P^-1) are one group (P unimodular): one name (or, unnamed, one
    sum, index and gluing) and one set of eigenvalues, for M lower triangular (its pieces glued or
    not); a diagonal M is always named (its pieces are the coordinate axes)."""
    import sympy

    r = len(diagonal)
    M = np.diag(np.array(diagonal, dtype=object))
    for k, (i, j) in enumerate([(1, 0), (2, 0), (2, 1)][: r * (r - 1) // 2]):
        M[i, j] = below[k]
    P = np.eye(r, dtype=np.int64).astype(object)
    for i, j, a in moves:
        if i < r and j < r and i != j:
            E = np.eye(r, dtype=np.int64).astype(object)
            E[i, j] = a
            P = E.dot(P)
    Pi = np.array([[int(x) for x in row] for row in sympy.Matrix(P.tolist()).inv().tolist()], dtype=object)
    keys = ("group", "eigenvalues", "sum", "index", "glue", "decomposable")
    plain, moved = describe(M), describe(P.dot(M).dot(Pi))
    assert [plain.get(k) for k in keys] == [moved.get(k) for k in keys]
    assert plain["exact_form"] or any(below[: r * (r - 1) // 2])
