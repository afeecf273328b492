"""Canonical tables: schema, byte-identical regeneration, checksums, and a loader that rejects corruption."""

import json
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import jsonschema
import pytest

from pinsym.geometry.collars import configuration_collars
from pinsym.symbolic.graph import canonical_order, configuration_graph
from pinsym.symbolic.strings import mirror_string
from pinsym.tables.directory import (
    SCHEMA,
    TableError,
    build_table,
    check_table,
    child_maps,
    load_table,
    table_json,
    write_tables,
)

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def graph():
    return configuration_graph()


@pytest.fixture(scope="module")
def collars(graph):
    return configuration_collars(canonical_order(graph))


@pytest.fixture(scope="module")
def table(graph, collars):
    return build_table(graph, collars)


@pytest.fixture()
def written(table, tmp_path):
    write_tables(table, tmp_path)
    return tmp_path


def test_schema_is_valid_draft_2020_12():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


def test_table_validates_against_the_schema_with_jsonschema(table):
    jsonschema.Draft202012Validator(SCHEMA).validate(table)


def test_written_schema_file_is_the_schema(written):
    assert json.loads((written / "schema.json").read_text()) == SCHEMA


def test_collar_is_required(table):
    broken = json.loads(table_json(table))
    del broken["configurations"][0]["collar"]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(broken, SCHEMA, cls=jsonschema.Draft202012Validator)
    with pytest.raises(TableError, match="lacks 'collar'"):
        check_table(broken)


def test_build_table_accepts_a_callable_for_collars(graph, collars, table):
    assert build_table(graph, collars.__getitem__) == table


def test_build_table_names_a_missing_collar(graph):
    with pytest.raises(ValueError, match="no collar for"):
        build_table(graph, {})


def test_table_holds_no_floats(written):
    def walk(x):
        if isinstance(x, dict):
            return all(walk(v) for v in x.values())
        if isinstance(x, list):
            return all(walk(v) for v in x)
        return not isinstance(x, float)

    assert walk(json.loads((written / "configurations.json").read_text()))


def test_ids_pair_each_plus_configuration_with_its_mirror(table):
    rows = table["configurations"]
    assert all(r["chirality"] == "+" and r["mirror"] == r["id"] + 1 for r in rows[0::2])
    assert all(rows[r["mirror"]]["string"] == mirror_string(r["string"]) for r in rows)
    plus = [r["string"] for r in rows[0::2]]
    assert plus == sorted(plus)
    assert table["count"] == len(rows) == sum(table["count_by_chirality"].values())


def test_child_maps_send_the_prototile_onto_the_design_children(table):
    corners = {"c1": ("4/5", "2/5", "1", "0", "0", "0"), "c2": ("9/5", "2/5", "2", "0", "1", "0"),
               "c3": ("9/5", "2/5", "8/5", "4/5", "1", "0"), "c4": ("4/5", "2/5", "1", "0", "8/5", "4/5"),
               "c5": ("8/5", "4/5", "2", "1", "2", "0")}
    prototile = {k: tuple(map(Fraction, v)) for k, v in table["prototile"].items()}
    assert table["child_maps"] == child_maps()
    assert table["child_maps"][0]["matrix"] == [["2/5", "1/5"], ["1/5", "-2/5"]]
    for m in table["child_maps"]:
        a = [[Fraction(x) for x in row] for row in m["matrix"]]
        o = [Fraction(x) for x in m["offset"]]
        image = [tuple(a[i][0] * p[0] + a[i][1] * p[1] + o[i] for i in range(2))
                 for p in (prototile["A"], prototile["B"], prototile["C"])]
        assert [x for point in image for x in point] == [Fraction(x) for x in corners[m["child"]]]
        assert (a[0][0] * a[1][1] - a[0][1] * a[1][0] < 0) == m["mirrored"]


def test_regeneration_is_byte_identical(graph, collars, written, tmp_path_factory):
    again = tmp_path_factory.mktemp("again")
    write_tables(build_table(configuration_graph(), dict(collars)), again)
    for name in ("configurations.json", "configurations.csv", "schema.json", "SHA256SUMS"):
        assert (written / name).read_bytes() == (again / name).read_bytes(), name


def test_files_use_newline_line_ends_and_indent_one(written):
    text = (written / "configurations.json").read_bytes()
    assert b"\r" not in text and text.endswith(b"\n")
    assert text.startswith(b'{\n "schema": "pinsym.configurations/2",\n')


def test_sha256sums_matches_sha256sum_check(written):
    lines = (written / "SHA256SUMS").read_text().splitlines()
    assert [line.split("  ")[1] for line in lines] == sorted(
        ["configurations.csv", "configurations.json", "schema.json"])
    result = subprocess.run(["sha256sum", "-c", "SHA256SUMS"], cwd=written, capture_output=True)
    assert result.returncode == 0, result.stdout


def test_no_temporary_files_are_left_behind(written):
    assert sorted(p.name for p in written.iterdir()) == [
        "SHA256SUMS", "configurations.csv", "configurations.json", "schema.json"]


def test_csv_lists_children_and_frequency(written, table):
    lines = (written / "configurations.csv").read_text().splitlines()
    assert lines[0] == "id,string,chirality,mirror,c1,c2,c3,c4,c5,frequency"
    first = table["configurations"][0]
    assert lines[1].split(",") == [str(first["id"]), first["string"], first["chirality"],
                                   str(first["mirror"]), *map(str, first["children"]),
                                   first["frequency"]]
    assert len(lines) == table["count"] + 1


def test_loader_accepts_what_the_writer_wrote(written, table):
    assert load_table(written / "configurations.json") == json.loads(table_json(table))
    assert load_table(written) == load_table(written / "configurations.json")


def test_independent_checker_accepts_the_table(written):
    result = subprocess.run([sys.executable, str(ROOT / "proofs" / "check_table.py"),
                             str(written / "configurations.json")], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout


def corrupt(directory, change):
    """Rewrite configurations.json through ``change`` and drop SHA256SUMS (to reach later checks)."""
    path = directory / "configurations.json"
    data = json.loads(path.read_text())
    change(data)
    path.write_text(json.dumps(data, indent=1) + "\n")
    (directory / "SHA256SUMS").unlink()
    return path


def set_in(path, value):
    def change(data):
        target = data
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value
    return change


def swap_children(data):
    row = data["configurations"][0]
    row["children"][0], row["children"][1] = row["children"][1], row["children"][0]
    data["configurations"][1]["children"][0:2] = data["configurations"][1]["children"][1::-1]


def move_frequency(data):
    rows = data["configurations"]
    a, b = Fraction(rows[0]["frequency"]), Fraction(rows[2]["frequency"])
    rows[0]["frequency"] = rows[1]["frequency"] = str(a + Fraction(1, 1000))
    rows[2]["frequency"] = rows[3]["frequency"] = str(b - Fraction(1, 1000))


CORRUPTIONS = {
    "child id out of range": (set_in(["configurations", 4, "children", 2], 10_000), "out of range"),
    "negative child id": (set_in(["configurations", 4, "children", 2], -1), "below 0"),
    "repeated string": (set_in(["configurations", 6, "string"], "ADa-BbBbcCcC-CBad-DaA"),
                        "configuration 6 repeats the string of configuration 2"),
    "changed string": (set_in(["configurations", 6, "string"], "ADa-BbBbcCcC-CBda-DaA"),
                       "configuration 6 and its mirror 7 disagree"),
    "invalid string": (set_in(["configurations", 6, "string"], "ADa-BbBbcCcC-CBda-DaAa"),
                       "configuration 6: list 4"),
    "float frequency": (set_in(["configurations", 0, "frequency"], 0.01), "not of type string"),
    "wrong chirality": (set_in(["configurations", 0, "chirality"], "-"), "chirality"),
    "wrong count": (set_in(["count"], 7), "count is 7"),
    "changed child map": (set_in(["child_maps", 0, "offset"], ["1", "0"]), "child_maps"),
    "unexpected key": (set_in(["configurations", 0, "colour"], "red"), "unexpected 'colour'"),
    "wrong schema name": (set_in(["schema"], "other/2"), "schema"),
    "mirror broken": (set_in(["configurations", 0, "mirror"], 3), "mirror"),
    "children swapped in a mirror pair": (swap_children, "disagree with the rules"),
    "frequencies not an eigenvector": (move_frequency, "eigenvector"),
    "frequencies not summing to one": (set_in(["configurations", 0, "frequency"], "1/2"), "sum"),
}


@pytest.mark.parametrize("name", sorted(CORRUPTIONS))
def test_loader_rejects_corruption_with_a_one_line_message(written, name):
    change, problem = CORRUPTIONS[name]
    path = corrupt(written, change)
    with pytest.raises(TableError, match=problem) as error:
        load_table(path)
    assert "\n" not in str(error.value)
    assert isinstance(error.value, ValueError)
    schema_says_invalid = not jsonschema.Draft202012Validator(SCHEMA).is_valid(
        json.loads(path.read_text()))
    assert schema_says_invalid == str(error.value).startswith("schema:"), "loader and jsonschema disagree"


def test_loader_rejects_a_wrong_checksum(written):
    path = written / "configurations.json"
    path.write_text(path.read_text().replace('"3/275"', '"4/275"', 1))
    with pytest.raises(TableError, match="wrong checksum for configurations.json"):
        load_table(path)


def test_loader_rejects_truncated_json(written):
    path = written / "configurations.json"
    path.write_bytes(path.read_bytes()[:5000])
    with pytest.raises(TableError, match="wrong checksum"):
        load_table(path)
    (written / "SHA256SUMS").unlink()
    with pytest.raises(TableError, match="not valid JSON"):
        load_table(path)


def test_loader_rejects_a_missing_file(tmp_path):
    with pytest.raises(TableError, match="cannot read"):
        load_table(tmp_path / "configurations.json")
