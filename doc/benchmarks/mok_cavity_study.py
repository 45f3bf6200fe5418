#!/usr/bin/env python3
"""Coupling schemes on Mok's cavity against the membrane's density (doc/fsi-benchmarks.md).

  mok_cavity_study.py [--end T] [--densities 500,100,...] [--schemes iqn-ils,aitken,...]
                      [--tolerance TOL] [--ranks N] [--out DIRECTORY] [--limit SECONDS]

Runs parameters/fsi/mok_cavity_slab.prm (through a wrapper that includes it) with each coupling
scheme and membrane density rho_s, mass ratio rho_s h / (rho_f L) = rho_s * 0.002, to t = T
(default 10 s, two lid periods: the stress test; 70 for the benchmark window), and prints one row
per run: mass ratio, scheme, status, coupling iterations per step (mean, largest), the midpoint
displacement at the end and the wall time. Status: ok; exit 3 (a step missed the coupling
tolerance in 'maximum iterations', the shell's Newton failed, or the run blew up); cut (stopped
after --limit wall seconds, default 1800). Schemes: explicit, 'constant relaxation 0.5' (any
omega after the name), aitken, iqn-ils. The runs' directories stay under --out (default
/tmp/mok_study) for doc/benchmarks/mok_cavity.py.

Runs build/valvefsi (Release) from the repository root with mpirun; no third-party modules.
"""
import argparse
import csv
import os
import signal
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXE = os.path.join(ROOT, "build", "valvefsi")
SCENE = os.path.join(ROOT, "parameters", "fsi", "mok_cavity_slab.prm")
THICKNESS, RHO_F, LENGTH = 0.002, 1.0, 1.0

parser = argparse.ArgumentParser()
parser.add_argument("--end", type=float, default=10.)
parser.add_argument("--densities", default="500,200,100,50,20,10,5")
parser.add_argument("--schemes", default="explicit,constant relaxation 0.5,aitken,iqn-ils")
parser.add_argument("--tolerance", type=float)
parser.add_argument("--ranks", type=int, default=2)
parser.add_argument("--out", default="/tmp/mok_study")
parser.add_argument("--limit", type=float, default=1800.,
                    help="wall seconds after which a run is stopped and counted as too slow")
args = parser.parse_args()

env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def wrapper(directory, density, scheme):
    lines = ["include " + SCENE, "set output directory = " + directory,
             "subsection fluid", "  subsection time stepping",
             "    set end time = %g" % args.end, "    set checkpoint interval = 100000",
             "  end", "  subsection output", "    set time interval = 1e9", "  end", "end",
             "subsection shell", "  set density = %g" % density, "end", "subsection fsi"]
    name, omega = scheme, None
    if scheme.startswith("constant relaxation"):
        name, omega = "constant relaxation", scheme.split()[-1]
    lines.append("  set coupling scheme = " + name)
    if args.tolerance:
        lines.append("  set tolerance = %g" % args.tolerance)
    if omega:
        lines += ["  subsection constant relaxation", "    set relaxation = " + omega, "  end"]
    lines.append("end")
    return "\n".join(lines) + "\n"


print("%8s %-26s %-8s %9s %5s %10s %8s" % ("mass", "scheme", "status", "its/step", "max",
                                           "mid_uy", "wall s"))
for density in [float(d) for d in args.densities.split(",")]:
    for scheme in [s.strip() for s in args.schemes.split(",")]:
        tag = "rho%g_%s" % (density, scheme.replace(" ", "_"))
        directory = os.path.join(args.out, tag)
        os.makedirs(directory, exist_ok=True)
        prm = os.path.join(directory, "scene.prm")
        with open(prm, "w") as f:
            f.write(wrapper(directory, density, scheme))
        start = time.time()
        with open(os.path.join(directory, "run.log"), "w") as log:
            job = subprocess.Popen(["mpirun", "-np", str(args.ranks), EXE, prm], stdout=log,
                                   stderr=subprocess.STDOUT, env=env, start_new_session=True)
            try:
                rc = job.wait(timeout=args.limit)
            except subprocess.TimeoutExpired:
                os.killpg(job.pid, signal.SIGTERM)
                job.wait()
                rc = -1
        wall = time.time() - start
        its, last = [], float("nan")
        try:
            with open(os.path.join(directory, "monitor.csv")) as f:
                rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
            its = [float(r["coupling_iterations"]) for r in rows if float(r["step"]) > 0]
            last = float(rows[-1]["mid_uy"])
            t_last = float(rows[-1]["time"])
        except (OSError, KeyError, ValueError, IndexError):
            t_last = 0.
        status = "ok" if rc == 0 else ("cut" if rc == -1 else "exit %d" % rc)
        if rc != 0:
            status += " t=%g" % t_last
        print("%8.3g %-26s %-8s %9.2f %5d %10.4f %8.0f" %
              (density * THICKNESS / (RHO_F * LENGTH), scheme, status,
               sum(its) / len(its) if its else float("nan"), max(its) if its else 0, last, wall),
              flush=True)
