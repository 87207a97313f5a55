#!/usr/bin/python3
"""Derives kAtanPoly of atan2.hpp: atan(t) = t + t^3 g(t^2) for |t| <= tan(pi/8), g a degree-10
polynomial in s = t^2, the minimax fit (absolute error) on [0, tan^2(pi/8) (1 + 2^-30)] by a
Remez exchange in exact rational arithmetic against the series g(s) = sum_k (-1)^(k+1) s^k/(2k+3)
(Decimal, 60 digits). Prints the coefficients rounded to double and the error bound of the
rounded polynomial (evaluated exactly). Standard library only; about a minute.
    /usr/bin/python3 src/detail/atan2_fit.py
"""
from decimal import Decimal, getcontext
from fractions import Fraction
import math

getcontext().prec = 60
TERMS = 11
S_MAX = Fraction((math.sqrt(2) - 1) ** 2) * Fraction(1 + 2 ** -30)


def g_exact(s):
    s = Decimal(s.numerator) / Decimal(s.denominator)
    total, power, k = Decimal(0), Decimal(1), 0
    while True:
        term = power / (2 * k + 3)
        total += -term if k % 2 == 0 else term
        if term < Decimal(10) ** -58:
            return Fraction(total)
        power *= s
        k += 1


def solve(a, b):
    """Exact Gaussian elimination."""
    n = len(b)
    m = [row[:] + [v] for row, v in zip(a, b)]
    for i in range(n):
        pivot = max(range(i, n), key=lambda r: abs(m[r][i]))
        m[i], m[pivot] = m[pivot], m[i]
        for r in range(i + 1, n):
            f = m[r][i] / m[i][i]
            for c in range(i, n + 1):
                m[r][c] -= f * m[i][c]
    x = [Fraction(0)] * n
    for i in reversed(range(n)):
        x[i] = (m[i][n] - sum(m[i][c] * x[c] for c in range(i + 1, n))) / m[i][i]
    return x


def remez(terms, iterations=8):
    count = terms + 1
    ref = [Fraction(float(S_MAX) / 2 * (1 - math.cos(math.pi * i / (count - 1))))
           for i in range(count)]
    grid = [S_MAX * Fraction(i, 4000) for i in range(4001)]
    cache = {}

    def g(s):
        if s not in cache:
            cache[s] = g_exact(s)
        return cache[s]

    for _ in range(iterations):
        rows = [[p ** j for j in range(terms)] + [Fraction((-1) ** i)] for i, p in enumerate(ref)]
        coefficients = solve(rows, [g(p) for p in ref])[:terms]
        err = [float(sum(c * s ** j for j, c in enumerate(coefficients)) - g(s)) for s in grid]
        extrema = [i for i in range(len(grid))
                   if i in (0, len(grid) - 1) or abs(err[i]) >= max(abs(err[i - 1]), abs(err[i + 1]))]
        alternating = []
        for i in extrema:
            if alternating and (err[i] > 0) == (err[alternating[-1]] > 0):
                if abs(err[i]) > abs(err[alternating[-1]]):
                    alternating[-1] = i
            else:
                alternating.append(i)
        while len(alternating) > count:
            alternating.pop(0 if abs(err[alternating[0]]) < abs(err[alternating[-1]]) else -1)
        if len(alternating) == count:
            ref = [grid[i] for i in alternating]
    return coefficients


def main():
    rounded = [float(c) for c in remez(TERMS)]
    grid = [S_MAX * Fraction(i, 3000) for i in range(3001)]
    bound = max(abs(float(sum(Fraction(c) * s ** j for j, c in enumerate(rounded)) - g_exact(s)))
                for s in grid)
    print("inline constexpr double kAtanPoly[%d] = {" % TERMS)
    print("    " + ", ".join(repr(c) for c in rounded) + "};")
    print("|g - poly| <= %.3g on [0, %.6g]; relative error added to atan(t) <= %.3g"
          % (bound, float(S_MAX), bound * float(S_MAX)))


if __name__ == "__main__":
    main()
