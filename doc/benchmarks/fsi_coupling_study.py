#!/usr/bin/env python3
"""Coupling schemes against the structure's inertia (doc/fsi-benchmarks.md).

  fsi_coupling_study.py [scene] [inertias...]

Runs the hinged leaflet (default: tests/fsi_hinged_leaflet.prm, the coarse scene) with each
coupling scheme (explicit; constant relaxation 0.5 and 0.2; aitken; iqn-ils) and moments of
inertia from the scene's down to the lightest given (default 0.01 0.003 0.001 3e-4 1e-4),
and prints one row per run: reduced inertia I / (rho L^4), scheme, status (ok, or the exit
code), coupling iterations per step (mean, max), fluid solves, opening time (first time on
the upper stop) and wall time. A run is cut after 'limit' seconds (environment FSI_LIMIT,
default 900) and counted as failed.

Runs build/valvefsi (Release) from the repository root; no third-party Python modules.
"""
import csv
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXE = os.path.join(ROOT, "build", "valvefsi")
SCHEMES = [("explicit", ""),
           ("constant relaxation", "0.5"),
           ("constant relaxation", "0.2"),
           ("aitken", ""),
           ("iqn-ils", "")]
LIMIT = float(os.environ.get("FSI_LIMIT", "900"))
LEAFLET_LENGTH = 0.8
DENSITY = 1.0


def run(scene_text, inertia, scheme, omega, tag):
    out = os.path.join("/tmp", "fsi_study", tag)
    os.makedirs(out, exist_ok=True)
    text = re.sub(r"set moment of inertia = .*", "set moment of inertia = %g" % inertia, scene_text)
    text = re.sub(r"set coupling scheme = .*", "set coupling scheme = " + scheme, text)
    text = re.sub(r"set output directory = .*\n", "", text)
    text = re.sub(r"set test mode = .*\n", "", text)
    text += "\nset output directory = %s\n" % out
    if omega:
        text += ("subsection fsi\n  subsection constant relaxation\n    set relaxation = %s\n"
                 "  end\nend\n" % omega)
    prm = os.path.join(out, "scene.prm")
    with open(prm, "w") as f:
        f.write(text)
    start = time.time()
    try:
        code = subprocess.run([EXE, prm], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              timeout=LIMIT).returncode
    except subprocess.TimeoutExpired:
        code = "timeout"
    wall = time.time() - start
    rows = []
    monitor = os.path.join(out, "monitor.csv")
    if os.path.exists(monitor):
        with open(monitor) as f:
            rows = list(csv.DictReader(f))
    return code, wall, rows


def main():
    args = sys.argv[1:]
    scene = os.path.join(ROOT, "tests", "fsi_hinged_leaflet.prm")
    if args and not re.match(r"^[0-9.eE+-]+$", args[0]):
        scene = args.pop(0)
    inertias = [float(a) for a in args] or [0.01, 0.003, 0.001, 3e-4, 1e-4]
    with open(scene) as f:
        scene_text = f.read()
    print("| I / (rho L^4) | scheme | status | iterations/step (mean, max) | open at t "
          "| wall [s] |")
    print("|---|---|---|---|---|---|")
    for inertia in inertias:
        for scheme, omega in SCHEMES:
            name = scheme + (" " + omega if omega else "")
            tag = "I%g_%s" % (inertia, name.replace(" ", "_"))
            code, wall, rows = run(scene_text, inertia, scheme, omega, tag)
            its = [float(r["coupling_iterations"]) for r in rows[1:]]
            open_at = next((r["time"] for r in rows if abs(float(r["angle_leaflet"]) + 20) < 1e-9),
                           "-")
            status = "ok" if code == 0 else "exit %s at t = %s" % (code, rows[-1]["time"] if rows else 0)
            print("| %.3g | %s | %s | %s | %s | %.0f |" %
                  (inertia / (DENSITY * LEAFLET_LENGTH ** 4), name, status,
                   "%.2f, %d" % (sum(its) / len(its), max(its)) if its else "-", open_at, wall),
                  flush=True)


if __name__ == "__main__":
    main()
