"""Whole-sample conformance vectors: ``tables/samples.json``, what ``tables/SAMPLER.md`` makes reproducible.

For the stream, the first words and draws of a few seeds; for each placement, its offsets and rank
digits as the sampler uses them; for a handful of cases (n, seed, window, placement, density as a
small array), the complete ordered point list ``pinsym sample`` returns, with the first root drawn
(its intermediate values, to debug an implementation against) and the number of stream words used.
Points are JSON numbers written as Python's shortest round-trip ``repr``, so a reader gets the very
doubles. ``pinsym sample-vectors --check`` regenerates the file in memory and requires it
byte-identical.

>>> doc = build_samples("tables", cases=CASES[:1])
>>> doc["cases"][0]["n"], len(doc["cases"][0]["points"])
(1, 1)
"""

from __future__ import annotations

import hashlib
import json
import re
import time
from pathlib import Path

import numpy as np

from . import density as _density
from .offsets import PLACEMENTS, placement_offsets
from .descent import _layout
from .sampler import _draw
from ..tables.pinwheel_view import SYSTEM_TABLE
from .tiling import load_tiling
from .stream import SplitMix64
from .systems import SYSTEM_PLACEMENTS, sample_system, system_child_order, system_offsets, system_sampler, unit_roots

__all__ = ["SAMPLES_NAME", "SAMPLES_SCHEMA", "CASES", "SYSTEM_SAMPLES_NAME", "SYSTEM_SAMPLES_SCHEMA", "SYSTEM_CASES",
           "SYSTEM_DENSITY_CASES", "SYSTEM_PROGRESSIVE_CASES",
           "build_samples", "build_system_samples", "samples_json", "write_samples", "check_samples"]

SAMPLES_NAME = "samples.json"
SAMPLES_SCHEMA = "pinsym.samples/1"
STREAM_SEEDS = (0, 1, 1234567, 2**64 - 1)
STREAM_WORDS = 8
BELOW = (6, 33000, 2**63 + 1)  # moduli for the first below(m) of each seed

# (n, seed, window or None, placement, density rows or None); a density without a window spans its
# aspect box (SAMPLER.md 2). The last two grids are the levels issue 22 found losing every point.
CASES = (
    (1, 0, None, "optimized", None),
    (10, 1, None, "centroid", None),
    (100, 2, (0.25, 0.1, 0.75, 0.35), "fixed-point", None),
    (1000, 3, None, "optimized", None),
    (1000, 2**64 - 1, (0.1, 0.2, 0.3, 0.9), "vertex", None),
    (2500, 12345678901234567890, None, "optimized", None),
    (3, 9, (0.4, 0.4, 0.41, 0.45), "centroid", None),
    (2000, 11, None, "large-n", None),
    (500, 5, None, "centroid", ((0.5, 1.0), (2.0, 0.25))),
    (800, 6, (0.2, 0.2, 0.9, 0.7), "optimized", ((1.0, 0.0, 0.5, 3.0), (0.25, 1.0, 1.0, 2.0), (0.0, 0.75, 1.5, 1.0))),
    (700, 7, None, "optimized", ((3 / 255, 3 / 255, 6 / 255, 6 / 255),)),  # a 1 x 4 grid: window (0, 0, 1, 1/4)
    (300, 8, None, "large-n", ((1000 / 65535,) * 2,) * 3),  # constant, 3 x 2: window (0, 0, 2/3, 1)
)

CONVENTIONS = {
    "normative": "tables/SAMPLER.md defines the sampler; these are its outputs for the tables whose"
                 " sha256 are table.sha256 and placements.sha256",
    "stream": "per seed: the first SplitMix64 words (hex), the first uniform doubles of a fresh stream,"
              " and below(m) for each m of 'below' (decimal strings), each from a fresh stream of that seed",
    "ids": "configuration c is numbered as tables/SAMPLER.md section 3 numbers the pinwheel's table"
           " (table.file, pinsym.system/1): id 2k the k-th unreflected string in code-point order, 2k+1 its"
           " mirror image",
    "placements": "per placement: offsets[c] as the doubles the sampler uses, and rank_digits[c][k],"
                  " the position of child slot k in configuration c's progressive order",
    "cases": "window is the window the case was drawn in (the unit square [0,0,1,1] when none was"
             " given; for a density given without one, the window it derives, SAMPLER.md section 2);"
             " density null is uniform sampling (exactly n points), else the rows of a pixel grid, row 0"
             " on top; points in output order",
    "root": "the first root drawn for the case (SAMPLER.md, Root): start_cfg, direction [co, si],"
            " point [a, b] after the fold, start_map and root_map [a, b, c, d, e, f], the parent"
            " slots in order of drawing, height, root_cfg, root_rank; words: stream words the"
            " whole case used",
}


SYSTEM_SAMPLES_NAME = "system-samples.json"
SYSTEM_SAMPLES_SCHEMA = "pinsym.system-samples/1"
# (n, seed, window or None, placement) for every system's table; an optimised placement the
# system lacks (no placements.json) falls back to centroid
SYSTEM_CASES = (
    (1, 0, None, "centroid"),
    (7, 1, (0.25, 0.1, 0.75, 0.35), "centroid"),
    (100, 2**64 - 1, (0.1, 0.2, 0.3, 0.9), "optimized"),
    (1000, 12345678901234567890, None, "large-n"),
    (300, 5, (0.4, 0.4, 0.41, 0.45), "centroid"),
    (250, 42, (0.5, 0.0, 1.0, 0.5), "optimized"),
)

# (n, seed, window or None, placement, density rows) under a density (SAMPLER.md 13.10), after SYSTEM_CASES;
# a density without a window spans its aspect box
SYSTEM_DENSITY_CASES = (
    (400, 3, None, "centroid", ((0.5, 1.0), (2.0, 0.25))),
    (600, 4, (0.2, 0.2, 0.9, 0.7), "optimized", ((1.0, 0.0, 0.5, 3.0), (0.25, 1.0, 1.0, 2.0), (0.0, 0.75, 1.5, 1.0))),
    (300, 9, None, "large-n", ((3 / 255, 3 / 255, 6 / 255, 6 / 255),)),  # a 1 x 4 grid: window (0, 0, 1, 1/4)
    (50, 2**64 - 1, (0.3, 0.3, 0.32, 0.35), "centroid", ((1.0,),)),  # constant, a small window: a higher root
)

# (n, seed, window or None, placement) in progressive order (SAMPLER.md 13.11), after the density cases
SYSTEM_PROGRESSIVE_CASES = (
    (7, 1, (0.25, 0.1, 0.75, 0.35), "centroid"),
    (1000, 12345678901234567890, None, "large-n"),
    (250, 42, (0.5, 0.0, 1.0, 0.5), "optimized"),
)

SYSTEM_CONVENTIONS = {
    "normative": "tables/SAMPLER.md section 13 defines the system sampler; these are its outputs for the"
                 " tables (and placements) whose sha256 each system records",
    "unit_roots": "per field n: cos and sin, the doubles nearest cos(2 pi k/n) and sin(2 pi k/n), k = 0..n-1",
    "doubles": "per system, what SAMPLER.md 13.3 computes: per prototile its corners, orient, area and per"
               " child slot lin [m00, m01, m10, m11], off, inv_lin, inv_off; per configuration frequency,"
               " start (cumulative frequency x area) and parent_cumulative; mean_area",
    "cases": "window null is the unit square; points in output order; root: the first root drawn (start_cfg,"
             " direction [co, si], point [ux, uy], start_map and root_map [a, b, c, d, e, f], slots in order of"
             " drawing, height, root_cfg); words: the stream words the whole case used",
    "density_cases": "after the uniform cases, cases with density (the rows of a pixel grid, row 0 on top,"
                     " SAMPLER.md 13.10): window the density's, the root also has root_rank; area_factor and"
                     " rank_prev, rank_total (per configuration and slot) are the doubles 13.10 computes",
    "progressive_cases": "after the density cases, cases with order progressive (SAMPLER.md 13.11): the points"
                         " of the same case in path order, reordered; rank_digits per placement used:"
                         " digit[c][k] of 13.11",
}


def _system_doubles(D) -> dict:
    flat = lambda m: [m[0][0], m[0][1], m[1][0], m[1][1]]
    return {
        "prototiles": [{"corners": [list(p) for p in D.polygon[q]], "orient": D.orient[q], "area": D.area[q],
                        "lin": [flat(m) for m in D.lin[q]], "off": [list(o) for o in D.off[q]],
                        "inv_lin": [flat(m) for m in D.inv_lin[q]], "inv_off": [list(t) for t in D.inv_off[q]]}
                       for q in range(len(D.polygon))],
        "frequency": D.frequency, "start": D.start, "parent_cumulative": [cum for _, _, cum in D.parents],
        "mean_area": D.mean_area,
    }


def build_system_samples(table_dir="tables") -> dict:
    """The system vectors for every system table in ``table_dir``'s subdirectories, by name."""
    directory = Path(table_dir)
    systems, fields = [], set()
    for sub in sorted(p for p in directory.iterdir() if (p / "configurations.json").is_file()):
        s = system_sampler(str(sub))
        fields.add(int(_field_of(sub)))
        has = (sub / "placements.json").is_file()
        used = [p for p in SYSTEM_PLACEMENTS if has or p == "centroid"]
        cases = []
        for n, seed, window, placement in SYSTEM_CASES:
            placement = placement if placement in used else "centroid"
            stream, root = SplitMix64(seed), {}
            points = sample_system(str(sub), n, seed=stream, window=window, placement=placement, root_trace=root)
            cases.append({"n": n, "seed": str(seed), "window": list(window or (0.0, 0.0, 1.0, 1.0)),
                          "placement": placement, "root": root, "words": stream.count, "count": len(points),
                          "points": points.tolist()})
        for n, seed, window, placement, rows in SYSTEM_DENSITY_CASES:
            placement = placement if placement in used else "centroid"
            stream, root = SplitMix64(seed), {}
            grid = np.array(rows, dtype=float)
            points = sample_system(str(sub), n, seed=stream, window=window, placement=placement, root_trace=root,
                                   density=grid)
            box = _density.as_density(grid, window=window).box
            cases.append({"n": n, "seed": str(seed), "window": list(box), "placement": placement,
                          "density": [list(r) for r in rows], "root": root, "words": stream.count,
                          "count": len(points), "points": points.tolist()})
        for n, seed, window, placement in SYSTEM_PROGRESSIVE_CASES:
            placement = placement if placement in used else "centroid"
            stream, root = SplitMix64(seed), {}
            points = sample_system(str(sub), n, seed=stream, window=window, placement=placement, root_trace=root,
                                   order="progressive")
            cases.append({"n": n, "seed": str(seed), "window": list(window or (0.0, 0.0, 1.0, 1.0)),
                          "placement": placement, "order": "progressive", "root": root, "words": stream.count,
                          "count": len(points), "points": points.tolist()})
        systems.append({
            "name": sub.name, "system": s.name,
            "table": {"file": f"{sub.name}/configurations.json", "sha256": _sha256(sub / "configurations.json")},
            "placements": {"file": f"{sub.name}/placements.json", "sha256": _sha256(sub / "placements.json")}
            if has else None,
            "doubles": _system_doubles(s.doubles),
            "density_doubles": {"area_factor": s.doubles.area_factor,
                                "rank_prev": [row[:len(r)] for row, r in zip(s.doubles.rank_prev.tolist(), _rows(sub))],
                                "rank_total": [row[:len(r)] for row, r in zip(s.doubles.rank_total.tolist(), _rows(sub))]},
            "placements_used": {p: system_offsets(s, p).tolist() for p in used},
            "rank_digits": {p: system_child_order(s.doubles, system_offsets(s, p)) for p in used},
            "cases": cases})
    return {
        "schema": SYSTEM_SAMPLES_SCHEMA,
        "conventions": dict(sorted(SYSTEM_CONVENTIONS.items())),
        "unit_roots": {str(n): {"cos": list(unit_roots(n)[0]), "sin": list(unit_roots(n)[1])} for n in sorted(fields)},
        "systems": systems,
    }


def _rows(sub: Path) -> list:
    """Each configuration's children ids, from the table file."""
    return [r["children"] for r in json.loads((sub / "configurations.json").read_text(encoding="utf-8"))["configurations"]]


def _field_of(sub: Path) -> int:
    return json.loads((sub / "configurations.json").read_text(encoding="utf-8"))["system"]["field"]


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _stream_section() -> list:
    out = []
    for seed in STREAM_SEEDS:
        s = SplitMix64(seed)
        words = [f"{s.word():016x}" for _ in range(STREAM_WORDS)]
        s = SplitMix64(seed)
        uniforms = [s.uniform() for _ in range(4)]
        below = {str(m): str(SplitMix64(seed).below(m)) for m in BELOW}
        out.append({"seed": str(seed), "words": words, "uniforms": uniforms, "below": below})
    return out


def build_samples(table_dir="tables", cases=CASES) -> dict:
    """The document for the table and placements in ``table_dir``."""
    directory = Path(table_dir)
    tiling = load_tiling(directory / SYSTEM_TABLE)
    layouts, placements = {}, {}
    for name in PLACEMENTS:
        offsets = placement_offsets(tiling, name, path=directory / "placements.json")
        layouts[name] = _layout(tiling, offsets)
        placements[name] = {"offsets": offsets.tolist(), "rank_digits": layouts[name].digits.tolist()}
    out = []
    for n, seed, window, placement, rows in cases:
        stream = SplitMix64(seed)
        root = {}
        dens = None if rows is None else _density.as_density(np.array(rows, dtype=float), window=window)
        window = dens.box if dens is not None else window or (0.0, 0.0, 1.0, 1.0)
        points = _draw(layouts[placement], dens, n, window, stream, root)
        out.append({"n": n, "seed": str(seed), "window": list(window),
                    "placement": placement, "density": None if rows is None else [list(r) for r in rows],
                    "root": root, "words": stream.count, "count": len(points), "points": points.tolist()})
    return {
        "schema": SAMPLES_SCHEMA,
        "table": {"file": SYSTEM_TABLE, "sha256": _sha256(directory / SYSTEM_TABLE)},
        "placements": {"file": "placements.json", "sha256": _sha256(directory / "placements.json")},
        "conventions": dict(sorted(CONVENTIONS.items())),
        "stream": _stream_section(),
        "below": [str(m) for m in BELOW],
        "placements_used": placements,
        "cases": out,
    }


def samples_json(doc: dict) -> str:
    """Canonical text: JSON with ``indent=1`` except that each point and short array is one line."""
    text = json.dumps(doc, indent=1, ensure_ascii=False)
    # one line per innermost array of numbers: readable, and a third of the size
    return re.sub(r"\[\n\s+(-?[0-9][^\[\]{}]*?)\n\s+\]", lambda m: "[" + " ".join(m.group(1).split()) + "]", text) + "\n"


def write_samples(table_dir="tables") -> dict:
    """What ``pinsym sample-vectors`` does: write ``samples.json`` beside the table and rewrite
    SHA256SUMS to cover it, as one unit (the directory is replaced whole)."""
    from ..tables.directory import update_table_dir

    start = time.perf_counter()
    doc = build_samples(table_dir)
    systems = build_system_samples(table_dir)
    path = Path(table_dir) / SAMPLES_NAME
    update_table_dir(table_dir, {SAMPLES_NAME: samples_json(doc).encode("utf-8"),
                                 SYSTEM_SAMPLES_NAME: samples_json(systems).encode("utf-8")})
    cases = [c for d in systems["systems"] for c in d["cases"]] + doc["cases"]
    return {"path": path, "system_path": Path(table_dir) / SYSTEM_SAMPLES_NAME, "cases": len(cases),
            "points": sum(c["count"] for c in cases), "seconds": time.perf_counter() - start}


def check_samples(table_dir="tables") -> str:
    """What ``pinsym sample-vectors --check`` does: regenerate in memory; the file must be identical.
    Returns a one-line summary; raises ``ValueError`` naming the first difference."""
    cases = []
    for name, build in ((SAMPLES_NAME, build_samples), (SYSTEM_SAMPLES_NAME, build_system_samples)):
        path = Path(table_dir) / name
        if not path.is_file():
            raise ValueError(f"no {name} in {table_dir}; run `pinsym sample-vectors`")
        fresh = samples_json(build(table_dir))
        data = path.read_text(encoding="utf-8")
        if data != fresh:
            line = next((i for i, (a, b) in enumerate(zip(data.splitlines(), fresh.splitlines()), 1) if a != b),
                        min(data.count("\n"), fresh.count("\n")) + 1)
            raise ValueError(f"{path} differs from the sampler's output (first difference on line {line});"
                             f" run `pinsym sample-vectors`")
        doc = json.loads(data)
        cases += doc.get("cases", []) + [c for d in doc.get("systems", []) for c in d["cases"]]
    return (f"{Path(table_dir) / SAMPLES_NAME} and {SYSTEM_SAMPLES_NAME}: OK: {len(cases)} cases,"
            f" {sum(c['count'] for c in cases)} points, regenerated byte-identically")
