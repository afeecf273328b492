"""Issue 14's placement research: what makes the pinwheel's single-sample spikes, and how far
per-configuration offsets can lower them while keeping one point per tile, the 108-entry table and
the first-moment kernel (so the Gaussian error stays second order).

    python benchmarks/spike_placement.py mechanism            # spikes by orientation class; random offsets
    python benchmarks/spike_placement.py optimise [--iterations 150] [--set KEY=VALUE ...] [--out spike.npy]
    python benchmarks/spike_placement.py evaluate optimized|large-n|centroid|FILE.npy [--quick]

``optimise`` is the large-n stage of ``pinsym placements`` (``LARGE_N_DEFAULTS``, any of them changed
with ``--set``, e.g. ``--set second=300 mirror=0 spike_patches=3``): from the optimised placement, its
loss (low band and radial excess at N = 4096, second-moment spread) plus a spike loss at large N
(``pinsym.sampling.placements._SpikeLoss``: over fixed patches of 65,536 tiles,
``sum_k max(0, P(k) - tau N)^2 / (tau N)^2`` over 0.5 <= |k|/sqrt(N) <= 2.2, with its exact gradient
through the points by two type-2 non-uniform FFTs). Every step stays in the kernel of the
first-moment map and inside the tiles. ``evaluate`` measures a placement on seeds it was not trained
on: low band, radial peak and Gaussian MSE at 4096 (16 / 512 seeds), the largest single-sample P/N at
65,536 (8 seeds), 262,144 (4) and 10^6 (2).
"""

import argparse
import math
import sys
import time

import numpy as np

from pinsym.analysis import spectrum as sp
from pinsym.analysis.integration import gaussian_integral
from pinsym.analysis.plots import gaussian_variance
from pinsym.sampling import placements as pl
from pinsym.sampling.offsets import placement_offsets
from pinsym.sampling.sampler import load_tiling, patch, sample



def optimise(t, start, iterations, **overrides):
    """The large-n stage of ``pinsym placements`` (``refine_with`` and ``LARGE_N_DEFAULTS``) from
    ``start``, with ``overrides``; prints every step."""
    history = []
    o = pl.refine_with(t, {**pl.LARGE_N_DEFAULTS, **overrides, "iterations": iterations}, start=start,
                       history=history)
    for it, (loss, low, peak, top) in enumerate(history):
        print(f"step {it:3d}: loss {loss:.4f}, N = 4096 low band {low:.3f}, peak {peak:.2f}; "
              f"largest P/N over the spike patches {top:.4f}")
    return o


def evaluate(o, quick=False):
    m = sp.SpectrumMeasures(4096)
    for s in range(16):
        m.add(sample(4096, placement=o, seed=100 + s))
    r = m.result()
    print(f"N = 4,096: low band {r['low_band']:.3f}, radial peak {r['peak']:.2f}, largest P/N (mean of 16) "
          f"{np.mean(r['max_over_n']):.4f}", flush=True)
    gi = gaussian_integral()
    err = [np.exp(-((p - 0.5) ** 2).sum(1) / (2 * 0.15**2)).mean() - gi
           for p in (sample(4096, placement=o, seed=s) for s in range(512))]
    print(f"N = 4,096: Gaussian MSE {np.mean(np.square(err)):.3e} "
          f"({gaussian_variance() / 4096 / np.mean(np.square(err)):.3g}x below random; 512 seeds)", flush=True)
    for n, seeds in ((65536, 8), (262144, 4), (1000000, 2))[: 2 if quick else 3]:
        m = sp.SpectrumMeasures(n)
        for s in range(seeds):
            m.add(sample(n, placement=o, seed=300 + s))
        r = m.result()
        print(f"N = {n:,}: largest single-sample P/N {np.round(r['max_over_n'], 4)}, P > 50: {r['spikes']}, "
              f"radial peak {r['peak']:.2f}", flush=True)


def mechanism(t, n=65536):
    """The spikes' make-up (the top frequencies, by orientation class of the tiles) and what random
    per-configuration offsets do to them."""
    A, B, C = t.prototile
    tiles = [patch(t, n, seed=5 + i) for i in range(2)]

    def points(o, tl):
        lin, off, cfg = tl
        x = np.einsum("nab,nb->na", lin, o[cfg]) + off
        return x[((x >= 0) & (x < 1)).all(1)]

    def largest(o):
        out = []
        for tl in tiles:
            m = sp.SpectrumMeasures(n)
            m.add(points(o, tl))
            out.append(m.result()["max_over_n"][0])
        return np.round(out, 4)

    lin, off, cfg = tiles[0]
    o = placement_offsets(t, "optimized")
    x = np.einsum("nab,nb->na", lin, o[cfg]) + off
    inside = ((x >= 0) & (x < 1)).all(1)
    lin, x = lin[inside], x[inside]
    m = len(x)
    angle = np.mod(np.degrees(np.arctan2(lin[:, 1, 0], lin[:, 0, 0])), 90)
    key = np.round(angle, 3) * np.sign(np.linalg.det(lin))
    classes, inverse = np.unique(key, return_inverse=True)
    share = np.bincount(inverse) / m
    print(f"patch of {m:,} tiles: {len(classes)} orientation classes (mod 90 degrees, with chirality); "
          f"largest shares {np.round(np.sort(share)[::-1][:6], 3)}")
    K = sp.box_radius(m)
    P = sp.periodogram(x, K)
    k = np.arange(-K, K + 1)
    KX, KY = np.meshgrid(k, k)
    R = np.hypot(KX, KY)
    band = (R >= 0.5 * math.sqrt(m)) & (R <= 2.2 * math.sqrt(m)) & ((KY > 0) | ((KY == 0) & (KX > 0)))
    for j in np.argsort(np.where(band, P, 0).ravel())[::-1][:4]:
        kv = np.array([int(KX.flat[j]), int(KY.flat[j])])
        phase = np.exp(-2j * np.pi * (x @ kv))
        total = phase.sum()
        along = np.bincount(inverse, np.real(phase * np.conj(total) / abs(total))) / m
        best = np.argsort(-along)[:3]
        print(f"  k = {tuple(int(v) for v in kv)}, |k|/sqrt(N) = {np.hypot(*kv) / math.sqrt(m):.3f}, P/N = {P.flat[j] / m:.4f}: "
              + ", ".join(f"class {classes[q]:+.2f} deg holds {share[q]:.3f} of the points and gives "
                          f"{along[q]:.3f} of |A|/N = {abs(total) / m:.3f}" for q in best))
    for name in ("optimized", "centroid"):
        print(f"{name}: largest P/N on the two patches {largest(placement_offsets(t, name))}")
    rng = np.random.default_rng(0)
    for trial in range(4):
        w = rng.dirichlet([1, 1, 1], t.count)
        w[1::2] = w[0::2]
        print(f"random offsets (mirror pairs shared) #{trial}: largest P/N {largest(w @ np.array([A, B, C]))}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=("mechanism", "optimise", "evaluate"))
    ap.add_argument("placement", nargs="?", default="optimized")
    ap.add_argument("--iterations", type=int, default=pl.LARGE_N_DEFAULTS["iterations"])
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE", help="optimise: change a LARGE_N_DEFAULTS entry")
    ap.add_argument("--out", default="spike.npy")
    ap.add_argument("--quick", action="store_true", help="evaluate: skip N = 10^6")
    a = ap.parse_args()
    t = load_tiling()
    start = time.perf_counter()
    if a.what == "mechanism":
        mechanism(t)
    elif a.what == "optimise":
        overrides = {}
        for item in a.set:
            key, _, value = item.partition("=")
            if key not in pl.LARGE_N_DEFAULTS:
                sys.exit(f"--set {key}: not a LARGE_N_DEFAULTS key ({', '.join(pl.LARGE_N_DEFAULTS)})")
            kind = type(pl.LARGE_N_DEFAULTS[key])
            overrides[key] = bool(int(value)) if kind is bool else kind(value)
        o = optimise(t, placement_offsets(t, "optimized"), a.iterations, **overrides)
        np.save(a.out, o)
        print(f"wrote {a.out}")
    else:
        o = np.load(a.placement) if a.placement.endswith(".npy") else placement_offsets(t, a.placement)
        evaluate(o, a.quick)
    print(f"{time.perf_counter() - start:.0f} s", file=sys.stderr)
