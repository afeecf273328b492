"""Hypothesis profiles: no per-example deadline (shared 2-core machines are noisy), and on CI a
derandomised run, so a submission's CI result does not depend on the draw. Locally the examples
are random, which is how new counterexamples are found."""

import os

from hypothesis import settings

settings.register_profile("local", deadline=None)
settings.register_profile("ci", deadline=None, derandomize=True)
settings.load_profile("ci" if os.environ.get("CI") else "local")
