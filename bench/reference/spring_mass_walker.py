#!/usr/bin/env python3
"""Independent reference numbers for the bipedal spring-mass walker (Geyer, Seyfarth & Blickhan 2006).

Written apart from the project's derivation and simulator so that the Rust tests have numbers to
compare against that did not come out of the same code. Not used by the build.

Model. A point mass m on two massless linear spring legs (stiffness k, rest length l0) on level
ground, gravity g. Parameters: m = 80 kg, k = 13969.44 N/m (= 17.8 m g / l0), l0 = 1 m,
g = 9.81 m/s^2, angle of attack a0 = 69 deg from the horizontal, system energy E = 816.192 J
(= 1.04 m g l0). A loaded leg pushes along itself, from its foot to the mass, with the force
k (l0 - L), L = |mass - foot|; its foot stays put. The swing leg is held at the angle of attack ahead
of the mass and touches down when the mass's height falls through z = l0 sin a0; its foot is then
planted at x + l0 cos a0, at rest length (the force is continuous: no impulse). A loaded leg lifts
off when it is back at rest length (L rising through l0).

Conventions. State [x, z, x', z'] [m, m/s]: x horizontal position of the mass ahead of the current
single-support foot, z height of the mass. Section: mid-stance, the instant in single support when
the mass passes over the stance foot (x rising through 0). On the section the coordinates are
s = (z, vx, vz). One step (leg A in stance at the start):
    single support on A, from mid-stance until touchdown of B (z falling through l0 sin a0;
        foot B planted at x_B = x + l0 cos a0, foot A at the origin);
    double support until lift-off of A (|mass - foot A| rising through l0);
    relabel x -> x - x_B; single support on B until mid-stance (x rising through 0).
The energy on the section (only the stance leg loaded, L = z) is
    E = m (vx^2 + vz^2) / 2 + m g z + k (l0 - z)^2 / 2,
so on the energy level vx > 0 follows from (z, vz). Within a phase the leg forces are evaluated
without clipping at zero (each phase's legs are loaded by definition; the phase ends by event as
soon as one of them reaches rest length), so the right-hand side is smooth inside each phase.
Anything else (a leg reaching rest length out of turn, touchdown before mid-stance, no event within
T_MAX) ends the step as a failure with its reason.

Fixed points. A symmetric periodic walk has vz = 0 at mid-stance and is mirror-symmetric about the
instant in double support when the legs are equally long (x = x_B / 2); there vz = 0. So the
symmetric fixed points are the roots of the scalar
    r(z0) = vz at x = x_B / 2 in double support, starting from (z0, vx0(z0), 0),
with vx0 from the energy. r is scanned on a grid of z0 in (l0 sin a0, l0) (above the touchdown
height, leg compressed), each sign change refined by brentq, then each root polished by Newton on
the 2-D return map on the energy level, (z, vz) -> (z', vz') (central differences), which also
shows that the root is a true fixed point of the full map. The 1-D apex map z0 -> z0' (vz0 = 0
imposed, vz' dropped) is reported on the same grid; at a symmetric fixed point z0' - z0 and vz'
vanish together.

Multipliers: eigenvalues of the Jacobian of the full return map in the three section coordinates
(z, vx, vz) (one of them is 1: the energy is conserved), and of the map restricted to the energy
level in (z, vz) (vx from E; chain rule from the full one): the restricted ones decide stability on
the energy level. The Jacobian comes from the variational equations integrated along the step
(DOP853, same tolerances). Every event of the step has a continuous vector field (the leg that
touches down or lifts off is at rest length and carries no force), so the only event terms are
those of the moving event times: the new foot x_B = x + l0 cos a0 joins the state at touchdown with
sensitivity e_x - (vx/vz) e_z, and mid-stance projects with I - f e_x^T / vx. Cross-checks: 2nd-order
central differences of the map (h = 1e-5) and 4th-order ones (h = 3e-4), each differing from the
variational Jacobian by its truncation error.

Integration: scipy solve_ivp DOP853, rtol = atol = 1e-12, terminal events with direction, located
by SciPy on the dense output. Cross-check: fixed-step classical RK4 (h = 1e-5 s), each event located
by brentq on a partial RK4 step from the last step's start; the symmetric root is found again with
it (secant from the DOP853 root) and one step of the RK4 map is compared with the DOP853 one.

Checks printed in the JSON: energy at the end of the step against the start, and the largest
deviation at the integrator's own mesh points (no interpolation).

Run: python3 bench/reference/spring_mass_walker.py [--out FILE] [--no-rk4]
(prints JSON; default FILE bench/reference/spring_mass_walker.json next to this script).
"""

import argparse
import json
import math
import os
import platform
import sys
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

# Parameters (Geyer, Seyfarth & Blickhan 2006)
M = 80.0  # mass [kg]
L0 = 1.0  # leg rest length [m]
G = 9.81  # gravity [m/s^2]
K = 13969.44  # leg stiffness [N/m] = 17.8 m g / l0
A0_DEG = 69.0
A0 = A0_DEG * math.pi / 180.0  # angle of attack from the horizontal [rad]
E0 = 816.192  # system energy [J] = 1.04 m g l0
Z_TD = L0 * math.sin(A0)  # touchdown height [m]
X_TD = L0 * math.cos(A0)  # foot ahead of the mass at touchdown [m]

RTOL = ATOL = 1e-12
T_MAX = 5.0  # longest phase accepted [s]
RK4_H = 1e-5  # fixed RK4 step [s]
N_GRID = 61  # grid of apex heights for the scan
FD_STEPS = (1e-5, 3e-4)  # steps of the 2nd- and 4th-order central differences
N_SAMPLE = 4001  # samples per phase on the dense output for the extrema


class StepFailure(Exception):
    """The step did not follow single support -> double support -> single support -> mid-stance."""


# ---------------------------------------------------------------------------------------------
# Model
# ---------------------------------------------------------------------------------------------


def rhs_single(t, y):
    """Single support, stance foot at the origin."""
    x, z, vx, vz = y
    L = math.hypot(x, z)
    c = K * (L0 - L) / (M * L)  # leg force / (m L)
    return [vx, vz, c * x, c * z - G]


def make_rhs_double(xb):
    """Double support, foot A at the origin, foot B at (xb, 0)."""
    def rhs(t, y):
        x, z, vx, vz = y
        la = math.hypot(x, z)
        lb = math.hypot(x - xb, z)
        ca = K * (L0 - la) / (M * la)
        cb = K * (L0 - lb) / (M * lb)
        return [vx, vz, ca * x + cb * (x - xb), (ca + cb) * z - G]
    return rhs


def energy_single(y):
    x, z, vx, vz = y
    L = math.hypot(x, z)
    return 0.5 * M * (vx * vx + vz * vz) + M * G * z + 0.5 * K * (L0 - L) ** 2


def energy_double(y, xb):
    x, z, vx, vz = y
    la = math.hypot(x, z)
    lb = math.hypot(x - xb, z)
    return (0.5 * M * (vx * vx + vz * vz) + M * G * z
            + 0.5 * K * (L0 - la) ** 2 + 0.5 * K * (L0 - lb) ** 2)


def vx_on_energy_level(z, vz):
    """vx > 0 at mid-stance (x = 0, only the stance leg loaded, L = z < l0) from the energy E0."""
    ke = E0 - M * G * z - 0.5 * K * (L0 - z) ** 2
    v2 = 2.0 * ke / M - vz * vz
    if v2 <= 0.0:
        raise StepFailure(f"no forward speed at z = {z}, vz = {vz} on the energy level")
    return math.sqrt(v2)


def event(fun, direction, terminal=True):
    fun.direction = direction
    fun.terminal = terminal
    return fun


# ---------------------------------------------------------------------------------------------
# The step with DOP853
# ---------------------------------------------------------------------------------------------


def run_phase(rhs, y0, events, names, dense):
    """Integrate until the first terminal event; return (sol, name, t, y at the event)."""
    sol = solve_ivp(rhs, (0.0, T_MAX), y0, method="DOP853", rtol=RTOL, atol=ATOL,
                    events=events, dense_output=dense)
    if sol.status != 1:
        raise StepFailure(f"no event within {T_MAX} s (status {sol.status}: {sol.message})")
    for i, ev in enumerate(events):
        if ev.terminal and len(sol.t_events[i]) > 0:
            return sol, names[i], float(sol.t_events[i][0]), np.array(sol.y_events[i][0])
    raise StepFailure("terminated without a terminal event")


def step(s, dense=False):
    """One step from mid-stance s = (z, vx, vz) on leg A; raises StepFailure."""
    z0, vx0, vz0 = s
    y0 = [0.0, z0, vx0, vz0]

    # single support on A until touchdown of B
    ev_td = event(lambda t, y: y[1] - Z_TD, -1)
    ev_fl = event(lambda t, y: math.hypot(y[0], y[1]) - L0, +1)
    sol1, name, t1, y_td = run_phase(rhs_single, y0, [ev_td, ev_fl], ["touchdown", "flight"], dense)
    if name != "touchdown":
        raise StepFailure("leg A reached rest length before touchdown of B (flight)")
    xb = float(y_td[0] + X_TD)

    # double support until lift-off of A; the symmetric instant x = xb/2 recorded on the way
    ev_lo = event(lambda t, y: math.hypot(y[0], y[1]) - L0, +1)
    ev_lob = event(lambda t, y: math.hypot(y[0] - xb, y[1]) - L0, +1)
    ev_sym = event(lambda t, y: y[0] - 0.5 * xb, +1, terminal=False)
    rhs2 = make_rhs_double(xb)
    sol2, name, t2, y_lo = run_phase(rhs2, y_td, [ev_lo, ev_lob, ev_sym],
                                     ["liftoff_A", "liftoff_B", "symmetric"], dense)
    if name != "liftoff_A":
        raise StepFailure("leg B reached rest length before lift-off of A")
    if len(sol2.t_events[2]) != 1:
        raise StepFailure(f"{len(sol2.t_events[2])} symmetric instants in double support")
    t_sym = float(sol2.t_events[2][0])
    y_sym = np.array(sol2.y_events[2][0])

    # relabel; single support on B until mid-stance
    y3 = np.array([y_lo[0] - xb, y_lo[1], y_lo[2], y_lo[3]])
    ev_mid = event(lambda t, y: y[0], +1)
    ev_fl3 = event(lambda t, y: math.hypot(y[0], y[1]) - L0, +1)
    ev_td3 = event(lambda t, y: y[1] - Z_TD, -1)
    sol3, name, t3, y_mid = run_phase(rhs_single, y3, [ev_mid, ev_fl3, ev_td3],
                                      ["midstance", "flight", "early_touchdown"], dense)
    if name != "midstance":
        raise StepFailure(f"single support on B ended by {name} before mid-stance")

    return {"s0": np.array(s, dtype=float), "s1": np.array([y_mid[1], y_mid[2], y_mid[3]]),
            "t1": t1, "t2": t2, "t3": t3, "t_sym": t_sym, "xb": xb,
            "y0": np.array(y0), "y_td": y_td, "y_sym": y_sym, "y_lo": y_lo, "y_lo_rel": y3,
            "y_mid": y_mid, "sols": (sol1, sol2, sol3)}


def apex_state(z0, vz0=0.0):
    return (z0, vx_on_energy_level(z0, vz0), vz0)


def symmetry_residual(z0):
    """vz at the instant of equal leg lengths in double support, from the apex (z0, vx0, 0)."""
    return float(step(apex_state(z0))["y_sym"][3])


def map_full(s):
    return step(s)["s1"]


def map_level(p):
    """Return map on the energy level: (z, vz) -> (z', vz') with vx from E0."""
    z, vz = p
    s1 = map_full((z, vx_on_energy_level(z, vz), vz))
    return np.array([s1[0], s1[2]])


# ---------------------------------------------------------------------------------------------
# Jacobian of the return map from the variational equations
# ---------------------------------------------------------------------------------------------


def leg_accel_jacobian(dx, z):
    """d(a_x, a_z)/d(x, z) of one leg's acceleration c (dx, z), c = k (l0 - L) / (m L), foot at
    x - dx. Returns the 2x2 matrix."""
    L = math.hypot(dx, z)
    c = K * (L0 - L) / (M * L)
    d = -K * L0 / (M * L ** 3)  # dc/dx = d dx, dc/dz = d z
    return np.array([[c + d * dx * dx, d * dx * z], [d * z * dx, c + d * z * z]])


def var_rhs_single(t, w):
    """State y (4) and its sensitivity Phi (4x3, row-major) in single support."""
    y = w[:4]
    P = w[4:].reshape(4, 3)
    A = np.zeros((4, 4))
    A[0, 2] = A[1, 3] = 1.0
    A[2:, :2] = leg_accel_jacobian(y[0], y[1])
    return np.concatenate([rhs_single(t, y), (A @ P).ravel()])


def make_var_rhs_double(xb):
    """State y (4) and the sensitivity of (y, x_B) (5x3) in double support; x_B' = 0."""
    rhs = make_rhs_double(xb)

    def f(t, w):
        y = w[:4]
        P = w[4:].reshape(5, 3)
        ja = leg_accel_jacobian(y[0], y[1])
        jb = leg_accel_jacobian(y[0] - xb, y[1])
        A = np.zeros((5, 5))
        A[0, 2] = A[1, 3] = 1.0
        A[2:4, :2] = ja + jb
        A[2:4, 4] = -jb[:, 0]  # moving foot B forward is moving the mass back relative to it
        return np.concatenate([rhs(t, y), (A @ P).ravel()])
    return f


def variational_jacobian(s):
    """3x3 Jacobian of the return map in (z, vx, vz) from the variational equations.

    Every event of the step is one where the vector field is continuous (a leg at rest length
    carries no force), so the state's sensitivity only picks up the event-time terms: at
    touchdown the new foot x_B = x + l0 cos a0 is appended to the state with sensitivity
    e_x - (vx/vz) e_z (the touchdown time moves with z); lift-off and the relabel x -> x - x_B pass
    the sensitivity through (minus x_B's in x); at mid-stance the projection onto x = 0,
    I - f e_x^T / vx."""
    opts = dict(method="DOP853", rtol=RTOL, atol=ATOL)
    z0, vx0, vz0 = s
    P0 = np.zeros((4, 3))
    P0[1, 0] = P0[2, 1] = P0[3, 2] = 1.0
    w0 = np.concatenate([[0.0, z0, vx0, vz0], P0.ravel()])
    ev_td = event(lambda t, w: w[1] - Z_TD, -1)
    sol = solve_ivp(var_rhs_single, (0.0, T_MAX), w0, events=[ev_td], **opts)
    w = sol.y_events[0][0]
    y, P = w[:4], w[4:].reshape(4, 3)
    xb = float(y[0] + X_TD)
    Pa = np.vstack([P, P[0] - (y[2] / y[3]) * P[1]])

    ev_lo = event(lambda t, w: math.hypot(w[0], w[1]) - L0, +1)
    sol = solve_ivp(make_var_rhs_double(xb), (0.0, T_MAX),
                    np.concatenate([y, Pa.ravel()]), events=[ev_lo], **opts)
    w = sol.y_events[0][0]
    y, Pa = w[:4], w[4:].reshape(5, 3)
    P = Pa[:4].copy()
    P[0] -= Pa[4]
    y = np.array([y[0] - xb, y[1], y[2], y[3]])

    ev_mid = event(lambda t, w: w[0], +1)
    sol = solve_ivp(var_rhs_single, (0.0, T_MAX), np.concatenate([y, P.ravel()]),
                    events=[ev_mid], **opts)
    w = sol.y_events[0][0]
    y, P = w[:4], w[4:].reshape(4, 3)
    f = np.array(rhs_single(0.0, y))
    P = P - np.outer(f, P[0]) / y[2]
    return P[1:]


def level_jacobian_from_full(J3, z, vz):
    """Jacobian of (z, vz) -> (z', vz') on the energy level from the full 3x3 one (chain rule
    through vx(z, vz) from E)."""
    vx = vx_on_energy_level(z, vz)
    lift = np.array([[1.0, 0.0], [(-G + K * (L0 - z) / M) / vx, -vz / vx], [0.0, 1.0]])
    return J3[[0, 2]] @ lift


def central_jacobian(f, x, h):
    x = np.asarray(x, dtype=float)
    n = len(x)
    cols = []
    for i in range(n):
        d = np.zeros(n)
        d[i] = h
        cols.append((np.asarray(f(x + d)) - np.asarray(f(x - d))) / (2.0 * h))
    return np.column_stack(cols)


def central_jacobian4(f, x, h):
    """Fourth-order central differences."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    cols = []
    for i in range(n):
        d = np.zeros(n)
        d[i] = h
        cols.append((-np.asarray(f(x + 2 * d)) + 8.0 * np.asarray(f(x + d))
                     - 8.0 * np.asarray(f(x - d)) + np.asarray(f(x - 2 * d))) / (12.0 * h))
    return np.column_stack(cols)


def eig_list(J):
    ev = np.linalg.eigvals(J)
    ev = sorted(ev, key=lambda c: -abs(c))
    return [{"re": float(c.real), "im": float(c.imag), "abs": float(abs(c))} for c in ev]


# ---------------------------------------------------------------------------------------------
# Quantities along the step (dense output of each phase)
# ---------------------------------------------------------------------------------------------


def step_details(st):
    """Extrema of the leg compressions and forces, energy drift, along one step."""
    sol1, sol2, sol3 = st["sols"]
    xb = st["xb"]
    t1, t2, t3 = st["t1"], st["t2"], st["t3"]
    # (phase, sol, duration, [(leg name, foot x in the phase's frame)], time offset in the step)
    phases = [("single_support_A", sol1, t1, [("A", 0.0)], 0.0),
              ("double_support", sol2, t2, [("A", 0.0), ("B", xb)], t1),
              ("single_support_B", sol3, t3, [("B", 0.0)], t1 + t2)]

    best_comp = None  # (compression, step time, leg, phase)
    force_min_ss = None  # stance-leg force minimum over single support
    vgrf_min = None  # smallest total vertical ground force over the step
    for pname, sol, dur, legs, toff in phases:
        ts = np.linspace(0.0, dur, N_SAMPLE)
        ys = sol.sol(ts)
        for leg, fx in legs:
            comp = L0 - np.hypot(ys[0] - fx, ys[1])

            def neg_comp(t, sol=sol, fx=fx):
                y = sol.sol(t)
                return -(L0 - math.hypot(y[0] - fx, y[1]))
            i = int(np.argmax(comp))
            lo, hi = ts[max(i - 1, 0)], ts[min(i + 1, N_SAMPLE - 1)]
            if 0 < i < N_SAMPLE - 1:
                r = minimize_scalar(neg_comp, bounds=(lo, hi), method="bounded",
                                    options={"xatol": 1e-13})
                c, tc = -float(r.fun), float(r.x)
            else:
                c, tc = float(comp[i]), float(ts[i])
            if best_comp is None or c > best_comp[0]:
                best_comp = (c, toff + tc, leg, pname)
            if pname.startswith("single"):
                j = int(np.argmin(comp))
                if 0 < j < N_SAMPLE - 1:
                    r = minimize_scalar(lambda t, sol=sol, fx=fx: L0 - math.hypot(
                        sol.sol(t)[0] - fx, sol.sol(t)[1]), bounds=(ts[j - 1], ts[j + 1]),
                        method="bounded", options={"xatol": 1e-13})
                    f, tf = K * float(r.fun), float(r.x)
                else:  # at an end of the phase
                    f, tf = K * float(comp[j]), float(ts[j])
                if force_min_ss is None or f < force_min_ss[0]:
                    force_min_ss = (f, toff + tf, leg, pname)
        # total vertical ground force = m (z'' + g) (massless legs)
        if len(legs) == 1:
            fx = legs[0][1]
            L = np.hypot(ys[0] - fx, ys[1])
            fz = K * (L0 - L) * ys[1] / L
        else:
            la = np.hypot(ys[0], ys[1])
            lb = np.hypot(ys[0] - xb, ys[1])
            fz = K * (L0 - la) * ys[1] / la + K * (L0 - lb) * ys[1] / lb
        j = int(np.argmin(fz))
        if vgrf_min is None or fz[j] < vgrf_min[0]:
            vgrf_min = (float(fz[j]), toff + float(ts[j]), pname)

    # energy at the integrators' own mesh points (no interpolation)
    e_start = energy_single(st["y0"])
    e_end = energy_single(st["y_mid"])
    dev = 0.0
    for y in sol1.y.T:
        dev = max(dev, abs(energy_single(y) - E0))
    for y in sol2.y.T:
        dev = max(dev, abs(energy_double(y, xb) - E0))
    for y in sol3.y.T:
        dev = max(dev, abs(energy_single(y) - E0))
    # leg force at mid-stance (z0 compression) and the shape of the force profile
    f_mid = K * (L0 - st["y0"][1])
    sol1 = st["sols"][0]
    y_eps = sol1.sol(1e-3)
    f_after = K * (L0 - math.hypot(y_eps[0], y_eps[1]))
    return {
        "max_leg_compression_m": best_comp[0],
        "max_leg_compression_at": {"time_from_midstance_s": best_comp[1], "leg": best_comp[2],
                                   "phase": best_comp[3]},
        "max_leg_force_N": K * best_comp[0],
        "min_leg_force_single_support_N": force_min_ss[0],
        "min_leg_force_single_support_at": {
            "time_from_midstance_s": force_min_ss[1], "leg": force_min_ss[2],
            "phase": force_min_ss[3]},
        "leg_force_at_midstance_N": f_mid,
        "force_profile": ("double-humped (local minimum of the leg force at mid-stance)"
                          if f_after > f_mid else "single-humped (maximum at mid-stance)"),
        "min_total_vertical_ground_force_N": vgrf_min[0],
        "min_total_vertical_ground_force_at": {"time_from_midstance_s": vgrf_min[1],
                                               "phase": vgrf_min[2], "note": "on the sample grid"},
        "leg_force_note": "a leg's force is 0 at its touchdown and at its lift-off by construction "
                          "(rest length); the minimum reported is over single support, where one "
                          "leg carries the mass alone",
        "energy": {"E_start_J": e_start, "E_end_J": e_end,
                   "drift_abs_J": abs(e_end - e_start),
                   "drift_rel": abs(e_end - e_start) / E0,
                   "max_abs_deviation_at_mesh_points_J": dev,
                   "touchdown_J": energy_double(st["y_td"], xb),
                   "liftoff_J": energy_single(st["y_lo_rel"])},
    }


# ---------------------------------------------------------------------------------------------
# Fixed-step RK4 with brentq event refinement (cross-check)
# ---------------------------------------------------------------------------------------------


def rk4(f, y, h):
    k1 = f(0.0, y)
    y2 = [y[i] + 0.5 * h * k1[i] for i in range(4)]
    k2 = f(0.0, y2)
    y3 = [y[i] + 0.5 * h * k2[i] for i in range(4)]
    k3 = f(0.0, y3)
    y4 = [y[i] + h * k3[i] for i in range(4)]
    k4 = f(0.0, y4)
    return [y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) for i in range(4)]


def rk4_phase(f, y0, guards, h=RK4_H):
    """guards: list of (name, g(y), direction, terminal). Returns (name, t, y, records) where
    records maps non-terminal guard names to (t, y) of their first crossing."""
    y = list(y0)
    t = 0.0
    vals = [g(y) for _, g, _, _ in guards]
    records = {}
    n = 0
    while t < T_MAX:
        yn = rk4(f, y, h)
        nvals = [g(yn) for _, g, _, _ in guards]
        hits = []
        for i, (name, g, d, term) in enumerate(guards):
            a, b = vals[i], nvals[i]
            if (d > 0 and a < 0.0 <= b) or (d < 0 and a > 0.0 >= b):
                tau = brentq(lambda s, g=g: g(rk4(f, y, s)), 0.0, h, xtol=1e-16, rtol=1e-15)
                hits.append((tau, i))
        hits.sort()
        for tau, i in hits:
            name, g, d, term = guards[i]
            if term:
                return name, t + tau, rk4(f, y, tau), records
            records.setdefault(name, (t + tau, rk4(f, y, tau)))
        y, vals = yn, nvals
        n += 1
        t = n * h
    raise StepFailure(f"RK4: no event within {T_MAX} s")


def rk4_step(s):
    z0, vx0, vz0 = s
    name, t1, y_td, _ = rk4_phase(rhs_single, [0.0, z0, vx0, vz0], [
        ("touchdown", lambda y: y[1] - Z_TD, -1, True),
        ("flight", lambda y: math.hypot(y[0], y[1]) - L0, +1, True)])
    if name != "touchdown":
        raise StepFailure("RK4: flight before touchdown")
    xb = y_td[0] + X_TD
    name, t2, y_lo, rec = rk4_phase(make_rhs_double(xb), y_td, [
        ("liftoff_A", lambda y: math.hypot(y[0], y[1]) - L0, +1, True),
        ("liftoff_B", lambda y: math.hypot(y[0] - xb, y[1]) - L0, +1, True),
        ("symmetric", lambda y: y[0] - 0.5 * xb, +1, False)])
    if name != "liftoff_A" or "symmetric" not in rec:
        raise StepFailure("RK4: double support did not end by lift-off of A after the symmetric instant")
    y3 = [y_lo[0] - xb, y_lo[1], y_lo[2], y_lo[3]]
    name, t3, y_mid, _ = rk4_phase(rhs_single, y3, [
        ("midstance", lambda y: y[0], +1, True),
        ("flight", lambda y: math.hypot(y[0], y[1]) - L0, +1, True),
        ("early_touchdown", lambda y: y[1] - Z_TD, -1, True)])
    if name != "midstance":
        raise StepFailure(f"RK4: single support on B ended by {name}")
    return {"s1": np.array([y_mid[1], y_mid[2], y_mid[3]]), "t1": t1, "t2": t2, "t3": t3,
            "xb": xb, "vz_sym": rec["symmetric"][1][3]}


def rk4_check(z_star, st_dop):
    """Secant on the RK4 symmetry residual from the DOP853 root, then one RK4 step there."""
    def r(z):
        return float(rk4_step(apex_state(z))["vz_sym"])
    za, zb = z_star, z_star + 1e-7
    ra, rb = r(za), r(zb)
    it = 0
    while abs(rb) > 1e-14 and it < 6 and rb != ra:
        za, ra, zb = zb, rb, zb - rb * (zb - za) / (rb - ra)
        rb = r(zb)
        it += 1
    z_rk = zb
    one = rk4_step(apex_state(z_star))  # the same start as DOP853
    at_rk = rk4_step(apex_state(z_rk))
    T_d = st_dop["t1"] + st_dop["t2"] + st_dop["t3"]
    return {
        "h_s": RK4_H,
        "event_location": "brentq on a partial RK4 step from the last step's start",
        "fixed_point_z0_m": z_rk,
        "fixed_point_z0_minus_dop853_m": z_rk - z_star,
        "symmetry_residual_at_root_m_per_s": float(rb),
        "secant_iterations": it,
        "map_residual_at_rk4_root": [float(v) for v in (at_rk["s1"] - np.array(apex_state(z_rk)))],
        "one_step_from_dop853_fixed_point": {
            "map_vs_dop853_max_abs": float(np.max(np.abs(one["s1"] - st_dop["s1"]))),
            "step_period_diff_s": float(one["t1"] + one["t2"] + one["t3"] - T_d),
            "step_length_diff_m": float(one["xb"] - st_dop["xb"]),
            "double_support_diff_s": float(one["t2"] - st_dop["t2"]),
        },
    }


# ---------------------------------------------------------------------------------------------
# Fixed points
# ---------------------------------------------------------------------------------------------


def scan(z_lo, z_hi, n):
    rows = []
    for z0 in np.linspace(z_lo, z_hi, n):
        z0 = float(z0)
        row = {"z0": z0}
        try:
            s = apex_state(z0)
            row["vx0"] = s[1]
            st = step(s)
            row.update({"symmetry_residual_vz": float(st["y_sym"][3]),
                        "z1_minus_z0": float(st["s1"][0] - z0),
                        "vx1": float(st["s1"][1]), "vz1": float(st["s1"][2]),
                        "step_period_s": st["t1"] + st["t2"] + st["t3"], "status": "ok"})
        except StepFailure as err:
            row["status"] = str(err)
        rows.append(row)
    return rows


def newton_level(p, tol=1e-13, max_it=8):
    p = np.array(p, dtype=float)
    log = []
    for _ in range(max_it):
        F = map_level(p) - p
        log.append(float(np.max(np.abs(F))))
        if log[-1] < tol:
            break
        J = central_jacobian(map_level, p, 1e-6)
        p = p + np.linalg.solve(J - np.eye(2), -F)
    return p, log


def fixed_point_report(z_root):
    p, log = newton_level([z_root, 0.0])
    z0, vz0 = float(p[0]), float(p[1])
    s = np.array([z0, vx_on_energy_level(z0, vz0), vz0])
    st = step(s, dense=True)
    T = st["t1"] + st["t2"] + st["t3"]
    J3 = variational_jacobian(s)
    J2 = level_jacobian_from_full(J3, z0, vz0)
    ev3 = eig_list(J3)
    ev2 = eig_list(J2)
    # finite-difference cross-checks of both Jacobians
    fd = {}
    for label, jac_fn, h in (("central_2nd_order", central_jacobian, FD_STEPS[0]),
                             ("central_4th_order", central_jacobian4, FD_STEPS[1])):
        F3 = jac_fn(map_full, s, h)
        F2 = jac_fn(map_level, p, h)
        fd[label] = {
            "h": h,
            "jacobian_full_3d_minus_variational_max_abs": float(np.max(np.abs(F3 - J3))),
            "jacobian_energy_level_2d_minus_variational_max_abs": float(np.max(np.abs(F2 - J2))),
            "multipliers_full_3d": eig_list(F3),
            "multipliers_energy_level_2d": eig_list(F2),
        }
    det = step_details(st)
    return {
        "z0_symmetry_root_brentq_m": z_root,
        "newton_on_energy_level": {"start": [z_root, 0.0], "residual_log": log},
        "apex_z0_m": z0,
        "apex_vx0_m_per_s": float(s[1]),
        "apex_vz0_m_per_s": vz0,
        "return_map_residual_full": [float(v) for v in st["s1"] - s],
        "step_period_s": T,
        "single_support_duration_s": st["t1"] + st["t3"],
        "single_support_split_s": {"midstance_to_touchdown": st["t1"],
                                   "liftoff_to_midstance": st["t3"]},
        "double_support_duration_s": st["t2"],
        "symmetric_instant_in_double_support_s": st["t_sym"],
        "step_length_m": st["xb"],
        "mean_speed_m_per_s": st["xb"] / T,
        **{k: v for k, v in det.items() if k != "energy"},
        "energy": det["energy"],
        "state_at_touchdown_frame_A": [float(v) for v in st["y_td"]],
        "state_at_liftoff_frame_A": [float(v) for v in st["y_lo"]],
        "post_liftoff_state_frame_B": [float(v) for v in st["y_lo_rel"]],
        "post_liftoff_note": "[x, z, vx, vz] at lift-off of A, x relative to the new stance foot B; "
                             "single support on B starts here, mid-stance follows after "
                             "liftoff_to_midstance seconds",
        "liftoff_leg_angle_deg": math.degrees(math.atan2(st["y_lo"][1], -st["y_lo"][0])),
        "multipliers_full_3d": ev3,
        "multipliers_full_3d_note": "eigenvalues of the Jacobian of the full return map in "
                                    "(z, vx, vz) on the section; one is 1 (energy conservation), "
                                    "the other two are the restricted ones",
        "multipliers_energy_level_2d": ev2,
        "multipliers_energy_level_2d_note": "eigenvalues of the Jacobian of the map "
                                            "(z, vz) -> (z', vz') with vx from E (chain rule "
                                            "from the full one); these decide stability",
        "jacobian_full_3d": J3.tolist(),
        "jacobian_energy_level_2d": J2.tolist(),
        "jacobian_method": "variational equations along the step, with the event-time terms "
                           "at touchdown, lift-off and mid-stance",
        "finite_difference_check": fd,
        "stable_on_energy_level": bool(max(e["abs"] for e in ev2) < 1.0),
        "_step": st,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  "spring_mass_walker.json"))
    ap.add_argument("--no-rk4", action="store_true", help="skip the fixed-step RK4 check")
    args = ap.parse_args()
    t_start = time.time()

    z_lo, z_hi = Z_TD + 1e-4, L0 - 1e-4
    rows = scan(z_lo, z_hi, N_GRID)
    roots = []
    for a, b in zip(rows, rows[1:]):
        if a["status"] == "ok" and b["status"] == "ok":
            ra, rb = a["symmetry_residual_vz"], b["symmetry_residual_vz"]
            if ra == 0.0:
                roots.append(a["z0"])
            elif ra * rb < 0.0:
                roots.append(brentq(symmetry_residual, a["z0"], b["z0"], xtol=1e-15, rtol=1e-15))
    fps = [fixed_point_report(z) for z in roots]

    report = {
        "model": "bipedal spring-mass walker, Geyer, Seyfarth & Blickhan 2006",
        "parameters": {"m_kg": M, "k_N_per_m": K, "l0_m": L0, "g_m_per_s2": G,
                       "angle_of_attack_deg": A0_DEG, "angle_of_attack_rad": A0,
                       "energy_J": E0, "touchdown_height_m": Z_TD,
                       "k_dimensionless": K * L0 / (M * G), "E_dimensionless": E0 / (M * G * L0)},
        "conventions": {
            "state": "[x, z, vx, vz]: x of the mass ahead of the single-support foot, z height [m, m/s]",
            "section": "mid-stance: single support, x rising through 0; section coordinates (z, vx, vz)",
            "step": "single support A -> touchdown of B (z falling through l0 sin a0, foot B at "
                    "x + l0 cos a0) -> double support -> lift-off of A (|mass - foot A| rising "
                    "through l0) -> relabel x -> x - x_B -> single support B -> mid-stance",
            "energy": "E = m (vx^2 + vz^2)/2 + m g z + sum over loaded legs k (l0 - L)^2 / 2",
            "fixed_point_condition": "symmetric walk: vz = 0 at mid-stance and at the instant of "
                                     "equal leg lengths in double support; polished by Newton on "
                                     "the energy-level map (z, vz) -> (z', vz')",
        },
        "integrator": {"method": "scipy solve_ivp DOP853, terminal events with direction",
                       "rtol": RTOL, "atol": ATOL, "t_max_per_phase_s": T_MAX},
        "versions": {"python": platform.python_version(), "numpy": np.__version__,
                     "scipy": scipy.__version__},
        "scan": {"z0_range_m": [z_lo, z_hi], "points": N_GRID,
                 "note": "apex (z0, vx0 from E, vz0 = 0); symmetry_residual_vz is vz at x = x_B/2 "
                         "in double support (its roots are the symmetric fixed points); "
                         "z1_minus_z0 and vz1 are the 1-D apex map's output",
                 "rows": rows},
        "number_of_fixed_points": len(fps),
    }
    for fp in fps:
        fp.pop("_step")
    report["fixed_points"] = fps

    if fps and not args.no_rk4:
        # cross-check the first fixed point found (the lowest apex height)
        main_fp = fps[0]
        st = step(np.array([main_fp["apex_z0_m"], main_fp["apex_vx0_m_per_s"],
                            main_fp["apex_vz0_m_per_s"]]))
        report["rk4_check"] = {"fixed_point_index": 0,
                               **rk4_check(main_fp["apex_z0_m"], st)}

    report["wall_time_s"] = round(time.time() - t_start, 2)
    print(f"spring_mass_walker.py: {report['wall_time_s']:.1f} s", file=sys.stderr)
    text = json.dumps(report, indent=2)
    print(text)
    with open(args.out, "w") as fh:
        fh.write(text + "\n")


if __name__ == "__main__":
    try:
        main()
    except StepFailure as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(1)
