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
"""

import json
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


def main(args):
    for n in (int(a) for a in args):
        t0 = time.process_time()
        mass, forcing, q = chain(n)
        cpu = time.process_time() - t0
        mass, forcing = plain(mass, q), plain(forcing, q)
        size = len(str(mass)) + len(str(forcing))
        ops = int(sp.count_ops(mass) + sp.count_ops(forcing))
        row = {"n": n, "cpu_s": cpu, "bytes": size, "ops": ops, "sympy": sp.__version__}
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:] or ["2", "4", "8"])
