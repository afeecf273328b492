"""Conformance vectors: generated from the table alone, byte-identical, and true of pinsym's geometry."""

import copy
import hashlib
import json
import shutil
import subprocess
from fractions import Fraction
from pathlib import Path

import pytest

from pinsym.cli import main
from pinsym.tables.directory import TableError
from pinsym.tables.vectors import (
    MAX_LENGTH,
    VECTORS_SCHEMA,
    build_vectors,
    check_vectors,
    load_pinwheel,
    vector_paths,
    vectors_json,
    write_vectors,
)

ROOT = Path(__file__).resolve().parents[1]
TABLES = ROOT / "tables"
TABLE_FILES = ("placements.json",)


@pytest.fixture(scope="module")
def committed():
    return json.loads((TABLES / "vectors.json").read_text())


@pytest.fixture()
def table_dir(tmp_path):
    for name in TABLE_FILES:
        shutil.copy(TABLES / name, tmp_path / name)
    shutil.copytree(TABLES / "pinwheel", tmp_path / "pinwheel")
    return tmp_path


def test_committed_vectors_are_what_the_code_generates():
    data, placements = ((TABLES / name).read_bytes() for name in ("pinwheel/configurations.json", "placements.json"))
    expected = vectors_json(build_vectors(load_pinwheel(TABLES), hashlib.sha256(data).hexdigest(),
                                          json.loads(placements), hashlib.sha256(placements).hexdigest()))
    assert (TABLES / "vectors.json").read_text() == expected, "run `pinsym vectors`"


def test_regeneration_is_byte_identical_and_sums_cover_the_vectors(table_dir, tmp_path_factory):
    write_vectors(table_dir)
    first = {p.name: p.read_bytes() for p in table_dir.iterdir() if p.is_file()}
    write_vectors(table_dir)
    assert {p.name: p.read_bytes() for p in table_dir.iterdir() if p.is_file()} == first
    assert first["vectors.json"] == (TABLES / "vectors.json").read_bytes()
    assert [line.split("  ")[1] for line in first["SHA256SUMS"].decode().splitlines()] == sorted(
        [*TABLE_FILES, "vectors.json"])
    result = subprocess.run(["sha256sum", "-c", "SHA256SUMS"], cwd=table_dir, capture_output=True)
    assert result.returncode == 0, result.stdout


def test_committed_sums_cover_the_committed_vectors():
    result = subprocess.run(["sha256sum", "-c", "SHA256SUMS"], cwd=TABLES, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout
    assert "vectors.json: OK" in result.stdout


def test_every_vector_agrees_with_the_geometry_and_the_rules(committed):
    assert check_vectors(committed) == []


@pytest.mark.parametrize("damage", ["corner", "id", "mirror id", "count", "corner sum", "mirror", "sample"])
def test_a_wrong_vector_is_caught_by_the_geometry(committed, damage):
    bad = copy.deepcopy(committed)
    if damage == "corner":
        bad["subdivision"][-1]["steps"][-1]["B"][1] = "1/7"
    elif damage == "id":
        bad["subdivision"][-1]["steps"][-1]["id"] ^= 2
    elif damage == "mirror id":
        bad["subdivision"][-1]["mirror_ids"][-1] ^= 1
    elif damage == "count":
        bad["subtrees"][0]["counts"][0] += 1
    elif damage == "corner sum":
        bad["subtrees"][0]["corner_sum"]["C"][0] = "0"
    elif damage == "mirror":
        bad["mirrors"][3]["children_mirrors"].reverse()
    else:
        x = Fraction(bad["samples"]["vectors"][-1]["points"][-1][0])
        bad["samples"]["vectors"][-1]["points"][-1][0] = str(float(x + Fraction(1, 10**11)))
    assert len(check_vectors(bad)) == 1


def test_paths_are_fixed_and_cover_every_length_and_slot(committed):
    paths = vector_paths(108)
    assert paths == vector_paths(108)
    assert {len(p) for _, p in paths} == set(range(MAX_LENGTH + 1))
    assert {k for _, p in paths for k in p} == set(range(5))
    assert [(v["start"], tuple(v["path"])) for v in committed["subdivision"]] == paths
    assert len(committed["subdivision"]) == 40


def test_vectors_hold_exact_strings_only(committed):
    def walk(x):
        if isinstance(x, dict):
            return all(walk(v) for v in x.values())
        if isinstance(x, list):
            return all(walk(v) for v in x)
        return not isinstance(x, float)

    assert committed["schema"] == VECTORS_SCHEMA
    assert walk(committed)


def test_samples_cover_every_placement_at_both_similarities(committed):
    samples = committed["samples"]
    placements = json.loads((TABLES / "placements.json").read_text())["placements"]
    assert sorted({v["placement"] for v in samples["vectors"]}) == sorted(placements)
    assert len(samples["vectors"]) == 2 * len(placements)
    assert all(len(v["points"]) == 5 ** v["depth"] for v in samples["vectors"])
    assert samples["tolerance"] == "1e-12" and samples["decimals"] == 15


def test_samples_without_placements_are_pending(table_dir):
    (table_dir / "placements.json").unlink()
    write_vectors(table_dir)
    samples = json.loads((table_dir / "vectors.json").read_text())["samples"]
    assert samples["vectors"] == [] and samples["status"].startswith("pending")
    assert check_vectors(json.loads((table_dir / "vectors.json").read_text()), table_dir) == []


def test_placements_for_another_table_are_refused(table_dir):
    path = table_dir / "placements.json"
    path.write_text(path.read_text().replace('"table_digest": "', '"table_digest": "0', 1))
    with pytest.raises(TableError, match="computed for another table"):
        write_vectors(table_dir)


def test_every_step_has_the_chirality_its_corners_say(committed):
    """The tile's orientation in the start frame times the start's chirality is its own chirality."""
    rows = load_pinwheel(TABLES)["configurations"]
    for vector in committed["subdivision"]:
        for step in vector["steps"]:
            (ax, ay), (bx, by), (cx, cy) = (map(Fraction, step[k]) for k in "ABC")
            turn = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
            same = rows[step["id"]]["chirality"] == rows[vector["start"]]["chirality"]
            assert (turn > 0) == same


def test_cli_vectors_writes_and_reports(table_dir, capsys):
    assert main(["vectors", "--tables", str(table_dir)]) == 0
    out = capsys.readouterr().out.strip()
    assert out.startswith(f"wrote {table_dir / 'vectors.json'}: 40 paths") and "\n" not in out
    assert (table_dir / "vectors.json").read_bytes() == (TABLES / "vectors.json").read_bytes()


def test_cli_vectors_refuses_a_bad_table_directory(tmp_path, capsys):
    assert main(["vectors", "--tables", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pinsym: error: cannot read") and err.count("\n") == 1
    assert not (tmp_path / "vectors.json").exists()


def test_cli_check_table_accepts_the_committed_table(capsys):
    assert main(["check-table", str(TABLES / "pinwheel" / "configurations.json")]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1 and ": ok (108 configurations of pinwheel, schema pinsym.system/1" in out


def test_the_vectors_name_the_table_they_hold_for(committed):
    data = (TABLES / "pinwheel" / "configurations.json").read_bytes()
    assert committed["table"] == {"file": "pinwheel/configurations.json", "schema": "pinsym.system/1",
                                  "sha256": hashlib.sha256(data).hexdigest(), "count": 108}
