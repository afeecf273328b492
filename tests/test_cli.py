"""The command line: outputs by extension, JSON shapes, and one-line errors with exit code 2."""

import json

import pytest

from pinsym.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("ext", ["svg", "png", "json"])
def test_patch_writes_each_format(tmp_path, capsys, ext):
    out = tmp_path / f"p.{ext}"
    code, text, _ = run(capsys, "patch", "--depth", "3", "--out", str(out), "--colour", "string")
    assert code == 0 and out.stat().st_size > 0 and "125 tiles" in text
    if ext == "json":
        data = json.loads(out.read_text())
        assert len(data["tiles"]) == 125 and data["tiles"][0]["A"] == ["4/25", "2/25"]


def test_strings_json_has_the_documented_shape(capsys):
    code, text, _ = run(capsys, "strings", "--depth", "4", "--json")
    data = json.loads(text)
    assert code == 0 and set(data) == {"depth", "tiles", "complete", "strings"}
    assert data["tiles"] == 625 and sum(data["strings"].values()) == data["complete"]


@pytest.mark.parametrize("name", ["chair", "penrose-p3", "ammann-beenker", "pinwheel-1-3"])
def test_strings_and_patch_take_every_tiling(tmp_path, capsys, name):
    """``strings --tiling`` counts what the engine reads; ``patch --tiling`` draws every tile and
    dumps its points exactly, in the field, as the engine has them."""
    from fractions import Fraction

    from pinsym.geometry.marked_points import read_level
    from pinsym.geometry.substitution import build, tile_points
    from pinsym.tilings import load

    system = load(name)
    patch = build(system, 3)
    strings = [s for s in read_level(system, patch.levels[-1]).strings if s is not None]
    code, text, _ = run(capsys, "strings", "--tiling", name, "--depth", "3", "--json")
    data = json.loads(text)
    assert code == 0 and data["tiles"] == len(patch.levels[-1].proto) and data["complete"] == len(strings)
    assert data["strings"] == {s: strings.count(s) for s in sorted(set(strings))}
    code, _, _ = run(capsys, "patch", "--tiling", name, "--depth", "3", "--out", str(tmp_path / "p.json"))
    dump = json.loads((tmp_path / "p.json").read_text())
    assert code == 0 and len(dump["tiles"]) == data["tiles"]
    idx, pts, scale = tile_points(system, patch.levels[-1], 0)
    first = dump["tiles"][int(idx[0])]
    assert [system.F.parse_fractions(p) for p in first["points"]] == [[Fraction(int(c), scale) for c in p] for p in pts[0].tolist()]
    code, _, _ = run(capsys, "patch", "--tiling", name, "--depth", "3", "--out", str(tmp_path / "p.svg"))
    assert code == 0 and (tmp_path / "p.svg").read_text().count("<polygon") == data["tiles"]


def test_the_pinwheels_window_is_refused_with_another_tiling(capsys):
    code, _, err = run(capsys, "strings", "--tiling", "chair", "--depth", "3", "--window", "0", "0", "1", "1")
    assert code == 2 and "--window is not available with --tiling" in err


def test_enumerate_writes_tables(tmp_path, capsys):
    code, text, _ = run(capsys, "enumerate", "--out", str(tmp_path))
    assert code == 0 and "all checks passed" in text
    assert (tmp_path / "pinwheel" / "configurations.json").exists() and (tmp_path / "schema.json").exists()


def test_enumerate_prints_every_figure_the_readme_states(tmp_path, capsys):
    _, text, _ = run(capsys, "enumerate", "--out", str(tmp_path))
    for figure in ("108 configurations (54 '+', 54 '-')", "4 configurations are their own child",
                   "M^6 > 0, no lower power", "Perron-Frobenius eigenvalue 5",
                   "20 distinct values, common denominator 33000", "smallest 3/5500", "largest 79/2200",
                   "vertex stars: 16 (11 up to mirror images, 6 their own mirror image",
                   "kite in 62, rectangle in 46 configurations", "5/11 of all tiles have the kite partner"):
        assert figure in text, figure


def test_rules_prints_the_paper_hint(capsys):
    code, text, _ = run(capsys, "rules")
    assert code == 0 and "A" in text and "cb" in text.replace(" ", "").replace(",", "")


@pytest.mark.parametrize("argv,needle", [
    (["strings", "--depth", "-1"], "depth must be >= 0"),
    (["strings", "--depth", "2.5"], "whole number"),
    (["strings", "--depth", "14"], "would make about"),
    (["strings", "--depth", "3", "--window", "1", "1", "0", "0"], "empty or inverted window"),
    (["strings", "--depth", "3", "--window", "a", "0", "1", "1"], "not an exact number"),
    (["strings", "--depth", "3", "--seed", "hexagon"], "unknown seed"),
    (["patch", "--depth", "3", "--out", "x.gif"], "unknown output extension"),
    (["enumerate", "--seed", "ADa-BbBbcCcC-CBad-DaX", "--out", "."], "bad symbol"),
    (["enumerate", "--seed", "ADa-BbBbcCcC-CBad-Da", "--out", "."], "not 360"),
    (["enumerate", "--seed", "ADa-BbBbcCcC-CBda-DaA", "--out", "."], "not recurrent"),
    (["enumerate", "--out", "README.md"], "exists and is not a directory"),
    (["enumerate", "--out", ""], "path is empty"),
    (["nonsense"], "invalid choice"),
])
def test_user_mistakes_get_one_line_and_exit_2(capsys, argv, needle):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("pinsym: error:") and needle in err


def test_failed_patch_leaves_no_file(tmp_path, capsys):
    out = tmp_path / "big.svg"
    code, _, _ = run(capsys, "patch", "--depth", "15", "--out", str(out))
    assert code == 2 and not out.exists() and list(tmp_path.iterdir()) == []


def test_spectrum_refuses_too_few_points_in_one_line_without_warnings(capsys, recwarn):
    code, _, err = run(capsys, "spectrum", "-n", "1")
    assert code == 2 and err.count("\n") == 1 and "at least 5" in err and not recwarn.list


def test_spectrum_refuses_a_run_above_its_memory_bound_before_any_work(capsys, tmp_path):
    import time

    start = time.perf_counter()
    code, _, err = run(capsys, "spectrum", "-n", "10000000", "--seeds", "1", "--max-memory", "1",
                       "-o", str(tmp_path / "f.png"))
    assert code == 2 and "GiB" in err and "estimated before any work" in err
    assert time.perf_counter() - start < 5 and not (tmp_path / "f.png").exists()
    assert run(capsys, "spectrum", "--max-memory", "0")[0] == 2


def test_spectrum_measures_one_sample_and_draws_it(capsys, tmp_path):
    out = tmp_path / "f.png"
    code, text, _ = run(capsys, "spectrum", "-n", "2048", "--seeds", "1", "--placement", "optimized",
                        "-o", str(out))
    assert code == 0 and out.stat().st_size > 0 and "| optimized |" in text and "P > 50" in text


def test_the_pinwheel_closes_through_the_generic_engine(tmp_path, capsys, monkeypatch):
    """`pinsym enumerate` takes the pinwheel's rules from the engine (its description as data) and
    checks them against the paper's hand-written rules: a disagreement writes no table."""
    import pinsym.tables.systems as systems

    code, text, _ = run(capsys, "enumerate", "--out", str(tmp_path / "good"))
    assert code == 0 and "PASS rules: the engine's" in text
    assert (tmp_path / "good" / "pinwheel" / "configurations.json").exists()
    engine = systems.enumerate_system

    def swapped(*args, **kwargs):  # the engine's rules with two children of one configuration exchanged
        result = engine(*args, **kwargs)
        table = result["rules"]
        first = next(s for s, kids in table.items() if kids[0] != kids[1])
        kids = list(table[first])
        table[first] = (kids[1], kids[0], *kids[2:])
        return result

    monkeypatch.setattr(systems, "enumerate_system", swapped)
    code, text, _ = run(capsys, "enumerate", "--out", str(tmp_path / "bad"))
    assert code == 1 and "FAIL rules" in text and not (tmp_path / "bad").exists()
