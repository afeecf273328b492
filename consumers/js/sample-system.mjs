// sample-system.mjs: pinsym's sampler for any tiling system's table (tables/<NAME>/), in
// dependency-free JavaScript (Node >= 18), written from tables/SAMPLER.md section 13 alone. Same
// table files, same seed: the same points in the same order as `pinsym sample --tiling NAME`.
//
//   node consumers/js/sample.mjs N SEED --tiling NAME [--window X0 Y0 X1 Y1] [--placement NAME]
//
// As a module: `sampleSystem(n, seed, {tiling, window, placement, density, order, tables})` returns
// {x, y, roots, words} (`density` a grid, rows of non-negative numbers, row 0 on top: §13.10;
// `order` "path" or "progressive", §13.11); `systemChildOrder(model, offsets)` the digits of §13.11;
// `systemDoubles(tiling, tables)` the doubles of §13.3. Section numbers (§) are SAMPLER.md's.

import { createHash } from "node:crypto";
import { statSync } from "node:fs";
import { join } from "node:path";
import { loadSystemTable, parseQd, TableError } from "./pinsym-system-table.mjs";
import { InputError, parseJsonObject, readRegular } from "./read-input.mjs";
import { add, mul, sub } from "./rational.mjs";
import { DEFAULT_TABLES, Stream, aspectBox, bySize, checkBorder, checkGrid, dbl, densityGrid, down, exact, uniformDirection } from "./sample.mjs";

export const SYSTEM_PLACEMENTS = ["centroid", "optimized", "large-n"];
const MAX_HEIGHT = 200;
const MAX_REALISATIONS = 100;
const MAX_LEVELS = 150;

// §13.2: the doubles nearest cos(2 pi k/n) and sin(2 pi k/n). For every field pinsym supports
// their magnitudes are among these (0, 1/2, 1, sqrt2/2, sqrt3/2, (sqrt5-1)/4, (sqrt5+1)/4,
// sqrt(10-2 sqrt5)/4, sqrt(10+2 sqrt5)/4), so Math.cos, accurate to an ulp or two, picks them.
const MAGNITUDES = [0, 0.5, 1, 0.7071067811865476, 0.8660254037844386, 0.30901699437494745,
  0.8090169943749475, 0.5877852522924731, 0.9510565162951535];
function snap(v) {
  let best = 0;
  for (const m of MAGNITUDES) if (Math.abs(Math.abs(v) - m) < Math.abs(Math.abs(v) - best)) best = m;
  if (Math.abs(Math.abs(v) - best) > 1e-9) throw new TableError(`no listed constant for ${v}`);
  return best === 0 ? 0 : Math.sign(v) * best;
}
export function unitRoots(n) {
  const C = [], S = [];
  for (let k = 0; k < n; k++) {
    C.push(snap(Math.cos((2 * Math.PI * k) / n)));
    S.push(snap(Math.sin((2 * Math.PI * k) / n)));
  }
  return { C, S };
}

// §13.2: an element of Q(z) as the table writes it ("1/2+1/3*z^3"), term by term from 0.
function rational(text) {
  const [p, q = "1"] = text.split("/");
  if (!/^[0-9]+$/.test(p) || !/^[0-9]+$/.test(q)) throw new TableError(`not a rational coefficient: ${JSON.stringify(text)}`);
  return dbl([BigInt(p), BigInt(q)]);
}
export function elementDouble(text, n, roots) {
  let re = 0, im = 0;
  for (const [, sign, term] of text.replace(/ /g, "").matchAll(/([+-]?)([^+-]+)/g)) {
    const power = /^(?:(.+)\*)?z(?:\^(\d+))?$/.exec(term);
    const coeff = power ? power[1] ?? "1" : term;
    const k = power ? Number(power[2] ?? 1) : 0;
    let q = rational(coeff);
    if (sign === "-") q = -q;
    re = re + q * roots.C[k % n];
    im = im + q * roots.S[k % n];
  }
  return [re, im];
}

const SUPPORTED = { 3: 1, 4: 1, 6: 1, 5: 5, 10: 5, 8: 2, 12: 3 };

// §13.3: the doubles of one table, and its placements' offsets (§13.4).
const cache = new Map();
export function systemDoubles(tiling, tables = DEFAULT_TABLES) {
  const dir = join(tables, tiling);
  if (cache.has(dir)) return cache.get(dir);
  // SHA256SUMS, canonical form, children, frequencies: as pinsym checks
  const { table: t, file, bytes } = loadSystemTable(dir);
  const sys = t.system, n = sys.field, d = SUPPORTED[n], roots = unitRoots(n);
  const names = sys.prototiles.map((p) => p.name);
  const protos = sys.prototiles.map((p) => {
    const corners = p.points.map(([, x]) => elementDouble(x, n, roots));
    let s = 0;
    corners.forEach(([xa, ya], j) => {
      const [xb, yb] = corners[(j + 1) % corners.length];
      s = s + (xa * yb - xb * ya);
    });
    return { corners, orient: s > 0 ? 1 : -1, area: Math.abs(s) / 2, ...slotMaps(sys.substitution[p.name]) };
  });
  // One set of slot maps (§13.3): M_k, o_k, their inverses N_k, t_k, and the children's prototiles.
  function slotMaps(kids) {
    const lin = [], off = [], invLin = [], invOff = [], tile = [];
    kids.forEach((kid) => {
      const [wr, wi] = elementDouble(kid.linear, n, roots);
      const m = kid.reflect ? [wr, wi, wi, -wr] : [wr, -wi, wi, wr];
      const [o0, o1] = elementDouble(kid.offset, n, roots);
      const det = m[0] * m[3] - m[1] * m[2];
      const [n00, n01, n10, n11] = [m[3] / det, -m[1] / det, -m[2] / det, m[0] / det];
      lin.push(m); off.push([o0, o1]); invLin.push([n00, n01, n10, n11]);
      invOff.push([-(n00 * o0 + n01 * o1), -(n10 * o0 + n11 * o1)]);
      tile.push(names.indexOf(kid.tile));
    });
    return { lin, off, invLin, invOff, tile };
  }
  const rows = t.configurations;
  const proto = rows.map((r) => names.indexOf(r.prototile));
  // §13.3: a configuration's children are placed by its own child_maps where the table lists them
  const maps = rows.map((r, c) => {
    if (!r.child_maps) return protos[proto[c]];
    const kids = r.child_maps.map((m, k) => ({ ...m, tile: sys.substitution[r.prototile][k].tile }));
    return slotMaps(kids);
  });
  const frequency = rows.map((r) => {
    const [a, b] = parseQd(r.frequency, d, `configuration ${r.id}: frequency`);
    return dbl(a) + dbl(b) * Math.sqrt(d);
  });
  const start = [];
  let total = 0, fsum = 0;
  rows.forEach((r, c) => {
    total = total + frequency[c] * protos[proto[c]].area;
    fsum = fsum + frequency[c];
    start.push(total);
  });
  const parents = rows.map(() => ({ ids: [], slots: [], cum: [] }));
  rows.forEach((r, p) => r.children.forEach((c, k) => { parents[c].ids.push(p); parents[c].slots.push(k); }));
  parents.forEach((P, c) => {
    if (P.ids.length === 0) throw new TableError(`${file}: configuration ${c} is no tile's child`);
    let acc = 0;
    for (const p of P.ids) { acc = acc + frequency[p]; P.cum.push(acc); }
  });
  // §13.10: each (parent p, slot k)'s place in its child's parent list: P_(j-1) and P_last
  const rankPrev = rows.map((r) => r.children.map(() => 0)), rankTotal = rows.map((r) => r.children.map(() => 1));
  parents.forEach((P) => P.ids.forEach((p, j) => {
    rankPrev[p][P.slots[j]] = j ? P.cum[j - 1] : 0;
    rankTotal[p][P.slots[j]] = P.cum[P.cum.length - 1];
  }));
  const [fa, fb] = parseQd(t.area_factor, d, "area_factor");
  const model = {
    name: sys.name, dir, protos, proto, maps, reflected: rows.map((r) => r.reflected), children: rows.map((r) => r.children),
    frequency, start, parents, meanArea: total / fsum, roots, n, areaFactor: dbl(fa) + dbl(fb) * Math.sqrt(d), rankPrev, rankTotal,
    centroid: rows.map((r) => elementDouble(r.offset, n, roots)),
    digest: createHash("sha256").update(bytes).digest("hex"),
  };
  cache.set(dir, model);
  return model;
}

export function systemOffsets(model, placement) {
  if (!SYSTEM_PLACEMENTS.includes(placement)) {
    throw new RangeError(`placement ${JSON.stringify(placement)} is not available for ${model.name}; choose one of ${SYSTEM_PLACEMENTS.join(", ")}`);
  }
  if (placement === "centroid") return model.centroid;
  const path = join(model.dir, "placements.json");
  let doc;
  try { doc = parseJsonObject(readRegular(path), path).doc; } catch (error) {
    if (!(error instanceof InputError)) throw error;
    throw new TableError(`no optimised placement for ${model.name}: ${error.message}`);
  }
  if (doc.schema !== "pinsym.system-placements/1") throw new TableError(`${path} is not a pinsym.system-placements/1 file`);
  if (doc.table_digest !== model.digest) throw new TableError(`${path} was computed for another table`);
  const given = doc.placements?.[placement]?.offsets;
  if (!Array.isArray(given) || given.length !== model.proto.length) throw new TableError(`${path} has no ${placement} placement`);
  return given.map((p) => p.map((v) => Number(v)));
}

// §13.11: digit[c][k], slot k's place in c's progressive order (section 4's rule on c's own slot
// maps), exactly, on the doubles of the maps and offsets taken as rationals.
export function systemChildOrder(model, offsets) {
  const ex = offsets.map((p) => p.map(exact));
  const d2 = (p, q) => { const dx = sub(p[0], q[0]), dy = sub(p[1], q[1]); return add(mul(dx, dx), mul(dy, dy)); };
  const less = (x, y) => x[0] * y[1] < y[0] * x[1];
  return model.maps.map((maps, c) => {
    const q = maps.lin.map((m, k) => {
      const p = ex[model.children[c][k]], o = maps.off[k].map(exact), M = m.map(exact);
      return [add(add(mul(M[0], p[0]), mul(M[1], p[1])), o[0]), add(add(mul(M[2], p[0]), mul(M[3], p[1])), o[1])];
    });
    const K = q.length, digit = new Array(K).fill(-1);
    let first = 0;
    for (let k = 1; k < K; k++) if (less(d2(q[k], ex[c]), d2(q[first], ex[c]))) first = k;
    digit[first] = 0;
    for (let step = 1; step < K; step++) {
      let best = -1, bestScore = null;
      for (let k = 0; k < K; k++) {
        if (digit[k] >= 0) continue;
        let score = null;
        for (let j = 0; j < K; j++) if (digit[j] >= 0) { const s = d2(q[k], q[j]); if (score === null || less(s, score)) score = s; }
        if (best < 0 || less(bestScore, score)) { best = k; bestScore = score; }
      }
      digit[best] = step;
    }
    return digit;
  });
}

// ---------------------------------------------------------------------------------------------
// One realisation (§13.5 - §13.7).

// The least index whose cumulative weight exceeds z (the last if none does).
function pick(cum, z) {
  for (let i = 0; i < cum.length; i++) if (cum[i] > z) return i;
  return cum.length - 1;
}
const apply = (F, x, y) => [(F[0] * x + F[1] * y) + F[4], (F[2] * x + F[3] * y) + F[5]];

function inPolygon(corners, ux, uy) {
  let count = 0;
  corners.forEach(([px, py], j) => {
    const [qx, qy] = corners[(j + 1) % corners.length];
    if ((py > uy) !== (qy > uy) && ux < px + ((uy - py) * (qx - px)) / (qy - py)) count++;
  });
  return count % 2 === 1;
}

function contains(proto, F, [x0, y0, x1, y1]) {
  const det = F[0] * F[3] - F[1] * F[2];
  const g = proto.orient * (det > 0 ? 1 : -1), margin = 1e-9 * Math.abs(det);
  const V = proto.corners.map(([px, py]) => apply(F, px, py));
  for (const [wx, wy] of [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]) {
    for (let j = 0; j < V.length; j++) {
      const [px, py] = V[j], [qx, qy] = V[(j + 1) % V.length];
      if (!(g * ((qx - px) * (wy - py) - (qy - py) * (wx - px)) > margin)) return false;
    }
  }
  return true;
}

function drawRoot(model, stream, sigma, window, minHeight = 0) {
  const [x0, y0, x1, y1] = window;
  let cfg = pick(model.start, stream.uniform() * model.start[model.start.length - 1]);
  const [co, si] = uniformDirection(stream);
  let proto = model.protos[model.proto[cfg]];
  const xs = proto.corners.map((p) => p[0]), ys = proto.corners.map((p) => p[1]);
  const lx = Math.min(...xs), ly = Math.min(...ys), hx = Math.max(...xs), hy = Math.max(...ys);
  let ux, uy;
  do {
    ux = lx + stream.uniform() * (hx - lx);
    uy = ly + stream.uniform() * (hy - ly);
  } while (!inPolygon(proto.corners, ux, uy));
  const [a, b, c, d] = model.reflected[cfg]
    ? [sigma * co, sigma * si, sigma * si, -(sigma * co)]
    : [sigma * co, -(sigma * si), sigma * si, sigma * co];
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  let F = [a, b, c, d, cx - (a * ux + b * uy), cy - (c * ux + d * uy)];
  const trace = { start_cfg: cfg, direction: [co, si], point: [ux, uy], start_map: F.slice(), slots: [] };
  let height = 0;
  while (height < minHeight || !contains(proto, F, window)) {
    if (height >= MAX_HEIGHT) throw new RangeError(`no supertile within ${MAX_HEIGHT} levels contains the window`);
    const P = model.parents[cfg];
    const j = pick(P.cum, stream.uniform() * P.cum[P.cum.length - 1]);
    const k = P.slots[j];
    cfg = P.ids[j];
    proto = model.protos[model.proto[cfg]];
    const [n00, n01, n10, n11] = model.maps[cfg].invLin[k], [t0, t1] = model.maps[cfg].invOff[k];
    const [fa, fb, fc, fd, fe, ff] = F;
    F = [fa * n00 + fb * n10, fa * n01 + fb * n11, fc * n00 + fd * n10, fc * n01 + fd * n11,
      fe + (fa * t0 + fb * t1), ff + (fc * t0 + fd * t1)];
    height++;
    trace.slots.push(k);
  }
  Object.assign(trace, { height, root_cfg: cfg, root_map: F.slice() });
  return { F, cfg, height, trace };
}

// The children of the tiles whose box meets the window, in path order (by parent, then slot);
// under a density (tiles with a rank) each child's rank (§13.10).
function subdivide(model, tiles, [x0, y0, x1, y1]) {
  const out = [];
  tiles.forEach(({ F, cfg, rank }, parent) => {
    const maps = model.maps[cfg];
    maps.lin.forEach(([m00, m01, m10, m11], k) => {
      const [o0, o1] = maps.off[k];
      const G = [F[0] * m00 + F[1] * m10, F[0] * m01 + F[1] * m11, F[2] * m00 + F[3] * m10, F[2] * m01 + F[3] * m11,
        (F[0] * o0 + F[1] * o1) + F[4], (F[2] * o0 + F[3] * o1) + F[5]];
      let lx = Infinity, ly = Infinity, hx = -Infinity, hy = -Infinity;
      for (const [px, py] of model.protos[maps.tile[k]].corners) {
        const [x, y] = apply(G, px, py);
        lx = Math.min(lx, x); hx = Math.max(hx, x); ly = Math.min(ly, y); hy = Math.max(hy, y);
      }
      if (!(hx >= x0 && lx <= x1 && hy >= y0 && ly <= y1)) return;
      if (rank === undefined) out.push({ F: G, cfg: model.children[cfg][k], parent, slot: k });
      else {
        const r = (model.rankPrev[cfg][k] + model.frequency[cfg] * rank) / model.rankTotal[cfg][k];
        out.push({ F: G, cfg: model.children[cfg][k], rank: r });
      }
    });
  });
  return out;
}

// Positions of the `count` smallest values; equal values by position, the later first if laterFirst.
function smallest(values, count, laterFirst) {
  const sorted = Float64Array.from(values).sort();
  const threshold = sorted[count - 1];
  const cand = [];
  values.forEach((v, i) => { if (v <= threshold) cand.push(i); });
  cand.sort((i, j) => values[i] - values[j] || (laterFirst ? j - i : i - j));
  return cand.slice(0, count);
}

function reflect(v, lo, hi) {
  const v1 = v < lo ? 2 * lo - v : v;
  const v2 = v1 >= hi ? down(2 * hi - v1) : v1;
  return Math.min(Math.max(v2, lo), down(hi));
}

function realisation(model, offsets, n, window, stream, digits = null) {
  const [x0, y0, x1, y1] = window;
  const sigma = Math.sqrt((((x1 - x0) * (y1 - y0)) / n) / model.meanArea);
  const root = drawRoot(model, stream, sigma, window);
  let tiles = [{ F: root.F, cfg: root.cfg, place: 0 }];
  for (let l = 0; l < root.height; l++) {
    const parents = tiles;
    tiles = subdivide(model, tiles, window);
    if (digits) {  // §13.11: each child's place in its level's progressive order, sorted by (digit / K, parent's place)
      const key = tiles.map((t) => [digits[parents[t.parent].cfg][t.slot] / digits[parents[t.parent].cfg].length, parents[t.parent].place]);
      const order = tiles.map((_, i) => i);
      order.sort((i, j) => key[i][0] - key[j][0] || key[i][1] - key[j][1]);
      order.forEach((i, p) => { tiles[i].place = p; });
    }
  }
  const x = [], y = [], inside = [];
  for (const { F, cfg } of tiles) {
    const [px, py] = apply(F, offsets[cfg][0], offsets[cfg][1]);
    x.push(px); y.push(py);
    inside.push(px >= x0 && px < x1 && py >= y0 && py < y1);
  }
  const m = inside.filter(Boolean).length;
  if (m > n) {
    const idx = inside.flatMap((v, i) => (v ? [i] : []));
    const depth = idx.map((i) => Math.min(Math.min(x[i] - x0, x1 - x[i]), Math.min(y[i] - y0, y1 - y[i])));
    for (const j of smallest(depth, m - n, true)) inside[idx[j]] = false;
  } else if (m < n) {
    const idx = inside.flatMap((v, i) => (v ? [] : [i]));
    if (idx.length < n - m) return { root };
    const gap = idx.map((i) => Math.max(Math.max(x0 - x[i], x[i] - x1), Math.max(y0 - y[i], y[i] - y1)));
    for (const j of smallest(gap, n - m, false)) {
      const i = idx[j];
      x[i] = reflect(x[i], x0, x1);
      y[i] = reflect(y[i], y0, y1);
      inside[i] = true;
    }
  }
  const keep = inside.flatMap((v, i) => (v ? [i] : []));
  if (digits) keep.sort((i, j) => tiles[i].place - tiles[j].place);
  return { root, x: Float64Array.from(keep, (i) => x[i]), y: Float64Array.from(keep, (i) => y[i]) };
}

// §13.10: a density, the pinwheel's rule (§9) with the area factor for 5; every present tile examined.
function densityRealisation(model, offsets, n, window, stream, density) {
  const [x0, y0, x1, y1] = window;
  const { mean, rho } = densityGrid(density, window);
  const Lambda = (mean * ((x1 - x0) * (y1 - y0))) / n, M = n / mean;
  const P = [1];
  for (let l = 0; l <= MAX_LEVELS; l++) P.push(P[l] * model.areaFactor);
  if (!(M <= P[MAX_LEVELS])) throw new RangeError(`density's peak is more than ${model.areaFactor}^${MAX_LEVELS} times its mean`);
  let c = 0;
  while (!(P[c] >= M)) c++;
  const L = 1 + c;
  const root = drawRoot(model, stream, Math.sqrt(Lambda / model.meanArea), window, L);
  const rank0 = stream.uniform();
  root.trace.root_rank = rank0;
  const x = [], y = [];
  let tiles = [{ F: root.F, cfg: root.cfg, rank: rank0 }];
  for (let l = root.height; l >= 0; l--) {
    if (l <= L) {
      for (const { F, cfg, rank } of tiles) {
        const [px, py] = apply(F, offsets[cfg][0], offsets[cfg][1]);
        if (!(px >= x0 && px < x1 && py >= y0 && py < y1)) continue;
        const g = rho(px, py), v = g * P[l];
        if (v <= 1 && (g * P[l + 1] > 1 || l === L) && rank < v) { x.push(px); y.push(py); }
      }
    }
    if (l > 0) tiles = subdivide(model, tiles, window);
  }
  return { root, x: Float64Array.from(x), y: Float64Array.from(y) };
}

const digitCache = new Map();
function childOrder(model, offsets) {
  const key = `${model.dir}\n${JSON.stringify(offsets)}`;
  if (!digitCache.has(key)) digitCache.set(key, systemChildOrder(model, offsets));
  return digitCache.get(key);
}

function isFile(path) {
  try { return statSync(path).isFile(); } catch { return false; }
}

// sampleSystem(n, seed, {tiling, window, placement, tables}) -> {x, y, roots, words}
export function sampleSystem(n, seed, { tiling, window = null, placement = "auto", density = null, order = "path", tables = DEFAULT_TABLES } = {}) {
  if (order !== "path" && order !== "progressive") throw new RangeError(`order must be path or progressive, not ${JSON.stringify(order)}`);
  if (density != null && order !== "path") throw new RangeError("a density sample comes in path order (§13.10)");
  if (!Number.isInteger(n) || n < 1 || n > 1e8) throw new RangeError("n must be an integer, 1 <= n <= 10^8");
  const s = BigInt(seed);
  if (s < 0n || s >= 1n << 64n) throw new RangeError("seed must be an integer, 0 <= seed < 2^64");
  // §13.10: a density's window is the one given, else the box of its grid's aspect
  const given = window;
  window = window ?? [0, 0, 1, 1];
  checkBorder(n, window);
  const model = systemDoubles(tiling, tables);
  // §13.1: "auto" is the pinwheel's rule where the directory has a placements.json, else centroid
  if (placement === "auto") placement = isFile(join(model.dir, "placements.json")) ? bySize(n) : "centroid";
  const offsets = systemOffsets(model, placement);
  const stream = new Stream(s), roots = [];
  if (density != null) {
    const r = densityRealisation(model, offsets, n, given ?? aspectBox(checkGrid(density)), stream, density);
    return { x: r.x, y: r.y, roots: [r.root.trace], words: stream.words };
  }
  for (let attempt = 0; attempt < MAX_REALISATIONS; attempt++) {
    const r = realisation(model, offsets, n, window, stream, order === "progressive" ? childOrder(model, offsets) : null);
    roots.push(r.root.trace);
    if (r.x) return { x: r.x, y: r.y, roots, words: stream.words };
  }
  throw new RangeError(`n = ${n} is too small for a realisation of ${model.name}`);
}
