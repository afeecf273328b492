"""Every generated corruption of the pinwheel's table is rejected, by ``load_table(derive=True)``
and by ``pinsym check-table``, with a one-line message: never accepted, never a traceback.

Byte-level corruptions (truncation, flipped bytes, a damaged SHA256SUMS) are made beside the real
SHA256SUMS. Corruptions of the content (a changed string, a child id out of range, swapped ids, an
edited frequency, a removed field) are written canonically with fresh SHA256SUMS, so that they get
past the checksums and must be caught by the checks of the content itself; what only the table's
derivation from its description can see (a convention's wording, a vertex star, a collar tile that
still shows the same string) is ``pinsym check-table``'s, tested in ``test_checkers.py``.
"""

import contextlib
import io
import json
import shutil
import tempfile
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pinsym.cli import main
from pinsym.tables.directory import write_sums
from pinsym.tables.systems import load_table, system_table_json

ROOT = Path(__file__).resolve().parents[1]
TABLES = ROOT / "tables" / "pinwheel"
FILES = tuple(line.split("  ")[1] for line in (TABLES / "SHA256SUMS").read_text().splitlines()) + ("SHA256SUMS",)
DATA = (TABLES / "configurations.json").read_bytes()
TABLE = json.loads(DATA)
COUNT = TABLE["count"]

BYTES = settings(max_examples=40, deadline=None, derandomize=True,
                 suppress_health_check=[HealthCheck.too_slow])
CONTENT = settings(max_examples=20, deadline=None, derandomize=True,
                   suppress_health_check=[HealthCheck.too_slow])


def leaves(value, path=()):
    """Every (path, value) of the JSON tree, containers included."""
    yield path, value
    if isinstance(value, dict):
        for key, item in value.items():
            yield from leaves(item, (*path, key))
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from leaves(item, (*path, i))


STRING_PATHS = [p for p, v in leaves(TABLE) if isinstance(v, str) and (
    p[0] in ("schema", "area_factor", "system")
    or (p[0] == "configurations" and len(p) == 3 and p[2] in ("string", "prototile", "frequency", "offset")))]
STRING_VALUES = sorted({v for _, v in leaves(TABLE) if isinstance(v, str)})
KEY_PATHS = [p for p, v in leaves(TABLE) if p and isinstance(p[-1], str) and p[0] != "conventions"
             and not (p[0] == "vertex_stars" and len(p) > 1 and p[1] != "frequencies")]


def get(tree, path):
    for key in path:
        tree = tree[key]
    return tree


def fresh_copy():
    table = json.loads(DATA)
    return table


@contextlib.contextmanager
def table_directory(with_sums=True):
    with tempfile.TemporaryDirectory() as name:
        directory = Path(name) / "pinwheel"
        directory.mkdir()
        for file in FILES:
            if with_sums or file != "SHA256SUMS":
                shutil.copy(TABLES / file, directory / file)
        yield directory


def check_table_cli(path):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["check-table", str(path)])
    return code, out.getvalue(), err.getvalue()


def assert_rejected(path):
    with pytest.raises(ValueError) as error:
        load_table(path, derive=True)
    message = str(error.value)
    assert message and "\n" not in message
    code, out, err = check_table_cli(path)
    assert code == 2 and out == ""
    assert err.startswith("pinsym: error: ") and err.count("\n") == 1 and err.endswith("\n")
    return message


def rejected_content(table):
    """Write ``table`` canonically with fresh SHA256SUMS and require both checkers to reject it."""
    with table_directory() as directory:
        (directory / "configurations.json").write_text(system_table_json(table), encoding="utf-8")
        write_sums(directory)
        return assert_rejected(directory / "configurations.json")


# ---------------------------------------------------------------------------------------------
# Bytes


@BYTES
@given(cut=st.integers(0, len(DATA) - 1))
def test_a_truncated_file_is_rejected(cut):
    with table_directory() as directory:
        path = directory / "configurations.json"
        path.write_bytes(DATA[:cut])
        assert "wrong checksum for configurations.json" in assert_rejected(path)


@BYTES
@given(flips=st.lists(st.tuples(st.integers(0, len(DATA) - 1), st.integers(1, 255)),
                      min_size=1, max_size=3, unique_by=lambda f: f[0]))
def test_flipped_bytes_are_rejected(flips):
    data = bytearray(DATA)
    for position, mask in flips:
        data[position] ^= mask
    with table_directory() as directory:
        path = directory / "configurations.json"
        path.write_bytes(bytes(data))
        assert "wrong checksum for configurations.json" in assert_rejected(path)


def test_a_table_without_its_sha256sums_is_rejected():
    """A table read without its checksums could be anything: refused, whatever its bytes."""
    with table_directory(with_sums=False) as directory:
        assert "no SHA256SUMS beside it" in assert_rejected(directory / "configurations.json")


def sums_damage():
    lines = (TABLES / "SHA256SUMS").read_text().splitlines()
    digit = st.tuples(st.integers(0, len(lines) - 1), st.integers(0, 63), st.sampled_from("0123456789abcdef"))
    swap = st.tuples(st.integers(0, len(lines) - 1), st.integers(0, len(lines) - 1)).filter(
        lambda ij: lines[ij[0]][:64] != lines[ij[1]][:64])
    rename = st.tuples(st.integers(0, len(lines) - 1), st.sampled_from([*FILES[:-1], "other.json"]))

    def digit_changed(args):
        i, at, c = args
        if lines[i][at] == c:
            c = "f" if c != "f" else "0"
        out = list(lines)
        out[i] = out[i][:at] + c + out[i][at + 1:]
        return out

    def swapped(ij):
        i, j = ij
        out = list(lines)
        out[i], out[j] = lines[j][:64] + lines[i][64:], lines[i][:64] + lines[j][64:]
        return out

    def renamed(args):
        i, name = args
        out = list(lines)
        if out[i].endswith("  " + name):
            name = "other.json"
        out[i] = out[i][:66] + name
        return out

    return st.one_of(digit.map(digit_changed), swap.map(swapped), rename.map(renamed))


@BYTES
@given(lines=sums_damage())
def test_a_checksum_mismatch_is_rejected(lines):
    with table_directory() as directory:
        (directory / "SHA256SUMS").write_text("\n".join(lines) + "\n")
        message = assert_rejected(directory / "configurations.json")
    assert "SHA256SUMS" in message or "checksum" in message


# ---------------------------------------------------------------------------------------------
# Content


def mutated(text: str):
    """Strings near ``text``: one character replaced, inserted or deleted."""
    at = st.integers(0, max(len(text) - 1, 0))
    char = st.characters(codec="utf-8")
    return st.one_of(
        st.tuples(at, char).map(lambda a: text[:a[0]] + a[1] + text[a[0] + 1:]),
        st.tuples(at, char).map(lambda a: text[:a[0]] + a[1] + text[a[0]:]),
        at.map(lambda i: text[:i] + text[i + 1:]),
    )


@st.composite
def changed_string(draw):
    path = draw(st.sampled_from(STRING_PATHS))
    old = get(TABLE, path)
    new = draw(st.one_of(mutated(old), st.sampled_from(STRING_VALUES), st.text(max_size=24))
               .filter(lambda s: s != old))
    return path, new


@CONTENT
@given(change=changed_string())
def test_a_changed_string_is_rejected(change):
    path, new = change
    table = fresh_copy()
    get(table, path[:-1])[path[-1]] = new
    rejected_content(table)


@CONTENT
@given(row=st.integers(0, COUNT - 1), slot=st.integers(0, 4),
       value=st.one_of(st.integers(COUNT, 2**64), st.integers(-2**64, -1)))
def test_an_id_out_of_range_is_rejected(row, slot, value):
    table = fresh_copy()
    table["configurations"][row]["children"][slot] = value
    assert "is not an id" in rejected_content(table)


@st.composite
def swapped_ids(draw):
    how = draw(st.sampled_from(["id fields", "rows", "children", "labels"]))
    i, j = draw(st.lists(st.integers(0, COUNT - 1), min_size=2, max_size=2, unique=True))
    return how, i, j, draw(st.permutations(range(5)))


@CONTENT
@given(swap=swapped_ids())
def test_swapped_ids_are_rejected(swap):
    how, i, j, slots = swap
    table = fresh_copy()
    rows = table["configurations"]
    if how == "id fields":
        rows[i]["id"], rows[j]["id"] = rows[j]["id"], rows[i]["id"]
    elif how == "rows":
        rows[i], rows[j] = rows[j], rows[i]
    elif how == "children":  # the children of one row permuted, at least two of them moved
        old = rows[i]["children"]
        new = [old[k] for k in slots]
        if new == old:
            new = old[1:] + old[:1] if len(set(old)) > 1 else [old[0]] * 4 + [(old[0] + 2) % COUNT]
        rows[i]["children"] = new
    else:  # ids i and j exchanged everywhere, consistently
        swap = {i: j, j: i}
        for row in rows:
            row["id"] = swap.get(row["id"], row["id"])
            row["children"] = [swap.get(c, c) for c in row["children"]]
        rows[i], rows[j] = rows[j], rows[i]
    rejected_content(table)


@st.composite
def edited_frequency(draw):
    row = draw(st.integers(0, COUNT - 1))
    old = Fraction(TABLE["configurations"][row]["frequency"])
    scaled = st.integers(2, 9).map(lambda k: f"{old.numerator * k}/{old.denominator * k}")
    other = st.fractions(min_value=0, max_value=2, max_denominator=10**6).filter(lambda f: f != old).map(str)
    return row, draw(st.one_of(scaled, other, st.sampled_from(["0", "1", "1/0", "0/1", "3/275 ", "1/5+0*sqrt5"])))


@CONTENT
@given(edit=edited_frequency())
def test_an_edited_frequency_is_rejected(edit):
    row, value = edit
    table = fresh_copy()
    table["configurations"][row]["frequency"] = value
    rejected_content(table)


@CONTENT
@given(path=st.sampled_from(KEY_PATHS))
def test_a_removed_field_is_rejected(path):
    table = fresh_copy()
    del get(table, path[:-1])[path[-1]]
    rejected_content(table)


def test_rejection_names_the_first_problem():
    """A truncated file beside its SHA256SUMS: the checksum, and that it is truncated."""
    with table_directory() as directory:
        path = directory / "configurations.json"
        path.write_bytes(DATA[:5000])
        assert assert_rejected(path) == ("wrong checksum for configurations.json (and it is truncated:"
                                         " its JSON stops at byte 5000)")


def test_a_damaged_sha256sums_file_is_named():
    with table_directory() as directory:
        (directory / "SHA256SUMS").write_bytes(b"\xff\xfe not text\n")
        assert assert_rejected(directory / "configurations.json") == "SHA256SUMS is not UTF-8 text"


def test_a_repeated_key_is_rejected():
    with table_directory() as directory:
        path = directory / "configurations.json"
        path.write_bytes(DATA.replace(b'"count": 108,', b'"count": 108,\n "count": 108,', 1))
        write_sums(directory)
        assert "key 'count' appears twice" in assert_rejected(path)


def test_check_table_reports_a_missing_file_in_one_line(tmp_path):
    code, out, err = check_table_cli(tmp_path / "nothing.json")
    assert code == 2 and out == "" and err.count("\n") == 1 and "cannot read" in err
