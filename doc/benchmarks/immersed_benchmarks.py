#!/usr/bin/env python3
"""Benchmarks of the immersed-boundary layer (doc/immersed-benchmarks.md).

  immersed_benchmarks.py dfg [levels...]      DFG 2D-1: the immersed cylinder at band levels
                                              (default 3 4 5) next to the body-fitted solver at
                                              refinements 1 2 3; prints c_D, c_L, dp, their
                                              errors, DoFs, steps, iterations and wall time.
  immersed_benchmarks.py forces monitor.csv   Oscillating cylinder: fits Morison's drag and
                                              added-mass coefficients to Fx_cylinder over the
                                              last two periods and measures the high-frequency
                                              content of the force (above 10 f).

Runs build/valvefsi (Release) from the repository root; no third-party Python modules.
"""
import csv
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXE = os.path.join(ROOT, "build", "valvefsi")
REF = {"c_D": 5.57953523384, "c_L": 0.010618948146, "dp": 0.11752016697}


def run_scene(text, name):
    """Writes the scene, runs it, returns summary.txt as a dict."""
    out = os.path.join("/tmp", "immersed_bench", name)
    os.makedirs(out, exist_ok=True)
    prm = os.path.join(out, name + ".prm")
    with open(prm, "w") as f:
        f.write(text.replace("set problem   = fluid",
                             "set problem   = fluid\nset output directory = " + out, 1))
    subprocess.run([EXE, prm], check=True, stdout=subprocess.DEVNULL)
    summary = {}
    with open(os.path.join(out, "summary.txt")) as f:
        for line in f:
            key, _, value = line.rstrip("\n").rpartition(" ")
            summary[key] = value
    return summary


def dfg(levels):
    rows = []
    with open(os.path.join(ROOT, "parameters", "immersed", "dfg_2d_1_immersed.prm")) as f:
        immersed = f.read()
    for level in levels:
        dt = 0.01 * 2.0 ** (5 - level) if level >= 5 else 0.01
        text = immersed.replace("set level = 5", "set level = %d" % level)
        text = text.replace("set time step              = 0.01",
                            "set time step              = %g" % dt)
        s = run_scene(text, "immersed_level_%d" % level)
        rows.append(("immersed, band level %d" % level, s, "dp_cylinder"))
    with open(os.path.join(ROOT, "parameters", "fluid", "dfg_2d_1.prm")) as f:
        fitted = f.read()
    for refinement in (1, 2, 3):
        text = fitted.replace("set initial refinement = 3",
                              "set initial refinement = %d" % refinement)
        s = run_scene(text, "body_fitted_%d" % refinement)
        rows.append(("body-fitted, refinement %d" % refinement, s, "dp"))
    print("| run | velocity DoFs | steps | c_D (error) | c_L | dp (error) | momentum its/step "
          "| wall s |")
    print("|---|---|---|---|---|---|---|---|")
    for label, s, dp_key in rows:
        steps = int(s["steps"])
        cd, cl, dp = float(s["c_D"]), float(s["c_L"]), float(s[dp_key])
        print("| %s | %s | %d | %.5f (%+.2f %%) | %.5f | %.5f (%+.2f %%) | %.1f | %s |" % (
            label, s["velocity dofs"], steps, cd, 100 * (cd / REF["c_D"] - 1), cl, dp,
            100 * (dp / REF["dp"] - 1), float(s["momentum iterations"]) / max(steps, 1),
            s["wall time"]))


def forces(path, f=0.2, um=1.0, d=1.0, rho=1.0):
    with open(path) as fh:
        table = list(csv.DictReader(fh))
    t = [float(r["time"]) for r in table]
    fx = [float(r["Fx_cylinder"]) for r in table]
    period = 1.0 / f
    start = t[-1] - 2 * period
    sel = [i for i in range(len(t)) if t[i] > start + 1e-9]
    w = 2 * math.pi * f
    # body velocity u = -U_m cos(w t), acceleration a = U_m w sin(w t); Morison for a body in
    # fluid at rest: F = -(1/2 rho D C_d |u| u + rho (pi D^2 / 4) C_a a)
    a11 = a12 = a22 = b1 = b2 = 0.0
    for i in sel:
        u = -um * math.cos(w * t[i])
        a = um * w * math.sin(w * t[i])
        p = -0.5 * rho * d * abs(u) * u
        q = -rho * math.pi * d * d / 4 * a
        a11 += p * p
        a12 += p * q
        a22 += q * q
        b1 += p * fx[i]
        b2 += q * fx[i]
    det = a11 * a22 - a12 * a12
    cd = (b1 * a22 - b2 * a12) / det
    ca = (a11 * b2 - a12 * b1) / det
    # spectrum over the window (uniform samples assumed)
    n = len(sel)
    x = [fx[i] for i in sel]
    mean = sum(x) / n
    dt = (t[sel[-1]] - t[sel[0]]) / (n - 1)
    total = high = 0.0
    for k in range(1, n // 2):
        re = sum((x[j] - mean) * math.cos(2 * math.pi * k * j / n) for j in range(n))
        im = sum((x[j] - mean) * math.sin(2 * math.pi * k * j / n) for j in range(n))
        power = re * re + im * im
        total += power
        if k / (n * dt) > 10 * f:
            high += power
    peak = max(abs(v) for v in x)
    scale = 0.5 * rho * um * um * d
    print("window t = %.3f .. %.3f (%d samples)" % (t[sel[0]], t[sel[-1]], n))
    print("Morison fit: C_d = %.3f, C_a = %.3f" % (cd, ca))
    print("peak |Fx| = %.4f (coefficient %.3f)" % (peak, peak / scale))
    print("high-frequency content (> 10 f): %.2f %% of the force's rms" %
          (100 * math.sqrt(high / total)))


if __name__ == "__main__":
    if len(sys.argv) >= 2 and sys.argv[1] == "dfg":
        dfg([int(v) for v in sys.argv[2:]] or [3, 4, 5])
    elif len(sys.argv) == 3 and sys.argv[1] == "forces":
        forces(sys.argv[2])
    else:
        print(__doc__)
        sys.exit(1)
