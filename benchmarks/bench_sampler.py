"""Sampler speed, measured side by side in one run: pinsym uniform and adaptive (512 x 512 image)
against scipy's scrambled Sobol and numpy's uniform random, 10**6 points, best of 5.

    python benchmarks/bench_sampler.py [--n 1000000]
"""

import argparse
import platform
import time

import numpy as np
from scipy.stats import qmc

from pinsym.sampler import PLACEMENTS, sample


def best(fn, repeats=5):
    fn()
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=10**6)
    n = ap.parse_args().n
    yy, xx = np.mgrid[0:512, 0:512] / 511.0
    image = 0.2 + 0.8 * np.exp(-((xx - 0.4) ** 2 + (yy - 0.6) ** 2) / 0.05) * (1 + np.sin(20 * xx) ** 2) / 2
    print(f"machine: {platform.processor() or platform.machine()}, python {platform.python_version()}, "
          f"numpy {np.__version__}; n = {n}, best of 5")
    t_np, _ = best(lambda: np.random.default_rng(1).random((n, 2)))
    t_sobol, _ = best(lambda: qmc.Sobol(2, seed=1).random(n))
    print(f"{'numpy uniform':>28}: {n / t_np / 1e6:8.1f} M points/s")
    print(f"{'scipy Sobol (scrambled)':>28}: {n / t_sobol / 1e6:8.1f} M points/s")
    for placement in PLACEMENTS:
        t_u, pts = best(lambda: sample(n, seed=2, placement=placement))
        t_a, apts = best(lambda: sample(n, seed=2, placement=placement, density=image))
        print(f"{'pinsym ' + placement:>28}: {n / t_u / 1e6:8.1f} M points/s uniform "
              f"(x{t_np / t_u:.2f} numpy, x{t_sobol / t_u:.2f} Sobol); adaptive {len(apts)} pts "
              f"{len(apts) / t_a / 1e6:.1f} M/s, {t_a / t_u:.2f}x uniform time")


if __name__ == "__main__":
    main()
