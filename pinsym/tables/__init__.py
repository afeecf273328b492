"""Tables: every system's ``pinsym.system/1`` table derived, written, loaded and checked; the
pinwheel sampler's numbering of its table; conformance vectors for other implementations."""
