#!/usr/bin/env python3
"""Independent reference numbers for the rigid crossed-frames walker (F. Asano, two identical crossed
frames on one hub, coupled by a viscous hip damper).

Written apart from the project's derivation (derive/), simulator (sim/) and generated code, from the
model file's conventions (models/crossed_frames.toml) and the physics, so that the tool's `walker
cycle` and `walker surface` numbers have something to be compared with. Not used by the build.

Model (slope frame: x along the slope, downhill; z normal to it, up; gravity (g sin phi, -g cos phi)
[m/s^2]). Coordinates [rad]: theta1, the angle of the stance frame's stance spoke (tip -> hub) from the
slope normal, positive forward (the unit vector u = (sin theta, cos theta)); theta2, the same for the
swing frame's designated swing spoke. Each frame has four spokes of length l a quarter turn apart, the
directions hub -> tip being -u (tip0, below the hub at angle 0), -w (tip1, behind), u (tip2), w
(tip3, ahead), w = (cos theta, -sin theta). The stance tip (frame 1, tip0) is pinned at the origin, so
the hub is at l u(theta1). Mass model: each frame is four point masses m/4 on its spokes at radius r
from the hub (the paper's Fig. 4, right), so its centre of mass is at the hub and its inertia about it
is I = m r^2, exactly the model file's (mass m at the hub, inertia I = m r^2). Hip damper: a torque
-eta (theta1' - theta2') on frame 1 and the opposite on frame 2 (Rayleigh function
eta (theta1' - theta2')^2 / 2). State x = [theta1, theta2, theta1', theta2'] [rad, rad/s]; the
section is just after heel strike (after the relabel).

A step: stance with frame 1's tip0 pinned (bilateral, as the model file's [ground] says) until the
heel strike, frame 2's tip0 height l cos theta1 - l cos theta2 falling through 0 (with the tip ahead,
x > 0); plastic impact: frame 2's tip0 becomes the pinned pivot, frame 1's tip0 is released, the hip
holds; relabel per [impact]: theta1+ = frame 2's angle, theta2+ = frame 1's angle - pi/2 (frame 1's
tip3, the spoke ahead of its hub, is the next swing spoke; checked from the tip positions).

Equations: the Lagrangian of the eight point masses in sympy (M(q) q'' = rhs), lambdified; checked at
seeded random states against (a) the closed form of bench/scipy/crossed_frames_step.py and (b) a
Newton-Euler form written by hand from the point masses' accelerations (moments about the stance tip
for the whole walker, about the hub for frame 2), and the energy rate against -eta (theta1'-theta2')^2.
Impact, two ways that share no code beyond the point kinematics: (A) angular momentum of the whole
walker about the new contact point and of frame 1 (the old stance frame, the new swing frame) about
the hub, both conserved, computed as sums over the point masses; (B) a plastic constraint (KKT) solve
in extended coordinates [x_hub1, z_hub1, theta1, x_hub2, z_hub2, theta2] with the hub free, the
hub-to-hub and new-tip constraints holding after the impact.

Integration: solve_ivp DOP853, rtol = atol = 1e-12; the heel strike is a terminal event located by
SciPy (brentq on the dense output, about 4 machine epsilons); its residual time is reported.
Fixed point: Newton on the post-impact -> post-impact map in the full 4-D state with central finite
differences, from the model file's [cycle] guess. Multipliers: eigenvalues of that 4x4 Jacobian
(central differences, h = 1e-5), and as a check from the variational equations with the heel strike's
reset projected onto its guard (one multiplier is structurally 0: the image satisfies
theta1+ + theta2+ = -pi/2).

Run: python3 bench/reference/crossed_frames.py [--out FILE]  (prints JSON; default FILE
bench/reference/crossed_frames.json next to this script; the run time goes to stderr).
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
from scipy.optimize import minimize_scalar

# Defaults of models/crossed_frames.toml: kg, m, m, N m s/rad, rad, m/s^2.
DEFAULT = {"m": 1.0, "l": 1.0, "r": 0.3, "eta": 0.2, "phi": 0.3, "g": 9.81}
GUESS = [-0.37, -1.2, 2.3, 3.0]  # [cycle] guess, post-impact
RTOL = ATOL = 1e-12
T_MAX = 10.0  # longest step accepted [s]
H_NEWTON = 1e-6  # central-difference step for Newton's Jacobian
H_MULT = 1e-5  # central-difference step for the multipliers
ALPHA_EPS = 0.366324  # alpha of the eps table [rad]

FIG10_R = [0.05, 0.3, 0.6, 0.9, 1.0]
FIG10_ETA = [0.1, 0.2, 0.3]
FIG11_PHI = [0.05, 0.2, 0.5]


class StepError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# Derivation (sympy): the Lagrangian of eight point masses
# ---------------------------------------------------------------------------------------------


def derive():
    th1, th2, w1, w2 = sp.symbols("theta1 theta2 w1 w2", real=True)
    m, l, r, g, phi, eta = sp.symbols("m l r g phi eta", positive=True)
    q, w = [th1, th2], [w1, w2]

    def u(t):
        return sp.Matrix([sp.sin(t), sp.cos(t)])

    def ac(t):
        return sp.Matrix([sp.cos(t), -sp.sin(t)])

    hub = l * u(th1)
    pts = [hub + r * e for t in (th1, th2) for e in (-u(t), -ac(t), u(t), ac(t))]
    gvec = sp.Matrix([g * sp.sin(phi), -g * sp.cos(phi)])
    wv = sp.Matrix(w)
    T = sum(((m / 4) * (p.jacobian(q) * wv).dot(p.jacobian(q) * wv) / 2 for p in pts), sp.S(0))
    V = sum((-(m / 4) * gvec.dot(p) for p in pts), sp.S(0))
    T, V = sp.simplify(T), sp.simplify(V)
    D = eta * (w1 - w2) ** 2 / 2
    Lg = T - V
    M = sp.simplify(sp.hessian(T, w))
    dTdw = [sp.diff(T, wi) for wi in w]
    rhs = sp.Matrix([-sum(sp.diff(dTdw[i], q[j]) * w[j] for j in range(2))
                     + sp.diff(Lg, q[i]) - sp.diff(D, w[i]) for i in range(2)])
    rhs = sp.simplify(rhs)
    qdd = sp.simplify(M.LUsolve(rhs))
    f = sp.Matrix([w1, w2, qdd[0], qdd[1]])
    X = [th1, th2, w1, w2]
    Jf = f.jacobian(X)
    args = X + [m, l, r, g, phi, eta]
    # symbolic checks: the mass matrix is diag(I + 2 m l^2, I) with I = m r^2, and the energy rate
    # along the flow is -eta (w1 - w2)^2
    I_sym = m * r ** 2
    mass_ok = sp.simplify(M - sp.diag(I_sym + 2 * m * l ** 2, I_sym)) == sp.zeros(2, 2)
    E = T + V
    Edot = sum(sp.diff(E, X[i]) * f[i] for i in range(4))
    edot_ok = sp.simplify(Edot + eta * (w1 - w2) ** 2) == 0
    return {
        "qdd": sp.lambdify(args, [qdd[0], qdd[1]], "math"),
        "Jf": sp.lambdify(args, Jf, "numpy"),
        "E": sp.lambdify(args, E, "math"),
        "T": sp.lambdify(args, T, "math"),
        "text": {"M": str(M), "T": str(T), "V": str(V), "qdd": [str(qdd[0]), str(qdd[1])]},
        "symbolic_mass_matrix_is_diag_I_plus_2ml2_I": bool(mass_ok),
        "symbolic_energy_rate_is_minus_eta_dw2": bool(edot_ok),
    }


F = None  # filled by main()


def pargs(p):
    return (p["m"], p["l"], p["r"], p["g"], p["phi"], p["eta"])


def flow(x, p):
    a1, a2 = F["qdd"](x[0], x[1], x[2], x[3], *pargs(p))
    return np.array([x[2], x[3], a1, a2])


def energy(x, p):
    return F["E"](x[0], x[1], x[2], x[3], *pargs(p))


# ---------------------------------------------------------------------------------------------
# Point kinematics by hand (numpy; also works on complex arrays for complex-step derivatives)
# ---------------------------------------------------------------------------------------------


def unit(th):
    return np.array([np.sin(th), np.cos(th)])


def across(th):
    return np.array([np.cos(th), -np.sin(th)])


def turn(om, v):
    """Velocity of a point at offset v from the centre of a body turning at om (positive forward)."""
    return om * np.array([v[1], -v[0]])


def cross(a, b):
    """Planar moment of b at offset a, positive in the forward sense (cross(u, w) = 1)."""
    return a[1] * b[0] - a[0] * b[1]


def spokes(th):
    """Unit vectors hub -> tip k (k = 0..3) of a frame at angle th."""
    uu, ww = unit(th), across(th)
    return [-uu, -ww, uu, ww]


def gravity(p):
    return np.array([p["g"] * math.sin(p["phi"]), -p["g"] * math.cos(p["phi"])])


def masses(p, hub, vhub, ahub, th, om, al):
    """The eight point masses: (frame, mass, position, velocity, acceleration), from the hub's motion
    and each frame's angle, rate and angular acceleration (lists of two)."""
    out = []
    for i in range(2):
        for e in spokes(th[i]):
            rho = p["r"] * e
            out.append((i, p["m"] / 4, hub + rho, vhub + turn(om[i], rho),
                        ahub + turn(al[i], rho) - om[i] ** 2 * rho))
    return out


def stance_masses(x, p, qdd=(0.0, 0.0)):
    l = p["l"]
    hub = l * unit(x[0])
    vhub = l * x[2] * across(x[0])
    ahub = l * qdd[0] * across(x[0]) - l * x[2] ** 2 * unit(x[0])
    return masses(p, hub, vhub, ahub, x[:2], x[2:4], qdd), hub


def kinetic(pts):
    return sum(0.5 * mk * float(np.dot(v, v)) for _, mk, _, v, _ in pts)


def tips(x, p):
    """Tip positions [frame][k] in the stance configuration."""
    hub = p["l"] * unit(x[0])
    return [[hub + p["l"] * e for e in spokes(x[i])] for i in range(2)]


def strike_height(x, p):
    return tips(x, p)[1][0][1]


def newton_euler_qdd(x, p):
    """Angular accelerations from moments (by hand): whole walker about the pinned stance tip (only
    gravity has a moment there), frame 2 about the hub (only the damper torque eta (w1 - w2))."""
    gv = gravity(p)

    def residual(qdd):
        pts, hub = stance_masses(x, p, qdd)
        r1 = sum(mk * cross(pos, acc) - cross(pos, mk * gv) for _, mk, pos, _, acc in pts)
        r2 = sum(mk * cross(pos - hub, acc) - cross(pos - hub, mk * gv)
                 for fr, mk, pos, _, acc in pts if fr == 1) - p["eta"] * (x[2] - x[3])
        return np.array([r1, r2])

    r0 = residual((0.0, 0.0))
    A = np.column_stack([residual((1.0, 0.0)) - r0, residual((0.0, 1.0)) - r0])
    return np.linalg.solve(A, -r0)


def ground_force(x, p):
    """The ground's force on the walker at the stance tip (the only contact): sum m_k (a_k - g)."""
    qdd = flow(x, p)[2:]
    pts, _ = stance_masses(x, p, qdd)
    gv = gravity(p)
    return sum(mk * (acc - gv) for _, mk, _, _, acc in pts)


def closed_form_qdd(x, p):
    """bench/scipy/crossed_frames_step.py's right-hand side (the paper's eq. 3)."""
    m, l, g, phi, eta = p["m"], p["l"], p["g"], p["phi"], p["eta"]
    inertia = m * p["r"] ** 2
    uH = -eta * (x[2] - x[3])
    return np.array([(2 * m * g * l * math.sin(x[0] + phi) + uH) / (inertia + 2 * m * l * l),
                     -uH / inertia])


# ---------------------------------------------------------------------------------------------
# Heel-strike impact, two ways, and the relabel
# ---------------------------------------------------------------------------------------------


def relabel(xm, om1, om2):
    """[theta1+, theta2+, theta1'+, theta2'+] from the pre-impact angles and the frames' rates after."""
    return np.array([xm[1], xm[0] - np.pi / 2, om2, om1])


def impact_momentum(xm, p):
    """(A) Conservation of the whole walker's angular momentum about the new contact point P (the
    only impulses are the ground's at P; the old tip leaves with none) and of frame 1's about the hub
    (it feels only the hub's impulse). Unknowns: the frames' rates after (frame 2 pivoting on P)."""
    l = p["l"]
    pts, hub = stance_masses(xm, p)
    P = hub + l * spokes(xm[1])[0]

    def momenta(pts_):
        hP = sum(mk * cross(pos - P, v) for _, mk, pos, v, _ in pts_)
        h1 = sum(mk * cross(pos - hub, v) for fr, mk, pos, v, _ in pts_ if fr == 0)
        return np.array([hP, h1])

    def after(om1, om2):
        vhub = turn(om2, hub - P)
        return masses(p, hub, vhub, 0 * hub, xm[:2], [om1, om2], [0.0, 0.0])

    b = momenta(pts)
    A = np.column_stack([momenta(after(1.0, 0.0)), momenta(after(0.0, 1.0))])
    sol, _, rank, _ = np.linalg.lstsq(A, b, rcond=1e-13)  # rank 1 if r = 0 (frame 1's rate is free)
    om1, om2 = sol
    post_pts = after(om1, om2)
    return {"om": (om1, om2), "x_plus": relabel(xm, om1, om2), "rank": int(rank),
            "K_minus": kinetic(pts), "K_plus": kinetic(post_pts),
            "momentum_residual": (momenta(post_pts) - b).tolist(),
            "P": P, "hub": hub}


def impact_kkt(xm, p):
    """(B) Plastic impact in extended coordinates q = [x_hub1, z_hub1, theta1, x_hub2, z_hub2, theta2]
    (hubs free): M (q'+ - q'-) = J^T Lambda, J q'+ = 0 with J the hub-to-hub and new-tip velocity
    constraints. Lambda = [impulse on frame 1 at the hub from frame 2, ground impulse on frame 2's tip]."""
    l, r, m = p["l"], p["r"], p["m"]
    hub = l * unit(xm[0])
    vhub = l * xm[2] * across(xm[0])
    Mbar = np.zeros((6, 6))
    for i in range(2):
        for e in spokes(xm[i]):
            Jk = np.zeros((2, 6))
            Jk[:, 3 * i:3 * i + 2] = np.eye(2)
            Jk[:, 3 * i + 2] = turn(1.0, r * e)
            Mbar += (m / 4) * Jk.T @ Jk
    J = np.zeros((4, 6))
    J[0:2, 0:2] = np.eye(2)
    J[0:2, 3:5] = -np.eye(2)
    J[2:4, 3:5] = np.eye(2)
    J[2:4, 5] = turn(1.0, l * spokes(xm[1])[0])
    qd_m = np.array([vhub[0], vhub[1], xm[2], vhub[0], vhub[1], xm[3]])
    K = np.zeros((10, 10))
    K[:6, :6] = Mbar
    K[:6, 6:] = -J.T
    K[6:, :6] = J
    rhs = np.concatenate([Mbar @ qd_m, np.zeros(4)])
    sol = np.linalg.lstsq(K, rhs, rcond=1e-13)[0]  # KKT is singular only if r = 0
    qd_p, lam = sol[:6], sol[6:]
    old_tip_v = qd_p[0:2] + turn(qd_p[2], l * spokes(xm[0])[0])
    return {"om": (qd_p[2], qd_p[5]), "x_plus": relabel(xm, qd_p[2], qd_p[5]),
            "hub_velocity_plus": qd_p[0:2], "impulse_hub_on_frame1": lam[:2],
            "impulse_ground_on_new_tip": lam[2:], "old_tip_velocity_plus": old_tip_v,
            "K_minus": 0.5 * qd_m @ Mbar @ qd_m, "K_plus": 0.5 * qd_p @ Mbar @ qd_p}


def swing_spoke_angle_from_geometry(xm, p):
    """The angle (tip -> hub, from the normal) of frame 1's tip3 at the strike, from positions."""
    t = tips(xm, p)[0][3]
    d = p["l"] * unit(xm[0]) - t
    a = math.atan2(d[0], d[1])
    return a


# ---------------------------------------------------------------------------------------------
# One step
# ---------------------------------------------------------------------------------------------


def run_step(x0, p, dense=False, variational=False, dissipation=False):
    m, l, r, g, phi, eta = pargs(p)
    qdd = F["qdd"]
    Jf = F["Jf"]
    n = 4

    def base(y):
        a1, a2 = qdd(y[0], y[1], y[2], y[3], m, l, r, g, phi, eta)
        return [y[2], y[3], a1, a2]

    if variational:
        def rhs(_t, y):
            Phi = y[4:20].reshape(4, 4)
            Jm = np.array(Jf(y[0], y[1], y[2], y[3], m, l, r, g, phi, eta), dtype=float)
            return np.concatenate([base(y), (Jm @ Phi).ravel()])
        y0 = np.concatenate([x0, np.eye(4).ravel()])
    elif dissipation:
        def rhs(_t, y):
            return base(y) + [eta * (y[2] - y[3]) ** 2]
        y0 = np.concatenate([x0, [0.0]])
    else:
        def rhs(_t, y):
            return base(y)
        y0 = np.array(x0, dtype=float)

    def heel(_t, y):
        return l * math.cos(y[0]) - l * math.cos(y[1])  # frame 2's tip0 height, by hand
    heel.terminal = True
    heel.direction = -1.0

    def falls_back(_t, y):
        return y[2]  # the stance frame stops and rolls back: no strike ahead
    falls_back.terminal = True
    falls_back.direction = -1.0

    sol = solve_ivp(rhs, (0.0, T_MAX), y0, method="DOP853", rtol=RTOL, atol=ATOL,
                    events=[heel, falls_back], dense_output=dense)
    if sol.status != 1:
        raise StepError(f"no heel strike within {T_MAX} s ({sol.message})")
    if len(sol.t_events[1]):
        raise StepError(f"falls back: theta1' reaches 0 at theta1 = {sol.y_events[1][0][0]:.6f} "
                        f"(mid-stance at -phi = {-phi:.6f}) after {sol.t_events[1][0]:.6f} s")
    te, ye = sol.t_events[0][0], sol.y_events[0][0]
    xm = ye[:4]
    tip = tips(xm, p)[1][0]
    if tip[0] <= 0:
        raise StepError(f"strike with the swing tip behind the stance tip (x = {tip[0]})")
    return te, ye, sol


def step_map(x0, p):
    te, ye, _ = run_step(x0, p)
    return impact_momentum(ye[:4], p)["x_plus"], te


def pmap(x, p):
    return step_map(x, p)[0]


def fd_jacobian(x, p, h):
    Jm = np.zeros((4, 4))
    for k in range(4):
        xp, xm = np.array(x, dtype=float), np.array(x, dtype=float)
        xp[k] += h
        xm[k] -= h
        Jm[:, k] = (pmap(xp, p) - pmap(xm, p)) / (2 * h)
    return Jm


def newton(x0, p, tol=5e-13, max_iter=30):
    x = np.array(x0, dtype=float)
    log = []
    for it in range(max_iter):
        res = pmap(x, p) - x
        log.append(float(np.max(np.abs(res))))
        if log[-1] < tol:
            return x, log
        Jm = fd_jacobian(x, p, H_NEWTON)
        dx = np.linalg.solve(Jm - np.eye(4), -res)
        # damp a step that would not reduce the residual (far starts)
        lam = 1.0
        while lam > 1e-3:
            try:
                xn = x + lam * dx
                rn = np.max(np.abs(pmap(xn, p) - xn))
                if rn < log[-1] or lam < 0.02:
                    break
            except StepError:
                pass
            lam *= 0.5
        x = x + lam * dx
    res = np.max(np.abs(pmap(x, p) - x))
    log.append(float(res))
    if res < 1e-10:
        return x, log
    raise StepError(f"Newton did not converge: residual {res:.3e}")


def complex_step(fun, x, n_out, h=1e-30):
    Jm = np.zeros((n_out, len(x)))
    for k in range(len(x)):
        z = np.array(x, dtype=complex)
        z[k] += 1j * h
        Jm[:, k] = np.imag(fun(z)) / h
    return Jm


def impact_rates_complex(xm, p):
    """Impact (A) on a complex state (for complex-step derivatives of the reset)."""
    l = p["l"]
    pts, hub = stance_masses(xm, p)
    P = hub + l * spokes(xm[1])[0]

    def momenta(pts_):
        return np.array([sum(mk * cross(pos - P, v) for _, mk, pos, v, _ in pts_),
                         sum(mk * cross(pos - hub, v) for fr, mk, pos, v, _ in pts_ if fr == 0)])

    def after(om1, om2):
        return masses(p, hub, turn(om2, hub - P), 0 * hub, xm[:2], [om1, om2], [0.0, 0.0])

    b = momenta(pts)
    A = np.column_stack([momenta(after(1.0, 0.0)), momenta(after(0.0, 1.0))])
    om1, om2 = np.linalg.solve(A, b)
    return np.array([xm[1], xm[0] - np.pi / 2, om2, om1])


def variational_jacobian(x, p):
    te, ye, _ = run_step(x, p, variational=True)
    xm, Phi = ye[:4], ye[4:20].reshape(4, 4)
    f = flow(xm, p)
    dg = complex_step(lambda z: np.array([strike_height(z, p)]), xm, 1)[0]
    DR = complex_step(lambda z: impact_rates_complex(z, p), xm, 4)
    return DR @ (np.eye(4) - np.outer(f, dg) / (dg @ f)) @ Phi


def eig_list(Jm):
    ev = np.linalg.eigvals(Jm)
    ev = sorted(ev, key=lambda z: -abs(z))
    return [{"re": float(z.real), "im": float(z.imag), "abs": float(abs(z))} for z in ev]


# ---------------------------------------------------------------------------------------------
# The gait at a fixed point
# ---------------------------------------------------------------------------------------------


def normal_force_min(sol, T, p, n=4001):
    def N(t):
        return float(ground_force(sol.sol(t)[:4], p)[1])
    ts = np.linspace(0.0, T, n)
    vals = np.array([N(t) for t in ts])
    k = int(np.argmin(vals))
    if k in (0, n - 1):
        return {"N": float(vals[k]), "t_s": float(ts[k]), "at": "start" if k == 0 else "strike"}
    res = minimize_scalar(N, bounds=(ts[k - 1], ts[k + 1]), method="bounded",
                          options={"xatol": 1e-13})
    return {"N": float(res.fun), "t_s": float(res.x), "at": "interior"}


def other_tips_clearance(sol, T, p, n=4001):
    """Every spoke tip but the stance tip and the striking one over the step: its height at the start
    and at the strike and its lowest interior local minimum (None if it has none). After the relabel
    frame 2's tip1 is the tip just released (height 0 at the start, rising)."""
    ts = np.linspace(0.0, T, n)
    hs = np.array([[[float(z[1]) for z in fr] for fr in tips(sol.sol(t)[:4], p)] for t in ts])
    out, low = {}, None
    for i in range(2):
        for k in range(4):
            if (i, k) in ((0, 0), (1, 0)):
                continue
            z = hs[:, i, k]
            mins = [j for j in range(1, n - 1) if z[j] <= z[j - 1] and z[j] <= z[j + 1]]
            key = f"frame{i + 1}_tip{k}"
            jm = min(mins, key=lambda j: z[j]) if mins else None
            out[key] = {"start_m": float(z[0]), "strike_m": float(z[-1]),
                        "interior_min_m": None if jm is None else float(z[jm]),
                        "interior_min_t_s": None if jm is None else float(ts[jm])}
            if jm is not None and (low is None or z[jm] < low[1]):
                low = (key, float(z[jm]), float(ts[jm]))
    return {"lowest_interior_min": None if low is None else
            {"tip": low[0], "height_m": low[1], "t_s": low[2]}, "tips": out}


def gait(x_star, p, log=None, full=True):
    te, ye, sol = run_step(x_star, p, dense=True, dissipation=True)
    xm = ye[:4]
    A = impact_momentum(xm, p)
    B = impact_kkt(xm, p)
    x_next = A["x_plus"]
    P = A["P"]
    step_length = float(P[0])
    J_fd = fd_jacobian(x_star, p, H_MULT)
    out = {
        "parameters": dict(p, I=p["m"] * p["r"] ** 2),
        "fixed_point": [float(v) for v in x_star],
        "return_map_residual_max_abs": float(np.max(np.abs(x_next - x_star))),
        "step_period_s": float(te),
        "alpha_rad": float((xm[0] - xm[1]) / 2),
        "step_length_m": step_length,
        "speed_m_per_s": step_length / float(te),
        "multipliers_fd": eig_list(J_fd),
        "K_plus_over_K_minus": float(A["K_plus"] / A["K_minus"]),
        "min_normal_force": normal_force_min(sol, te, p),
        "state_before_strike": [float(v) for v in xm],
    }
    if log is not None:
        out["newton_residual_log"] = log
    if full:
        J_var = variational_jacobian(x_star, p)
        e0, e1 = energy(x_star, p), energy(xm, p)
        geo = swing_spoke_angle_from_geometry(xm, p)
        out.update({
            "multipliers_variational": eig_list(J_var),
            "jacobian_fd_minus_variational_max_abs": float(np.max(np.abs(J_fd - J_var))),
            "stable": bool(max(abs(np.linalg.eigvals(J_fd))) < 1),
            "strike_height_residual_m": float(strike_height(xm, p)),
            "strike_time_residual_s": float(strike_height(xm, p) / abs(
                p["l"] * (-math.sin(xm[0]) * xm[2] + math.sin(xm[1]) * xm[3]))),
            "impact": {
                "A_momentum_rates_after": [float(v) for v in A["om"]],
                "B_kkt_rates_after": [float(v) for v in B["om"]],
                "A_minus_B_max_abs": float(np.max(np.abs(np.array(A["om"]) - np.array(B["om"])))),
                "A_momentum_residuals": A["momentum_residual"],
                "frame1_rate_change": float(A["om"][0] - xm[2]),
                "K_minus_J": float(A["K_minus"]), "K_plus_J": float(A["K_plus"]),
                "K_kkt_minus_points_max_abs": float(max(abs(B["K_minus"] - A["K_minus"]),
                                                        abs(B["K_plus"] - A["K_plus"]))),
                "ground_impulse_on_new_tip_N_s": [float(v) for v in B["impulse_ground_on_new_tip"]],
                "old_tip_velocity_after_m_per_s": [float(v) for v in B["old_tip_velocity_plus"]],
                "hub_velocity_after_m_per_s": [float(v) for v in B["hub_velocity_plus"]],
                "relabel_swing_angle_from_geometry_minus_theta1_minus_half_pi":
                    float(geo - (xm[0] - math.pi / 2)),
            },
            "energy": {
                "E_start_J": float(e0), "E_strike_J": float(e1),
                "dissipated_by_damper_J": float(ye[4]),
                "balance_residual_J": float(e0 - e1 - ye[4]),
                "lost_at_impact_J": float(A["K_minus"] - A["K_plus"]),
                "start_energy_vs_points_J": float(e0 - (kinetic(stance_masses(x_star, p)[0])
                                                       - sum(mk * float(gravity(p) @ pos) for _, mk, pos, _, _
                                                             in stance_masses(x_star, p)[0]))),
            },
            "other_tips_clearance": other_tips_clearance(sol, te, p),
        })
    return out


# ---------------------------------------------------------------------------------------------
# Checks and the eps table
# ---------------------------------------------------------------------------------------------


def self_checks(n_states=200, seed=11):
    rng = np.random.default_rng(seed)
    d_closed = d_ne = d_energy = d_kkt = d_frame1 = 0.0
    for _ in range(n_states):
        p = {"m": rng.uniform(0.5, 2), "l": rng.uniform(0.5, 1.5), "r": rng.uniform(0.05, 1.2),
             "eta": rng.uniform(0, 1), "phi": rng.uniform(0, 0.6), "g": 9.81}
        x = np.concatenate([rng.uniform(-1.2, 1.2, 2), rng.uniform(-4, 4, 2)])
        a = flow(x, p)[2:]
        d_closed = max(d_closed, float(np.max(np.abs(a - closed_form_qdd(x, p)))))
        d_ne = max(d_ne, float(np.max(np.abs(a - newton_euler_qdd(x, p)))))
        # energy rate by central differences along the flow vs -eta (w1 - w2)^2
        h = 1e-6
        f = flow(x, p)
        edot = (energy(x + h * f, p) - energy(x - h * f, p)) / (2 * h)
        d_energy = max(d_energy, abs(edot + p["eta"] * (x[2] - x[3]) ** 2))
        # impact at a posture with both tips down (theta2 = -theta1)
        al = rng.uniform(0.05, 0.7)
        xm = np.array([al, -al, rng.uniform(0.2, 4), rng.uniform(-1, 4)])
        A, B = impact_momentum(xm, p), impact_kkt(xm, p)
        d_kkt = max(d_kkt, float(np.max(np.abs(np.array(A["om"]) - np.array(B["om"])))))
        d_frame1 = max(d_frame1, abs(A["om"][0] - xm[2]))
    return {
        "states": n_states, "seed": seed,
        "qdd_lagrangian_vs_closed_form_scipy_baseline_max_abs": d_closed,
        "qdd_lagrangian_vs_newton_euler_max_abs": d_ne,
        "energy_rate_plus_eta_dw2_max_abs_fd": d_energy,
        "impact_momentum_vs_kkt_rates_max_abs": d_kkt,
        "impact_frame1_rate_change_max_abs": d_frame1,
        "symbolic_mass_matrix_is_diag_I_plus_2ml2_I": F["symbolic_mass_matrix_is_diag_I_plus_2ml2_I"],
        "symbolic_energy_rate_is_minus_eta_dw2": F["symbolic_energy_rate_is_minus_eta_dw2"],
    }


def eps_table(alpha=ALPHA_EPS, I_values=(0.0, 0.09, 0.25, 1.0), nus=(0.0, 0.5, 1.0), w1=1.7):
    """eps = K+/K- from the impact map at the posture theta1 = alpha, theta2 = -alpha with the
    pre-impact rates [1, nu] w1 (m = l = 1, I = m r^2, so r = sqrt(I))."""
    rows = []
    for I in I_values:
        p = dict(DEFAULT, r=math.sqrt(I))
        for nu in nus:
            xm = np.array([alpha, -alpha, w1, nu * w1])
            A, B = impact_momentum(xm, p), impact_kkt(xm, p)
            rows.append({"I": I, "nu": nu, "eps": float(A["K_plus"] / A["K_minus"]),
                         "eps_kkt": float(B["K_plus"] / B["K_minus"]), "rank_momentum": A["rank"]})
    c2 = math.cos(2 * alpha) ** 2
    i0 = [r_["eps"] for r_ in rows if r_["I"] == 0.0]
    return {"alpha": alpha, "pre_impact_theta1_dot": w1, "rows": rows,
            "cos2_2alpha": c2, "eps_I0_minus_cos2_2alpha_max_abs": float(max(abs(v - c2) for v in i0)),
            "note": "I = 0: all mass at the hub, frame 1's rate after the impact is undetermined and "
                    "carries no energy (lstsq min-norm)"}


# ---------------------------------------------------------------------------------------------
# Sweeps
# ---------------------------------------------------------------------------------------------


def solve_from(p, start_p, start_x):
    """Newton at p from start_x (a fixed point at start_p); on failure, continue in 2, 4, 8, 16
    equal parameter substeps from start_p."""
    try:
        x, log = newton(start_x, p)
        return x, log, 1, None
    except (StepError, np.linalg.LinAlgError) as err:
        first = str(err)
    for n in (2, 4, 8, 16):
        try:
            x = np.array(start_x)
            for k in range(1, n + 1):
                pk = {key: start_p[key] + (p[key] - start_p[key]) * k / n for key in p}
                x, log = newton(x, pk)
            return x, log, n, first
        except (StepError, np.linalg.LinAlgError) as err:
            last = str(err)
    raise StepError(f"{first}; continuation in 16 substeps: {last}")


def sweep_point(p, start_p, start_x, label):
    try:
        x, log, n, first = solve_from(p, start_p, start_x)
        g_ = gait(x, p, log=log, full=False)
        J_var = variational_jacobian(x, p)
        g_["multipliers_variational"] = eig_list(J_var)
        g_["stable"] = bool(max(abs(np.linalg.eigvals(J_var))) < 1)
        g_["continuation_substeps"] = n
        if first:
            g_["direct_newton_failure"] = first
        g_["started_from"] = label
        return g_, x
    except StepError as err:
        return {"parameters": dict(p, I=p["m"] * p["r"] ** 2), "error": str(err),
                "started_from": label}, None


def sweeps(x_def):
    pts = {}
    base = dict(DEFAULT)
    # Fig. 10: for each eta, start at r = 0.3 from the default cycle (or the eta neighbour), then walk
    # outwards in r from the neighbouring solved point
    fig10 = []
    solved = {}
    for eta in [0.2, 0.1, 0.3]:
        p3 = dict(base, eta=eta)
        start_p, start_x, lab = (base, x_def, "default") if eta == 0.2 else \
            (dict(base, eta=0.2), solved[(0.2, 0.3)], "eta=0.2, r=0.3")
        res, x = sweep_point(p3, start_p, start_x, lab)
        solved[(eta, 0.3)] = x
        pts[(eta, 0.3)] = res
        for seq in ([0.6, 0.9, 1.0], [0.05]):
            prev_r, prev_x = 0.3, x
            for r in seq:
                if prev_x is None:
                    # the neighbour failed: start from the eta = 0.2 point at this r
                    sp_, sx = dict(base, eta=0.2, r=r), solved.get((0.2, r))
                    lab = f"eta=0.2, r={r}"
                else:
                    sp_, sx = dict(base, eta=eta, r=prev_r), prev_x
                    lab = f"eta={eta}, r={prev_r}"
                if sx is None:
                    pts[(eta, r)] = {"parameters": dict(base, eta=eta, r=r), "error": "no start"}
                    continue
                res, xr = sweep_point(dict(base, eta=eta, r=r), sp_, sx, lab)
                solved[(eta, r)] = xr
                pts[(eta, r)] = res
                prev_r, prev_x = r, xr
    for eta in FIG10_ETA:
        for r in FIG10_R:
            fig10.append(pts[(eta, r)])
    # Fig. 11: eta 0.2, r 0.3, phi from the default outwards
    fig11 = []
    for seq in ([0.2, 0.05], [0.5]):
        prev_phi, prev_x = 0.3, x_def
        for phi in seq:
            res, xp = sweep_point(dict(base, phi=phi), dict(base, phi=prev_phi), prev_x,
                                  f"phi={prev_phi}")
            fig11.append(res)
            if xp is not None:
                prev_phi, prev_x = phi, xp
    fig11.sort(key=lambda d: d["parameters"]["phi"])
    return fig10, fig11


def main():
    global F
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  "crossed_frames.json"))
    args = ap.parse_args()
    t0 = time.time()
    F = derive()
    t_derive = time.time() - t0
    checks = self_checks()
    p = dict(DEFAULT)
    x_def, log = newton(GUESS, p)
    default = gait(x_def, p, log=log)
    fig10, fig11 = sweeps(x_def)
    report = {
        "model": "rigid crossed-frames walker (F. Asano), models/crossed_frames.toml",
        "conventions": {
            "frame": "x along the slope downhill, z normal to the slope up; gravity (g sin phi, -g cos phi)",
            "state": "[theta1, theta2, theta1', theta2'] just after heel strike (relabelled); theta1 the "
                     "stance spoke (tip -> hub), theta2 the swing frame's swing spoke, from the slope "
                     "normal, positive forward [rad, rad/s]",
            "mass_model": "each frame four point masses m/4 at radius r on its spokes: centre of mass at "
                          "the hub, I = m r^2 about it",
            "strike": "frame 2's tip0 height l cos(theta1) - l cos(theta2) falling through 0, tip ahead",
            "relabel": "theta1+ = theta2-, theta2+ = theta1- - pi/2 (frame 1's tip3), rates: new stance "
                       "= frame 2's rate after, new swing = frame 1's rate after",
            "normal_force": "z component of the ground's force on the walker at the stance tip, "
                            "sum m_k (a_k - g)",
            "step_length": "x of the new contact point (the old one is at the origin)",
            "multipliers": f"eigenvalues of the 4x4 Jacobian of the post-impact map, central differences "
                           f"h = {H_MULT} (multipliers_fd); multipliers_variational from the variational "
                           f"equations",
        },
        "parameters_default": dict(DEFAULT, I=DEFAULT["m"] * DEFAULT["r"] ** 2),
        "integrator": {"method": "scipy solve_ivp DOP853", "rtol": RTOL, "atol": ATOL,
                       "event": "SciPy's own location (brentq on the dense output)",
                       "scipy": scipy.__version__, "sympy": sp.__version__, "numpy": np.__version__,
                       "python": sys.version.split()[0]},
        "derivation": F["text"],
        "self_checks": checks,
        "guess": GUESS,
        "default": default,
        "fig10": fig10,
        "fig11": fig11,
        "eps": eps_table(),
    }
    print(f"crossed_frames.py: {time.time() - t0:.1f} s (sympy {t_derive:.1f} s)", file=sys.stderr)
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
