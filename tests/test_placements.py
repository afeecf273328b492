"""Placements: regeneration is byte-identical, the optimiser lowers its loss, and the committed
optimised placement beats the centroid on the low band and the radial peak (and, measured, not on the
Gaussian error: see pinsym/placements.py)."""

import math
import os

import numpy as np
import pytest

from pinsym import placements as pl
from pinsym.plots import measure
from pinsym.sampler import DEFAULT_TABLE, chirality_table, sample, tiling_from_table

TINY = {"points": 256, "patches": 1, "iterations": 3, "queries_per_point": 4, "spectral_iterations": 3,
        "spectral_points": 256, "spectral_patches": 1}
HAS_REAL = os.path.isfile(DEFAULT_TABLE) and os.path.isfile(pl.DEFAULT_PLACEMENTS)


def test_regeneration_is_byte_identical_on_a_tiny_configuration(tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    ra = pl.placements_command(table=chirality_table(), output=a, **TINY)
    pl.placements_command(table=chirality_table(), output=b, **TINY)
    assert a.read_bytes() == b.read_bytes()
    assert "3 Lloyd steps" in ra["message"] and "3 spectral steps" in ra["message"]
    doc = pl._read_document(a)
    conv = doc["placements"]["optimized"]["convergence"]
    assert len(conv["lloyd_rms_move"]) == 3 and len(conv["spectral_loss_low_band_peak"]) == 3
    # every innermost list on one line (one configuration per line), no bare scalar lines
    import re

    assert not [line for line in a.read_text().splitlines() if re.fullmatch(r'\s*("[^"]*"|[-0-9.e+]+),?', line)]


def test_unknown_parameter_is_refused(tmp_path):
    with pytest.raises(ValueError, match="unknown optimisation parameter"):
        pl.placements_command(table=chirality_table(), output=tmp_path / "x.json", bogus=1)


def test_spectral_refine_lowers_its_loss_and_stays_in_the_prototile():
    t = tiling_from_table(chirality_table())
    hist = []
    o = pl.spectral_refine(t, pl.placement_offsets(t, "vertex") * 0.98 + 0.02 * pl.placement_offsets(t, "centroid"),
                           spectral_iterations=12, spectral_points=256, spectral_patches=1, history=hist)
    assert hist[-1][0] < hist[0][0]
    A, B, C = t.prototile
    ab = np.linalg.solve(np.array([A - C, B - C]).T, (o - C).T).T
    assert (ab >= 0).all() and (ab.sum(1) <= 1).all()


@pytest.fixture(scope="module")
def small_n_measures():
    n, seeds = 1024, 8
    return {p: measure([sample(n, placement=p, seed=s) for s in range(seeds)], n, 64)
            for p in ("optimized", "centroid")}


@pytest.mark.skipif(not HAS_REAL, reason="real table or placements not generated")
def test_optimized_beats_centroid_on_low_band_and_peak_at_small_n(small_n_measures):
    opt, cen = small_n_measures["optimized"], small_n_measures["centroid"]
    assert opt["low_band"] < cen["low_band"]
    assert opt["peak"] < cen["peak"]


@pytest.mark.skipif(not HAS_REAL, reason="real table or placements not generated")
@pytest.mark.xfail(strict=True, reason="measured: the spectral optimisation raises the lowest frequencies; "
                                       "the centroid integrates the Gaussian better (see placements.py)")
def test_optimized_beats_centroid_on_gaussian_error_at_small_n(small_n_measures):
    assert small_n_measures["optimized"]["gaussian_mse"] < small_n_measures["centroid"]["gaussian_mse"]


@pytest.mark.skipif(not HAS_REAL, reason="real table or placements not generated")
def test_committed_placements_are_for_the_committed_table():
    from pinsym.sampler import load_tiling

    offs = pl.placement_offsets(load_tiling(), "optimized")
    assert offs.shape == (load_tiling().count, 2) and np.isfinite(offs).all()
    assert math.isclose(pl.OPTIMIZE_DEFAULTS["step"], 0.5)
