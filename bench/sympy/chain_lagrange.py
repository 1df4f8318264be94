#!/usr/bin/env python3
"""SymPy baseline for `walker-bench chains`: the stance dynamics of a planar N-link pendulum chain
with sympy.physics.mechanics.LagrangesMethod.

The chain is the one bench/src/chain.rs writes: link 1 pinned at its foot to the ground, link k
hanging from the top of link k-1, a point mass m_k [kg] at the top of link k of length l_k [m],
absolute angles q_k [rad] from the vertical, gravity g [m/s^2] along -z. The timed part builds the
kinematics and the Lagrangian and forms Lagrange's equations, the mass matrix and the forcing
vector (no simplification), measured with time.process_time (CPU time of this process, the
import of SymPy excluded). Sizes are measured after the clock stops, with q_k(t) and their
derivatives replaced by plain symbols: characters of str(M) + str(forcing), and
sympy.count_ops of both.

Prints one JSON line per N: {"n": N, "cpu_s": ..., "bytes": ..., "ops": ..., "sympy": version}.
Usage: python3 chain_lagrange.py 2 4 8

With --compare FILE (one N only), FILE is `walker derive`'s text output for the same chain, and
the line also says whether its M equals SymPy's mass matrix and its c + g equals minus SymPy's
forcing, at three seeded random points (relative agreement 1e-9): "agrees": true or false.
"""

import json
import random
import re
import sys
import time

import sympy as sp
from sympy.physics.mechanics import (
    LagrangesMethod,
    Lagrangian,
    Particle,
    Point,
    ReferenceFrame,
    dynamicsymbols,
)
from sympy.parsing.sympy_parser import convert_xor, parse_expr, standard_transformations


def chain(n):
    """Mass matrix and forcing of the n-link chain, and the coordinates."""
    q = dynamicsymbols(f"q1:{n + 1}")
    m = sp.symbols(f"m1:{n + 1}")
    l = sp.symbols(f"l1:{n + 1}")
    g = sp.Symbol("g")
    frame = ReferenceFrame("N")
    origin = Point("O")
    origin.set_vel(frame, 0)
    prev = origin
    particles = []
    for k in range(n):
        # Top of link k: l_k along the link's axis, at angle q_k from the vertical (z).
        top = prev.locatenew(f"P{k + 1}", l[k] * (sp.sin(q[k]) * frame.x + sp.cos(q[k]) * frame.z))
        top.set_vel(frame, top.pos_from(origin).dt(frame))
        p = Particle(f"p{k + 1}", top, m[k])
        p.potential_energy = m[k] * g * top.pos_from(origin).dot(frame.z)
        particles.append(p)
        prev = top
    lagrangian = Lagrangian(frame, *particles)
    lm = LagrangesMethod(lagrangian, q)
    lm.form_lagranges_equations()
    return lm.mass_matrix, lm.forcing, q


def plain(expr, q):
    """expr with q_k(t) and their time derivatives as plain symbols (q_k, q_k_dot)."""
    t = dynamicsymbols._t
    sub = {}
    for qk in q:
        name = str(qk.func)
        sub[qk.diff(t, 2)] = sp.Symbol(f"{name}_ddot")
        sub[qk.diff(t)] = sp.Symbol(f"{name}_dot")
    expr = expr.xreplace(sub)
    return expr.xreplace({qk: sp.Symbol(str(qk.func)) for qk in q})


def printed_matrix(lines, name):
    """The matrix `name` of a walker derive text output: `NAME =` then `  [e,  e]` rows."""
    start = lines.index(f"{name} =") + 1
    rows = []
    for line in lines[start:]:
        if not line.startswith("  ["):
            break
        rows.append(line.strip()[1:-1].split(","))
    names = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", " ".join(",".join(r) for r in rows)))
    local = {k: sp.Symbol(k) for k in names if k not in ("sin", "cos", "sqrt", "pi")}
    how = standard_transformations + (convert_xor,)
    return sp.Matrix(
        [[parse_expr(e, local_dict=local, transformations=how) for e in r] for r in rows]
    )


def agrees(path, mass, forcing):
    """Whether walker's printed M and c + g match SymPy's M and -forcing at random points."""
    lines = open(path, encoding="utf-8").read().splitlines()
    ours_m = printed_matrix(lines, "M")
    ours_f = -(printed_matrix(lines, "c") + printed_matrix(lines, "g"))
    if ours_m.shape != mass.shape or ours_f.shape != forcing.shape:
        return False
    symbols = sorted(
        ours_m.free_symbols | ours_f.free_symbols | mass.free_symbols | forcing.free_symbols,
        key=str,
    )
    rng = random.Random(1)
    for _ in range(3):
        at = {s: sp.Float(rng.uniform(0.2, 1.2)) for s in symbols}
        for a, b in zip(list(ours_m) + list(ours_f), list(mass) + list(forcing)):
            x, y = float(a.xreplace(at)), float(b.xreplace(at))
            if abs(x - y) > 1e-9 * max(1.0, abs(x), abs(y)):
                return False
    return True


def main(args):
    compare = None
    if "--compare" in args:
        i = args.index("--compare")
        compare = args[i + 1]
        args = args[:i] + args[i + 2 :]
    for n in (int(a) for a in args):
        t0 = time.process_time()
        mass, forcing, q = chain(n)
        cpu = time.process_time() - t0
        mass, forcing = plain(mass, q), plain(forcing, q)
        size = len(str(mass)) + len(str(forcing))
        ops = int(sp.count_ops(mass) + sp.count_ops(forcing))
        row = {"n": n, "cpu_s": cpu, "bytes": size, "ops": ops, "sympy": sp.__version__}
        if compare:
            row["agrees"] = agrees(compare, mass, forcing)
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:] or ["2", "4", "8"])
