"""The paper's comparison at scale, side by side in one run: single-sample spectra, integration
error and table sizes for every pinwheel placement, Penrose P3 and the chair (when the general
engine, ``pinsym.sampling.systems``, is present), jittered, scrambled Sobol and uniform random.

    python benchmarks/spectra_at_scale.py [--ns 4096 65536 262144 1000000] [--seeds 8 8 4 4]
        [--reps 64 32 16 16] [--only NAME ...]

Per sampler and N: the seed-averaged low band (mean radial profile over 1 <= r < sqrt(N)/2) and
radial peak (annuli of width 1), the largest single-sample P(k) / N over 0.5 <= |k|/sqrt(N) <= 2.2
(range over seeds), frequencies with P > 50 (k and -k once; mean over seeds), the share of power
in the top 0.1 % of frequencies, anisotropy (dB; white noise -10 log10(seeds)), and the MSE of
the Gaussian and the disc over ``reps`` realisations (the spectrum's seeds first). Writes
docs/img/spectra_at_scale.png (single-sample periodograms side by side) and
docs/img/spikes_vs_n.png (largest single-sample P / N against N).
"""

import argparse
import functools
import importlib.util
import math
import os
import sys
import time

import numpy as np

from pinsym.analysis import spectrum as sp
from pinsym.analysis.bench import machine
from pinsym.analysis.integration import integrands, make_sampler
from pinsym.analysis.plots import _plt, _save, single_sample_figure
from pinsym.sampling.offsets import PLACEMENTS
from pinsym.tables.shipped import shipped_file

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SYSTEMS = ("penrose-p3", "chair")
HAS_SYSTEMS = importlib.util.find_spec("pinsym.sampling.systems") is not None


def samplers() -> dict:
    """name -> f(n, seed) for every sampler of the comparison."""
    out = {}
    for placement in PLACEMENTS:
        draw = make_sampler(f"pinwheel-{placement}")
        out[f"pinwheel {placement}"] = lambda n, s, draw=draw: draw(n, np.random.default_rng([7, s]))
    if HAS_SYSTEMS:
        from pinsym.sampling.systems import sample_system

        for name in SYSTEMS:
            out[name] = lambda n, s, name=name: sample_system(name, n, seed=[7, s])
    for name in ("jittered", "sobol", "random"):
        draw = make_sampler(name)
        out[name] = lambda n, s, draw=draw: draw(n, np.random.default_rng([7, s]))
    return out


@functools.lru_cache(maxsize=None)
def table_size(name: str):
    """(entries, bytes) of the table a sampler reads: configurations plus, for the pinwheel, the
    placements file; None for the tables-free samplers."""
    if name.startswith("pinwheel"):
        files = [shipped_file("pinwheel/configurations.json"), shipped_file("placements.json")]
    elif name in SYSTEMS:
        files = [shipped_file(f"{name}/configurations.json")]
    else:
        return None
    import json

    with open(files[0], encoding="utf-8") as fh:
        doc = json.load(fh)
    entries = len(doc["configurations"])
    return entries, sum(os.path.getsize(f) for f in files)


def run(names, draws, ns, seeds, reps):
    funcs = integrands()
    rows, images = [], {}
    for n, s_count, r_count in zip(ns, seeds, reps):
        for name in names:
            start = time.perf_counter()
            acc = sp.SpectrumMeasures(n)
            errors = {k: [] for k in ("gaussian", "disc")}
            for s in range(max(s_count, r_count)):
                pts = draws[name](n, s)
                if s < s_count:
                    acc.add(pts)
                for k in errors:
                    errors[k].append(float(funcs[k].function(pts).mean() - funcs[k].exact))
            res = acc.result()
            res["mse"] = {k: float(np.mean(np.square(v))) for k, v in errors.items()}
            res["seconds"] = time.perf_counter() - start
            res["name"] = name
            images[(name, n)] = (res["image"], res["kmax"], res["image_pool"], res["max_over_n"][0])
            rows.append(res)
            print(line(res), flush=True)
    return rows, images


HEADER = ("| sampler | N | seeds | low band | radial peak (r / sqrt N) | largest single-sample P/N | "
          "P > 50 | top 0.1 % share | anisotropy dB | Gaussian MSE | disc MSE | table entries, bytes | s |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|")


def line(res) -> str:
    lo, hi = res["max_over_n_range"]
    size = table_size(res["name"])
    size = "-" if size is None else f"{size[0]}, {size[1]:,}"
    return (f"| {res['name']} | {res['n']:,} | {res['seeds']} | {res['low_band']:.3f} | {res['peak']:.2f} "
            f"({res['peak_radius'] / math.sqrt(res['n']):.2f}) | {lo:.4f}-{hi:.4f} | {res['spikes_mean']:,.0f} | "
            f"{res['top_share_mean']:.3f} | {res['anisotropy_db']:.1f} | {res['mse']['gaussian']:.2e} | "
            f"{res['mse']['disc']:.2e} | {size} | {res['seconds']:.0f} |")


def spikes_plot(rows, path):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for name in dict.fromkeys(r["name"] for r in rows):
        mine = [r for r in rows if r["name"] == name]
        ns = [r["n"] for r in mine]
        ax.loglog(ns, [np.mean(r["max_over_n"]) for r in mine], marker="o", ms=4, label=name)
    ax.axhline(0.005, color="0.4", ls=":", lw=0.9, label="target 0.005 N")
    ax.set_xlabel("N")
    ax.set_ylabel("largest single-sample P(k) / N (seed mean)")
    ax.set_title("0.5 <= |k|/sqrt(N) <= 2.2", fontsize=9)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    _save(fig, path)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--ns", type=int, nargs="+", default=[4096, 65536, 262144, 1000000])
    ap.add_argument("--seeds", type=int, nargs="+", default=[8, 8, 4, 4], help="spectrum seeds per N")
    ap.add_argument("--reps", type=int, nargs="+", default=[64, 32, 16, 16], help="integration realisations per N")
    ap.add_argument("--only", nargs="+", help="only these samplers")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "img"))
    a = ap.parse_args()
    if not len(a.ns) == len(a.seeds) == len(a.reps):
        sys.exit("--ns, --seeds and --reps need one value per N")
    draws = samplers()
    names = [n for n in draws if not a.only or n in a.only]
    print(f"machine: {machine()}; general engine {'present' if HAS_SYSTEMS else 'absent (no Penrose / chair rows)'}")
    print(f"peak spectrum memory at N = {max(a.ns):,}: {sp.memory_estimate(max(a.ns)) / 2**20:.0f} MiB (estimate)")
    print(HEADER, flush=True)
    t0 = time.perf_counter()
    rows, images = run(names, draws, a.ns, a.seeds, a.reps)
    single_sample_figure(images, os.path.join(a.out, "spectra_at_scale.png"), dpi=55)
    spikes_plot(rows, os.path.join(a.out, "spikes_vs_n.png"))
    print(f"wrote {a.out}/spectra_at_scale.png, {a.out}/spikes_vs_n.png in {time.perf_counter() - t0:.0f} s")
