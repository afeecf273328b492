"""Both table checkers refuse every kind of damage to a correct table, with one line and exit 2.

The checkers are ``pinsym check-table`` (the loader's checks, the canonical text, and the table
derived afresh from its description) and the independent, standard-library
``proofs/check_table.py``, which re-derives the table from the file alone. Each damaged table is
written canonically with a fresh SHA256SUMS, so no checksum or formatting check can catch it: only
the checks of the content can.
"""

import contextlib
import copy
import importlib.util
import io
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pinsym.cli import main
from pinsym.tables.directory import write_sums
from pinsym.tilings import NAMES

ROOT = Path(__file__).resolve().parents[1]
SPEC = importlib.util.spec_from_file_location("check_table", ROOT / "proofs" / "check_table.py")
INDEPENDENT = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(INDEPENDENT)


def swap(rows, a, b, key):
    rows[a][key], rows[b][key] = rows[b][key], rows[a][key]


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


# ---- pinsym.system/1 tables (tables/<system>/) ----
SYSTEMS = ["chair", "penrose-p2", "penrose-p3", "pinwheel"]


def system_table(name):
    return json.loads((ROOT / "tables" / name / "configurations.json").read_text(encoding="utf-8"))


def write_system(table, directory: Path) -> Path:
    """The table with a fresh SHA256SUMS beside it, so that only the checks of the content can refuse
    it, in a directory named as its system (where pinsym check-table looks for it)."""
    directory = directory / table["system"]["name"] if isinstance(table.get("system"), dict) else directory
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / "configurations.json"
    path.write_text(json.dumps(table, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    write_sums(directory)
    return path


def assert_independent_refusal(name, damage, reason, tmp_path):
    """``damage`` (which must change it) applied to system ``name``'s table: the independent checker
    refuses it in one line naming ``reason``, exit 2."""
    table = system_table(name)
    damage(table)
    assert table != system_table(name), "the damage must change the table"
    code, out, err = run(CHECKERS["proofs/check_table.py"], write_system(table, tmp_path))
    assert code == 2 and out == "" and err.count("\n") == 1 and reason in err, err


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
    assert_independent_refusal(name, damage, reason, tmp_path)


@pytest.mark.parametrize("name", ["chair", "penrose-p3"])
def test_the_independent_checker_refuses_a_damaged_checksum(name, tmp_path):
    path = write_system(system_table(name), tmp_path)
    sums = (path.parent / "SHA256SUMS").read_text(encoding="utf-8")
    (path.parent / "SHA256SUMS").write_text(("0" if sums[0] != "0" else "1") + sums[1:], encoding="utf-8")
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
    assert_independent_refusal(name, damage, reason, tmp_path)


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


# ---- damage to every shipped system's table, the pinwheel's included, refused by both checkers ----
def two_strings_exchanged(t):
    swap(t["configurations"], 0, 1, "string")


def reflected_flag_flipped(t):
    row = t["configurations"][-1]
    row["reflected"] = not row["reflected"]


def count_wrong(t):
    t["count"] += 1


def collar_tile_deleted(t):
    del t["configurations"][0]["collar"][0]


def collar_tile_duplicated(t):
    collar = t["configurations"][0]["collar"]
    collar.append(copy.deepcopy(collar[0]))


def ids_swapped(t):
    swap(t["configurations"], 0, 1, "id")


def description_child_moved(t):  # the substitution itself: every child read off it moves
    slot = next(iter(t["system"]["substitution"].values()))[-1]
    slot["offset"] += "+1/3"


def star_dropped(t):
    stars = t["vertex_stars"]
    del stars["decorated"][-1], stars["frequencies"][-1]
    stars["count"] -= 1


def star_frequency_changed(t):
    t["vertex_stars"]["frequencies"][0] = "1/7"


def field_removed(t):
    del t["configurations"][0]["frequency"]


DAMAGE = [two_strings_exchanged, reflected_flag_flipped, count_wrong, collar_tile_deleted, collar_tile_duplicated,
          ids_swapped, description_child_moved, star_dropped, star_frequency_changed, field_removed,
          frequency_moved_between_two_configurations, child_id_changed, system_child_id_out_of_range,
          collar_tile_moved, collar_tile_turned, star_frequencies_swapped]


@pytest.mark.parametrize("checker", sorted(CHECKERS))
@pytest.mark.parametrize("name", ["pinwheel", "chair", "penrose-p3"])
def test_both_checkers_accept_the_committed_tables(checker, name):
    code, out, err = run(CHECKERS[checker], ROOT / "tables" / name / "configurations.json")
    assert (code, err) == (0, "") and out.count("\n") == 1 and (": OK: " in out or ": ok " in out)


@pytest.mark.parametrize("checker", sorted(CHECKERS))
@pytest.mark.parametrize("name", ["pinwheel", "chair"])
@pytest.mark.parametrize("damage", DAMAGE, ids=lambda f: f.__name__)
def test_every_damage_is_refused_with_one_line_and_exit_2(damage, name, checker, tmp_path):
    table = system_table(name)
    damage(table)
    assert table != system_table(name), "the damage must change the table"
    code, out, err = run(CHECKERS[checker], write_system(table, tmp_path))
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.endswith("\n") and len(err) > 20, err


@pytest.mark.skipif(shutil.which("node") is None, reason="node is not installed")
@pytest.mark.parametrize("name", ["pinwheel", "chair"])
def test_the_javascript_consumer_refuses_every_damage(name, tmp_path):
    """The third checker, written from tables/README.md alone: every kind of damage above, one line, exit 2."""
    refused = []
    for damage in DAMAGE:
        table = system_table(name)
        damage(table)
        result = subprocess.run(["node", str(ROOT / "consumers" / "js" / "pinsym-system-table.mjs"),
                                 str(write_system(table, tmp_path / damage.__name__))],
                                capture_output=True, text=True, timeout=120)
        if result.returncode == 2 and result.stdout == "" and result.stderr.count("\n") == 1:
            refused.append(damage.__name__)
    assert refused == [d.__name__ for d in DAMAGE]


def test_the_independent_checker_holds_the_pinwheel_to_design_md(tmp_path):
    """The pinwheel's description is checked against DESIGN.md section 1, not only against itself: a
    table derived consistently from another substitution is refused for that alone."""
    table = system_table("pinwheel")
    table["system"]["prototiles"][0]["points"][1][1] = "2+2*z"
    code, out, err = run(CHECKERS["proofs/check_table.py"], write_system(table, tmp_path))
    assert code == 2 and "DESIGN.md" in err, err
    table = system_table("pinwheel")
    description_child_moved(table)
    code, out, err = run(CHECKERS["proofs/check_table.py"], write_system(table, tmp_path))
    assert code == 2 and "does not send P onto child c5 of DESIGN.md" in err, err


def test_the_independent_checker_is_a_command_with_this_interface(tmp_path):
    good = subprocess.run([sys.executable, str(ROOT / "proofs" / "check_table.py"),
                           str(ROOT / "tables" / "pinwheel" / "configurations.json")], capture_output=True, text=True)
    table = system_table("pinwheel")
    two_strings_exchanged(table)
    bad = subprocess.run([sys.executable, str(ROOT / "proofs" / "check_table.py"), str(write_system(table, tmp_path))],
                         capture_output=True, text=True)
    assert good.returncode == 0 and good.stdout.count("\n") == 1
    assert bad.returncode == 2 and bad.stdout == "" and bad.stderr.count("\n") == 1


def test_the_independent_checker_imports_nothing_but_the_standard_library():
    source = (ROOT / "proofs" / "check_table.py").read_text()
    imported = {line.split()[1].split(".")[0] for line in source.splitlines()
                if line.startswith(("import ", "from "))}
    assert imported <= set(sys.stdlib_module_names), imported - set(sys.stdlib_module_names)
