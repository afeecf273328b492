// pinsym-system-table.mjs: check a pinsym.system/1 table (tables/<system>/configurations.json)
// exactly, with no dependencies (Node >= 18): BigInt rationals, elements a + b*sqrt(d) as pairs.
//
//   node consumers/js/pinsym-system-table.mjs tables/penrose-p3     # exit 0, one line "OK ..."
//
// Checked: SHA256SUMS beside the file; the file is its canonical JSON text; the schema string;
// the description's prototiles and substitution (names, symbols, one child list per prototile);
// ids in order; strings distinct, in code-point order, one list per boundary point, own symbol
// first (its case the `reflected` flag, its letter the prototile); children: one per child slot,
// in range, of the slot's prototile and parity (parent parity xor the slot's reflect; a prototile
// the table never shows reflected is one pinsym found mirror-symmetric, written in one parity);
// frequencies canonical, positive, summing to 1, f M = area_factor f; then, exactly in Q(z)
// (system-geometry.mjs), each prototile's symmetries derived from the description, every string
// read back off its collar, every child's string off the once-subdivided collar with nothing else
// touching the child, and the decorated vertex stars with their frequencies from the collars.
// Not checked: the offsets, orientations and the stars' mirror and shape counts.

import { statSync } from "node:fs";
import { basename, dirname, join } from "node:path";
import { pathToFileURL } from "node:url";
import { ONE, ZERO, eq, format, rat } from "./rational.mjs";
import * as input from "./read-input.mjs";
import { Geometry, GeometryError, checkChildren, checkStrings, qAdd, qMul, qSign, starsFromCollars } from "./system-geometry.mjs";

export const SCHEMA_NAME = "pinsym.system/1";
export class TableError extends Error {}
const fail = (m) => { throw new TableError(m); };

function parseQ(t, where, text) {
  if (!/^-?[0-9]+(\/[0-9]+)?$/.test(t)) fail(`${where} is not an exact value: ${JSON.stringify(text)}`);
  const [n, dd = "1"] = t.split("/");
  if (BigInt(dd) === 0n) fail(`${where} is not an exact value: ${JSON.stringify(text)}`);
  return rat(BigInt(n), BigInt(dd));
}
function formatQd([a, b], d) {
  if (b[0] === 0n) return format(a);
  const abs = [b[0] < 0n ? -b[0] : b[0], b[1]];
  const tail = eq(abs, ONE) ? `sqrt${d}` : `${format(abs)}*sqrt${d}`;
  if (a[0] === 0n) return (b[0] < 0n ? "-" : "") + tail;
  return format(a) + (b[0] < 0n ? "-" : "+") + tail;
}
// a + b*sqrt(d) in the canonical form the tables write ("3/2+1/2*sqrt5", "-sqrt5", "4").
export function parseQd(text, d, where) {
  if (typeof text !== "string") fail(`${where} is not a string`);
  let value;
  const m = new RegExp(`^(?:(-?[0-9]+(?:/[0-9]+)?)(?=[+-])|)([+-]?)(?:([0-9]+(?:/[0-9]+)?)\\*)?sqrt${d}$`).exec(text);
  if (d !== 1 && m) {
    const a = m[1] ? parseQ(m[1], where, text) : ZERO;
    let b = m[3] ? parseQ(m[3], where, text) : ONE;
    if (m[2] === "-") b = [-b[0], b[1]];
    value = [a, b];
  } else {
    value = [parseQ(text, where, text), ZERO];
  }
  if (formatQd(value, d) !== text) fail(`${where} is ${JSON.stringify(text)}, not in canonical form`);
  return value;
}
const SUPPORTED = { 3: 1, 4: 1, 6: 1, 5: 5, 10: 5, 8: 2, 12: 3 };

// The checked table of PATH (a file, or the directory holding configurations.json): { table, file,
// bytes }, the bytes being those the checks read.
export function loadSystemTable(path) {
  let file = path;
  try { if (statSync(path).isDirectory()) file = join(path, "configurations.json"); } catch { fail(`${path}: cannot read`); }
  let t, text, bytes;
  try {
    bytes = input.readRegular(file, basename(file));
    if (!input.sumsPresent(dirname(file))) fail(`${file}: no SHA256SUMS beside it`);
    input.checkSums(dirname(file), basename(file));
    ({ doc: t, text } = input.parseJsonObject(bytes, basename(file)));
  } catch (error) {
    if (error instanceof input.InputError) fail(`${file}: ${error.message}`);
    throw error;
  }
  if (JSON.stringify(t, null, 1) + "\n" !== text) fail(`${file}: not in canonical form`);
  if (t.schema !== SCHEMA_NAME) fail(`${file}: schema must be ${SCHEMA_NAME}`);
  const sys = t.system, d = SUPPORTED[sys && sys.field];
  if (!d) fail(`${file}: system.field must be one of ${Object.keys(SUPPORTED).join(", ")}`);
  const protoOf = {}, points = {}, names = sys.prototiles.map((p) => p.name);
  for (const p of sys.prototiles) {
    points[p.name] = p.points.length;
    for (const [s] of p.points) protoOf[s] = p.name;
  }
  for (const n of names) if (!Array.isArray(sys.substitution[n])) fail(`${file}: no substitution for ${n}`);
  const rows = t.configurations;
  if (!Array.isArray(rows) || rows.length !== t.count || rows.length === 0) fail(`${file}: count does not match`);
  const root = parseQd(t.area_factor, d, `${file}: area_factor`);
  const freqs = [];
  let total = [ZERO, ZERO];
  const reflectedSomewhere = new Set(rows.filter((r) => r.reflected).map((r) => r.prototile));
  rows.forEach((r, i) => {
    const where = `${file}: configuration ${i}`;
    if (r.id !== i) fail(`${where} has id ${r.id}`);
    if (i > 0 && !(rows[i - 1].string < r.string)) fail(`${where}: strings not distinct and in code-point order`);
    const own = r.string[0], proto = protoOf[own.toUpperCase()];
    if (proto !== r.prototile || (own !== own.toUpperCase()) !== r.reflected) fail(`${where}: prototile/reflected do not match its own symbol`);
    if (r.string.split("-").length !== points[proto]) fail(`${where}: needs one list per boundary point of ${proto}`);
    const slots = sys.substitution[proto];
    if (!Array.isArray(r.children) || r.children.length !== slots.length) fail(`${where}: needs ${slots.length} children`);
    r.children.forEach((c, k) => {
      if (!Number.isInteger(c) || c < 0 || c >= rows.length) fail(`${where}: child ${k} id ${c} out of range`);
      const cs = rows[c].string[0];
      const parityFree = !reflectedSomewhere.has(slots[k].tile);
      if (protoOf[cs.toUpperCase()] !== slots[k].tile ||
          (!parityFree && (cs !== cs.toUpperCase()) !== (r.reflected !== slots[k].reflect)))
        fail(`${where}: child ${k} is not of the slot's prototile and parity`);
    });
    const f = parseQd(r.frequency, d, `${where}: frequency`);
    if (qSign(f, [BigInt(d), 1n]) <= 0) fail(`${where}: frequency is not positive`);
    freqs.push(f);
    total = qAdd(total, f);
  });
  if (!(eq(total[0], ONE) && eq(total[1], ZERO))) fail(`${file}: frequencies sum to ${formatQd(total, d)}, not 1`);
  const image = rows.map(() => [ZERO, ZERO]);
  rows.forEach((r, i) => r.children.forEach((c) => { image[c] = qAdd(image[c], freqs[i]); }));
  image.forEach((x, i) => {
    const lf = qMul(root, freqs[i], [BigInt(d), 1n]);
    if (!(eq(x[0], lf[0]) && eq(x[1], lf[1]))) fail(`${file}: configuration ${i}: f M = area_factor f fails (not the eigenvector)`);
  });
  try {
    const G = new Geometry(sys);
    checkStrings(G, rows);
    checkChildren(G, t);
    const stars = t.vertex_stars, found = starsFromCollars(G, rows, freqs);
    const listed = [...found.keys()].sort();
    if (!stars || !Array.isArray(stars.decorated) || !Array.isArray(stars.frequencies) ||
        JSON.stringify(listed) !== JSON.stringify(stars.decorated)) fail(`${file}: vertex_stars: the collars show ${listed.length} stars, not the ones listed`);
    stars.decorated.forEach((star, i) => {
      const value = parseQd(stars.frequencies[i], d, `${file}: vertex star ${star} frequency`), mine = found.get(star);
      if (!(eq(value[0], mine[0]) && eq(value[1], mine[1]))) fail(`${file}: vertex star ${star}: its frequency is not ${stars.frequencies[i]}`);
    });
  } catch (error) {
    if (error instanceof GeometryError) fail(`${file}: ${error.message}`);
    if (error instanceof TypeError) fail(`${file}: not a system table: ${error.message}`);  // a field of the wrong shape
    throw error;
  }
  return { table: t, file, bytes };
}

export function checkSystemTable(path) {
  const { table: t, file } = loadSystemTable(path);
  return `OK ${file}: ${t.count} configurations of ${t.system.name}, eigenvalue ${t.area_factor}, strings, children and vertex stars read off the collars`;
}

if (import.meta.url === pathToFileURL(process.argv[1] || "").href) {
  try {
    console.log(checkSystemTable(process.argv[2] || "tables/penrose-p3"));
  } catch (error) {
    if (!(error instanceof TableError)) throw error;
    console.error(error.message.split("\n")[0]);
    process.exit(2);
  }
}
