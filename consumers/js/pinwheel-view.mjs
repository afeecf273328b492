// pinwheel-view.mjs: the pinwheel's pinsym.system/1 table (tables/pinwheel/configurations.json),
// checked by pinsym-system-table.mjs, in the numbering of Radin's paper that the pinwheel's sampler
// (tables/SAMPLER.md sections 1-12) and the conformance vectors use: the "paper view", derived by
// SAMPLER.md section 3's fixed rule. Exact (BigInt rationals), no dependencies (Node >= 18).
//
//   import { loadPinwheel, child, corners, start } from "./pinwheel-view.mjs";
//   const view = loadPinwheel("tables/pinwheel");   // throws TableError naming the problem
//   const tile = child(view, child(view, start(view, 0), 2), 4);  // c3, then its c5
//   corners(view, tile);  // { A: ["162/125", "16/125"], ... } in the start tile's frame
//
// As a command, `node pinwheel-view.mjs FILE|DIRECTORY` checks the table and derives the view:
// exit 0 with one line "OK ...", or exit 2 with one line naming the first problem.

import { createHash } from "node:crypto";
import { basename, dirname } from "node:path";
import { pathToFileURL } from "node:url";
import * as input from "./read-input.mjs";
import { loadSystemTable, TableError as SystemTableError } from "./pinsym-system-table.mjs";
import { Field, GeometryError } from "./system-geometry.mjs";
import { RationalError, ZERO, add, eq, format, mul, parseOffset, parseRational, rat, sign, sub } from "./rational.mjs";

export class TableError extends Error {}
const fail = (message) => { throw new TableError(message); };

const swapCase = (s) => [...s].map((c) => (c === c.toUpperCase() ? c.toLowerCase() : c.toUpperCase())).join("");
const codePointOrder = (a, b) => (a < b ? -1 : a > b ? 1 : 0);  // the strings are ASCII: code units are code points
const apply = (f, p) => [0, 1].map((i) => add(add(mul(f.m[i][0], p[0]), mul(f.m[i][1], p[1])), f.o[i]));

function insideTriangle(p, [a, b, c]) {  // closed triangle, either orientation
  const cross = (u, v, w) => sign(sub(mul(sub(v[0], u[0]), sub(w[1], u[1])), mul(sub(v[1], u[1]), sub(w[0], u[0]))));
  const s = [cross(a, b, p), cross(b, c, p), cross(c, a, p)];
  return !(s.includes(1) && s.includes(-1));
}

// The paper view of a system/1 table `t` already checked by pinsym-system-table.mjs (SAMPLER.md
// section 3): { prototile, child_maps, count, configurations: [{ id, string, chirality, mirror,
// children, frequency }] in paper id order }, with the exact values attached (non-enumerable
// `exact`). Refuses a table the rule does not fit (SAMPLER.md section 3): the pinwheel's sampler
// knows one prototile of Q(i) with corners A, B, C, five children of area 1/5 inside it, placed by
// the substitution's maps, area factor 5, and every configuration paired with its mirror image.
export function paperView(t, where = "table") {
  const sys = t.system;
  const not = (what) => fail(`${where}: not the pinwheel's table: ${what}`);
  if (sys.field !== 4) not(`field ${sys.field}, not 4 (Q(i))`);
  if (sys.prototiles.length !== 1) not(`${sys.prototiles.length} prototiles, not one`);
  const [{ name, points }] = sys.prototiles;
  if (!["A", "B", "C"].every((c) => points.some(([s]) => s === c))) not(`prototile ${name} has no point A, B or C`);
  const slots = sys.substitution[name];
  if (slots.length !== 5 || slots.some((slot) => slot.tile !== name)) not(`${name} has ${slots.length} children, not five copies of itself`);
  if (t.area_factor !== "5") not(`area factor ${t.area_factor}, not 5`);
  const field = new Field(4);
  // a number of Q(i), "a+b*z", is the point (a, b): z = i, and Q(i) has no square-root part
  const point = (text, what) => { const [re, im] = field.number(text, what); return [re[0], im[0]]; };

  const P = Object.fromEntries(points.map(([s, v]) => [s, point(v, `prototile point ${s}`)]));
  const prototile = Object.fromEntries(Object.entries(P).map(([s, p]) => [s, p.map(format)]));
  const triangle = [P.A, P.B, P.C];
  const maps = [], child_maps = [];
  slots.forEach((slot, k) => {
    const [p, q] = point(slot.linear, `child c${k + 1} linear`);
    const neg = (x) => [-x[0], x[1]];
    const m = slot.reflect ? [[p, q], [q, neg(p)]] : [[p, neg(q)], [q, p]];
    const f = { m, o: point(slot.offset, `child c${k + 1} offset`) };
    if (!eq(add(mul(p, p), mul(q, q)), rat(1n, 5n))) not(`child c${k + 1} has area ${format(add(mul(p, p), mul(q, q)))} of its parent's, not 1/5`);
    if (triangle.some((x) => !insideTriangle(apply(f, x), triangle))) not(`child c${k + 1} does not lie inside its parent`);
    maps.push(f);
    child_maps.push({ child: `c${k + 1}`, mirrored: slot.reflect, matrix: m.map((row) => row.map(format)), offset: f.o.map(format) });
  });

  const rows = t.configurations;
  const own = rows.find((r) => r.child_maps !== undefined);
  if (own) not(`configuration ${own.id} places its children by its own child_maps, not by the substitution's`);
  // paper ids: the unreflected rows in code-point order of their strings, 2k; each one's mirror image
  // (the reflected row whose string is its case swap) 2k + 1
  const paper = rows.map(() => -1), byString = new Map(rows.map((r) => [r.string, r.id]));
  rows.filter((r) => !r.reflected).sort((a, b) => codePointOrder(a.string, b.string)).forEach((r, k) => {
    const mirror = byString.get(swapCase(r.string));
    if (mirror === undefined || !rows[mirror].reflected) not(`configuration ${r.id} (${r.string}) has no reflected mirror image ${swapCase(r.string)}`);
    paper[r.id] = 2 * k;
    paper[mirror] = 2 * k + 1;
  });
  const orphan = paper.indexOf(-1);
  if (orphan >= 0) not(`configuration ${orphan} (${rows[orphan].string}) is no unreflected configuration's mirror image`);
  const bySystemId = [];
  paper.forEach((id, r) => { bySystemId[id] = r; });
  const configurations = bySystemId.map((r, id) => ({
    id,
    string: rows[r].string,
    chirality: rows[r].reflected ? "-" : "+",
    mirror: id ^ 1,
    children: rows[r].children.map((c) => paper[c]),
    frequency: rows[r].frequency,
  }));
  const frequency = configurations.map((c) => parseRational(c.frequency, `configuration ${bySystemId[c.id]} frequency`));
  const view = { prototile, child_maps, count: configurations.length, configurations };
  Object.defineProperty(view, "exact", { value: { prototile: P, maps, frequency }, enumerable: false });
  return view;
}

// Load FILE (or DIRECTORY/configurations.json): the system/1 checks, then the paper view.
export function loadPinwheel(path) {
  try {
    const { table, file } = loadSystemTable(path);
    return paperView(table, file);
  } catch (error) {
    if (error instanceof SystemTableError || error instanceof GeometryError || error instanceof RationalError) fail(error.message);
    throw error;
  }
}

// ---------------------------------------------------------------------------------------------
// Exact subdivision. A tile is { id, m, o }: paper id and the affine map x -> m x + o from the
// prototile onto it, in the start tile's frame.

const IDENTITY = [[[1n, 1n], ZERO], [ZERO, [1n, 1n]]];

export function start(view, id) {
  if (!Number.isInteger(id) || id < 0 || id >= view.count) throw new RangeError(`no configuration ${id}`);
  return { id, m: IDENTITY, o: [ZERO, ZERO] };
}

// Child k (slot 0..4, i.e. c(k+1)) of a tile: map F o child_maps[k], configuration children[k].
export function child(view, tile, k) {
  const c = view.exact.maps[k];
  const m = [0, 1].map((i) => [0, 1].map((j) => add(mul(tile.m[i][0], c.m[0][j]), mul(tile.m[i][1], c.m[1][j]))));
  const o = [0, 1].map((i) => add(add(mul(tile.m[i][0], c.o[0]), mul(tile.m[i][1], c.o[1])), tile.o[i]));
  return { id: view.configurations[tile.id].children[k], m, o };
}

export const children = (view, tile) => [0, 1, 2, 3, 4].map((k) => child(view, tile, k));

// The exact corners A, B, C of a tile as [x, y] rationals.
export function cornerValues(view, tile) {
  const { prototile: P } = view.exact;
  return { A: apply(tile, P.A), B: apply(tile, P.B), C: apply(tile, P.C) };
}

// The corners as strings ("p/q").
export function corners(view, tile) {
  const v = cornerValues(view, tile);
  return { A: v.A.map(format), B: v.B.map(format), C: v.C.map(format) };
}

// A tile placed by a similarity {matrix, offset} (exact strings): paper id, map S.
export function placed(view, id, similarity) {
  const tile = start(view, id);
  tile.m = similarity.matrix.map((row, i) => row.map((x, j) => parseRational(x, `similarity.matrix[${i}][${j}]`)));
  tile.o = similarity.offset.map((x, i) => parseRational(x, `similarity.offset[${i}]`));
  return tile;
}

// ---------------------------------------------------------------------------------------------
// Sampling: one point per tile, at its configuration's offset (tables/placements.json).

export const PLACEMENTS_SCHEMA = "pinsym.placements/1";

// JSON with sorted keys and no spaces, as Python's json.dumps(sort_keys=True, separators=(",", ":")).
function sortedJSON(value) {
  if (Array.isArray(value)) return `[${value.map(sortedJSON).join(",")}]`;
  if (value && typeof value === "object") {
    return `{${Object.keys(value).sort().map((k) => `${JSON.stringify(k)}:${sortedJSON(value[k])}`).join(",")}}`;
  }
  return JSON.stringify(value);
}

// The digest placements.json names its table by (SAMPLER.md section 3): sha256 of the paper view's
// prototile, child maps and [id, children, chirality, frequency] rows.
export function samplerDigest(view) {
  const core = {
    prototile: view.prototile,
    child_maps: view.child_maps,
    configurations: view.configurations.map((c) => [c.id, c.children, c.chirality, c.frequency]),
  };
  return createHash("sha256").update(Buffer.from(sortedJSON(core), "utf-8")).digest("hex");
}

// Load placements.json for a view: { name: offsets as exact [x, y] rationals, in paper id order },
// checked against the SHA256SUMS beside it when there is one.
export function loadPlacements(path, view) {
  try {
    const bytes = input.readRegular(path);
    if (input.sumsPresent(dirname(path))) input.checkSums(dirname(path), basename(path));
    const { doc } = input.parseJsonObject(bytes, basename(path));
    if (doc.schema !== PLACEMENTS_SCHEMA) fail(`${basename(path)} is not a ${PLACEMENTS_SCHEMA} document`);
    if (doc.table_digest !== samplerDigest(view)) fail(`${basename(path)} was computed for another table`);
    if (doc.count !== view.count || typeof doc.placements !== "object") fail(`${basename(path)} does not hold ${view.count} offsets per placement`);
    const out = {};
    for (const [name, placement] of Object.entries(doc.placements)) {
      if (!Array.isArray(placement.offsets) || placement.offsets.length !== view.count) fail(`placement ${name} does not have ${view.count} offsets`);
      out[name] = placement.offsets.map((p, i) => {
        if (!Array.isArray(p) || p.length !== 2) fail(`placement ${name} offset ${i} is not a point`);
        return p.map((x, j) => parseOffset(x, `placement ${name} offset ${i}[${j}]`));
      });
    }
    return out;
  } catch (error) {
    if (error instanceof input.InputError || error instanceof RationalError) fail(error.message);
    throw error;
  }
}

// The exact point of a tile: F(offsets[id]).
export const samplePoint = (tile, offsets) => apply(tile, offsets[tile.id]);

// The points of all 5^depth descendants of `tile`, in slot order.
export function samplePoints(view, tile, offsets, depth) {
  let level = [tile];
  for (let d = 0; d < depth; d++) level = level.flatMap((t) => children(view, t));
  return level.map((t) => samplePoint(t, offsets));
}

// ---------------------------------------------------------------------------------------------

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  const path = process.argv[2];
  if (!path || process.argv.length > 3) {
    process.stderr.write("usage: node pinwheel-view.mjs FILE|DIRECTORY\n");
    process.exit(2);
  }
  try {
    const view = loadPinwheel(path);
    const plus = view.configurations.filter((c) => c.chirality === "+").length;
    process.stdout.write(`OK ${path}: pinsym.system/1, checked; paper view: ${view.count} configurations (${plus} '+' at even ids, `
      + `each mirror at id + 1), table_digest ${samplerDigest(view)}\n`);
  } catch (error) {
    if (!(error instanceof TableError)) throw error;
    process.stderr.write(`pinwheel-view: error: ${error.message}\n`);
    process.exit(2);
  }
}
