"""Check a sampler written from tables/SAMPLER.md against pinsym: the vectors, then random cases.

    python consumers/check_sampler.py [--random K] [--density-random D] [--seed S] [--command "node consumers/js/sample.mjs"]

The command is run as ``COMMAND N SEED [--window X0 Y0 X1 Y1] [--placement NAME]`` and must print
one point per line, ``x y``. It passes a case when it prints as many points as pinsym, in the same
order, every coordinate within 1e-12. First every uniform case of ``tables/samples.json`` (the
points there are pinsym's), then K random cases (n log-uniform up to 10**5, a 64-bit seed, a
window half the time, any placement) against ``pinsym.sample`` itself, drawn from ``--seed`` (printed,
so a failure can be replayed). Then D random density cases (grids of 1 to 12 by 1 to 12 pixels:
8- and 16-bit levels, two levels, constants, near-equal levels, zeros; a window half the time),
which the command line cannot take: written as a samples.json beside copies of the table and
placements and checked by ``node consumers/js/check-samples.mjs`` (the JavaScript sampler's API).
With ``--system-vectors``, also every case of ``tables/system-samples.json`` run as ``COMMAND N SEED
--tiling NAME ... [--order progressive]`` (not the density cases, whose grid the command line cannot
take; ``check-samples.mjs`` replays those); with ``--system-random S``, S random cases of a random shipped system against
``pinsym.sampling.systems.sample_system`` (n log-uniform up to 10**4, a window half the time, any
placement the system ships).
Last line: ``sampler: P passed, F failed``; exit 0 only if F = 0.
"""

import argparse
import json
import math
import os
import random
import shlex
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
TOLERANCE = 1e-12
from pinsym.sampling.offsets import PLACEMENTS  # noqa: E402  (after the checkout is on sys.path)


def arguments(n, seed, window, placement, tiling=None):
    args = [str(n), str(seed)] + ([] if tiling is None else ["--tiling", tiling])
    if window is not None and list(window) != [0.0, 0.0, 1.0, 1.0]:
        args += ["--window", *(repr(float(v)) for v in window)]
    return args + ["--placement", placement]


def run(command, args, timeout):
    result = subprocess.run(shlex.split(command) + args, capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    if result.returncode != 0:
        raise RuntimeError(f"exit {result.returncode}: {result.stderr.strip()[:300]}")
    return [tuple(float(v) for v in line.split()) for line in result.stdout.splitlines() if line.strip()]


def compare(expected, got) -> str:
    """'' when they agree, else what differs first."""
    if len(got) != len(expected):
        return f"{len(got)} points, expected {len(expected)}"
    for i, (p, q) in enumerate(zip(expected, got)):
        if len(q) != 2 or abs(p[0] - q[0]) > TOLERANCE or abs(p[1] - q[1]) > TOLERANCE:
            return f"point {i}: {q}, expected {tuple(p)}"
    return ""


def random_case(rng):
    n = max(1, int(math.exp(rng.uniform(0, math.log(10**5)))))
    window = None
    if rng.random() < 0.5:
        x0, x1 = sorted(rng.uniform(0, 1) for _ in range(2))
        y0, y1 = sorted(rng.uniform(0, 1) for _ in range(2))
        if x1 - x0 > 1e-3 and y1 - y0 > 1e-3:
            window = (round(x0, 6), round(y0, 6), round(x1, 6), round(y1, 6))
    return n, rng.getrandbits(64), window, rng.choice(PLACEMENTS)


def random_system_case(rng, tables):
    """(system, n, seed, window or None, placement) over the shipped systems of ``tables``."""
    names = sorted(p for p in os.listdir(tables) if os.path.isfile(os.path.join(tables, p, "configurations.json")))
    name = rng.choice(names)
    placements = ["centroid"] + (["optimized", "large-n"] if os.path.isfile(os.path.join(tables, name, "placements.json"))
                                 else [])
    n = max(1, int(math.exp(rng.uniform(0, math.log(10**4)))))
    return name, n, rng.getrandbits(64), random_case(rng)[2], rng.choice(placements)


def random_density_case(rng):
    """(n, seed, window or None, placement, rows): a grid of the kind that broke issue 22."""
    h, w = rng.randint(1, 12), rng.randint(1, 12)
    full = rng.choice([255, 65535])
    kind = rng.choice(["levels", "two", "constant", "near"])
    base = rng.randint(1, full)
    if kind == "levels":
        rows = [[rng.randint(0, full) / full for _ in range(w)] for _ in range(h)]
    elif kind == "two":
        a = rng.randint(1, full // 2)  # a level and its double, as 90 and 180 were
        rows = [[(a if c < w / 2 else 2 * a) / full for c in range(w)] for _ in range(h)]
    elif kind == "constant":
        rows = [[base / full] * w for _ in range(h)]
    else:
        rows = [[min(full, base + rng.randint(0, 2)) / full for _ in range(w)] for _ in range(h)]
    if not any(v > 0 for r in rows for v in r):
        rows[0][0] = 1.0
    n = max(1, int(math.exp(rng.uniform(0, math.log(5000)))))
    window = random_case(rng)[2]
    return n, rng.getrandbits(64), window, rng.choice(PLACEMENTS), tuple(tuple(r) for r in rows)


def check_density_cases(cases, tables):
    """Run check-samples.mjs on a samples.json of ``cases`` beside copies of the table files (the
    pinwheel's system table, ``pinwheel/``, and ``placements.json``): '' when every check passes,
    else its failures."""
    from pinsym.sampling.conformance import build_samples

    with tempfile.TemporaryDirectory() as tmp:
        shutil.copytree(os.path.join(tables, "pinwheel"), os.path.join(tmp, "pinwheel"))
        shutil.copy(os.path.join(tables, "placements.json"), tmp)
        doc = build_samples(tmp, cases=cases)
        with open(os.path.join(tmp, "samples.json"), "w", encoding="utf-8") as fh:
            json.dump(doc, fh)
        result = subprocess.run(["node", os.path.join(ROOT, "consumers", "js", "check-samples.mjs"),
                                 os.path.join(tmp, "samples.json")], capture_output=True, text=True, timeout=600)
    failures = [line for line in result.stdout.splitlines() if line.startswith("FAIL")]
    return "" if result.returncode == 0 else "; ".join(failures[:3]) or result.stderr.strip()[:300]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--command", default="node consumers/js/sample.mjs")
    ap.add_argument("--random", type=int, default=5, help="random cases after the vectors (default 5)")
    ap.add_argument("--density-random", type=int, default=5, help="random density cases (default 5)")
    ap.add_argument("--seed", type=int, help="seed of the random cases (default: drawn, and printed)")
    ap.add_argument("--tables", default=os.path.join(ROOT, "tables"))
    ap.add_argument("--system-vectors", action="store_true", help="also the cases of system-samples.json (--tiling)")
    ap.add_argument("--system-random", type=int, default=0, help="random --tiling cases (default 0)")
    args = ap.parse_args()
    seed = random.SystemRandom().getrandbits(32) if args.seed is None else args.seed
    passed = failed = 0

    def report(name, problem):
        nonlocal passed, failed
        if problem:
            failed += 1
            print(f"FAIL {name}: {problem}", flush=True)
        else:
            passed += 1
            print(f"PASS {name}", flush=True)

    with open(os.path.join(args.tables, "samples.json"), encoding="utf-8") as fh:
        doc = json.load(fh)
    for i, case in enumerate(doc["cases"]):
        if case["density"] is not None:
            continue  # the command line takes no density
        cli = arguments(case["n"], case["seed"], case["window"], case["placement"])
        try:
            problem = compare(case["points"], run(args.command, cli, 120))
        except (RuntimeError, subprocess.TimeoutExpired, ValueError) as error:
            problem = str(error)
        report(f"samples.json case {i}: {' '.join(cli)}", problem)

    if args.random:
        from pinsym.sampling.sampler import sample

        print(f"random cases from seed {seed} (replay with --seed {seed})")
    rng = random.Random(seed)
    for _ in range(args.random):
        n, s, window, placement = random_case(rng)
        cli = arguments(n, s, window, placement)
        try:
            expected = sample(n, seed=s, window=window, placement=placement).tolist()
            problem = compare(expected, run(args.command, cli, 300))
        except (RuntimeError, subprocess.TimeoutExpired, ValueError) as error:
            problem = str(error)
        report(" ".join(cli), problem)
    for _ in range(args.density_random):
        case = random_density_case(rng)
        n, s, window, placement, rows = case
        report(f"density {len(rows)}x{len(rows[0])} n {n} seed {s} window {window} {placement}",
               check_density_cases([case], args.tables))
    if args.system_vectors:
        with open(os.path.join(args.tables, "system-samples.json"), encoding="utf-8") as fh:
            systems = json.load(fh)["systems"]
        for system in systems:
            for i, case in enumerate(system["cases"]):
                if case.get("density") is not None:  # a grid the command line cannot take: check-samples.mjs replays it
                    continue
                cli = arguments(case["n"], case["seed"], case["window"], case["placement"], system["name"])
                cli += ["--order", case["order"]] if "order" in case else []
                try:
                    problem = compare(case["points"], run(args.command, cli, 120))
                except (RuntimeError, subprocess.TimeoutExpired, ValueError) as error:
                    problem = str(error)
                report(f"system-samples.json {system['name']} case {i}: {' '.join(cli)}", problem)
    if args.system_random:
        from pinsym.sampling.systems import sample_system

    for _ in range(args.system_random):
        name, n, s, window, placement = random_system_case(rng, args.tables)
        cli = arguments(n, s, window, placement, name)
        try:
            expected = sample_system(os.path.join(args.tables, name), n, seed=s, window=window,
                                     placement=placement).tolist()
            problem = compare(expected, run(args.command, cli, 300))
        except (RuntimeError, subprocess.TimeoutExpired, ValueError) as error:
            problem = str(error)
        report(" ".join(cli), problem)
    print(f"sampler: {passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
