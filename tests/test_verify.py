"""The cross-check between the rules and geometry, and the committed tables against the code."""

from pathlib import Path

import pytest

from pinsym import verify as verify_module
from pinsym.symbolic.closure import closure
from pinsym.symbolic.graph import canonical_order, configuration_graph, frequencies, substitution_matrix
from pinsym.tables.systems import build_system_table, enumerate_system, write_system_table
from pinsym.tilings import load

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def enumeration():
    table = closure()
    graph = configuration_graph(table)
    order = canonical_order(graph)
    return table, graph, order, substitution_matrix(graph, order), frequencies(graph)


@pytest.fixture(scope="module")
def checks(enumeration):
    table, _, order, matrix, freqs = enumeration
    return {c.name[:3]: c for c in verify_module.verify(table, order, matrix, freqs, depth=6)}


def test_read_strings_equal_the_closure(checks):
    assert checks["(a)"].passed and checks["(a)"].figures["read"] == len(closure())


def test_child_strings_agree_with_children_read_off_geometry(checks):
    assert checks["(b)"].passed and checks["(b)"].figures["parents"] > 2000


def test_strings_and_collars_are_one_to_one(checks):
    assert checks["(c)"].passed and checks["(c)"].figures["strings"] == checks["(c)"].figures["collars"]


def test_counts_are_bounded_by_exact_substitution_counts(checks):
    assert checks["(d)"].passed and checks["(d)"].figures["fitting_configurations"] > 0


def test_vertex_stars_read_off_geometry_are_the_tables(checks):
    """At depth 6 the interior points show all 16 stars, and points where only long legs meet."""
    e = checks["(e)"]
    assert e.passed and e.figures["stars"] == 16 and e.figures["midpoints"] > 0


def test_a_wrong_vertex_star_list_is_caught(enumeration, monkeypatch):
    """Count a long-leg midpoint (Dd) as a vertex, as the old definition did: (e) must fail."""
    table, _, order, matrix, freqs = enumeration
    monkeypatch.setattr(verify_module, "is_vertex", lambda symbols: True)
    result = {c.name[:3]: c for c in verify_module.verify(table, order, matrix, freqs, depth=5)}
    assert not result["(e)"].passed


def test_a_broken_rule_is_caught(enumeration, monkeypatch):
    """Swap two children in the rules: the geometric cross-check must fail."""
    table, _, order, matrix, freqs = enumeration
    from pinsym.symbolic import rules

    real = rules.child_strings
    monkeypatch.setattr(verify_module, "child_strings", lambda s: (lambda c: (c[1], c[0]) + c[2:])(real(s)))
    result = {c.name[:3]: c for c in verify_module.verify(table, order, matrix, freqs, depth=5)}
    assert not result["(b)"].passed and result["(b)"].figures["disagreements"] > 0


def test_verify_refuses_shallow_depths(enumeration):
    table, _, order, matrix, freqs = enumeration
    with pytest.raises(ValueError, match="depth >= 3"):
        verify_module.verify(table, order, matrix, freqs, depth=2)


def test_committed_table_is_what_the_code_generates(tmp_path):
    write_system_table(build_system_table(enumerate_system(load("pinwheel"))), tmp_path)
    for name in ("configurations.json", "SHA256SUMS"):
        assert (tmp_path / "pinwheel" / name).read_bytes() == (ROOT / "tables" / "pinwheel" / name).read_bytes(), \
            f"tables/pinwheel/{name} is stale: regenerate with `pinsym enumerate`"


def test_default_verification_at_depth_8_passes(enumeration):
    """The same checks as `pinsym enumerate --verify`: 390,625 tiles, every check passes."""
    table, _, order, matrix, freqs = enumeration
    result = verify_module.verify(table, order, matrix, freqs, depth=8)
    assert all(c.passed for c in result), [c.detail for c in result if not c.passed]
