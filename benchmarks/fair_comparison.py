"""The paper's claim measured fairly: every tiling system with its best placement and with its
centroid, at the same N and seeds, side by side in one run.

    python benchmarks/fair_comparison.py [--ns 4096 65536] [--seeds 8 8] [--reps 32 16] [--only NAME ...]

Per sampler and N: the largest single-sample periodogram P(k)/N over 0.5 <= |k|/sqrt(N) <= 2.2
(seed mean, and the range over seeds; ``pinsym.analysis.spectrum.SpectrumMeasures``, as
benchmarks/spectra_at_scale.py measures it), the seed-averaged low band (mean radial profile over
1 <= r < sqrt(N)/2), the Lagae-Dutre anisotropy in dB averaged over 1 <= r <= 2.2 sqrt(N) (white
noise: -10 log10(seeds), -9.03 dB for 8), the RMSE on Genz's four smooth families (``pinsym.analysis.integration.genz``:
one random member per realisation, the same members for every sampler) over ``reps`` realisations
(the spectrum's seeds first), as the geometric mean over the families of its ratio to scrambled
Sobol's at the same N and realisations (below 1: better than Sobol); the same ratio for the
Gaussian bump of ``integrands()`` (sigma 0.15, centred: it vanishes at the border, where the exact-n
rule and the square's edge act, as the Genz members do not); and the table a sampler reads: its
configurations, and the bytes of NAME/configurations.json plus placements.json. Seeds are 0, 1, ...
for every sampler: the pinwheel's through ``pinsym.sample``, the other systems' through
``pinsym.sampling.systems.sample_system``.
"""

import argparse
import json
import math
import os
import time

import numpy as np

from pinsym.analysis import spectrum as sp
from pinsym.analysis.bench import machine
from pinsym.analysis.integration import SMOOTH_FAMILIES, genz, integrands, make_sampler
from pinsym.sampling.sampler import sample
from pinsym.sampling.systems import sample_system
from pinsym.tables.shipped import shipped_file

SYSTEMS = ("penrose-p3", "penrose-p2", "chair", "ammann-beenker", "pinwheel-1-3")


def samplers() -> dict:
    """name -> (f(n, seed), table files) for every sampler of the comparison."""
    pin = [shipped_file("pinwheel/configurations.json"), shipped_file("placements.json")]
    out = {f"pinwheel {p}": (lambda n, s, p=p: sample(n, placement=p, seed=s), pin if p != "centroid" else pin[:1])
           for p in ("large-n", "optimized", "centroid")}
    for name in SYSTEMS:
        files = [shipped_file(f"{name}/configurations.json"), shipped_file(f"{name}/placements.json")]
        shipped = {}
        if os.path.exists(files[1]):  # a system not optimised yet samples at its centroids only
            with open(files[1], encoding="utf-8") as fh:
                shipped = json.load(fh)["placements"]
        for p in [p for p in ("large-n", "optimized") if p in shipped] + ["centroid"]:
            out[f"{name} {p}"] = (lambda n, s, name=name, p=p: sample_system(name, n, seed=s, placement=p),
                                  files if p != "centroid" else files[:1])
    for name in ("jittered", "sobol", "random"):
        draw = make_sampler(name)
        out[name] = (lambda n, s, draw=draw: draw(n, np.random.default_rng([7, s])), [])
    return out


def table_size(files):
    """(configurations, bytes) of the tables read; None for a sampler without tables."""
    if not files:
        return None
    with open(files[0], encoding="utf-8") as fh:
        entries = len(json.load(fh)["configurations"])
    return entries, sum(os.path.getsize(f) for f in files)


def measure(draw, n, seeds, reps) -> dict:
    acc = sp.SpectrumMeasures(n)
    errors = {f: [] for f in SMOOTH_FAMILIES}
    bump = integrands()["gaussian"]
    errors["bump"] = []
    start = time.perf_counter()
    for s in range(max(seeds, reps)):
        pts = draw(n, s)
        assert pts.shape == (n, 2)
        if s < seeds:
            acc.add(pts)
        if s < reps:
            for f in SMOOTH_FAMILIES:
                g = genz(f, np.random.default_rng([99, s, SMOOTH_FAMILIES.index(f)]))
                errors[f].append(g.function(pts).mean() - g.exact)
            errors["bump"].append(bump.function(pts).mean() - bump.exact)
    res = acc.result()
    return {"spike": float(np.mean(res["max_over_n"])), "spike_range": res["max_over_n_range"],
            "low_band": res["low_band"], "anisotropy": res["anisotropy_db"], "rmse": {f: math.sqrt(float(np.mean(np.square(v)))) for f, v in errors.items()},
            "seconds": time.perf_counter() - start}


def against(res, reference) -> float:
    """The geometric mean over Genz's smooth families of RMSE / the reference sampler's RMSE."""
    return math.exp(np.mean([math.log(res["rmse"][f] / reference["rmse"][f]) for f in SMOOTH_FAMILIES]))


HEADER = ("| sampler | N | largest single-sample P/N: mean (range) | low band | anisotropy dB | Genz smooth RMSE (x Sobol) |"
          " bump RMSE (x Sobol) | table entries, bytes | s |\n|---|---|---|---|---|---|---|---|---|")


def line(name, n, res, size, reference) -> str:
    lo, hi = res["spike_range"]
    size = "-" if size is None else f"{size[0]}, {size[1]:,}"
    return (f"| {name} | {n:,} | {res['spike']:.4f} ({lo:.4f}-{hi:.4f}) | {res['low_band']:.3f} | {res['anisotropy']:.2f} | "
            f"{against(res, reference):.2f} | {res['rmse']['bump'] / reference['rmse']['bump']:.2f} | {size} | {res['seconds']:.0f} |")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--ns", type=int, nargs="+", default=[4096, 65536])
    ap.add_argument("--seeds", type=int, nargs="+", default=[8, 8], help="spectrum seeds per N")
    ap.add_argument("--reps", type=int, nargs="+", default=[32, 16], help="integration realisations per N")
    ap.add_argument("--only", nargs="+", help="only these samplers")
    a = ap.parse_args()
    if not len(a.ns) == len(a.seeds) == len(a.reps):
        raise SystemExit("--ns, --seeds and --reps need one value per N")
    draws = samplers()
    names = [n for n in draws if not a.only or n in a.only]
    print(f"machine: {machine()}")
    print(HEADER, flush=True)
    for n, seeds, reps in zip(a.ns, a.seeds, a.reps):
        reference = measure(draws["sobol"][0], n, seeds, reps)
        for name in names:
            draw, files = draws[name]
            res = reference if name == "sobol" else measure(draw, n, seeds, reps)
            print(line(name, n, res, table_size(files), reference), flush=True)
