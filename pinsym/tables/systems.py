"""Any tiling system end to end: derive, close, count, check, and write ``tables/<system>/``.

Both roads meet here: geometry derives the rules by subdividing each collared tile once, from
one seed collar (:mod:`pinsym.geometry.collared`), or, to verify, reads them off an exact patch
(every tile of the second-last level whose points all close; its children read on the last
level); the symbolic side closes the rules from the seed, builds the graph and solves for exact
frequencies.

>>> from pinsym.tilings import load
>>> result = enumerate_system(load("chair"))
>>> result["count"], result["orientations"], result["area_factor"], result["ok"]
(14, {'L': 4}, '4', True)
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from pinsym.geometry.marked_points import children_of, read_level, vertex_stars
from pinsym.exact import quadratic
from pinsym.exact.text import shorten
from pinsym.geometry.substitution import NAME_PATTERN, System, build, parse_description, patch_cost
from pinsym.geometry.symmetries import orientations, symmetry_groups
from pinsym.tables.directory import JSON_NAME, SUMS_NAME, TableError, check_sums, read_file, table_file, unique_keys, update_table_dir
from pinsym.tables.reading import parse_json
from pinsym.symbolic.derived import add_rule, closure_from, frequencies, graph, graph_summary, qtext

__all__ = ["SCHEMA_NAME", "build_system_table", "check_system_table", "derive_rules", "enumerate_system",
           "is_system_table", "load_table", "system_table_json", "write_system_table"]

SCHEMA_NAME = "pinsym.system/1"
MAX_DEPTH = 12
DEEP_TILES = 1e6  # the deeper verification patch is read whole up to this size, else near its centre
MAX_BLOCK_TILES = 100_000_000  # read block by block, a verification patch's size is bounded by time, not memory

CONVENTIONS = {
    "system": "the tiling description the table was derived from (pinsym/tilings/, README 'Tiling descriptions'):"
              " field Q(z), z = exp(2 pi i / n); prototiles with boundary points counter-clockwise; children"
              " x -> linear*x + offset, or linear*conj(x) + offset when reflect",
    "string": "at each boundary point of the tile, in the prototile's order, the symbols of every tile meeting"
              " there (upper case unreflected, lower case reflected), starting with the tile's own symbol, read"
              " counter-clockwise for an unreflected tile and clockwise for a reflected one; joined by '-'",
    "ids": "configurations in plain code-point order of their strings; children[k] is the id of child k in the"
           " order of the system's substitution for the tile's prototile",
    "frequency": "the share of tiles with this configuration: the left Perron-Frobenius eigenvector of the"
                 " substitution matrix for eigenvalue area_factor, exact in Q(sqrt d), summing to 1",
    "offset": "the sample point of the configuration in its prototile's frame (the centroid), exact in Q(z)",
    "collar": "every other tile sharing a point with the configuration's tile, as its map x -> linear*x + offset"
              " (linear*conj(x) + offset when reflect) in the frame where the tile is its prototile (x -> conj(x)"
              " when the configuration is reflected), each neighbour by the least of its labellings; the string"
              " is read off the collar alone",
    "vertex_stars": "cyclic lists at tile corners, counter-clockwise in least rotation; (Xx) is a glued"
                    " half-tile with its mirror partner, the whole tile; frequencies[i] is the number of vertices"
                    " with star decorated[i] per tile of the substitution (configuration), exact in Q(sqrt d):"
                    " the sum over configurations c of f_c (vertices of c with that star) / (tiles meeting there)",
}

#: Added to the conventions of a system with a prototile symmetry (pinsym.geometry.symmetries).
SYMMETRY_CONVENTION = (
    "a prototile's symmetries are the isometries of its points that map its children onto its children"
    " (derived from the description); each symbol stands for its orbit under them (the least symbol of the"
    " orbit), a tile is read under each of its labellings and its string is the least, and its children are"
    " listed in that labelling's slot order; a prototile with a mirror symmetry is written in one parity")


@dataclass
class BlockReading:
    """What the last two levels of a patch show, read block by block (:func:`read_in_blocks`)."""

    rules: dict       # parent string -> children strings
    strings: set      # every complete tile's string on the last level
    stars: dict       # "decorated", "decorated_up_to_mirror", "shape": the last level's vertex stars
    parents: int      # complete tiles of the second-last level read


def read_in_blocks(system: System, upper, show_progress: bool = False) -> BlockReading:
    """Rules, strings and vertex stars of level ``upper`` and its children, a block at a time
    (:mod:`pinsym.geometry.regions`): ValueError if a string has two sets of children."""
    from pinsym.geometry.regions import PER_BLOCK, blocks, read_block
    from pinsym.progress import progress

    groups = symmetry_groups(system)
    out = BlockReading({}, set(), {"decorated": set(), "decorated_up_to_mirror": set(), "shape": set()}, 0)
    for block in progress(blocks(system, upper, PER_BLOCK), "blocks read", enabled=show_progress):
        tiles, top, below, bottom = read_block(system, upper, block, groups)
        out.parents += _add_rules(out.rules, groups, tiles, top, below, bottom, len(block.core))
        out.strings.update(s for s in bottom.strings if s is not None)
        for kind, found in vertex_stars(system, bottom, below, groups).items():
            out.stars[kind] |= found
    return out


#: Added to the conventions of a system whose children are not all in their slots' frames.
CHILD_MAPS_CONVENTION = (
    "child k of a configuration whose tile is x -> T(x), in the frame its string is read in, is the tile"
    " T(child_maps[k](x)): the substitution's slot map turned by the symmetry of the child's prototile that"
    " makes it the frame the child's own string is read in (x -> linear*x + offset, or linear*conj(x) + offset"
    " when reflect); listed for every configuration when some child's frame is not its slot's")


def _child_maps(system: System, groups, q: int, frames) -> list:
    """Configuration's child maps S_k o Y_k (exact text), Y_k the k-th child's frame symmetry."""
    from pinsym.geometry.symmetries import Motion

    F = system.F
    out = []
    for c, index in zip(system.children[q], frames):
        m = Motion(c.linear, c.offset, c.reflect).after(F, groups[c.tile][index].motion)
        out.append({"linear": F.text(m.linear), "offset": F.text(m.offset), "reflect": m.reflect})
    return out


def derive_rules(patch) -> tuple[dict, dict]:
    """Rules read off the last two levels of ``patch``: ``{parent string: children strings}``, and
    the configuration counts of the last level. ValueError if a string has two sets of children."""
    system = patch.system
    groups = symmetry_groups(system)
    upper, lower = patch.levels[-2], patch.levels[-1]
    top, bottom = read_level(system, upper, groups), read_level(system, lower, groups)
    rules: dict = {}
    _add_rules(rules, groups, upper, top, lower, bottom, len(upper.proto))
    return rules, top, bottom


def _add_rules(rules: dict, groups, upper, top, lower, bottom, count: int) -> int:
    """Add the rule of each complete tile among the first ``count`` of ``upper`` (its string, its
    children's strings on ``lower`` in the slot order of the labelling that gave it its string);
    returns how many. ValueError if a complete tile has an open child or a string two sets of children."""
    kids = children_of(upper, lower)
    added = 0
    for i in range(count):
        s = top.strings[i]
        if s is None:
            continue
        slots = groups[int(upper.proto[i])][top.labelling[i]].child_slot
        children = tuple(bottom.strings[kids[i][k]] for k in slots)
        if any(c is None for c in children):
            raise ValueError(f"a complete tile {s!r} has a child with an open point: the patch is not exact")
        add_rule(rules, s, children)
        added += 1
    return added


def _centroid(system: System, q: int) -> list[Fraction]:
    """The area centroid of prototile q, exact in Q(z) (triangles: the mean of the corners)."""
    from pinsym.geometry.substitution import _imag, _mulf, _conjf

    F = system.F
    p = system.prototiles[q]
    pts = [pt for pt, corner in zip(p.points, p.corners) if corner]
    if len(pts) == 3:
        return [sum(c) / 3 for c in zip(*pts)]
    total_w = (Fraction(0), Fraction(0))
    acc = [Fraction(0)] * F.deg
    for j in range(1, len(pts) - 1):
        w = _imag(F, _mulf(F, _conjf(F, tuple(a - b for a, b in zip(pts[j], pts[0]))),
                           tuple(a - b for a, b in zip(pts[j + 1], pts[0]))))
        g = [(a + b + c) / 3 for a, b, c in zip(pts[0], pts[j], pts[j + 1])]
        acc = [x + y for x, y in zip(acc, _mulf(F, tuple(F.embed_real(*w)), tuple(g)))]
        total_w = (total_w[0] + w[0], total_w[1] + w[1])
    a, b = total_w
    norm = a * a - F.d * b * b if F.d != 1 else None
    inv = (1 / (a + b), Fraction(0)) if F.d == 1 else (a / norm, -b / norm)
    return list(_mulf(F, tuple(acc), tuple(F.embed_real(*inv))))


def enumerate_system(system: System, depth: int | None = None, seed: str | None = None,
                     verify: bool = False, show_progress: bool = False) -> dict:
    """Derive, close and check one system; plain data for the CLI and the table.

    The closure is derived from collars (:func:`pinsym.geometry.collared.collar_closure`): each
    distinct collar met is subdivided once and its children read off, from the least complete
    tile of the shallowest patch that has one; the table is the closure from ``seed`` (default:
    that tile's string), which must be one of the configurations found.
    ``verify`` adds the independent road, exact patches: the least depth whose derived rules cover
    the closure, then a patch two levels deeper near its centre, or the given ``depth``; their rules
    must agree, their strings lie in the closure and their vertex stars be the collars' (read block
    by block: :func:`_patch_check`). Each patch's cost is estimated from the description first.
    """
    from pinsym.geometry.collared import collar_closure

    t0 = time.perf_counter()
    if depth is not None and not verify:
        raise ValueError("--depth is the depth of the --verify patch: give --verify too, or drop --depth")
    if depth is not None and (isinstance(depth, bool) or not isinstance(depth, int) or depth < 2):
        raise ValueError(f"depth must be a whole number >= 2 (rules are read off a patch's last two levels),"
                         f" got {shorten(repr(depth))}")
    if depth is not None:
        check_verify_cost(system, depth, "--depth")
    checks = []
    if seed is not None and not isinstance(seed, str):
        raise ValueError(f"seed must be a configuration string, got {shorten(repr(seed))}")
    found = collar_closure(system, show_progress=show_progress)
    start = seed or found.seed
    table = closure_from(start, found.rules)  # a seed that is no configuration: one line
    checks.append(("closure", set(table) == set(found.rules),
                   f"{len(table)} configurations from {start!r}, each child read off its parent's collar subdivided"
                   f" once ({found.collars} distinct collars)"))
    g = graph(table)
    info = graph_summary(g)
    checks.append(("graph", info["primitive"], f"strongly connected {info['strongly_connected']}, aperiodic {info['aperiodic']}"))
    root = system.area_factor
    try:
        freqs = frequencies(g, root, system.F.d)
        checks.append(("perron-frobenius", True, f"a positive exact eigenvector for {qtext(root, system.F.d)}"
                       " = the area inflation factor, so it is the Perron-Frobenius eigenvalue"))
    except ValueError as err:
        freqs = None
        checks.append(("perron-frobenius", False, str(err)))
    stars = found.stars
    star_freqs = None if freqs is None else star_frequencies(found.stars_of, freqs)
    orient = orientations(system)
    if verify:
        checks.append(_patch_check(system, table, stars, depth, show_progress))
    return {
        "system": system, "collars": found.collars, "collar_of": found.collar_of, "frames_of": found.frames_of,
        "seed": start, "rules": table,
        "graph": g, "summary": info,
        "count": len(table), "frequencies": freqs, "area_factor": qtext(root, system.F.d),
        "vertex_stars": {k: sorted(map(str, v)) for k, v in stars.items()}, "star_frequencies": star_freqs,
        "orientations": orient, "checks": checks, "ok": all(c[1] for c in checks),
        "seconds": time.perf_counter() - t0,
    }


def check_verify_cost(system: System, depth: int, what: str) -> None:
    """ValueError (one line, with the estimate) when reading a depth-``depth`` patch block by block
    would not fit here: memory is the levels above the last and one block, time every tile."""
    from pinsym.geometry.patches import check_cost
    from pinsym.geometry.regions import block_read_cost

    check_cost(block_read_cost(system, depth), f"{what}: a depth-{depth} patch of {system.name}",
               max_tiles=MAX_BLOCK_TILES)


def _patch_check(system: System, table: dict, stars: dict, depth: int | None, show_progress: bool):
    """The independent road: rules, strings and vertex stars read off exact patches, block by block.

    The least depth whose patch shows every configuration as a complete parent (read whole), then
    two levels deeper, whole or near its centre (about ``DEEP_TILES`` tiles); or the given
    ``depth``, whole. Every rule read must be the closure's, every string in it, and the vertex
    stars seen, together, the collars'.
    """
    from pinsym.geometry.regions import build_around

    if depth is not None:
        readings = [(depth, "whole", read_in_blocks(system, build(system, depth - 1).levels[-1], show_progress))]
    else:
        for d in range(2, MAX_DEPTH + 1):
            check_verify_cost(system, d, "--verify")
            first = read_in_blocks(system, build(system, d - 1).levels[-1], show_progress)
            if set(first.rules) >= set(table):
                break
        else:
            raise ValueError(f"{system.name}: no patch up to depth {MAX_DEPTH} shows all {len(table)} configurations")
        deep = build_around(system, d + 2, DEEP_TILES)
        kept = len(deep.levels[-1].proto)
        how = "whole" if kept >= round(patch_cost(system, d + 2).tiles) else f"near its centre ({kept:,} tiles)"
        readings = [(d, "whole", first), (d + 2, how, read_in_blocks(system, deep.levels[-2], show_progress))]
    agree = all(table.get(s) == kids for _, _, r in readings for s, kids in r.rules.items())
    inside = all(s in table for _, _, r in readings for s in (*r.rules, *r.strings))
    seen = {k: set().union(*(r.stars[k] for _, _, r in readings)) for k in stars}
    where = " and ".join(f"depth {d} {how}" for d, how, _ in readings)
    return ("patch", agree and inside and seen == stars,
            f"{where}: {sum(len(r.rules) for _, _, r in readings[:1])} rules read off exact patches agree, every"
            " string in the closure, the same vertex stars")


def star_frequencies(stars_of: dict, freqs: dict) -> dict:
    """Per vertex star its exact number per tile: a vertex with star S is met by n tiles, each at
    one of its points, so it is the sum over configurations c of f_c (vertices of c with star S) / n."""
    out: dict = {}
    for s, f in freqs.items():
        for star, n in stars_of[s]:
            a, b = out.get(star, (Fraction(0), Fraction(0)))
            out[star] = (a + f[0] / n, b + f[1] / n)
    return out


def build_system_table(result: dict) -> dict:
    """The canonical table (plain data) of an :func:`enumerate_system` result."""
    system = result["system"]
    F, d = system.F, system.F.d
    order = sorted(result["rules"])
    ids = {s: i for i, s in enumerate(order)}
    symbol_proto = {}
    for q, p in enumerate(system.prototiles):
        for sym in p.symbols:
            symbol_proto[sym.upper()] = q
    offsets = {q: F.text(_centroid(system, q)) for q in range(len(system.prototiles))}
    conventions = dict(CONVENTIONS)
    groups = symmetry_groups(system)
    if any(len(group) > 1 for group in groups):
        conventions["symmetries"] = SYMMETRY_CONVENTION
    framed = any(any(result["frames_of"][s]) for s in order)  # some child's frame is its slot's turned by a symmetry
    if framed:
        conventions["child_maps"] = CHILD_MAPS_CONVENTION
    rows = []
    for i, s in enumerate(order):
        q = symbol_proto[s[0].upper()]
        protos, motions = result["collar_of"][s]
        collar = [{"prototile": system.prototiles[p].name, "reflect": m.reflect, "linear": F.text(m.linear),
                   "offset": F.text(m.offset)} for p, m in zip(protos[1:], motions[1:])]
        rows.append({"id": i, "string": s, "prototile": system.prototiles[q].name, "reflected": s[0].islower(),
                     "children": [ids[c] for c in result["rules"][s]],
                     **({"child_maps": _child_maps(system, groups, q, result["frames_of"][s])} if framed else {}),
                     "frequency": qtext(result["frequencies"][s], d), "offset": offsets[q], "collar": collar})
    return {
        "schema": SCHEMA_NAME,
        "conventions": dict(sorted(conventions.items())),
        "system": system.description,
        "area_factor": result["area_factor"],
        "orientations": result["orientations"],
        "vertex_stars": {"decorated": result["vertex_stars"]["decorated"],
                         "frequencies": [qtext(result["star_frequencies"][star], d)
                                         for star in result["vertex_stars"]["decorated"]],
                         "count": len(result["vertex_stars"]["decorated"]),
                         "count_up_to_mirror": len(result["vertex_stars"]["decorated_up_to_mirror"]),
                         "count_by_shape": len(result["vertex_stars"]["shape"])},
        "count": len(rows),
        "configurations": rows,
    }


def system_table_json(table: dict) -> str:
    return json.dumps(table, indent=1, ensure_ascii=False) + "\n"


def write_system_table(table: dict, out_dir) -> list[Path]:
    """Write ``<out_dir>/<system>/configurations.json`` and its SHA256SUMS as one unit (the directory
    is replaced whole, :func:`pinsym.tables.directory.update_table_dir`): an interrupt leaves the old
    table with its old sums. The schema's JSON Schema goes beside the tables, ``<out_dir>/schema.json``
    (the same bytes for every table, so it is rewritten only when missing or different)."""
    from pinsym.tables.schema import SCHEMA_FILE, schema_json

    name = table["system"]["name"]
    if not isinstance(name, str) or not NAME_PATTERN.fullmatch(name):
        raise ValueError(f"{shorten(repr(name))} is not a tiling name, so it cannot name a directory in {out_dir}")
    written = update_table_dir(Path(out_dir) / name, {JSON_NAME: system_table_json(table).encode("utf-8")})
    schema, path = schema_json().encode("utf-8"), Path(out_dir) / SCHEMA_FILE
    if not (path.is_file() and path.read_bytes() == schema):
        written += update_table_dir(out_dir, {SCHEMA_FILE: schema})
    return written


def is_system_table(path) -> bool:
    """Whether ``path`` (a file or its directory) holds a ``pinsym.system/1`` table."""
    path = Path(path)
    path = path / JSON_NAME if path.is_dir() else path
    try:  # only a regular file of bounded size: a FIFO or /dev/zero must not block or fill memory
        head = read_file(path, head=200).decode("utf-8", "replace")
    except TableError:
        return False
    return f'"schema": "{SCHEMA_NAME}"' in head


def _parse_real(text: str, d: int, where: str) -> tuple[Fraction, Fraction]:
    import re

    m = re.fullmatch(r"(?:(-?\d+(?:/\d+)?)(?=[+-]|$))?(?:([+-])?(?:(\d+(?:/\d+)?)\*)?sqrt" + str(d) + r")?", text)
    if d == 1 or "sqrt" not in text:
        try:
            value = Fraction(text)
        except (ValueError, ZeroDivisionError):
            raise ValueError(f"{where}: not an exact number: {text!r}") from None
        if str(value) != text:
            raise ValueError(f"{where}: not in canonical form: {text!r} (write {str(value)!r})")
        return value, Fraction(0)
    if not m:
        raise ValueError(f"{where}: not an exact number of Q(sqrt{d}): {text!r}")
    a = Fraction(m.group(1) or 0)
    b = Fraction(m.group(3) or 1) * (-1 if m.group(2) == "-" else 1)
    if qtext((a, b), d) != text:
        raise ValueError(f"{where}: not in canonical form: {text!r}")
    return a, b


def _string_of_collar(system: System, groups, q: int, reflected: bool, collar, where: str):
    """The string a table row's collar shows (its tile the prototile q, mirrored when reflected)."""
    from pinsym.geometry.collared import collar_string
    from pinsym.geometry.symmetries import Motion

    F = system.F
    names = [p.name for p in system.prototiles]
    one = tuple(F.parse_fractions("1"))
    protos, motions = [q], [Motion(one, tuple(F.parse_fractions("0")), reflected)]
    if not isinstance(collar, list) or not collar:
        raise ValueError(f"{where}: collar must list the neighbouring tiles")
    for k, c in enumerate(collar):
        if not (isinstance(c, dict) and c.get("prototile") in names and isinstance(c.get("reflect"), bool)):
            raise ValueError(f"{where}: collar[{k}] needs prototile, reflect, linear, offset")
        try:
            motions.append(Motion(tuple(F.parse_fractions(c["linear"])), tuple(F.parse_fractions(c["offset"])), c["reflect"]))
        except (KeyError, ValueError) as error:
            raise ValueError(f"{where}: collar[{k}]: {error}") from None
        protos.append(names.index(c["prototile"]))
    return collar_string(system, protos, motions, groups)


def check_system_table(path, derive: bool = True) -> str:
    """What ``pinsym check-table`` prints for a table :func:`load_system_table` accepts."""
    table = load_table(path, derive=derive)
    return (f"{table_file(path)}: ok ({table['count']} configurations of {table['system']['name']}, schema {SCHEMA_NAME}"
            + ("; equal to the table its description derives)" if derive else ")"))


def load_table(path=None, derive: bool = False) -> dict:
    """Read and check a ``pinsym.system/1`` table file (or its directory; default the pinwheel's
    shipped table); ValueError naming the first problem.

    >>> load_table()["configurations"][0]["string"]
    'ADa-BbBCcbcC-CBad-DaA'

    Checks SHA256SUMS, the form (every field of its type), the description, ids, strings (distinct,
    sorted, own symbol first), children (in range, one per child slot, of the slot's prototile and
    parity, the parity free for a prototile with a mirror symmetry, :mod:`pinsym.geometry.symmetries`),
    each string read back off its collar, frequencies (canonical, positive, sum 1, f M = area_factor
    f exactly), offsets, and that the file is its canonical text. With ``derive`` (``pinsym
    check-table``), its meaning too: the table is derived afresh from the description it holds and
    must equal it field by field (strings, children, collars, frequencies, vertex stars, orientations).
    """
    if path is None:
        from pinsym.tables.pinwheel_view import SYSTEM_TABLE
        from pinsym.tables.shipped import shipped_file

        path = shipped_file(SYSTEM_TABLE)
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"the table must be a path to a table file or its directory, got {shorten(repr(path))}")
    path = table_file(path)
    data = read_file(path)
    if not os.path.lexists(path.parent / SUMS_NAME):  # a dangling link, a loop or a directory is no absence
        raise ValueError(f"{path}: no {SUMS_NAME} beside it")
    check_sums(path.parent, path.name)  # a damaged file is named by its checksum before its JSON is read
    table = parse_json(data, str(path), object_pairs_hook=unique_keys)
    text = data.decode("utf-8")
    _check_form(table, path)
    system = parse_description(table.get("system"), f"{path}: system")
    if path.parent.name != system.name:  # a table names its directory, as pinsym enumerate --tiling writes it
        raise ValueError(f"{path}: the table of {system.name!r} must lie in a directory named {system.name!r},"
                         f" not {shorten(repr(path.parent.name))}")
    F, d = system.F, system.F.d
    rows = table.get("configurations")
    if not isinstance(rows, list) or table.get("count") != len(rows) or not rows:
        raise ValueError(f"{path}: count does not match the configurations")
    strings = [r.get("string") for r in rows]
    if strings != sorted(set(strings)):
        raise ValueError(f"{path}: strings are not distinct and in code-point order")
    root = _parse_real(table.get("area_factor", ""), d, f"{path}: area_factor")
    if root != system.area_factor:
        raise ValueError(f"{path}: area_factor {table.get('area_factor')!r} is not the description's {qtext(system.area_factor, d)}")
    names = [p.name for p in system.prototiles]
    by_symbol = {s: q for q, p in enumerate(system.prototiles) for s in p.symbols}
    # a prototile with an orientation-reversing symmetry is written in one parity whatever its slot's
    groups = symmetry_groups(system)
    mirror_symmetric = {q for q, group in enumerate(groups) if any(g.reflect for g in group)}
    offsets = {q: F.text(_centroid(system, q)) for q in range(len(names))}
    freqs, total = [], (Fraction(0), Fraction(0))
    for i, r in enumerate(rows):
        where = f"{path}: configurations[{i}]"
        if r.get("id") != i:
            raise ValueError(f"{where}: id must be {i}")
        s = r["string"]
        q = by_symbol.get(s[:1].upper())
        if q is None or r.get("prototile") != names[q] or r.get("reflected") != s[0].islower():
            raise ValueError(f"{where}: prototile/reflected do not match the string's own symbol")
        if len(s.split("-")) != len(system.prototiles[q].points):
            raise ValueError(f"{where}: the string needs one list per boundary point of {names[q]}")
        kids = r.get("children")
        slots = system.children[q]
        if not isinstance(kids, list) or len(kids) != len(slots):
            raise ValueError(f"{where}: needs {len(slots)} children")
        for k, (c, slot) in enumerate(zip(kids, slots)):
            if not isinstance(c, int) or not 0 <= c < len(rows):
                raise ValueError(f"{where}: child {k} is not an id")
            cs = rows[c]["string"]
            if by_symbol.get(cs[0].upper()) != slot.tile or (
                    cs[0].islower() != (s[0].islower() ^ slot.reflect) and slot.tile not in mirror_symmetric):
                raise ValueError(f"{where}: child {k} ({cs!r}) is not of the slot's prototile and parity")
        if r.get("offset") != offsets[q]:
            raise ValueError(f"{where}: offset must be the centroid {offsets[q]!r}")
        if _string_of_collar(system, groups, q, s[0].islower(), r.get("collar"), where) != s:
            raise ValueError(f"{where}: the string is not the one its collar shows")
        f = _parse_real(r.get("frequency", ""), d, f"{where}: frequency")
        if quadratic.sign(f, d) <= 0:
            raise ValueError(f"{where}: frequency is not positive")
        freqs.append(f)
        total = (total[0] + f[0], total[1] + f[1])
    if total != (1, 0):
        raise ValueError(f"{path}: frequencies sum to {qtext(total, d)}, not 1")
    image = [(Fraction(0), Fraction(0))] * len(rows)
    for i, r in enumerate(rows):
        for c in r["children"]:
            image[c] = (image[c][0] + freqs[i][0], image[c][1] + freqs[i][1])
    for i, f in enumerate(freqs):
        lf = (root[0] * f[0] + d * root[1] * f[1], root[0] * f[1] + root[1] * f[0])
        if image[i] != lf:
            raise ValueError(f"{path}: configurations[{i}]: f M = area_factor f fails")
    stars = table.get("vertex_stars", {})
    star_freqs = stars.get("frequencies")
    if not isinstance(star_freqs, list) or len(star_freqs) != len(stars.get("decorated", [])):
        raise ValueError(f"{path}: vertex_stars needs one frequency per decorated star")
    for i, text_f in enumerate(star_freqs):
        if quadratic.sign(_parse_real(text_f, d, f"{path}: vertex_stars.frequencies[{i}]"), d) <= 0:
            raise ValueError(f"{path}: vertex_stars.frequencies[{i}] is not positive")
    if system_table_json(table) != text:
        raise ValueError(f"{path}: not in canonical form (regenerate with pinsym enumerate --tiling {system.name})")
    if derive:
        _check_derived(table, system, path)
    return table


#: The fields of a table and of each configuration row, with their JSON types (bool is no int here).
_TABLE_FIELDS = {"schema": str, "system": dict, "area_factor": str, "orientations": dict, "vertex_stars": dict,
                 "count": int, "configurations": list}
_ROW_FIELDS = {"id": int, "string": str, "prototile": str, "reflected": bool, "children": list,
               "frequency": str, "offset": str}


def _check_form(table, path) -> None:
    """Every field present with its JSON type, before any is read for its meaning."""
    def kind(value, expected) -> bool:
        return isinstance(value, expected) and (expected is bool or not isinstance(value, bool))

    if not isinstance(table, dict):
        raise ValueError(f"{path}: a table is a JSON object, got {type(table).__name__}")
    if table.get("schema") != SCHEMA_NAME:
        raise ValueError(f"{path}: schema must be {SCHEMA_NAME!r}, got {shorten(repr(table.get('schema')))}")
    for key, expected in _TABLE_FIELDS.items():
        if not kind(table.get(key), expected):
            raise ValueError(f"{path}: {key} must be a JSON {_JSON_TYPE[expected]}")
    unknown = sorted(set(table) - set(_TABLE_FIELDS) - {"conventions"})
    if unknown:  # a field this reader does not know may change the meaning of those it does
        raise ValueError(f"{path}: unexpected field {shorten(repr(unknown[0]))} (schema {SCHEMA_NAME})")
    for i, row in enumerate(table["configurations"]):
        if not isinstance(row, dict):
            raise ValueError(f"{path}: configurations[{i}] must be a JSON object")
        unknown = sorted(set(row) - set(_ROW_FIELDS) - {"collar", "child_maps"})
        if unknown:
            raise ValueError(f"{path}: configurations[{i}] has an unexpected field {shorten(repr(unknown[0]))}")
        for key, expected in _ROW_FIELDS.items():
            if not kind(row.get(key), expected):
                raise ValueError(f"{path}: configurations[{i}].{key} must be a JSON {_JSON_TYPE[expected]}")
        if not row["string"]:
            raise ValueError(f"{path}: configurations[{i}].string is empty")
        if not all(kind(c, int) for c in row["children"]):
            raise ValueError(f"{path}: configurations[{i}].children must be ids (JSON integers)")


_JSON_TYPE = {str: "string", dict: "object", int: "integer", list: "array", bool: "boolean (true or false)"}


def _check_derived(table: dict, system: System, path) -> None:
    """The table equals the one its own description derives (enumerated afresh): its meaning, not
    only its form. Names the first field that differs."""
    try:
        fresh = build_system_table(enumerate_system(system))
    except ValueError as error:
        raise ValueError(f"{path}: its description derives no table ({error})") from None
    for key in fresh:
        if key == "configurations":
            continue
        if table.get(key) != fresh[key]:
            raise ValueError(f"{path}: {key} differs from what its description derives")
    if len(table["configurations"]) != len(fresh["configurations"]):
        raise ValueError(f"{path}: {table['count']} configurations, but its description derives "
                         f"{len(fresh['configurations'])}")
    for i, (row, want) in enumerate(zip(table["configurations"], fresh["configurations"])):
        for key in sorted(set(row) | set(want)):
            if row.get(key) != want.get(key):
                raise ValueError(f"{path}: configurations[{i}].{key} differs from what its description derives")
    if set(table) != set(fresh):
        raise ValueError(f"{path}: unknown field {sorted(set(table) - set(fresh))[0]!r}")
