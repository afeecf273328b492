"""Time the string road (closure of the paper's example, graph analysis, exact frequencies) and the
engine's (the description's collars subdivided once), then the pinwheel's system table.

    python -m benchmarks.bench_closure [repeats]    (from the repository root)

Prints the best of ``repeats`` (default 5) wall-clock times per step; the closure target is < 1 s.
"""

import sys
import tempfile
import time

from pinsym.symbolic.closure import closure
from pinsym.symbolic.graph import configuration_graph, frequencies, summary
from pinsym.tables.systems import build_system_table, enumerate_system, load_table, write_system_table
from pinsym.tilings import load


def best(repeats, function, *args):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function(*args)
        times.append(time.perf_counter() - start)
    return min(times), result


def main(repeats=5):
    seconds, table = best(repeats, closure)
    print(f"closure: {len(table)} strings in {seconds * 1000:.1f} ms (target < 1000 ms)")
    seconds, graph = best(repeats, configuration_graph, table)
    print(f"graph: {graph.number_of_nodes()} nodes, {graph.number_of_edges()} edges"
          f" in {seconds * 1000:.1f} ms")
    seconds, data = best(repeats, summary, graph)
    print(f"summary (closed, SCC, aperiodic, PF root, mirror, vertex stars): {seconds * 1000:.1f} ms")
    print(f"  {data}")
    seconds, freq = best(repeats, frequencies, graph)
    print(f"exact frequencies ({len(set(freq.values()))} distinct values, checked f M = 5 f):"
          f" {seconds * 1000:.1f} ms")
    seconds, result = best(repeats, enumerate_system, load("pinwheel"))
    print(f"engine closure from the description: {result['count']} configurations in {seconds * 1000:.1f} ms")
    seconds, built = best(repeats, build_system_table, result)
    print(f"build_system_table: {seconds * 1000:.1f} ms")
    with tempfile.TemporaryDirectory() as out:
        seconds, _ = best(repeats, write_system_table, built, out)
        print(f"write_system_table (atomic, fsync): {seconds * 1000:.1f} ms")
        seconds, _ = best(repeats, load_table, f"{out}/pinwheel")
        print(f"load_table (the loader's checks): {seconds * 1000:.1f} ms")

if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
