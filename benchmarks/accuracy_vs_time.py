"""What accuracy costs in time: every number backend on the same patches, checked against exact.

    python benchmarks/accuracy_vs_time.py [--budget 60] [--tolerances 1e-6 1e-9 1e-12]
        [--offsets 1e6 1e9 1e15] [--plot docs/img/accuracy_vs_time.png] [--markdown FILE]

One run: depth-n patches of P from n = 3, through the sympy QQ<sqrt5> reference, the exact integer
backend and float64 at each tolerance, each until its budget (seconds) is spent; then float64 on P
translated by (t, t) for each offset. Prints the Markdown table (ratios to the exact backend at
the same depth), writes the plot. The same as ``pinsym bench`` (``pinsym.bench.bench_command``).
"""

import argparse

from pinsym.bench import DEFAULT_OFFSETS, DEFAULT_TOLERANCES, bench_command


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--budget", type=float, default=60.0, help="seconds per backend (default 60)")
    parser.add_argument("--tolerances", type=float, nargs="+", default=list(DEFAULT_TOLERANCES))
    parser.add_argument("--offsets", type=float, nargs="*", default=[float(t) for t in DEFAULT_OFFSETS],
                        help="translations for the far-from-origin experiment (none: skip it)")
    parser.add_argument("--backends", nargs="+", default=["exact", "sympy", "float64"],
                        choices=["exact", "sympy", "float64"])
    parser.add_argument("--max-depth", type=int, default=12)
    parser.add_argument("--far-depth", type=int, default=7, help="deepest far-from-origin patch (default 7)")
    parser.add_argument("--plot", default="docs/img/accuracy_vs_time.png", help="PNG path ('' for none)")
    parser.add_argument("--markdown", default=None, help="also write the table to this file")
    args = parser.parse_args(argv)
    bench_command(budget=args.budget, tolerances=tuple(args.tolerances), offsets=tuple(int(t) for t in args.offsets),
                  backends=tuple(args.backends), max_depth=args.max_depth, far_depth=args.far_depth,
                  plot_path=args.plot or None, markdown_path=args.markdown)


if __name__ == "__main__":
    main()
