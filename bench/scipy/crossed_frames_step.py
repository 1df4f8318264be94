#!/usr/bin/env python3
"""SciPy baseline for `walker-bench step`: one step of the crossed-frames walker with
scipy.integrate.solve_ivp (DOP853), as a researcher would write it today.

The model is written here in closed form from the paper (F. Asano, eq. 3-4), independently of the
project's derivation: two frames on one hub, stance spoke angle theta1 and swing frame angle theta2
[rad] from the slope normal, masses at the hub,

    (I + 2 m l^2) theta1'' = 2 m g l sin(theta1 + phi) - eta (theta1' - theta2')
    I theta2''             = eta (theta1' - theta2')

(m [kg], l [m], I [kg m^2], g [m/s^2], slope phi [rad], hip viscosity eta [N m s/rad]). The step
ends at heel strike, one terminal event: the tip of the frame-2 spoke below the hub reaches the
slope, z = l cos(theta1) - l cos(theta2) falling through 0 [m]. The right-hand side is a plain
Python function of floats (the fastest form for solve_ivp with a 4-state system); the event's
root is located by SciPy itself (brentq on the dense output, to about 4 machine epsilons).

Input: one JSON object on argv[1] with "m", "l", "I", "g", "phi", "eta", "x0" (post-impact state
[theta1, theta2, theta1_dot, theta2_dot]), "rtols" (list), "atol". It first prints one JSON line,
{"scipy": version, "runs": [{"rtol", "nfev", "t_strike", "pre" (state at the strike)}]}, then
serves timing rounds so that the caller can alternate them with its own (both then see the
machine in the same state, which drifts over seconds): each line read from stdin,
{"run": k, "seconds": s}, times the step at rtols[k] for at least s CPU seconds (and at least
three steps; after 10 ms of steps not timed, which warm the caches) and is answered with one line {"cpu_s": CPU seconds per step (time.process_time),
"repeats": steps timed}. It ends at the end of its input.
"""

import json
import math
import sys
import time

import scipy
from scipy.integrate import solve_ivp


def main():
    a = json.loads(sys.argv[1])
    m, l, inertia, g, phi, eta = (a[k] for k in ("m", "l", "I", "g", "phi", "eta"))
    stance = inertia + 2.0 * m * l * l

    def rhs(_t, y):
        th1, _th2, w1, w2 = y
        u = -eta * (w1 - w2)
        return [w1, w2, (2.0 * m * g * l * math.sin(th1 + phi) + u) / stance, -u / inertia]

    def strike(_t, y):
        return l * math.cos(y[0]) - l * math.cos(y[1])

    strike.terminal = True
    strike.direction = -1.0

    steps = {}
    runs = []
    for k, rtol in enumerate(a["rtols"]):
        def step(rtol=rtol):
            return solve_ivp(rhs, (0.0, 10.0), a["x0"], method="DOP853", rtol=rtol,
                             atol=a["atol"], events=strike)

        sol = step()
        if sol.status != 1 or len(sol.t_events[0]) != 1:
            print(json.dumps({"error": f"no heel strike at rtol {rtol}: {sol.message}"}))
            sys.exit(1)
        steps[k] = step
        runs.append({
            "rtol": rtol,
            "nfev": int(sol.nfev),
            "t_strike": float(sol.t_events[0][0]),
            "pre": [float(v) for v in sol.y_events[0][0]],
        })
    print(json.dumps({"scipy": scipy.__version__, "runs": runs}), flush=True)
    for line in sys.stdin:
        ask = json.loads(line)
        step, seconds = steps[ask["run"]], ask["seconds"]
        # Untimed steps first for 10 ms, as the Rust side sizes its batches before each round:
        # both rounds then start with the caches warm (the other side ran in between).
        t0 = time.process_time()
        while time.process_time() - t0 < 0.01:
            step()
        n, t0 = 0, time.process_time()
        while True:
            step()
            n += 1
            elapsed = time.process_time() - t0
            if elapsed >= seconds and n >= 3:
                break
        print(json.dumps({"cpu_s": elapsed / n, "repeats": n}), flush=True)


if __name__ == "__main__":
    main()
