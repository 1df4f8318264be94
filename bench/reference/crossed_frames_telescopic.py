#!/usr/bin/env python3
"""Independent reference numbers for two crossed frames with telescopic spokes on a free hub.

Written apart from the project's derivation and simulator, from the physics only, so that the Rust
tool has numbers to compare against that did not come out of the same code. Not used by the build.

Model. Slope frame: x down the slope, z normal to it (up); gravity potential of a mass m at (x, z)
is m g (z cos phi - x sin phi). Two identical rigid frames share a hub; each has its mass m at the
hub and I = m r^2 about it. q = (x, z, theta1, theta2) plus the anchor a2 (x of the rear tip on the
ground; a parameter of a step, kept in the state with rate 0). Axes of a body angle theta:
e = (sin th, cos th), f = (cos th, -sin th). Spokes (tips at rest length l): frame 1 front at
hub - l e(th1) (loaded), others at hub - l f(th1), hub + l e(th1), hub + l f(th1); frame 2 rear at
hub - l f(th2), swing at hub - l e(th2), others at hub + l e(th2), hub + l f(th2).
Each spoke is telescopic: a massless tip slides on it against a spring k, rest length l.

Equations (derived here with SymPy from L = K - V, Rayleigh R):
    K = m (x'^2 + z'^2) + I (th1'^2 + th2'^2) / 2          (2m at the hub)
    V = 2 m g (z cos phi - x sin phi) + sum_loaded k (s_i - l)^2 / 2
    R = eta (th1' - th2')^2 / 2                              (hip damper)
A loaded spoke with unit u (hub -> tip) and tip A on the ground: spring length s = (A - c) . u,
no-slip constraint C = (c - A) x u = (c_x - A_x) u_z - (c_z - A_z) u_x = 0 (hub on the spoke's line):
    front: u1 = -e(th1), A1 = (0, 0):  s1 = x sin th1 + z cos th1,  C1 = -x cos th1 + z sin th1
    rear:  u2 = -f(th2), A2 = (a2, 0): s2 = (x-a2) cos th2 - z sin th2, C2 = (x-a2) sin th2 + z cos th2
    grad C1 = (-cos th1, sin th1, s1, 0), grad C2 = (sin th2, cos th2, 0, s2): the constraint force
    is across the spoke on the hub plus its moment s mu on the frame (a force at the tip); the
    spring force k (l - s) acts along the spoke (ds/dth = -C = 0 on the constraint: no moment).
Phase dynamics (index 1): [M -J^T; J 0] [q''; mu] = [Q; -J' q'],  Q = dL/dq - dR/dq',
J = dC/dq of the loaded constraints, J' q' = q'^T Hess(C) q'. No stabilization: the drift of C and
C' is reported. M = diag(2m, 2m, I, I) is constant, so there are no velocity-product terms.
Ground force at a loaded tip (= the leg's force on the hub, the tip and spoke being massless apart
from the frame whose mass is at the hub): F = k (l - s) (-u) + mu (dC/dx, dC/dz); normal force
F_z, friction ratio |F_x / F_z|.

Step (start single): single (front loaded) until touchdown of the swing tip (z - l cos th2 falling
through 0) -> plastic impact -> relabel -> double (both loaded) until rear lift-off (s2 - l rising
through 0), the Poincare section, start of the next single. Start double: double -> rear lift-off
-> single -> touchdown -> double -> rear lift-off. Front lift-off (s1 - l rising through 0) in
either phase, or an unloaded tip falling through z = 0 (frame 1: -f, +e, +f; frame 2: +e, +f; in
single also frame 2's -f; in double also frame 2's -e, which the brief does not list), ends the step
with that outcome.
Impact (tip A3 = hub - l e(th2) on the ground, u3 = -e(th2)): C3 = (c - A3) x u3 with A3 frozen,
J3 = grad C3 = (-cos th2, sin th2, 0, l) at the impact. [M -J^T; J 0][q'+; Lam] = [M q'-; 0] with
J = [J1; J3]: M (q'+ - q'-) = J^T Lam, J q'+ = 0; nothing along the new spoke. The impulse on the
hub from contact i is Lam_i (dC_i/dx, dC_i/dz). Relabel: x+ = l sin th2, th1+ = th2,
th2+ = th1 - pi/2, a2+ = -A3x (A3x = x - l sin th2); rates of th1 and th2 swapped.

Section (just after rear lift-off): in single the state is 6-D on C1 = C1' = 0: chart
(s1, th1, th2, s1', th1', th2') with x = s1 sin th1, z = s1 cos th1. At lift-off the rear tip is at
rest length on the ground, so z + l sin th2 = 0: th2 = -asin(s1 cos th1 / l). The Newton chart is
the 5-D p = (s1, th1, s1', th1', th2'); a2 is irrelevant in single. Jacobian of the map by central
differences; multipliers its eigenvalues.

Energy E = K + V (gravity in the frame of the step's start across relabels); the dissipated work
D = int eta (th1' - th2')^2 dt rides along as an extra state, so E + D is conserved within phases
for any eta (and E itself at eta = 0); the impact changes K by K+ - K-.

Run:  python3 crossed_frames_telescopic.py step --state x,z,th1,th2,a2,xd,zd,t1d,t2d --start single
      python3 crossed_frames_telescopic.py cycle --guess x,z,th1,th2,a2,xd,zd,t1d,t2d
      python3 crossed_frames_telescopic.py scan         (item 3: default start over k and phi)
      options: --set k=5000,phi=0.1,eta=0.2  --json  --steps N (step: chain N steps)
The given state is projected onto the phase's constraints (M-weighted least change) first.
"""

import argparse
import json
import math
import sys

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

DEFAULTS = dict(m=1.0, l=1.0, r=0.3, eta=0.2, phi=0.2, g=9.81, k=10000.0)
RTOL = ATOL = 1e-12
T_MAX = 5.0
N_SAMPLE = 2001  # dense-output samples per phase for the force / compression extrema
DEFAULT_START = [-0.35531, 0.93290, -0.363914, -1.20511, 0.0, 1.75346, 0.66785, 1.879516, 2.495650]


class StepFailure(Exception):
    pass


# ------------------------------------------------------------------------------------------------
# Derivation (SymPy)
# ------------------------------------------------------------------------------------------------
def derive():
    x, z, t1, t2, a2, A3x, A3z = sp.symbols("x z theta1 theta2 a2 A3x A3z", real=True)
    qd = sp.symbols("xd zd t1d t2d", real=True)
    m, l, r, eta, phi, g, k = sp.symbols("m l r eta phi g k", positive=True)
    q = [x, z, t1, t2]
    e = lambda th: sp.Matrix([sp.sin(th), sp.cos(th)])
    f = lambda th: sp.Matrix([sp.cos(th), -sp.sin(th)])
    c = sp.Matrix([x, z])
    cross = lambda a, b: a[0] * b[1] - a[1] * b[0]
    legs = {}
    for name, u, A in (("front", -e(t1), sp.Matrix([0, 0])), ("rear", -f(t2), sp.Matrix([a2, 0])),
                       ("new", -e(t2), sp.Matrix([A3x, A3z]))):
        legs[name] = (sp.simplify((A - c).dot(u)), sp.simplify(cross(c - A, u)), u)
    I = m * r ** 2
    K = m * (qd[0] ** 2 + qd[1] ** 2) + I * (qd[2] ** 2 + qd[3] ** 2) / 2
    Vg = 2 * m * g * (z * sp.cos(phi) - x * sp.sin(phi))
    R = eta * (qd[2] - qd[3]) ** 2 / 2
    M = sp.hessian(K, qd)
    args = (x, z, t1, t2, a2) + tuple(qd) + (m, l, r, eta, phi, g, k)
    out = {"M": sp.lambdify((m, r), M, "numpy")}
    for phase, loaded in (("single", ["front"]), ("double", ["front", "rear"])):
        V = Vg + sum(k * (legs[n][0] - l) ** 2 / 2 for n in loaded)
        Lag = K - V
        # Euler-Lagrange: d/dt dL/dq' - dL/dq = -dR/dq' + J^T mu; K has no q, so d/dt dL/dq' = M q''
        Q = sp.Matrix([sp.diff(Lag, qi) - sp.diff(R, qdi) for qi, qdi in zip(q, qd)])
        J = sp.Matrix([[sp.diff(legs[n][1], qi) for qi in q] for n in loaded])
        Jdq = sp.Matrix([sum(sp.diff(legs[n][1], qi, qj) * qd[i] * qd[j]
                             for i, qi in enumerate(q) for j, qj in enumerate(q)) for n in loaded])
        C = sp.Matrix([legs[n][1] for n in loaded])
        E = K + V
        out[phase] = {n: sp.lambdify(args, ex, "numpy") for n, ex in
                      (("Q", Q), ("J", J), ("Jdq", Jdq), ("C", C), ("E", E), ("K", K))}
    out["s"] = sp.lambdify(args, sp.Matrix([legs["front"][0], legs["rear"][0]]), "numpy")
    # touchdown impact row: C3 with the tip A3 frozen, gradient w.r.t. q
    J3 = sp.Matrix([[sp.diff(legs["new"][1], qi) for qi in q]])
    out["J3"] = sp.lambdify((x, z, t1, t2, A3x, A3z), J3, "numpy")
    return out


EQ = derive()


class Model:
    def __init__(self, **p):
        self.p = dict(DEFAULTS, **p)
        P = self.p
        self.M = np.array(EQ["M"](P["m"], P["r"]), dtype=float)
        self.pv = (P["m"], P["l"], P["r"], P["eta"], P["phi"], P["g"], P["k"])

    def _a(self, y):
        return tuple(y[:9]) + self.pv

    def ev(self, phase, what, y):
        return np.array(EQ[phase][what](*self._a(y)), dtype=float).ravel()

    def J(self, phase, y):
        nc = 1 if phase == "single" else 2
        return np.array(EQ[phase]["J"](*self._a(y)), dtype=float).reshape(nc, 4)

    def accel(self, phase, y):
        """q'' and the multipliers mu from the index-1 KKT system."""
        J = self.J(phase, y)
        nc = J.shape[0]
        A = np.zeros((4 + nc, 4 + nc))
        A[:4, :4], A[:4, 4:], A[4:, :4] = self.M, -J.T, J
        b = np.concatenate([self.ev(phase, "Q", y), -self.ev(phase, "Jdq", y)])
        sol = np.linalg.solve(A, b)
        return sol[:4], sol[4:]

    def rhs(self, phase):
        eta = self.p["eta"]

        def f(t, y):
            qdd, _ = self.accel(phase, y)
            return np.concatenate([y[5:9], [0.0], qdd, [eta * (y[7] - y[8]) ** 2]])
        return f

    def springs(self, y):
        return np.array(EQ["s"](*self._a(y)), dtype=float).ravel()

    def energy(self, phase, y, X0=0.0):
        """E in the frame of the step's start: the local origin sits at X0 there."""
        P = self.p
        return float(self.ev(phase, "E", y)[0]) - 2 * P["m"] * P["g"] * math.sin(P["phi"]) * X0

    def leg_forces(self, phase, y):
        """Ground force on each loaded tip: k (l - s)(-u) + mu (dC/dx, dC/dz)."""
        _, mu = self.accel(phase, y)
        J = self.J(phase, y)
        s = self.springs(y)
        k, l = self.p["k"], self.p["l"]
        th1, th2 = y[2], y[3]
        mu_u = [np.array([math.sin(th1), math.cos(th1)]), np.array([math.cos(th2), -math.sin(th2)])]
        return [k * (l - s[i]) * mu_u[i] + mu[i] * J[i, :2] for i in range(J.shape[0])]

    def project(self, phase, y):
        """Least M-weighted change of q then q' onto C = 0, J q' = 0 (a2 held)."""
        y = np.array(y, dtype=float)
        Mi = np.linalg.inv(self.M)
        for _ in range(50):
            C = self.ev(phase, "C", y)
            if np.max(np.abs(C)) < 1e-15:
                break
            J = self.J(phase, y)
            y[:4] -= Mi @ J.T @ np.linalg.solve(J @ Mi @ J.T, C)
        J = self.J(phase, y)
        v = y[5:9]
        y[5:9] = v - Mi @ J.T @ np.linalg.solve(J @ Mi @ J.T, J @ v)
        return y


# ------------------------------------------------------------------------------------------------
# Events and phases
# ------------------------------------------------------------------------------------------------
def tip_heights(l, phase):
    """Unloaded tips at rest length that must stay above the ground (height functions of y)."""
    h = {"f1_tip1(-f)": lambda y: y[1] + l * math.sin(y[2]),
         "f1_tip2(+e)": lambda y: y[1] + l * math.cos(y[2]),
         "f1_tip3(+f)": lambda y: y[1] - l * math.sin(y[2]),
         "f2_tip2(+e)": lambda y: y[1] + l * math.cos(y[3]),
         "f2_tip3(+f)": lambda y: y[1] - l * math.sin(y[3])}
    if phase == "single":
        h["f2_tip1(-f)"] = lambda y: y[1] + l * math.sin(y[3])
    else:
        h["f2_swing(-e)"] = lambda y: y[1] - l * math.cos(y[3])
    return h


def make_events(model, phase):
    l = model.p["l"]
    evs = []

    def ev(name, fun, direction):
        g = lambda t, y: fun(y)
        g.terminal, g.direction, g.name = True, direction, name
        evs.append(g)
    if phase == "single":
        ev("touchdown", lambda y: y[1] - l * math.cos(y[3]), -1)
    else:
        ev("rear_lift_off", lambda y: model.springs(y)[1] - l, +1)
    ev("front_lift_off", lambda y: model.springs(y)[0] - l, +1)
    for name, h in tip_heights(l, phase).items():
        ev("contact_violation:" + name, h, -1)
    return evs


def run_phase(model, phase, y0, X0, stats=True):
    evs = make_events(model, phase)
    sol = solve_ivp(model.rhs(phase), (0.0, T_MAX), y0, method="DOP853", rtol=RTOL, atol=ATOL,
                    events=evs, dense_output=True)
    name, te, ye = "no_event", sol.t[-1], sol.y[:, -1]
    if sol.status == 1:
        hits = [(sol.t_events[i][0], i) for i in range(len(evs)) if len(sol.t_events[i])]
        te, i = min(hits)
        name, ye = evs[i].name, sol.y_events[i][0]
    return {"phase": phase, "sol": sol, "event": name, "t": float(te), "y": np.array(ye), "X0": X0,
            "stats": phase_stats(model, phase, sol, float(te), X0) if stats else {}}


def phase_stats(model, phase, sol, te, X0):
    """Energy/drift at the mesh points; compressions, normal forces, friction on the dense output."""
    ym = sol.y[:, sol.t <= te]
    E = [model.energy(phase, y, X0) + y[9] for y in ym.T]
    C = [np.max(np.abs(model.ev(phase, "C", y))) for y in ym.T]
    Cd = [np.max(np.abs(model.J(phase, y) @ y[5:9])) for y in ym.T]
    nl = 1 if phase == "single" else 2
    legs = ["front", "rear"][:nl]
    ts = np.unique(np.concatenate([np.linspace(0.0, te, N_SAMPLE), sol.t[sol.t <= te]]))
    comp = lambda t, i: model.p["l"] - model.springs(sol.sol(t))[i]
    fz = lambda t, i: model.leg_forces(phase, sol.sol(t))[i][1]
    out = {"duration_s": te, "energy_plus_dissipated_drift_J": float(max(E) - min(E)),
           "max_abs_C_m": float(max(C)), "max_abs_Cdot_m_per_s": float(max(Cd))}
    for i, leg in enumerate(legs):
        F = np.array([model.leg_forces(phase, sol.sol(t))[i] for t in ts])
        cp = np.array([comp(t, i) for t in ts])
        out[leg] = {"max_compression_m": refine(lambda t: -comp(t, i), ts, -cp, te, sign=-1),
                    "min_normal_force_N": refine(lambda t: fz(t, i), ts, F[:, 1], te),
                    "max_friction_ratio": float(np.max(np.abs(F[:, 0] / F[:, 1])))}
    return out


def refine(fun, ts, vals, te, sign=1):
    """Minimum of fun over [0, te] from samples, refined by a bounded scalar search."""
    j = int(np.argmin(vals))
    lo, hi = ts[max(j - 1, 0)], ts[min(j + 1, len(ts) - 1)]
    best_t, best = ts[j], vals[j]
    if 0 < j < len(ts) - 1:
        res = minimize_scalar(fun, bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
        if res.fun < best:
            best_t, best = res.x, res.fun
    return {"value": float(sign * best), "t_s": float(best_t)}


def impact(model, y):
    """Plastic touchdown of frame 2's swing spoke; returns the pre-relabel post state and data."""
    l = model.p["l"]
    x, z, th1, th2 = y[:4]
    A3 = (x - l * math.sin(th2), z - l * math.cos(th2))
    J = np.vstack([model.J("single", y), np.array(EQ["J3"](x, z, th1, th2, *A3), float).reshape(1, 4)])
    A = np.zeros((6, 6))
    A[:4, :4], A[:4, 4:], A[4:, :4] = model.M, -J.T, J
    sol = np.linalg.solve(A, np.concatenate([model.M @ y[5:9], [0.0, 0.0]]))
    yp = y.copy()
    yp[5:9] = sol[:4]
    lam = sol[4:]
    Km, Kp = (float(model.ev("single", "K", w)[0]) for w in (y, yp))
    return yp, {"Lambda_front_Ns": float(lam[0]), "Lambda_new_Ns": float(lam[1]),
                "impulse_on_hub_from_front_xz_Ns": (lam[0] * J[0, :2]).tolist(),
                "impulse_on_hub_from_new_tip_xz_Ns": (lam[1] * J[1, :2]).tolist(),
                "K_minus_J": Km, "K_plus_J": Kp, "K_plus_over_K_minus": Kp / Km,
                "new_tip_A3": list(A3), "alpha_rad": float((th1 - th2) / 2),
                "new_spring_rate_after_m_per_s": float(-(yp[5] * -math.sin(th2) + yp[6] * -math.cos(th2)))}


def relabel(model, y):
    l = model.p["l"]
    x, z, th1, th2, a2, xd, zd, t1d, t2d, D = y
    A3x = x - l * math.sin(th2)
    return np.array([x - A3x, z, th2, th1 - math.pi / 2, -A3x, xd, zd, t2d, t1d, D]), A3x


def step(model, y0, start="single", stats=True):
    """One step (see the docstring); returns a dict with the phases, events and impact."""
    y = model.project(start, np.asarray(y0, dtype=float)[:9])
    proj = float(np.max(np.abs(y - np.asarray(y0, float)[:9])))
    y = np.concatenate([y, [0.0]])
    E0 = model.energy(start, y)
    X0, t, phases, events, imp = 0.0, 0.0, [], [], None
    seq = ["single", "double"] if start == "single" else ["double", "single", "double"]
    outcome = "step_complete"
    for phase in seq:
        ph = run_phase(model, phase, y, X0, stats)
        phases.append(ph)
        t += ph["t"]
        events.append({"event": ph["event"], "phase": phase, "t_in_phase_s": ph["t"], "t_step_s": t,
                       "state": ph["y"][:9].tolist()})
        if ph["event"] not in ("touchdown", "rear_lift_off"):
            outcome = ph["event"]
            break
        y = ph["y"]
        if ph["event"] == "touchdown":
            yp, imp = impact(model, y)
            imp["E_loss_J"] = imp["K_minus_J"] - imp["K_plus_J"]
            y, A3x = relabel(model, yp)
            imp["pre_impact_state"] = ph["y"][:9].tolist()
            imp["post_impact_state_before_relabel"] = yp[:9].tolist()
            imp["post_impact_state_relabelled"] = y[:9].tolist()
            X0 += A3x
    yend = phases[-1]["y"]
    Eend = model.energy(phases[-1]["phase"], yend, X0)
    loss = imp["E_loss_J"] if imp else 0.0  # an impact is always followed by a phase
    return {"outcome": outcome, "start_phase": start, "projection_change_max_abs": proj,
            "events": events, "phases": phases, "impact": imp, "end_state": yend[:9].tolist(),
            "step_time_s": t,
            "energy": {"E_start_J": E0, "E_end_J": Eend, "dissipated_damper_J": float(yend[9]),
                       "impact_loss_J": loss,
                       "balance_residual_J": Eend + float(yend[9]) + loss - E0}}


# ------------------------------------------------------------------------------------------------
# Section chart and Newton
# ------------------------------------------------------------------------------------------------
def chart_from_state(y):
    """p = (s1, th1, s1', th1', th2') of a single-support state (th2 implied by the section)."""
    x, z, th1, th2, _, xd, zd, t1d, t2d = y[:9]
    s1 = x * math.sin(th1) + z * math.cos(th1)
    s1d = xd * math.sin(th1) + zd * math.cos(th1) + t1d * (x * math.cos(th1) - z * math.sin(th1))
    return np.array([s1, th1, s1d, t1d, t2d])


def state_from_chart(p, l):
    s1, th1, s1d, t1d, t2d = p
    x, z = s1 * math.sin(th1), s1 * math.cos(th1)
    if abs(z) >= l:
        raise StepFailure(f"off the section: hub height {z} >= l (rear tip cannot reach the ground)")
    th2 = -math.asin(z / l)  # rear tip at rest length on the ground: z + l sin th2 = 0
    xd = s1d * math.sin(th1) + s1 * math.cos(th1) * t1d
    zd = s1d * math.cos(th1) - s1 * math.sin(th1) * t1d
    return np.array([x, z, th1, th2, x - l * math.cos(th2), xd, zd, t1d, t2d])


def poincare(model, p, stats=False):
    st = step(model, state_from_chart(p, model.p["l"]), "single", stats)
    if st["outcome"] != "step_complete":
        ev = st["events"][-1]
        raise StepFailure(f"{st['outcome']} in {ev['phase']} at {ev['t_in_phase_s']:.6g} s "
                          f"into it ({ev['t_step_s']:.6g} s into the step)")
    return chart_from_state(np.array(st["end_state"])), st


def fd_jacobian(model, p, h):
    cols = []
    for i in range(len(p)):
        d = np.zeros(len(p))
        d[i] = h
        cols.append((poincare(model, p + d)[0] - poincare(model, p - d)[0]) / (2 * h))
    return np.array(cols).T


def newton(model, p0, tol=1e-11, maxit=30, h=1e-6):
    p, log = np.array(p0, float), []
    try:
        r = poincare(model, p)[0] - p
        for it in range(maxit):
            log.append(float(np.max(np.abs(r))))
            if log[-1] < tol:
                break
            A = fd_jacobian(model, p, h) - np.eye(len(p))
            dp = -np.linalg.solve(A, r)
            lam = 1.0
            while True:  # backtracking on a failed step or a growing residual
                try:
                    rn = poincare(model, p + lam * dp)[0] - (p + lam * dp)
                    if np.max(np.abs(rn)) < log[-1] or lam < 1e-3:
                        break
                except StepFailure:
                    if lam < 1e-3:
                        raise
                lam /= 2
            p, r = p + lam * dp, rn
    except (StepFailure, np.linalg.LinAlgError) as err:
        return None, log, f"{err} (at Newton iterate {len(log)}, p = {p.tolist()})"
    if log[-1] >= tol:
        return None, log, f"no convergence in {maxit} iterations (residual {log[-1]:.3g})"
    return p, log, None


def cycle(model, guess):
    y = model.project("single", np.asarray(guess, float))
    p0 = chart_from_state(y)
    p, log, why = newton(model, p0)
    out = {"chart": "p = (s1, theta1, s1', theta1', theta2') just after rear lift-off; theta2 = "
                    "-asin(s1 cos theta1 / l) on the section, a2 = x - l cos theta2",
           "guess_chart": p0.tolist(), "newton_residual_log": log}
    if p is None:
        out.update(exists=False, reason=why)
        return out
    st = poincare(model, p, stats=True)[1]
    Jm = fd_jacobian(model, p, 1e-6)
    Jm2 = fd_jacobian(model, p, 1e-5)
    ev = np.linalg.eigvals(Jm)
    out.update(exists=True, fixed_point_chart=p.tolist(),
               fixed_point_state=state_from_chart(p, model.p["l"]).tolist(),
               step_period_s=st["step_time_s"],
               single_duration_s=st["phases"][0]["t"], double_duration_s=st["phases"][1]["t"],
               multipliers=[{"re": float(v.real), "im": float(v.imag), "abs": float(abs(v))}
                            for v in sorted(ev, key=lambda v: -abs(v))],
               stable=bool(max(abs(ev)) < 1), jacobian=Jm.tolist(),
               jacobian_h1e6_minus_h1e5_max_abs=float(np.max(np.abs(Jm - Jm2))),
               step=report(st))
    return out


def report(st):
    """JSON-able summary of a step."""
    out = {k: v for k, v in st.items() if k != "phases"}
    out["phases"] = [{"phase": ph["phase"], "ended_by": ph["event"], **ph["stats"]}
                     for ph in st["phases"]]
    out["phase_durations_s"] = [ph["t"] for ph in st["phases"]]
    return out


def scan(base_set, start):
    """Item 3: the default start over k and phi; a few chained steps, then Newton from it."""
    rows = []
    for kk, ph in [(1e4, 0.2), (2e4, 0.2), (5e3, 0.2), (1e3, 0.2), (1e4, 0.05), (1e4, 0.1), (1e4, 0.3),
                   (2e4, 0.05), (2e4, 0.3), (1e3, 0.05), (1e3, 0.3), (5e3, 0.1), (5e3, 0.3)]:
        model = Model(**dict(base_set, k=kk, phi=ph))
        y, chain = np.array(start, float), []
        for n in range(6):
            st = step(model, y, "single")
            ev = st["events"][-1]
            chain.append(f"{st['outcome']} ({ev['phase']} {ev['t_in_phase_s']:.4g} s)")
            if st["outcome"] != "step_complete":
                break
            y = np.array(st["end_state"])
        c = cycle(model, start)
        rows.append({"k": kk, "phi": ph, "chained_steps": chain, "cycle_exists": c["exists"],
                     "cycle": c if c["exists"] else c["reason"]})
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("cmd", choices=["step", "cycle", "scan"])
    ap.add_argument("--state", default=",".join(map(str, DEFAULT_START)))
    ap.add_argument("--guess", default=",".join(map(str, DEFAULT_START)))
    ap.add_argument("--start", choices=["single", "double"], default="single")
    ap.add_argument("--set", default="", help="comma-separated name=value (m, l, r, eta, phi, g, k)")
    ap.add_argument("--steps", type=int, default=1, help="step: chain this many steps")
    ap.add_argument("--json", action="store_true", help="print JSON (the default output too)")
    a = ap.parse_args()
    sets = {kv.split("=")[0]: float(kv.split("=")[1]) for kv in a.set.split(",") if kv}
    model = Model(**sets)
    out = {"model": "crossed frames, telescopic spokes, free hub", "parameters": model.p,
           "integrator": {"method": "solve_ivp DOP853", "rtol": RTOL, "atol": ATOL}}
    if a.cmd == "step":
        y, start, steps = [float(v) for v in a.state.split(",")], a.start, []
        for n in range(a.steps):
            st = step(model, y, start)
            steps.append(report(st))
            if st["outcome"] != "step_complete":
                break
            y, start = st["end_state"], "single"
        out["steps"] = steps
    elif a.cmd == "cycle":
        out["cycle"] = cycle(model, [float(v) for v in a.guess.split(",")])
    else:
        out["scan"] = scan(sets, [float(v) for v in a.state.split(",")])
    print(json.dumps(out, indent=1, default=float))


if __name__ == "__main__":
    main()
