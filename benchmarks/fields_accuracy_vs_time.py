"""Accuracy against time for the fields of the other tiling systems: Q(z) on int64 vectors, on
Python integers, the sympy reference, and float64, deciding the same orientation tests.

    PYTHONPATH=. python benchmarks/fields_accuracy_vs_time.py [--systems penrose-p3 chair] [--depths 6 8 10]

For each system and depth: every (end ray, next start ray) pair the reader tests at the closed
points of the patch's last level, decided by cross(u, v) == 0 exactly (int64 path, then the same
vectors as Python integers), by sympy (exact radicals, on a sample of 200 pairs, timed per pair),
and by float64 (|cross| <= tol * |u| |v|, for each tol). Prints one Markdown row per (system,
depth, backend): seconds, microseconds per test, and decisions that disagree with exact.
"""

import argparse
import time

import numpy as np

from pinsym.exact.cyclotomic import reference
from pinsym.geometry.marked_points import _incidences
from pinsym.geometry.substitution import build
from pinsym.tilings import load


def pairs(system, level):
    F = system.F
    tiles, which, pos, start, end = _incidences(system, level)
    _, group = np.unique(pos, axis=0, return_inverse=True)
    order = np.lexsort((np.angle(F.to_complex(start.astype(float))), group.ravel()))
    g = group.ravel()[order]
    heads = np.flatnonzero(np.r_[True, g[1:] != g[:-1]])
    nxt = np.arange(len(g)) + 1
    nxt[np.r_[heads[1:], len(g)] - 1] = heads
    return end[order], start[order][nxt]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--systems", nargs="+", default=["penrose-p3", "penrose-p2", "chair"])
    parser.add_argument("--depths", nargs="+", type=int, default=[6, 8, 10])
    parser.add_argument("--tolerances", nargs="+", type=float, default=[1e-6, 1e-9, 1e-12])
    args = parser.parse_args(argv)
    print("| system | depth | tests | backend | seconds | us/test | wrong |")
    print("|---|---|---|---|---|---|---|")
    for name in args.systems:
        system = load(name)
        F = system.F
        for depth in args.depths:
            u, v = pairs(system, build(system, depth).levels[-1])
            n = len(u)
            t = time.perf_counter()
            exact = F.cross_sign(u, v) == 0
            t_int = time.perf_counter() - t
            t = time.perf_counter()
            wide = F.cross_sign(u.astype(object), v.astype(object)) == 0
            t_obj = time.perf_counter() - t
            assert np.array_equal(exact, wide)
            rows = [("exact int64", t_int, 0), ("exact Python int", t_obj, 0)]
            sample = np.random.default_rng(0).choice(n, size=min(200, n), replace=False)
            t = time.perf_counter()
            wrong = 0
            for i in sample:
                a, b = reference(F.n, u[i]), reference(F.n, v[i])
                from sympy import conjugate, expand, im, simplify
                value = simplify(im(expand(conjugate(a) * b)))
                wrong += (value == 0) != bool(exact[i])
            t_ref = (time.perf_counter() - t) / len(sample) * n
            rows.append((f"sympy (sample of {len(sample)}, scaled)", t_ref, wrong))
            fu, fv = F.to_complex(u.astype(float)), F.to_complex(v.astype(float))
            for tol in args.tolerances:
                t = time.perf_counter()
                cross = (np.conj(fu) * fv).imag
                decided = np.abs(cross) <= tol * np.abs(fu) * np.abs(fv)
                rows.append((f"float64 tol {tol:g}", time.perf_counter() - t, int((decided != exact).sum())))
            for label, sec, bad in rows:
                print(f"| {name} | {depth} | {n:,} | {label} | {sec:.4f} | {sec / n * 1e6:.3f} | {bad} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
