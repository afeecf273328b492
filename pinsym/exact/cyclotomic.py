"""Exact numbers of the cyclotomic fields Q(z), z = exp(2*pi*i/n): the coordinates of tiling systems.

A point of the plane is a complex number; a tiling whose tiles turn by multiples of 2*pi/n (and
scale by numbers of the same field) has every vertex in Q(z). An element is an integer vector
over the power basis 1, z, ..., z**(deg-1) (deg = phi(n)), held in numpy ``int64`` arrays with a
fall-back to Python integers (``object`` arrays) whenever a product could overflow, so the fast
path is never wrong. Signs are exact: the real part and the imaginary part divided by sin(2*pi/n)
lie in the real subfield Q(sqrt d) (d = 1, 2, 3 or 5 for the supported n), where the sign of
``a + b*sqrt d`` is decided by comparing ``a*a`` with ``d*b*b``.

>>> F = field(10)
>>> phi = F.parse("1+z^2-z^3")            # the golden ratio, 2*cos(pi/5)
>>> F.real_text(F.mul(phi, phi)), int(F.sign_re(F.sub(F.mul(phi, phi), F.parse("3"))))
('3/2+1/2*sqrt5', -1)

The sympy reference (:func:`reference`) computes the same values as exact radicals; tests compare
the two on random elements.
"""

from __future__ import annotations

import re
from fractions import Fraction
from functools import cached_property, lru_cache
from math import gcd

import numpy as np

from pinsym.exact.text import exact_number

__all__ = ["SUPPORTED", "CyclotomicField", "field", "reference", "sign_quadratic"]

#: The n whose real subfield is Q or a quadratic field Q(sqrt d): n -> d (1 when the subfield is Q).
SUPPORTED = {3: 1, 4: 1, 6: 1, 5: 5, 10: 5, 8: 2, 12: 3}

_INT64_SAFE = 2 ** 62


def _cyclotomic_coefficients(n: int) -> list[int]:
    """Coefficients (constant first) of the n-th cyclotomic polynomial, by exact division."""
    def divide(num, den):
        num = num[:]
        out = [0] * (len(num) - len(den) + 1)
        for i in range(len(out) - 1, -1, -1):
            out[i] = num[i + len(den) - 1] // den[-1]
            for j, c in enumerate(den):
                num[i + j] -= out[i] * c
        if any(num):
            raise ArithmeticError("inexact division")
        return out

    poly = [-1] + [0] * (n - 1) + [1]  # x**n - 1
    for m in range(1, n):
        if n % m == 0:
            poly = divide(poly, _cyclotomic_coefficients(m))
    return poly


def sign_quadratic(a, b, d: int):
    """Exact signs of ``a + b*sqrt(d)`` for integer arrays ``a``, ``b`` (elementwise, -1/0/1).

    >>> sign_quadratic(np.array([-2, 3]), np.array([1, -1]), 5).tolist()
    [1, 1]
    """
    shape = np.broadcast_shapes(np.shape(a), np.shape(b))
    a, b = np.atleast_1d(np.asarray(a)), np.atleast_1d(np.asarray(b))
    big = max(int(np.max(np.abs(np.atleast_1d(a)), initial=0)), int(np.max(np.abs(np.atleast_1d(b)), initial=0)))
    if big * big * max(d, 1) >= _INT64_SAFE:
        a, b = a.astype(object), b.astype(object)
    sa = (a > 0).astype(np.int64) - (a < 0).astype(np.int64)
    sb = (b > 0).astype(np.int64) - (b < 0).astype(np.int64)
    gap = a * a - d * b * b
    diff = (gap > 0).astype(np.int64) - (gap < 0).astype(np.int64)
    mixed = np.where(diff > 0, sa, np.where(diff < 0, sb, 0))
    return np.where((sa == sb) | (sb == 0), sa, np.where(sa == 0, sb, mixed)).astype(np.int64).reshape(shape)


class CyclotomicField:
    """Q(z), z = exp(2*pi*i/n), on integer coordinate vectors; made once per n by :func:`field`."""

    def __init__(self, n: int):
        if n not in SUPPORTED:
            raise ValueError(f"field: n must be one of {sorted(SUPPORTED)} (real subfield Q or quadratic), got {n}")
        self.n, self.d = n, SUPPORTED[n]
        poly = _cyclotomic_coefficients(n)
        self.deg = deg = len(poly) - 1
        powers = [[int(k == j) for j in range(deg)] for k in range(deg)]
        while len(powers) < n:  # z**k for k >= deg, reduced by the monic cyclotomic polynomial
            last = powers[-1]
            shifted = [0] + last[:-1]
            top = last[-1]
            powers.append([shifted[j] - top * poly[j] for j in range(deg)])
        self.powers = np.array(powers, dtype=np.int64)
        self._table = np.array([[powers[(i + j) % n] for j in range(deg)] for i in range(deg)], dtype=np.int64)
        self._conj = np.array([powers[(n - k) % n] for k in range(deg)], dtype=np.int64)
        self._float = np.array([complex(np.exp(2j * np.pi * k / n)) for k in range(deg)])
        self.zero = np.zeros(deg, dtype=np.int64)
        self.one = np.eye(deg, dtype=np.int64)[0]

    @cached_property
    def _parts(self):
        """(den, re, im): the power basis's real parts and imaginary parts over sin(2 pi / n), as
        integer pairs over ``den`` in Q(sqrt d); derived with sympy once, when first needed, so that
        parsing and arithmetic (what a sampler reading a table does) load no sympy."""
        from sympy import Rational, cos, expand, pi, sqrt

        n, deg = self.n, self.deg
        c = cos(2 * pi / n)
        cheb = [Rational(0), Rational(1)]  # U_{k-1}(c), k = 0, 1, ...: sin(k t) = sin(t) U_{k-1}(cos t)
        while len(cheb) < deg:
            cheb.append(expand(2 * c * cheb[-1] - cheb[-2]))
        re_parts = [self._split(expand(cos(2 * pi * k / n)), sqrt(self.d)) for k in range(deg)]
        im_parts = [self._split(expand(cheb[k]), sqrt(self.d)) for k in range(deg)]
        den = 1
        for a, b in re_parts + im_parts:
            den = den * a.denominator // gcd(den, a.denominator)
            den = den * b.denominator // gcd(den, b.denominator)
        return (den, np.array([[int(a * den), int(b * den)] for a, b in re_parts], dtype=np.int64),
                np.array([[int(a * den), int(b * den)] for a, b in im_parts], dtype=np.int64))

    @property
    def _den(self) -> int:
        return self._parts[0]

    @property
    def _re(self) -> np.ndarray:
        return self._parts[1]

    @property
    def _im(self) -> np.ndarray:
        return self._parts[2]

    def _split(self, value, root) -> tuple[Fraction, Fraction]:
        b = value.coeff(root) if self.d != 1 else 0
        a = value - b * root if self.d != 1 else value
        a, b = Fraction(str(a)), Fraction(str(b))
        if self.d == 1:
            return a + b, Fraction(0)
        return a, b

    # -- arithmetic on integer vectors (..., deg) ------------------------------------------------
    def _ints(self, *xs):
        big = max((int(np.max(np.abs(np.atleast_1d(x)), initial=0)) for x in xs), default=0)
        wide = big * big * self.deg * int(np.abs(self._table).max()) >= _INT64_SAFE
        return [np.asarray(x, dtype=object if wide or np.asarray(x).dtype == object else np.int64) for x in xs]

    def mul(self, x, y):
        """The product of two elements (arrays broadcast over leading axes)."""
        x, y = self._ints(x, y)
        table = self._table.astype(x.dtype)
        outer = x[..., :, None] * y[..., None, :]
        return np.tensordot(outer, table, axes=([-2, -1], [0, 1]))

    @staticmethod
    def add(x, y):
        return np.asarray(x) + np.asarray(y)

    @staticmethod
    def sub(x, y):
        return np.asarray(x) - np.asarray(y)

    def conj(self, x):
        """The complex conjugate (z -> z**-1), still an element of Q(z)."""
        x = np.asarray(x)
        return x @ self._conj.astype(x.dtype)

    def real_part(self, x):
        """``(a, b)`` integer arrays with Re x = (a + b*sqrt d) / den (``den`` = :attr:`denominator`)."""
        x = np.asarray(x)
        r = x @ self._re.astype(x.dtype)
        return r[..., 0], r[..., 1]

    def imag_part(self, x):
        """``(a, b)`` with Im x = sin(2*pi/n) * (a + b*sqrt d) / den."""
        x = np.asarray(x)
        r = x @ self._im.astype(x.dtype)
        return r[..., 0], r[..., 1]

    @property
    def denominator(self) -> int:
        return self._den

    def sign_re(self, x):
        return sign_quadratic(*self.real_part(x), self.d)

    def sign_im(self, x):
        return sign_quadratic(*self.imag_part(x), self.d)

    def cross_sign(self, u, v):
        """Exact sign of cross(u, v) = Im(conj(u) v): the orientation test."""
        return self.sign_im(self.mul(self.conj(u), v))

    def dot_sign(self, u, v):
        """Exact sign of the dot product Re(conj(u) v)."""
        return self.sign_re(self.mul(self.conj(u), v))

    def to_complex(self, x, scale=1):
        """Nearest complex floats, for output and for proposing orders that exact tests confirm."""
        return (np.asarray(x, dtype=float) @ self._float) / scale

    def embed_real(self, a: Fraction, b: Fraction) -> list[Fraction]:
        """The power-basis coefficients of the real number ``a + b*sqrt d`` as an element of Q(z)
        (sqrt d is in Q(z): Re z^k = a_k + b_k sqrt d with b_k != 0 for some k, and Re z^k = (z^k + z^-k)/2)."""
        out = [Fraction(0)] * self.deg
        out[0] += Fraction(a) + (Fraction(b) if self.d == 1 else 0)
        if b and self.d != 1:
            k = next(k for k in range(self.deg) if self._re[k][1] != 0)
            ak, bk = Fraction(int(self._re[k][0]), self._den), Fraction(int(self._re[k][1]), self._den)
            re_k = [Fraction(int(x) + int(y), 2) for x, y in zip(self.powers[k], self.powers[(self.n - k) % self.n])]
            root = [(c - (ak if j == 0 else 0)) / bk for j, c in enumerate(re_k)]  # sqrt d
            out = [o + Fraction(b) * r for o, r in zip(out, root)]
        return out

    # -- exact text ------------------------------------------------------------------------------
    _TERM = re.compile(r"([+-]?)([^+-]+)")

    def parse(self, text: str, denominator: int | None = None):
        """Parse ``"1/2*z^2-z+3"`` (a polynomial in z with rational coefficients) to Fractions, or,
        with ``denominator``, to integers times it. Raises ValueError naming the text."""
        values = self.parse_fractions(text)
        if denominator is None:
            den = 1
            for q in values:
                den = den * q.denominator // gcd(den, q.denominator)
            if den != 1:
                raise ValueError(f"not an integral element of Q(z), z^{self.n} = 1: {text!r}")
            denominator = 1
        return np.array([int(q * denominator) for q in values], dtype=np.int64)

    def parse_fractions(self, text: str) -> list[Fraction]:
        """The Fraction coefficients (power basis) of an element written as a polynomial in z."""
        if not isinstance(text, str):
            raise ValueError(f"not an exact number of Q(z): {text!r} (write it as a string, e.g. \"1/2*z^2\")")
        cleaned = text.replace(" ", "")
        terms = self._TERM.findall(cleaned)
        if not cleaned or "".join(s + t for s, t in terms) != cleaned:
            raise ValueError(f"not an exact number of Q(z), z^{self.n} = 1: {text!r}")
        out = [Fraction(0)] * self.deg
        try:
            for sign, term in terms:
                coeff, power = term, 0
                match = re.fullmatch(r"(?:(.+)\*)?z(?:\^(\d+))?", term)
                if match:
                    coeff = match.group(1) or "1"
                    power = int(match.group(2) or 1)
                value = exact_number(coeff) * (-1 if sign == "-" else 1)
                vec = self.powers[power % self.n]
                for j in range(self.deg):
                    out[j] += value * int(vec[j])
        except (ValueError, ZeroDivisionError):
            raise ValueError(f"not an exact number of Q(z), z^{self.n} = 1: {text!r}") from None
        return out

    def text(self, coefficients) -> str:
        """Canonical text of an element from its power-basis coefficients (ints or Fractions)."""
        parts = []
        for k, c in enumerate(coefficients):
            c = Fraction(c)
            if c == 0:
                continue
            mag = abs(c)
            unit = "" if k == 0 else ("z" if k == 1 else f"z^{k}")
            body = _q(mag) if not unit else (unit if mag == 1 else f"{_q(mag)}*{unit}")
            parts.append(("-" if c < 0 else "+") + body)
        if not parts:
            return "0"
        out = "".join(parts)
        return out[1:] if out.startswith("+") else out

    def real_text(self, x, scale=1) -> str:
        """Canonical text ``a+b*sqrtd`` of a real element (checked real), divided by ``scale``."""
        a, b = self.real_part(x)
        ia, ib = self.imag_part(x)
        if np.any(np.asarray(ia) != 0) or np.any(np.asarray(ib) != 0):
            raise ValueError("real_text: the element is not real")
        return quadratic_text(Fraction(int(a), self._den * scale), Fraction(int(b), self._den * scale), self.d)


def _q(q: Fraction) -> str:
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"


def quadratic_text(a: Fraction, b: Fraction, d: int) -> str:
    """``"a+b*sqrtd"`` in the form pinsym tables use (``"3/2+1/2*sqrt5"``, ``"-sqrt5"``, ``"4"``)."""
    if d == 1:
        a, b = a + b, Fraction(0)
    if b == 0:
        return _q(a)
    tail = f"sqrt{d}" if abs(b) == 1 else f"{_q(abs(b))}*sqrt{d}"
    if a == 0:
        return ("-" if b < 0 else "") + tail
    return _q(a) + ("-" if b < 0 else "+") + tail


__all__.append("quadratic_text")


@lru_cache(maxsize=None)
def field(n: int) -> CyclotomicField:
    """The field Q(exp(2*pi*i/n)), built once."""
    return CyclotomicField(n)


def reference(n: int, coefficients):
    """The sympy value (exact radicals) of an element, the independent road for tests.

    >>> reference(4, [1, 2])
    1 + 2*I
    """
    from sympy import I, Rational, cos, expand, expand_complex, pi, sin

    z = cos(2 * pi / n) + I * sin(2 * pi / n)
    return expand(expand_complex(sum(Rational(int(c)) * z ** k for k, c in enumerate(coefficients))))
