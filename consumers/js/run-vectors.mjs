// run-vectors.mjs: check every conformance vector of tables/vectors.json against this consumer.
//
//   node consumers/js/run-vectors.mjs tables/vectors.json [TABLE]
//
// The table, the pinwheel's pinsym.system/1 table read in the paper's numbering (pinwheel-view.mjs),
// defaults to the file the vectors name (table.file, relative to vectors.json's directory:
// pinwheel/configurations.json). Prints one line per failure, then `N passed, M failed` alone on
// the last line; exits 0 only when none failed.

import { createHash } from "node:crypto";
import { dirname, join } from "node:path";

import { InputError, parseJsonObject, readRegular } from "./read-input.mjs";

import {
  TableError, child, cornerValues, corners, loadPinwheel, loadPlacements, placed, samplePoints, start,
} from "./pinwheel-view.mjs";
import { SCHEMA_NAME } from "./pinsym-system-table.mjs";
import { ZERO, add, format, parseOffset, sign, sub } from "./rational.mjs";

const [vectorsPath, tableArg] = process.argv.slice(2);
if (!vectorsPath) {
  process.stderr.write("usage: node run-vectors.mjs VECTORS.json [TABLE]\n");
  process.exit(2);
}

let passed = 0;
let failed = 0;
const check = (ok, what) => {
  if (ok) passed += 1;
  else { failed += 1; process.stdout.write(`FAIL ${what}\n`); }
};
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);
const finish = () => {
  process.stdout.write(`${passed} passed, ${failed} failed\n`);
  process.exit(failed === 0 && passed > 0 ? 0 : 1);
};

let vectors;
try {
  vectors = parseJsonObject(readRegular(vectorsPath), vectorsPath).doc;
} catch (error) {
  if (!(error instanceof InputError)) throw error;
  check(false, error.message);
  finish();
}
check(vectors.schema === "pinsym.vectors/1", `vectors schema is ${JSON.stringify(vectors.schema)}`);
const tablePath = tableArg ?? join(dirname(vectorsPath), String(vectors.table?.file));

let table;
try {
  table = loadPinwheel(tablePath);
  check(true, "table");
} catch (error) {
  if (!(error instanceof TableError)) throw error;
  check(false, `table ${tablePath}: ${error.message}`);
  finish();
}
const digest = createHash("sha256").update(readRegular(tablePath)).digest("hex");
check(digest === vectors.table.sha256, `the vectors are for table sha256 ${vectors.table.sha256}, not ${digest}`);
check(table.count === vectors.table.count && SCHEMA_NAME === vectors.table.schema, "table count or schema differ from the vectors'");

// Subdivision: ids and exact corners along each path, and the ids from the mirror start.
vectors.subdivision.forEach((v, n) => {
  let tile = start(table, v.start);
  let mirror = start(table, table.configurations[v.start].mirror);
  const got = [{ id: tile.id, ...corners(table, tile) }];
  const mirrorIds = [mirror.id];
  for (const k of v.path) {
    tile = child(table, tile, k);
    mirror = child(table, mirror, k);
    got.push({ id: tile.id, ...corners(table, tile) });
    mirrorIds.push(mirror.id);
  }
  const at = got.findIndex((step, j) => !same(step, v.steps[j]));
  check(at < 0 && got.length === v.steps.length,
    `subdivision ${n} (start ${v.start}, path [${v.path}]) step ${at}: got ${JSON.stringify(got[at])}, expected ${JSON.stringify(v.steps[at])}`);
  check(same(mirrorIds, v.mirror_ids), `subdivision ${n}: mirror ids ${mirrorIds}, expected ${v.mirror_ids}`);
});

// Subtrees: every descendant at a depth, counted by configuration, corners summed exactly.
vectors.subtrees.forEach((v, n) => {
  let level = [start(table, v.start)];
  for (let d = 0; d < v.depth; d++) level = level.flatMap((t) => [0, 1, 2, 3, 4].map((k) => child(table, t, k)));
  const counts = new Array(table.count).fill(0);
  const sum = { A: [ZERO, ZERO], B: [ZERO, ZERO], C: [ZERO, ZERO] };
  for (const t of level) {
    counts[t.id] += 1;
    const c = cornerValues(table, t);
    for (const p of "ABC") sum[p] = [add(sum[p][0], c[p][0]), add(sum[p][1], c[p][1])];
  }
  const cornerSum = Object.fromEntries(Object.entries(sum).map(([p, xy]) => [p, xy.map(format)]));
  check(level.length === v.tiles && same(counts, v.counts) && same(cornerSum, v.corner_sum),
    `subtree ${n} (start ${v.start}, depth ${v.depth}): counts or corner sums differ`);
});

// Mirrors: the mirror's children are the mirrors of the children.
const rows = table.configurations;
vectors.mirrors.forEach((v) => {
  const row = rows[v.id];
  const mirrors = row.children.map((c) => rows[c].mirror);
  check(row.mirror === v.mirror && rows[row.mirror].mirror === v.id && same(mirrors, v.children_mirrors)
    && same(rows[row.mirror].children, v.children_mirrors), `mirrors: configuration ${v.id}`);
});

// Samples: every descendant's point S(F(offsets[c])), exact, against decimals within the tolerance.
const samples = vectors.samples;
if (samples.vectors.length > 0) {
  const placementsPath = join(dirname(vectorsPath), samples.placements.file);
  let placements;
  try {
    placements = loadPlacements(placementsPath, table);
    const sum = createHash("sha256").update(readRegular(placementsPath)).digest("hex");
    check(sum === samples.placements.sha256, `the samples are for ${samples.placements.file} sha256 ${samples.placements.sha256}, not ${sum}`);
  } catch (error) {
    if (!(error instanceof TableError)) throw error;
    check(false, `placements ${placementsPath}: ${error.message}`);
    finish();
  }
  const tolerance = parseOffset(samples.tolerance.replace(/^1e-([0-9]+)$/, (_, k) => `0.${"0".repeat(Number(k) - 1)}1`), "tolerance");
  samples.vectors.forEach((v, n) => {
    const points = samplePoints(table, placed(table, v.start, v.similarity), placements[v.placement], v.depth);
    const far = points.findIndex((p, i) => [0, 1].some((j) => {
      const d = sub(p[j], parseOffset(v.points[i][j], "point"));
      return sign(sub(tolerance, d[0] < 0n ? [-d[0], d[1]] : d)) < 0;
    }));
    check(points.length === v.points.length && far < 0,
      `samples ${n} (${v.placement}, start ${v.start}, depth ${v.depth}) point ${far}: got [${points[far]?.map((x) => Number(x[0]) / Number(x[1]))}], expected [${v.points[far]}]`);
  });
}

finish();
