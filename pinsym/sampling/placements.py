"""The optimised placements: per-configuration offsets ``o_c = g + delta_c`` (g the centroid),
computed here and written to ``tables/placements.json`` by ``placements_command`` (byte-identical
on rerun). The fixed placements, and reading any placement's offsets, are ``pinsym.sampling.offsets``.

Why the centroid integrates smooth functions so well: the mean of a tile's five children's centroids
is its own centroid, so every supertile's points have exactly the supertile's first moment, and a
smooth integrand's error starts at second order. Per-configuration offsets break that (an earlier
optimised placement, unconstrained: Gaussian MSE 1.9e4x below random against the centroid's 3.05e6x):
their displacements add up to a low-frequency displacement field whose power at |k| = 1..3 is far too
small (~1e-7) for a finite-patch periodogram to see, so no spectral penalty could control it.

The construction (``moment_refine``): the displacements of a configuration-c tile's five children's
points sum, in its frame, to ``(A delta)_c = sum_k L_k delta_children(c)[k]`` (``moment_matrix``,
exact, entries in (1/5)Z), and a level-j supertile's to ``(A^j delta)_c``. So ``delta`` in ker A
gives every supertile of every level >= 1 exactly its centroid's first moment, whatever else it
does. Computed exactly over QQ (sympy) for the 108-configuration table: A (216 x 216) has rank 140,
dim ker A = 76, ker A^2 = 108, ker A^3 = 116 (= the generalised kernel; the other eigenvalues have
modulus 1/sqrt5 (92), sqrt(3/5) (4) and 1 (4)). Mirror images (ids 2k, 2k+1: an automorphism of the
substitution, and A commutes with it) get equal offsets, i.e. mirror-image points: that leaves
dim 38 in ker A (54 in ker A^2). Then z (delta = K z, K an orthonormal basis of that kernel) is
optimised from z = 0 by Adam on ``_SpectralLoss`` over ``patches`` fixed patches of ``points`` tiles:
``alpha * (weighted mean periodogram over 1 <= |k| < sqrt(N)/2) + sum_r max(0, profile(r) - tau)^2``
(r <= 2 sqrt(N); the low-band weight grows as ``1 + (8/|k|)^2`` towards the origin), with the exact
periodogram gradient through each point ``x = lin @ offset + off``, plus ``second`` times
``_SecondMoments``: with first moments exact, the next error term of a smooth integrand over a
supertile is its points' second-moment deviation ``E`` from the supertile's own, and what makes it
random is how ``E`` varies between configurations, so the penalty is the spread of ``E`` around one
isotropic value at supertile levels 1..3. At N = 4096 (128 seeds) that takes the Gaussian MSE to
3.9e6x below random, 1.27x better than the centroid, with low band 0.069 and radial peak 2.25 (at
N = 16384 it is only level with it: 9.21e6x against 9.19e6x). A step that would take a point out
of its tile stops at the boundary (barycentric weight ``margin``) and slides along it
(``_feasible_step``), so every iterate stays in the kernel and in the tiles. z is rounded to 1e-12
after every step so that reruns agree to the 10 digits written.

The large-n placement (issue 14) continues from the optimised offsets in the full kernel (mirror images
free, 76 dimensions) with ``_SpikeLoss`` added: a single sample's spikes at 10^5-10^6 points, which the
averaged N = 4096 loss cannot see, fall from 0.02-0.03 N to 0.003-0.005 N, with a second-moment weight
high enough (30,000) that the Gaussian error stays level with the optimised placement's.

Lloyd relaxation (the first construction tried, see docs/sampling.md) is the wrong objective for
the radial peak: the peak sits at |k| = sqrt(N), sqrt(2N), 2 sqrt(N), the rings of the square
lattice of pinwheel tiles paired into 1 x 2 rectangles, and Lloyd drives points towards it (tied
Lloyd: peak 9.8).
"""

from __future__ import annotations

import json
import math
import os
import re
from fractions import Fraction

import numpy as np

from ..atomic import write_text
from ..limits import memory_budget
from .offsets import FIXED_POINT_CHILD, SCHEMA, VERTEX, exact_offsets, placement_offsets
from ..progress import progress
from .descent import patch
from .tiling import Tiling, load_tiling, tiling_from_table

__all__ = [
    "moment_matrix",
    "mirror_map",
    "moment_kernel",
    "moment_refine",
    "MOMENT_DEFAULTS",
    "LARGE_N_DEFAULTS",
    "refine_with",
    "placements_document",
    "placements_command",
]

OUTPUT = os.path.join("tables", "placements.json")  # a checkout's tables/; the installed copy is only read
MOMENT_DEFAULTS = {"kernel_power": 1, "mirror": True, "iterations": 80, "points": 4096, "patches": 4,
                   "seed": 1000, "tau": 2.5, "alpha": 30.0, "smooth": 0.0, "second": 300.0,
                   "second_levels": 3, "rate": 0.015, "margin": 0.02}
# large-n: from the optimised placement, with the large-N spike loss added (issue 14)
LARGE_N_DEFAULTS = {"kernel_power": 1, "mirror": False, "iterations": 150, "points": 4096, "patches": 4,
                    "seed": 1000, "tau": 2.5, "alpha": 60.0, "smooth": 0.0, "second": 30000.0,
                    "second_levels": 3, "rate": 0.015, "margin": 0.02, "spike": 1.0, "spike_points": 65536,
                    "spike_patches": 8, "spike_seed": 2000, "spike_tau": 0.0025}


class _SpectralLoss:
    """The spectral loss of stage 2 over fixed patches, and its exact gradient in the offsets.

    ``alpha * (weighted mean periodogram over 1 <= |k| < sqrt(N)/2) + sum_r max(0, profile(r) - tau)^2``
    (r <= 2 sqrt(N)) plus ``smooth * log(sum_k |k|^-6 P(k))`` over the low band, averaged over the
    patches; points outside the unit square are left out.
    """

    def __init__(self, tiling, n, patches, seed, tau, alpha, smooth):
        self.tiling, self.n, self.tau, self.alpha, self.smooth = tiling, n, tau, alpha, smooth
        self.kmax = kmax = 2 * int(np.ceil(np.sqrt(n)))
        self.k = np.arange(-kmax, kmax + 1)
        self.kx, self.ky = np.meshgrid(self.k, self.k)
        radius = np.hypot(self.kx, self.ky)
        self.ring = np.minimum(np.floor(radius + 0.5).astype(int), kmax + 1)
        self.ring_count = np.maximum(np.bincount(self.ring.ravel(), minlength=kmax + 2), 1)
        low = (radius >= 1) & (radius < np.sqrt(n) / 2)
        w_low = np.where(low, 1.0 + (8.0 / np.maximum(radius, 1.0)) ** 2, 0.0)
        self.w_low = w_low / w_low.sum()
        w_smooth = np.where(low, np.maximum(radius, 1.0) ** -6.0, 0.0)
        self.w_smooth = w_smooth / w_smooth.sum()
        self.upto = int(np.ceil(np.sqrt(n) / 2))
        self.tiles = [patch(tiling, n, seed=seed + i) for i in range(patches)]

    def __call__(self, o):
        """``(loss, gradient (count, 2), mean radial profile)`` at offsets ``o``."""
        k, kx, ky, ring, kmax = self.k, self.kx, self.ky, self.ring, self.kmax
        loss, grad, profile = 0.0, np.zeros_like(o), np.zeros(kmax + 2)
        for lin, off, cfg in self.tiles:
            x = np.einsum("nab,nb->na", lin, o[cfg]) + off
            inside = ((x >= 0) & (x < 1)).all(axis=1)
            xi, li, ci = x[inside], lin[inside], cfg[inside]
            m = len(xi)
            ex = np.exp(-2j * np.pi * np.outer(k, xi[:, 0]))
            ey = np.exp(-2j * np.pi * np.outer(k, xi[:, 1]))
            amp = ey @ ex.T
            power = np.abs(amp) ** 2 / m
            prof = np.bincount(ring.ravel(), power.ravel(), minlength=kmax + 2) / self.ring_count
            prof[kmax + 1:] = 0.0
            excess = np.maximum(prof - self.tau, 0.0)
            excess[0] = 0.0
            weight = self.alpha * self.w_low + (2.0 * excess / self.ring_count)[ring]
            loss += self.alpha * float((self.w_low * power).sum()) + float(np.sum(excess**2))
            if self.smooth:
                smooth_power = float((self.w_smooth * power).sum())
                loss += self.smooth * np.log(smooth_power)
                weight = weight + (self.smooth / smooth_power) * self.w_smooth
            profile += prof
            g = weight * np.conj(amp)
            # d power(k) / d x_j = (4 pi / m) k Im(conj(amp(k)) e^{-2 pi i k.x_j}), summed over k
            gx = np.imag(np.sum(ey * ((g * kx) @ ex), axis=0))
            gy = np.imag(np.sum(ey * ((g * ky) @ ex), axis=0))
            gxy = (4.0 * np.pi / m) * np.column_stack([gx, gy])
            local = np.einsum("nba,nb->na", li, gxy)  # lin^T grad: into the prototile frame
            for j in range(2):
                grad[:, j] += np.bincount(ci, local[:, j], minlength=self.tiling.count)
        t = len(self.tiles)
        return loss / t, grad / t, profile / t

    def summary(self, profile):
        return float(profile[1:self.upto].mean()), float(profile[1:self.kmax + 1].max())


def moment_matrix(tiling: Tiling):
    """The exact ``(2 count, 2 count)`` first-moment map A (a sympy Matrix over QQ).

    With offsets ``o_c = g + delta_c`` (g the centroid), the five children of a configuration-c tile
    have their points at ``L_k (g + delta_children(c)[k]) + t_k`` in its frame, and since the
    children's centroids average to the parent's, their sum is ``5 g + (A delta)_c`` with
    ``(A delta)_c = sum_k L_k delta_children(c)[k]``. By induction the ``5^j`` points of a level-j
    supertile of configuration c sum to ``5^j g + (A^j delta)_c`` in its frame: ``delta`` in
    ``ker A^j`` gives every supertile of level >= j exactly its centroid's first moment.
    """
    import sympy as sp

    n = tiling.count
    mats = [sp.Matrix(2, 2, [sp.Rational(v.numerator, v.denominator) for row in m for v in row])
            for m in tiling.exact["matrix"]]
    A = sp.zeros(2 * n, 2 * n)
    for c in range(n):
        for k in range(5):
            d = int(tiling.children[c, k])
            A[2 * c:2 * c + 2, 2 * d:2 * d + 2] += mats[k]
    return A


def mirror_map(tiling: Tiling):
    """``m[c]``, the mirror image of configuration c (ids ``2k`` and ``2k + 1``, as the table's
    conventions state), or None if that pairing is not an automorphism of the substitution (children
    slot by slot, opposite chirality, equal frequency). Mirror images have their tiles' frames
    reflected vertex for vertex, so equal offsets give mirror-image points."""
    n = tiling.count
    m = np.arange(n) ^ 1
    if n % 2 or not ((tiling.children[m] == m[tiling.children]).all()
                     and (tiling.chirality[m] == -tiling.chirality).all()
                     and np.allclose(tiling.frequency[m], tiling.frequency)):
        return None
    return m


def moment_kernel(tiling: Tiling, power: int = 1, mirror: bool = True):
    """An exact basis (sympy Matrix, ``2 count`` rows, one column per dimension) of the offset
    displacements ``delta`` with ``A^power delta = 0``, restricted to mirror-symmetric ones
    (``delta_c = delta_mirror(c)``) if ``mirror`` and the table pairs its mirror images.

    For the real table (108 configurations): dim ker A = 76, ker A^2 = 108, ker A^3 = 116 (= the
    generalised kernel); mirror-symmetric: 38, 54, 58.
    """
    import sympy as sp

    A = moment_matrix(tiling)
    n = tiling.count
    m = mirror_map(tiling) if mirror else None
    if m is None:
        S = sp.eye(2 * n)
    else:
        reps = [c for c in range(n) if c <= m[c]]
        S = sp.zeros(2 * n, 2 * len(reps))
        for j, c in enumerate(reps):
            for i in range(2):
                S[2 * c + i, 2 * j + i] = 1
                S[2 * int(m[c]) + i, 2 * j + i] = 1
    basis = ((A ** power) * S).nullspace()
    if not basis:
        return sp.zeros(2 * n, 0)
    return S * sp.Matrix.hstack(*basis)


def _barycentric(tiling: Tiling):
    """``(W, w0)``: the barycentric weights of offsets ``o`` (count, 2) are ``o @ W + w0`` (count, 3)."""
    A, B, C = tiling.prototile
    T = np.array([A - C, B - C]).T
    Ti = np.linalg.inv(T)
    W = np.column_stack([Ti.T, -Ti.T.sum(axis=1)])
    w0 = np.array([*(-Ti @ C), 1.0 + (Ti @ C).sum()])
    return W, w0


def _supertiles(tiling: Tiling, level: int):
    """Every configuration's level-``level`` supertile in its own frame: ``(lin, off, cfg)``, leaf k
    of configuration c being ``x -> lin[c, k] @ x + off[c, k]`` with configuration ``cfg[c, k]``."""
    lin = np.broadcast_to(np.eye(2), (tiling.count, 1, 2, 2))
    off, cfg = np.zeros((tiling.count, 1, 2)), np.arange(tiling.count)[:, None]
    for _ in range(level):
        off = np.einsum("cnab,kb->cnka", lin, tiling.off) + off[:, :, None]
        off = off.reshape(tiling.count, -1, 2)
        lin = np.einsum("cnab,kbd->cnkad", lin, tiling.lin).reshape(tiling.count, -1, 2, 2)
        cfg = tiling.children[cfg].reshape(tiling.count, -1)
    return lin, off, cfg


class _SecondMoments:
    """The second-moment penalty and its exact gradient in the offsets.

    With every supertile's first moment exact, a smooth integrand's error over a supertile S starts at
    ``H(centre) : E_S / 2``, with ``E_S`` the second moment of its points (each weighted by its tile's
    area) about the centroid minus that of S itself. Integrated against a smooth Hessian, what makes
    that error random is how ``E_S`` varies from supertile to supertile: for the centroid only by
    orientation, with the offsets also by configuration. So the penalty is the spread of ``E`` around
    one isotropic ``s_j I`` over configurations (frequency-weighted) at levels ``1..levels``, each level
    in its supertile's frame scaled to leaf area; relative to the centroid's ``sum |E|^2`` (the
    centroid itself scores 0.047 on the real table, all of it anisotropy).
    """

    def __init__(self, tiling: Tiling, levels: int):
        self.f = tiling.frequency
        self.g = np.array(placement_offsets(tiling, "centroid"))
        proto = tiling.prototile - tiling.prototile.mean(axis=0)
        self.cov = proto.T @ proto / 12  # the prototile's own second moment about its centroid
        self.st = [(5**j, *_supertiles(tiling, j)) for j in range(1, levels + 1)]
        self.scale = sum(float(self.f @ np.einsum("cab,cab->c", E, E)) for E, _ in self._deviations(self.g))

    def _deviations(self, o):
        for size, lin, off, cfg in self.st:
            p = np.einsum("cnab,cnb->cna", lin, o[cfg]) + off - self.g[0]
            yield size * (np.einsum("cna,cnb->cab", p, p) / p.shape[1] - self.cov), (size, lin, cfg, p)

    def __call__(self, o):
        """``(P, dP/do)`` at offsets ``o`` (count, 2)."""
        loss, grad = 0.0, np.zeros_like(o)
        for E, (size, lin, cfg, p) in self._deviations(o):
            # s_j is the minimiser of the spread, so it needs no derivative of its own
            D = E - (self.f @ np.trace(E, axis1=1, axis2=2)) / (2 * self.f.sum()) * np.eye(2)
            loss += float(self.f @ np.einsum("cab,cab->c", D, D))
            gp = (4 * size / p.shape[1]) * self.f[:, None, None] * np.einsum("cab,cnb->cna", D, p)
            local = np.einsum("cnba,cnb->cna", lin, gp)
            for j in range(2):
                grad[:, j] += np.bincount(cfg.ravel(), local[..., j].ravel(), minlength=len(o))
        return loss / self.scale, grad / self.scale


class _SpikeLoss:
    """The large-N spike loss over fixed patches and its exact gradient in the offsets.

    A single sample's periodogram has spikes that stay a fixed fraction of N as N grows (the few
    orientation classes of a finite pinwheel patch each form near-lattices), which the N = 4096
    spectral loss cannot see. So, over ``patches`` fixed patches of ``points`` tiles:
    ``sum_k max(0, P(k) - tau m)^2 / (tau m)^2`` over ``0.5 <= |k| / sqrt(m) <= 2.2`` (m the points
    in the square), its gradient through every point by two type-2 non-uniform FFTs. finufft runs
    on one thread, so that the sums, and so the written offsets, do not depend on the scheduling.
    """

    def __init__(self, tiling, points, patches, seed, tau):
        self.count, self.tau = tiling.count, tau
        self.tiles = [patch(tiling, points, seed=seed + i) for i in range(patches)]

    def __call__(self, o):
        """``(loss, gradient (count, 2), largest P/N per patch)`` at offsets ``o``."""
        import finufft

        opts = {"eps": 1e-7, "isign": -1, "upsampfac": 1.25, "nthreads": 1}
        loss, grad, top = 0.0, np.zeros_like(o), []
        for lin, off, cfg in self.tiles:
            x = np.einsum("nab,nb->na", lin, o[cfg]) + off
            inside = ((x >= 0) & (x < 1)).all(axis=1)
            xi, li, ci = x[inside], lin[inside], cfg[inside]
            m = len(xi)
            half = int(math.ceil(2.2 * math.sqrt(m)))
            y2, x2 = 2 * np.pi * xi[:, 1], 2 * np.pi * xi[:, 0]
            amp = finufft.nufft2d1(y2, x2, np.ones(m, complex), (2 * half + 1, 2 * half + 1), **opts)
            power = np.abs(amp) ** 2 / m
            k = np.arange(-half, half + 1)
            kx, ky = np.meshgrid(k, k)
            radius = np.hypot(kx, ky)
            band = (radius >= 0.5 * math.sqrt(m)) & (radius <= 2.2 * math.sqrt(m))
            threshold = self.tau * m
            excess = np.where(band, np.maximum(power - threshold, 0.0), 0.0)
            loss += float((excess**2).sum()) / threshold**2
            top.append(float(np.where(band, power, 0.0).max()) / m)
            g = (2.0 * excess / threshold**2) * np.conj(amp)
            gx = finufft.nufft2d2(y2, x2, g * kx, **opts)
            gy = finufft.nufft2d2(y2, x2, g * ky, **opts)
            gxy = (4.0 * np.pi / m) * np.column_stack([np.imag(gx), np.imag(gy)])
            local = np.einsum("nba,nb->na", li, gxy)
            for j in range(2):
                grad[:, j] += np.bincount(ci, local[:, j], minlength=self.count)
        t = len(self.tiles)
        return loss / t, grad / t, top


def _feasible_step(z, step, D, base, margin):
    """``z + step`` kept inside ``base + D z >= margin`` (every point in its tile): the step goes to
    the first constraint it meets, then its remainder is projected onto the face (components that
    would push active constraints outwards dropped) and continued, a few times."""
    base = base.ravel()
    remaining = step.copy()
    for _ in range(8):
        w = base + D @ z
        rate = D @ remaining
        active = (w <= margin + 1e-12) & (rate < 0)
        if active.any():
            rows = D[active]
            remaining = remaining - np.linalg.pinv(rows) @ (rows @ remaining)
            rate = D @ remaining
        shrink = rate < -1e-15
        limit = float(np.min((w[shrink] - margin) / -rate[shrink], initial=1.0))
        limit = max(0.0, min(1.0, limit))
        z = z + limit * remaining
        remaining = (1.0 - limit) * remaining
        if limit >= 1.0 or not remaining.any():
            break
    return z


def moment_refine(tiling: Tiling, *, kernel_power=1, mirror=True, moment_iterations=120, spectral_points=4096,
                  spectral_patches=4, spectral_seed=1000, tau=2.5, alpha=30.0, smooth=0.0, rate=0.01,
                  margin=0.02, second=0.0, second_levels=3, start=None, spike=0.0, spike_points=65536,
                  spike_patches=8, spike_seed=2000, spike_tau=0.0025, history=None, dims=None,
                  label="optimising") -> np.ndarray:
    """The optimised placements: offsets ``g + K z`` with the columns of K an orthonormal basis of
    ``ker A^kernel_power`` (``moment_kernel``) and z optimised by Adam against the spectral loss
    (``_SpectralLoss``), plus ``second`` times the second-moment spread (``_SecondMoments``) and
    ``spike`` times the large-N spike loss (``_SpikeLoss``), from the centroid (z = 0) or from the
    projection of ``start`` onto the kernel. Every step stays inside the prototile (barycentric
    weights >= ``margin``): a step that would leave it is shortened to the boundary.

    Since every iterate lies in the kernel, every supertile of level >= ``kernel_power`` keeps the
    centroid's exact first moment whatever the optimiser does; only the spectrum is optimised.
    ``history`` receives ``(loss, low band, radial peak[, largest P/N over the spike patches])`` per
    step; ``dims``, if a dict, receives the kernel's dimension. Deterministic.
    """
    kernel = moment_kernel(tiling, kernel_power, mirror)
    K = np.array(kernel.tolist(), dtype=float).reshape(2 * tiling.count, -1)
    if K.shape[1]:
        K, _ = np.linalg.qr(K)
    if dims is not None:
        dims["kernel"] = int(K.shape[1])
    g = np.array(placement_offsets(tiling, "centroid"))
    W, w0 = _barycentric(tiling)
    objective = _SpectralLoss(tiling, spectral_points, spectral_patches, spectral_seed, tau, alpha, smooth)
    moments = _SecondMoments(tiling, second_levels) if second else None
    spikes = _SpikeLoss(tiling, spike_points, spike_patches, spike_seed, spike_tau) if spike else None
    z = np.zeros(K.shape[1]) if start is None else np.round(K.T @ (np.asarray(start) - g).ravel(), 12)
    m1, m2 = np.zeros_like(z), np.zeros_like(z)
    offsets = lambda z: g + (K @ z).reshape(-1, 2)
    # barycentric weights as an affine map of z: w = (g @ W + w0) + D z, D (3 count, dim)
    D = np.einsum("cjd,jk->ckd", K.reshape(tiling.count, 2, -1), W).reshape(3 * tiling.count, -1)
    for it in progress(range(moment_iterations), label):
        loss, grad, profile = objective(offsets(z))
        if moments is not None:
            p2, g2 = moments(offsets(z))
            loss, grad = loss + second * p2, grad + second * g2
        if spikes is not None:
            p3, g3, top = spikes(offsets(z))
            loss, grad = loss + spike * p3, grad + spike * g3
        gz = K.T @ grad.ravel()
        m1 = 0.9 * m1 + 0.1 * gz
        m2 = 0.999 * m2 + 0.001 * gz * gz
        step = -rate * (m1 / (1 - 0.9 ** (it + 1))) / (np.sqrt(m2 / (1 - 0.999 ** (it + 1))) + 1e-12)
        z = np.round(_feasible_step(z, step, D, w0.reshape(1, 3) + g @ W, margin), 12)
        if history is not None:
            history.append((loss, *objective.summary(profile), *((max(top),) if spikes is not None else ())))
    return offsets(z)


def refine_with(tiling: Tiling, params: dict, **options) -> np.ndarray:
    """``moment_refine`` with a ``MOMENT_DEFAULTS`` / ``LARGE_N_DEFAULTS``-style parameter dict (the
    names ``placements.json`` records), plus ``moment_refine``'s other keywords in ``options``."""
    spike = {k: params[k] for k in ("spike", "spike_points", "spike_patches", "spike_seed", "spike_tau")
             if k in params}
    return moment_refine(
        tiling, kernel_power=params["kernel_power"], mirror=params["mirror"],
        moment_iterations=params["iterations"], spectral_points=params["points"],
        spectral_patches=params["patches"], spectral_seed=params["seed"], tau=params["tau"],
        alpha=params["alpha"], smooth=params["smooth"], second=params["second"],
        second_levels=params["second_levels"], rate=params["rate"], margin=params["margin"], **spike, **options)


def _exact_text(v: Fraction) -> str:
    return str(v.numerator) if v.denominator == 1 else f"{v.numerator}/{v.denominator}"


def placements_document(tiling: Tiling, optimized: dict) -> dict:
    """The ``pinsym.placements/1`` document: every placement's offsets, exact where exact, and for
    each optimised one (``optimized``: name -> (offsets, parameters, convergence)) its parameters and
    convergence record."""
    doc = {"schema": SCHEMA, "table_digest": tiling.digest, "count": tiling.count,
           "coordinates": "prototile frame A(2,0) B(2,1) C(0,0); offsets[i] is configuration i's",
           "placements": {}}
    rules = {
        "centroid": "(A + B + C) / 3",
        "fixed-point": f"fixed point of child map c{FIXED_POINT_CHILD + 1}: (I - M)^-1 o",
        "vertex": f"corner {VERTEX}",
    }
    for name, rule in rules.items():
        doc["placements"][name] = {
            "rule": rule, "exact": True,
            "offsets": [[_exact_text(v) for v in p] for p in exact_offsets(tiling, name)],
        }
    for name, (offsets, parameters, convergence) in optimized.items():
        doc["placements"][name] = {"rule": OPTIMISED_RULES[name], "exact": False, "parameters": parameters,
                                   "offsets": [[f"{v:.10f}" for v in p] for p in offsets],
                                   "convergence": convergence}
    return doc


OPTIMISED_RULES = {
    "optimized": "centroid plus a displacement delta in the mirror-symmetric kernel of the exact first-moment "
                 "map A (pinsym.sampling.placements.moment_matrix): every supertile of level >= 1 keeps its "
                 "centroid's first moment; delta = K z with z by Adam on a spectral loss (low band plus "
                 "radial-profile excess over tau, plus a supertiles' second-moment penalty), kept inside the "
                 "prototile (pinsym.sampling.placements.moment_refine)",
    "large-n": "the optimized placement's construction continued from its offsets in the kernel of A (mirror "
               "images free if mirror is false), with a large-N spike loss added: over spike_patches patches "
               "of spike_points tiles, the excess of single-sample P(k) over spike_tau N for 0.5 <= |k|/sqrt(N) "
               "<= 2.2 (pinsym.sampling.placements._SpikeLoss)",
}


def _compact_json(doc) -> str:
    """Sorted JSON, indented, with every innermost list of scalars on one line."""
    text = json.dumps(doc, indent=1, sort_keys=True)
    return re.sub(r"\[\s*((?:\"[^\"]*\"|-?[0-9.e+-]+)(?:,\s*(?:\"[^\"]*\"|-?[0-9.e+-]+))*)\s*\]",
                  lambda m: "[" + ", ".join(v.strip() for v in m.group(1).split(",")) + "]", text) + "\n"


MIN_POINTS = 16  # the loss needs frequencies 1 <= |k| < sqrt(points)/2, and a few of them
MAX_SECONDS = 86400  # the longest optimisation accepted, estimated for the reference machine
_SECONDS_PER_STEP = 2.5  # one Adam step over one 4096-point patch (the O(points^2) spectrum), measured
_SPIKE_SECONDS_PER_STEP = 1.0  # one step's spike loss over one 65,536-point patch (three NUFFTs), measured


def check_placements_cost(points, patches, iterations, spike_points=0, spike_patches=0) -> None:
    """Refuse (ValueError, one line, with the estimate) an optimisation whose arrays cannot fit in
    memory or that would run for more than a day, before any work: the spectrum of a patch of
    ``points`` tiles holds two ``(4 sqrt(points)) x points`` complex arrays, and a step costs
    ``points^2`` per patch; a spike patch of ``spike_points`` tiles holds a few ``(4.4 sqrt(m))^2``
    complex grids and costs ``m log m`` a step."""
    for name, value, low in (("points", points, MIN_POINTS), ("patches", patches, 1), ("iterations", iterations, 0),
                             ("spike_points", spike_points, 0), ("spike_patches", spike_patches, 0)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise TypeError(f"{name} must be a whole number, got {value!r}"[:120])
        if value < low:
            raise ValueError(f"{name} must be >= {low}, got {value}"
                             + (" (the loss needs frequencies 1 <= |k| < sqrt(points)/2)" if name == "points" else ""))
    if spike_patches and spike_points < MIN_POINTS:
        raise ValueError(f"spike_points must be >= {MIN_POINTS}, got {spike_points}")
    k = 4 * math.sqrt(points) + 3
    need = 3 * k * points * 16 + k * k * 16 + patches * points * 200.0
    need += spike_patches * spike_points * 200.0 + 8 * (4.4 * math.sqrt(spike_points) + 3) ** 2 * 16
    budget = memory_budget()
    if need > budget:
        raise ValueError(f"{points:,} points in {patches:,} patches and {spike_patches:,} spike patches of "
                         f"{spike_points:,} would need about {need / 2**30:,.1f} GiB, more than the "
                         f"{budget / 2**30:,.1f} GiB of memory here: use fewer points or patches")
    seconds = max(iterations, 1) * (_SECONDS_PER_STEP * patches * max(points / 4096, 0.05) ** 2
                                    + _SPIKE_SECONDS_PER_STEP * spike_patches * spike_points / 65536
                                    * max(math.log(max(spike_points, 2)) / math.log(65536), 1.0))
    if seconds > MAX_SECONDS:
        raise ValueError(f"{iterations:,} steps over {patches:,} patches of {points:,} points"
                         + (f" and {spike_patches:,} of {spike_points:,}" if spike_patches else "")
                         + f" would take about {seconds / 3600:,.0f} hours (estimated), over the limit of a"
                         f" day: use fewer iterations, points or patches")


def placements_command(table=None, output=None, large_n=None, **parameters) -> dict:
    """What ``pinsym placements`` does: compute the optimised placements (``moment_refine``) and
    write ``output`` (default ``./tables/placements.json``) atomically (then ``SHA256SUMS`` beside it,
    if there is one, since the table loader checks it).

    ``optimized`` (parameters ``MOMENT_DEFAULTS``, overridden by ``parameters``): ``iterations`` Adam
    steps over ``patches`` fixed patches of ``points`` tiles (seeds ``seed, seed+1, ...``),
    ``kernel_power`` (offsets in ker A^p), ``mirror`` (mirror pairs share offsets), ``tau``, ``alpha``,
    ``smooth``, ``second`` (weight of the second-moment penalty over supertile levels
    ``1..second_levels``), ``rate``, ``margin``. ``large-n`` (``LARGE_N_DEFAULTS``, overridden by the
    dict ``large_n``) continues from the optimised offsets with ``spike`` times the spike loss over
    ``spike_patches`` patches of ``spike_points`` tiles above ``spike_tau`` N.
    Returns ``{"output": path, "count": configurations, "iterations": k, "kernel": dim,
    "residual": max |A delta| of the written offsets, "low_band", "peak", "largest": the large-n
    placement's largest P/N over its training patches, "message": ...}``. The same table and parameters
    give a byte-identical file.
    """
    stages = []
    for name, defaults, given in (("optimized", MOMENT_DEFAULTS, parameters), ("large-n", LARGE_N_DEFAULTS, large_n or {})):
        params = {**defaults, **given}
        unknown = set(params) - set(defaults)
        if unknown:
            raise ValueError(f"unknown {name} optimisation parameter(s): {', '.join(sorted(unknown))}")
        check_placements_cost(params["points"], params["patches"], params["iterations"],
                              params.get("spike_points", 0), params.get("spike_patches", 0))
        stages.append((name, params))
    tiling = tiling_from_table(table) if isinstance(table, dict) else load_tiling(table)
    A = np.array(moment_matrix(tiling).tolist(), dtype=float)
    g = np.array(placement_offsets(tiling, "centroid"))
    done, start, summary = {}, None, {}
    for name, params in stages:
        history: list = []
        dims: dict = {}
        offsets = refine_with(tiling, params, start=start, history=history, dims=dims, label=f"optimising {name}")
        written = np.array([[float(f"{v:.10f}") for v in p] for p in offsets])
        residual = float(np.abs(np.linalg.matrix_power(A, params["kernel_power"]) @ (written - g).ravel()).max())
        convergence = {"kernel_dimension": dims["kernel"], "max_abs_moment_residual": f"{residual:.1e}"}
        if "spike" in params:
            convergence["loss_low_band_peak_largest"] = [[f"{a:.4g}", f"{b:.4f}", f"{c:.3f}", f"{d:.4f}"]
                                                         for a, b, c, d in history]
        else:
            convergence["loss_low_band_peak"] = [[f"{a:.4g}", f"{b:.4f}", f"{c:.3f}"] for a, b, c in history]
        done[name] = (offsets, params, convergence)
        summary[name] = (dims["kernel"], residual, history[-1] if history else (float("nan"),) * 4)
        start = written
    doc = placements_document(tiling, done)
    output = os.fspath(output or OUTPUT)
    text = _compact_json(doc)
    directory = os.path.dirname(os.path.realpath(output))
    if os.path.isfile(os.path.join(directory, "SHA256SUMS")):  # a table directory: replaced as one unit
        from ..tables.directory import update_table_dir

        update_table_dir(directory, {os.path.basename(os.path.realpath(output)): text.encode("utf-8")})
    else:
        write_text(output, text)
    kernel, residual, last = summary["optimized"]
    low, peak = last[1], last[2]
    big_kernel, big_residual, big_last = summary["large-n"]
    largest = big_last[3] if len(big_last) > 3 else float("nan")
    iterations = stages[0][1]["iterations"]
    return {"output": output, "count": tiling.count, "iterations": iterations, "kernel": kernel,
            "residual": max(residual, big_residual), "low_band": low, "peak": peak, "largest": largest,
            "message": f"Optimised {tiling.count} offsets in the {kernel}-dimensional first-moment kernel "
                       f"(ker A^{stages[0][1]['kernel_power']}, max |A^p delta| {residual:.1e}) by {iterations} "
                       f"spectral steps (patch low band {low:.3f}, radial peak {peak:.2f}); large-n: "
                       f"{stages[1][1]['iterations']} more steps in the {big_kernel}-dimensional kernel "
                       f"(max |A^p delta| {big_residual:.1e}) against single-sample spikes (largest P/N on its "
                       f"training patches {largest:.4f}); wrote {output}"}
