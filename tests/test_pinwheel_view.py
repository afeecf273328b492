"""The pinwheel sampler's numbering of the pinwheel's system table: a rule on the strings alone."""

import copy
import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pinsym.sampling.tiling import load_tiling, tiling_from_table
from pinsym.tables.pinwheel_view import pinwheel_view

ROOT = Path(__file__).resolve().parents[1]
TABLE = json.loads((ROOT / "tables" / "pinwheel" / "configurations.json").read_text(encoding="utf-8"))
VIEW = pinwheel_view(TABLE)


def other(name):
    return json.loads((ROOT / "tables" / name / "configurations.json").read_text(encoding="utf-8"))


@settings(max_examples=25, deadline=None)
@given(st.permutations(range(TABLE["count"])))
def test_the_numbering_does_not_depend_on_the_tables_own_ids(order):
    """Rows renumbered and reordered by any permutation (children with them) give the same view."""
    rows = TABLE["configurations"]
    new_id = {old: new for new, old in enumerate(order)}
    shuffled = copy.deepcopy(TABLE)
    shuffled["configurations"] = [{**rows[old], "id": new, "children": [new_id[c] for c in rows[old]["children"]]}
                                  for new, old in enumerate(order)]
    assert pinwheel_view(shuffled) == VIEW


def test_mirror_pairs_sit_at_2k_and_2k_plus_1_and_their_children_are_mirrored():
    rows = VIEW["configurations"]
    assert [r["id"] for r in rows] == list(range(108))
    for r in rows:
        mirror = rows[r["id"] ^ 1]
        assert mirror["string"] == r["string"].swapcase() and r["chirality"] == "+-"[r["id"] % 2]
        assert [c ^ 1 for c in r["children"]] == mirror["children"]


def test_the_sampler_reads_the_shipped_table_with_the_digest_its_placements_record():
    placements = json.loads((ROOT / "tables" / "placements.json").read_text(encoding="utf-8"))
    assert load_tiling().digest == placements["table_digest"] == tiling_from_table(TABLE).digest


@pytest.mark.parametrize("damage, message", [
    (lambda t: t.update(other("penrose-p3")), r"in Q\(i\)"),
    (lambda t: t.update(other("chair")), "five children"),
    (lambda t: t["configurations"][0].update(string="ADa-BbBCcbcC-CBad-DaA-x"), "no mirror image"),
    (lambda t: t["configurations"][-1].update(reflected=False), "no mirror image"),
    (lambda t: t["configurations"][5].update(child_maps=[]), "child_maps"),
    (lambda t: t["system"]["substitution"]["P"][0].update(linear="2/5+1/5*w"), "polynomial in z"),
])
def test_a_table_the_rule_does_not_fit_is_refused_in_one_line(damage, message):
    table = copy.deepcopy(TABLE)
    damage(table)
    with pytest.raises(ValueError, match=message) as error:
        pinwheel_view(table)
    assert "\n" not in str(error.value)


def test_the_api_names_a_wrong_table_in_one_line():
    import pinsym

    with pytest.raises(TypeError, match="table must be a path to a table file or its directory, got 5"):
        pinsym.load_table(5)
    with pytest.raises(ValueError, match="the pinwheel sampler needs five children, the table has 4"):
        pinsym.sample(10, table=ROOT / "tables" / "chair")
