"""The one table schema: what ``pinsym enumerate`` writes, byte-identical on regeneration, checked by
its JSON Schema, and every shipped table of that form."""

import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest

from pinsym.cli import main
from pinsym.tables.directory import write_sums
from pinsym.tables.schema import SCHEMA, schema_json
from pinsym.tables.systems import load_table
from pinsym.tilings import NAMES

ROOT = Path(__file__).resolve().parents[1]
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("tables")
    assert main(["enumerate", "--out", str(out)]) == 0
    return out


def test_the_schema_is_valid_draft_2020_12_and_committed():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    assert (ROOT / "tables" / "schema.json").read_text(encoding="utf-8") == schema_json()


@pytest.mark.parametrize("name", sorted(NAMES))
def test_every_shipped_table_validates_against_the_schema(name):
    table = json.loads((ROOT / "tables" / name / "configurations.json").read_text(encoding="utf-8"))
    assert [e.message for e in VALIDATOR.iter_errors(table)] == []


@pytest.mark.parametrize("path, value", [
    (("schema",), "pinsym.configurations/2"),
    (("configurations", 0, "frequency"), 0.01),
    (("configurations", 0, "children", 0), -1),
    (("configurations", 0, "offset"), "4/3+1/3*w"),
    (("configurations", 0, "colour"), "red"),
    (("area_factor",), "five"),
    (("system", "field"), 2),
])
def test_the_schema_and_the_loader_both_refuse_a_malformed_field(written, path, value, tmp_path):
    table = json.loads((written / "pinwheel" / "configurations.json").read_text(encoding="utf-8"))
    target = table
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    assert not VALIDATOR.is_valid(table)
    directory = tmp_path / "pinwheel"
    directory.mkdir()
    (directory / "configurations.json").write_text(json.dumps(table, indent=1) + "\n", encoding="utf-8")
    write_sums(directory)
    with pytest.raises(ValueError) as error:
        load_table(directory)
    assert "\n" not in str(error.value)


def test_enumerate_writes_the_pinwheel_table_and_the_schema_as_committed(written):
    assert sorted(p.name for p in written.iterdir()) == ["SHA256SUMS", "pinwheel", "schema.json"]
    assert sorted(p.name for p in (written / "pinwheel").iterdir()) == ["SHA256SUMS", "configurations.json"]
    for name in ("configurations.json", "SHA256SUMS"):
        assert (written / "pinwheel" / name).read_bytes() == (ROOT / "tables" / "pinwheel" / name).read_bytes()
    assert (written / "schema.json").read_bytes() == (ROOT / "tables" / "schema.json").read_bytes()


def test_regeneration_is_byte_identical(written, tmp_path):
    assert main(["enumerate", "--out", str(tmp_path)]) == 0
    for name in ("pinwheel/configurations.json", "pinwheel/SHA256SUMS", "schema.json", "SHA256SUMS"):
        assert (tmp_path / name).read_bytes() == (written / name).read_bytes(), name


def test_files_use_newline_line_ends_and_indent_one(written):
    text = (written / "pinwheel" / "configurations.json").read_bytes()
    assert b"\r" not in text and text.endswith(b"\n")
    assert text.startswith(b'{\n "schema": "pinsym.system/1",\n')


@pytest.mark.parametrize("where", ["", "pinwheel"])
def test_sha256sums_matches_sha256sum_check(written, where):
    result = subprocess.run(["sha256sum", "-c", "SHA256SUMS"], cwd=written / where, capture_output=True)
    assert result.returncode == 0, result.stdout


def test_no_temporary_files_are_left_behind(written):
    assert not [p for p in written.rglob("*") if p.name.startswith(".")]


def test_the_independent_checker_accepts_what_enumerate_wrote(written):
    result = subprocess.run([sys.executable, str(ROOT / "proofs" / "check_table.py"),
                             str(written / "pinwheel" / "configurations.json")], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
