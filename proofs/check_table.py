"""Re-derive everything a system table states, from the file alone (standard library only).

    python proofs/check_table.py tables/pinwheel/configurations.json

Exit 0 with one line saying what was re-derived, or exit 2 with one line naming the first problem.
Nothing here comes from pinsym.

A `pinsym.system/1` table (tables/<system>/, tables/README.md) is checked with its own description
(`system`) as its only geometry, except the pinwheel's, whose description must first be the one of
DESIGN.md section 1 (0. below: the prototile and the corners of its five children, the only facts
built in here). Then: SHA256SUMS beside it (if present),
count and ids 0..n-1 in the strings' code-point order, children (as many as the substitution has
slots, in range, each of the slot's prototile and parity), frequencies exact in Q(sqrt d): positive,
summing to 1, f M = area_factor f, M irreducible. Then, exactly in Q(z), z = exp(2 pi i/n), with
every number held as its real part and its imaginary part over sin(2 pi/n), both in Q(sqrt d) (so
n in 3, 4, 5, 6, 8, 10, 12; signs decided as for the frequencies):
0. (pinwheel) Its prototile is P, A = (2, 0), B = (2, 1), C = (0, 0), D = (1, 0), and each child map
   sends P's A, B, C onto the corners of child c1..c5 of DESIGN.md section 1, mirrored as stated there.
7. Each prototile's symmetry group is derived from its points and children (the isometries of its
   points keeping its glue edge, as the greatest family under which every child turned is a child
   placed by a member of its own prototile's group), and with it each corner's token, the least
   symbol of its orbit (a reflecting symmetry swaps the case).
8. Every string is read off its collar (the tile placed as its prototile, mirrored when reflected;
   at each point its token, then every collar tile with a point there, counter-clockwise round the
   point for an unreflected tile, clockwise for a reflected one) as the least over the tile's
   labellings; a prototile with a mirror symmetry is written unreflected, and only labellings that
   keep it unreflected count. Every collar tile meets one of the tile's points.
9. Subdividing the tile and its collar once, each child (placed by its child_maps entry where the
   row has one, else by its slot) read off the pieces has the string of its id, and every piece
   touching it has a point at one of its points (doubles only choose which pairs are compared: a
   pair whose boxes, widened by 1e-9, are apart is skipped; the test itself is exact).
10. The decorated vertex stars and their frequencies are recomputed from the collars (glued halves
   as one token (Xx), least rotation as token lists, f_c / (tiles at the point) summed).
Not re-derived: the offsets, orientations and the stars' mirror and shape counts.
"""

import hashlib
import json
import math
import os
import re
import sys
from fractions import Fraction
from functools import cmp_to_key

P = {"A": ["2", "0"], "B": ["2", "1"], "C": ["0", "0"], "D": ["1", "0"]}
CHILDREN = (  # c1..c5: A, B, C in P's frame, and whether the child is mirrored (DESIGN.md section 1)
    (("4/5", "2/5"), ("1", "0"), ("0", "0"), True),
    (("9/5", "2/5"), ("2", "0"), ("1", "0"), True),
    (("9/5", "2/5"), ("8/5", "4/5"), ("1", "0"), False),
    (("4/5", "2/5"), ("1", "0"), ("8/5", "4/5"), False),
    (("8/5", "4/5"), ("2", "1"), ("2", "0"), True),
)


class Problem(Exception):
    pass


def reaches_all(edges):
    """Whether every node is reached from node 0 along ``edges`` (lists of successors)."""
    seen, todo = {0}, [0]
    while todo:
        for c in edges[todo.pop()]:
            if c not in seen:
                seen.add(c)
                todo.append(c)
    return len(seen) == len(edges)


SYSTEM = "pinsym.system/1"
RATIONAL = r"-?\d+(?:/\d+)?"
SURD = re.compile(rf"({RATIONAL})?(?:(?:^|([+-]))(?:(\d+(?:/\d+)?)\*)?sqrt(\d+))?")


def surd(text, where, roots):
    """The number a+b*sqrtd written as ``text``, as the pair (a, b); d is recorded in ``roots``."""
    m = SURD.fullmatch(text) if isinstance(text, str) and text else None
    if m is None or not (m.group(1) or m.group(4)):
        raise Problem(f"{where} is not a number a+b*sqrtd: {text!r}")
    a, sign, b, d = m.groups()
    if d is not None:
        roots.add(int(d))
        if len(roots) > 1 or math.isqrt(int(d)) ** 2 == int(d):
            raise Problem(f"{where}: sqrt{d} is a square or not the table's one square root {sorted(roots)}")
    b = Fraction(0) if d is None else Fraction(b or 1) * (-1 if sign == "-" else 1)
    return (Fraction(a or 0), b)


def surd_product(x, y, d):
    """(a + b sqrt d)(c + e sqrt d) as a pair."""
    if not (x[1] or y[1]):  # both rational: most numbers of a tiling with a rational real subfield
        return (x[0] * y[0], x[0] * 0)
    return (x[0] * y[0] + x[1] * y[1] * d, x[0] * y[1] + x[1] * y[0])


def positive(x, d):
    """Whether a+b*sqrt(d) > 0, decided exactly (d > 0 not a square)."""
    a, b = x
    if a >= 0 and b >= 0:
        return a > 0 or b > 0
    if a <= 0 and b <= 0:
        return False
    return a * a > b * b * d if a > 0 else b * b * d > a * a


def check_sums(path):
    """Every file SHA256SUMS beside ``path`` names must have the digest it states."""
    folder = os.path.dirname(os.path.abspath(path))
    sums = os.path.join(folder, "SHA256SUMS")
    if not os.path.exists(sums):
        return False
    with open(sums, encoding="utf-8") as f:
        entries = [line.split(maxsplit=1) for line in f.read().splitlines()]
    if os.path.basename(path) not in [name.lstrip("*") for _, name in entries]:
        raise Problem(f"SHA256SUMS beside it does not list {os.path.basename(path)}")
    for digest, name in entries:
        with open(os.path.join(folder, name.lstrip("*")), "rb") as g:
            if hashlib.sha256(g.read()).hexdigest() != digest:
                raise Problem(f"SHA256SUMS: the digest of {name} is not {digest}")
    return True


def check_system(table):
    """Ids, children, frequencies (positive, sum 1, f M = area_factor f, M irreducible), stars."""
    rows, subst, roots = table["configurations"], table["system"]["substitution"], set()
    n = len(rows)
    if table["count"] != n or [row["id"] for row in rows] != list(range(n)):
        raise Problem(f"count {table['count']} or the ids do not number the {n} rows 0..{n - 1} in order")
    if any(a["string"] >= b["string"] for a, b in zip(rows, rows[1:])):
        raise Problem("the strings are not strictly increasing in code-point order")
    # a prototile never shown reflected is one pinsym found mirror-symmetric: written in one parity
    reflected_somewhere = {row["prototile"] for row in rows if row["reflected"]}
    for i, row in enumerate(rows):
        slots = subst[row["prototile"]]
        if len(row["children"]) != len(slots) or not all(isinstance(c, int) and 0 <= c < n for c in row["children"]):
            raise Problem(f"configuration {i}: children {row['children']} are not {len(slots)} ids in range")
        maps = row.get("child_maps")
        if maps is not None and (len(maps) != len(slots) or not all(
                isinstance(m, dict) and isinstance(m.get("linear"), str) and isinstance(m.get("offset"), str)
                and isinstance(m.get("reflect"), bool) for m in maps)):
            raise Problem(f"configuration {i}: child_maps are not {len(slots)} maps (linear, offset, reflect)")
        for k, (c, slot) in enumerate(zip(row["children"], slots)):
            parity_free = slot["tile"] not in reflected_somewhere
            if rows[c]["prototile"] != slot["tile"] or (
                    not parity_free and rows[c]["reflected"] != (row["reflected"] != (maps or slots)[k]["reflect"])):
                raise Problem(f"configuration {i}: child {k} (id {c}) is not a {slot['tile']} of the slot's parity")
    factor = surd(table["area_factor"], "area_factor", roots)
    freq = [surd(row["frequency"], f"configuration {i} frequency", roots) for i, row in enumerate(rows)]
    d = roots.pop() if roots else 2  # no root written: every number is rational, any non-square d decides
    if not all(positive(f, d) for f in freq):
        raise Problem(f"configuration {next(i for i, f in enumerate(freq) if not positive(f, d))}: frequency is not positive")
    if (sum(f[0] for f in freq), sum(f[1] for f in freq)) != (1, 0):
        raise Problem("the frequencies do not sum to exactly 1")
    image, backward = [[Fraction(0), Fraction(0)] for _ in rows], [[] for _ in rows]
    for i, (row, f) in enumerate(zip(rows, freq)):
        for c in row["children"]:
            image[c][0] += f[0]
            image[c][1] += f[1]
            backward[c].append(i)
    scaled = [list(surd_product(factor, f, d)) for f in freq]
    if image != scaled:
        raise Problem(f"frequencies are not a left eigenvector of M for area_factor {table['area_factor']}")
    if not (reaches_all([row["children"] for row in rows]) and reaches_all(backward)):
        raise Problem("the substitution matrix is reducible: its stationary vector need not be unique")
    stars = table["vertex_stars"]
    if stars["decorated"] != sorted(set(stars["decorated"])) or stars["count"] != len(stars["decorated"]):
        raise Problem("vertex_stars: decorated is not sorted and distinct, or count is not its length")
    geometry = Geometry(table["system"])
    check_system_strings(geometry, rows)
    check_children(geometry, table)
    check_system_stars(geometry, table, freq)
    return n, len(stars["decorated"])


# ---- system geometry: numbers of Q(z), z = exp(2 pi i / n), for n whose real subfield is Q or Q(sqrt d) ----
# A number of Q(z) is held as (re, im) with re = its real part and im = its imaginary part divided by
# s = sin(2 pi / n) > 0, both in Q(sqrt d) as pairs of Fractions (a, b) = a + b sqrt d, so that every
# comparison is a sign in Q(sqrt d), decided exactly by `positive`.
COS = {  # cos(2 pi / n) as (a, b, d): a + b sqrt d
    3: (Fraction(-1, 2), Fraction(0), 2), 4: (Fraction(0), Fraction(0), 2), 5: (Fraction(-1, 4), Fraction(1, 4), 5),
    6: (Fraction(1, 2), Fraction(0), 2), 8: (Fraction(0), Fraction(1, 2), 2), 10: (Fraction(1, 4), Fraction(1, 4), 5),
    12: (Fraction(0), Fraction(1, 2), 3)}
TERM = re.compile(r"([+-]?)(?:(\d+(?:/\d+)?)(?:\*(?=z))?)?(z(?:\^(\d+))?)?")


class Field:
    """Q(z) for one n: parsing, arithmetic and exact signs."""

    def __init__(self, n):
        if n not in COS:
            raise Problem(f"field {n}: this checker decides signs only where cos(2 pi/n) is rational or quadratic "
                          f"(n in {sorted(COS)})")
        a, b, self.d = COS[n]
        self.n, self.c = n, (a, b)
        self.s2 = self.sub((Fraction(1), Fraction(0)), self.mul2(self.c, self.c))  # sin^2 = 1 - cos^2
        root = math.sqrt(self.d)
        self.doubles = (root, math.sqrt(float(self.s2[0]) + float(self.s2[1]) * root))  # sqrt d, sin(2 pi / n)
        self.powers = [((Fraction(1), Fraction(0)), (Fraction(0), Fraction(0))),
                       (self.c, (Fraction(1), Fraction(0)))]  # z^k as (cos 2pi k/n, sin 2pi k/n / s)
        for _ in range(2, n):
            (c1, u1), (c0, u0) = self.powers[-1], self.powers[-2]
            two_c = (2 * self.c[0], 2 * self.c[1])
            self.powers.append((self.sub(self.mul2(two_c, c1), c0), self.sub(self.mul2(two_c, u1), u0)))

    # Q(sqrt d)
    def mul2(self, x, y):
        return surd_product(x, y, self.d)

    @staticmethod
    def sub(x, y):
        return (x[0] - y[0], x[1] - y[1])

    def sign(self, x):
        return 0 if x == (0, 0) else (1 if positive(x, self.d) else -1)

    # Q(z)
    def number(self, text, where):
        """A polynomial in z with rational coefficients, as the tables write it ('1/2+1/2*z^3', '-z')."""
        if not isinstance(text, str) or not text or len(text) > 400:
            raise Problem(f"{where} is not a polynomial in z of at most 400 characters: {repr(text)[:60]}")
        total, at = ZERO, 0
        while at < len(text):
            m = TERM.match(text, at)
            if m is None or m.end() == at or (at and not m.group(1)) or not (m.group(2) or m.group(3)):
                raise Problem(f"{where} is not a polynomial in z: {text!r}")
            if m.group(2) and int(m.group(2).partition("/")[2] or 1) == 0:
                raise Problem(f"{where} divides by zero: {text!r}")
            coefficient = Fraction(m.group(2) or 1) * (-1 if m.group(1) == "-" else 1)
            k = 0 if not m.group(3) else int(m.group(4) or 1)
            re_k, im_k = self.powers[k % self.n]
            total = self.add(total, ((coefficient * re_k[0], coefficient * re_k[1]),
                                     (coefficient * im_k[0], coefficient * im_k[1])))
            at = m.end()
        return total

    @staticmethod
    def add(x, y):
        return ((x[0][0] + y[0][0], x[0][1] + y[0][1]), (x[1][0] + y[1][0], x[1][1] + y[1][1]))

    def minus(self, x, y):
        return (self.sub(x[0], y[0]), self.sub(x[1], y[1]))

    def times(self, x, y):
        (a, b), (c, e) = x, y  # (a + i s b)(c + i s e) = ac - s^2 be + i s (ae + bc)
        return (self.sub(self.mul2(a, c), self.mul2(self.s2, self.mul2(b, e))),
                (self.mul2(a, e)[0] + self.mul2(b, c)[0], self.mul2(a, e)[1] + self.mul2(b, c)[1]))

    @staticmethod
    def conj(x):
        return (x[0], (-x[1][0], -x[1][1]))

    def cross(self, u, v):
        """The sign of Im(conj(u) v): v lies counter-clockwise of u when positive."""
        return self.sign(self.sub(self.mul2(u[0], v[1]), self.mul2(u[1], v[0])))

    def dot(self, u, v):
        return self.sign(self.add2(self.mul2(u[0], v[0]), self.mul2(self.s2, self.mul2(u[1], v[1]))))

    @staticmethod
    def add2(x, y):
        return (x[0] + y[0], x[1] + y[1])

    def turn(self, start, v):
        """v's angle counter-clockwise from start, as a sortable key (half-turn, then within it)."""
        return 0 if self.cross(start, v) > 0 or (self.cross(start, v) == 0 and self.dot(start, v) > 0) else 1


ZERO_Q = Fraction(0)
ZERO = ((ZERO_Q, ZERO_Q), (ZERO_Q, ZERO_Q))


def inverse2(x, d):
    """1 / (a + b sqrt d) in Q(sqrt d)."""
    a, b = x
    norm = a * a - b * b * d
    return (a / norm, -b / norm)


class Geometry:
    """A system's prototiles, their symmetries and children, placed and read exactly in Q(z)."""

    def __init__(self, system):
        self.F = F = Field(system["field"])
        self.points = {}   # prototile -> [(symbol, value)] counter-clockwise
        for tile in system["prototiles"]:
            self.points[tile["name"]] = [(symbol, F.number(value, f"prototile {tile['name']} point {symbol}"))
                                         for symbol, value in tile["points"]]
            if len({ints(v) for _, v in self.points[tile["name"]]}) != len(tile["points"]) or len(tile["points"]) < 3:
                raise Problem(f"prototile {tile['name']}: needs at least three distinct points")
        self.glue = {t["name"]: tuple(t["glue"]) for t in system["prototiles"] if "glue" in t}
        self.slots = {name: [self.map_of(slot, f"child of {name}") | {"tile": slot["tile"]} for slot in slots]
                      for name, slots in system["substitution"].items()}
        self.placements, self.touching = {}, {}
        self.symmetries = self.symmetry_groups()
        self.tokens = {}  # (prototile, point, parity) -> the least symbol of its orbit under the symmetries
        for name, group in self.symmetries.items():
            symbols = [s for s, _ in self.points[name]]
            for j in range(len(symbols)):
                for parity in (False, True):
                    orbit = [symbols[g["perm"][j]] for g in group if g["reflect"] == parity] + \
                            [symbols[g["perm"][j]].lower() for g in group if g["reflect"] != parity]
                    self.tokens[name, j, parity] = min(orbit)

    def map_of(self, entry, where):
        named = entry.get("prototile", entry.get("tile", ...))
        if not isinstance(entry.get("reflect"), bool) or (named is not ... and named not in self.points):
            raise Problem(f"{where}: needs a true/false reflect, and a prototile of the description where it names one")
        return {"linear": self.F.number(entry["linear"], f"{where} linear"),
                "offset": self.F.number(entry["offset"], f"{where} offset"), "reflect": entry["reflect"] is True}

    def apply(self, m, x):
        F = self.F
        return F.add(F.times(m["linear"], F.conj(x) if m["reflect"] else x), m["offset"])

    def compose(self, outer, inner):
        """outer after inner."""
        F = self.F
        lin = inner["linear"] if not outer["reflect"] else F.conj(inner["linear"])
        off = inner["offset"] if not outer["reflect"] else F.conj(inner["offset"])
        return {"linear": F.times(outer["linear"], lin), "offset": F.add(F.times(outer["linear"], off), outer["offset"]),
                "reflect": outer["reflect"] != inner["reflect"]}

    def divide(self, x, y):
        F = self.F
        norm = F.add2(F.mul2(y[0], y[0]), F.mul2(F.s2, F.mul2(y[1], y[1])))
        inv = inverse2(norm, F.d)
        top = F.times(x, F.conj(y))
        return (F.mul2(top[0], inv), F.mul2(top[1], inv))

    def invert(self, m):
        F = self.F
        a = self.divide(((Fraction(1), Fraction(0)), (Fraction(0), Fraction(0))), m["linear"])
        ca, cb = (F.conj(a), F.conj(m["offset"])) if m["reflect"] else (a, m["offset"])
        minus_b = F.minus(ZERO, F.times(ca, cb))
        return {"linear": ca, "offset": minus_b, "reflect": m["reflect"]}

    def placed(self, name, m):
        """The points of prototile ``name`` under map m, as [(symbol, value)] in the prototile's order."""
        return [(s, self.apply(m, p)) for s, p in self.points[name]]

    def candidates(self, name):
        """Every isometry of the prototile's points onto themselves keeping its glue edge."""
        F, pts = self.F, [p for _, p in self.points[name]]
        m, index = len(pts), {p: i for i, p in enumerate(pts)}
        glue = {i for i, (s, _) in enumerate(self.points[name]) if s in self.glue.get(name, ())}
        out = []
        for reflect in (False, True):
            for j in range(m):
                source = F.minus(pts[1], pts[0])
                a = self.divide(F.minus(pts[(j - 1) % m if reflect else (j + 1) % m], pts[j]),
                                F.conj(source) if reflect else source)
                g = {"linear": a, "offset": F.minus(pts[j], F.times(a, F.conj(pts[0]) if reflect else pts[0])),
                     "reflect": reflect}
                images = [self.apply(g, p) for p in pts]
                if all(image in index for image in images) and len(set(images)) == m:
                    perm = [index[image] for image in images]
                    if {perm[i] for i in glue} == glue:
                        out.append(g | {"perm": perm})
        return out

    def symmetry_groups(self):
        """Per prototile the greatest family of candidates s such that every child c turned by s is a
        child c' of the same prototile placed by one of that prototile's members: s o c = c' o t."""
        groups = {name: self.candidates(name) for name in self.points}
        changed = True
        while changed:
            changed = False
            for name in groups:
                kept = [s for s in groups[name] if all(
                    any(self.same(self.compose(s, c), self.compose(c2, t))
                        for c2 in self.slots[name] if c2["tile"] == c["tile"] for t in groups[c["tile"]])
                    for c in self.slots[name])]
                changed |= len(kept) != len(groups[name])
                groups[name] = kept
        return groups

    @staticmethod
    def same(f, g):
        return (f["linear"], f["offset"], f["reflect"]) == (g["linear"], g["offset"], g["reflect"])


ONE = ((Fraction(1), Fraction(0)), (Fraction(0), Fraction(0)))


def ints(value):
    """An exact number as a tuple of integers, a cheap key (a Fraction's hash costs a modular inverse)."""
    (a, b), (c, e) = value
    return (a.numerator, a.denominator, b.numerator, b.denominator, c.numerator, c.denominator,
            e.numerator, e.denominator)


class Placed:
    """One tile in some frame: its prototile, parity in that frame, and points counter-clockwise of
    its prototile's order (so clockwise in the frame when reflected)."""

    def __new__(cls, geometry, name, m):
        key = (name, ints(m["linear"]), ints(m["offset"]), m["reflect"])
        if key not in geometry.placements:  # the same neighbours recur in the frames of many configurations
            tile = super().__new__(cls)
            tile.key, tile.name, tile.reflect, tile.map = key, name, m["reflect"], m
            tile.points = geometry.placed(name, m)
            tile.at = {ints(v): i for i, (_, v) in enumerate(tile.points)}
            geometry.placements[key] = tile
        return geometry.placements[key]



def reading(geometry, own, others):
    """The string of tile ``own`` read off ``others`` (both placed in one frame, oriented as the
    plane): at each of its points in its prototile's order, its own token, then the tokens of every
    other tile with a point there, counter-clockwise round the point when ``own`` is unreflected and
    clockwise when it is reflected (that is, counter-clockwise in the mirror image)."""
    F = geometry.F
    lists = []
    for i, (_, p) in enumerate(own.points):
        key = ints(p)
        meeting = [(tile, tile.at[key]) for tile in others if key in tile.at]
        def start(tile, j):  # where the tile's wedge at p begins, turning the reading's way
            k = len(tile.points)
            v = F.minus(tile.points[(j + (1 if tile.reflect == own.reflect else -1)) % k][1], p)
            return F.conj(v) if own.reflect else v
        first = start(own, i)
        meeting.sort(key=cmp_to_key(lambda x, y: angle_order(F, first, start(*x), start(*y))))
        lists.append(token(geometry, own, i) + "".join(token(geometry, t, j) for t, j in meeting))
    return "-".join(lists)


def token(geometry, tile, j):
    return geometry.tokens[tile.name, j, tile.reflect]


def angle_order(F, start, u, v):
    """-1 when u comes before v turning counter-clockwise from start (u, v not the same direction)."""
    hu, hv = F.turn(start, u), F.turn(start, v)
    if hu != hv:
        return -1 if hu < hv else 1
    return -1 if F.cross(u, v) > 0 else 1


def least_reading(geometry, name, placement, tiles):
    """The least string of the tile placed by ``placement`` over its labellings (placed by
    placement o g for each symmetry g of its prototile). A prototile with a mirror symmetry is
    written unreflected: only the labellings under which it is unreflected count."""
    mirror = any(g["reflect"] for g in geometry.symmetries[name])
    return min(reading(geometry, Placed(geometry, name, geometry.compose(placement, g)), tiles)
               for g in geometry.symmetries[name] if not (mirror and placement["reflect"] != g["reflect"]))


def floats(geometry, value):
    """A double near an exact point, for choosing which pairs to compare exactly (never deciding)."""
    (a, b), (c, e) = value
    r, s = geometry.F.doubles
    return float(a) + float(b) * r, s * (float(c) + float(e) * r)


def box(geometry, tile, margin=1e-9):
    xs, ys = zip(*(floats(geometry, v) for _, v in tile.points))
    return min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin


def in_closed(geometry, p, tile):
    """Whether p lies in the closed polygon ``tile`` (exact winding number; on the boundary counts)."""
    F, pts = geometry.F, [v for _, v in tile.points]
    winding = 0
    for a, b in zip(pts, pts[1:] + pts[:1]):
        side = F.cross(F.minus(b, a), F.minus(p, a))
        if side == 0 and F.dot(F.minus(p, a), F.minus(p, b)) <= 0:
            return True
        ya, yb, yp = a[1], b[1], p[1]
        if F.sign(F.sub(ya, yp)) <= 0 < F.sign(F.sub(yb, yp)) and side > 0:
            winding += 1
        elif F.sign(F.sub(yb, yp)) <= 0 < F.sign(F.sub(ya, yp)) and side < 0:
            winding -= 1
    return winding != 0


def tiles_touch(geometry, s, t):
    """Two tiles of one tiling touch exactly when a point of one lies in the other (remembered: the
    same pair recurs in the frames of many configurations)."""
    key = (s.key, t.key)
    if key not in geometry.touching:
        geometry.touching[key] = exact_touches(geometry, s, t)
    return geometry.touching[key]


def exact_touches(geometry, s, t):
    bs, bt = box(geometry, s), box(geometry, t)
    if bs[1] < bt[0] or bt[1] < bs[0] or bs[3] < bt[2] or bt[3] < bs[2]:
        return False
    return any(in_closed(geometry, v, t) for _, v in s.points) or any(in_closed(geometry, v, s) for _, v in t.points)


def check_system_strings(geometry, rows):
    """Each string is the least reading of its tile off its collar; a mirror-symmetric prototile is
    written unreflected; every collar tile meets one of the tile's points."""
    for row in rows:
        name = row["prototile"]
        if row["reflected"] and any(g["reflect"] for g in geometry.symmetries[name]):
            raise Problem(f"configuration {row['id']}: {name} has a mirror symmetry but is written reflected")
        placement = {"linear": ONE, "offset": ZERO, "reflect": row["reflected"]}
        own = Placed(geometry, name, placement)
        collar = [Placed(geometry, e["prototile"], geometry.map_of(e, f"configuration {row['id']} collar"))
                  for e in row["collar"]]
        if any(not (tile.at.keys() & own.at.keys()) for tile in collar):
            raise Problem(f"configuration {row['id']}: a collar tile meets none of the tile's points")
        if least_reading(geometry, name, placement, collar) != row["string"]:
            raise Problem(f"configuration {row['id']}: its string is not the one read off its collar")


def check_children(geometry, table):
    """Subdivide each tile and its collar once: each child's least string, read off the pieces, is the
    string of its id, and every piece touching a child has a point at one of the child's points."""
    rows = table["configurations"]
    for row in rows:
        own_map = {"linear": ONE, "offset": ZERO, "reflect": row["reflected"]}
        parents = [(row["prototile"], own_map)] + [(e["prototile"], geometry.map_of(e, "collar")) for e in row["collar"]]
        pieces = [Placed(geometry, slot["tile"], geometry.compose(m, slot))
                  for name, m in parents for slot in geometry.slots[name]]
        maps = row.get("child_maps") or table["system"]["substitution"][row["prototile"]]
        for k, (c, entry) in enumerate(zip(row["children"], maps)):
            placement = geometry.compose(own_map, geometry.map_of(entry, f"configuration {row['id']} child {k}"))
            child = Placed(geometry, rows[c]["prototile"], placement)
            others = [p for p in pieces if p.at.keys() != child.at.keys()]
            if least_reading(geometry, child.name, placement, others) != rows[c]["string"]:
                raise Problem(f"configuration {row['id']}: child {k}'s string read off the subdivided collar is not "
                              f"that of id {c}")
            for p in others:
                if not (p.at.keys() & child.at.keys()) and tiles_touch(geometry, p, child):
                    raise Problem(f"configuration {row['id']}: a piece touches child {k} away from its points, "
                                  f"so the child's string does not determine its collar")


def corner(geometry, tile, j):
    """Whether the tile turns at its point j (not a point in the middle of an edge)."""
    F, k = geometry.F, len(tile.points)
    before, here, after = (tile.points[(j + d) % k][1] for d in (-1, 0, 1))
    return F.cross(F.minus(here, before), F.minus(after, here)) != 0


def star_at(geometry, own, i, others):
    """The vertex star at point i of ``own``: every tile there counter-clockwise, each its token, a
    glued half-tile and its mirror partner as one token (Xx), in least rotation (as token lists);
    None where no tile has a corner. Also the number of tiles there."""
    F, p = geometry.F, own.points[i][1]
    key = ints(p)
    meeting = [(own, i)] + [(t, t.at[key]) for t in others if key in t.at]
    if not any(corner(geometry, t, j) for t, j in meeting):
        return None, len(meeting)

    def edges(tile, j):  # (start, end) edge of the tile's wedge, counter-clockwise, as point pairs
        k = len(tile.points)
        ahead, behind = (j, (j + 1) % k), ((j - 1) % k, j)
        return (behind, ahead) if tile.reflect else (ahead, behind)

    def start(tile, j):
        k = len(tile.points)
        return F.minus(tile.points[(j + (-1 if tile.reflect else 1)) % k][1], p)

    first = start(own, i)
    meeting.sort(key=cmp_to_key(lambda x, y: 0 if x is y else angle_order(F, first, start(*x), start(*y))))
    glue = {}
    for t, j in meeting:
        names = geometry.glue.get(t.name)
        symbols = [s for s, _ in geometry.points[t.name]]
        pair = None if names is None else (symbols.index(names[0]), symbols.index(names[1]))
        s_edge, e_edge = edges(t, j)
        glue[id(t)] = (pair is not None and s_edge == pair, pair is not None and e_edge == pair)
    n = len(meeting)
    shift = 0  # rotate so that no glued pair straddles the start
    while shift < n and glue[id(meeting[shift][0])][0] and glue[id(meeting[shift - 1][0])][1] \
            and meeting[shift][0].name == meeting[shift - 1][0].name:
        shift += 1
    meeting = meeting[shift:] + meeting[:shift]
    tokens, at = [], 0
    while at < n:
        (t, j) = meeting[at]
        if at + 1 < n and glue[id(t)][1] and glue[id(meeting[at + 1][0])][0] and meeting[at + 1][0].name == t.name:
            tokens.append("(" + token(geometry, t, j) + token(geometry, *meeting[at + 1]) + ")")
            at += 2
        else:
            tokens.append(token(geometry, t, j))
            at += 1
    return "".join(min(tuple(tokens[k:] + tokens[:k]) for k in range(len(tokens)))), n


def check_system_stars(geometry, table, freq):
    """The decorated vertex stars and their frequencies, from the collars: per star the sum over
    configurations c of f_c (points of c showing it) / (tiles there)."""
    F, found = geometry.F, {}
    for row, f in zip(table["configurations"], freq):
        own = Placed(geometry, row["prototile"], {"linear": ONE, "offset": ZERO, "reflect": row["reflected"]})
        others = [Placed(geometry, e["prototile"], geometry.map_of(e, "collar")) for e in row["collar"]]
        for i in range(len(own.points)):
            star, n = star_at(geometry, own, i, others)
            if star is not None:
                total = found.get(star, (Fraction(0), Fraction(0)))
                found[star] = (total[0] + f[0] / n, total[1] + f[1] / n)
    stars = table["vertex_stars"]
    listed = dict(zip(stars["decorated"], stars["frequencies"]))
    if sorted(found) != stars["decorated"]:
        raise Problem(f"vertex_stars: the collars show {len(found)} stars, not the {len(stars['decorated'])} listed")
    for star, value in found.items():
        if surd(listed[star], f"vertex star {star} frequency", {F.d}) != value:
            raise Problem(f"vertex star {star}: its frequency is not {listed[star]}")


def check_pinwheel(system):
    """The pinwheel's description is DESIGN.md section 1's: P and the corners of its five children."""
    field = Field(system["field"]) if system["field"] == 4 else None
    if field is None or len(system["prototiles"]) != 1:
        raise Problem("the pinwheel's description is not one prototile in Q(i) (DESIGN.md section 1)")

    def point(text, where):
        (re_, _), (im, _) = field.number(text, where)  # in Q(i): sin(2 pi / 4) = 1, no square roots
        return (re_, im)

    proto = system["prototiles"][0]
    points = {name: point(v, f"prototile point {name}") for name, v in proto["points"]}
    if points != {k: tuple(Fraction(x) for x in v) for k, v in P.items()}:
        raise Problem("the pinwheel's prototile is not P of DESIGN.md section 1")
    slots = system["substitution"][proto["name"]]
    if len(slots) != len(CHILDREN):
        raise Problem(f"the pinwheel has {len(slots)} children, not the five of DESIGN.md section 1")
    for k, (slot, (*corners, mirrored)) in enumerate(zip(slots, CHILDREN)):
        lin, off = point(slot["linear"], f"child {k + 1} linear"), point(slot["offset"], f"child {k + 1} offset")
        images = []
        for name in "ABC":
            x, y = points[name]
            y = -y if slot["reflect"] else y  # conj first, then x -> lin * x + off
            images.append((lin[0] * x - lin[1] * y + off[0], lin[1] * x + lin[0] * y + off[1]))
        if images != [tuple(Fraction(v) for v in c) for c in corners] or slot["reflect"] is not mirrored:
            raise Problem(f"child {k + 1} does not send P onto child c{k + 1} of DESIGN.md section 1")


def main(argv):
    path = argv[1] if len(argv) > 1 else "tables/pinwheel/configurations.json"
    try:
        with open(path, encoding="utf-8") as f:
            table = json.load(f)
        if table.get("schema") != SYSTEM:
            raise Problem(f"not a {SYSTEM} table")
        summed = check_sums(path)
        pinwheel = table["system"]["name"] == "pinwheel"
        if pinwheel:
            check_pinwheel(table["system"])
        n, stars = check_system(table)
    except Problem as error:
        print(f"{path}: {error}", file=sys.stderr)
        return 2
    except (OSError, ValueError, KeyError, IndexError, TypeError, AttributeError, ZeroDivisionError,
            RecursionError) as error:
        print(f"{path}: not a configuration table: {type(error).__name__}: {error}", file=sys.stderr)
        return 2
    print(f"{path}: OK: {n} configurations ({table['system']['name']}),"
          f" {'SHA256SUMS, ' if summed else ''}{'the description of DESIGN.md section 1, ' if pinwheel else ''}"
          f"ids in string order, every string read off its collar,"
          f" every child's string off the subdivided collar and nothing else touching the child,"
          f" frequencies positive summing to 1 with f M = {table['area_factor']} f, M irreducible,"
          f" {stars} vertex stars and their frequencies from the collars")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
