"""pinsym: exact symbolic enumeration of Conway-Radin pinwheel tilings, and a table-driven sampler.

The package reads as a one-way flow: ``field`` -> ``tiles`` -> ``backends`` -> ``patches`` ->
``reader`` (strings read off geometry) and, independently, ``strings`` -> ``rules`` -> ``closure`` ->
``graph`` -> ``tables`` -> ``sampler``; ``verify`` is where the two roads meet.

The names below are the ones a user types first. Each loads its module on first use, so
``import pinsym`` costs almost nothing and ``pinsym.sample`` never imports sympy, networkx,
matplotlib or scipy.stats (``PinwheelEngine`` brings scipy.stats, the geometry brings sympy).

>>> import pinsym
>>> pinsym.sample(4, seed=1).shape
(4, 2)
"""

from importlib import import_module

__all__ = ["PinwheelEngine", "Window", "build_patch", "child_strings", "closure", "cohomology", "integrate",
           "load_table", "quadrature", "read_strings", "sample", "sample_system", "string_counts"]
__version__ = "0.1.0"

_HOME = {
    "PinwheelEngine": ".sampling.engine",
    "Window": ".geometry.patches",
    "build_patch": ".geometry.patches",
    "child_strings": ".symbolic.rules",
    "closure": ".symbolic.closure",
    "integrate": ".sampling.quadrature",
    "cohomology": ".topology.cohomology",
    "load_table": ".tables.systems",
    "quadrature": ".sampling.quadrature",
    "read_strings": ".geometry.reader",
    "sample": ".sampling.sampler",
    "sample_system": ".sampling.systems",
    "string_counts": ".geometry.reader",
}


def __getattr__(name):
    if name not in _HOME:
        raise AttributeError(f"module 'pinsym' has no attribute {name!r}")
    value = getattr(import_module(_HOME[name], __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
