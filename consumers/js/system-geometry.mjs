// system-geometry.mjs: read a pinsym.system/1 table back off its collars, exactly (tables/README.md,
// "Other tiling systems"; the same rules as proofs/check_table.py, written from that page).
//
// A number of Q(z), z = exp(2 pi i / n), is held as [re, im]: its real part and its imaginary part
// divided by s = sin(2 pi / n) > 0, both in Q(sqrt d) as pairs of BigInt rationals, so every
// comparison is the sign of an element of Q(sqrt d), decided exactly.

import { ONE, ZERO, add, mul, rat, sign, sub } from "./rational.mjs";

export class GeometryError extends Error {}
const fail = (m) => { throw new GeometryError(m); };

const half = (n, d) => rat(BigInt(n), BigInt(d));
const COS = {  // cos(2 pi / n) = a + b sqrt d
  3: [[half(-1, 2), ZERO], 2], 4: [[ZERO, ZERO], 2], 5: [[half(-1, 4), half(1, 4)], 5], 6: [[half(1, 2), ZERO], 2],
  8: [[ZERO, half(1, 2)], 2], 10: [[half(1, 4), half(1, 4)], 5], 12: [[ZERO, half(1, 2)], 3],
};
// Q(sqrt d): a + b sqrt d as [a, b], with D = [BigInt(d), 1n] (a rational).
export const qAdd = (x, y) => [add(x[0], y[0]), add(x[1], y[1])];
export const qMul = (x, y, D) => (isZero(x[1]) && isZero(y[1]) ? [mul(x[0], y[0]), ZERO]
  : [add(mul(x[0], y[0]), mul(D, mul(x[1], y[1]))), add(mul(x[0], y[1]), mul(x[1], y[0]))]);
export function qSign([a, b], D) {
  const sa = sign(a), sb = sign(b);
  if (sa === sb || sb === 0) return sa;
  if (sa === 0) return sb;
  return sign(sub(mul(a, a), mul(D, mul(b, b)))) > 0 ? sa : sb;
}
const Q0 = [ZERO, ZERO];
const Q1 = [ONE, ZERO];
const isZero = (x) => x[0] === 0n;

export class Field {
  constructor(n) {
    if (!COS[n]) fail(`field ${n}: signs are decided only where cos(2 pi/n) is rational or quadratic (n in ${Object.keys(COS).join(", ")})`);
    [this.c, this.d] = COS[n];
    this.n = n;
    this.D = [BigInt(this.d), 1n];
    this.s2 = this.qsub(Q1, this.qmul(this.c, this.c));
    const root = Math.sqrt(this.d);  // doubles of sqrt d and sin(2 pi / n): they choose pairs, never decide
    this.doubles = [root, Math.sqrt(toDouble(this.s2[0]) + toDouble(this.s2[1]) * root)];
    this.powers = [[Q1, Q0], [this.c, Q1]];  // z^k as [cos 2 pi k/n, sin 2 pi k/n / s]
    const twoC = [mul([2n, 1n], this.c[0]), mul([2n, 1n], this.c[1])];
    for (let k = 2; k < n; k++) {
      const [c1, u1] = this.powers[k - 1], [c0, u0] = this.powers[k - 2];
      this.powers.push([this.qsub(this.qmul(twoC, c1), c0), this.qsub(this.qmul(twoC, u1), u0)]);
    }
  }
  qmul(x, y) { return qMul(x, y, this.D); }
  qadd(x, y) { return qAdd(x, y); }
  qsub(x, y) { return [sub(x[0], y[0]), sub(x[1], y[1])]; }
  qsign(x) { return qSign(x, this.D); }
  qinv([a, b]) {
    const norm = sub(mul(a, a), mul(this.D, mul(b, b)));
    const inv = rat(norm[1], norm[0]);
    return [mul(a, inv), mul(rat(-b[0], b[1]), inv)];
  }
  number(text, where) {  // a polynomial in z with rational coefficients ("1/2+1/2*z^3", "-z")
    if (typeof text !== "string" || !text || text.length > 400)
      fail(`${where} is not a polynomial in z of at most 400 characters: ${String(JSON.stringify(text)).slice(0, 60)}`);
    const term = /([+-]?)(?:(\d+)(?:\/(\d+))?(?:\*(?=z))?)?(z(?:\^(\d+))?)?/y;
    let total = [Q0, Q0], at = 0;
    while (at < text.length) {
      term.lastIndex = at;
      const m = term.exec(text);
      if (!m || term.lastIndex === at || (at && !m[1]) || !(m[2] || m[4])) fail(`${where} is not a polynomial in z: ${JSON.stringify(text)}`);
      if (m[3] !== undefined && BigInt(m[3]) === 0n) fail(`${where} is not a polynomial in z: ${JSON.stringify(text)}`);
      let coefficient = m[2] ? rat(BigInt(m[2]), BigInt(m[3] || 1)) : ONE;
      if (m[1] === "-") coefficient = [-coefficient[0], coefficient[1]];
      const k = m[4] ? Number(BigInt(m[5] || 1) % BigInt(this.n)) : 0;
      const [re, im] = this.powers[k];
      total = this.add(total, [[mul(coefficient, re[0]), mul(coefficient, re[1])], [mul(coefficient, im[0]), mul(coefficient, im[1])]]);
      at = term.lastIndex;
    }
    return total;
  }
  add(x, y) { return [this.qadd(x[0], y[0]), this.qadd(x[1], y[1])]; }
  minus(x, y) { return [this.qsub(x[0], y[0]), this.qsub(x[1], y[1])]; }
  times([a, b], [c, e]) {  // (a + i s b)(c + i s e) = ac - s^2 be + i s (ae + bc)
    return [this.qsub(this.qmul(a, c), this.qmul(this.s2, this.qmul(b, e))), this.qadd(this.qmul(a, e), this.qmul(b, c))];
  }
  conj([a, b]) { return [a, [[-b[0][0], b[0][1]], [-b[1][0], b[1][1]]]]; }
  cross(u, v) { return this.qsign(this.qsub(this.qmul(u[0], v[1]), this.qmul(u[1], v[0]))); }
  dot(u, v) { return this.qsign(this.qadd(this.qmul(u[0], v[0]), this.qmul(this.s2, this.qmul(u[1], v[1])))); }
  divide(x, y) {
    const norm = this.qadd(this.qmul(y[0], y[0]), this.qmul(this.s2, this.qmul(y[1], y[1])));
    const inv = this.qinv(norm), top = this.times(x, this.conj(y));
    return [this.qmul(top[0], inv), this.qmul(top[1], inv)];
  }
  turn(start, v) {  // 0 for the half-turn counter-clockwise from start (start itself included), else 1
    const c = this.cross(start, v);
    return c > 0 || (c === 0 && this.dot(start, v) > 0) ? 0 : 1;
  }
}

const key = (v) => v.flat(2).join(",");
const ONE_Z = [Q1, Q0];
const ZERO_Z = [Q0, Q0];
export const identity = (reflect) => ({ linear: ONE_Z, offset: ZERO_Z, reflect });

export class Geometry {
  constructor(system) {
    const F = this.F = new Field(system.field);
    this.points = {};
    this.glue = {};
    for (const tile of system.prototiles) {
      this.points[tile.name] = tile.points.map(([s, v]) => [s, F.number(v, `prototile ${tile.name} point ${s}`)]);
      if (tile.points.length < 3 || new Set(this.points[tile.name].map(([, v]) => key(v))).size !== tile.points.length)
        fail(`prototile ${tile.name}: needs at least three distinct points`);
      if (tile.glue) this.glue[tile.name] = tile.points.map(([s]) => s).reduce((acc, s, i) => (tile.glue.includes(s) ? [...acc, i] : acc), []);
    }
    this.slots = {};
    for (const [name, slots] of Object.entries(system.substitution))
      this.slots[name] = slots.map((slot) => ({ ...this.mapOf(slot, `child of ${name}`), tile: slot.tile }));
    this.placements = new Map();
    this.touching = new Map();
    this.symmetries = this.symmetryGroups();
    this.tokens = new Map();
    for (const [name, group] of Object.entries(this.symmetries)) {
      const symbols = this.points[name].map(([s]) => s);
      symbols.forEach((_, j) => {
        for (const parity of [false, true]) {
          const orbit = group.map((g) => (g.reflect === parity ? symbols[g.perm[j]] : symbols[g.perm[j]].toLowerCase()));
          this.tokens.set(`${name}|${j}|${parity}`, orbit.sort()[0]);
        }
      });
    }
  }
  mapOf(entry, where) {
    const named = entry && (entry.prototile ?? entry.tile);
    if (!entry || typeof entry.reflect !== "boolean" || (named !== undefined && !Object.hasOwn(this.points, named)))
      fail(`${where}: needs a true/false reflect, and a prototile of the description where it names one`);
    return { linear: this.F.number(entry.linear, `${where} linear`), offset: this.F.number(entry.offset, `${where} offset`), reflect: entry.reflect === true };
  }
  apply(m, x) { return this.F.add(this.F.times(m.linear, m.reflect ? this.F.conj(x) : x), m.offset); }
  compose(outer, inner) {  // outer after inner
    const F = this.F;
    const lin = outer.reflect ? F.conj(inner.linear) : inner.linear, off = outer.reflect ? F.conj(inner.offset) : inner.offset;
    return { linear: F.times(outer.linear, lin), offset: F.add(F.times(outer.linear, off), outer.offset), reflect: outer.reflect !== inner.reflect };
  }
  same(f, g) { return f.reflect === g.reflect && key(f.linear) === key(g.linear) && key(f.offset) === key(g.offset); }
  candidates(name) {  // isometries of the prototile's points onto themselves keeping its glue edge
    const F = this.F, pts = this.points[name].map(([, p]) => p), m = pts.length;
    const index = new Map(pts.map((p, i) => [key(p), i]));
    const glue = this.glue[name] || [];
    const out = [];
    for (const reflect of [false, true]) {
      for (let j = 0; j < m; j++) {
        const source = F.minus(pts[1], pts[0]);
        const a = F.divide(F.minus(pts[reflect ? (j - 1 + m) % m : (j + 1) % m], pts[j]), reflect ? F.conj(source) : source);
        const g = { linear: a, offset: F.minus(pts[j], F.times(a, reflect ? F.conj(pts[0]) : pts[0])), reflect };
        const images = pts.map((p) => key(this.apply(g, p)));
        if (!images.every((k) => index.has(k)) || new Set(images).size !== m) continue;
        const perm = images.map((k) => index.get(k));
        const glued = new Set(glue.map((i) => perm[i]));
        if (glue.every((i) => glued.has(i))) out.push({ ...g, perm });
      }
    }
    return out;
  }
  symmetryGroups() {  // the greatest family: every child turned is a child placed by a member of its group
    const groups = {};
    for (const name of Object.keys(this.points)) groups[name] = this.candidates(name);
    let changed = true;
    while (changed) {
      changed = false;
      for (const name of Object.keys(groups)) {
        const kept = groups[name].filter((s) => this.slots[name].every((c) => this.slots[name].some((c2) =>
          c2.tile === c.tile && groups[c.tile].some((t) => this.same(this.compose(s, c), this.compose(c2, t))))));
        if (kept.length !== groups[name].length) changed = true;
        groups[name] = kept;
      }
    }
    return groups;
  }
  placed(name, m) {  // one tile in some frame, remembered: the same neighbours recur in many frames
    const k = `${name}|${key(m.linear)}|${key(m.offset)}|${m.reflect}`;
    if (!this.placements.has(k)) {
      const points = this.points[name].map(([s, p]) => [s, this.apply(m, p)]);
      this.placements.set(k, { key: k, name, reflect: m.reflect, map: m, points, at: new Map(points.map(([, v], i) => [key(v), i])) });
    }
    return this.placements.get(k);
  }
  token(tile, j) { return this.tokens.get(`${tile.name}|${j}|${tile.reflect}`); }
}

function angleOrder(F, start, u, v) {
  const hu = F.turn(start, u), hv = F.turn(start, v);
  if (hu !== hv) return hu < hv ? -1 : 1;
  return F.cross(u, v) > 0 ? -1 : 1;
}

// The string of tile `own` read off `others`: at each of its points its token, then every other tile
// with a point there, counter-clockwise round the point when `own` is unreflected, clockwise when not.
export function reading(G, own, others) {
  const F = G.F;
  return own.points.map(([, p], i) => {
    const k = key(p);
    const meeting = others.filter((t) => t.at.has(k)).map((t) => [t, t.at.get(k)]);
    const start = (tile, j) => {
      const n = tile.points.length;
      const v = F.minus(tile.points[(j + (tile.reflect === own.reflect ? 1 : n - 1)) % n][1], p);
      return own.reflect ? F.conj(v) : v;
    };
    const first = start(own, i);
    meeting.sort((x, y) => angleOrder(F, first, start(...x), start(...y)));
    return G.token(own, i) + meeting.map(([t, j]) => G.token(t, j)).join("");
  }).join("-");
}

// The least reading of the tile placed by `placement` over its labellings (placement o g); a
// prototile with a mirror symmetry counts only the labellings that keep it unreflected.
export function leastReading(G, name, placement, tiles) {
  const group = G.symmetries[name], mirror = group.some((g) => g.reflect);
  let best = null;
  for (const g of group) {
    if (mirror && placement.reflect !== g.reflect) continue;
    const text = reading(G, G.placed(name, G.compose(placement, g)), tiles);
    if (best === null || text < best) best = text;
  }
  return best;
}

export function checkStrings(G, rows) {
  for (const row of rows) {
    const name = row.prototile, where = `configuration ${row.id}`;
    if (row.reflected && G.symmetries[name].some((g) => g.reflect)) fail(`${where}: ${name} has a mirror symmetry but is written reflected`);
    const placement = identity(row.reflected), own = G.placed(name, placement);
    const collar = row.collar.map((e) => G.placed(e.prototile, G.mapOf(e, `${where} collar`)));
    if (collar.some((t) => ![...t.at.keys()].some((k) => own.at.has(k)))) fail(`${where}: a collar tile meets none of the tile's points`);
    if (leastReading(G, name, placement, collar) !== row.string) fail(`${where}: its string is not the one read off its collar`);
  }
}

function inClosed(F, p, tile) {  // exact winding number; the boundary counts
  const pts = tile.points.map(([, v]) => v);
  let winding = 0;
  pts.forEach((a, i) => {
    if (winding === null) return;
    const b = pts[(i + 1) % pts.length];
    const side = F.cross(F.minus(b, a), F.minus(p, a));
    if (side === 0 && F.dot(F.minus(p, a), F.minus(p, b)) <= 0) { winding = null; return; }
    const ya = F.qsign(F.qsub(a[1], p[1])), yb = F.qsign(F.qsub(b[1], p[1]));
    if (ya <= 0 && yb > 0 && side > 0) winding += 1;
    else if (yb <= 0 && ya > 0 && side < 0) winding -= 1;
  });
  return winding === null || winding !== 0;
}

const toDouble = (q) => Number(q[0]) / Number(q[1]);
function box(G, tile, margin = 1e-9) {  // doubles choose which pairs are compared, never decide
  const [r, s] = G.F.doubles;
  const xs = [], ys = [];
  for (const [, [re, im]] of tile.points) {
    xs.push(toDouble(re[0]) + toDouble(re[1]) * r);
    ys.push(s * (toDouble(im[0]) + toDouble(im[1]) * r));
  }
  return [Math.min(...xs) - margin, Math.max(...xs) + margin, Math.min(...ys) - margin, Math.max(...ys) + margin];
}

function touches(G, s, t) {  // two tiles of a tiling touch exactly when a point of one lies in the other
  const k = `${s.key}#${t.key}`;
  if (!G.touching.has(k)) {
    const bs = box(G, s), bt = box(G, t);
    G.touching.set(k, !(bs[1] < bt[0] || bt[1] < bs[0] || bs[3] < bt[2] || bt[3] < bs[2]) &&
      (s.points.some(([, v]) => inClosed(G.F, v, t)) || t.points.some(([, v]) => inClosed(G.F, v, s))));
  }
  return G.touching.get(k);
}

// Subdivide each tile and its collar once: each child's least string read off the pieces is that of
// its id, and every piece touching a child has a point at one of the child's points.
export function checkChildren(G, table) {
  const rows = table.configurations;
  for (const row of rows) {
    const own = identity(row.reflected);
    const parents = [[row.prototile, own], ...row.collar.map((e) => [e.prototile, G.mapOf(e, "collar")])];
    const pieces = parents.flatMap(([name, m]) => G.slots[name].map((slot) => G.placed(slot.tile, G.compose(m, slot))));
    const maps = row.child_maps || table.system.substitution[row.prototile];
    row.children.forEach((c, k) => {
      const placement = G.compose(own, G.mapOf(maps[k], `configuration ${row.id} child ${k}`));
      const child = G.placed(rows[c].prototile, placement);
      const sameTile = (p) => p.at.size === child.at.size && [...p.at.keys()].every((x) => child.at.has(x));
      const others = pieces.filter((p) => !sameTile(p));
      if (leastReading(G, child.name, placement, others) !== rows[c].string)
        fail(`configuration ${row.id}: child ${k}'s string read off the subdivided collar is not that of id ${c}`);
      for (const p of others)
        if (![...p.at.keys()].some((x) => child.at.has(x)) && touches(G, p, child))
          fail(`configuration ${row.id}: a piece touches child ${k} away from its points`);
    });
  }
}

function isCorner(F, tile, j) {
  const n = tile.points.length, at = (d) => tile.points[(j + d + n) % n][1];
  return F.cross(F.minus(at(0), at(-1)), F.minus(at(1), at(0))) !== 0;
}

// The vertex star at point i of `own` (or null where no tile there turns), and the tiles there.
function starAt(G, own, i, others) {
  const F = G.F, p = own.points[i][1], k = key(p);
  let meeting = [[own, i], ...others.filter((t) => t.at.has(k)).map((t) => [t, t.at.get(k)])];
  if (!meeting.some(([t, j]) => isCorner(F, t, j))) return [null, meeting.length];
  const start = (tile, j) => F.minus(tile.points[(j + (tile.reflect ? tile.points.length - 1 : 1)) % tile.points.length][1], p);
  const first = start(own, i);
  meeting.sort((x, y) => (x === y ? 0 : angleOrder(F, first, start(...x), start(...y))));
  const glued = meeting.map(([t, j]) => {  // [wedge starts on the glue edge, wedge ends on it]
    const pair = G.glue[t.name], n = t.points.length;
    if (!pair) return [false, false];
    const ahead = [j, (j + 1) % n], behind = [(j - 1 + n) % n, j];
    const [s, e] = t.reflect ? [behind, ahead] : [ahead, behind];
    return [s[0] === pair[0] && s[1] === pair[1], e[0] === pair[0] && e[1] === pair[1]];
  });
  const n = meeting.length;
  let shift = 0;  // turn the list so that no glued pair straddles its start
  while (shift < n && glued[shift][0] && glued[(shift - 1 + n) % n][1] && meeting[shift][0].name === meeting[(shift - 1 + n) % n][0].name) shift++;
  meeting = [...meeting.slice(shift), ...meeting.slice(0, shift)];
  const flags = [...glued.slice(shift), ...glued.slice(0, shift)];
  const tokens = [];
  for (let at = 0; at < n;) {
    const [t, j] = meeting[at];
    if (at + 1 < n && flags[at][1] && flags[at + 1][0] && meeting[at + 1][0].name === t.name) {
      tokens.push(`(${G.token(t, j)}${G.token(...meeting[at + 1])})`);
      at += 2;
    } else {
      tokens.push(G.token(t, j));
      at += 1;
    }
  }
  const rotations = tokens.map((_, r) => [...tokens.slice(r), ...tokens.slice(0, r)]);
  const less = (a, b) => { for (let x = 0; x < a.length; x++) if (a[x] !== b[x]) return a[x] < b[x]; return false; };
  return [rotations.reduce((best, r) => (less(r, best) ? r : best)).join(""), n];
}

// The decorated stars and, per star, the sum over configurations c of f_c / (tiles at the point).
export function starsFromCollars(G, rows, freqs) {
  const found = new Map();
  rows.forEach((row, r) => {
    const own = G.placed(row.prototile, identity(row.reflected));
    const others = row.collar.map((e) => G.placed(e.prototile, G.mapOf(e, "collar")));
    own.points.forEach((_, i) => {
      const [star, n] = starAt(G, own, i, others);
      if (star === null) return;
      const share = [rat(freqs[r][0][0], freqs[r][0][1] * BigInt(n)), rat(freqs[r][1][0], freqs[r][1][1] * BigInt(n))];
      found.set(star, G.F.qadd(found.get(star) || Q0, share));
    });
  });
  return found;
}
