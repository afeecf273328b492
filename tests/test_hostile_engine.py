"""Hostile input on the ``--tiling`` road, round 2: descriptions, system tables and their writers.

Each CLI case runs in a subprocess under the memory limit of :mod:`test_hostile` and must end in
one line and exit 2, within seconds of CPU; nothing may be written outside ``--out``.
"""

import copy
import hashlib
import json
import os
import shutil
import signal
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from pinsym.geometry.dissection import check_dissection
from pinsym.geometry.substitution import NAME_PATTERN, parse_description
from pinsym.tables.systems import system_table_json, write_system_table
from pinsym.tilings import description
from test_hostile import TABLES, assert_refused, cli, snapshot, start

CHAIR = description("chair")


def _edited(edit) -> dict:
    d = copy.deepcopy(CHAIR)
    edit(d)
    return d


DESCRIPTIONS = {  # file name -> the chair's description, edited
    "name-empty.json": _edited(lambda d: d.update(name="")),
    "name-up.json": _edited(lambda d: d.update(name="../escaped")),
    "name-absolute.json": _edited(lambda d: d.update(name="/tmp/pinsym-escaped")),
    "overlap.json": _edited(lambda d: d["substitution"]["L"][1].update(offset="0")),
    "outside.json": _edited(lambda d: d["substitution"]["L"][1].update(offset="5")),
    "huge-point.json": _edited(lambda d: d["prototiles"][0]["points"][1].__setitem__(1, "1e999999999")),
    "point-1e400.json": _edited(lambda d: d["prototiles"][0]["points"][1].__setitem__(1, "1e400")),
    "point-4000-digits.json": _edited(lambda d: d["prototiles"][0]["points"][1].__setitem__(1, "1" + "0" * 4000)),
}


def _system_table(directory: Path, name: str, edit=None) -> None:
    """A copy of the chair's table in ``directory/name/``, edited, with its SHA256SUMS recomputed."""
    table = json.loads((TABLES / "chair" / "configurations.json").read_text())
    if edit:
        edit(table)
    text = system_table_json(table)
    (directory / name).mkdir(parents=True)
    (directory / name / "configurations.json").write_text(text)
    (directory / name / "SHA256SUMS").write_text(f"{hashlib.sha256(text.encode()).hexdigest()}  configurations.json\n")


def _set(path, value):
    def edit(table):
        *head, last = path
        target = table
        for key in head:
            target = target[key]
        target[last] = value
    return edit


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    d = tmp_path_factory.mktemp("hostile-engine") / "w"  # its parent is snapshotted too: ../escaped lands there
    d.mkdir()
    for name, data in DESCRIPTIONS.items():
        (d / name).write_text(json.dumps(data))
    (d / "nested.json").write_text("[" * 5000 + "]" * 5000)
    (d / "nested-table.json").write_text('{"a":' * 3000 + "1" + "}" * 3000)
    os.mkfifo(d / "fifo.json")
    first = json.loads((TABLES / "chair" / "configurations.json").read_text())["configurations"][0]
    corrupt = {
        "freq-number": _set(["configurations", 0, "frequency"], 0.25),
        "freq-negative": _set(["configurations", 0, "frequency"], "-1/64"),
        "child-true": _set(["configurations", 0, "children", 0], True),
        "string": _set(["configurations", 0, "string"], first["string"].replace("HB", "BH")),
        "orientations": _set(["orientations", "L"], 8),
        "stars": _set(["vertex_stars", "count"], 11),
        "corner": _set(["system", "prototiles", 0, "points", 3, 1], "2+2*z"),
    }
    for name, edit in corrupt.items():
        _system_table(d / name, "chair", edit)
    _system_table(d / "renamed", "chair", _set(["system", "name"], "chair-two"))
    return d


REFUSALS = [  # (argv, what the one line must say)
    (["enumerate", "--tiling", "name-empty.json", "--out", "O"], "is not a tiling name"),
    (["enumerate", "--tiling", "name-up.json", "--out", "O"], "is not a tiling name"),
    (["enumerate", "--tiling", "name-absolute.json", "--out", "O"], "is not a tiling name"),
    (["enumerate", "--tiling", "", "--out", "O"], "a tiling is a name"),
    (["enumerate", "--tiling", "overlap.json", "--out", "O"], "children 0 and 1 overlap"),
    (["enumerate", "--tiling", "outside.json", "--out", "O"], "is not inside its parent"),
    (["enumerate", "--tiling", "huge-point.json", "--out", "O"], "not an exact number"),
    (["enumerate", "--tiling", "point-1e400.json", "--out", "O"], "more than 12 digits"),
    (["enumerate", "--tiling", "point-4000-digits.json", "--out", "O"], "more than 12 digits"),
    (["enumerate", "--tiling", "nested.json", "--out", "O"], "nests deeper than 64 levels"),
    (["enumerate", "--tiling", "fifo.json", "--out", "O"], "not a regular file"),
    (["enumerate", "--tiling", "/dev/zero", "--out", "O"], "not a regular file"),
    (["sample", "-n", "100", "-s", "1", "--window", "0.3", "0.3", "0.30000000000000004", "0.31"], "too thin"),
    (["sample", "--tiling", "penrose-p3", "-n", "100", "-s", "1", "--window", "0.3", "0.3", "0.30000000000000004", "0.31"],
     "too thin"),
    (["enumerate", "--tiling", "chair", "--depth", "13", "--verify", "--out", "O"], "depth-13 patch of chair"),
    (["enumerate", "--tiling", "penrose-p2", "--depth", "19", "--verify", "--out", "O"], "penrose-p2"),
    (["enumerate", "--tiling", "penrose-p3", "--depth", "20", "--verify", "--out", "O"], "tiles"),
    (["enumerate", "--tiling", "chair", "--depth", "1000000000", "--verify", "--out", "O"], "tiles"),
    (["enumerate", "--tiling", "chair", "--depth", "0", "--verify", "--out", "O"], "depth must be a whole number >= 2"),
    (["enumerate", "--tiling", "chair", "--seed", "xyz", "--out", "O"], "has no derived rule"),
    (["sample", "--tiling", "chair", "-n", "100000000"], "GiB"),
    (["sample", "--tiling", "freq-negative/chair", "-n", "10"], "frequency is not positive"),
    (["sample", "--tiling", "penrose-p3", "-n", "777", "--density", "d.png"], "density file 'd.png' does not exist"),
    (["sample", "--tiling", "chair", "-n", "10", "--invert"], "invert needs a density"),
    (["sample", "--tiling", "chair", "-n", "10", "--density", "nested.json"], "is not an image"),
    (["sample", "--tiling", "chair", "-n", "10", "--placement", "vertex"], "is not available for chair"),
    (["spectrum", "--max-memory", "1e300", "-o", "s.png"], "at most 1,048,576"),
    (["placements", "--table", "nested-table.json", "-o", "p.json"], "nests deeper than 64 levels"),
    (["check-table", "freq-number/chair"], "frequency must be a JSON string"),
    (["check-table", "child-true/chair"], "children must be ids"),
    (["check-table", "string/chair"], "configurations[0]: the string is not the one its collar shows"),
    (["check-table", "orientations/chair"], "orientations differs from what its description derives"),
    (["check-table", "stars/chair"], "vertex_stars differs from what its description derives"),
    (["check-table", "corner/chair"], "system: substitution.L"),
    (["check-table", "renamed/chair"], "must lie in a directory named 'chair-two'"),
]


@pytest.fixture(scope="module")
def refusals(work):
    from concurrent.futures import ThreadPoolExecutor

    before = snapshot(work.parent)
    with ThreadPoolExecutor(3) as pool:
        runs = list(pool.map(lambda case: cli(case[0], work), REFUSALS))
    return runs, before, snapshot(work.parent)


@pytest.mark.parametrize("index", range(len(REFUSALS)), ids=[" ".join(a)[:60] for a, _ in REFUSALS])
def test_engine_request_is_refused_up_front_in_one_line(refusals, index):
    runs, _, _ = refusals
    assert_refused(runs[index], REFUSALS[index][1])


def test_refusals_write_nothing_anywhere(refusals):
    """Not in --out, not beside the work directory (``../escaped``), not at an absolute name."""
    _, before, after = refusals
    assert after == before
    assert not Path("/tmp/pinsym-escaped").exists()


def test_an_untouched_system_table_passes_check_table_with_its_meaning(work):
    run = cli(["check-table", TABLES / "chair"], work)
    assert run.code == 0 and "equal to the table its description derives" in run.out, run.err


@given(st.text(min_size=0, max_size=70))
def test_a_tiling_name_is_never_a_path(name):
    """Whatever a description calls itself, an accepted name names one directory inside --out."""
    if NAME_PATTERN.fullmatch(name):
        assert "/" not in name and "\\" not in name and name not in {".", ".."} and not name.startswith(".")
    else:
        with pytest.raises(ValueError, match="is not a tiling name"):
            parse_description(dict(CHAIR, name=name), "d")


def test_writing_a_system_table_refuses_a_name_that_is_a_path(tmp_path):
    with pytest.raises(ValueError, match="is not a tiling name"):
        write_system_table({"system": {"name": "../x"}}, tmp_path / "out")
    assert not (tmp_path / "x").exists() and not (tmp_path / "out").exists()


@settings(max_examples=25, deadline=None)
@given(st.sampled_from(["chair", "penrose-p3", "penrose-p2", "pinwheel"]), st.integers(0, 40), st.data())
def test_a_moved_child_is_refused_as_no_dissection(name, step, data):
    """Shifting one child by a small exact amount keeps every area but makes no tiling: refused."""
    d = copy.deepcopy(description(name))
    prototile = data.draw(st.sampled_from(sorted(d["substitution"])))
    kids = d["substitution"][prototile]
    k = data.draw(st.integers(0, len(kids) - 1))
    kids[k]["offset"] += f"+1/{step + 7}"
    with pytest.raises(ValueError, match="overlap|not inside"):
        check_dissection(parse_description_unchecked(d))


def parse_description_unchecked(d):
    from pinsym.geometry.substitution import _parse

    return _parse(d, "d")


@pytest.mark.parametrize("name", ["chair", "penrose-p3", "penrose-p2", "pinwheel"])
def test_every_shipped_description_is_a_dissection(name):
    check_dissection(parse_description_unchecked(description(name)))


def test_sigterm_while_writing_a_system_table_leaves_it_whole(tmp_path):
    """Killed at any moment, ``enumerate --tiling`` leaves the old table with its sums or the new one."""
    out = tmp_path / "out"
    done = cli(["enumerate", "--tiling", "chair", "--out", out], tmp_path)
    assert done.code == 0, done.err
    old = (out / "chair" / "configurations.json").read_bytes()
    from test_hostile import finish

    for delay in (0.3, 0.6, 0.9, 1.2):
        proc = start(["enumerate", "--tiling", "chair", "--out", out], tmp_path)
        time.sleep(delay)
        os.kill(proc.pid, signal.SIGTERM)  # not send_signal: its poll() could reap the child before wait4
        run = finish(proc)
        assert run.code in (0, 143, -signal.SIGTERM), run.err  # -SIGTERM: killed while exiting, work done
        data = (out / "chair" / "configurations.json").read_bytes()
        sums = (out / "chair" / "SHA256SUMS").read_text()
        assert data == old and sums == f"{hashlib.sha256(data).hexdigest()}  configurations.json\n"
        assert sorted(p.name for p in out.iterdir()) == ["SHA256SUMS", "chair", "schema.json"], \
            "a temporary directory was left behind"


@pytest.mark.parametrize("damage", ["dangling", "loop", "directory"])
def test_the_samplers_refuse_a_broken_sha256sums(tmp_path, damage):
    import pinsym
    from pinsym.sampling.systems import sample_system

    for source in (TABLES / "pinwheel", TABLES / "chair"):
        d = tmp_path / damage / source.name
        d.mkdir(parents=True)
        shutil.copy(source / "configurations.json", d / "configurations.json")
        sums = d / "SHA256SUMS"
        {"dangling": lambda: sums.symlink_to("nowhere"), "loop": lambda: sums.symlink_to("SHA256SUMS"),
         "directory": sums.mkdir}[damage]()
        sampler = (lambda: pinsym.sample(10, table=d, seed=1)) if source.name == "pinwheel" else (
            lambda: sample_system(str(d), 10, seed=1))
        with pytest.raises(ValueError, match="SHA256SUMS"):
            sampler()


@pytest.mark.parametrize("call,error,needle", [
    (lambda: __import__("pinsym").sample(10, table=[]), TypeError, "table must be a path"),
    (lambda: __import__("pinsym").sample(10, seed=True), TypeError, "seed must be"),
    (lambda: __import__("pinsym.sampling.systems").sampling.systems.sample_system("chair", 10, seed=True),
     TypeError, "seed must be"),
    (lambda: __import__("pinsym").PinwheelEngine(rng=1).random(10**12), ValueError, "over the limit"),
])
def test_the_api_names_its_bad_argument(call, error, needle):
    with pytest.raises(error, match=needle):
        call()


def test_an_engine_that_refused_a_huge_draw_is_unchanged():
    from pinsym import PinwheelEngine

    engine = PinwheelEngine(rng=3)
    with pytest.raises(ValueError):
        engine.random(10**12)
    assert engine.num_generated == 0
    assert np.array_equal(engine.random(5), PinwheelEngine(rng=3).random(5))
