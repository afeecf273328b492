// check-samples.mjs: sample.mjs against every vector of tables/samples.json, step by step as
// SAMPLER.md section 12 suggests: the stream (words, uniforms, below), each placement's offsets and
// rank digits, then each case's first root (start configuration, direction, point, start map,
// slots, height, root map, configuration, rank), the number of stream words, the count and the
// points (density cases included, which the command line cannot take). Given (or by default, after
// samples.json) a pinsym.system-samples/1 file, tables/system-samples.json: per system its tables'
// sha256, the doubles of section 13.3 (and 13.10's), the placements' offsets, then each case's first
// root, word count and points, density cases included (sample-system.mjs). The pinwheel's vectors
// are replayed on the table they record (table.file, beside samples.json: the pinwheel's
// pinsym.system/1 table, pinwheel/configurations.json), or on TABLE when it is given.
//
//   node consumers/js/check-samples.mjs [tables/samples.json [TABLE] | tables/system-samples.json]
//
// One line per failure, last line `N passed, M failed`; exit 0 only when none failed.

import { createHash } from "node:crypto";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { InputError, parseJsonObject, readRegular } from "./read-input.mjs";
import { rankDigitsFor, sample, Stream } from "./sample.mjs";
import { sampleSystem, systemChildOrder, systemDoubles, systemOffsets, unitRoots } from "./sample-system.mjs";

const TABLES = join(dirname(fileURLToPath(import.meta.url)), "..", "..", "tables");
const files = process.argv[2] ? [process.argv[2]] : [join(TABLES, "samples.json"), join(TABLES, "system-samples.json")];
const tableArg = process.argv[3];
const docs = files.map((file) => {
  let doc;
  try {
    doc = parseJsonObject(readRegular(file), file).doc;
  } catch (error) {
    if (!(error instanceof InputError)) throw error;
    process.stderr.write(`check-samples.mjs: ${error.message}\n`);
    process.exit(2);
  }
  if (doc.schema !== "pinsym.samples/1" && doc.schema !== "pinsym.system-samples/1") {
    process.stderr.write(`check-samples.mjs: ${file} is not a pinsym.samples/1 or pinsym.system-samples/1 document\n`);
    process.exit(2);
  }
  return [file, doc];
});
let passed = 0, failed = 0;
const check = (ok, what) => {
  if (ok) passed++;
  else { failed++; console.log(`FAIL ${what}`); }
};
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);
const sha256 = (path) => {
  try { return createHash("sha256").update(readRegular(path)).digest("hex"); } catch (error) {
    if (!(error instanceof InputError)) throw error;
    return null;
  }
};
function firstOff(r, c) {  // the first point further than 1e-12 from the vector's, or -1
  for (let j = 0; j < Math.min(r.x.length, c.points.length); j++) {
    if (Math.abs(r.x[j] - c.points[j][0]) > 1e-12 || Math.abs(r.y[j] - c.points[j][1]) > 1e-12) return j;
  }
  return -1;
}

// One case: the sample drawn by `run` against the vector `c`, its first root, stream words and points.
function checkCase(name, c, run) {
  let r;
  try {
    r = run();
  } catch (error) {
    check(false, `${name}: ${error.message}`);
    return;
  }
  for (const key of Object.keys(c.root)) {
    check(same(r.roots[0][key], c.root[key]), `${name}: root ${key} ${JSON.stringify(r.roots[0][key])}, expected ${JSON.stringify(c.root[key])}`);
  }
  check(r.words === c.words, `${name}: ${r.words} stream words, expected ${c.words}`);
  check(r.x.length === c.count && c.points.length === c.count, `${name}: ${r.x.length} points, expected ${c.count}`);
  const first = firstOff(r, c);
  check(first < 0, `${name}: point ${first} is (${r.x[first]}, ${r.y[first]}), expected (${c.points[first]})`);
}

for (const [file, doc] of docs) {
  if (doc.schema === "pinsym.samples/1") checkPinwheel(doc, dirname(file));
  else checkSystems(doc, dirname(file));
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);

function checkSystems(doc, tables) {
  for (const [n, roots] of Object.entries(doc.unit_roots)) {
    const mine = unitRoots(Number(n));
    check(same(mine.C, roots.cos) && same(mine.S, roots.sin), `unit roots of field ${n}`);
  }
  for (const sys of doc.systems) {
    for (const key of ["table", "placements"]) {
      if (sys[key] !== null) check(sha256(join(tables, sys[key].file)) === sys[key].sha256, `${sys[key].file} is not the file the vectors were made for`);
    }
    let model;
    try { model = systemDoubles(sys.name, tables); } catch (error) {
      check(false, `${sys.name}: ${error.message}`);
      continue;
    }
    const D = sys.doubles;
    D.prototiles.forEach((p, q) => {
      const mine = model.protos[q];
      for (const [key, ours] of [["corners", mine.corners], ["orient", mine.orient], ["area", mine.area], ["lin", mine.lin],
        ["off", mine.off], ["inv_lin", mine.invLin], ["inv_off", mine.invOff]]) {
        check(same(ours, p[key]), `${sys.name}: prototile ${q} ${key}`);
      }
    });
    check(same(model.frequency, D.frequency), `${sys.name}: frequencies`);
    check(same(model.start, D.start), `${sys.name}: start weights`);
    check(same(model.parents.map((P) => P.cum), D.parent_cumulative), `${sys.name}: parent weights`);
    check(model.meanArea === D.mean_area, `${sys.name}: mean area`);
    if (sys.density_doubles) {  // §13.10
      check(model.areaFactor === sys.density_doubles.area_factor, `${sys.name}: area factor`);
      check(same(model.rankPrev, sys.density_doubles.rank_prev), `${sys.name}: rank_prev`);
      check(same(model.rankTotal, sys.density_doubles.rank_total), `${sys.name}: rank_total`);
    }
    for (const [name, offsets] of Object.entries(sys.placements_used)) {
      check(same(systemOffsets(model, name), offsets), `${sys.name}: ${name} offsets`);
      if (sys.rank_digits) check(same(systemChildOrder(model, offsets), sys.rank_digits[name]), `${sys.name}: ${name} rank digits`);
    }
    sys.cases.forEach((c, i) => checkCase(
      `${sys.name} case ${i} (n ${c.n}, seed ${c.seed}, ${c.placement}${c.density ? ", density" : ""}${c.order ? `, ${c.order}` : ""})`,
      c, () => sampleSystem(c.n, BigInt(c.seed), { tiling: sys.name, window: c.window, placement: c.placement, density: c.density ?? null, order: c.order ?? "path", tables })));
  }
}

function checkPinwheel(doc, tables) {
  // the vectors hold for the table and placements whose sha256 they record
  const table = tableArg ?? join(tables, String(doc.table?.file));
  for (const [key, file] of [["table", table], ["placements", join(tables, String(doc.placements?.file))]]) {
    const digest = sha256(file);
    check(digest !== null && digest === doc[key]?.sha256, `${file} is not the file the vectors were made for`);
  }

  for (const st of doc.stream) {
    const seed = BigInt(st.seed);
    let s = new Stream(seed);
    st.words.forEach((w, i) => check(s.word().toString(16).padStart(16, "0") === w, `seed ${st.seed}: word ${i}`));
    s = new Stream(seed);
    st.uniforms.forEach((u, i) => check(s.uniform() === u, `seed ${st.seed}: uniform ${i}`));
    for (const [m, v] of Object.entries(st.below)) check(new Stream(seed).below(BigInt(m)).toString() === v, `seed ${st.seed}: below(${m})`);
  }

  for (const [name, used] of Object.entries(doc.placements_used)) {
    let offsets, digits;
    try { ({ offsets, digits } = rankDigitsFor(name, tables, table)); } catch (error) {
      check(false, `placement ${name}: ${error.message}`);
      continue;
    }
    check(same(offsets, used.offsets), `placement ${name}: offsets`);
    const wrong = digits.map((d, c) => (same(d, used.rank_digits[c]) ? -1 : c)).filter((c) => c >= 0);
    check(wrong.length === 0, `placement ${name}: rank digits of configurations ${wrong.join(", ")}`);
  }

  doc.cases.forEach((c, i) => checkCase(
    `case ${i} (n ${c.n}, seed ${c.seed}, ${c.placement}${c.density ? ", density" : ""})`,
    c, () => sample(c.n, BigInt(c.seed), { window: c.window, placement: c.placement, density: c.density, tables, table })));
}
