"""The pinwheel sampler's reading of the pinwheel's ``pinsym.system/1`` table: the paper's numbering.

The table numbers configurations by their strings in code-point order, as every system's table
does; the pinwheel's sampler (``tables/SAMPLER.md`` sections 1-12) numbers them as the paper does,
id 2k an unreflected ('+') configuration, in code-point order of those strings, and 2k+1 its mirror
image (the case-swapped string). The renumbering is a rule on the strings alone, so the sampler,
its placements, vectors and samples are those of the paper's table, while a consumer reads one
schema. Child maps become matrices: in Q(i) the number ``p+q*z`` is the point (p, q), and the slot
``x -> l*x + o`` (``l*conj(x) + o`` when reflected) is ``[[p, -q], [q, p]]`` (``[[p, q], [q, -p]]``).

>>> import json
>>> from pinsym.tables.shipped import shipped_file
>>> view = pinwheel_view(json.loads(open(shipped_file(SYSTEM_TABLE), encoding="utf-8").read()))
>>> view["prototile"]["A"], view["child_maps"][0]["matrix"], view["configurations"][1]["mirror"]
(['2', '0'], [['2/5', '1/5'], ['1/5', '-2/5']], 0)
"""

from __future__ import annotations

from fractions import Fraction

from ..exact.cyclotomic import field

__all__ = ["pinwheel_view", "SYSTEM_TABLE"]

SYSTEM_TABLE = "pinwheel/configurations.json"  # the pinwheel's table, relative to the table directory
_GAUSSIAN = 4  # the description's field: Q(z), z = exp(2 pi i / 4) = i


def _point(text, where: str) -> tuple[Fraction, Fraction]:
    """``p+q*z`` (a polynomial in z = i with rational coefficients, as the tables write it) as (p, q)."""
    try:
        re_, im = field(_GAUSSIAN).parse_fractions(text)
    except ValueError:
        raise ValueError(f"{where}: not a number of Q(i) written as a polynomial in z: {text!r:.60}") from None
    return re_, im


def pinwheel_view(table: dict) -> dict:
    """``{prototile, child_maps, configurations}`` of a pinwheel system table in the paper's numbering.

    ``prototile`` maps each point name to its exact coordinates, ``child_maps`` lists five
    ``{child, mirrored, matrix, offset}`` (exact text), each configuration is ``{id, string,
    chirality, mirror, children, frequency}``. ValueError (one line) when the table is no pinwheel
    table this numbering covers: one prototile in Q(i), five children, every reflected string the
    mirror image of exactly one unreflected one, no row with child maps of its own.
    """
    system = table.get("system") if isinstance(table, dict) else None
    if not isinstance(system, dict) or system.get("field") != _GAUSSIAN:
        raise ValueError("not a pinsym.system/1 table in Q(i), z = i (the pinwheel's field)")
    prototiles = system.get("prototiles")
    if not isinstance(prototiles, list) or len(prototiles) != 1:
        raise ValueError("the pinwheel sampler needs one prototile")
    name, points = prototiles[0]["name"], prototiles[0]["points"]
    prototile = {p: [str(x) for x in _point(v, f"prototile point {p}")] for p, v in points}
    if not {"A", "B", "C"} <= prototile.keys():
        raise ValueError("the pinwheel sampler needs the prototile's corners A, B and C")
    slots = system["substitution"][name]
    if len(slots) != 5:
        raise ValueError(f"the pinwheel sampler needs five children, the table has {len(slots)}")
    child_maps = []
    for k, slot in enumerate(slots):
        p, q = _point(slot["linear"], f"child {k + 1} linear")
        r, s = _point(slot["offset"], f"child {k + 1} offset")
        mirrored = slot["reflect"] is True
        matrix = [[p, q], [q, -p]] if mirrored else [[p, -q], [q, p]]
        child_maps.append({"child": f"c{k + 1}", "mirrored": mirrored,
                           "matrix": [[str(x) for x in row] for row in matrix], "offset": [str(r), str(s)]})
    rows = table["configurations"]
    if any("child_maps" in r for r in rows):  # children placed off their slots: not this sampler's model
        raise ValueError("the pinwheel sampler places children by the substitution's maps; a row has its own child_maps")
    by_string = {r["string"]: r for r in rows}
    order = []
    for row in sorted((r for r in rows if r["reflected"] is False), key=lambda r: r["string"]):
        mirror = by_string.get(row["string"].swapcase())
        if mirror is None or mirror["reflected"] is not True:
            raise ValueError(f"configuration {row['string']!r} has no mirror image in the table")
        order += [row, mirror]
    if len(order) != len(rows):
        raise ValueError("a reflected configuration is the mirror image of no unreflected one")
    paper = {r["id"]: i for i, r in enumerate(order)}
    configurations = [{"id": i, "string": r["string"], "chirality": "-" if r["reflected"] else "+",
                       "mirror": i ^ 1, "children": [paper[c] for c in r["children"]],
                       "frequency": r["frequency"]} for i, r in enumerate(order)]
    return {"prototile": prototile, "child_maps": child_maps, "configurations": configurations}
