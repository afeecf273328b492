"""Any tiling as data: the generic engine against the hand-written pinwheel road, the literature,
the sympy reference field, and its own table checker."""

import json
import random
from fractions import Fraction

import numpy as np
import pytest
from sympy import im, re, sign

from pinsym.cli import main
from pinsym.exact.cyclotomic import SUPPORTED, field, reference
from pinsym.geometry.marked_points import vertex_stars
from pinsym.geometry.substitution import build, parse_description
from pinsym.geometry.symmetries import orientations
from pinsym.sampling.systems import sample_system
from pinsym.symbolic.closure import closure
from pinsym.symbolic.derived import closure_from
from pinsym.symbolic.rules import child_strings
from pinsym.symbolic.strings import PAPER_EXAMPLE
from pinsym.tables.shipped import shipped_table_dir
from pinsym.tables.systems import check_system_table, derive_rules, enumerate_system
from pinsym.tilings import NAMES, description, load

SYSTEMS = ("ammann-beenker", "chair", "penrose-p2", "penrose-p3", "pinwheel", "pinwheel-1-3")


@pytest.fixture(scope="module")
def enumerated():
    return {name: enumerate_system(load(name)) for name in ("ammann-beenker", "chair", "penrose-p2", "penrose-p3")}


class TestField:
    @pytest.mark.parametrize("n", sorted(SUPPORTED))
    def test_products_and_signs_match_the_sympy_reference(self, n):
        F = field(n)
        rng = random.Random(n)
        for _ in range(6):
            x = np.array([rng.randint(-9, 9) for _ in range(F.deg)])
            y = np.array([rng.randint(-9, 9) for _ in range(F.deg)])
            exact = reference(n, F.mul(x, y))
            assert (exact - reference(n, x) * reference(n, y)).expand().equals(0)
            value = reference(n, x)
            assert int(F.sign_re(x)) == int(sign(re(value))) and int(F.sign_im(x)) == int(sign(im(value)))

    def test_the_int64_path_falls_back_to_python_integers_without_error(self):
        F = field(10)
        big = np.array([3 ** 39, -(3 ** 38), 5, 7])
        assert F.mul(big, big).dtype == object
        assert int(F.sign_re(F.mul(big, F.conj(big)))) == 1  # |x|^2 > 0


@pytest.fixture(scope="module")
def pinwheel_depth_7():
    patch = build(load("pinwheel"), 7)
    return patch, derive_rules(patch)


@pytest.fixture(scope="module")
def rules(pinwheel_depth_7):
    return pinwheel_depth_7[1][0]


def star_counts(stars):
    return len(stars["decorated"]), len(stars["decorated_up_to_mirror"]), len(stars["shape"])


class TestPinwheelThroughTheEngine:
    def test_derived_rules_equal_the_hand_written_rules(self, rules):
        assert len(rules) == 108
        assert all(rules[s] == child_strings(s) for s in rules)

    def test_generic_closure_from_one_seed_gives_the_108_strings(self, rules):
        assert set(closure_from(PAPER_EXAMPLE, rules)) == set(closure())

    def test_orientations_are_infinitely_many(self):
        assert orientations(load("pinwheel")) == {"P": None}

    def test_16_vertex_stars_11_up_to_mirror_16_by_shape(self, pinwheel_depth_7):
        # by shape: A (edges AB = 1, AC = 2) of a tile and of its mirror image are different corners
        patch, (_, _, bottom) = pinwheel_depth_7
        assert star_counts(vertex_stars(patch.system, bottom, patch.levels[-1])) == (16, 11, 16)


class TestLiterature:
    def test_penrose_rhombs_have_8_vertex_stars_with_marks_and_7_by_shape(self, enumerated):
        stars = enumerated["penrose-p3"]["vertex_stars"]
        assert len(stars["decorated"]) == 8 and len(stars["shape"]) == 7

    def test_kites_and_darts_have_the_7_vertex_stars(self, enumerated):
        assert len(enumerated["penrose-p2"]["vertex_stars"]["decorated"]) == 7

    @pytest.mark.parametrize("name", ["penrose-p2", "penrose-p3"])
    def test_penrose_prototiles_take_10_orientations_and_inflate_by_phi_squared(self, enumerated, name):
        result = enumerated[name]
        assert set(result["orientations"].values()) == {10}
        assert result["area_factor"] == "3/2+1/2*sqrt5" and result["ok"]

    def test_the_chair_takes_4_orientations_and_inflates_area_by_4(self, enumerated):
        assert enumerated["chair"]["orientations"] == {"L": 4} and enumerated["chair"]["area_factor"] == "4"

    def test_ammann_beenker_has_the_6_vertex_types_and_a_rhomb_in_4_orientations(self, enumerated):
        # the six vertex configurations of Ammann-Beenker (coordination 3 to 8) [BG13 6.1]
        result = enumerated["ammann-beenker"]
        assert star_counts(result["vertex_stars"])[2] == 6 and result["area_factor"] == "3+2*sqrt2"
        assert result["orientations"] == {"rhomb": 4, "triangle": 8} and result["ok"]

    def test_the_chair_has_12_vertex_stars_8_up_to_its_mirror_symmetry_12_by_shape(self, enumerated):
        # never reflected, yet closed under x -> i conj(x): mirror images are found geometrically
        stars = enumerated["chair"]["vertex_stars"]
        assert star_counts(stars) == (12, 8, 12)


class TestDescriptions:
    def test_every_builtin_description_is_json_data(self):
        for name in NAMES:
            data = json.loads(json.dumps(description(name)))
            assert parse_description(data, name).name == name

    @pytest.mark.parametrize("change, message", [
        (lambda d: d.update(field=7), "field: n must be one of"),
        (lambda d: d["prototiles"][0]["points"].reverse(), "counter-clockwise"),
        (lambda d: d.update(colour="red"), "unknown key 'colour'"),
        (lambda d: d["substitution"]["L"].pop(), "areas do not add up"),
        (lambda d: d["substitution"]["L"][0].update(linear="1/3"), "same scale"),
        (lambda d: d["prototiles"][0]["points"][1].__setitem__(1, "1+"), "points[1]: not an exact number"),
    ])
    def test_a_bad_description_gets_a_one_line_error(self, change, message):
        data = json.loads(json.dumps(description("chair")))
        change(data)
        with pytest.raises(ValueError) as info:
            parse_description(data, "chair.json")
        assert message in str(info.value) and "\n" not in str(info.value)

    def test_enumerate_runs_a_users_description_file(self, tmp_path, capsys):
        path = tmp_path / "my-chair.json"
        data = dict(description("chair"), name="my-chair")
        path.write_text(json.dumps(data))
        code = main(["enumerate", "--tiling", str(path), "--out", str(tmp_path)])
        out = capsys.readouterr().out
        assert code == 0 and "14 configurations" in out and "orientations: L 4" in out
        assert main(["check-table", str(tmp_path / "my-chair")]) == 0

    def test_a_broken_description_file_exits_2_with_one_line(self, tmp_path, capsys):
        path = tmp_path / "bad.json"
        path.write_text('{"name": "x", "field": 4, ')
        assert main(["enumerate", "--tiling", str(path)]) == 2
        err = capsys.readouterr().err
        assert err.startswith("pinsym: error: ") and err.count("\n") == 1 and "bad.json" in err


class TestTables:
    @pytest.mark.parametrize("name", SYSTEMS)
    def test_each_shipped_system_table_passes_check_table(self, name):
        # derived afresh too, except the (1,3) pinwheel, whose closure takes minutes (benchmarks/bench_tilings.py)
        derive = name != "pinwheel-1-3"
        message = check_system_table(f"{shipped_table_dir()}/{name}", derive=derive)
        assert "ok" in message and (not derive or "equal to the table its description derives" in message)

    def test_a_changed_frequency_is_caught(self, tmp_path):
        src = f"{shipped_table_dir()}/chair"
        table = json.loads(open(f"{src}/configurations.json").read())
        table["configurations"][0]["frequency"] = "1/2"
        (tmp_path / "chair").mkdir()  # a table lies in a directory named after its system
        (tmp_path / "chair" / "configurations.json").write_text(json.dumps(table, indent=1) + "\n")
        import hashlib

        digest = hashlib.sha256((tmp_path / "chair" / "configurations.json").read_bytes()).hexdigest()
        (tmp_path / "chair" / "SHA256SUMS").write_text(f"{digest}  configurations.json\n")
        with pytest.raises(ValueError, match="sum to|f M"):
            check_system_table(tmp_path / "chair")

    def test_a_moved_collar_tile_is_caught(self, tmp_path):
        table = json.loads(open(f"{shipped_table_dir()}/chair/configurations.json", encoding="utf-8").read())
        table["configurations"][3]["collar"][0]["offset"] = "7"
        from pinsym.tables.systems import write_system_table

        write_system_table(table, tmp_path)
        with pytest.raises(ValueError, match="configurations\\[3\\]: the string is not the one its collar shows"):
            check_system_table(tmp_path / "chair")

    def test_shipped_tables_regenerate_byte_identically(self, enumerated, tmp_path):
        from pinsym.tables.systems import build_system_table, system_table_json

        for name, result in enumerated.items():
            shipped = open(f"{shipped_table_dir()}/{name}/configurations.json", encoding="utf-8").read()
            assert system_table_json(build_system_table(result)) == shipped


class TestSampler:
    @pytest.mark.parametrize("name", SYSTEMS)
    def test_samples_are_n_points_in_the_unit_square_and_reproducible(self, name):
        pts = sample_system(name, 2000, seed=3)
        assert pts.shape == (2000, 2) and ((pts >= 0) & (pts <= 1)).all()
        assert np.array_equal(pts, sample_system(name, 2000, seed=3))

    def test_points_are_one_per_tile_so_no_two_coincide(self):
        pts = sample_system("penrose-p3", 5000, seed=0)
        assert len(np.unique(np.round(pts, 12), axis=0)) == 5000

    def test_sample_cli_with_tiling(self, tmp_path, capsys):
        out = tmp_path / "p.npy"
        assert main(["sample", "--tiling", "chair", "-n", "4096", "-s", "1", "-o", str(out)]) == 0
        assert np.load(out).shape == (4096, 2) and "Generated 4,096 samples of chair" in capsys.readouterr().out

    @pytest.mark.parametrize("name", ["chair", "penrose-p3"])
    def test_points_are_spread_evenly_over_the_square(self, name):
        pts = sample_system(name, 40000, seed=5)
        quadrants = np.bincount((pts[:, 0] > 0.5) * 2 + (pts[:, 1] > 0.5), minlength=4)
        assert np.all(np.abs(quadrants - 10000) < 300)

    def test_a_users_description_file_can_be_sampled(self, tmp_path):
        path = tmp_path / "mine.json"
        path.write_text(json.dumps(dict(description("chair"), name="mine")))
        assert sample_system(str(path), 500, seed=0).shape == (500, 2)

    def test_bad_n_is_a_value_error_naming_n(self):
        with pytest.raises(ValueError, match="number of points must be at least 1"):
            sample_system("chair", 0)

    def test_an_edited_table_is_refused_by_its_checksums_and_a_fifo_does_not_block(self, tmp_path):
        import os
        import shutil

        copy = tmp_path / "chair"
        shutil.copytree(f"{shipped_table_dir()}/chair", copy)
        assert np.array_equal(sample_system(str(copy), 300, seed=2), sample_system("chair", 300, seed=2))
        table = copy / "configurations.json"
        table.write_text(table.read_text().replace('"count"', '"count" ', 1))
        with pytest.raises(ValueError, match="wrong checksum for configurations.json"):
            sample_system(str(copy), 300, seed=2)
        fifo = tmp_path / "fifo" / "configurations.json"
        fifo.parent.mkdir()
        os.mkfifo(fifo)
        with pytest.raises(ValueError, match="not a regular file"):
            sample_system(str(fifo.parent), 300, seed=2)

    def test_a_huge_file_is_recognised_as_a_table_from_its_first_bytes(self, tmp_path):
        from pinsym.tables.systems import is_system_table

        path = tmp_path / "huge.json"
        with open(path, "wb") as fh:
            fh.write(b'{\n "schema": "pinsym.system/1",\n')
            fh.truncate(2**40)  # sparse: a terabyte that is never read
        assert is_system_table(path)
        assert not is_system_table(tmp_path)


class TestVertexStarFrequencies:
    def test_the_engines_pinwheel_star_frequencies_are_the_native_tables(self):
        # two roads: stars read off collars with configuration frequencies, and the string road
        from pinsym.symbolic.graph import configuration_graph, frequencies, vertex_star_frequencies

        engine = json.loads(open(f"{shipped_table_dir()}/pinwheel/configurations.json", encoding="utf-8").read())
        native = vertex_star_frequencies(frequencies(configuration_graph()))  # the paper's rules, on strings
        assert dict(zip(engine["vertex_stars"]["decorated"], engine["vertex_stars"]["frequencies"])) == \
            {s["star"]: str(s["frequency"]) for s in native}

    @pytest.mark.parametrize("name", ["ammann-beenker", "chair", "penrose-p2", "penrose-p3"])
    def test_corners_counted_at_the_stars_are_the_tiles_corners(self, enumerated, name):
        # each letter of a star is one tile's point there: summing its corners over the stars,
        # weighted by the stars' frequencies, must give the mean number of corners per tile
        result = enumerated[name]
        system = result["system"]
        corner = {sym.upper(): c for p in system.prototiles for sym, c in zip(p.symbols, p.corners)}
        proto = {sym: q for q, p in enumerate(system.prototiles) for sym in p.symbols}
        at_stars = [Fraction(0), Fraction(0)]
        for star, (a, b) in result["star_frequencies"].items():
            k = sum(corner[ch.upper()] for ch in star if ch.isalpha())
            at_stars = [at_stars[0] + k * a, at_stars[1] + k * b]
        per_tile = [Fraction(0), Fraction(0)]
        for s, (a, b) in result["frequencies"].items():
            k = sum(system.prototiles[proto[s[0].upper()]].corners)
            per_tile = [per_tile[0] + k * a, per_tile[1] + k * b]
        assert at_stars == per_tile


class TestClosureFromCollars:
    @pytest.mark.parametrize("name", ["chair", "ammann-beenker"])
    def test_collar_rules_are_the_rules_an_exact_patch_derives(self, name):
        from pinsym.geometry.collared import collar_closure

        system = load(name)
        found = collar_closure(system)
        patch_rules, _, _ = derive_rules(build(system, 5))
        assert found.rules == patch_rules
        # memory grows with the configurations: here each string has exactly one collar
        assert found.collars == len(found.rules)

    def test_verify_reads_an_exact_patch_and_agrees(self):
        result = enumerate_system(load("chair"), depth=6, verify=True)
        assert dict((name, passed) for name, passed, _ in result["checks"])["patch"] and result["ok"]

    def test_a_seed_that_is_no_configuration_is_one_line(self, tmp_path, capsys):
        assert main(["enumerate", "--tiling", "chair", "--seed", "AAAA-BH", "--out", str(tmp_path)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "'AAAA-BH'" in err

    def test_depth_without_verify_is_refused(self):
        with pytest.raises(ValueError, match="give --verify too"):
            enumerate_system(load("chair"), depth=6)

    def test_a_patch_too_big_is_refused_before_any_work(self, tmp_path, capsys):
        assert main(["enumerate", "--tiling", "ammann-beenker", "--verify", "--depth", "14", "--out", str(tmp_path)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "63,018,038,201 tiles" in err and "GiB" in err


@pytest.mark.parametrize("name", ["chair", "pinwheel"])
def test_the_modular_eigenvector_is_the_exact_eliminations(name, monkeypatch):
    """Rational frequencies are proposed modulo primes (CRT, rational reconstruction) and checked
    exactly; the plain elimination over Fractions gives the same vector."""
    from pinsym.geometry.collared import collar_closure
    from pinsym.symbolic import derived

    system = load(name)
    found = collar_closure(system)
    g = derived.graph(derived.closure_from(found.seed, found.rules))
    fast = derived.frequencies(g, system.area_factor, system.F.d)
    monkeypatch.setattr(derived, "_rational_solution", lambda rows, n: None)
    assert derived.frequencies(g, system.area_factor, system.F.d) == fast


def test_a_wrong_modular_proposal_is_caught_by_the_exact_check(monkeypatch):
    from pinsym.geometry.collared import collar_closure
    from pinsym.symbolic import derived

    system = load("chair")
    found = collar_closure(system)
    g = derived.graph(derived.closure_from(found.seed, found.rules))
    monkeypatch.setattr(derived, "_rational_solution", lambda rows, n: [(Fraction(1), Fraction(0))] * n)
    with pytest.raises(ValueError, match="no eigenvector"):
        derived.frequencies(g, system.area_factor, system.F.d)


def test_the_pinwheels_table_is_the_paper_road_up_to_renumbering():
    """tables/pinwheel/ (pinsym.system/1, the engine's) holds the strings, children and frequencies of
    the paper's road (hand-written rules, closure, graph), and the sampler's numbering of it
    (pinsym.tables.pinwheel_view) is the paper's canonical order of the graph module, two
    implementations of one rule."""
    from pathlib import Path

    from pinsym.symbolic.closure import closure
    from pinsym.symbolic.graph import canonical_ids, configuration_graph, frequencies
    from pinsym.tables.pinwheel_view import pinwheel_view

    root = Path(__file__).resolve().parent.parent / "tables"
    system = json.loads((root / "pinwheel" / "configurations.json").read_text(encoding="utf-8"))
    rules = closure()
    graph = configuration_graph(rules)
    paper = {s: (list(rules[s]), str(f)) for s, f in frequencies(graph).items()}
    rows = system["configurations"]
    assert {r["string"]: ([rows[c]["string"] for c in r["children"]], r["frequency"]) for r in rows} == paper
    view = pinwheel_view(system)["configurations"]
    assert {r["string"]: r["id"] for r in view} == canonical_ids(graph)
