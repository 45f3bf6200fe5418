#!/usr/bin/env python3
"""Pressure Poisson iterations and time under refinement: AMG against the geometric multigrid.

Usage:
  pressure_multigrid.py [--ranks N] [--cases abc3,abc4,...] [--steps N] [--tolerance T]
                        [--smoother-degree K]

Runs each case with 'fluid/linear solvers/pressure preconditioner = amg' and '= multigrid' on
the explicit-convection path (the same momentum solves in both, so the difference is the
pressure solve), 'pressure tolerance' = T (default 1e-8, the target of issue 26), and prints one
row per case and preconditioner: pressure DoFs, multigrid levels, pressure CG iterations per
step, the time of the projection solves per step (the pressure Poisson CG plus the pressure
mass CG of the divergence projection, the same in both), the whole step, and the velocity
error where the case has an exact solution.

Cases (the scenes of fluid_3d_speed.py at other refinements):
  abc3, abc4, abc5   periodic ABC flow box (no open boundary: the singular Poisson problem)
  abc40              the same box on 40^3 cells (5^3 coarse cells refined 3 times, 1.6e6 DoFs)
  dfg0, dfg1, dfg2   DFG 3D-1Z channel, Re 20 (traction-free outflow, curved cylinder)
  wom2, wom3, wom4   Womersley pipe slice (periodic along the axis, curved wall, singular)
"""

import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fluid_3d_speed as speed  # noqa: E402

ROOT = speed.ROOT


def scene(case, steps):
    if case == "abc40":
        # the 1.6e6-DoF case of fluid-benchmarks.md: 5^3 coarse cells, 3 refinements (40^3)
        text = scene("abc3", steps).replace(
            "set initial refinement = 3",
            "set subdivisions = 5, 5, 5\n    set initial refinement = 3")
        text = text.replace("set time step  = 0.0125", "set time step = 0.00625")
        return re.sub(r"set end time = [0-9.eE+-]+", "set end time = %g" % (0.00625 * steps),
                      text)
    kind, level = case[:-1], case[-1]
    if kind == "abc":
        text = speed.scene("abc" + level, steps)
        text = re.sub(r"set end time( *)= *[0-9.eE+-]+", "set end time = %g" % (0.0125 * steps),
                      text, count=1)
    elif kind == "dfg":
        # dt halves with the cell size (CFL 0.2-0.3 on the explicit path)
        dt = 0.01 / 2 ** int(level)
        text = speed.scene("dfg1z", steps).replace("set initial refinement = 1",
                                                   "set initial refinement = " + level)
        text = text.replace("set time step = 0.005", "set time step = %g" % dt)
        text = re.sub(r"set end time = [0-9.eE+-]+", "set end time = %g" % (dt * steps), text)
    elif kind == "wom":
        text = speed.scene("wom3", steps).replace("set initial refinement = 3",
                                                  "set initial refinement = " + level)
    else:
        raise SystemExit("unknown case " + case)
    return text


def settings(preconditioner, tolerance, degree):
    return ("\nsubsection fluid\n  subsection linear solvers\n"
            "    set pressure preconditioner = %s\n    set pressure tolerance = %g\n"
            "    set pressure smoother degree = %d\n  end\n"
            "  subsection time stepping\n    set convection = explicit\n  end\n"
            "  subsection output\n    set interval = 0\n  end\nend\n"
            % (preconditioner, tolerance, degree))


def run(text, name, ranks):
    exe = os.path.join(ROOT, "build", "valvefsi")
    summary, stdout = speed.run_scene(exe, text, os.path.join("/tmp", "pressure_multigrid", name),
                                      ranks)
    m = re.search(r"\| projection solves\s*\|\s*(\d+)\s*\|\s*([0-9.e+-]+)s", stdout)
    if m:
        summary["projection seconds"] = str(float(m.group(2)) / int(m.group(1)))
    m = re.search(r"pressure multigrid: (\d+) levels", stdout)
    if m:
        summary["levels"] = m.group(1)
    return summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--cases", default="abc3,abc4,abc5,dfg0,dfg1,dfg2,wom2,wom3,wom4")
    parser.add_argument("--steps", type=int, default=10)
    parser.add_argument("--tolerance", type=float, default=1e-8)
    parser.add_argument("--smoother-degree", type=int, default=5)
    parser.add_argument("--preconditioners", default="amg,multigrid")
    args = parser.parse_args()
    print("| case | preconditioner | pressure DoFs | levels | pressure its/step "
          "| projection solves [s/step] | step [s] | rel. velocity error |")
    print("|---|---|---|---|---|---|---|---|")
    sys.stdout.flush()
    for case in args.cases.split(","):
        text = scene(case, args.steps)
        for preconditioner in args.preconditioners.split(","):
            s = run(text + settings(preconditioner, args.tolerance, args.smoother_degree),
                    case + "_" + preconditioner, args.ranks)
            if "failed" in s and "steps" not in s:
                print("| %s | %s | failed: %s |" % (case, preconditioner, s["failed"]))
                continue
            steps = float(s.get("steps", "0")) or 1
            cells = [case, preconditioner, s.get("pressure dofs", "-"), s.get("levels", "-"),
                     "%.1f" % (float(s.get("pressure iterations", "0")) / steps),
                     "%.4f" % float(s.get("projection seconds", "nan")),
                     "%.3f" % float(s.get("wall time per step", "nan")),
                     s.get("relative_velocity_error", "-")]
            if "failed" in s:
                cells.append("failed: " + s["failed"])
            print("| " + " | ".join(cells) + " |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
