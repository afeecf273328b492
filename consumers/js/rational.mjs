// rational.mjs: exact rationals as [numerator, denominator] BigInt pairs, denominator > 0, in
// lowest terms, for every JavaScript consumer (Node >= 18, no dependencies): nothing is rounded.

export class RationalError extends Error {}
const fail = (message) => { throw new RationalError(message); };

const gcd = (a, b) => { a = a < 0n ? -a : a; b = b < 0n ? -b : b; while (b) [a, b] = [b, a % b]; return a; };

export function rat(n, d = 1n) {
  if (d === 0n) fail("division by zero");
  if (d < 0n) { n = -n; d = -d; }
  const g = gcd(n, d) || 1n;
  return [n / g, d / g];
}
export const add = (x, y) => rat(x[0] * y[1] + y[0] * x[1], x[1] * y[1]);
export const sub = (x, y) => rat(x[0] * y[1] - y[0] * x[1], x[1] * y[1]);
export const mul = (x, y) => rat(x[0] * y[0], x[1] * y[1]);
export const eq = (x, y) => x[0] === y[0] && x[1] === y[1];
export const sign = (x) => (x[0] > 0n) - (x[0] < 0n);
export const ZERO = [0n, 1n];
export const ONE = [1n, 1n];
// As Python's str(Fraction): "3/5", "-1/5", "2", "0".
export const format = (x) => (x[1] === 1n ? `${x[0]}` : `${x[0]}/${x[1]}`);

const RATIONAL = /^-?[0-9]+(\/[0-9]+)?$/;

// A rational in canonical form ("3/5", "-2", "0"), as the tables write it; anything else fails.
export function parseRational(text, where) {
  if (typeof text !== "string" || !RATIONAL.test(text)) fail(`${where} is not an exact rational: ${JSON.stringify(text)}`);
  const [n, d = "1"] = text.split("/");
  if (BigInt(d) === 0n) fail(`${where} is not an exact rational: ${JSON.stringify(text)}`);
  const q = rat(BigInt(n), BigInt(d));
  if (format(q) !== text) fail(`${where} is ${JSON.stringify(text)}, not in canonical form ${JSON.stringify(format(q))}`);
  return q;
}

// A canonical rational ("4/3") or a decimal ("1.522572304601", as placements.json writes its
// offsets), read exactly.
export function parseOffset(text, where) {
  if (typeof text === "string" && /^-?[0-9]+\.[0-9]+$/.test(text)) {
    const [whole, frac] = text.replace("-", "").split(".");
    const q = rat(BigInt(whole + frac), 10n ** BigInt(frac.length));
    return text.startsWith("-") ? [-q[0], q[1]] : q;
  }
  return parseRational(text, where);
}
