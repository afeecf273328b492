// sample.mjs: pinsym's point sampler in dependency-free JavaScript (Node >= 18), written from
// tables/SAMPLER.md alone. Same table files, same seed: the same points in the same order as
// `pinsym sample` (bit for bit in practice; the spec fixes every floating-point operation).
//
//   node consumers/js/sample.mjs N SEED [--window X0 Y0 X1 Y1] [--placement NAME] > points.txt
//   node consumers/js/sample.mjs N SEED --tiling NAME [--window ...] [--placement NAME] [--order path|progressive]   (§13: sample-system.mjs)
//
// prints one point per line, `x y`, each coordinate as C's %.17g (pinsym's .txt format). As a
// module: `sample(n, seed, {window, placement, density, tables, table})` returns {x, y}
// Float64Arrays; `density` is a grid (rows of non-negative numbers, row 0 at the top), SAMPLER.md
// section 9; `tables` the directory of placements.json, `table` the pinwheel's pinsym.system/1
// table (default: tables/pinwheel/configurations.json), read in the paper's numbering (§3,
// pinwheel-view.mjs).
// Section numbers below (§) are SAMPLER.md's.

import { readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";
import { loadPinwheel, loadPlacements, TableError } from "./pinwheel-view.mjs";
import { rat, mul, sub, add } from "./rational.mjs";

const HERE = dirname(fileURLToPath(import.meta.url));
export const DEFAULT_TABLES = join(HERE, "..", "..", "tables");
export const PINWHEEL_TABLE = join("pinwheel", "configurations.json");  // in the tables directory
export const PLACEMENTS = ["optimized", "large-n", "centroid", "fixed-point", "vertex"];

// ---------------------------------------------------------------------------------------------
// Exact rationals <-> doubles (§1).

const TWO64 = 1n << 64n;
const M64 = TWO64 - 1n;

// dbl(q): the double nearest the rational [n, d] (d > 0), ties to even.
export function dbl([n, d]) {
  const neg = n < 0n;
  if (neg) n = -n;
  if (n === 0n) return 0;
  if (n < 2n ** 53n && d < 2n ** 53n) return (neg ? -1 : 1) * (Number(n) / Number(d));
  // scale so that the integer quotient has at least 55 bits, then round by hand
  const bits = (x) => x.toString(2).length;
  let shift = 55 - (bits(n) - bits(d));
  let num = shift >= 0 ? n << BigInt(shift) : n;
  let den = shift >= 0 ? d : d << BigInt(-shift);
  let qt = num / den;
  const sticky = num % den !== 0n;
  // keep 53 significant bits (subnormals do not arise here)
  const extra = bits(qt) - 53;
  const low = qt & ((1n << BigInt(extra)) - 1n);
  qt >>= BigInt(extra);
  const half = 1n << BigInt(extra - 1);
  if (low > half || (low === half && (sticky || (qt & 1n))) ) qt += 1n;
  const value = Number(qt) * 2 ** (extra - shift);
  return neg ? -value : value;
}

// The exact rational value of a finite double.
export function exact(v) {
  if (v === 0) return [0n, 1n];
  const view = new DataView(new ArrayBuffer(8));
  view.setFloat64(0, v);
  const hi = view.getUint32(0), lo = view.getUint32(4);
  const sign = hi >>> 31 ? -1n : 1n;
  const ex = (hi >>> 20) & 0x7ff;
  let mant = (BigInt(hi & 0xfffff) << 32n) | BigInt(lo);
  let e2;
  if (ex === 0) e2 = -1074; else { mant |= 1n << 52n; e2 = ex - 1075; }
  return e2 >= 0 ? rat(sign * (mant << BigInt(e2)), 1n) : rat(sign * mant, 1n << BigInt(-e2));
}

// down(z): the largest double below z (§8.4).
const F64 = new Float64Array(1);
const U64 = new BigUint64Array(F64.buffer);
export function down(z) {
  if (z === 0) return -Number.MIN_VALUE;
  F64[0] = z;
  U64[0] = z > 0 ? U64[0] - 1n : U64[0] + 1n;
  return F64[0];
}

// ---------------------------------------------------------------------------------------------
// The random stream, SplitMix64 (§5).

const GAMMA = 0x9e3779b97f4a7c15n;

export class Stream {
  constructor(seed) {
    this.s = BigInt.asUintN(64, BigInt(seed));
    this.words = 0;
  }
  word() {
    this.s = (this.s + GAMMA) & M64;
    let z = this.s;
    z = ((z ^ (z >> 30n)) * 0xbf58476d1ce4e5b9n) & M64;
    z = ((z ^ (z >> 27n)) * 0x94d049bb133111ebn) & M64;
    this.words++;
    return z ^ (z >> 31n);
  }
  uniform() { return Number(this.word() >> 11n) * 2 ** -53; }
  below(m) {
    m = BigInt(m);
    const limit = TWO64 - (TWO64 % m);
    let w;
    do w = this.word(); while (w >= limit);
    return w % m;
  }
}

// The least index i with weights[0] + ... + weights[i] > z (integers).
function pick(weights, z) {
  let total = 0n;
  for (let i = 0; i < weights.length; i++) {
    total += BigInt(weights[i]);
    if (total > z) return i;
  }
  throw new Error("pick: z beyond the total weight");
}

// ---------------------------------------------------------------------------------------------
// Numbers from the table (§3), rank digits (§4), subtree tables (§6). Built once per placement.

const cache = new Map();

function loadModel(tablesDir, tablePath) {
  const at = `${tablesDir}\0${tablePath}`;
  if (cache.has(at)) return cache.get(at);
  const table = loadPinwheel(tablePath);
  const { prototile: P, maps, frequency } = table.exact;
  const count = table.count;
  const corner = (k) => P[k].map(dbl);
  const A = corner("A"), B = corner("B"), C = corner("C");
  // alpha = dbl(|cross(A - C, B - C)| / 2), exactly
  const cr = sub(mul(sub(P.A[0], P.C[0]), sub(P.B[1], P.C[1])), mul(sub(P.A[1], P.C[1]), sub(P.B[0], P.C[0])));
  const alpha = dbl(rat(cr[0] < 0n ? -cr[0] : cr[0], cr[1] * 2n));
  // child maps M_k, o_k and inverses N_k = M_k^-1, t_k = -(N_k o_k), exactly, then dbl
  const M = [], O = [], N = [], T = [];
  for (const { m, o } of maps) {
    M.push([dbl(m[0][0]), dbl(m[0][1]), dbl(m[1][0]), dbl(m[1][1])]);
    O.push([dbl(o[0]), dbl(o[1])]);
    const det = sub(mul(m[0][0], m[1][1]), mul(m[0][1], m[1][0]));
    const inv = (x) => rat(x[0] * det[1], x[1] * det[0]);
    const n = [inv(m[1][1]), inv([-m[0][1][0], m[0][1][1]]), inv([-m[1][0][0], m[1][0][1]]), inv(m[0][0])];
    const t0 = add(mul(n[0], o[0]), mul(n[1], o[1])), t1 = add(mul(n[2], o[0]), mul(n[3], o[1]));
    N.push(n.map(dbl));
    T.push([dbl([-t0[0], t0[1]]), dbl([-t1[0], t1[1]])]);
  }
  const children = table.configurations.map((c) => c.children);
  const plus = table.configurations.map((c) => c.chirality === "+");
  // integer weights W[c] = frequency[c] * D, D = lcm of the denominators
  const gcd = (a, b) => { while (b) [a, b] = [b, a % b]; return a; };
  let D = 1n;
  for (const f of frequency) D = (D / gcd(D, f[1])) * f[1];
  const W = frequency.map((f) => (f[0] * D) / f[1]);
  // parents of c: (p, k) with children[p][k] == c, increasing p then k, weighted W[p]
  const parents = Array.from({ length: count }, () => []);
  const parentWeights = Array.from({ length: count }, () => []);
  for (let p = 0; p < count; p++) for (let k = 0; k < 5; k++) {
    parents[children[p][k]].push([p, k]);
    parentWeights[children[p][k]].push(W[p]);
  }
  const model = { tablesDir, table, count, A, B, C, alpha, M, O, N, T, children, plus, D, W, parents, parentWeights, placements: new Map() };
  cache.set(at, model);
  return model;
}

// Offsets as doubles for a placement (§3).
function offsetsFor(model, name) {
  const { table, count, tablesDir } = model;
  const { prototile: P, maps } = table.exact;
  if (name === "optimized" || name === "large-n") {
    loadPlacements(join(tablesDir, "placements.json"), table); // refuses another table's offsets
    const doc = JSON.parse(readFileSync(join(tablesDir, "placements.json"), "utf-8"));
    if (!doc.placements[name]) throw new RangeError(`placements.json has no ${name} placement`);
    return doc.placements[name].offsets.map(([x, y]) => [Number(x), Number(y)]);
  }
  let point;
  if (name === "centroid") point = [0, 1].map((i) => mul(add(add(P.A[i], P.B[i]), P.C[i]), [1n, 3n]));
  else if (name === "fixed-point") {
    // (I - M_2)^-1 o_2, exactly
    const { m, o } = maps[2];
    const a = sub([1n, 1n], m[0][0]), b = [-m[0][1][0], m[0][1][1]], c = [-m[1][0][0], m[1][0][1]], d = sub([1n, 1n], m[1][1]);
    const det = sub(mul(a, d), mul(b, c));
    const div = (x) => rat(x[0] * det[1], x[1] * det[0]);
    point = [div(sub(mul(d, o[0]), mul(b, o[1]))), div(sub(mul(a, o[1]), mul(c, o[0])))];
  } else if (name === "vertex") point = P.A;
  else throw new RangeError(`placement must be one of ${PLACEMENTS.join(", ")}, not ${JSON.stringify(name)}`);
  const p = point.map(dbl);
  return Array.from({ length: count }, () => p.slice());
}

// Rank digits (§4), in exact arithmetic on the offsets' doubles.
function rankDigits(model, offsets) {
  const { table, count, children } = model;
  const { maps } = table.exact;
  const ex = offsets.map((p) => p.map(exact));
  const d2 = (p, q) => { const dx = sub(p[0], q[0]), dy = sub(p[1], q[1]); return add(mul(dx, dx), mul(dy, dy)); };
  const less = (x, y) => x[0] * y[1] < y[0] * x[1];
  const digits = [];
  for (let c = 0; c < count; c++) {
    const q = maps.map(({ m, o }, k) => {
      const p = ex[children[c][k]];
      return [add(add(mul(m[0][0], p[0]), mul(m[0][1], p[1])), o[0]), add(add(mul(m[1][0], p[0]), mul(m[1][1], p[1])), o[1])];
    });
    const digit = [-1, -1, -1, -1, -1];
    let first = 0;
    for (let k = 1; k < 5; k++) if (less(d2(q[k], ex[c]), d2(q[first], ex[c]))) first = k;
    digit[first] = 0;
    for (let step = 1; step < 5; step++) {
      let best = -1, bestScore = null;
      for (let k = 0; k < 5; k++) {
        if (digit[k] >= 0) continue;
        let score = null;
        for (let j = 0; j < 5; j++) if (digit[j] >= 0) { const s = d2(q[k], q[j]); if (score === null || less(s, score)) score = s; }
        if (best < 0 || less(bestScore, score)) { best = k; bestScore = score; }
      }
      digit[best] = step;
    }
    digits.push(digit);
  }
  return digits;
}

// child(F, k) into out (§6): [a, b, c, d, e, f].
function childMap(model, F, k, out) {
  const m = model.M[k], o = model.O[k];
  const a = F[0], b = F[1], c = F[2], d = F[3], e = F[4], f = F[5];
  out[0] = a * m[0] + b * m[2];
  out[1] = a * m[1] + b * m[3];
  out[2] = c * m[0] + d * m[2];
  out[3] = c * m[1] + d * m[3];
  out[4] = (a * o[0] + b * o[1]) + e;
  out[5] = (c * o[0] + d * o[1]) + f;
  return out;
}

// Subtree tables (§6): per configuration, the depth-j descendants' points q, indexed by key K.
function subtreeTables(model, offsets, digits, depth) {
  const size = 5 ** depth;
  const qx = Array.from({ length: model.count }, () => new Float64Array(size));
  const qy = Array.from({ length: model.count }, () => new Float64Array(size));
  for (let c = 0; c < model.count; c++) {
    const walk = (G, cfg, j, key, scale) => {
      if (j === depth) {
        const p = offsets[cfg];
        qx[c][key] = (G[0] * p[0] + G[1] * p[1]) + G[4];
        qy[c][key] = (G[2] * p[0] + G[3] * p[1]) + G[5];
        return;
      }
      for (let k = 0; k < 5; k++) {
        walk(childMap(model, G, k, new Array(6)), model.children[cfg][k], j + 1, key + digits[cfg][k] * scale, scale * 5);
      }
    };
    walk([1, 0, 0, 1, 0, 0], c, 0, 0, 1);
  }
  return { qx, qy };
}

function placementData(model, name) {
  if (!model.placements.has(name)) {
    const offsets = offsetsFor(model, name);
    const digits = rankDigits(model, offsets);
    model.placements.set(name, { offsets, digits, tables: new Map() });
  }
  return model.placements.get(name);
}

function subtrees(model, pd, depth) {
  if (!pd.tables.has(depth)) pd.tables.set(depth, subtreeTables(model, pd.offsets, pd.digits, depth));
  return pd.tables.get(depth);
}

// ---------------------------------------------------------------------------------------------
// The root (§7).

const MAX_HEIGHT = 200;

function drawRoot(model, stream, Lambda, H0, window) {
  const [x0, y0, x1, y1] = window;
  const { A, B, C } = model;
  const cfg0 = pick(model.W, stream.below(model.D));
  const [co, si] = uniformDirection(stream);
  let a = stream.uniform(), b = stream.uniform();
  if (a + b > 1) { a = 1 - a; b = 1 - b; }
  const ux = (C[0] + a * (A[0] - C[0])) + b * (B[0] - C[0]);
  const uy = (C[1] + a * (A[1] - C[1])) + b * (B[1] - C[1]);
  const sigma = Math.sqrt(Lambda / model.alpha);
  const F = model.plus[cfg0]
    ? [sigma * co, -(sigma * si), sigma * si, sigma * co, 0, 0]
    : [sigma * co, sigma * si, sigma * si, -(sigma * co), 0, 0];
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  F[4] = cx - (F[0] * ux + F[1] * uy);
  F[5] = cy - (F[2] * ux + F[3] * uy);
  const info = { start_cfg: cfg0, direction: [co, si], point: [a, b], start_map: F.slice(), slots: [] };
  let cfg = cfg0, height = 0;
  const corners = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
  const contains = () => {
    const V = [A, B, C].map((p) => [(F[0] * p[0] + F[1] * p[1]) + F[4], (F[2] * p[0] + F[3] * p[1]) + F[5]]);
    const cross = (P, Q, w) => (Q[0] - P[0]) * (w[1] - P[1]) - (Q[1] - P[1]) * (w[0] - P[0]);
    const s = cross(V[0], V[1], V[2]);
    const g = s > 0 ? 1 : -1, m = 1e-9 * Math.abs(s);
    for (const w of corners) for (const [P, Q] of [[V[0], V[1]], [V[1], V[2]], [V[2], V[0]]]) {
      if (!(g * cross(P, Q, w) > m)) return false;
    }
    return true;
  };
  while (height < H0 || !contains()) {
    if (height >= MAX_HEIGHT) throw new Error(`no root within ${MAX_HEIGHT} levels`);
    const [p, k] = model.parents[cfg][pick(model.parentWeights[cfg], stream.below(5n * model.W[cfg]))];
    const n = model.N[k], t = model.T[k];
    const [a_, b_, c_, d_, e_, f_] = F;
    F[4] = e_ + (a_ * t[0] + b_ * t[1]);
    F[5] = f_ + (c_ * t[0] + d_ * t[1]);
    F[0] = a_ * n[0] + b_ * n[2];
    F[1] = a_ * n[1] + b_ * n[3];
    F[2] = c_ * n[0] + d_ * n[2];
    F[3] = c_ * n[1] + d_ * n[3];
    cfg = p;
    height++;
    info.slots.push(k);
  }
  const rank = stream.uniform();
  Object.assign(info, { height, root_cfg: cfg, root_map: F.slice(), root_rank: rank });
  return { F, cfg, height, rank, info };
}

// box(F) meets the window (§6).
function meets(F, model, window) {
  const { A, B, C } = model;
  const ax = (F[0] * A[0] + F[1] * A[1]) + F[4], ay = (F[2] * A[0] + F[3] * A[1]) + F[5];
  const bx = (F[0] * B[0] + F[1] * B[1]) + F[4], by = (F[2] * B[0] + F[3] * B[1]) + F[5];
  const cx = (F[0] * C[0] + F[1] * C[1]) + F[4], cy = (F[2] * C[0] + F[3] * C[1]) + F[5];
  const lx = Math.min(ax, bx, cx), hx = Math.max(ax, bx, cx);
  const ly = Math.min(ay, by, cy), hy = Math.max(ay, by, cy);
  return hx >= window[0] && lx <= window[2] && hy >= window[1] && ly <= window[3];
}

// ---------------------------------------------------------------------------------------------
// Uniform sampling (§8).

const MAX_REALISATIONS = 100;

function sampleUniform(model, pd, n, stream, window) {
  const [x0, y0, x1, y1] = window;
  const E = 4;
  const { qx, qy } = subtrees(model, pd, E);
  const digits = pd.digits;
  const roots = [];
  for (let attempt = 0; attempt < MAX_REALISATIONS; attempt++) {
    const Lambda = ((x1 - x0) * (y1 - y0)) / n;
    const root = drawRoot(model, stream, Lambda, 8, window);
    roots.push(root.info);
    // descend in rank order: children of the list (path order), kept if the box meets, stably by digit
    let maps = [root.F], cfgs = [root.cfg];
    for (let level = root.height; level > E; level--) {
      const buckets = [[], [], [], [], []], bucketCfg = [[], [], [], [], []];
      for (let i = 0; i < maps.length; i++) {
        const cfg = cfgs[i];
        for (let k = 0; k < 5; k++) {
          const G = childMap(model, maps[i], k, new Array(6));
          if (!meets(G, model, window)) continue;
          const d = digits[cfg][k];
          buckets[d].push(G);
          bucketCfg[d].push(model.children[cfg][k]);
        }
      }
      maps = buckets.flat();
      cfgs = bucketCfg.flat();
    }
    // leaves in leaf order: by kappa, then by tile index
    const m = maps.length, total = m * 625;
    const X = new Float64Array(total), Y = new Float64Array(total);
    for (let kappa = 0, j = 0; kappa < 625; kappa++) {
      for (let i = 0; i < m; i++, j++) {
        const F = maps[i], c = cfgs[i];
        const px = qx[c][kappa], py = qy[c][kappa];
        X[j] = (F[0] * px + F[1] * py) + F[4];
        Y[j] = (F[2] * px + F[3] * py) + F[5];
      }
    }
    const inside = new Uint8Array(total);
    let count = 0;
    for (let j = 0; j < total; j++) {
      const x = X[j], y = Y[j];
      if (x0 <= x && x < x1 && y0 <= y && y < y1) { inside[j] = 1; count++; }
    }
    const spacing = Math.sqrt(Lambda);
    if (count > n) {
      // drop the count - n shallowest, among equal depths the later in leaf order first
      const depth = new Float64Array(total).fill(Infinity);
      for (let j = 0; j < total; j++) if (inside[j]) {
        depth[j] = Math.min(Math.min(X[j] - x0, x1 - X[j]), Math.min(Y[j] - y0, y1 - Y[j]));
      }
      const drop = count - n;
      const cut = kthSmallest(depth, drop, spacing);
      let dropped = 0;
      for (let j = 0; j < total; j++) if (depth[j] < cut) { inside[j] = 0; dropped++; }
      for (let j = total - 1; j >= 0 && dropped < drop; j--) if (depth[j] === cut) { inside[j] = 0; dropped++; }
    } else if (count < n) {
      // reflect in the n - count nearest outside, among equal gaps the earlier in leaf order first
      const need = n - count;
      if (total - count < need) continue; // this realisation fails; the stream continues
      const gap = new Float64Array(total).fill(Infinity);
      for (let j = 0; j < total; j++) if (!inside[j]) {
        gap[j] = Math.max(Math.max(x0 - X[j], X[j] - x1), Math.max(y0 - Y[j], Y[j] - y1));
      }
      const cut = kthSmallest(gap, need, spacing);
      const take = [];
      for (let j = 0; j < total; j++) if (gap[j] < cut) take.push(j);
      for (let j = 0; j < total && take.length < need; j++) if (gap[j] === cut) take.push(j);
      for (const j of take) {
        X[j] = reflect(X[j], x0, x1);
        Y[j] = reflect(Y[j], y0, y1);
        inside[j] = 1;
      }
    }
    const outX = new Float64Array(n), outY = new Float64Array(n);
    let o = 0;
    for (let j = 0; j < total; j++) if (inside[j]) { outX[o] = X[j]; outY[o] = Y[j]; o++; }
    if (o !== n) throw new Error(`internal: ${o} points, expected ${n}`);
    return { x: outX, y: outY, roots, words: stream.words };
  }
  throw new Error(`no realisation with ${n} points in ${MAX_REALISATIONS} attempts`);
}

// The k-th smallest (1-based) of `values` (k <= the number of finite ones), sorting only those
// up to a bound tau, raised until at least k are below it: the border is a thin strip.
function kthSmallest(values, k, tau) {
  for (;;) {
    let c = 0;
    for (let j = 0; j < values.length; j++) if (values[j] <= tau) c++;
    if (c >= k) {
      const few = new Float64Array(c);
      for (let j = 0, i = 0; j < values.length; j++) if (values[j] <= tau) few[i++] = values[j];
      return few.sort()[k - 1];
    }
    tau *= 4;
  }
}

function reflect(v, lo, hi) {
  const v1 = v < lo ? 2 * lo - v : v;
  const v2 = v1 >= hi ? down(2 * hi - v1) : v1;
  return Math.min(Math.max(v2, lo), down(hi));
}

// ---------------------------------------------------------------------------------------------
// Sampling a density (§9): each tile's point is kept when its rank is below its density value.

export function checkGrid(density) {
  if (!Array.isArray(density) || density.length === 0 || !density.every((row) => Array.isArray(row) && row.length === density[0].length && row.length > 0)) {
    throw new TypeError("density must be a non-empty grid: rows of equal, non-zero length");
  }
  if (!density.every((row) => row.every((v) => typeof v === "number" && Number.isFinite(v) && v >= 0))) {
    throw new RangeError("density values must be finite, non-negative numbers");
  }
  return density;
}

// The window a grid spans by default: the largest box of its aspect in the unit square (§2).
export function aspectBox(density) {
  const h = density.length, w = density[0].length;
  return w >= h ? [0, 0, 1, h / w] : [0, 0, w / h, 1];
}

// dbl(5^j), j = 0..151: the double nearest the integer (Number of a BigInt rounds to nearest).
const POW5 = Array.from({ length: 152 }, (_, j) => Number(5n ** BigInt(j)));
const power5 = (j) => POW5[j];

// §9 steps 1 and 2: the grid divided by its peak, its mean (sequential sums), and rho(x, y) with
// the grid spanning the window. The other systems' density sampling (§13.10) uses it too.
export function densityGrid(density, [x0, y0, x1, y1]) {
  const raw = checkGrid(density);
  const h = raw.length, w = raw[0].length;
  // 1. normalise by the peak; the mean by sequential sums
  let peak = -Infinity;
  for (const r of raw) for (const v of r) peak = Math.max(peak, v);
  const grid = raw.map((r) => r.map((v) => v / peak));
  let s = 0;
  for (let r = 0; r < h; r++) {
    let S = 0;
    for (let c = 0; c < w; c++) S = c === 0 ? grid[r][c] : S + grid[r][c];
    s = r === 0 ? S : s + S;
  }
  const mean = s / (h * w);
  if (!(mean > 0)) throw new RangeError("density is zero over the window");
  // 2. the grid spans the window
  const col = (x) => Math.trunc(Math.min(Math.max(((x - x0) / (x1 - x0)) * w, 0), w - 1));
  const row = (y) => Math.trunc(Math.min(Math.max(((y1 - y) / (y1 - y0)) * h, 0), h - 1));
  return { mean, rho: (x, y) => grid[row(y)][col(x)] };
}

function sampleDensity(model, pd, n, stream, window, density) {
  const [x0, y0, x1, y1] = window;
  const { mean, rho } = densityGrid(density, window);
  // 3. leaf area and levels
  const a0 = (mean * ((x1 - x0) * (y1 - y0))) / n;
  const mass = n / mean;
  if (!(mass <= power5(150))) throw new RangeError("density's peak is more than 5^150 times its mean");
  let least = 0;
  while (!(power5(least) >= mass)) least++;
  const L = 1 + least;
  // 4. the root
  const E = 3;
  const root = drawRoot(model, stream, a0, Math.max(8, L), window);
  const { offsets, digits } = pd;
  const outX = [], outY = [];
  const consider = (l, x, y, rank) => {
    if (l > L || !(x0 <= x && x < x1 && y0 <= y && y < y1)) return;
    const g = rho(x, y), v = g * power5(l);
    if (v <= 1 && (g * power5(l + 1) > 1 || l === L) && rank < v) { outX.push(x); outY.push(y); }
  };
  // levels above E, path order, ranks r' = (digit + r) / 5
  let maps = [root.F], cfgs = [root.cfg], ranks = [root.rank];
  for (let l = root.height; l > E; l--) {
    for (let i = 0; i < maps.length; i++) {
      const F = maps[i], p = offsets[cfgs[i]];
      consider(l, (F[0] * p[0] + F[1] * p[1]) + F[4], (F[2] * p[0] + F[3] * p[1]) + F[5], ranks[i]);
    }
    const nm = [], nc = [], nr = [];
    for (let i = 0; i < maps.length; i++) {
      const cfg = cfgs[i];
      for (let kk = 0; kk < 5; kk++) {
        const G = childMap(model, maps[i], kk, new Array(6));
        if (!meets(G, model, window)) continue;
        nm.push(G);
        nc.push(model.children[cfg][kk]);
        nr.push((digits[cfg][kk] + ranks[i]) / 5);
      }
    }
    maps = nm; cfgs = nc; ranks = nr;
  }
  // level E and below: through the subtree tables, by level, then ancestor (path order), then kappa
  for (let j = 0; j <= E; j++) {
    const l = E - j;
    if (l > L) continue;
    const { qx, qy } = subtrees(model, pd, j);
    const size = 5 ** j;
    for (let i = 0; i < maps.length; i++) {
      const F = maps[i], c = cfgs[i], rT = ranks[i] / size;
      const tx = qx[c], ty = qy[c];
      for (let kappa = 0; kappa < size; kappa++) {
        const px = tx[kappa], py = ty[kappa];
        consider(l, (F[0] * px + F[1] * py) + F[4], (F[2] * px + F[3] * py) + F[5], kappa / size + rT);
      }
    }
  }
  return { x: Float64Array.from(outX), y: Float64Array.from(outY), roots: [root.info], words: stream.words };
}

// ---------------------------------------------------------------------------------------------
// The API.

// §7 step 2: a uniform direction, a uniform point of the unit disc by rejection, normalised.
export function uniformDirection(stream) {
  for (;;) {
    const dx = 2 * stream.uniform() - 1;
    const dy = 2 * stream.uniform() - 1;
    const r2 = dx * dx + dy * dy;
    if (0 < r2 && r2 < 1) { const r = Math.sqrt(r2); return [dx / r, dy / r]; }
  }
}

// §2: a window too thin for n is refused (the leaves its border cuts are priced first).
export function checkBorder(n, [x0, y0, x1, y1]) {
  const side = Math.sqrt(((x1 - x0) * (y1 - y0)) / n);
  if (n + 4 * 2 * ((x1 - x0) + (y1 - y0)) / side > 2e8) throw new RangeError(`window too thin for ${n} points`);
}

function checkWindow(window) {
  if (window == null) return [0, 0, 1, 1];
  if (!Array.isArray(window) || window.length !== 4 || !window.every((v) => typeof v === "number" && Number.isFinite(v))) {
    throw new TypeError("window must be four numbers x0 y0 x1 y1");
  }
  const [x0, y0, x1, y1] = window;
  if (!(0 <= x0 && x0 < x1 && x1 <= 1 && 0 <= y0 && y0 < y1 && y1 <= 1)) {
    throw new RangeError("window must have 0 <= x0 < x1 <= 1 and 0 <= y0 < y1 <= 1");
  }
  return [x0, y0, x1, y1];
}

// sample(n, seed, {window, placement, density, tables, table}) -> {x, y, roots, words}
// §2: "auto" is optimized below 65,536 points, large-n from there.
export const LARGE_N_FROM = 65536;
export function bySize(n) { return n >= LARGE_N_FROM ? "large-n" : "optimized"; }

export function sample(n, seed, { window = null, placement = "auto", density = null, tables = DEFAULT_TABLES, table = join(tables, PINWHEEL_TABLE) } = {}) {
  if (!Number.isInteger(n) || n < 1 || n > 1e8) throw new RangeError("n must be an integer, 1 <= n <= 10^8");
  if (placement === "auto") placement = bySize(n);
  const s = BigInt(seed);
  if (s < 0n || s >= TWO64) throw new RangeError("seed must be an integer, 0 <= seed < 2^64");
  if (!PLACEMENTS.includes(placement)) throw new RangeError(`placement must be one of ${PLACEMENTS.join(", ")}, not ${JSON.stringify(placement)}`);
  const w = checkWindow(window);
  checkBorder(n, w);
  const model = loadModel(tables, table);
  const pd = placementData(model, placement);
  const stream = new Stream(s);
  if (density == null) return sampleUniform(model, pd, n, stream, w);
  return sampleDensity(model, pd, n, stream, window == null ? aspectBox(checkGrid(density)) : w, density);
}

// Rank digits per placement (to compare with samples.json).
export function rankDigitsFor(placement, tables = DEFAULT_TABLES, table = join(tables, PINWHEEL_TABLE)) {
  const model = loadModel(tables, table);
  const pd = placementData(model, placement);
  return { offsets: pd.offsets, digits: pd.digits };
}

// ---------------------------------------------------------------------------------------------
// Output (§10): C's %.17g.

// C's %.17g: 17 significant digits, rounded half to even from the exact value (as glibc does),
// trailing zeros stripped, exponent form when the exponent is < -4 or >= 17.
export function g17(v) {
  // Fast path: toPrecision(17) is correctly rounded, and equals C's digits except at an exact tie
  // (ECMAScript rounds those up); a tie needs v * 2^23 to be an integer in this range. It prints
  // fixed notation down to exponent -6 and C down to -4, and keeps trailing zeros.
  if (v !== 0 && !Number.isInteger(v * 8388608)) {
    const p = v.toPrecision(17);
    if (p.indexOf("e") < 0 && !p.startsWith(v < 0 ? "-0.0000" : "0.0000")) {
      let end = p.length;
      while (p.charCodeAt(end - 1) === 48) end--;
      if (p.charCodeAt(end - 1) === 46) end--;
      return end === p.length ? p : p.slice(0, end);
    }
  }
  if (v === 0) return Object.is(v, -0) ? "-0" : "0";
  if (!Number.isFinite(v)) return Number.isNaN(v) ? "nan" : v > 0 ? "inf" : "-inf";
  const [digits, e] = exactDigits(v);
  const strip = (t) => (t.includes(".") ? t.replace(/0+$/, "").replace(/\.$/, "") : t);
  let out;
  if (e < -4 || e >= 17) {
    const mant = strip(digits[0] + "." + digits.slice(1));
    out = `${mant}e${e < 0 ? "-" : "+"}${String(Math.abs(e)).padStart(2, "0")}`;
  } else if (e >= 0) {
    out = strip(digits.slice(0, e + 1) + "." + digits.slice(e + 1));
  } else {
    out = strip("0." + "0".repeat(-e - 1) + digits);
  }
  return v < 0 ? "-" + out : out;
}

// The 17 significant digits of |v| (v finite, non-zero), rounded half to even, and the decimal
// exponent of the first: |v| ~ 0.d1d2... * 10^(e+1).
function exactDigits(v) {
  const [n, d] = exact(Math.abs(v));
  const pow = (k) => 10n ** BigInt(k);
  const atLeast = (k) => (k >= 0 ? n >= pow(k) * d : n * pow(-k) >= d); // |v| >= 10^k
  let e = Math.floor(Math.log10(Math.abs(v)));
  while (!atLeast(e)) e--;
  while (atLeast(e + 1)) e++;
  const s = 16 - e;
  const num = s >= 0 ? n * pow(s) : n, den = s >= 0 ? d : d * pow(-s);
  let q = num / den;
  const r2 = 2n * (num % den);
  if (r2 > den || (r2 === den && (q & 1n))) q++;
  if (q === pow(17)) { q = pow(16); e++; }
  return [q.toString(), e];
}

// The .txt lines `x y`, as Buffers of about 1 MB each (one string per coordinate, no join).
function* textChunks(x, y) {
  const SIZE = 1 << 20, MARGIN = 128;
  let buf = Buffer.allocUnsafe(SIZE), at = 0;
  for (let j = 0; j < x.length; j++) {
    at += buf.latin1Write(g17(x[j]), at);
    buf[at++] = 32;
    at += buf.latin1Write(g17(y[j]), at);
    buf[at++] = 10;
    if (at > SIZE - MARGIN) {
      yield buf.subarray(0, at);
      buf = Buffer.allocUnsafe(SIZE);
      at = 0;
    }
  }
  if (at) yield buf.subarray(0, at);
}

// ---------------------------------------------------------------------------------------------
// The command line.

function usage(message) {
  process.stderr.write(`sample.mjs: ${message} (usage: node sample.mjs N SEED [--tiling NAME] [--window X0 Y0 X1 Y1] [--placement NAME] [--order path|progressive])\n`);
  process.exit(2);
}

function parseDecimal(text, what) {
  if (!/^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(text)) usage(`${what} is not a number: ${JSON.stringify(text)}`);
  return Number(text);
}

async function main(argv) {
  const positional = [];
  let window = null, placement = null, tiling = null, order = null;
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === "--tiling") {
      if (i + 1 >= argv.length) usage("--tiling takes a name");
      tiling = argv[++i];
    } else if (a === "--window") {
      if (argv.length - i - 1 < 4) usage("--window takes four numbers");
      window = argv.slice(i + 1, i + 5).map((t) => parseDecimal(t, "--window"));
      i += 4;
    } else if (a === "--order") {
      if (i + 1 >= argv.length) usage("--order takes path or progressive");
      order = argv[++i];
    } else if (a === "--placement") {
      if (i + 1 >= argv.length) usage("--placement takes a name");
      placement = argv[++i];
    } else if (a.startsWith("--")) usage(`unknown option ${a}`);
    else positional.push(a);
  }
  if (positional.length !== 2) usage("expected N and SEED");
  if (!/^\d+$/.test(positional[0])) usage(`N is not a positive integer: ${JSON.stringify(positional[0])}`);
  if (!/^\d+$/.test(positional[1])) usage(`SEED is not a non-negative integer: ${JSON.stringify(positional[1])}`);
  const n = Number(positional[0]);
  let result;
  try {
    if (tiling === null) {
      if (order !== null) usage("--order is for --tiling: the pinwheel's uniform points always come in progressive order");
      result = sample(n, BigInt(positional[1]), { window, placement: placement ?? "auto" });
    }
    else {
      const system = await import("./sample-system.mjs");
      if (!/^[a-z0-9][a-z0-9-]*$/.test(tiling)) usage(`--tiling takes a table name under tables/, not ${JSON.stringify(tiling)}`);
      result = system.sampleSystem(n, BigInt(positional[1]), { tiling, window: checkWindow(window), placement: placement ?? "auto", order: order ?? "path" });
    }
  } catch (error) {
    if (error instanceof RangeError || error instanceof TypeError || error instanceof TableError ||
        error?.constructor?.name === "TableError" || error?.constructor?.name === "InputError") usage(error.message);
    throw error;
  }
  for (const part of textChunks(result.x, result.y)) {
    if (!process.stdout.write(part)) await new Promise((resolve) => process.stdout.once("drain", resolve));
  }
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  main(process.argv.slice(2)).catch((error) => {
    process.stderr.write(`sample.mjs: ${error.message}\n`);
    process.exit(1);
  });
}
