"""Both table checkers refuse every kind of damage to a correct table, with one line and exit 2.

The checkers are ``pinsym check-table`` (the loader's checks plus the canonical text) and the
independent, standard-library ``proofs/check_table.py``, which re-derives the table from the file
alone. Each damaged table is written canonically with a fresh SHA256SUMS, so no checksum or
formatting check can catch it: only the checks of the content can. Several kinds below (marked
"accepted before") were accepted by the checkers this suite was written against.
"""

import contextlib
import copy
import importlib.util
import io
import json
import shutil
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pinsym.cli import main
from pinsym.tables.directory import table_json, write_sums
from pinsym.tilings import NAMES

ROOT = Path(__file__).resolve().parents[1]
TABLE = json.loads((ROOT / "tables" / "configurations.json").read_text(encoding="utf-8"))
ROWS = TABLE["configurations"]
SPEC = importlib.util.spec_from_file_location("check_table", ROOT / "proofs" / "check_table.py")
INDEPENDENT = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(INDEPENDENT)


def relabel(table, new_id):
    """Renumber the configurations by ``new_id`` (old id -> new id), every reference with them."""
    rows = table["configurations"]
    out = [None] * len(rows)
    for row in rows:
        out[new_id[row["id"]]] = {**row, "id": new_id[row["id"]], "mirror": new_id[row["mirror"]],
                                  "children": [new_id[c] for c in row["children"]]}
    table["configurations"] = out


def swap(rows, a, b, key):
    rows[a][key], rows[b][key] = rows[b][key], rows[a][key]


def swap_in_pairs(rows, a, b, key):
    """Exchange ``key`` between the mirror pairs of '+' rows a and b, consistently in both members."""
    swap(rows, a, b, key)
    swap(rows, a + 1, b + 1, key)


def equal_frequency_pair():
    """Two '+' rows of distinct pairs with one frequency (and different children)."""
    by_frequency = {}
    for row in ROWS[::2]:
        by_frequency.setdefault(row["frequency"], []).append(row["id"])
    return next(ids[:2] for ids in by_frequency.values() if len(ids) > 1)


def translate(tile, dx, dy):
    return {**tile, **{k: [str(Fraction(tile[k][0]) + dx), str(Fraction(tile[k][1]) + dy)] for k in "ABC"}}


def children_swapped_in_a_mirror_pair(t):  # accepted before
    for row in t["configurations"][:2]:
        row["children"][0], row["children"][1] = row["children"][1], row["children"][0]


def mirror_pairs_renumbered(t):  # accepted before: pairs 0 and 1 change places
    relabel(t, {i: (i + 2 if i < 2 else i - 2 if i < 4 else i) for i in range(len(ROWS))})


def mirror_pair_members_exchanged(t):
    relabel(t, {i: i ^ 1 if i < 2 else i for i in range(len(ROWS))})


def collar_coordinate_moved(t):  # accepted before
    for row in t["configurations"][8:10]:
        row["collar"][0]["A"][0] = "7/3"


def collar_tile_translated(t):  # accepted before
    for row in t["configurations"][8:10]:
        row["collar"][2] = translate(row["collar"][2], Fraction(1, 5), 0)


def collar_tile_translated_far_away(t):
    for row in t["configurations"][8:10]:
        row["collar"][2] = translate(row["collar"][2], 10, 0)


def collar_tile_deleted(t):  # accepted before
    for row in t["configurations"][8:10]:
        del row["collar"][3]


def collar_tile_duplicated(t):
    for row in t["configurations"][8:10]:
        row["collar"].append(row["collar"][0])


def extra_collar_tile_touching_nothing(t):
    for row in t["configurations"][8:10]:
        row["collar"].append(translate(row["collar"][0], 20, 20))


def collar_tile_turned_about_its_corner(t):
    """Collar tile 1 turned by 180 degrees about its A: still a copy of P, in the wrong place."""
    for row in t["configurations"][4:6]:
        tile = row["collar"][1]
        ax, ay = (Fraction(v) for v in tile["A"])
        row["collar"][1] = {**tile, **{k: [str(2 * ax - Fraction(tile[k][0])), str(2 * ay - Fraction(tile[k][1]))]
                                       for k in "BC"}}


def collar_tile_chirality_flipped(t):
    for row in t["configurations"][4:6]:
        row["collar"][1]["chirality"] = "+-"[row["collar"][1]["chirality"] == "+"]


def collar_written_in_a_mirrored_frame(t):
    """Every collar tile reflected across the x axis (chirality flipped with it): the mirror image
    of the collar, but not in the frame where the tile is P."""
    for row in t["configurations"][6:8]:
        row["collar"] = [{"chirality": "+-"[tile["chirality"] == "+"],
                          **{k: [tile[k][0], str(-Fraction(tile[k][1]))] for k in "ABC"}} for tile in row["collar"]]


def collar_coordinate_not_canonical(t):
    for row in t["configurations"][0:2]:
        row["collar"][0]["B"][0] = "-2/2"


def two_collars_exchanged(t):  # accepted before
    swap_in_pairs(t["configurations"], 0, 2, "collar")


def collar_differs_from_its_mirror_images(t):
    swap(t["configurations"], 0, 2, "collar")


def two_strings_exchanged(t):  # accepted before
    swap_in_pairs(t["configurations"], 0, 2, "string")


def children_exchanged_between_rows_of_equal_frequency(t):  # accepted before
    a, b = equal_frequency_pair()
    swap_in_pairs(t["configurations"], a, b, "children")


def string_replaced_by_another_valid_one(t):  # accepted before: valid, and no configuration
    index = next(i for i, row in enumerate(ROWS) if row["string"] == "ADa-BbBbcCcC-CBad-DaA")
    t["configurations"][index]["string"] = "ADa-BbBbcCcC-CBda-DaA"
    t["configurations"][index + 1]["string"] = "ADa-BbBbcCcC-CBda-DaA".swapcase()


def string_with_a_list_that_is_not_a_full_turn(t):
    t["configurations"][6]["string"] = t["configurations"][6]["string"] + "a"


def child_id_out_of_range(t):
    t["configurations"][4]["children"][2] = 10_000


def child_id_negative(t):
    t["configurations"][4]["children"][2] = -1


def mirror_id_broken(t):
    t["configurations"][0]["mirror"] = 3


def chirality_flipped(t):
    t["configurations"][0]["chirality"] = "-"


def frequencies_moved_within_mirror_pairs(t):
    rows = t["configurations"]
    for i, delta in ((0, Fraction(1, 1000)), (2, Fraction(-1, 1000))):
        rows[i]["frequency"] = rows[i + 1]["frequency"] = str(Fraction(rows[i]["frequency"]) + delta)


def frequencies_exchanged_between_pairs(t):
    rows = t["configurations"]
    a = next(i for i in range(2, len(rows), 2) if rows[i]["frequency"] != rows[0]["frequency"])
    swap_in_pairs(rows, 0, a, "frequency")


def frequency_not_in_lowest_terms(t):
    f = Fraction(t["configurations"][0]["frequency"])
    t["configurations"][0]["frequency"] = f"{2 * f.numerator}/{2 * f.denominator}"


def child_map_changed(t):
    t["child_maps"][2]["offset"] = ["1/5", "0"]


def child_maps_exchanged(t):
    t["child_maps"][0], t["child_maps"][1] = t["child_maps"][1], t["child_maps"][0]


def prototile_changed(t):
    t["prototile"]["D"] = ["1", "1/5"]


def count_wrong(t):
    t["count"] = 7


def field_removed(t):
    del t["configurations"][0]["mirror"]


def vertex_star_frequency_changed(t):
    stars = t["vertex_stars"]
    stars[0]["frequency"], stars[1]["frequency"] = stars[1]["frequency"], stars[0]["frequency"]


def vertex_star_dropped(t):
    del t["vertex_stars"][3]


def long_leg_midpoint_listed_as_a_vertex_star(t):
    t["vertex_stars"] = sorted(t["vertex_stars"] + [{"star": "Dd", "frequency": "1/10", "self_mirror": False}],
                               key=lambda star: star["star"])


def vertex_star_self_mirror_flag_flipped(t):
    t["vertex_stars"][0]["self_mirror"] = not t["vertex_stars"][0]["self_mirror"]


def vertex_star_written_clockwise(t):
    t["vertex_stars"][7]["star"] = t["vertex_stars"][7]["star"][::-1]


DAMAGE = [children_swapped_in_a_mirror_pair, mirror_pairs_renumbered, mirror_pair_members_exchanged,
          collar_coordinate_moved, collar_tile_translated, collar_tile_translated_far_away,
          collar_tile_deleted, collar_tile_duplicated, extra_collar_tile_touching_nothing,
          collar_tile_turned_about_its_corner, collar_tile_chirality_flipped,
          collar_written_in_a_mirrored_frame, collar_coordinate_not_canonical, two_collars_exchanged,
          collar_differs_from_its_mirror_images, two_strings_exchanged,
          children_exchanged_between_rows_of_equal_frequency, string_replaced_by_another_valid_one,
          string_with_a_list_that_is_not_a_full_turn, child_id_out_of_range, child_id_negative,
          mirror_id_broken, chirality_flipped, frequencies_moved_within_mirror_pairs,
          frequencies_exchanged_between_pairs, frequency_not_in_lowest_terms, child_map_changed,
          child_maps_exchanged, prototile_changed, count_wrong, field_removed, vertex_star_frequency_changed,
          vertex_star_dropped, long_leg_midpoint_listed_as_a_vertex_star, vertex_star_self_mirror_flag_flipped,
          vertex_star_written_clockwise]


def write(table, directory: Path) -> Path:
    path = directory / "configurations.json"
    path.write_text(table_json(table), encoding="utf-8")
    write_sums(directory)
    return path


def run(checker, path):
    """(exit code, stdout, stderr) of one checker on ``path``, in this process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = checker(path)
    return code, out.getvalue(), err.getvalue()


CHECKERS = {
    "pinsym check-table": lambda path: main(["check-table", str(path)]),
    "proofs/check_table.py": lambda path: INDEPENDENT.main(["check_table.py", str(path)]),
}


@pytest.mark.parametrize("checker", sorted(CHECKERS))
def test_both_checkers_accept_the_committed_table(checker):
    code, out, err = run(CHECKERS[checker], ROOT / "tables" / "configurations.json")
    assert (code, err) == (0, "") and out.count("\n") == 1 and ": OK: " in out


@pytest.mark.parametrize("checker", sorted(CHECKERS))
@pytest.mark.parametrize("damage", DAMAGE, ids=lambda f: f.__name__)
def test_every_damage_is_refused_with_one_line_and_exit_2(damage, checker, tmp_path):
    table = copy.deepcopy(TABLE)
    damage(table)
    assert table != TABLE, "the damage must change the table"
    code, out, err = run(CHECKERS[checker], write(table, tmp_path))
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.endswith("\n") and len(err) > 20, err


@pytest.mark.parametrize("damage, reason", [
    (string_replaced_by_another_valid_one, "the string read off its collar is"),
    (collar_tile_translated_far_away, "do not close up into one turn"),
    (extra_collar_tile_touching_nothing, "touches no point of the tile"),
    (children_exchanged_between_rows_of_equal_frequency, "by subdivision, not id"),
    (children_swapped_in_a_mirror_pair, "by subdivision, not id"),
    (mirror_pairs_renumbered, "out of canonical order"),
    (two_collars_exchanged, "the string read off its collar is"),
    (frequencies_moved_within_mirror_pairs, "eigenvector"),
])
def test_the_independent_checker_names_the_check_that_fails(damage, reason, tmp_path):
    table = copy.deepcopy(TABLE)
    damage(table)
    code, _, err = run(CHECKERS["proofs/check_table.py"], write(table, tmp_path))
    assert code == 2 and reason in err, err


def test_the_independent_checker_refuses_a_child_touched_away_from_its_points(monkeypatch):
    """The completeness induction needs each child's whole collar to be the tiles at its points.
    The pinwheel has it; a reading that lists one tile fewer at a child's points (as a tile
    touching the child elsewhere would look) must be refused."""
    honest = INDEPENDENT.read

    def one_tile_unlisted(own, tiles, at, where):
        string, used = honest(own, tiles, at, where)
        if ", child" in where:
            used = used - {max(used - {tiles.index(own)})}
        return string, used

    INDEPENDENT.check_collars(ROWS)  # the committed table passes
    monkeypatch.setattr(INDEPENDENT, "read", one_tile_unlisted)
    with pytest.raises(INDEPENDENT.Problem, match="away from its points"):
        INDEPENDENT.check_collars(ROWS)


def test_touching_is_decided_exactly_at_a_corner_and_along_an_edge():
    tile = (1, (0, 0), (4, 0), (0, 4))
    assert INDEPENDENT.touches(tile, (1, (4, 0), (8, 0), (4, 4)))      # a common corner
    assert INDEPENDENT.touches(tile, (-1, (2, 2), (4, 4), (4, 2)))    # a corner on the hypotenuse
    assert not INDEPENDENT.touches(tile, (1, (3, 2), (5, 2), (3, 4)))  # one unit of 4 away from it


@pytest.mark.parametrize("damage", [collar_tile_translated, collar_tile_deleted, two_collars_exchanged,
                                    collar_differs_from_its_mirror_images, collar_written_in_a_mirrored_frame],
                         ids=lambda f: f.__name__)
def test_pinsym_check_table_refuses_a_collar_that_does_not_match_its_string(damage, tmp_path):
    table = copy.deepcopy(TABLE)
    damage(table)
    code, _, err = run(CHECKERS["pinsym check-table"], write(table, tmp_path))
    assert code == 2 and "collar" in err, err


@pytest.mark.skipif(shutil.which("node") is None, reason="node is not installed")
@pytest.mark.parametrize("damage", [vertex_star_frequency_changed, vertex_star_dropped,
                                    long_leg_midpoint_listed_as_a_vertex_star, vertex_star_self_mirror_flag_flipped,
                                    vertex_star_written_clockwise], ids=lambda f: f.__name__)
def test_the_javascript_consumer_refuses_wrong_vertex_stars(damage, tmp_path):
    table = copy.deepcopy(TABLE)
    damage(table)
    result = subprocess.run(["node", str(ROOT / "consumers" / "js" / "pinsym-table.mjs"), str(write(table, tmp_path))],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and "vertex_stars" in result.stderr and result.stderr.count("\n") == 1


def test_the_independent_checker_is_a_command_with_this_interface(tmp_path):
    good = subprocess.run([sys.executable, str(ROOT / "proofs" / "check_table.py"),
                           str(ROOT / "tables" / "configurations.json")], capture_output=True, text=True)
    table = copy.deepcopy(TABLE)
    two_strings_exchanged(table)
    bad = subprocess.run([sys.executable, str(ROOT / "proofs" / "check_table.py"), str(write(table, tmp_path))],
                         capture_output=True, text=True)
    assert good.returncode == 0 and good.stdout.count("\n") == 1
    assert bad.returncode == 2 and bad.stdout == "" and bad.stderr.count("\n") == 1


def test_the_independent_checker_imports_nothing_but_the_standard_library():
    source = (ROOT / "proofs" / "check_table.py").read_text()
    imported = {line.split()[1].split(".")[0] for line in source.splitlines()
                if line.startswith(("import ", "from "))}
    assert imported <= set(sys.stdlib_module_names), imported - set(sys.stdlib_module_names)


# ---- pinsym.system/1 tables (tables/<system>/): the independent checker's second format ----
SYSTEMS = ["chair", "penrose-p2", "penrose-p3", "pinwheel"]


def system_table(name):
    return json.loads((ROOT / "tables" / name / "configurations.json").read_text(encoding="utf-8"))


def write_system(table, directory: Path) -> Path:
    """The table with a fresh SHA256SUMS beside it, so that only the checks of the content can refuse it."""
    path = directory / "configurations.json"
    path.write_text(json.dumps(table, indent=1) + "\n", encoding="utf-8")
    write_sums(directory)
    return path


def frequency_moved_between_two_configurations(t):  # the sum is kept
    rows = t["configurations"]
    b = next(i for i, row in enumerate(rows) if row["frequency"] != rows[0]["frequency"])
    swap(rows, 0, b, "frequency")


def child_id_changed(t):  # to another tile of the same prototile and parity: only f M = area_factor f sees it
    rows = t["configurations"]
    old = rows[0]["children"][0]
    rows[0]["children"][0] = next(i for i, row in enumerate(rows) if i != old and
                                  (row["prototile"], row["reflected"]) == (rows[old]["prototile"], rows[old]["reflected"]))


def system_child_id_out_of_range(t):
    t["configurations"][0]["children"][0] = len(t["configurations"])


def area_factor_changed(t):
    t["area_factor"] = {"4": "5", "3/2+1/2*sqrt5": "5/2+1/2*sqrt5"}[t["area_factor"]]


@pytest.mark.parametrize("name", sorted(NAMES))
def test_the_independent_checker_accepts_every_system_table(name):
    code, out, err = run(CHECKERS["proofs/check_table.py"], ROOT / "tables" / name / "configurations.json")
    assert (code, err) == (0, "") and out.count("\n") == 1 and ": OK: " in out and "SHA256SUMS" in out


@pytest.mark.parametrize("name", ["chair", "penrose-p3"])
@pytest.mark.parametrize("damage, reason", [
    (frequency_moved_between_two_configurations, "left eigenvector"),
    (child_id_changed, "left eigenvector"),
    (system_child_id_out_of_range, "ids in range"),
    (area_factor_changed, "left eigenvector"),
], ids=lambda x: getattr(x, "__name__", x))
def test_the_independent_checker_refuses_a_damaged_system_table(name, damage, reason, tmp_path):
    table = system_table(name)
    damage(table)
    assert table != system_table(name), "the damage must change the table"
    code, out, err = run(CHECKERS["proofs/check_table.py"], write_system(table, tmp_path))
    assert code == 2 and out == "" and err.count("\n") == 1 and reason in err, err


@pytest.mark.parametrize("name", ["chair", "penrose-p3"])
def test_the_independent_checker_refuses_a_damaged_checksum(name, tmp_path):
    path = write_system(system_table(name), tmp_path)
    sums = (tmp_path / "SHA256SUMS").read_text(encoding="utf-8")
    (tmp_path / "SHA256SUMS").write_text(("0" if sums[0] != "0" else "1") + sums[1:], encoding="utf-8")
    code, out, err = run(CHECKERS["proofs/check_table.py"], path)
    assert code == 2 and out == "" and err.count("\n") == 1 and "SHA256SUMS" in err, err


def collar_tile_moved(t):  # a neighbour shifted off the tile's points
    entry = t["configurations"][0]["collar"][0]
    entry["offset"] = entry["offset"] + "+1/7"


def collar_tile_turned(t):  # a neighbour mirrored in place: its points may still meet the tile's
    entry = t["configurations"][1]["collar"][-1]
    entry["reflect"] = not entry["reflect"]


def star_frequencies_swapped(t):
    stars = t["vertex_stars"]
    b = next(i for i, f in enumerate(stars["frequencies"]) if f != stars["frequencies"][0])
    stars["frequencies"][0], stars["frequencies"][b] = stars["frequencies"][b], stars["frequencies"][0]


@pytest.mark.parametrize("name", ["chair", "penrose-p3", "ammann-beenker"])
@pytest.mark.parametrize("damage, reason", [
    (collar_tile_moved, "collar"),
    (collar_tile_turned, "collar"),
    (star_frequencies_swapped, "frequency is not"),
], ids=lambda x: getattr(x, "__name__", x))
def test_the_independent_checker_reads_a_system_table_back_off_its_collars(name, damage, reason, tmp_path):
    table = system_table(name)
    damage(table)
    code, out, err = run(CHECKERS["proofs/check_table.py"], write_system(table, tmp_path))
    assert code == 2 and out == "" and err.count("\n") == 1 and reason in err, err


@pytest.mark.parametrize("name", ["chair", "penrose-p2", "ammann-beenker"])
def test_the_independent_checker_subdivides_a_system_collar_to_check_each_child(name):
    """Children are checked by geometry, not only by the eigenvector: another id of the same
    prototile and parity is refused by the subdivided collar alone."""
    table = system_table(name)
    geometry = INDEPENDENT.Geometry(table["system"])
    INDEPENDENT.check_children(geometry, table)
    child_id_changed(table)
    with pytest.raises(INDEPENDENT.Problem, match="child 0's string read off the subdivided collar"):
        INDEPENDENT.check_children(geometry, table)


def test_the_independent_checker_derives_the_prototile_symmetries():
    """The chair's diagonal mirror and the rhomb's four symmetries come from the points, not the file."""
    groups = {name: INDEPENDENT.Geometry(system_table(name)["system"]).symmetries
              for name in ["chair", "ammann-beenker", "penrose-p3"]}
    assert {k: len(v) for k, v in groups["chair"].items()} == {"L": 2}
    assert {k: len(v) for k, v in groups["ammann-beenker"].items()} == {"rhomb": 4, "triangle": 1}
    assert {k: len(v) for k, v in groups["penrose-p3"].items()} == {"thin": 1, "thick": 1}
    table = system_table("chair")
    table["configurations"][0]["reflected"] = True
    with pytest.raises(INDEPENDENT.Problem, match="mirror symmetry but is written reflected"):
        INDEPENDENT.check_system_strings(INDEPENDENT.Geometry(table["system"]), table["configurations"])


@settings(max_examples=25, deadline=None)
@given(st.sampled_from(["chair", "penrose-p3", "ammann-beenker", "pinwheel"]), st.integers(0, 10 ** 6),
       st.integers(0, 10 ** 6), st.sampled_from(["+1/7", "-1/3*z", "+2/5+z"]))
def test_a_collar_tile_moved_anywhere_is_refused(name, row_pick, entry_pick, shift):
    table = SYSTEM_TABLES.setdefault(name, system_table(name))
    row = copy.deepcopy(table["configurations"][row_pick % len(table["configurations"])])
    entry = row["collar"][entry_pick % len(row["collar"])]
    entry["offset"] += shift
    with pytest.raises(INDEPENDENT.Problem, match="collar"):
        INDEPENDENT.check_system_strings(GEOMETRIES.setdefault(name, INDEPENDENT.Geometry(table["system"])), [row])


SYSTEM_TABLES, GEOMETRIES = {}, {}


def _set(path, value):
    def damage(t):
        *head, last = path
        for k in head:
            t = t[k]
        t[last] = value
    damage.__name__ = "_".join(map(str, path)) + "=" + repr(value)[:12]
    return damage


@pytest.mark.parametrize("damage, reason", [
    (_set(("configurations", 0, "collar", 0, "reflect"), "yes"), "true/false reflect"),
    (_set(("configurations", 0, "collar", 0, "prototile"), "nope"), "prototile of the description"),
    (_set(("configurations", 0, "collar", 0), None), "not a configuration table"),
    (_set(("system", "prototiles", 0, "points", 1, 1), "0"), "three distinct points"),
    (_set(("configurations", 0, "collar", 0, "offset"), "1/0"), "divides by zero"),
    (_set(("configurations", 0, "collar", 0, "offset"), "9" * 5000), "at most 400 characters"),
    (_set(("system", "field"), 7), "decides signs only where"),
], ids=lambda x: getattr(x, "__name__", x))
def test_the_independent_checker_refuses_a_malformed_system_table_in_one_line(damage, reason, tmp_path):
    table = system_table("chair")
    damage(table)
    code, out, err = run(CHECKERS["proofs/check_table.py"], write_system(table, tmp_path))
    assert code == 2 and out == "" and err.count("\n") == 1 and reason in err and len(err) < 400, err
