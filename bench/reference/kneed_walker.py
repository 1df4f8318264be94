#!/usr/bin/env python3
"""Independent reference numbers for the point-foot kneed walker (McGeer 1990, Hsu Chen 2007).

Written apart from the project's derivation so that the Rust tests and docs/reproduction.md have
numbers to compare against that did not come out of the same code. Not used by the build.

Model (slope frame: x along the slope, downhill; z normal to it, up; gravity (g sin gamma,
-g cos gamma) [m/s^2]). Coordinates q = [theta1, theta2, theta3] [rad]: stance leg (straight),
swing thigh, swing shank, each the angle of the segment's direction (lower end -> upper end) from
the slope normal, positive forward: the unit vector (sin theta, cos theta). Stance foot at the
origin, hip at L (sin th1, cos th1); point masses (no inertia):
    stance shank ms at a1, stance thigh mt at a1+b1+a2 (from the foot, on the stance leg),
    hip mh, swing thigh mt at hip - b2 e(th2), swing knee at hip - (a2+b2) e(th2),
    swing shank ms at knee - b1 e(th3), swing foot at knee - (a1+b1) e(th3).
State x = [q; q'] [rad, rad/s]; section just after heel strike (theta3 = theta2, theta3' = theta2').

A step: three-link phase until the knee strike (theta3 - theta2 falling through 0), plastic knee
lock, two-link phase (theta3 = theta2) until the heel strike (swing foot height falling through 0
with the swing foot ahead), plastic heel strike with both knees held straight, new foot pinned, old
one released, relabel.

Equations: each phase's Lagrangian in sympy (M(q) q'' = rhs(q, q')), lambdified. Impacts: the
constraint (KKT) solve of the plastic impact in the phase's or the extended coordinates. Checks
that do not share that code: the angular momenta across each impact, computed by hand from the
points' positions and velocities (cross products), and the energy along each phase.

Integration: solve_ivp DOP853, rtol = atol = 1e-12, events located by SciPy on the dense output.
Fixed point: Newton on the return map restricted to the section chart s = [th1, th2, th1', th2']
with central finite differences. Multipliers: the 6x6 Jacobian of the return map from the
variational equations and the saltation matrices of both events (and, as a cross-check, the
eigenvalues of the finite-difference 4x4 Jacobian on the chart). A second integration with
fixed-step RK4 (h = 1e-4 s, events located by a partial RK4 step solved with brentq) repeats the
gait.

Run: python3 bench/reference/kneed_walker.py [--out FILE]  (prints JSON; default FILE
bench/reference/kneed_walker.json next to this script).
"""

import argparse
import json
import math
import os
import sys
import time

import numpy as np
import scipy
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

# Parameters (Hsu Chen 2007): lengths [m], masses [kg], g [m/s^2], slope [rad].
A1, B1, A2, B2 = 0.375, 0.125, 0.175, 0.325
MH, MT, MS = 0.5, 0.5, 0.05
G, GAMMA = 9.81, 0.0504
L = A1 + B1 + A2 + B2  # leg length [m] = 1
GX, GZ = G * math.sin(GAMMA), -G * math.cos(GAMMA)  # gravity in the slope frame [m/s^2]

RTOL = ATOL = 1e-12
T_MAX = 5.0  # longest phase accepted [s]
RK4_H = 1e-4  # fixed RK4 step [s]

# Public fixed point (references.md), measured from the vertical in the public code's sign
# convention: stance, swing thigh, swing shank [rad]; rates [rad/s]; just after heel strike.
PUBLIC_VERTICAL = [0.1877, -0.2884, -0.2884, -1.1014, -0.0399, -0.0399]


# ---------------------------------------------------------------------------------------------
# Derivation (sympy)
# ---------------------------------------------------------------------------------------------


def e(th):
    """Unit vector of a segment at angle th from the slope normal, positive forward."""
    return sp.Matrix([sp.sin(th), sp.cos(th)])


def lagrangian_phase(points, q, w):
    """M(q), rhs(q, w) (so that M q'' = rhs) and the energy T + V of point masses.

    points: list of (mass [kg], position (2x1 sympy Matrix) [m]) as functions of q.
    """
    T = 0
    V = 0
    for m, r in points:
        v = r.jacobian(q) * w
        T += sp.Rational(1, 2) * m * (v.T * v)[0, 0]
        V += m * (-GX * r[0] - GZ * r[1])
    T = sp.expand(T)
    M = sp.hessian(T, w).applyfunc(sp.simplify)
    Lg = T - V
    dLdq = sp.Matrix([sp.diff(Lg, qi) for qi in q])
    p = M * w
    rhs = dLdq - p.jacobian(q) * w
    rhs = rhs.applyfunc(sp.simplify)
    return M, rhs, T + V


def derive():
    th1, th2, th3, w1, w2, w3 = sp.symbols("th1 th2 th3 w1 w2 w3", real=True)
    # three-link phase
    hip = L * e(th1)
    knee = hip - (A2 + B2) * e(th2)
    pts3 = [
        (MS, A1 * e(th1)),
        (MT, (A1 + B1 + A2) * e(th1)),
        (MH, hip),
        (MT, hip - B2 * e(th2)),
        (MS, knee - B1 * e(th3)),
    ]
    q3, w3v = sp.Matrix([th1, th2, th3]), sp.Matrix([w1, w2, w3])
    M3, r3, E3 = lagrangian_phase(pts3, q3, w3v)
    # two-link phase: its own Lagrangian with the knee locked (theta3 = theta2 in the geometry)
    pts2 = [(m, r.subs(th3, th2)) for m, r in pts3]
    q2, w2v = sp.Matrix([th1, th2]), sp.Matrix([w1, w2])
    M2, r2, E2 = lagrangian_phase(pts2, q2, w2v)
    # extended coordinates for the heel strike: old stance foot free at (xf, zf), knees locked
    xf, zf, u1, u2 = sp.symbols("xf zf u1 u2", real=True)
    base = sp.Matrix([xf, zf])
    pts_e = [(m, base + r) for m, r in pts2]
    qe, we = sp.Matrix([xf, zf, th1, th2]), sp.Matrix([u1, u2, w1, w2])
    Te = 0
    for m, r in pts_e:
        v = r.jacobian(qe) * we
        Te += sp.Rational(1, 2) * m * (v.T * v)[0, 0]
    Me = sp.hessian(sp.expand(Te), we).applyfunc(sp.simplify)
    foot2 = base + L * e(th1) - L * e(th2)  # swing foot (new stance foot)
    Jn = foot2.jacobian(qe)
    f = {}
    # flows and their Jacobians (for the variational equations): dqdd/dx = M^-1 (drhs/dx - dM/dx qdd)
    for name, M, rhs, q, w in (("3", M3, r3, q3, w3v), ("2", M2, r2, q2, w2v)):
        x = list(q) + list(w)
        n = len(q)
        f["M" + name] = sp.lambdify(x, M, "numpy")
        f["rhs" + name] = sp.lambdify(x, rhs, "numpy")
        f["drhs" + name] = sp.lambdify(x, rhs.jacobian(sp.Matrix(x)), "numpy")
        f["dM" + name] = [sp.lambdify(x, M.diff(qk), "numpy") for qk in q]
        f["n" + name] = n
    f["E3"] = sp.lambdify(list(q3) + list(w3v), E3, "numpy")
    f["E2"] = sp.lambdify(list(q2) + list(w2v), E2, "numpy")
    for name, En, x in (("3", E3, list(q3) + list(w3v)), ("2", E2, list(q2) + list(w2v))):
        f["dE" + name] = sp.lambdify(x, sp.Matrix([En]).jacobian(x), "numpy")
    f["Me"] = sp.lambdify([th1, th2], Me, "numpy")
    f["Jn"] = sp.lambdify([th1, th2], Jn, "numpy")
    return f


F = derive()


def flow(name, x):
    """x' for phase name ("3" or "2"); works for float or complex x (complex-step derivatives)."""
    n = F["n" + name]
    M = np.array(F["M" + name](*x), dtype=complex if np.iscomplexobj(x) else float)
    rhs = np.array(F["rhs" + name](*x), dtype=M.dtype).reshape(n)
    return np.concatenate([x[n:], np.linalg.solve(M, rhs)])


def flow_jacobian(name, x):
    n = F["n" + name]
    M = np.array(F["M" + name](*x), dtype=float)
    rhs = np.array(F["rhs" + name](*x), dtype=float).reshape(n)
    qdd = np.linalg.solve(M, rhs)
    d = np.array(F["drhs" + name](*x), dtype=float)
    for k in range(n):
        d[:, k] -= np.array(F["dM" + name][k](*x), dtype=float) @ qdd
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :] = np.linalg.solve(M, d)
    return A


def energy(name, x):
    return float(F["E" + name](*x))


# ---------------------------------------------------------------------------------------------
# Guards and resets
# ---------------------------------------------------------------------------------------------


def knee_guard(x):
    """theta3 - theta2 [rad]: positive while the knee is flexed, falling through 0 at the strike."""
    return x[2] - x[1]


KNEE_DG = np.array([0.0, -1.0, 1.0, 0.0, 0.0, 0.0])


def swing_foot3(x):
    th1, th2, th3 = x[:3]
    xf = L * math.sin(th1) - (A2 + B2) * math.sin(th2) - (A1 + B1) * math.sin(th3)
    zf = L * math.cos(th1) - (A2 + B2) * math.cos(th2) - (A1 + B1) * math.cos(th3)
    return xf, zf


def swing_foot3_zdot(x):
    th1, th2, th3, w1, w2, w3 = x
    return (-L * math.sin(th1) * w1 + (A2 + B2) * math.sin(th2) * w2
            + (A1 + B1) * math.sin(th3) * w3)


def heel_guard(x):
    """The swing foot height cos th1 - cos th2 divided by 2 sin((th1 - th2)/2) [-].

    cos th1 - cos th2 = -2 sin((th1 + th2)/2) sin((th1 - th2)/2), and the second factor is
    positive exactly when the swing foot is ahead (x_foot = 2 cos((th1+th2)/2) sin((th1-th2)/2)
    > 0): on that branch this function has the foot height's sign and roots, and it does not see
    the mid-stance scuff (th2 = th1, x_foot = 0), which the brief says to ignore.
    """
    return -math.sin(0.5 * (x[0] + x[1]))


def heel_dg(x):
    c = -0.5 * math.cos(0.5 * (x[0] + x[1]))
    return np.array([c, c, 0.0, 0.0])


def knee_reset(x):
    """Plastic knee lock: M3 (q'+ - q'-) = J^T lam, J q'+ = 0 with J = [0, -1, 1]. 6 -> 4."""
    cplx = np.iscomplexobj(x)
    M = np.array(F["M3"](*x), dtype=complex if cplx else float)
    J = np.array([[0.0, -1.0, 1.0]])
    K = np.zeros((4, 4), dtype=M.dtype)
    K[:3, :3] = M
    K[:3, 3:] = -J.T
    K[3:, :3] = J
    b = np.concatenate([M @ x[3:], np.zeros(1)])
    sol = np.linalg.solve(K, b)
    qd = sol[:3]
    return np.array([x[0], x[1], qd[0], qd[1]]), sol[3]


def heel_reset(x):
    """Plastic heel strike in extended coordinates (old foot free), then relabel. 4 -> 6.

    Me (qe'+ - qe'-) = Jn^T Lam, Jn qe'+ = 0 (new foot stays put), old foot impulse zero
    (it leaves the ground). Returns the post state in the new labels (3-link, knee straight),
    the impulse Lam [N s] at the new foot and the old foot's velocity after the impact [m/s].
    """
    cplx = np.iscomplexobj(x)
    dt = complex if cplx else float
    th1, th2, w1, w2 = x
    Me = np.array(F["Me"](th1, th2), dtype=dt)
    Jn = np.array(F["Jn"](th1, th2), dtype=dt)
    K = np.zeros((6, 6), dtype=dt)
    K[:4, :4] = Me
    K[:4, 4:] = -Jn.T
    K[4:, :4] = Jn
    qe_minus = np.array([0.0, 0.0, w1, w2], dtype=dt)
    sol = np.linalg.solve(K, np.concatenate([Me @ qe_minus, np.zeros(2, dtype=dt)]))
    u1, u2, v1, v2 = sol[:4]
    post = np.array([th2, th1, th1, v2, v1, v1])
    return post, sol[4:], np.array([u1, u2])


def complex_step_jacobian(fun, x, m):
    h = 1e-30
    n = len(x)
    Jm = np.zeros((m, n))
    for k in range(n):
        xc = np.array(x, dtype=complex)
        xc[k] += 1j * h
        Jm[:, k] = np.imag(fun(xc)) / h
    return Jm


# ---------------------------------------------------------------------------------------------
# Hand-written points (independent of the sympy code): positions [m] and velocities [m/s]
# ---------------------------------------------------------------------------------------------


def points3(x, origin=(0.0, 0.0)):
    """[(name, mass, r, v)] of the walker in 3-link labels, stance foot at origin."""
    th1, th2, th3, w1, w2, w3 = x

    def u(th):
        return np.array([math.sin(th), math.cos(th)])

    def du(th, w):
        return w * np.array([math.cos(th), -math.sin(th)])

    o = np.array(origin)
    hip, vhip = o + L * u(th1), L * du(th1, w1)
    knee, vknee = hip - (A2 + B2) * u(th2), vhip - (A2 + B2) * du(th2, w2)
    return [
        ("stance_shank", MS, o + A1 * u(th1), A1 * du(th1, w1)),
        ("stance_thigh", MT, o + (A1 + B1 + A2) * u(th1), (A1 + B1 + A2) * du(th1, w1)),
        ("hip", MH, hip, vhip),
        ("swing_thigh", MT, hip - B2 * u(th2), vhip - B2 * du(th2, w2)),
        ("swing_shank", MS, knee - B1 * u(th3), vknee - B1 * du(th3, w3)),
    ]


# Each point mass as r = sum_k c_k (sin th_k, cos th_k) [m]: coefficients per coordinate.
COEF3 = np.array([
    [A1, 0.0, 0.0],                  # stance shank
    [A1 + B1 + A2, 0.0, 0.0],        # stance thigh
    [L, 0.0, 0.0],                   # hip
    [L, -B2, 0.0],                   # swing thigh
    [L, -(A2 + B2), -B1],            # swing shank
])
COEF2 = np.column_stack([COEF3[:, 0], COEF3[:, 1] + COEF3[:, 2]])
MASSES = np.array([MS, MT, MH, MT, MS])


def newton_euler_qdd(coef, x):
    """q'' from d'Alembert on the point masses, sum m J^T (g - Jdot q') = (sum m J^T J) q''.

    Written without sympy, to check the Lagrangian derivation at random states."""
    n = coef.shape[1]
    q, w = x[:n], x[n:]
    M = np.zeros((n, n))
    b = np.zeros(n)
    gvec = np.array([GX, GZ])
    for m, c in zip(MASSES, coef):
        J = np.array([[c[k] * math.cos(q[k]) for k in range(n)],
                      [-c[k] * math.sin(q[k]) for k in range(n)]])
        jdot_w = -sum(c[k] * w[k] ** 2 * np.array([math.sin(q[k]), math.cos(q[k])])
                      for k in range(n))
        M += m * J.T @ J
        b += m * J.T @ (gvec - jdot_w)
    return np.linalg.solve(M, b)


def stance_reaction(coef, x, qdd):
    """Ground force on the stance foot [N] in the slope frame (x downhill, z normal, up):
    sum m (a - g) over the point masses, a = sum_k c_k (qdd_k (cos, -sin) - w_k^2 (sin, cos))."""
    n = coef.shape[1]
    q, w = x[:n], x[n:]
    gvec = np.array([GX, GZ])
    force = np.zeros(2)
    for m, c in zip(MASSES, coef):
        a = sum(c[k] * (qdd[k] * np.array([math.cos(q[k]), -math.sin(q[k])])
                        - w[k] ** 2 * np.array([math.sin(q[k]), math.cos(q[k])])) for k in range(n))
        force += m * (a - gvec)
    return force


def reaction_report(name, sol, t_end, n=4001):
    """Smallest normal ground force on the stance foot in a phase [N] (refined with a bounded
    scalar minimisation around the lowest sample), and the largest |F_x / F_z| (the friction
    coefficient the gait needs)."""
    coef = COEF3 if name == "3" else COEF2
    dim = 2 * coef.shape[1]

    def force(t):
        x = sol.sol(t)[:dim]
        return stance_reaction(coef, x, flow(name, x)[dim // 2:])

    ts = np.linspace(0.0, t_end, n)
    fs = np.array([force(t) for t in ts])
    i = int(np.argmin(fs[:, 1]))
    lo, hi = ts[max(i - 1, 0)], ts[min(i + 1, n - 1)]
    r = minimize_scalar(lambda t: force(t)[1], bounds=(lo, hi), method="bounded",
                        options={"xatol": 1e-12})
    t_min, f_min = (r.x, r.fun) if r.fun < fs[i, 1] else (ts[i], fs[i, 1])
    return {"min_normal_force_N": float(f_min), "time_s": float(t_min),
            "normal_force_start_N": float(fs[0, 1]), "normal_force_end_N": float(fs[-1, 1]),
            "max_abs_tangential_over_normal": float(np.max(np.abs(fs[:, 0] / fs[:, 1])))}


def self_checks(n_states=200, seed=8):
    """Largest |q''_lagrange - q''_newton_euler| [rad/s^2] and largest relative energy rate
    |grad E . f| / (|E| + 1) [1/s] along each phase's flow (0 for a passive walker) at seeded
    random states."""
    rng = np.random.default_rng(seed)
    out = {}
    for name, coef in (("3", COEF3), ("2", COEF2)):
        n = coef.shape[1]
        worst, worst_rate = 0.0, 0.0
        for _ in range(n_states):
            x = np.concatenate([rng.uniform(-1.0, 1.0, n), rng.uniform(-3.0, 3.0, n)])
            f = flow(name, x)
            worst = max(worst, float(np.max(np.abs(f[n:] - newton_euler_qdd(coef, x)))))
            rate = float(np.array(F["dE" + name](*x), dtype=float).ravel() @ f)
            worst_rate = max(worst_rate, abs(rate) / (abs(energy(name, x)) + 1.0))
        out[f"{'three' if name == '3' else 'two'}_link"] = {
            "qdd_lagrange_minus_newton_euler_max_abs": worst,
            "energy_rate_max_rel": worst_rate,
            "states": n_states, "seed": seed}
    return out


def ang_mom(pts, about, names=None):
    """Angular momentum sum m (r - about) x v [kg m^2/s] (the y component, sign fixed)."""
    h = 0.0
    for name, m, r, v in pts:
        if names is None or name in names:
            d = r - about
            h += m * (d[0] * v[1] - d[1] * v[0])
    return h


def hip_of(pts):
    return next(r for n, _, r, _ in pts if n == "hip")


def knee_momenta(x_minus6, x_plus4):
    """Residuals across the knee strike: about the stance foot; swing leg about the hip."""
    xp = np.array([x_plus4[0], x_plus4[1], x_plus4[1], x_plus4[2], x_plus4[3], x_plus4[3]])
    pm, pp = points3(x_minus6), points3(xp)
    o = np.zeros(2)
    swing = ("swing_thigh", "swing_shank")
    hf = (ang_mom(pm, o), ang_mom(pp, o))
    hs = (ang_mom(pm, hip_of(pm), swing), ang_mom(pp, hip_of(pp), swing))
    return {
        "about_stance_foot": {"before": hf[0], "after": hf[1], "residual": hf[1] - hf[0]},
        "swing_leg_about_hip": {"before": hs[0], "after": hs[1], "residual": hs[1] - hs[0]},
    }


def heel_momenta(x_minus4, x_plus6):
    """Residuals across the heel strike: about the new foot; old stance leg about the hip."""
    xm = np.array([x_minus4[0], x_minus4[1], x_minus4[1], x_minus4[2], x_minus4[3], x_minus4[3]])
    pm = points3(xm)
    new_foot = np.array(swing_foot3(xm))
    pp = points3(x_plus6, origin=new_foot)  # new labels, new stance foot at the same place
    h_new = (ang_mom(pm, new_foot), ang_mom(pp, new_foot))
    old_before = ang_mom(pm, hip_of(pm), ("stance_shank", "stance_thigh"))
    old_after = ang_mom(pp, hip_of(pp), ("swing_thigh", "swing_shank"))
    # the same physical point masses before and after: the relabel is checked by positions
    pos = {n: r for n, _, r, _ in pm}
    pos_after = {n: r for n, _, r, _ in pp}
    same = max(
        np.max(np.abs(pos["stance_shank"] - pos_after["swing_shank"])),
        np.max(np.abs(pos["stance_thigh"] - pos_after["swing_thigh"])),
        np.max(np.abs(pos["swing_thigh"] - pos_after["stance_thigh"])),
        np.max(np.abs(pos["swing_shank"] - pos_after["stance_shank"])),
        np.max(np.abs(pos["hip"] - pos_after["hip"])),
    )
    return {
        "about_new_foot": {"before": h_new[0], "after": h_new[1],
                           "residual": h_new[1] - h_new[0]},
        "old_stance_leg_about_hip": {"before": old_before, "after": old_after,
                                     "residual": old_after - old_before},
        "relabel_position_mismatch_m": float(same),
    }


# ---------------------------------------------------------------------------------------------
# One step with solve_ivp
# ---------------------------------------------------------------------------------------------


class StepError(Exception):
    pass


def run_phase(name, x0, event, direction, variational=False):
    n = 2 * F["n" + name]

    if variational:
        def rhs(_t, y):
            x = y[:n]
            Phi = y[n:].reshape(n, n)
            return np.concatenate([flow(name, x), (flow_jacobian(name, x) @ Phi).ravel()])
        y0 = np.concatenate([x0, np.eye(n).ravel()])
    else:
        def rhs(_t, y):
            return flow(name, y)
        y0 = np.array(x0, dtype=float)

    def ev(_t, y):
        return event(y[:n])
    ev.terminal = True
    ev.direction = direction
    sol = solve_ivp(rhs, (0.0, T_MAX), y0, method="DOP853", rtol=RTOL, atol=ATOL,
                    events=ev, dense_output=True)
    if sol.status != 1 or len(sol.t_events[0]) == 0:
        raise StepError(f"phase {name}: no event before {T_MAX} s ({sol.message})")
    te = sol.t_events[0][0]
    ye = sol.y_events[0][0]
    return te, ye, sol


def step(s, variational=False, details=False):
    """Return map on the section chart s = [th1, th2, th1', th2'] (knee straight)."""
    x0 = np.array([s[0], s[1], s[1], s[2], s[3], s[3]], dtype=float)
    t_k, y_k, sol3 = run_phase("3", x0, knee_guard, -1, variational)
    xk = y_k[:6]
    xk_plus, knee_impulse = knee_reset(xk)
    t_h, y_h, sol2 = run_phase("2", xk_plus, heel_guard, -1, variational)
    xh = y_h[:4]
    post6, heel_impulse, old_foot_v = heel_reset(xh)
    s_next = np.array([post6[0], post6[1], post6[3], post6[4]])
    out = {"s_next": s_next, "t_knee": t_k, "t_heel": t_h, "x_knee_minus": xk,
           "x_knee_plus": xk_plus, "x_heel_minus": xh, "x_heel_plus": post6,
           "knee_impulse": knee_impulse, "heel_impulse": heel_impulse,
           "old_foot_velocity": old_foot_v, "x0": x0}
    if variational:
        Phi3 = y_k[6:].reshape(6, 6)
        Phi2 = y_h[4:].reshape(4, 4)
        # saltation at the knee strike: S = DR + (f+ - DR f-) Dg / (Dg f-)
        DRk = complex_step_jacobian(lambda z: knee_reset(z)[0], xk, 4)
        fm = flow("3", xk)
        fp = flow("2", xk_plus)
        Sk = DRk + np.outer(fp - DRk @ fm, KNEE_DG) / (KNEE_DG @ fm)
        # the heel strike ends the map on the section: the perturbed step's own strike time,
        # so no flow after it: DR (I - f- Dg / (Dg f-)) (a flow-direction shift maps to 0)
        DRh = complex_step_jacobian(lambda z: heel_reset(z)[0], xh, 6)
        fm = flow("2", xh)
        dg = heel_dg(xh)
        Ph = DRh @ (np.eye(4) - np.outer(fm, dg) / (dg @ fm))
        out["jacobian6"] = Ph @ Phi2 @ Sk @ Phi3
    if details:
        out["sol3"], out["sol2"] = sol3, sol2
    return out


def newton(s0, tol=1e-13, max_iter=20, h=1e-6, log=None):
    s = np.array(s0, dtype=float)
    for it in range(max_iter):
        r = step(s)["s_next"] - s
        if log is not None:
            log.append({"iteration": it, "residual_max_abs": float(np.max(np.abs(r)))})
        if np.max(np.abs(r)) < tol:
            return s, it
        Jm = fd_jacobian(s, h)
        ds = np.linalg.solve(Jm - np.eye(4), -r)
        s = s + ds
    r = step(s)["s_next"] - s
    if np.max(np.abs(r)) < 1e-11:
        return s, max_iter
    raise StepError(f"Newton did not converge: residual {np.max(np.abs(r))}")


def fd_jacobian(s, h=1e-6, stepper=None):
    stepper = stepper or (lambda z: step(z)["s_next"])
    Jm = np.zeros((4, 4))
    for k in range(4):
        sp_, sm = np.array(s, dtype=float), np.array(s, dtype=float)
        sp_[k] += h
        sm[k] -= h
        Jm[:, k] = (stepper(sp_) - stepper(sm)) / (2 * h)
    return Jm


# ---------------------------------------------------------------------------------------------
# The same gait with fixed-step RK4
# ---------------------------------------------------------------------------------------------


def rk4_step(name, x, h):
    k1 = flow(name, x)
    k2 = flow(name, x + 0.5 * h * k1)
    k3 = flow(name, x + 0.5 * h * k2)
    k4 = flow(name, x + h * k3)
    return x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def rk4_phase(name, x0, event, h=RK4_H):
    """Fixed-step RK4 until event falls through 0 (from strictly positive); the crossing is
    located inside the last step by brentq on a partial RK4 step from that step's start."""
    x, t = np.array(x0, dtype=float), 0.0
    g = event(x)
    while t < T_MAX:
        xn = rk4_step(name, x, h)
        gn = event(xn)
        if g > 0.0 and gn <= 0.0:
            tau = brentq(lambda s: event(rk4_step(name, x, s)), 0.0, h, xtol=1e-16, rtol=1e-15)
            return t + tau, rk4_step(name, x, tau)
        x, g, t = xn, gn, t + h
    raise StepError(f"RK4 phase {name}: no event before {T_MAX} s")


def rk4_map(s, h=RK4_H):
    x0 = np.array([s[0], s[1], s[1], s[2], s[3], s[3]], dtype=float)
    t_k, xk = rk4_phase("3", x0, knee_guard, h)
    xk_plus, _ = knee_reset(xk)
    t_h, xh = rk4_phase("2", xk_plus, heel_guard, h)
    post6, _, _ = heel_reset(xh)
    return np.array([post6[0], post6[1], post6[3], post6[4]]), t_k, t_h


# ---------------------------------------------------------------------------------------------
# Reports on one step
# ---------------------------------------------------------------------------------------------


def phase_energy_drift(name, sol, t_end, n=4001):
    ts = np.linspace(0.0, t_end, n)
    E = np.array([energy(name, sol.sol(t)[: 2 * F["n" + name]]) for t in ts])
    return {"energy_start_J": float(E[0]), "energy_end_J": float(E[-1]),
            "drift_end_J": float(E[-1] - E[0]), "max_abs_deviation_J": float(np.max(np.abs(E - E[0])))}


def clearance(sol3, t_k, n=4001):
    """Smallest swing-foot height in the three-link phase after the foot leaves the ground:
    the lowest interior local minimum of z_foot(t) on (0, t_knee], refined with the root of
    dz/dt; also the lowest sampled height after the first local maximum, as a guard."""
    ts = np.linspace(0.0, t_k, n)
    z = np.array([swing_foot3(sol3.sol(t)[:6])[1] for t in ts])
    zd = np.array([swing_foot3_zdot(sol3.sol(t)[:6]) for t in ts])
    minima = []
    for i in range(1, n - 1):
        if zd[i - 1] < 0.0 <= zd[i]:
            tm = brentq(lambda t: swing_foot3_zdot(sol3.sol(t)[:6]), ts[i - 1], ts[i], xtol=1e-15)
            minima.append((swing_foot3(sol3.sol(tm)[:6])[1], tm))
    below = bool(np.any(z[1:] < 0.0))
    out = {"initial_foot_vertical_velocity_m_per_s": float(zd[0]),
           "foot_below_ground_in_three_link_phase": below,
           "height_at_knee_strike_m": float(z[-1])}
    if minima:
        hmin, tmin = min(minima)
        out.update({"height_m": float(hmin), "time_s": float(tmin),
                    "local_minima": [{"height_m": float(a), "time_s": float(b)} for a, b in minima]})
    else:
        out.update({"height_m": None, "time_s": None, "local_minima": []})
    return out


def two_link_foot(sol2, t_h, n=4001):
    """Swing-foot height in the two-link phase, sampled strictly before the heel strike [m]:
    whether the straight swing leg scuffs anywhere after the knee strike."""
    ts = np.linspace(0.0, t_h, n)[:-1]
    z = np.array([math.cos(sol2.sol(t)[0]) - math.cos(sol2.sol(t)[1]) for t in ts])
    xf = np.array([math.sin(sol2.sol(t)[0]) - math.sin(sol2.sol(t)[1]) for t in ts])
    return {"height_at_knee_strike_m": float(z[0]), "min_sampled_height_before_heel_strike_m":
            float(np.min(z)), "foot_ahead_throughout": bool(np.all(xf > 0.0)),
            "foot_above_ground_throughout": bool(np.all(z > 0.0))}


def spot_values(st):
    """Numbers a derivation can be compared with without integrating: mass matrices,
    accelerations and energies of each phase at states of the fixed-point step, and states
    along that step at fixed times (from the DOP853 dense output)."""
    x3 = st["x0"]
    x2 = st["x_knee_plus"]
    return {
        "three_link_at_fixed_point": {
            "state": [float(v) for v in x3],
            "mass_matrix_kg_m2": np.array(F["M3"](*x3), dtype=float).tolist(),
            "qdd_rad_per_s2": [float(v) for v in flow("3", x3)[3:]],
            "energy_J": energy("3", x3)},
        "two_link_after_knee_strike": {
            "state": [float(v) for v in x2],
            "mass_matrix_kg_m2": np.array(F["M2"](*x2), dtype=float).tolist(),
            "qdd_rad_per_s2": [float(v) for v in flow("2", x2)[2:]],
            "energy_J": energy("2", x2)},
        "three_link_states_at_t_s": {f"{t:.2f}": [float(v) for v in st["sol3"].sol(t)[:6]]
                                     for t in (0.1, 0.2, 0.3)},
        "two_link_states_at_t_after_knee_strike_s": {
            f"{t:.2f}": [float(v) for v in st["sol2"].sol(t)[:4]] for t in (0.1, 0.2)},
    }


def eig_list(Jm):
    ev = np.linalg.eigvals(Jm)
    ev = sorted(ev, key=lambda c: -abs(c))
    return [{"re": float(c.real), "im": float(c.imag), "abs": float(abs(c))} for c in ev]


def public_to_slope_normal(v):
    """Public angles are from the vertical with positive backward (the public stance angle is
    positive just after heel strike, when the stance leg must lean back: foot ahead of the hip).
    Here angles are from the slope normal, positive forward. The upward slope normal is turned
    forward (downhill) by gamma from the vertical, so theta_normal = theta_vertical_forward -
    gamma = -theta_public - gamma; rates theta'_normal = -theta'_public. Check: at heel strike
    both feet are on the slope, so the legs are symmetric about the normal: -0.1877 - 0.0504 =
    -0.2381 and 0.2884 - 0.0504 = 0.2380."""
    return [-a - GAMMA for a in v[:3]] + [-w for w in v[3:]]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  "kneed_walker.json"))
    ap.add_argument("--no-rk4", action="store_true", help="skip the fixed-step RK4 check")
    args = ap.parse_args()
    t_start = time.time()

    x_pub = public_to_slope_normal(PUBLIC_VERTICAL)
    s0 = np.array([x_pub[0], x_pub[1], x_pub[3], x_pub[4]])
    log = []
    s_star, iters = newton(s0, log=log)
    st = step(s_star, variational=True, details=True)
    x_star = st["x0"]
    res = st["s_next"] - s_star
    J6 = st["jacobian6"]
    C = np.zeros((4, 6))
    C[0, 0] = C[1, 1] = C[2, 3] = C[3, 4] = 1.0
    E = np.zeros((6, 4))
    E[0, 0] = E[1, 1] = E[2, 1] = E[3, 2] = E[4, 3] = E[5, 3] = 1.0
    J4_var = C @ J6 @ E
    J4_fd = fd_jacobian(s_star, 1e-6)

    # knee relative acceleration just after heel strike (the knee must flex, not hyperextend)
    a0 = flow("3", x_star)
    # the energy lost at each impact [J]
    e_k = (energy("3", st["x_knee_minus"]), energy("2", st["x_knee_plus"]))
    xh = st["x_heel_minus"]
    e_h = (energy("2", xh), energy("3", st["x_heel_plus"]))  # energies relative to each foot

    f3 = reaction_report("3", st["sol3"], st["t_knee"])
    f2 = reaction_report("2", st["sol2"], st["t_heel"])
    report = {
        "model": "point-foot kneed walker, McGeer 1990 / Hsu Chen 2007",
        "conventions": {
            "frame": "x along the slope downhill, z normal to the slope up; gravity (g sin gamma, -g cos gamma)",
            "state": "[theta1 stance, theta2 swing thigh, theta3 swing shank, rates]; angles of segment "
                     "directions (lower -> upper end) from the slope normal, positive forward [rad, rad/s]",
            "section": "just after heel strike (theta3 = theta2, theta3' = theta2')",
        },
        "parameters": {"a1": A1, "b1": B1, "a2": A2, "b2": B2, "mh": MH, "mt": MT, "ms": MS,
                       "g": G, "gamma": GAMMA, "L": L},
        "integrator": {"method": "scipy solve_ivp DOP853", "rtol": RTOL, "atol": ATOL,
                       "scipy": scipy.__version__, "sympy": sp.__version__, "numpy": np.__version__},
        "public_start_slope_normal": x_pub,
        "public_conversion": "theta_normal = -theta_public_vertical - gamma, rate_normal = -rate_public "
                             "(public angles are positive backward from the vertical)",
        "newton": {"iterations": iters, "log": log,
                   "return_map_residual_max_abs": float(np.max(np.abs(res)))},
        "fixed_point": [float(v) for v in x_star],
        "step_period_s": float(st["t_knee"] + st["t_heel"]),
        "knee_strike_time_s": float(st["t_knee"]),
        "two_link_phase_duration_s": float(st["t_heel"]),
        "state_before_knee_strike": [float(v) for v in st["x_knee_minus"]],
        "state_after_knee_strike": [float(v) for v in st["x_knee_plus"]],
        "state_before_heel_strike": [float(v) for v in xh],
        "state_after_heel_strike_relabelled": [float(v) for v in st["x_heel_plus"]],
        "half_inter_leg_angle_at_heel_strike_rad": float(0.5 * (xh[0] - xh[1])),
        "step_length_m": float(swing_foot3(np.array([xh[0], xh[1], xh[1], 0, 0, 0]))[0]),
        "heel_strike_foot_height_m": float(swing_foot3(np.array([xh[0], xh[1], xh[1], 0, 0, 0]))[1]),
        "eigenvalues_sorted_by_modulus_desc": eig_list(J6),
        "eigenvalues_note": "6x6 Jacobian of the return map from the variational equations and the "
                            "saltation matrix of the knee strike, ending with the heel strike's reset of the "
                            "state projected onto its guard; three are structurally 0: the map's image lies "
                            "in the section (theta3 = theta2, theta3' = theta2'), and within it in the "
                            "3-dimensional image of the heel-strike surface",
        "eigenvalues_chart4_variational": eig_list(J4_var),
        "eigenvalues_chart4_finite_difference": eig_list(J4_fd),
        "jacobian_chart4_fd_minus_variational_max_abs": float(np.max(np.abs(J4_fd - J4_var))),
        "knee_relative_acceleration_at_start_rad_per_s2": float(a0[5] - a0[4]),
        "clearance": clearance(st["sol3"], st["t_knee"]),
        "two_link_swing_foot": two_link_foot(st["sol2"], st["t_heel"]),
        "energy": {
            "three_link_phase": phase_energy_drift("3", st["sol3"], st["t_knee"]),
            "two_link_phase": phase_energy_drift("2", st["sol2"], st["t_heel"]),
            "lost_at_knee_strike_J": float(e_k[0] - e_k[1]),
            "kinetic_lost_at_heel_strike_J": float(
                (e_h[0] - F["E2"](xh[0], xh[1], 0.0, 0.0))
                - (e_h[1] - F["E3"](*st["x_heel_plus"][:3], 0.0, 0.0, 0.0))),
        },
        "stance_ground_force": {
            "note": "force of the ground on the stance foot, slope frame; time from the phase start",
            "three_link_phase": f3,
            "two_link_phase": f2,
            "total_weight_N": float((MH + 2 * MT + 2 * MS) * G),
        },
        "min_normal_force": (
            {"N": f3["min_normal_force_N"], "time_s": f3["time_s"], "phase": "three_link",
             "contact": "stance foot"}
            if f3["min_normal_force_N"] <= f2["min_normal_force_N"] else
            {"N": f2["min_normal_force_N"], "time_s": st["t_knee"] + f2["time_s"],
             "phase": "two_link", "contact": "stance foot"}),
        "spot_values": spot_values(st),
        "momenta": {
            "knee_strike": knee_momenta(st["x_knee_minus"], st["x_knee_plus"]),
            "heel_strike": heel_momenta(xh, st["x_heel_plus"]),
        },
        "impulses": {
            "knee_constraint_impulse_N_m_s": float(st["knee_impulse"]),
            "heel_new_foot_impulse_N_s": [float(v) for v in st["heel_impulse"]],
            "old_stance_foot_velocity_after_heel_strike_m_per_s":
                [float(v) for v in st["old_foot_velocity"]],
        },
    }

    if not args.no_rk4:
        s_rk, tk_rk, th_rk = rk4_map(s_star)
        rk = {"h_s": RK4_H,
              "one_step_from_dop853_fixed_point": {
                  "map_minus_fixed_point_max_abs": float(np.max(np.abs(s_rk - s_star))),
                  "vs_dop853_map_max_abs": float(np.max(np.abs(s_rk - st["s_next"]))),
                  "knee_strike_time_diff_s": float(tk_rk - st["t_knee"]),
                  "step_period_diff_s": float(tk_rk + th_rk - st["t_knee"] - st["t_heel"])}}
        # Newton on the RK4 map (a few iterations from the DOP853 fixed point)
        s = s_star.copy()
        for _ in range(3):
            r = rk4_map(s)[0] - s
            if np.max(np.abs(r)) < 1e-13:
                break
            Jr = fd_jacobian(s, 1e-6, stepper=lambda z: rk4_map(z)[0])
            s = s + np.linalg.solve(Jr - np.eye(4), -r)
        s_next, t_knee, t_heel = rk4_map(s)
        rk["fixed_point"] = [float(v) for v in (s[0], s[1], s[1], s[2], s[3], s[3])]
        rk["fixed_point_residual_max_abs"] = float(np.max(np.abs(s_next - s)))
        rk["fixed_point_minus_dop853_max_abs"] = float(np.max(np.abs(s - s_star)))
        rk["step_period_s"] = float(t_knee + t_heel)
        rk["knee_strike_time_s"] = float(t_knee)
        report["rk4_check"] = rk

    report["self_checks"] = self_checks()
    pub = step(s0)
    report["one_step_from_public_start"] = {
        "start": [float(v) for v in pub["x0"]],
        "after_heel_strike": [float(v) for v in pub["x_heel_plus"]],
        "knee_strike_time_s": float(pub["t_knee"]),
        "step_period_s": float(pub["t_knee"] + pub["t_heel"]),
    }

    # the run time goes to stderr, not into the JSON, so that the committed file only changes
    # when a number does
    print(f"kneed_walker.py: {time.time() - t_start:.1f} s", file=sys.stderr)
    text = json.dumps(report, indent=2)
    print(text)
    with open(args.out, "w") as fh:
        fh.write(text + "\n")


if __name__ == "__main__":
    try:
        main()
    except StepError as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(1)
