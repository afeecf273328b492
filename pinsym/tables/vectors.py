"""Conformance vectors: what any consumer of a configuration table must reproduce, from the table alone.

>>> vectors = build_vectors(load_pinwheel("tables"), table_sha256="0" * 64)
>>> vectors["subdivision"][0]["steps"][0]
{'id': 3, 'A': ['2', '0'], 'B': ['2', '1'], 'C': ['0', '0']}

``tables/vectors.json`` is computed here from the pinwheel's table (``pinwheel/configurations.json``,
in the sampler's numbering, :mod:`pinsym.tables.pinwheel_view`), its child maps and children only
(exact ``Fraction`` arithmetic), and :func:`check_vectors` checks it against code that never reads
those fields: the exact tile subdivision of :mod:`pinsym.geometry.tiles` and :mod:`pinsym.geometry.patches`, and the
substitution rules on strings. A consumer in another language that reproduces every vector reads
the table as pinsym means it.

The vectors (all documented in the file's own ``conventions`` and in ``tables/README.md``):

- ``subdivision``: for fixed start configurations and child-slot paths, the configuration id and
  the exact corners A, B, C of the tile reached after each step, in the start tile's frame (the
  start tile is the prototile; child k of a tile with affine map F is F o child_maps[k]), and the
  ids along the same path from the start's mirror image;
- ``subtrees``: for a few starts and depths, how many descendants of each configuration the whole
  subtree holds and the exact sum of their corners;
- ``mirrors``: per configuration its mirror and the mirrors of its children, which must be the
  mirror's children;
- ``samples``: the sample point of every tile of a subtree, for each placement of
  ``placements.json`` (a tile with map F and configuration c has its point at F(offsets[c])), the
  start tile placed by a fixed similarity; decimals, to within a stated tolerance.

These ``samples`` fix the sampler's deterministic core; its whole realisations (the random stream,
root, ranks and order) are specified in ``tables/SAMPLER.md`` and fixed by ``tables/samples.json``
(``pinsym.sampling.conformance``).

The paths come from a fixed 32-bit linear congruential generator, so the file depends on nothing
but the table and is byte-identical on regeneration.
"""

from __future__ import annotations

import hashlib
import json
import time
from fractions import Fraction
from pathlib import Path

from ..sampling.offsets import SCHEMA as PLACEMENTS_SCHEMA
from .directory import TableError, read_file, update_table_dir
from .pinwheel_view import SYSTEM_TABLE, pinwheel_view
from .shipped import shipped_table_dir
from .systems import SCHEMA_NAME, load_table

__all__ = [
    "VECTORS_NAME",
    "VECTORS_SCHEMA",
    "load_pinwheel",
    "vector_paths",
    "follow",
    "subtree",
    "sample_points",
    "build_vectors",
    "vectors_json",
    "write_vectors",
    "check_vectors",
]

VECTORS_NAME = "vectors.json"
VECTORS_SCHEMA = "pinsym.vectors/1"
PLACEMENTS_NAME = "placements.json"
PATHS = 40
MAX_LENGTH = 12
LCG_SEED = 20240611
SUBTREES = ((0, 5), (1, 4), (2, 3))  # (start id, depth); 5^5 = 3125 leaves at most

CONVENTIONS = {
    "table": "the vectors hold for the table table.file (relative to this file's directory) whose sha256"
             " is table.sha256 (and only for it), its configurations numbered as tables/SAMPLER.md section 3"
             " says (id 2k the k-th unreflected string in code-point order, 2k+1 its mirror image) and its"
             " child maps read as matrices there",
    "path": "path[j] is a child slot 0..4: the tile after step j+1 is child c(path[j]+1) of the"
            " tile after step j, with configuration children[path[j]] of that tile's"
            " configuration and affine map F o child_maps[path[j]] (F the tile's map, x -> M x + o)",
    "steps": "steps[0] is the start tile itself, steps[j] the tile after j steps: its"
             " configuration id and its corners A, B, C as exact rationals p/q in lowest terms (an"
             " integer without /1), in the start tile's frame, where the start tile is the"
             " prototile A(2,0) B(2,1) C(0,0)",
    "mirror_ids": "the configuration ids along the same path from the start's mirror"
                  " configuration: the mirror of each id in steps (corners are the same in the"
                  " start tile's frame)",
    "subtrees": "all tiles = 5^depth descendants of the start tile after depth steps: counts[i] of"
                " them have configuration i, and corner_sum.A (B, C) is the exact sum of their corners A"
                " (B, C), one point per corner",
    "mirrors": "for every configuration: its mirror, and the mirrors of its children in slot"
               " order, which are the children of the mirror",
    "samples": "for placement p of placements.json (samples.placements.sha256), every one of the"
               " 5^depth descendants of the start tile, in slot order (the first path 0,0,...,0,"
               " the last 4,4,...,4), has its point at S(F(offsets[c])), F its map and c its"
               " configuration, S the similarity x -> matrix x + offset placing the start tile;"
               " every offset is read as the exact value of its text (a rational, or a decimal for"
               " optimized and large-n); points are rounded half to even to samples.decimals places"
               " and hold to within samples.tolerance",
}
SAMPLE_DEPTH = 3
SAMPLE_DECIMALS = 15
SAMPLE_TOLERANCE = "1e-12"
SIMILARITIES = (  # (start id, similarity): a turn by arctan(1/2) at scale 3/sqrt5, and a mirror
    (0, {"matrix": [["6/5", "-3/5"], ["3/5", "6/5"]], "offset": ["-7/3", "11/4"]}),
    (1, {"matrix": [["1", "1/2"], ["1/2", "-1"]], "offset": ["1/2", "-1"]}),
)


def _text(q: Fraction) -> str:
    return str(q)


def _lcg(seed: int):
    """A 32-bit LCG (Numerical Recipes constants); its high 16 bits are the draws."""
    state = seed
    while True:
        state = (1664525 * state + 1013904223) % 2**32
        yield state >> 16


def vector_paths(count: int) -> list[tuple[int, tuple[int, ...]]]:
    """The fixed ``(start id, path)`` pairs: path i has length ``i % 13``; start and slots drawn
    from the LCG.

    >>> vector_paths(108)[:2]
    [(3, ()), (48, (0,))]
    """
    draw = _lcg(LCG_SEED)
    out = []
    for i in range(PATHS):
        start = next(draw) % count
        out.append((start, tuple(next(draw) % 5 for _ in range(i % (MAX_LENGTH + 1)))))
    return out


def load_pinwheel(table_dir) -> dict:
    """The pinwheel's checked table in ``table_dir``, in the sampler's numbering."""
    return pinwheel_view(load_table(Path(table_dir) / SYSTEM_TABLE))


def _child_maps(table: dict):
    return [([[Fraction(x) for x in row] for row in m["matrix"]], [Fraction(x) for x in m["offset"]])
            for m in table["child_maps"]]


def _compose(outer, inner):
    """outer o inner for affine maps (M, o): x -> M_outer (M_inner x + o_inner) + o_outer."""
    (m, o), (n, p) = outer, inner
    return ([[m[i][0] * n[0][j] + m[i][1] * n[1][j] for j in range(2)] for i in range(2)],
            [m[i][0] * p[0] + m[i][1] * p[1] + o[i] for i in range(2)])


def _corners(table: dict, f) -> dict:
    m, o = f
    out = {}
    for k in "ABC":
        x, y = (Fraction(v) for v in table["prototile"][k])
        out[k] = [m[0][0] * x + m[0][1] * y + o[0], m[1][0] * x + m[1][1] * y + o[1]]
    return out


_IDENTITY = ([[Fraction(1), Fraction(0)], [Fraction(0), Fraction(1)]], [Fraction(0), Fraction(0)])


def follow(table: dict, start: int, path) -> list[dict]:
    """The tiles along ``path`` from configuration ``start``: id and exact corners after each step.

    >>> follow(load_pinwheel("tables"), 0, [2])[1]["A"]
    ['9/5', '2/5']
    """
    rows, maps = table["configurations"], _child_maps(table)
    config, f = start, _IDENTITY
    steps = []
    for k in (None, *path):
        if k is not None:
            config, f = rows[config]["children"][k], _compose(f, maps[k])
        steps.append({"id": config, **{p: [_text(v) for v in xy] for p, xy in _corners(table, f).items()}})
    return steps


def subtree(table: dict, start: int, depth: int) -> dict:
    """Counts by configuration and the exact corner sum of all ``5**depth`` descendants of ``start``."""
    rows, maps = table["configurations"], _child_maps(table)
    level = [(start, _IDENTITY)]
    for _ in range(depth):
        level = [(rows[c]["children"][k], _compose(f, maps[k])) for c, f in level for k in range(5)]
    counts = [0] * len(rows)
    total = {p: [Fraction(0), Fraction(0)] for p in "ABC"}
    for c, f in level:
        counts[c] += 1
        for p, (x, y) in _corners(table, f).items():
            total[p][0] += x
            total[p][1] += y
    return {"start": start, "depth": depth, "tiles": len(level), "counts": counts,
            "corner_sum": {p: [_text(v) for v in xy] for p, xy in total.items()}}


def _decimal(q: Fraction, places: int = SAMPLE_DECIMALS) -> str:
    n = round(q * 10**places)
    return f"{'-' if n < 0 else ''}{abs(n) // 10**places}.{abs(n) % 10**places:0{places}d}"


def sample_points(table: dict, offsets, start: int, similarity: dict, depth: int) -> list:
    """The exact point of every descendant of ``start`` after ``depth`` steps, in slot order:
    S(F(offsets[c])) (see ``CONVENTIONS["samples"]``); ``offsets`` are exact strings."""
    rows, maps = table["configurations"], _child_maps(table)
    s = ([[Fraction(x) for x in row] for row in similarity["matrix"]],
         [Fraction(x) for x in similarity["offset"]])
    level = [(start, s)]
    for _ in range(depth):
        level = [(rows[c]["children"][k], _compose(f, maps[k])) for c, f in level for k in range(5)]
    points = []
    for c, (m, o) in level:
        x, y = (Fraction(v) for v in offsets[c])
        points.append((m[0][0] * x + m[0][1] * y + o[0], m[1][0] * x + m[1][1] * y + o[1]))
    return points


def _samples_section(table: dict, placements: dict | None, placements_sha256: str | None) -> dict:
    if placements is None:
        return {"status": f"pending: no {PLACEMENTS_NAME} beside the table", "vectors": []}
    vectors = []
    for name in sorted(placements["placements"]):
        offsets = placements["placements"][name]["offsets"]
        for start, similarity in SIMILARITIES:
            points = sample_points(table, offsets, start, similarity, SAMPLE_DEPTH)
            vectors.append({"placement": name, "start": start, "similarity": similarity,
                            "depth": SAMPLE_DEPTH,
                            "points": [[_decimal(x), _decimal(y)] for x, y in points]})
    return {
        "placements": {"file": PLACEMENTS_NAME, "schema": placements["schema"],
                       "sha256": placements_sha256},
        "decimals": SAMPLE_DECIMALS,
        "tolerance": SAMPLE_TOLERANCE,
        "vectors": vectors,
    }


def build_vectors(table: dict, table_sha256: str, placements: dict | None = None,
                  placements_sha256: str | None = None) -> dict:
    """The conformance vectors of a (checked) table; ``table_sha256`` is its file's digest, and
    ``placements`` (with its file's digest) the placements document the samples are made from."""
    rows = table["configurations"]
    subdivision = []
    for start, path in vector_paths(len(rows)):
        steps = follow(table, start, path)
        mirror = follow(table, rows[start]["mirror"], path)
        subdivision.append({"start": start, "path": list(path), "steps": steps,
                            "mirror_ids": [s["id"] for s in mirror]})
    mirrors = [{"id": r["id"], "mirror": r["mirror"],
                "children_mirrors": [rows[c]["mirror"] for c in r["children"]]} for r in rows]
    return {
        "schema": VECTORS_SCHEMA,
        "table": {"file": SYSTEM_TABLE, "schema": SCHEMA_NAME, "sha256": table_sha256,
                  "count": len(rows)},
        "conventions": dict(sorted(CONVENTIONS.items())),
        "subdivision": subdivision,
        "subtrees": [subtree(table, start, depth) for start, depth in SUBTREES],
        "mirrors": mirrors,
        "samples": _samples_section(table, placements, placements_sha256),
    }


def vectors_json(vectors: dict) -> str:
    """The canonical text: ``indent=1`` JSON, ``\\n`` line ends, as for the table."""
    return json.dumps(vectors, indent=1, ensure_ascii=False) + "\n"


def _read_placements(directory: Path, table: dict):
    """The placements document in ``directory`` and its sha256, or (None, None) when there is none;
    it must have been computed for this (system) table."""
    from ..sampling.tiling import tiling_from_table

    path = directory / PLACEMENTS_NAME
    if not path.is_file():
        return None, None
    data = read_file(path)
    try:
        doc = json.loads(data.decode("utf-8"))
    except ValueError as error:
        raise TableError(f"{PLACEMENTS_NAME} is not valid JSON: {error}") from None
    if not isinstance(doc, dict) or doc.get("schema") != PLACEMENTS_SCHEMA:
        raise TableError(f"{PLACEMENTS_NAME} is not a {PLACEMENTS_SCHEMA} document")
    if doc.get("table_digest") != tiling_from_table(table).digest:
        raise TableError(f"{PLACEMENTS_NAME} was computed for another table; run `pinsym placements`")
    return doc, hashlib.sha256(data).hexdigest()


def write_vectors(table_dir="tables") -> dict:
    """What ``pinsym vectors`` does: load and check the table in ``table_dir``, write
    ``vectors.json`` beside it and rewrite SHA256SUMS to cover it, as one unit (``update_table_dir``).

    Returns ``{"path", "paths", "steps", "subtrees", "mirrors", "samples", "seconds"}``.
    """
    start = time.perf_counter()
    directory = Path(table_dir)
    table = load_table(directory / SYSTEM_TABLE)
    digest = hashlib.sha256(read_file(directory / SYSTEM_TABLE)).hexdigest()
    placements, placements_digest = _read_placements(directory, table)
    vectors = build_vectors(pinwheel_view(table), digest, placements, placements_digest)
    path = directory / VECTORS_NAME
    update_table_dir(directory, {VECTORS_NAME: vectors_json(vectors).encode("utf-8")})
    return {"path": path, "paths": len(vectors["subdivision"]),
            "steps": sum(len(v["steps"]) for v in vectors["subdivision"]),
            "subtrees": len(vectors["subtrees"]), "mirrors": len(vectors["mirrors"]),
            "samples": len(vectors["samples"]["vectors"]), "seconds": time.perf_counter() - start}


def check_vectors(vectors: dict, table_dir=None) -> list[str]:
    """Check vectors against pinsym's own geometry, rules and sampler: one message per failure.

    Corners are re-derived with :class:`pinsym.geometry.tiles.Tile` (subdivision by the DESIGN weights, over
    QQ<sqrt5>) and with the exact integer patches; ids with the substitution rules on strings and
    the canonical ids of the configuration graph; sample points in float64 from the sampler's own
    reading of the table and placements in ``table_dir`` (default: the shipped ones; ``load_tiling``,
    ``placement_offsets``).
    """
    from ..symbolic.graph import canonical_ids, configuration_graph
    from ..geometry.patches import build_patch
    from ..symbolic.rules import child_strings
    from ..symbolic.strings import chirality_of, mirror_string
    from ..geometry.tiles import Tile

    ids = canonical_ids(configuration_graph())
    string_of = {i: s for s, i in ids.items()}
    failures = []
    if vectors["table"]["count"] != len(ids):
        failures.append(f"table count {vectors['table']['count']}, the rules give {len(ids)}")
    flip = {"+": "-", "-": "+"}
    for n, vector in enumerate(vectors["subdivision"]):
        tile, s = Tile.prototile(), string_of[vector["start"]]
        own = chirality_of(s)
        for j, step in enumerate(vector["steps"]):
            if j:
                k = vector["path"][j - 1]
                tile, s = tile.children()[k], child_strings(s)[k]
            corners = dict(zip("ABC", tile.as_text()))
            if step != {"id": ids[s], **corners}:
                failures.append(f"subdivision {n} step {j}: expected {ids[s]} {corners}, vector {step}")
            if vector["mirror_ids"][j] != ids[mirror_string(s)]:
                failures.append(f"subdivision {n} step {j}: mirror id {vector['mirror_ids'][j]}")
            if chirality_of(s) != (own if tile.chirality > 0 else flip[own]):
                failures.append(f"subdivision {n} step {j}: chirality disagrees with the corners")
    for n, vector in enumerate(vectors["subtrees"]):
        level = [string_of[vector["start"]]]
        for _ in range(vector["depth"]):
            level = [t for s in level for t in child_strings(s)]
        counts = [0] * len(ids)
        for s in level:
            counts[ids[s]] += 1
        patch = build_patch(vector["depth"], backend="exact")
        sums = patch.corners.sum(axis=0)
        corner_sum = {p: [_text(Fraction(int(v), patch.denominator)) for v in sums[i]]
                      for i, p in enumerate("ABC")}
        if counts != vector["counts"] or corner_sum != vector["corner_sum"]:
            failures.append(f"subtree {n} (start {vector['start']}, depth {vector['depth']}) disagrees")
    for vector in vectors["mirrors"]:
        s = string_of[vector["id"]]
        if (vector["mirror"] != ids[mirror_string(s)] or vector["children_mirrors"]
                != [ids[mirror_string(t)] for t in child_strings(s)]):
            failures.append(f"mirrors: configuration {vector['id']} disagrees")
    failures += _check_samples(vectors["samples"], Path(table_dir or shipped_table_dir()))
    return failures


def _check_samples(samples: dict, directory: Path) -> list[str]:
    import numpy as np

    from ..sampling.offsets import placement_offsets
    from ..sampling.tiling import load_tiling

    if not samples["vectors"]:
        return [] if not (directory / PLACEMENTS_NAME).is_file() else [f"no sample vectors but a {PLACEMENTS_NAME}"]
    tiling = load_tiling(directory / SYSTEM_TABLE)
    tolerance = float(samples["tolerance"])
    failures = []
    for n, vector in enumerate(samples["vectors"]):
        offsets = placement_offsets(tiling, vector["placement"], path=directory / PLACEMENTS_NAME)
        lin = np.array([[[float(Fraction(x)) for x in row] for row in vector["similarity"]["matrix"]]])
        off = np.array([[float(Fraction(x)) for x in vector["similarity"]["offset"]]])
        cfg = np.array([vector["start"]])
        for _ in range(vector["depth"]):
            off = (np.einsum("nab,kb->nka", lin, tiling.off) + off[:, None, :]).reshape(-1, 2)
            lin = np.einsum("nab,kbc->nkac", lin, tiling.lin).reshape(-1, 2, 2)
            cfg = tiling.children[cfg].reshape(-1)
        points = np.einsum("nab,nb->na", lin, offsets[cfg]) + off
        expected = np.array([[float(x) for x in p] for p in vector["points"]])
        if expected.shape != points.shape or np.abs(points - expected).max() > tolerance:
            failures.append(f"samples {n} ({vector['placement']}, start {vector['start']}) disagree"
                            f" with the sampler's points")
    return failures
