"""The Gaussian-integration figures quoted in the README and docs/sampling.md, rerunnable.

    python benchmarks/gaussian_error.py [--seeds 128] [--seed-start 0] [--generator] [--ns 1024 4096 16384]
        [--border-seeds 24]

1. The optimised, large-n and centroid placements: MSE of the centred Gaussian (sigma 0.15) over
   the same seeds (``--seed-start`` on; integer seeds, or with ``--generator`` numpy Generators
   ``default_rng([7, seed])``, the integration studies' kind) at N = 1024, 4096, 16384 (``--ns``), with uniform random's exact MSE Var(g)/N for the ratio,
   and large-n / optimised MSE with a 90 % bootstrap interval over the seeds (paired: the same seed
   gives both placements the same rigid motion and patch).
2. The border term: the spread of the centroid placement's estimate at N = 4096, 16384, 65536 for
   sigma 0.15 and for sigma 0.08 (whose values at the square's edges are a million times smaller).
"""

import argparse
import math

import numpy as np

from pinsym.analysis.integration import gaussian_integral
from pinsym.sampling.sampler import sample


def estimates(n, placement, seeds, sigma, start=0, generator=False):
    exact = gaussian_integral(sigma)
    out = []
    for seed in range(start, start + seeds):
        p = sample(n, placement=placement, seed=np.random.default_rng([7, seed]) if generator else seed)
        out.append(np.exp(-((p - 0.5) ** 2).sum(axis=1) / (2 * sigma * sigma)).mean() - exact)
    return np.array(out)


def random_mse(n, sigma):
    """Uniform random's exact MSE: Var(g) / n, with E[g^2] the integral of g(x)^2 = g at sigma/sqrt2."""
    return (gaussian_integral(sigma / math.sqrt(2)) - gaussian_integral(sigma) ** 2) / n


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=128)
    parser.add_argument("--seed-start", type=int, default=0)
    parser.add_argument("--generator", action="store_true", help="numpy Generators default_rng([7, seed])")
    parser.add_argument("--ns", type=int, nargs="+", default=[1024, 4096, 16384])
    parser.add_argument("--border-seeds", type=int, default=24, help="0 skips the border table")
    args = parser.parse_args()
    print(f"| N | optimised (x below random) | large-n | centroid | optimised / centroid MSE | "
          f"large-n / optimised MSE (90 % interval) |  ({args.seeds} seeds from {args.seed_start}"
          f"{', numpy Generators' if args.generator else ''})")
    print("|---|---|---|---|---|---|")
    rng = np.random.default_rng(0)
    for n in args.ns:
        sq = {p: estimates(n, p, args.seeds, 0.15, args.seed_start, args.generator) ** 2
              for p in ("optimized", "large-n", "centroid")}
        mse = {p: float(v.mean()) for p, v in sq.items()}
        boot = rng.integers(0, args.seeds, (2000, args.seeds))
        ratios = sq["large-n"][boot].mean(1) / sq["optimized"][boot].mean(1)
        lo, hi = np.quantile(ratios, [0.05, 0.95])
        r = random_mse(n, 0.15)
        print(f"| {n} | {r / mse['optimized']:.3g} | {r / mse['large-n']:.3g} | {r / mse['centroid']:.3g} | "
              f"{mse['optimized'] / mse['centroid']:.2f} | {mse['large-n'] / mse['optimized']:.2f} ({lo:.2f}-{hi:.2f}) |")
    if not args.border_seeds:
        return
    print(f"\nspread (std) of the centroid placement's estimate, {args.border_seeds} seeds")
    print("| sigma | N = 4096 | N = 16384 | N = 65536 |\n|---|---|---|---|")
    for sigma in (0.15, 0.08):
        spreads = [estimates(n, "centroid", args.border_seeds, sigma).std() for n in (4096, 16384, 65536)]
        print(f"| {sigma} | " + " | ".join(f"{s:.2g}" for s in spreads) + " |")


if __name__ == "__main__":
    main()
