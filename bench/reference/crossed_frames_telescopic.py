#!/usr/bin/env python3
"""Independent reference numbers for two crossed frames with telescopic spokes on a free hub.

Written apart from the project's derivation and simulator, from the physics only, so that the Rust
tool has numbers to compare against that did not come out of the same code. Not used by the build.

Model. Slope frame: x down the slope, z normal to it (up); gravity potential of a mass m at (x, z):
m g (z cos phi - x sin phi). Two identical rigid frames share a hub; each has its mass m at the hub
and I = m r^2 about it. q = (x, z, th1, th2) and the anchor a2 (x of the rear tip on the ground, a
parameter of a step kept in the state with rate 0). Axes of a body angle th: e = (sin th, cos th),
f = (cos th, -sin th). Tips at rest length l: frame 1 front hub - l e(th1) (loaded), others
hub - l f(th1), hub + l e(th1), hub + l f(th1); frame 2 rear hub - l f(th2), swing hub - l e(th2),
others hub + l e(th2), hub + l f(th2). A spoke is telescopic: its massless tip slides on it against
a linear spring k of rest length l and, while loaded, a linear damper c along it (c = 0 by default).

Equations (SymPy, from L = K - V and the Rayleigh function R):
    K = m (x'^2 + z'^2) + I (th1'^2 + th2'^2) / 2          (both masses, 2m, at the hub)
    V = 2 m g (z cos phi - x sin phi) + sum_loaded k (s_i - l)^2 / 2,
    R = eta (th1' - th2')^2 / 2 + sum_loaded c s_i'^2 / 2,   s_i' = grad s_i . q'
A loaded spoke (unit u hub -> tip, tip A on the ground): spring length s = (A - c) . u, no-slip
constraint C = (c - A) x u = (c_x - A_x) u_z - (c_z - A_z) u_x = 0 (hub on the spoke's line):
    front u1 = -e(th1), A1 = (0, 0):  s1 = x sin th1 + z cos th1,        C1 = -x cos th1 + z sin th1
    rear  u2 = -f(th2), A2 = (a2, 0): s2 = (x - a2) cos th2 - z sin th2, C2 = (x - a2) sin th2 + z cos th2
grad C1 = (-cos th1, sin th1, s1, 0), grad C2 = (sin th2, cos th2, 0, s2): a force across the spoke
on the hub and its moment s mu on the frame, i.e. a force at the tip; the spring acts along the
spoke (ds/dth = -C = 0 on the constraint). Each phase, index 1:
    [M -J^T; J 0] [q''; mu] = [Q; -q'^T Hess(C) q'],  Q = dL/dq - dR/dq',  J = dC/dq (loaded rows),
M = diag(2m, 2m, I, I) constant (no velocity-product terms). No stabilization; the drift of C and
J q' at the integrator's mesh points is reported. Ground force at a loaded tip (the tip is massless,
so it equals the leg's force on the hub): F = (k (l - s) - c s') (-u) + mu (dC/dx, dC/dz); normal force F_z,
friction ratio |F_x / F_z|.
Cross-checks (`step` runs them): single support again in polar coordinates (s1, th1, th2), hub at
s1 e(th1), equations by hand:
    2m (s1'' - s1 th1'^2) = -2 m g cos(th1 + phi) - k (s1 - l) - c s1',  I th2'' = eta (th1' - th2'),
    (2 m s1^2 + I) th1'' + 4 m s1 s1' th1' = 2 m g s1 sin(th1 + phi) - eta (th1' - th2');
double support again in (th1, th2) alone (SymPy, a second Lagrangian), the hub at the crossing of
the two spoke lines: s1 = a2 sin th2 / cos(th1 - th2), s2 = -a2 cos th1 / cos(th1 - th2), c = s1 e(th1).

Step (start single): single (front loaded) until touchdown (swing tip height z - l cos th2 falling
through 0) -> plastic impact -> relabel -> double until rear lift-off (s2 - l rising through 0)
= the Poincare section, the start of the next single. Start double: double -> rear lift-off ->
single -> touchdown -> double -> rear lift-off. Front lift-off (s1 - l rising through 0) in either
phase, or an unloaded tip falling through z = 0 (frame 1: -f, +e, +f; frame 2: +e, +f; in single
also frame 2's -f; in double also frame 2's swing -e, which the brief does not list) ends the step.
Impact (tip A3 = hub - l e(th2), u3 = -e(th2)): C3 = (c - A3) x u3, A3 frozen, J3 = grad C3 =
(-cos th2, sin th2, 0, l) at the impact; [M -J^T; J 0][q'+; Lam] = [M q'-; 0], J = [J1; J3], i.e.
M (q'+ - q'-) = J^T Lam, J q'+ = 0; nothing along the new spoke. Impulse on the hub (= on the tip,
from the ground) of contact i: Lam_i (dC_i/dx, dC_i/dz). Relabel: x+ = l sin th2, th1+ = th2,
th2+ = th1 - pi/2, a2+ = -A3x (A3x = x - l sin th2); th1', th2' swapped.

Section chart. In single the state lies on C1 = C1' = 0: (s1, th1, th2, s1', th1', th2') with
x = s1 sin th1, z = s1 cos th1. Just after the rear lift-off the rear tip is at rest length on the
ground, z + l sin th2 = 0, so th2 = -asin(s1 cos th1 / l): Newton works in the 5-D chart
p = (s1, th1, s1', th1', th2') (a2 is irrelevant in single). Jacobian by central differences.
Energy E = K + V (gravity in the step's starting frame across the relabel); the damper's work
D = int eta (th1' - th2')^2 + c sum_loaded s_i'^2 dt (= 2 R) is integrated as an extra state, so
E + D is constant in a phase.

Findings (defaults; the brief's rounded start, projected by 6.7e-5): single 0.36470327194 s,
touchdown, double 0.00768873765 s (sensitive to the start: d t_double / d z0 = -1.7), rear lift-off;
the next single ends by a front lift-off 0.0382084 s into it. No period-1 cycle of
this sequence was found for k in [1000, 20000], phi in [0.05, 0.3] (eta = 0.2, r = 0.3): the new
spoke lands moving 1.2-1.6 m/s along itself, which the across-only impact keeps (K+/K- ~ 0.999);
its spring gives it back and the front spoke is at rest length again about half a spring period
(pi sqrt(2m/k)) into the next single (`scan --samples N` for the search).
With critically damped spokes (c = 2 sqrt(2 m k)) period-1 gaits exist; from the Rust tool's
fixed points as guesses (`cycle --guess ... --set phi=0.25,k=1000,c=89.44271909999159`, and phi
0.2, k 10000, c 282.842712474619; outputs in crossed_frames_telescopic_cycle_phi*.json) Newton
converges in one iteration to the same gaits: T 0.4939480827 s and 0.4358575366 s, largest
multipliers -1.5604850 and -1.7459432 (both unstable).

Run:  python3 crossed_frames_telescopic.py step --state x,z,th1,th2,a2,xd,zd,t1d,t2d --start single
      python3 crossed_frames_telescopic.py cycle --guess x,z,th1,th2,a2,xd,zd,t1d,t2d
      python3 crossed_frames_telescopic.py scan [--samples N]   (default start over k and phi)
Options: --set k=5000,phi=0.1,eta=0.2,c=0; --steps N (step: chain N steps); --method DOP853|Radau;
--json (JSON is the only output). The given state is first projected onto the phase's constraints
(least M-weighted change of q, then of q').
"""

import argparse
import json
import math

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

DEFAULTS = dict(m=1.0, l=1.0, r=0.3, eta=0.2, phi=0.2, g=9.81, k=10000.0, c=0.0)
RTOL = ATOL = 1e-12
METHOD = "DOP853"
T_MAX = 5.0
N_SAMPLE = 2001  # dense-output samples per phase for the force / compression extrema
DEFAULT_START = [-0.35531, 0.93290, -0.363914, -1.20511, 0.0, 1.75346, 0.66785, 1.879516, 2.495650]
PSYM = sp.symbols("m l r eta phi g k c", nonnegative=True)


class StepFailure(Exception):
    pass


def derive():
    x, z, t1, t2, a2, A3x, A3z = sp.symbols("x z theta1 theta2 a2 A3x A3z", real=True)
    qd = sp.symbols("xd zd t1d t2d", real=True)
    m, l, r, eta, phi, g, k, cd = PSYM
    q = [x, z, t1, t2]
    e = lambda th: sp.Matrix([sp.sin(th), sp.cos(th)])
    f = lambda th: sp.Matrix([sp.cos(th), -sp.sin(th)])
    c = sp.Matrix([x, z])
    cross = lambda a, b: a[0] * b[1] - a[1] * b[0]
    legs = {n: (sp.simplify((A - c).dot(u)), sp.simplify(cross(c - A, u))) for n, u, A in (
        ("front", -e(t1), sp.Matrix([0, 0])), ("rear", -f(t2), sp.Matrix([a2, 0])),
        ("new", -e(t2), sp.Matrix([A3x, A3z])))}
    K = m * (qd[0] ** 2 + qd[1] ** 2) + m * r ** 2 * (qd[2] ** 2 + qd[3] ** 2) / 2
    Vg = 2 * m * g * (z * sp.cos(phi) - x * sp.sin(phi))
    # The rate of a spoke's length along the motion, s' = grad s . q'.
    rate = lambda n: sum(sp.diff(legs[n][0], qi) * qdi for qi, qdi in zip(q, qd))
    args = (x, z, t1, t2, a2) + tuple(qd) + PSYM
    out = {"M": sp.lambdify((m, r), sp.hessian(K, qd), "numpy")}
    for phase, loaded in (("single", ["front"]), ("double", ["front", "rear"])):
        V = Vg + sum(k * (legs[n][0] - l) ** 2 / 2 for n in loaded)
        R = eta * (qd[2] - qd[3]) ** 2 / 2 + sum(cd * rate(n) ** 2 / 2 for n in loaded)
        # Euler-Lagrange: d/dt dL/dq' - dL/dq = -dR/dq' + J^T mu; K has no q: d/dt dL/dq' = M q''
        Q = sp.Matrix([sp.diff(K - V, qi) - sp.diff(R, qdi) for qi, qdi in zip(q, qd)])
        J = sp.Matrix([[sp.diff(legs[n][1], qi) for qi in q] for n in loaded])
        Jdq = sp.Matrix([sum(sp.diff(legs[n][1], qi, qj) * qd[i] * qd[j] for i, qi in enumerate(q)
                             for j, qj in enumerate(q)) for n in loaded])
        C = sp.Matrix([legs[n][1] for n in loaded])
        out[phase] = {n: sp.lambdify(args, ex, "numpy") for n, ex in
                      (("Q", Q), ("J", J), ("Jdq", Jdq), ("C", C), ("E", K + V), ("K", K),
                                       ("P", 2 * R))}
    out["s"] = sp.lambdify(args, sp.Matrix([legs["front"][0], legs["rear"][0]]), "numpy")
    out["sd"] = sp.lambdify(args, sp.Matrix([rate("front"), rate("rear")]), "numpy")
    J3 = sp.Matrix([[sp.diff(legs["new"][1], qi) for qi in q]])  # impact row, A3 frozen
    out["J3"] = sp.lambdify((x, z, t1, t2, A3x, A3z), J3, "numpy")
    return out


EQ = derive()


class Model:
    def __init__(self, **p):
        self.p = dict(DEFAULTS, **p)
        self.M = np.array(EQ["M"](self.p["m"], self.p["r"]), dtype=float)
        self.pv = tuple(self.p[str(s)] for s in PSYM)

    def ev(self, phase, what, y):
        return np.array(EQ[phase][what](*(tuple(y[:9]) + self.pv)), dtype=float).ravel()

    def J(self, phase, y):
        return self.ev(phase, "J", y).reshape(-1, 4)

    def accel(self, phase, y):
        """q'' and the multipliers mu from the index-1 KKT system."""
        J = self.J(phase, y)
        nc = J.shape[0]
        A = np.zeros((4 + nc, 4 + nc))
        A[:4, :4], A[:4, 4:], A[4:, :4] = self.M, -J.T, J
        sol = np.linalg.solve(A, np.concatenate([self.ev(phase, "Q", y), -self.ev(phase, "Jdq", y)]))
        return sol[:4], sol[4:]

    def rhs(self, phase):
        return lambda t, y: np.concatenate([y[5:9], [0.0], self.accel(phase, y)[0],
                                            self.ev(phase, "P", y)])

    def springs(self, y):
        return np.array(EQ["s"](*(tuple(y[:9]) + self.pv)), dtype=float).ravel()

    def spring_rates(self, y):
        return np.array(EQ["sd"](*(tuple(y[:9]) + self.pv)), dtype=float).ravel()

    def energy(self, phase, y, X0=0.0):
        """E in the frame of the step's start (the local origin sits at X0 there)."""
        P = self.p
        return float(self.ev(phase, "E", y)[0]) - 2 * P["m"] * P["g"] * math.sin(P["phi"]) * X0

    def leg_forces(self, phase, y):
        """Ground force on each loaded tip, (F_x, F_z) = (k (l - s) - c s')(-u) + mu (dC/dx, dC/dz)."""
        _, mu = self.accel(phase, y)
        J, s, k, l = self.J(phase, y), self.springs(y), self.p["k"], self.p["l"]
        sd, c = self.spring_rates(y), self.p["c"]
        minus_u = [(math.sin(y[2]), math.cos(y[2])), (math.cos(y[3]), -math.sin(y[3]))]
        return [(k * (l - s[i]) - c * sd[i]) * np.array(minus_u[i]) + mu[i] * J[i, :2]
                for i in range(len(mu))]

    def project(self, phase, y):
        """Least M-weighted change of q, then of q', onto C = 0, J q' = 0 (a2 held)."""
        y, Mi = np.array(y, dtype=float), np.linalg.inv(self.M)
        for _ in range(50):
            C = self.ev(phase, "C", y)
            if np.max(np.abs(C)) < 1e-15:
                break
            J = self.J(phase, y)
            y[:4] -= Mi @ J.T @ np.linalg.solve(J @ Mi @ J.T, C)
        J = self.J(phase, y)
        y[5:9] -= Mi @ J.T @ np.linalg.solve(J @ Mi @ J.T, J @ y[5:9])
        return y


def make_events(model, phase):
    l, evs = model.p["l"], []

    def ev(name, fun, direction):
        g = lambda t, y: fun(y)
        g.terminal, g.direction, g.name = True, direction, name
        evs.append(g)
    if phase == "single":
        ev("touchdown", lambda y: y[1] - l * math.cos(y[3]), -1)
    else:
        ev("rear_lift_off", lambda y: model.springs(y)[1] - l, +1)
    ev("front_lift_off", lambda y: model.springs(y)[0] - l, +1)
    tips = {"f1_tip1(-f)": (2, math.sin), "f1_tip2(+e)": (2, math.cos),
            "f1_tip3(+f)": (2, lambda a: -math.sin(a)), "f2_tip2(+e)": (3, math.cos),
            "f2_tip3(+f)": (3, lambda a: -math.sin(a))}
    if phase == "single":
        tips["f2_tip1(-f)"] = (3, math.sin)
    else:
        tips["f2_swing(-e)"] = (3, lambda a: -math.cos(a))
    for name, (i, h) in tips.items():  # unloaded tip at rest length: height z + l h(theta)
        ev("contact_violation:" + name, lambda y, i=i, h=h: y[1] + l * h(y[i]), -1)
    return evs


def run_phase(model, phase, y0, X0, stats=True):
    s0 = model.springs(y0) - model.p["l"]
    for i, name in ((0, "front_lift_off"), (1, "rear_lift_off"))[:1 if phase == "single" else 2]:
        if s0[i] > 1e-12:  # a loaded spring starting in tension: it is off at once
            return {"phase": phase, "event": name, "t": 0.0, "y0": np.array(y0), "y": np.array(y0),
                    "stats": {}}
    evs = make_events(model, phase)
    sol = solve_ivp(model.rhs(phase), (0.0, T_MAX), y0, method=METHOD, rtol=RTOL, atol=ATOL,
                    events=evs, dense_output=True)
    name, te, ye = "no_event", sol.t[-1], sol.y[:, -1]
    if sol.status == 1:
        te, i = min((sol.t_events[i][0], i) for i in range(len(evs)) if len(sol.t_events[i]))
        name, ye = evs[i].name, sol.y_events[i][0]
    return {"phase": phase, "event": name, "t": float(te), "y0": np.array(y0), "y": np.array(ye),
            "stats": phase_stats(model, phase, sol, float(te), X0) if stats else {}}


def phase_stats(model, phase, sol, te, X0):
    """Energy and drift at the mesh points; compressions, normal forces, friction on the dense
    output (N_SAMPLE points and the mesh; extrema refined by a bounded scalar search)."""
    ym = sol.y[:, sol.t <= te].T
    E = [model.energy(phase, y, X0) + y[9] for y in ym]
    out = {"duration_s": te, "energy_plus_dissipated_drift_J": float(max(E) - min(E)),
           "max_abs_C_m": float(max(np.max(np.abs(model.ev(phase, "C", y))) for y in ym)),
           "max_abs_Jqdot_m_per_s": float(max(np.max(np.abs(model.J(phase, y) @ y[5:9])) for y in ym))}
    ts = np.unique(np.concatenate([np.linspace(0.0, te, N_SAMPLE), sol.t[sol.t <= te]]))
    for i, leg in enumerate(["front", "rear"][:1 if phase == "single" else 2]):
        comp = lambda t: model.p["l"] - model.springs(sol.sol(t))[i]
        fz = lambda t: model.leg_forces(phase, sol.sol(t))[i][1]
        F = np.array([model.leg_forces(phase, sol.sol(t))[i] for t in ts])
        ratio = np.abs(F[:, 0] / F[:, 1])
        out[leg] = {"max_compression_m": refine(lambda t: -comp(t), ts, -np.array([comp(t) for t in ts]), -1),
                    "min_normal_force_N": refine(fz, ts, F[:, 1]),
                    "max_friction_ratio": float(ratio.max()), "t_max_friction_s": float(ts[ratio.argmax()])}
    return out


def refine(fun, ts, vals, sign=1):
    j = int(np.argmin(vals))
    best_t, best = ts[j], vals[j]
    if 0 < j < len(ts) - 1:
        res = minimize_scalar(fun, bounds=(ts[j - 1], ts[j + 1]), method="bounded",
                              options={"xatol": 1e-13})
        if res.fun < best:
            best_t, best = res.x, res.fun
    return {"value": float(sign * best), "t_s": float(best_t)}


def impact(model, y):
    """Plastic touchdown of frame 2's swing spoke: the state after it (before the relabel)."""
    l, (x, z, th1, th2) = model.p["l"], y[:4]
    A3 = (x - l * math.sin(th2), z - l * math.cos(th2))
    J = np.vstack([model.J("single", y), np.array(EQ["J3"](x, z, th1, th2, *A3), float).reshape(1, 4)])
    A = np.zeros((6, 6))
    A[:4, :4], A[:4, 4:], A[4:, :4] = model.M, -J.T, J
    sol = np.linalg.solve(A, np.concatenate([model.M @ y[5:9], [0.0, 0.0]]))
    yp = y.copy()
    yp[5:9], lam = sol[:4], sol[4:]
    Km, Kp = (float(model.ev("single", "K", w)[0]) for w in (y, yp))
    return yp, {"Lambda_front_Ns": float(lam[0]), "Lambda_new_Ns": float(lam[1]),
                "impulse_from_front_tip_xz_Ns": (lam[0] * J[0, :2]).tolist(),
                "impulse_from_new_tip_xz_Ns": (lam[1] * J[1, :2]).tolist(),
                "K_minus_J": Km, "K_plus_J": Kp, "K_plus_over_K_minus": Kp / Km, "E_loss_J": Km - Kp,
                "new_tip_A3": list(A3), "alpha_rad": float((th1 - th2) / 2),
                "new_spring_rate_after_m_per_s": float(yp[5] * math.sin(th2) + yp[6] * math.cos(th2))}


def relabel(model, y):
    x, z, th1, th2, a2, xd, zd, t1d, t2d, D = y
    A3x = x - model.p["l"] * math.sin(th2)
    return np.array([x - A3x, z, th2, th1 - math.pi / 2, -A3x, xd, zd, t2d, t1d, D]), A3x


def step(model, y0, start="single", stats=True):
    """One step (see the docstring)."""
    y = model.project(start, np.asarray(y0, dtype=float)[:9])
    proj = float(np.max(np.abs(y - np.asarray(y0, float)[:9])))
    y = np.concatenate([y, [0.0]])
    E0, X0, t, phases, events, imp = model.energy(start, y), 0.0, 0.0, [], [], None
    outcome = "step_complete"
    for phase in (["single", "double"] if start == "single" else ["double", "single", "double"]):
        ph = run_phase(model, phase, y, X0, stats)
        phases.append(ph)
        t += ph["t"]
        events.append({"event": ph["event"], "phase": phase, "t_in_phase_s": ph["t"],
                       "t_step_s": t, "state": ph["y"][:9].tolist()})
        if ph["event"] not in ("touchdown", "rear_lift_off"):
            outcome = ph["event"]
            break
        y = ph["y"]
        if ph["event"] == "touchdown":
            yp, imp = impact(model, y)
            y, A3x = relabel(model, yp)
            imp.update(pre_impact_state=ph["y"][:9].tolist(), post_impact_state=yp[:9].tolist(),
                       post_impact_state_relabelled=y[:9].tolist())
            X0 += A3x
    yend = phases[-1]["y"]
    Eend, loss = model.energy(phases[-1]["phase"], yend, X0), imp["E_loss_J"] if imp else 0.0
    return {"outcome": outcome, "start_phase": start, "projection_change_max_abs": proj,
            "events": events, "phases": phases, "impact": imp, "end_state": yend[:9].tolist(),
            "step_time_s": t, "energy": {
                "E_start_J": E0, "E_end_J": Eend, "dissipated_damper_J": float(yend[9]),
                "impact_loss_J": loss, "balance_residual_J": Eend + float(yend[9]) + loss - E0}}


def chart_from_state(y):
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
    return np.array([x, z, th1, th2, x - l * math.cos(th2), s1d * math.sin(th1) + s1 * math.cos(th1) * t1d,
                     s1d * math.cos(th1) - s1 * math.sin(th1) * t1d, t1d, t2d])


def poincare(model, p, stats=False):
    st = step(model, state_from_chart(p, model.p["l"]), "single", stats)
    if st["outcome"] != "step_complete":
        ev = st["events"][-1]
        raise StepFailure(f"{st['outcome']} in {ev['phase']} at {ev['t_in_phase_s']:.6g} s into "
                          f"it ({ev['t_step_s']:.6g} s into the step)")
    return chart_from_state(np.array(st["end_state"])), st


def fd_jacobian(model, p, h):
    E = np.eye(len(p)) * h
    return np.array([(poincare(model, p + d)[0] - poincare(model, p - d)[0]) / (2 * h) for d in E]).T


def newton(model, p0, tol=1e-11, maxit=25, h=1e-6):
    p, log = np.array(p0, float), []
    try:
        r = poincare(model, p)[0] - p
        for _ in range(maxit):
            log.append(float(np.max(np.abs(r))))
            if log[-1] < tol:
                return p, log, None
            dp, lam = -np.linalg.solve(fd_jacobian(model, p, h) - np.eye(len(p)), r), 1.0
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
        return None, log, f"{err} (Newton iterate {len(log)}, p = {p.tolist()})"
    return None, log, f"no convergence in {maxit} iterations (residual {log[-1]:.3g})"


def cycle(model, guess, maxit=25):
    p0 = chart_from_state(model.project("single", np.asarray(guess, float)))
    p, log, why = newton(model, p0, maxit=maxit)
    out = {"chart": "p = (s1, theta1, s1', theta1', theta2') just after rear lift-off; "
                    "theta2 = -asin(s1 cos theta1 / l), a2 = x - l cos theta2",
           "guess_chart": p0.tolist(), "newton_max_abs_residual_log": log, "exists": p is not None}
    if p is None:
        out["reason"] = why
        return out
    st = poincare(model, p, stats=True)[1]
    Jm, Jm2 = fd_jacobian(model, p, 1e-6), fd_jacobian(model, p, 1e-5)
    ev = sorted(np.linalg.eigvals(Jm), key=lambda v: -abs(v))
    out.update(fixed_point_chart=p.tolist(), fixed_point_state=state_from_chart(p, model.p["l"]).tolist(),
               step_period_s=st["step_time_s"], single_s=st["phases"][0]["t"], double_s=st["phases"][1]["t"],
               multipliers=[{"re": v.real, "im": v.imag, "abs": abs(v)} for v in ev],
               stable=bool(abs(ev[0]) < 1), jacobian=Jm.tolist(),
               jacobian_h1e6_minus_h1e5_max_abs=float(np.max(np.abs(Jm - Jm2))), step=report(st))
    return out


def report(st):
    out = {k: v for k, v in st.items() if k != "phases"}
    out["phases"] = [{"phase": ph["phase"], "ended_by": ph["event"], **ph["stats"]} for ph in st["phases"]]
    return out


def cross_check(model, st):
    """Re-integrate each phase of a step in other coordinates (see the docstring)."""
    P = model.p
    m, I, g, k, l, eta, phi = P["m"], P["m"] * P["r"] ** 2, P["g"], P["k"], P["l"], P["eta"], P["phi"]
    cs = P["c"]  # the spokes' damping
    out = []
    a, b, ad, bd, a2 = sp.symbols("a b ad bd a2", real=True)
    den = sp.cos(a - b)
    s1, s2 = a2 * sp.sin(b) / den, -a2 * sp.cos(a) / den
    c = s1 * sp.Matrix([sp.sin(a), sp.cos(a)])
    cd = c.jacobian([a, b]) * sp.Matrix([ad, bd])
    K = m * (cd[0] ** 2 + cd[1] ** 2) + I * (ad ** 2 + bd ** 2) / 2
    L = K - 2 * m * g * (c[1] * math.cos(phi) - c[0] * math.sin(phi)) - k * ((s1 - l) ** 2 + (s2 - l) ** 2) / 2
    q, w = [a, b], [ad, bd]
    Q = [sp.diff(L, q[i]) - sum(sp.diff(L, w[i], q[j]) * w[j] for j in range(2)) for i in range(2)]
    # The dampers: the hip's, and each spoke's c s_i'^2 / 2 of the Rayleigh function.
    rates = [sum(sp.diff(si, q[j]) * w[j] for j in range(2)) for si in (s1, s2)]
    Q = sp.Matrix(Q) + sp.Matrix([-eta * (ad - bd), eta * (ad - bd)]) - sp.Matrix(
        [sum(cs * ri * sp.diff(ri, w[j]) for ri in rates) for j in range(2)])
    fM, fQ = (sp.lambdify((a, b, ad, bd, a2), X, "numpy") for X in (sp.hessian(K, w), Q))
    fs2 = sp.lambdify((a, b, a2), s2, "numpy")
    for ph in st["phases"]:
        y0, opts = ph["y0"], dict(method="DOP853", rtol=RTOL, atol=ATOL)
        if ph["phase"] == "single":
            def f(t, u):
                s, th1, th2, sd, t1d, t2d = u
                return [sd, t1d, t2d,
                        s * t1d ** 2 - g * math.cos(th1 + phi) - (k * (s - l) + cs * sd) / (2 * m),
                        (2 * m * g * s * math.sin(th1 + phi) - eta * (t1d - t2d) - 4 * m * s * sd * t1d)
                        / (2 * m * s * s + I), eta * (t1d - t2d) / I]
            p = chart_from_state(y0)
            ev = lambda t, u: u[0] * math.cos(u[1]) - l * math.cos(u[2])
            u0, mine = [p[0], p[1], y0[3], p[2], p[3], p[4]], chart_from_state(ph["y"])
            mine = [mine[0], mine[1], ph["y"][3], mine[2], mine[3], mine[4]]
        else:
            A2 = y0[4]
            f = lambda t, u: np.concatenate([u[2:], np.linalg.solve(
                np.array(fM(*u, A2), float), np.array(fQ(*u, A2), float).ravel())])
            ev = lambda t, u: fs2(u[0], u[1], A2) - l
            u0, mine = [y0[2], y0[3], y0[7], y0[8]], ph["y"][[2, 3, 7, 8]]
        ev.terminal, ev.direction = True, (-1 if ph["phase"] == "single" else 1)
        r = solve_ivp(f, (0, T_MAX), u0, events=ev, **opts)
        if ph["event"] in ("touchdown", "rear_lift_off") and len(r.t_events[0]):
            out.append({"phase": ph["phase"], "coords": "(s1, th1, th2, rates)" if ph["phase"] == "single"
                        else "(th1, th2, rates)", "event_time_s": float(r.t_events[0][0]),
                        "event_time_minus_main_s": float(r.t_events[0][0] - ph["t"]),
                        "end_state_minus_main_max_abs": float(np.max(np.abs(r.y_events[0][0] - mine)))})
    return out


def scan(sets, start, samples, seed=1):
    """Item 3: for each (k, phi), chained steps from the start, Newton from it, and optionally a
    random search of the section for starts whose image also completes a step."""
    rows, rng = [], np.random.default_rng(seed)
    for kk in (1000.0, 5000.0, 10000.0, 20000.0):
        for ph in (0.05, 0.1, 0.2, 0.3):
            model = Model(**dict(sets, k=kk, phi=ph))
            y, chain = np.array(start, float), []
            for _ in range(6):
                st = step(model, y, "single", stats=False)
                ev = st["events"][-1]
                chain.append(f"{st['outcome']} ({ev['phase']}, {ev['t_in_phase_s']:.4g} s into it)")
                if st["outcome"] != "step_complete":
                    break
                y = np.array(st["end_state"])
            c = cycle(model, start, maxit=8)
            row = {"k": kk, "phi": ph, "chained_steps": chain, "newton_from_start": c}
            if samples:
                row["random_search"] = random_search(model, samples, rng)
            rows.append(row)
    return rows


def random_search(model, n, rng):
    """Section points: compression up to 6 static loads, th1 in [-0.6, -0.05], rates th1' in
    [0.3, 3.5], th2' in [0.5, 4.5]; half with s1' uniform, half with the spring's oscillation
    below the quasi-static load (s_eq = 2m (g cos(th1 + phi) - th1'^2) / k). Counts the outcomes of
    P(p) and P(P(p)), keeps the smallest |P(p) - p| and runs Newton from the best 3."""
    P = model.p
    wk, dmax = math.sqrt(P["k"] / (2 * P["m"])), 12 * P["m"] * P["g"] / P["k"]
    counts, best = {}, []
    for i in range(n):
        p = np.array([P["l"] - rng.uniform(0, dmax), rng.uniform(-0.6, -0.05),
                      rng.uniform(-1, 0.2) * wk * dmax / 3, rng.uniform(0.3, 3.5), rng.uniform(0.5, 4.5)])
        seq = 2 * P["m"] * (P["g"] * math.cos(p[1] + P["phi"]) - p[3] ** 2) / P["k"]
        if i % 2 and seq > 0:
            A, psi = rng.uniform(0, 1) * seq, rng.uniform(0, 2 * math.pi)
            p[0], p[2] = P["l"] - seq + A * math.cos(psi), A * wk * math.sin(psi)
        try:
            p1, key = poincare(model, p)[0], "two_steps_ok"
            try:
                poincare(model, p1)
            except StepFailure:
                key = "one_step_ok"
            best.append((float(np.max(np.abs(p1 - p))), p.tolist(), key))
        except StepFailure as err:
            key = str(err).split(" at ")[0]
        counts[key] = counts.get(key, 0) + 1
    best.sort(key=lambda b: (b[2] != "two_steps_ok", b[0]))
    newt = []
    for r0, p, key in best[:3]:
        q, log, why = newton(model, p, maxit=8)
        newt.append({"from": p, "residual_at_start": r0, "converged": q is not None,
                     "fixed_point": None if q is None else q.tolist(), "why_not": why})
    return {"samples": n, "outcomes": counts, "smallest_residuals": best[:5], "newton": newt}


def main():
    global METHOD
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("cmd", choices=["step", "cycle", "scan"])
    ap.add_argument("--state", default=",".join(map(str, DEFAULT_START)))
    ap.add_argument("--guess", default=None, help="cycle: start state (default --state)")
    ap.add_argument("--start", choices=["single", "double"], default="single")
    ap.add_argument("--set", default="", help="comma-separated name=value (m, l, r, eta, phi, g, k, c)")
    ap.add_argument("--steps", type=int, default=1, help="step: chain this many steps")
    ap.add_argument("--samples", type=int, default=0, help="scan: random section points per (k, phi)")
    ap.add_argument("--method", default="DOP853", choices=["DOP853", "Radau"])
    ap.add_argument("--json", action="store_true", help="print JSON (the only output format)")
    a = ap.parse_args()
    METHOD = a.method
    sets = {kv.split("=")[0]: float(kv.split("=")[1]) for kv in a.set.split(",") if kv}
    model = Model(**sets)
    out = {"model": "crossed frames, telescopic spokes, free hub", "parameters": model.p,
           "integrator": {"method": METHOD, "rtol": RTOL, "atol": ATOL}}
    y = [float(v) for v in (a.guess or a.state).split(",")]
    if a.cmd == "step":
        start, out["steps"] = a.start, []
        for _ in range(a.steps):
            st = step(model, y, start)
            out["steps"].append(dict(report(st), cross_check=cross_check(model, st)))
            if st["outcome"] != "step_complete":
                break
            y, start = st["end_state"], "single"
    elif a.cmd == "cycle":
        out["cycle"] = cycle(model, y)
    else:
        out["scan"] = scan(sets, y, a.samples)
    print(json.dumps(out, indent=1, default=float))


if __name__ == "__main__":
    main()
