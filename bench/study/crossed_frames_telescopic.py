#!/usr/bin/env python3
"""The telescopic crossed-frames walker over slope and spoke stiffness (issue 9's study).

For each slope phi and stiffness k (eta = 0.2 N m s/rad, r = 0.3 m, the model file's other
values) and each spoke damping (c = 0, the model's default, and c at a damping ratio zeta of the
hub bouncing on one spoke, c = 2 zeta sqrt(2 m k)), it asks `walker cycle` for a period-1 gait of
the model's sequence (double support -> rear lift-off -> single support -> touchdown), started
from the rigid walker's gait at the same slope (`walker cycle crossed_frames --set phi=...`) put
on the telescopic section: the front spoke compressed by the static load, turning about its tip,
the rear spoke at rest length with its tip on the ground. Where no cycle is found it runs
`walker simulate` from that start and reports the event that ends the sequence. It also follows
the rigid limit (k large at a fixed damping ratio) and prints markdown tables for
docs/reproduction.md and one JSON object (--json). The gait tables hold the tips whatever their
force (`--bilateral`); the first table asks the same with the model's own ground, which only
pushes, and names the contact that would have to pull.

Run after `cargo build --release` (from any folder: the tool is found from this file's place):
    python3 bench/study/crossed_frames_telescopic.py [--json OUT.json]
"""

import argparse
import json
import math
import re
import os
import subprocess
import sys

# The repository's release build, two folders up from this file (bench/study/).
WALKER = os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "..", "target", "release", "walker"
)
MODEL = "crossed_frames_telescopic"
M, L = 1.0, 1.0  # kg, m: the model file's defaults (m, l)
G = 9.81
SLOPES = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3]
STIFFNESS = [20000.0, 10000.0, 5000.0, 2000.0, 1000.0]


def run(args):
    """Runs the walker tool; returns (exit code, stdout, stderr)."""
    p = subprocess.run([WALKER] + args, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def rigid(phi):
    """The rigid walker's period-1 gait at slope phi (walker cycle crossed_frames --json)."""
    code, out, err = run(["cycle", "crossed_frames", "--set", f"phi={phi}", "--json"])
    if code != 0:
        raise SystemExit(f"rigid cycle at phi {phi}: {err}")
    return json.loads(out)


def start(rig, phi, k):
    """The rigid gait's post-impact state on the telescopic section (just after the rear spoke's
    lift-off): the front spoke, angle theta1, compressed by the static load along it less the
    centripetal part, 2 m (g cos(theta1 + ...) - l theta1'^2) / k, the hub turning about the tip;
    the rear spoke's tip on the ground at rest length (theta2 from the hub's height)."""
    s = rig["section"]
    t1, w1, w2 = s["theta1"], s["theta1_dot"], s["theta2_dot"]
    length = L - (2 * M * G * math.cos(t1) * math.cos(phi) - 2 * M * L * w1 ** 2) / k
    x, z = length * math.sin(t1), length * math.cos(t1)
    t2 = math.acos(z / L) - math.pi / 2
    v = dict(x=x, z=z, theta1=t1, theta2=t2, a2=0.0, x_dot=length * w1 * math.cos(t1),
             z_dot=-length * w1 * math.sin(t1), theta1_dot=w1, theta2_dot=w2)
    return ",".join(f"{n}={val!r}" for n, val in v.items())


def study(phi, k, c, rig):
    """One point: the cycle's numbers, or why there is none."""
    sets = ["--set", f"phi={phi}", "--set", f"k={k}", "--set", f"c={c}"]
    guess = start(rig, phi, k)
    code, out, err = run(["cycle", MODEL, *sets, "--guess", guess, "--json", "--bilateral"])
    point = dict(phi=phi, k=k, c=c)
    if code == 0:
        d = json.loads(out)
        spokes = {s["name"]: s for s in d.get("spokes", [])}
        durations = {p["name"]: p["duration"] for p in d["phases"]}
        mods = sorted((abs(complex(m["re"], m["im"])) for m in d["multipliers"]), reverse=True)
        point.update(
            found=True, period=d["step_period"], single=durations.get("single"),
            double=durations.get("double"), alpha=d["descriptors"]["alpha"], speed=d["speed"],
            max_compression=max(s["max_compression"] for s in d["springs"]),
            min_normal={n: s["min_normal_force"]["value"] for n, s in spokes.items()},
            max_friction={n: s["max_friction_ratio"]["value"] for n, s in spokes.items()},
            multipliers=d["multipliers"], largest=mods[0], stable=d["stable"])
        return point
    code, out, _ = run(["simulate", MODEL, *sets, "--init", guess, "--steps", "20", "--json",
                        "--bilateral"])
    why = json.loads(out)["outcome"] if code in (0, 1) and out.strip() else {"kind": "error"}
    point.update(found=False, error=err.strip().splitlines()[-1] if err.strip() else "",
                 outcome=why)
    return point


def towards_undamped(phi, k, rig, factor=0.9):
    """Continuation of the critically damped gait towards c = 0: c shrinks by `factor` at each
    point, each search starting from the previous cycle; returns the smallest c with a gait, its
    numbers, and what ends the branch at the next c."""
    guess, c, last = start(rig, phi, k), damping(k, 1.0), None
    while c > 1e-3:
        sets = ["--set", f"phi={phi}", "--set", f"k={k}", "--set", f"c={c}"]
        code, out, err = run(["cycle", MODEL, *sets, "--guess", guess, "--json", "--bilateral"])
        if code != 0:
            return dict(phi=phi, k=k, last=last, next_c=c, why=err.strip().splitlines()[-1])
        d = json.loads(out)
        guess = ",".join(f"{n}={v!r}" for n, v in d["section"].items())
        last = dict(c=c, period=d["step_period"], alpha=d["descriptors"]["alpha"],
                    largest=max(abs(complex(m["re"], m["im"])) for m in d["multipliers"]))
        c *= factor
    return dict(phi=phi, k=k, last=last, next_c=0.0, why="reached c = 0")


def pushing(phi, k, c, rig):
    """One point with the model's own ground, which only pushes: a gait, or the contact that
    would have to pull, and when."""
    sets = ["--set", f"phi={phi}", "--set", f"k={k}", "--set", f"c={c}"]
    code, out, err = run(["cycle", MODEL, *sets, "--guess", start(rig, phi, k), "--json"])
    if code == 0:
        return dict(phi=phi, k=k, c=c, found=True)
    line = err.strip().splitlines()[-1] if err.strip() else ""
    m = re.search(r"pull on contact `(\w+)` in step (\d+) at t = ([\d.]+) s", line)
    f = re.search(r"fall `(\w+)` in step (\d+) at t = ([\d.]+) s", line)
    if m:
        why = f"ground_pulls {m.group(1)} (step {m.group(2)} at {float(m.group(3)):.4f} s)"
    elif f:
        why = f"fall {f.group(1)} (step {f.group(2)} at {float(f.group(3)):.4f} s)"
    else:
        why = short_why(line)
    return dict(phi=phi, k=k, c=c, found=False, why=why)


def damping(k, zeta):
    """c = 2 zeta sqrt(2 m k) [N s/m]: zeta of the hub (mass 2 m) bouncing on one spoke."""
    return 2 * zeta * math.sqrt(2 * M * k)


def why(p):
    o = p["outcome"]
    name = o.get("fall") or o.get("contact") or ""
    at = f" at {o['t']:.4f} s" if "t" in o else ""
    return f"{o.get('kind')} {name} (step {o.get('step')}{at})".replace("  ", " ")


def matrix(points):
    """Where no point has a gait: slope by stiffness, each cell the event that ends the run."""
    ks = sorted({p["k"] for p in points}, reverse=True)
    rows = ["| phi \\ k [N/m] | " + " | ".join(f"{k:.0f}" for k in ks) + " |",
            "|---|" + "---|" * len(ks)]
    for phi in sorted({p["phi"] for p in points}):
        cells = [why(p) if not p["found"] else "gait"
                 for k in ks for p in points if p["phi"] == phi and p["k"] == k]
        rows.append(f"| {phi} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def rigid_table(rigids):
    rows = ["| phi | T [s] | alpha [rad] | speed [m/s] | min normal force [N] | largest abs multiplier |",
            "|---|---|---|---|---|---|"]
    for phi, r in rigids.items():
        mods = max(abs(complex(m["re"], m["im"])) for m in r["multipliers"])
        rows.append(f"| {phi} | {r['step_period']:.5f} | {r['descriptors']['alpha']:.5f} "
                    f"| {r['speed']:.4f} | {r['min_normal_force']['value']:.3f} | {mods:.4f} |")
    return "\n".join(rows)


def running(phi, k, rig, c=0.0):
    """The running variant with spoke damping c [N s/m] from the rigid gait at rest length (the
    front spoke just touched down): a cycle, or why not."""
    s = rig["section"]
    t1, t2, w1, w2 = s["theta1"], s["theta2"], s["theta1_dot"], s["theta2_dot"]
    v = dict(x=L * math.sin(t1), z=L * math.cos(t1), theta1=t1, theta2=t2,
             x_dot=L * w1 * math.cos(t1), z_dot=-L * w1 * math.sin(t1), theta1_dot=w1,
             theta2_dot=w2)
    guess = ",".join(f"{n}={val!r}" for n, val in v.items())
    code, out, err = run(["cycle", MODEL + "_running", "--set", f"phi={phi}", "--set", f"k={k}",
                          "--set", f"c={c}", "--guess", guess, "--json", "--bilateral"])
    if code == 0:
        d = json.loads(out)
        durations = {p["name"]: p["duration"] for p in d["phases"]}
        return dict(phi=phi, k=k, c=c, found=True, period=d["step_period"],
                    single=durations.get("single"), flight=durations.get("flight"),
                    speed=d["speed"], alpha=d["descriptors"]["alpha"],
                    theta1_dot=d["section"]["theta1_dot"],
                    min_normal=d["min_normal_force"]["value"],
                    largest=max(abs(complex(m["re"], m["im"])) for m in d["multipliers"]),
                    stable=d["stable"])
    return dict(phi=phi, k=k, c=c, found=False, why=err.strip().splitlines()[-1])


def short_why(why):
    """A failed running search's reason, shortened for a table cell."""
    m = re.search(r"contact `(\w+)` reached the ground in step 0 at t = ([\d.]+) s", why)
    if m:
        t = float(m.group(2))
        return (f"frame2_tip0 lands before take-off ({t:.3f} s)" if m.group(1) == "frame2_tip0"
                else f"{m.group(1)} lands again ({t:.3f} s)")
    m = re.search(r"residual ([\d.e+-]+) after (\d+) iterations", why)
    if m:
        return f"Newton: residual {m.group(1)} after {m.group(2)} iterations"
    if "pull on the new stance contact" in why:
        return "impulse_pulls"
    return why.replace("|", "/")


def table(points, rigids):
    rows = ["| phi | k [N/m] | c [N s/m] | gait | T [s] | single / double [s] | alpha [rad] "
            "| speed [m/s] | max compression [m] | min normal force front / rear [N] "
            "| max friction ratio front | largest abs multiplier | stable |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for p in points:
        r = rigids[p["phi"]]
        if p["found"]:
            mn = p["min_normal"]
            rows.append(
                f"| {p['phi']} | {p['k']:.0f} | {p['c']:.1f} | yes | {p['period']:.5f} "
                f"(rigid {r['step_period']:.5f}) | {p['single']:.5f} / {p['double']:.6f} "
                f"| {p['alpha']:.5f} (rigid {r['descriptors']['alpha']:.5f}) | {p['speed']:.4f} "
                f"| {p['max_compression']:.5f} | {mn.get('front', float('nan')):.3f} / "
                f"{mn.get('rear', float('nan')):.3f} | {p['max_friction'].get('front', float('nan')):.3f} "
                f"| {p['largest']:.4f} | {p['stable']} |")
        else:
            rows.append(f"| {p['phi']} | {p['k']:.0f} | {p['c']:.1f} | no: {why(p)} "
                        "| | | | | | | | | |")
    return "\n".join(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="write every point as JSON here")
    ap.add_argument("--zeta", type=float, default=1.0, help="damping ratio of the damped study")
    a = ap.parse_args()
    rigids = {phi: rigid(phi) for phi in SLOPES}
    out = {"undamped": [], "damped": [], "rigid_limit": [], "rigid": rigids}
    for phi in SLOPES:
        for k in STIFFNESS:
            out["undamped"].append(study(phi, k, 0.0, rigids[phi]))
            out["damped"].append(study(phi, k, damping(k, a.zeta), rigids[phi]))
            print(f"phi {phi} k {k}: undamped {out['undamped'][-1]['found']}, "
                  f"damped {out['damped'][-1]['found']}", file=sys.stderr)
    out["pushing"] = [pushing(phi, k, c, rigids[phi]) for phi in SLOPES for k in STIFFNESS
                      for c in (0.0, damping(k, a.zeta))]
    for k in [1e3, 1e4, 1e5, 1e6]:
        out["rigid_limit"].append(study(0.2, k, damping(k, a.zeta), rigids[0.2]))
    out["towards_undamped"] = [towards_undamped(phi, k, rigids[phi])
                                for phi, k in [(0.2, 10000.0), (0.25, 2000.0), (0.3, 1000.0)]]
    out["running"] = [running(phi, k, rigids.get(phi) or rigid(phi), damping(k, zeta))
                      for zeta in [0.0, 0.3, 1.0] for phi in [0.2, 0.3, 0.4, 0.5]
                      for k in [20000.0, 5000.0, 1000.0]]
    print("## The model's own ground, which only pushes (no --bilateral)\n")
    ks = STIFFNESS
    print("| phi \\ k [N/m] | " + " | ".join(f"{k:.0f} (c 0 / zeta {a.zeta})" for k in ks) + " |")
    print("|---|" + "---|" * len(ks))
    for phi in SLOPES:
        cells = []
        for k in ks:
            two = [p for p in out["pushing"] if p["phi"] == phi and p["k"] == k]
            cells.append(" / ".join("gait" if p["found"] else p["why"] for p in two))
        print(f"| {phi} | " + " | ".join(cells) + " |")
    print()
    print("## The rigid walker (models/crossed_frames.toml)\n")
    print(rigid_table(rigids))
    print()
    print("## Undamped spokes (c = 0)\n")
    if any(p["found"] for p in out["undamped"]):
        print(table(out["undamped"], rigids))
    else:
        print(matrix(out["undamped"]))
    print(f"\n## Damped spokes (zeta = {a.zeta})\n")
    print(table(out["damped"], rigids))
    print(f"\n## Rigid limit at phi = 0.2 (zeta = {a.zeta})\n")
    print(table(out["rigid_limit"], rigids))
    print("\n## Continuing the damped gait towards c = 0\n")
    print("| phi | k [N/m] | smallest c with a gait [N s/m] | its T [s], alpha [rad], largest abs multiplier "
          "| at the next c |\n|---|---|---|---|---|")
    for p in out["towards_undamped"]:
        last = p["last"]
        print(f"| {p['phi']} | {p['k']:.0f} | {last['c']:.2f} | {last['period']:.5f}, "
              f"{last['alpha']:.5f}, {last['largest']:.4f} | c {p['next_c']:.2f}: "
              f"{p['why'].replace('|', '/')} |")
    print("\n## Running (models/crossed_frames_telescopic_running.toml, c = 0)\n")
    print("| phi | k [N/m] | cycle |\n|---|---|---|")
    for p in (p for p in out["running"] if p["c"] == 0.0):
        what = (f"yes: T {p['period']:.5f} s, stable {p['stable']}" if p["found"]
                else p["why"].replace("|", "/"))
        print(f"| {p['phi']} | {p['k']:.0f} | {what} |")
    print("\n## Running with damped spokes (zeta 0.3 and 1)\n")
    print("| phi | k [N/m] | zeta (c [N s/m]) | gait | T [s] | single / flight [s] | speed [m/s] "
          "| alpha [rad] | min normal force [N] | largest abs multiplier | stable |"
          "\n|---|---|---|---|---|---|---|---|---|---|---|")
    for p in (p for p in out["running"] if p["c"] > 0.0):
        zeta = p["c"] / damping(p["k"], 1.0)
        head = f"| {p['phi']} | {p['k']:.0f} | {zeta:.1f} ({p['c']:.1f}) |"
        if p["found"]:
            print(f"{head} yes | {p['period']:.5f} | {p['single']:.5f} / {p['flight']:.5f} "
                  f"| {p['speed']:.3f} | {p['alpha']:.5f} | {p['min_normal']:.3f} "
                  f"| {p['largest']:.4f} | {p['stable']} |")
        else:
            print(f"{head} no: {short_why(p['why'])} | | | | | | | |")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
