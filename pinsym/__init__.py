"""pinsym: exact symbolic enumeration of Conway-Radin pinwheel tilings, and a table-driven sampler.

The package reads as a one-way flow: ``field`` -> ``tiles`` -> ``backends`` -> ``patches`` ->
``reader`` (strings read off geometry) and, independently, ``strings`` -> ``rules`` -> ``closure`` ->
``graph`` -> ``tables`` -> ``sampler``; ``verify`` is where the two roads meet.
"""

from .closure import closure
from .patches import Window, build_patch
from .reader import read_strings, string_counts
from .rules import child_strings

__all__ = ["Window", "build_patch", "child_strings", "closure", "read_strings", "string_counts"]
__version__ = "0.1.0"
