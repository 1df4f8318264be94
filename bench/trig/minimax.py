#!/usr/bin/env python3
"""Minimax coefficients of the sine and cosine series in sim/src/model/trig.rs (Remez exchange).

On |r| <= pi/4, with z = r^2:
    sin r = r + r z P(z),  P of degree 5 (the r^3 .. r^13 terms),
    cos r = 1 + z Q(z),    Q of degree 6 (the r^2 .. r^14 terms),
each chosen to make the largest *relative* error of sin r and cos r on the interval as small as it
can be (the error equioscillates). The script prints the coefficients rounded to doubles (as Rust
literals), and the largest relative error with the rounded coefficients, evaluated exactly (in
mpmath at 60 digits) on a dense grid: it must stay far below the half ulp (1.1e-16) that the
double result rounds to.

Run: python3 bench/trig/minimax.py   (needs mpmath, which sympy brings; about four minutes)
"""

import mpmath as mp

mp.mp.dps = 60
B = (mp.pi / 4) ** 2  # z = r^2 on [0, (pi/4)^2]
A = B * mp.mpf("1e-8")  # the weight vanishes at z = 0: start just above it


def sin_target(z):
    r = mp.sqrt(z)
    return (mp.sin(r) - r) / (r * z), z * r / mp.sin(r)  # value, weight (relative error)


def cos_target(z):
    r = mp.sqrt(z)
    return (mp.cos(r) - 1) / z, z / mp.cos(r)


def poly(c, z):
    s = mp.mpf(0)
    for v in reversed(c):
        s = s * z + v
    return s


def remez(target, degree, rounds=30):
    n = degree + 2
    # Chebyshev extrema on [A, B] as the first reference.
    nodes = [(A + B) / 2 - (B - A) / 2 * mp.cos(mp.pi * i / (n - 1)) for i in range(n)]
    for _ in range(rounds):
        # sum c_j z_i^j + (-1)^i E / w(z_i) = F(z_i)
        rows, rhs = [], []
        for i, z in enumerate(nodes):
            f, w = target(z)
            rows.append([z**j for j in range(degree + 1)] + [(-1) ** i / w])
            rhs.append(f)
        sol = mp.lu_solve(mp.matrix(rows), mp.matrix(rhs))
        c = [sol[j] for j in range(degree + 1)]

        def err(z):
            f, w = target(z)
            return w * (f - poly(c, z))

        # The error's extrema: a dense grid, then the largest |err| in each run of one sign.
        grid = [A + (B - A) * (1 - mp.cos(mp.pi * k / 4000)) / 2 for k in range(4001)]
        vals = [err(z) for z in grid]
        ext, k = [], 0
        while k < len(grid):
            j, best = k, k
            while j < len(grid) and mp.sign(vals[j]) == mp.sign(vals[k]):
                if abs(vals[j]) > abs(vals[best]):
                    best = j
                j += 1
            ext.append(grid[best])
            k = j
        if len(ext) < n:
            break
        # Keep n alternating extrema: drop the end one with the smaller error until n remain.
        while len(ext) > n:
            if abs(err(ext[0])) < abs(err(ext[-1])):
                ext.pop(0)
            else:
                ext.pop()
        nodes = ext
    return c


def worst(c, target):
    grid = [A + (B - A) * k / 20000 for k in range(20001)]
    return max(abs(target(z)[1] * (target(z)[0] - poly(c, z))) for z in grid)


def rounded_remez(target, degree):
    """The minimax coefficients rounded to doubles one at a time, lowest first, the rest fitted
    again around each rounded one (the rounding of the large low-order coefficients is what
    costs accuracy; the small high-order ones absorb it)."""
    fixed = []
    for k in range(degree + 1):

        def rest(z, k=k):
            # F = sum fixed_j z^j + z^k R(z): fit R, with the weight scaled by z^k.
            f, w = target(z)
            return (f - poly(fixed, z)) / z**k, w * z**k

        c = remez(rest, degree - k)
        fixed.append(mp.mpf(float(c[0])))
    return fixed


for name, target, degree in [("SIN", sin_target, 5), ("COS", cos_target, 6)]:
    c = remez(target, degree)
    rounded = rounded_remez(target, degree)
    print(f"{name} (degree {degree} in z):")
    for v in rounded:
        print(f"    {float(v)!r},")
    print(f"  largest relative error, rounded coefficients: {mp.nstr(worst(rounded, target), 3)}")
    print(f"  (exact coefficients: {mp.nstr(worst(c, target), 3)})")
