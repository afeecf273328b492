"""Optimised placements for any tiling system, by the pinwheel's optimiser, into ``tables/<system>/placements.json``.

The construction is ``pinsym.sampling.placements.moment_refine``'s, on the system sampler's patches:
offsets ``g + K z`` (g the table's centroids) with K an orthonormal basis of the kernel of the
first-moment map A, ``(A delta)_c = sum_k L_k delta_children(c)[k]`` (L_k child k's linear map), so
every supertile of level >= 1 keeps the sum of its points under the centroid placement whatever the
optimiser does; z by Adam from z = 0 on ``_SpectralLoss`` (stage ``optimized``), then on
``_SpikeLoss`` added (stage ``large-n``), over fixed patches of ``system_patch``; every step kept
inside the tile (``_feasible_step``, barycentric-like weights >= ``margin``).

What differs from the pinwheel's, and why: the kernel is found by a float SVD (rank with a relative
tolerance of 1e-9), not sympy over QQ, since the child maps of Penrose live in Q(zeta_10); no mirror
pairing (a system's table states none); no second-moment penalty (``_SecondMoments`` is written for
one triangular prototile with five equal children); and a non-convex prototile (the chair's L)
keeps its point inside the kernel of the polygon (the intersection of its edges' half-planes, convex,
and holding the centroid), which is what the linear constraints of ``_feasible_step`` can express.

>>> from pinsym.sampling.systems import system_sampler
>>> moment_kernel_basis(system_sampler("chair")).shape[0]
28
"""

from __future__ import annotations

import math
import os
import time
from types import SimpleNamespace

import numpy as np

from ..progress import progress
from .placements import (LARGE_N_DEFAULTS, MOMENT_DEFAULTS, _compact_json, _feasible_step, _SpectralLoss,
                         _SpikeLoss, check_placements_cost)
from .systems import PLACEMENTS_SCHEMA, SystemSampler, _in_polygon, system_sampler

__all__ = ["SYSTEM_MOMENT_DEFAULTS", "SYSTEM_LARGE_N_DEFAULTS", "moment_map", "moment_kernel_basis",
           "refine_system", "system_patch", "system_placements_document", "system_placements_command"]

_DROPPED = ("mirror", "second", "second_levels")  # see the module docstring
SYSTEM_MOMENT_DEFAULTS = {k: v for k, v in MOMENT_DEFAULTS.items() if k not in _DROPPED}
SYSTEM_LARGE_N_DEFAULTS = {k: v for k, v in LARGE_N_DEFAULTS.items() if k not in _DROPPED}


def _inside(lin, off, poly, pts) -> bool:
    """Whether the points lie strictly inside every edge's half-plane of the polygon mapped by
    x -> lin x + off: inside the polygon if it is convex, inside its kernel (the points that see the
    whole polygon, a convex part of it) if not, so a box whose corners pass lies inside the polygon."""
    img = poly @ lin.T + off
    if np.linalg.det(lin) < 0:
        img = img[::-1]
    e = np.roll(img, -1, axis=0) - img
    for p in pts:
        d = p - img
        if np.any(e[:, 0] * d[:, 1] - e[:, 1] * d[:, 0] < 1e-12):
            return False
    return True


def _patch_tiles(s: SystemSampler, n: int, window, rng):
    """The leaf tiles near ``window`` in one realisation with mean tile area ``window area / n``, as
    pinsym drew them before SAMPLER.md specified the system sampler (numpy's generator, a
    trigonometric angle, the optimiser's floats of ``_from_table``): kept for ``system_patch`` alone,
    the patches the shipped ``placements.json`` files were optimised over, so that ``pinsym
    placements --tiling NAME`` regenerates them byte-identically. ``(a, b, c, d, e, f, C)``, tile i
    being x -> [[a, b], [c, d]] x + (e, f) of configuration C[i]'s prototile."""
    x0, y0, x1, y1 = window
    corners = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    mean_area = float(np.dot(s.frequency, s.area) / s.frequency.sum())
    weight = np.cumsum(s.frequency * s.area)  # the tile under a uniform point: frequency times area
    cfg = int(min(np.searchsorted(weight, rng.random() * weight[-1]), len(weight) - 1))
    size = math.sqrt((x1 - x0) * (y1 - y0) / (n * mean_area))
    theta = rng.uniform(0, 2 * math.pi)
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]]) * size
    poly = s.polygon[cfg]
    # a uniform point of the prototile: rejection in its bounding box
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    while True:
        u = lo + rng.random(2) * (hi - lo)
        if _in_polygon(poly, u):
            break
    lin = rot
    off = np.array([(x0 + x1) / 2, (y0 + y1) / 2]) - lin @ u
    height = 0
    while not _inside(lin, off, s.polygon[cfg], corners):
        ids, slots, cum = s.parents[cfg]
        j = min(int(np.searchsorted(cum, rng.random())), len(cum) - 1)
        k = int(slots[j]); cfg = int(ids[j])
        g = np.linalg.inv(s.child_lin[cfg][k])
        lin, off = lin @ g, off - lin @ g @ s.child_off[cfg][k]
        height += 1
        if height > 200:
            raise ValueError("could not find a supertile containing the window")
    # descend, keeping tiles near the window
    a, b, c, d = (np.array([v]) for v in lin.ravel())
    e, f = np.array([off[0]]), np.array([off[1]])
    C = np.array([cfg])
    radius = max(float(np.max(np.linalg.norm(p - p.mean(axis=0), axis=1))) for p in s.polygon)
    centre = np.array([p.mean(axis=0) for p in s.polygon])
    size = math.sqrt(abs(np.linalg.det(lin)))
    for _ in range(height):
        size /= s.scale
        parts = []
        for q, (slots_lin, slots_off, table) in enumerate(s.by_maps):
            sel = np.flatnonzero(s.map_class[C] == q)
            if len(sel) == 0:
                continue
            pa, pb, pc, pd, pe, pf, pcfg = a[sel], b[sel], c[sel], d[sel], e[sel], f[sel], C[sel]
            for k in range(len(slots_lin)):
                (m00, m01), (m10, m11) = slots_lin[k]
                ox, oy = slots_off[k]
                parts.append((pa * m00 + pb * m10, pa * m01 + pb * m11, pc * m00 + pd * m10, pc * m01 + pd * m11,
                              pa * ox + pb * oy + pe, pc * ox + pd * oy + pf, table[pcfg, k]))
        a, b, c, d, e, f, C = (np.concatenate(col) for col in zip(*parts))
        cx, cy = centre[C, 0], centre[C, 1]
        x, y = a * cx + b * cy + e, c * cx + d * cy + f
        reach = radius * size * 1.0001 + 1e-12
        keep = (x > x0 - reach) & (x < x1 + reach) & (y > y0 - reach) & (y < y1 + reach)
        a, b, c, d, e, f, C = a[keep], b[keep], c[keep], d[keep], e[keep], f[keep], C[keep]
    return a, b, c, d, e, f, C


def system_patch(s: SystemSampler, n: int, seed=None):
    """The leaf tiles meeting the unit square in one realisation with ``n`` tiles per unit area:
    ``(lin (m, 2, 2), off (m, 2), cfg (m,))``, what the placement optimiser moves offsets over."""
    a, b, c, d, e, f, C = _patch_tiles(s, n, (0.0, 0.0, 1.0, 1.0), np.random.default_rng(seed))
    lin = np.stack([np.column_stack([a, b]), np.column_stack([c, d])], axis=1)
    return lin, np.column_stack([e, f]), C


def moment_map(s: SystemSampler) -> np.ndarray:
    """The ``(2 count, 2 count)`` first-moment map A: ``(A delta)_c = sum_k L_k delta_children(c)[k]``."""
    count = len(s.frequency)
    A = np.zeros((2 * count, 2 * count))
    for q, (lin, _, table) in enumerate(s.by_maps):
        for c in np.flatnonzero(s.map_class == q):
            for k in range(len(lin)):
                d = int(table[c, k])
                A[2 * c:2 * c + 2, 2 * d:2 * d + 2] += lin[k]
    return A


def moment_kernel_basis(s: SystemSampler, power: int = 1) -> np.ndarray:
    """An orthonormal basis (columns) of ``ker A^power``, by SVD with a relative tolerance of 1e-9."""
    A = np.linalg.matrix_power(moment_map(s), power)
    _, sv, vt = np.linalg.svd(A)
    rank = int(np.count_nonzero(sv > 1e-9 * max(sv.max(), 1.0)))
    return vt[rank:].T.copy()


def _edge_weights(s: SystemSampler):
    """``(W, w0)`` per configuration: weights ``o @ W[c] + w0[c]`` (one per edge of c's prototile),
    each the distance of offset o inside the edge's line over the prototile's width across it, so
    all are >= 0 exactly on the polygon's kernel (for a triangle: the barycentric weights)."""
    count = len(s.frequency)
    edges = max(len(p) for p in s.polygon)
    W, w0 = np.zeros((count, 2, edges)), np.ones((count, edges))  # padding: a constant weight of 1
    for c in range(count):
        poly = s.polygon[c]
        x, y = poly[:, 0], poly[:, 1]
        sign = 1.0 if np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)) > 0 else -1.0
        for j in range(len(poly)):
            a, b = poly[j], poly[(j + 1) % len(poly)]
            normal = sign * np.array([-(b - a)[1], (b - a)[0]])  # points inwards
            width = float(np.max((poly - a) @ normal))
            W[c, :, j], w0[c, j] = normal / width, -float(a @ normal) / width
    return W, w0


def _losses(s: SystemSampler, params: dict):
    """The pinwheel's spectral and spike losses over the system's patches."""
    shape = SimpleNamespace(count=len(s.frequency))
    spectral = _SpectralLoss(shape, params["points"], 0, params["seed"], params["tau"], params["alpha"],
                             params["smooth"])
    spectral.tiles = [system_patch(s, params["points"], seed=params["seed"] + i) for i in range(params["patches"])]
    spikes = None
    if params.get("spike"):
        spikes = _SpikeLoss(shape, params["spike_points"], 0, params["spike_seed"], params["spike_tau"])
        spikes.tiles = [system_patch(s, params["spike_points"], seed=params["spike_seed"] + i)
                        for i in range(params["spike_patches"])]
    return spectral, spikes


def refine_system(s: SystemSampler, params: dict, start=None, history=None, label="optimising") -> np.ndarray:
    """``moment_refine``'s Adam loop for a system: offsets ``g + K z``, K = ``moment_kernel_basis``,
    from z = 0 (or the projection of ``start``), against the spectral loss plus ``spike`` times the
    spike loss, every step inside the tiles. ``history`` receives ``(loss, low band, radial peak[,
    largest P/N over the spike patches])`` per step. Deterministic."""
    K = moment_kernel_basis(s, params["kernel_power"])
    g = s.offset
    count = len(g)
    W, w0 = _edge_weights(s)
    objective, spikes = _losses(s, params)
    base = np.einsum("cj,cje->ce", g, W) + w0
    D = np.einsum("cjd,cje->ced", K.reshape(count, 2, -1), W).reshape(-1, K.shape[1])
    z = np.zeros(K.shape[1]) if start is None else np.round(K.T @ (np.asarray(start) - g).ravel(), 12)
    m1, m2 = np.zeros_like(z), np.zeros_like(z)
    offsets = lambda z: g + (K @ z).reshape(-1, 2)
    rate, margin = params["rate"], params["margin"]
    for it in progress(range(params["iterations"]), label):
        loss, grad, profile = objective(offsets(z))
        if spikes is not None:
            p3, g3, top = spikes(offsets(z))
            loss, grad = loss + params["spike"] * p3, grad + params["spike"] * g3
        gz = K.T @ grad.ravel()
        m1 = 0.9 * m1 + 0.1 * gz
        m2 = 0.999 * m2 + 0.001 * gz * gz
        step = -rate * (m1 / (1 - 0.9 ** (it + 1))) / (np.sqrt(m2 / (1 - 0.999 ** (it + 1))) + 1e-12)
        z = np.round(_feasible_step(z, step, D, base, margin), 12)
        if history is not None:
            history.append((loss, *objective.summary(profile), *((max(top),) if spikes is not None else ())))
    return offsets(z)


def system_placements_document(s: SystemSampler, optimized: dict, centroid_text: list) -> dict:
    """The ``pinsym.system-placements/1`` document: the centroid offsets exact (the table's own
    strings, field elements of the description), each optimised placement's as 10-digit decimals
    with its parameters and convergence record."""
    doc = {"schema": PLACEMENTS_SCHEMA, "system": s.name, "table_digest": s.digest, "count": len(s.offset),
           "coordinates": "each configuration's prototile frame of the description; offsets[i] is configuration i's",
           "placements": {"centroid": {"rule": "the table's offset: the prototile's centroid", "exact": True,
                                       "offsets": centroid_text}}}
    for name, (offsets, parameters, convergence) in optimized.items():
        doc["placements"][name] = {
            "rule": "pinsym.sampling.system_placements.refine_system: centroid plus a displacement in the kernel of "
                    "the first-moment map, by Adam on the pinwheel's spectral loss"
                    + (" plus its large-N spike loss" if parameters.get("spike") else ""),
            "exact": False, "parameters": parameters, "convergence": convergence,
            "offsets": [[f"{v:.10f}" for v in p] for p in offsets]}
    return doc


def system_placements_command(name, large_n=None, **parameters) -> dict:
    """What ``pinsym placements --tiling NAME`` does: optimise ``optimized`` (``SYSTEM_MOMENT_DEFAULTS``
    overridden by ``parameters``; given ``large_n``, a dict overriding ``SYSTEM_LARGE_N_DEFAULTS``, also
    ``large-n``, continuing from it) and write
    ``placements.json`` into the system's table directory together with its SHA256SUMS, as one unit
    (``update_table_dir``). The same table and parameters give a byte-identical file."""
    from ..reading import parse_json, read_file
    from ..tables.directory import update_table_dir

    stages = [("optimized", {**SYSTEM_MOMENT_DEFAULTS, **parameters})]
    if large_n is not None:
        stages.append(("large-n", {**SYSTEM_LARGE_N_DEFAULTS, **large_n}))
    for stage, params in stages:
        unknown = set(params) - set(SYSTEM_LARGE_N_DEFAULTS)
        if unknown:
            raise ValueError(f"unknown {stage} optimisation parameter(s): {', '.join(sorted(unknown))}")
        check_placements_cost(params["points"], params["patches"], params["iterations"],
                              params.get("spike_points", 0), params.get("spike_patches", 0))
    s = system_sampler(name)
    if s.directory is None:
        raise ValueError(f"{name}: placements are written beside a table; run pinsym enumerate --tiling {name} first")
    table_path = os.path.join(s.directory, "configurations.json")
    rows = parse_json(read_file(table_path), table_path)["configurations"]
    centroid_text = [r["offset"] for r in rows]
    A = moment_map(s)
    t0 = time.perf_counter()
    done, start, last = {}, None, {}
    for stage, params in stages:
        history: list = []
        offsets = refine_system(s, params, start=start, history=history, label=f"optimising {stage} of {s.name}")
        written = np.array([[float(f"{v:.10f}") for v in p] for p in offsets])
        residual = float(np.abs(np.linalg.matrix_power(A, params["kernel_power"]) @ (written - s.offset).ravel()).max())
        record = [[f"{v:.4g}" for v in h] for h in history]
        convergence = {"kernel_dimension": int(moment_kernel_basis(s, params["kernel_power"]).shape[1]),
                       "max_abs_moment_residual": f"{residual:.1e}",
                       ("loss_low_band_peak_largest" if params.get("spike") else "loss_low_band_peak"): record}
        done[stage] = (offsets, params, convergence)
        last[stage] = history[-1] if history else None
        start = written
    text = _compact_json(system_placements_document(s, done, centroid_text))
    update_table_dir(s.directory, {"placements.json": text.encode("utf-8")})
    path = os.path.join(s.directory, "placements.json")
    low = last["optimized"][1] if last["optimized"] else float("nan")
    return {"output": path, "count": len(s.offset), "kernel": done["optimized"][2]["kernel_dimension"],
            "low_band": low, "seconds": time.perf_counter() - t0,
            "message": f"Optimised {len(s.offset)} offsets of {s.name} in the "
                       f"{done['optimized'][2]['kernel_dimension']}-dimensional first-moment kernel by "
                       f"{stages[0][1]['iterations']} spectral steps (patch low band {low:.3f})"
                       + (f", then {stages[1][1]['iterations']} large-n steps" if large_n is not None else "")
                       + f" in {time.perf_counter() - t0:.0f} s; wrote {path} and SHA256SUMS"}
