#!/usr/bin/env python3
"""Independent reference numbers for the compass-gait biped (Goswami, Thuilot & Espiau, INRIA
RR-2996, 1996).

Written apart from the project's derivation and simulator so that the Rust tests and
docs/reproduction.md have numbers to compare against that did not come out of the same code.
Not used by the build.

Model (slope frame: x along the slope, downhill; z normal to it, up; gravity
(g sin gamma, -g cos gamma) [m/s^2]). Coordinates q = [theta1, theta2] [rad]: stance leg and swing
leg, each the angle of the leg's direction foot -> hip from the slope normal, positive forward:
the unit vector e(th) = (sin th, cos th). Stance foot at the origin; point masses (no inertia):
    stance leg m at a e(th1), hip mh at L e(th1) (L = a + b),
    swing leg m at L e(th1) - b e(th2), swing foot at L e(th1) - L e(th2).
State x = [th1, th2, th1', th2'] [rad, rad/s]; the section is just after heel strike and relabel
(th1 = -th2 there: the posture th1 = alpha, th2 = -alpha at the strike, legs swapped).

A step: swing phase until the heel strike, the swing foot's height
    z_f = L (cos th1 - cos th2) = -2 L sin((th1 + th2)/2) sin((th1 - th2)/2)
falling through 0 with the foot ahead (x_f = L (sin th1 - sin th2) > 0, i.e. th1 > th2). The
equal legs make the swing foot pass through the ground near mid-stance (the scuff, ignored as in
the model file, `scuffing = "ignore"`, and Goswami et al.): the guard used is z_f divided by the
factor 2 L sin((th1 - th2)/2), which is positive with the foot ahead, i.e. -sin((th1 + th2)/2),
falling through 0, i.e. s = th1 + th2 rising through 0. Near mid-stance s falls through 0 (that
crossing, and the zero of s at the start of the step, are the scuff and the last strike, not a
heel strike), so the step is integrated in two legs: until s falls through 0, then until s rises
through 0, where th1 > th2 is checked (the foot is ahead).

Impact (plastic, new foot pinned, old foot leaves the ground), two ways checked against each
other: (a) conservation of the whole walker's angular momentum about the new contact point and of
the trailing leg's about the hip, written from the points' positions and velocities by hand
(numpy cross products); (b) the extended-coordinate impulse solve (stance foot free, KKT system
with the new foot's velocity constraint) from the sympy mass matrix. Then the relabel of the
model file: theta1 <- theta2 (leg2), theta2 <- theta1 (leg1), rates likewise.

Equations: Lagrangian in sympy, M(q) q'' = rhs(q, q'); checked at seeded random states against a
Newton-Euler form written by hand (moments about the stance foot for the whole walker and about
the hip for the swing leg), against the textbook M, C, G of Goswami's report (angles from the
vertical: theta_ns = theta2 + gamma, theta_s = theta1 + gamma), and that the energy rate is 0.

Integration: solve_ivp DOP853, rtol = atol = 1e-12, events located by SciPy. Fixed points: Newton
on the post-impact map P (4-D, full state) with the Jacobian from the variational equations and
the heel strike's saltation; multipliers: eigenvalues of DP by central differences (4th-order
stencil), checked against the variational Jacobian (one is structurally 0: the section ties
th1 = -th2). Flips: natural continuation in gamma (Newton at each value), then the secant method
on mu(gamma) + 1 = 0 (mu the real multiplier nearest -1, variational Jacobian) to 1e-10 rad;
the period-2 branch by Newton on P^2 from x* +- delta v (v the flip eigenvector) just past the
flip, continued and its flip (period 4) located the same way.

Run: python3 bench/reference/compass_gait.py [--out FILE]  (prints JSON; default FILE
bench/reference/compass_gait.json next to this script).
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

# Parameters (Goswami et al. 1996; models/compass_gait.toml): masses [kg], lengths [m], g [m/s^2].
M_LEG, MH, A, B, G = 5.0, 10.0, 0.5, 0.5, 9.81
L = A + B
GAMMA0 = math.radians(3.0)  # 0.05235987755982988 rad, the model file's value

RTOL = ATOL = 1e-12
T_MAX = 5.0  # longest step accepted [s]

# Cycle guess: the report's figures at 3 degrees (alpha about 0.271 rad, period about 0.735 s);
# the rates are a rough guess (stance about speed / L, swing small), refined by walking steps.
GUESS = [-0.27, 0.27, 1.2, 0.2]


# ---------------------------------------------------------------------------------------------
# Derivation (sympy)
# ---------------------------------------------------------------------------------------------


def e(th):
    return sp.Matrix([sp.sin(th), sp.cos(th)])


def derive():
    th1, th2, w1, w2, gam = sp.symbols("th1 th2 w1 w2 gamma", real=True)
    q, w = sp.Matrix([th1, th2]), sp.Matrix([w1, w2])
    gx, gz = G * sp.sin(gam), -G * sp.cos(gam)
    hip = L * e(th1)
    pts = [(M_LEG, A * e(th1)), (MH, hip), (M_LEG, hip - B * e(th2))]
    T, V = 0, 0
    for m, r in pts:
        v = r.jacobian(q) * w
        T += sp.Rational(1, 2) * m * (v.T * v)[0, 0]
        V += m * (-gx * r[0] - gz * r[1])
    T = sp.expand(T)
    M = sp.hessian(T, w).applyfunc(sp.simplify)
    Lg = T - V
    rhs = sp.Matrix([sp.diff(Lg, qi) for qi in q]) - (M * w).jacobian(q) * w
    rhs = rhs.applyfunc(sp.simplify)
    qdd = M.LUsolve(rhs).applyfunc(sp.simplify)
    x = [th1, th2, w1, w2]
    f = sp.Matrix([w1, w2, qdd[0], qdd[1]])
    Jf = f.jacobian(sp.Matrix(x))
    E = T + V
    dE = sp.Matrix([E]).jacobian(sp.Matrix(x))
    # extended coordinates for the impact: stance foot free at (xf, zf)
    xf, zf, u1, u2 = sp.symbols("xf zf u1 u2", real=True)
    qe, we = sp.Matrix([xf, zf, th1, th2]), sp.Matrix([u1, u2, w1, w2])
    base = sp.Matrix([xf, zf])
    Te = 0
    for m, r in pts:
        v = (base + r).jacobian(qe) * we
        Te += sp.Rational(1, 2) * m * (v.T * v)[0, 0]
    Me = sp.hessian(sp.expand(Te), we).applyfunc(sp.simplify)
    Jn = (base + L * e(th1) - L * e(th2)).jacobian(qe)
    args = x + [gam]
    out = {
        "f": sp.lambdify(args, list(f), "math", cse=True),
        "Jf": sp.lambdify(args, Jf.tolist(), "math", cse=True),
        "M": sp.lambdify(args, M.tolist(), "math"),
        "rhs": sp.lambdify(args, list(rhs), "math"),
        "E": sp.lambdify(args, E, "math"),
        "T": sp.lambdify(args, T, "math"),
        "dE": sp.lambdify(args, list(dE), "math"),
        "Me": sp.lambdify([th1, th2], Me, "numpy"),
        "Jn": sp.lambdify([th1, th2], Jn, "numpy"),
    }
    return out


F = derive()


def flow(x, gam):
    return F["f"](x[0], x[1], x[2], x[3], gam)


def flow_jac(x, gam):
    return np.array(F["Jf"](x[0], x[1], x[2], x[3], gam), dtype=float)


def energy(x, gam):
    return F["E"](x[0], x[1], x[2], x[3], gam)


def kinetic(x):
    return F["T"](x[0], x[1], x[2], x[3], 0.0)


# ---------------------------------------------------------------------------------------------
# Second forms, written by hand (numpy)
# ---------------------------------------------------------------------------------------------


def ev(th):
    return np.array([math.sin(th), math.cos(th)])


def nv(th):
    return np.array([math.cos(th), -math.sin(th)])


def cross(r, v):
    return r[0] * v[1] - r[1] * v[0]


def points(x, origin=(0.0, 0.0)):
    """Positions and velocities of [leg1 mass, hip, leg2 mass, leg2 foot] for x in coordinates
    whose stance foot sits at origin."""
    th1, th2, w1, w2 = x
    o = np.asarray(origin, dtype=float)
    r1, v1 = o + A * ev(th1), A * w1 * nv(th1)
    rh, vh = o + L * ev(th1), L * w1 * nv(th1)
    r2, v2 = rh - B * ev(th2), vh - B * w2 * nv(th2)
    rf, vf = rh - L * ev(th2), vh - L * w2 * nv(th2)
    return [(M_LEG, r1, v1), (MH, rh, vh), (M_LEG, r2, v2), (0.0, rf, vf)]


def newton_euler_qdd(x, gam):
    """q'' from moments: whole walker about the stance foot, swing-leg mass about the hip.

    Acceleration of a point r e(th) on a rotating leg: r (th'' n(th) - th'^2 e(th)). Each moment
    balance sum (r x m a) = sum (r x m g) is linear in q''; its coefficients are found by evaluating
    the accelerations at q'' = 0, e_1, e_2."""
    th1, th2, w1, w2 = x
    gvec = np.array([G * math.sin(gam), -G * math.cos(gam)])
    e1, e2, n1, n2 = ev(th1), ev(th2), nv(th1), nv(th2)
    rh = L * e1

    def accs(a1, a2):
        am1 = A * (a1 * n1 - w1**2 * e1)
        ah = L * (a1 * n1 - w1**2 * e1)
        am2 = ah - B * (a2 * n2 - w2**2 * e2)
        return am1, ah, am2

    def residual(a1, a2):
        am1, ah, am2 = accs(a1, a2)
        r1, r2 = A * e1, rh - B * e2
        whole = (cross(r1, M_LEG * (am1 - gvec)) + cross(rh, MH * (ah - gvec))
                 + cross(r2, M_LEG * (am2 - gvec)))
        swing = cross(r2 - rh, M_LEG * (am2 - gvec))
        return np.array([whole, swing])

    r0 = residual(0.0, 0.0)
    K = np.column_stack([residual(1.0, 0.0) - r0, residual(0.0, 1.0) - r0])
    return np.linalg.solve(K, -r0)


def goswami_qdd(x, gam):
    """Goswami et al.'s M, C, G (q = [theta_ns, theta_s] from the vertical, l = a + b), with
    theta_ns = theta2 + gamma, theta_s = theta1 + gamma (the slope normal is the vertical turned
    by gamma towards downhill)."""
    th1, th2, w1, w2 = x
    tns, ts, wns, ws = th2 + gam, th1 + gam, w2, w1
    m, mh, a, b, l, g = M_LEG, MH, A, B, L, G
    Mg = np.array([[m * b * b, -m * l * b * math.cos(ts - tns)],
                   [-m * l * b * math.cos(ts - tns), (mh + m) * l * l + m * a * a]])
    Cg = np.array([[0.0, m * l * b * math.sin(ts - tns) * ws],
                   [-m * l * b * math.sin(ts - tns) * wns, 0.0]])
    Gg = np.array([m * b * g * math.sin(tns), -(mh * l + m * a + m * l) * g * math.sin(ts)])
    qdd = np.linalg.solve(Mg, -Cg @ np.array([wns, ws]) - Gg)
    return np.array([qdd[1], qdd[0]])


def self_checks(n=200, seed=11):
    rng = np.random.default_rng(seed)
    worst = {"newton_euler": 0.0, "goswami": 0.0, "energy_rate": 0.0, "jacobian_fd": 0.0}
    for _ in range(n):
        x = np.concatenate([rng.uniform(-0.8, 0.8, 2), rng.uniform(-3, 3, 2)])
        gam = rng.uniform(0.0, 0.2)
        f = np.array(flow(x, gam))
        worst["newton_euler"] = max(worst["newton_euler"],
                                    float(np.max(np.abs(f[2:] - newton_euler_qdd(x, gam)))))
        worst["goswami"] = max(worst["goswami"], float(np.max(np.abs(f[2:] - goswami_qdd(x, gam)))))
        dE = np.array(F["dE"](*x, gam))
        worst["energy_rate"] = max(worst["energy_rate"], abs(float(dE @ f)))
        h = 1e-6
        Jfd = np.column_stack([(np.array(flow(x + h * np.eye(4)[k], gam))
                                - np.array(flow(x - h * np.eye(4)[k], gam))) / (2 * h)
                               for k in range(4)])
        worst["jacobian_fd"] = max(worst["jacobian_fd"], float(np.max(np.abs(Jfd - flow_jac(x, gam)))))
    worst["states"] = n
    return worst


# ---------------------------------------------------------------------------------------------
# Impact
# ---------------------------------------------------------------------------------------------


def impact_momentum(x):
    """Post-impact rates [th1', th2'] in the OLD labels (leg1, leg2) from angular momentum:
    whole walker about the new contact (leg2's foot), trailing leg1 about the hip."""
    th1, th2 = x[0], x[1]
    pre = points(x)
    P = pre[3][1]
    rh = pre[1][1]
    Hw_pre = sum(cross(r - P, m * v) for m, r, v in pre[:3])
    Ht_pre = cross(pre[0][1] - rh, M_LEG * pre[0][2])

    def post(u1, u2):
        # new stance leg = leg2 pivoting about P (rate u2 of th2), trailing leg1 about the hip
        vh = L * u2 * nv(th2)  # hip = P + L e(th2)
        v1 = vh - B * u1 * nv(th1)  # leg1 mass = hip - b e(th1)
        v2 = A * u2 * nv(th2)  # leg2 mass = P + a e(th2)
        Hw = (cross(pre[0][1] - P, M_LEG * v1) + cross(rh - P, MH * vh)
              + cross(pre[2][1] - P, M_LEG * v2))
        Ht = cross(pre[0][1] - rh, M_LEG * v1)
        return np.array([Hw, Ht])

    K = np.column_stack([post(1.0, 0.0), post(0.0, 1.0)])
    return np.linalg.solve(K, np.array([Hw_pre, Ht_pre]))


def impact_kkt(x):
    """Extended-coordinate impulse solve: returns post rates [xf', zf', th1', th2'] (old labels)
    and the impulse on the new foot."""
    th1, th2 = x[0], x[1]
    Me = np.array(F["Me"](th1, th2), dtype=float)
    Jn = np.array(F["Jn"](th1, th2), dtype=float)
    wm = np.array([0.0, 0.0, x[2], x[3]])
    K = np.zeros((6, 6))
    K[:4, :4] = Me
    K[:4, 4:] = -Jn.T
    K[4:, :4] = Jn
    sol = np.linalg.solve(K, np.concatenate([Me @ wm, np.zeros(2)]))
    return sol[:4], sol[4:]


def reset(x):
    """Impact then the model file's relabel: theta1 <- leg2's angle, theta2 <- leg1's."""
    u = impact_momentum(x)
    return np.array([x[1], x[0], u[1], u[0]])


def reset_jac(x, h=3e-4):
    # 4th-order central differences of an algebraic map (no integration): error ~ h^4 + eps/h
    J = np.zeros((4, 4))
    for k in range(4):
        d = h * np.eye(4)[k]
        J[:, k] = (-reset(x + 2 * d) + 8 * reset(x + d) - 8 * reset(x - d) + reset(x - 2 * d)) / (12 * h)
    return J


# ---------------------------------------------------------------------------------------------
# The step map
# ---------------------------------------------------------------------------------------------


class StepError(Exception):
    pass


def ev_scuff(_t, y):
    return y[0] + y[1]


ev_scuff.terminal = True
ev_scuff.direction = -1


def ev_heel(_t, y):
    return y[0] + y[1]


ev_heel.terminal = True
ev_heel.direction = 1


def ev_fall(_t, y):
    return abs(y[0]) - 1.4


ev_fall.terminal = True
ev_fall.direction = 1


def step(x0, gam, variational=False, dense=False):
    """One step from the post-impact state x0: returns (x_plus, info)."""
    if variational:
        def rhs(_t, y):
            x = y[:4]
            Ph = y[4:].reshape(4, 4)
            return np.concatenate([flow(x, gam), (flow_jac(x, gam) @ Ph).ravel()])
        y0 = np.concatenate([x0, np.eye(4).ravel()])
    else:
        def rhs(_t, y):
            return flow(y, gam)
        y0 = np.asarray(x0, dtype=float)
    sols = []
    t0 = 0.0
    for event in (ev_scuff, ev_heel):
        sol = solve_ivp(rhs, (t0, T_MAX), y0, method="DOP853", rtol=RTOL, atol=ATOL,
                        events=[event, ev_fall], dense_output=dense)
        if sol.status != 1 or len(sol.t_events[0]) == 0:
            raise StepError("fell or no event (status %d, t %.3f)" % (sol.status, sol.t[-1]))
        sols.append(sol)
        t0 = sol.t_events[0][0]
        y0 = sol.y_events[0][0]
    xm = y0[:4]
    if not xm[0] > xm[1]:
        raise StepError("heel guard met with the foot behind")
    xp = reset(xm)
    info = {"t": t0, "x_minus": xm, "sols": sols, "t_scuff": sols[0].t_events[0][0]}
    if variational:
        Ph = y0[4:].reshape(4, 4)
        fm = np.array(flow(xm, gam))
        dg = np.array([1.0, 1.0, 0.0, 0.0])
        S = np.eye(4) - np.outer(fm, dg) / (dg @ fm)
        info["jac"] = reset_jac(xm) @ S @ Ph
    return xp, info


def pmap(x, gam):
    return step(x, gam)[0]


def jac_var(x, gam, k=1):
    """D(P^k) at x from the variational equations; returns (P^k(x), jacobian)."""
    J = np.eye(4)
    for _ in range(k):
        x, info = step(x, gam, variational=True)
        J = info["jac"] @ J
    return x, J


def jac_fd(x, gam, h=1e-4, k=1):
    """D(P^k) by 4th-order central differences (step h in each state component). The map's
    higher derivatives are large (perturbing theta1 moves the start off the section): h = 1e-3
    leaves a truncation error of 1e-6, h = 1e-4 agrees with the variational Jacobian to ~3e-10."""
    def P(y):
        for _ in range(k):
            y = pmap(y, gam)
        return y
    J = np.zeros((4, 4))
    for i in range(4):
        d = h * np.eye(4)[i]
        J[:, i] = (-P(x + 2 * d) + 8 * P(x + d) - 8 * P(x - d) + P(x - 2 * d)) / (12 * h)
    return J


def newton(x0, gam, k=1, tol=1e-13, max_iter=30):
    x = np.array(x0, dtype=float)
    for it in range(max_iter):
        xk, J = jac_var(x, gam, k)
        r = xk - x
        dx = np.linalg.solve(J - np.eye(4), -r)
        x = x + dx
        if np.max(np.abs(dx)) < tol:
            return x, it + 1
    r = np.max(np.abs(jac_var(x, gam, k)[0] - x))
    if r > 1e-10:
        raise StepError("Newton did not converge (residual %.3g)" % r)
    return x, max_iter


def eig_sorted(J):
    lam = np.linalg.eigvals(J)
    return lam[np.argsort(-np.abs(lam))]


def flip_multiplier(J):
    """The real multiplier nearest -1."""
    lam = np.linalg.eigvals(J)
    real = [l.real for l in lam if abs(l.imag) < 1e-9]
    return min(real, key=lambda r: abs(r + 1.0))


def clist(lam):
    return [[float(l.real), float(l.imag)] for l in lam]


# ---------------------------------------------------------------------------------------------
# Reports
# ---------------------------------------------------------------------------------------------


def normal_force_min(info, gam, n=2001):
    """Smallest ground force normal component on the stance foot over the step,
    F = sum m (a - g) (Newton's second law on the point masses)."""
    gvec = np.array([G * math.sin(gam), -G * math.cos(gam)])
    best = (math.inf, None)
    t_end = info["t"]
    for t in np.linspace(0.0, t_end, n):
        sol = info["sols"][0] if t <= info["t_scuff"] else info["sols"][1]
        y = sol.sol(t)[:4]
        f = flow(y, gam)
        th1, th2, w1, w2 = y
        a1, a2 = f[2], f[3]
        am1 = A * (a1 * nv(th1) - w1**2 * ev(th1))
        ah = L * (a1 * nv(th1) - w1**2 * ev(th1))
        am2 = ah - B * (a2 * nv(th2) - w2**2 * ev(th2))
        Fv = M_LEG * (am1 - gvec) + MH * (ah - gvec) + M_LEG * (am2 - gvec)
        if Fv[1] < best[0]:
            best = (float(Fv[1]), float(t))
    return best


def impact_checks(xm, gam):
    """Both impact forms, and the invariants in each."""
    u_mom = impact_momentum(xm)
    w_kkt, lam = impact_kkt(xm)
    pre = points(xm)
    P = pre[3][1]
    rh = pre[1][1]
    # post-impact velocities from the KKT rates (foot1 moving at (w[0], w[1]))
    post = points(np.array([xm[0], xm[1], w_kkt[2], w_kkt[3]]))
    vbase = w_kkt[:2]
    post = [(m, r, v + vbase) for m, r, v in post]
    Hw = lambda pts: sum(cross(r - P, m * v) for m, r, v in pts[:3])
    Ht = lambda pts: cross(pts[0][1] - rh, M_LEG * pts[0][2])
    xp = reset(xm)
    return {
        "rates_momentum_old_labels": [float(v) for v in u_mom],
        "rates_kkt_old_labels": [float(w_kkt[2]), float(w_kkt[3])],
        "momentum_vs_kkt_max_abs": float(np.max(np.abs(u_mom - w_kkt[2:]))),
        "new_foot_velocity_after_kkt": [float(v) for v in post[3][2]],
        "old_foot_velocity_after": [float(v) for v in vbase],
        "impulse_on_new_foot": [float(v) for v in lam],
        "whole_momentum_residual_kkt": float(Hw(post) - Hw(pre)),
        "trailing_momentum_residual_kkt": float(Ht(post) - Ht(pre)),
        "K_minus": float(kinetic(xm)),
        "K_plus": float(kinetic(xp)),
        "K_plus_over_K_minus": float(kinetic(xp) / kinetic(xm)),
        "energy_lost": float(energy(xm, gam) - energy(xp, gam)),
        "nu": float(xm[3] / xm[2]),
    }


def cycle_report(x, gam, fd=True):
    xp, info = step(x, gam, dense=True)
    _, Jv = jac_var(x, gam)
    lam_v = eig_sorted(Jv)
    xm = info["x_minus"]
    alpha = (xm[0] - xm[1]) / 2
    sl = float(np.hypot(*points(xm)[3][1]))
    rep = {
        "gamma": gam,
        "gamma_deg": math.degrees(gam),
        "fixed_point": [float(v) for v in x],
        "residual": float(np.max(np.abs(xp - x))),
        "pre_impact": [float(v) for v in xm],
        "period": float(info["t"]),
        "alpha": float(alpha),
        "step_length": sl,
        "step_length_2Lsin_alpha": 2 * L * math.sin(alpha),
        "speed": sl / info["t"],
        "multipliers_variational": clist(lam_v),
        "abs_multipliers": [float(abs(l)) for l in lam_v],
        "stable": bool(np.max(np.abs(lam_v)) < 1),
        "scuff_time": float(info["t_scuff"]),
    }
    if fd:
        Jf = jac_fd(x, gam)
        lam_f = eig_sorted(Jf)
        rep["multipliers_fd"] = clist(lam_f)
        rep["jacobian_fd_vs_variational_max_abs"] = float(np.max(np.abs(Jf - Jv)))
    # energy along the step
    drift = 0.0
    E0 = energy(x, gam)
    for sol in info["sols"]:
        for y in sol.y.T:
            drift = max(drift, abs(energy(y[:4], gam) - E0))
    rep["energy_drift_in_swing"] = drift
    # the mid-stance scuff: the swing foot's height along the step (dense output)
    ts = np.linspace(0.0, info["t"], 4001)
    hs, ds = [], []
    for t in ts:
        sol = info["sols"][0] if t <= info["t_scuff"] else info["sols"][1]
        y = sol.sol(t)
        hs.append(L * (math.cos(y[0]) - math.cos(y[1])))
        ds.append(y[0] - y[1])
    hs, ds = np.array(hs), np.array(ds)
    below = ts[(hs < 0) & (ts > 1e-3) & (ts < info["t"] - 1e-3)]
    rep["scuff"] = {
        "s_falls_through_0_at": float(info["t_scuff"]),
        "th1_minus_th2_there": float(info["sols"][0].y_events[0][0][0]
                                     - info["sols"][0].y_events[0][0][1]),
        "foot_passes_stance_foot_at": float(ts[np.argmax(ds > 0)]),
        "foot_below_ground_from_to": [float(below[0]), float(below[-1])] if len(below) else None,
        "lowest_foot_height": float(hs.min()),
    }
    rep["impact"] = impact_checks(xm, gam)
    rep["min_normal_force"], rep["min_normal_force_t"] = normal_force_min(info, gam)
    return rep


def continue_to(x, g_from, g_to, dg=0.004, k=1):
    """Natural continuation of a period-k fixed point from g_from to g_to (linear predictor)."""
    n = max(1, int(math.ceil(abs(g_to - g_from) / dg)))
    gs = np.linspace(g_from, g_to, n + 1)[1:]
    prev = None
    g_prev = g_from
    for g in gs:
        guess = x if prev is None else x + (x - prev[1]) * (g - g_prev) / (g_prev - prev[0])
        xn, _ = newton(guess, g, k)
        prev = (g_prev, x)
        x, g_prev = xn, g
    return x


def locate_flip(x_lo, g_lo, x_hi, g_hi, k=1, tol=1e-10):
    """Secant (regula falsi with Illinois safeguard) on mu(gamma) + 1 = 0 along the branch."""
    def mu(x, g):
        x, _ = newton(x, g, k)
        _, J = jac_var(x, g, k)
        return flip_multiplier(J) + 1.0, x
    f_lo, x_lo = mu(x_lo, g_lo)
    f_hi, x_hi = mu(x_hi, g_hi)
    if f_lo * f_hi > 0:
        raise StepError("flip not bracketed")
    side = 0
    for _ in range(60):
        g = g_hi - f_hi * (g_hi - g_lo) / (f_hi - f_lo)
        xg = x_lo + (x_hi - x_lo) * (g - g_lo) / (g_hi - g_lo)
        f, xg = mu(xg, g)
        if f * f_hi < 0:
            g_lo, f_lo, x_lo = g_hi, f_hi, x_hi
            g_hi, f_hi, x_hi = g, f, xg
            side = 0
        else:
            g_hi, f_hi, x_hi = g, f, xg
            side += 1
            if side >= 2:
                f_lo *= 0.5
        if abs(g_hi - g_lo) < tol or f == 0.0:
            return g, xg
    raise StepError(f"flip not located to {tol} rad in 60 secant steps (bracket {g_lo}..{g_hi})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  "compass_gait.json"))
    args = ap.parse_args()
    t_start = time.time()
    report = {
        "model": "compass gait, Goswami, Thuilot & Espiau (INRIA RR-2996, 1996)",
        "parameters": {"m": M_LEG, "mh": MH, "a": A, "b": B, "g": G, "gamma": GAMMA0},
        "conventions": "slope frame (x downhill, z normal); theta from the slope normal, foot->hip,"
                       " positive forward; state [th1, th2, th1', th2'] just after heel strike and"
                       " relabel (theta1 <- leg2, theta2 <- leg1)",
        "solver": {"method": "DOP853", "rtol": RTOL, "atol": ATOL},
        "versions": {"python": sys.version.split()[0], "numpy": np.__version__,
                     "scipy": scipy.__version__, "sympy": sp.__version__},
    }
    report["self_checks"] = self_checks()

    # walk from the guess, then Newton
    x = np.array(GUESS)
    for _ in range(40):
        x = pmap(x, GAMMA0)
    x3, iters = newton(x, GAMMA0)
    rep3 = cycle_report(x3, GAMMA0)
    rep3["newton_iterations"] = iters
    rep3["start"] = {"guess": GUESS, "walked_steps": 40}
    report["cycle_3deg"] = rep3

    # period-1 points along gamma
    pts = {}
    xlo = continue_to(x3, GAMMA0, 0.05)
    pts["0.05"] = cycle_report(xlo, 0.05, fd=True)
    x02 = continue_to(xlo, 0.05, 0.02)
    pts["0.02"] = cycle_report(x02, 0.02, fd=True)
    x07 = continue_to(x3, GAMMA0, 0.07)
    pts["0.07"] = cycle_report(x07, 0.07, fd=True)
    report["period1_points"] = pts

    # first flip: continuation in steps of 0.002 rad until mu < -1, then the secant
    g, xg = 0.07, x07
    f_prev = flip_multiplier(jac_var(xg, g)[1])
    branch = [{"gamma": g, "flip_multiplier": f_prev}]
    while True:
        g_next = g + 0.002
        xn = continue_to(xg, g, g_next, dg=0.002)
        f_next = flip_multiplier(jac_var(xn, g_next)[1])
        branch.append({"gamma": g_next, "flip_multiplier": f_next})
        if f_next < -1.0:
            break
        g, xg, f_prev = g_next, xn, f_next
    g_flip, x_flip = locate_flip(xg, g, xn, g_next)
    _, Jflip = jac_var(x_flip, g_flip)
    Jflip_fd = jac_fd(x_flip, g_flip)
    lam = eig_sorted(Jflip)
    flip = {
        "gamma": g_flip,
        "gamma_deg": math.degrees(g_flip),
        "fixed_point": [float(v) for v in x_flip],
        "multipliers_variational": clist(lam),
        "multipliers_fd": clist(eig_sorted(Jflip_fd)),
        "flip_multiplier_fd_plus_1": float(flip_multiplier(Jflip_fd) + 1.0),
        "branch_samples": branch,
    }
    report["first_flip"] = flip

    # period-2 branch: Newton on P^2 from x* +- delta v just past the flip
    lam_all, vecs = np.linalg.eig(Jflip)
    v = np.real(vecs[:, np.argmin(np.abs(lam_all + 1.0))])
    v = v / np.linalg.norm(v)
    g2 = g_flip + 0.002
    x1_at = continue_to(x_flip, g_flip, g2, dg=0.002)
    x2 = None
    tried = []
    for delta in (0.01, 0.03, 0.003, 0.1, -0.01, -0.03):
        try:
            cand, _ = newton(x1_at + delta * v, g2, k=2)
        except (StepError, np.linalg.LinAlgError) as err:
            tried.append({"delta": delta, "result": str(err)})
            continue
        d1 = float(np.max(np.abs(pmap(cand, g2) - cand)))
        tried.append({"delta": delta, "P_residual": d1})
        if d1 > 1e-6:
            x2 = cand
            break
    p2 = {"start_gamma": g2, "attempts": tried}
    if x2 is not None:
        _, J2 = jac_var(x2, g2, k=2)
        p2["start_point"] = [float(v) for v in x2]
        p2["start_multipliers"] = clist(eig_sorted(J2))
        g, xg = g2, x2
        f_prev = flip_multiplier(J2)
        samples = [{"gamma": g, "flip_multiplier": f_prev}]
        while g < 0.095:
            g_next = g + 0.001
            xn = continue_to(xg, g, g_next, dg=0.001, k=2)
            f_next = flip_multiplier(jac_var(xn, g_next, k=2)[1])
            samples.append({"gamma": g_next, "flip_multiplier": f_next})
            if f_next < -1.0:
                break
            g, xg, f_prev = g_next, xn, f_next
        g4, x4 = locate_flip(xg, g, xn, g_next, k=2)
        x4b = pmap(x4, g4)
        _, J4 = jac_var(x4, g4, k=2)
        J4fd = jac_fd(x4, g4, k=2)
        p2["flip"] = {
            "gamma": g4,
            "gamma_deg": math.degrees(g4),
            "points": [[float(v) for v in x4], [float(v) for v in x4b]],
            "alphas": [float((x4b[1] - x4b[0]) / 2), float((x4[1] - x4[0]) / 2)],
            "multipliers_variational": clist(eig_sorted(J4)),
            "multipliers_fd": clist(eig_sorted(J4fd)),
            "flip_multiplier_fd_plus_1": float(flip_multiplier(J4fd) + 1.0),
        }
        p2["samples"] = samples
    report["period2_branch"] = p2
    report["wall_time_s"] = time.time() - t_start

    text = json.dumps(report, indent=2)
    print(text)
    with open(args.out, "w") as fh:
        fh.write(text + "\n")


if __name__ == "__main__":
    main()
