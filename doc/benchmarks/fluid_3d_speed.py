#!/usr/bin/env python3
"""3D fluid speed (issue 26): time per step, iterations, memory and error per path.

  fluid_3d_speed.py [--ranks N] [--cases abc3,abc4,dfg1z,...] [--old REV] [--steps N]

Paths (fluid/time stepping/convection and the momentum preconditioner):
  implicit/ilu     the Oseen matrix assembled every step, ILU rebuilt every 10 steps
                   (the default, the matrix-based implicit path)
  explicit/jacobi  IMEX: constant operator a0/dt M + nu K assembled once, CG + Jacobi
  explicit/ilu     IMEX with CG + ILU (built once)
With --old REV the commit REV (e.g. 713ac48, the state issue 26 measured) is exported with
'git archive' into /tmp/valvefsi-REV, built (Release, -j2, ccache if present) and run on the
same scenes with its default (implicit) path in the same call.

Cases:
  abc3, abc4, abc5  parameters/fluid/abc_flow_3d.prm at refinements 3, 4, 5 (exact solution:
                    the error is the relative L2 velocity error at t = 1)
  dfg1z             parameters/fluid/dfg_3d_1z.prm at refinement 1 (94 248 velocity DoFs),
                    BDF2, dt = 0.005, a fixed number of steps from rest (time per step)
  dfg2z             the same at Re 100 (DFG 3D-2Z, Um = 2.25), started impulsively
  wom3, wom4        parameters/fluid/womersley_pipe.prm at refinement 3 or 4 (exact solution,
                    curved pipe, periodic), dt = 0.01 from the exact state, --steps steps

Columns: velocity DoFs; steps; s/step (wall time per step after the second, i.e. without
setup and the first preconditioners); momentum and pressure iterations per step; relative
velocity error (abc); peak resident memory of all ranks and per DoF; one product with the
momentum matrix [ms] and the step's cost in such products. Runs build/valvefsi from the
repository root; prints a Markdown table.
"""
import argparse
import re
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1", OMP_NUM_THREADS="1")

PATHS = {
    "implicit/ilu": ("implicit", "ilu"),
    "explicit/jacobi": ("explicit", "jacobi"),
    "explicit/ilu": ("explicit", "ilu"),
}


def scene(case, steps):
    """The scene text of a case (no path-specific settings)."""
    if case.startswith("abc"):
        with open(os.path.join(ROOT, "parameters", "fluid", "abc_flow_3d.prm")) as f:
            text = f.read()
        return text.replace("set initial refinement = 4",
                            "set initial refinement = " + case[3:])
    if case == "dfg1z":
        with open(os.path.join(ROOT, "parameters", "fluid", "dfg_3d_1z.prm")) as f:
            text = f.read()
        text = text.replace("set scheme                 = bdf1", "set scheme = bdf2")
        text = text.replace("set time step              = 0.1", "set time step = 0.005")
        text = text.replace("set end time               = 60",
                            "set end time = %g" % (0.005 * steps))
        text = text.replace("set values = c_D : 6.18533 : 0.01", "set values =")
        return text
    if case == "dfg2z":
        # DFG 3D-2Z: the same channel at Re 100 (Um = 2.25, steady inflow, periodic shedding
        # once developed), started impulsively; a fixed number of steps (time per step)
        return scene("dfg1z", steps).replace("Um = 0.45", "Um = 2.25")
    if case.startswith("wom"):
        # the Womersley pipe (exact solution, curved mapping, periodic slice) at refinement
        # 3 or 4, dt = 0.01 from the exact state, 'steps' steps (error at their end)
        with open(os.path.join(ROOT, "parameters", "fluid", "womersley_pipe.prm")) as f:
            text = f.read()
        text = text.replace("set initial refinement = 3", "set initial refinement = " + case[3:])
        text = text.replace("set end time  = 1", "set end time = %g" % (0.01 * steps))
        return text.replace("set values = max(max_velocity_error) : 0 : 0.01", "set values =")
    raise SystemExit("unknown case " + case)


def with_path(text, path, old):
    """Adds the path's settings (the old binary knows neither: its default path only)."""
    convection, preconditioner = PATHS[path]
    text = text.replace("set convection = explicit", "")
    text = text.replace("set momentum preconditioner = jacobi", "")
    text = text.replace("set momentum preconditioner = ilu", "")
    extra = "subsection fluid\n  subsection linear solvers\n" \
            "    set momentum preconditioner = %s\n  end\n" % preconditioner
    if not old:
        extra += "  subsection time stepping\n    set convection = %s\n  end\n" % convection
    extra += "  subsection output\n    set interval = 0\n  end\nend\n"
    return text + "\n" + extra


def run(exe, text, name, ranks):
    """Runs a scene in /tmp/fluid_3d_speed/name: its summary.txt as a dict ('failed' if so)."""
    return run_scene(exe, text, os.path.join("/tmp", "fluid_3d_speed", name), ranks)[0]


def run_scene(exe, text, out, ranks):
    """The summary of a run in the directory out, and the run's standard output."""
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    prm = os.path.join(out, "scene.prm")
    with open(prm, "w") as f:
        f.write(text.replace("set problem   = fluid",
                             "set problem   = fluid\nset output directory = " + out, 1))
    command = ["mpirun", "-np", str(ranks), exe, prm] if ranks > 1 else [exe, prm]
    result = subprocess.run(command, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    summary = {}
    try:
        with open(os.path.join(out, "summary.txt")) as f:
            for line in f:
                key, _, value = line.rstrip("\n").rpartition(" ")
                summary[key] = value
    except OSError:
        pass
    if result.returncode != 0:
        lines = result.stdout.strip().splitlines()
        failed = [l for l in lines if "failed" in l and "valvefsi" in l]
        summary["failed"] = (failed[0] if failed else lines[-1])[:200]
    return summary, result.stdout


def first_run_wall(exe, text, name, ranks, steps):
    """Per-step time of a binary without 'wall time per step': two runs, N and 2N steps."""
    a = run(exe, text, name + "_n", ranks)
    doubled = re.sub(r"set end time( *)= *([0-9.eE+-]+)",
                     lambda m: "set end time = %g" % (2 * float(m.group(2))), text)
    b = run(exe, doubled, name + "_2n", ranks)
    try:
        n_a, n_b = int(a["steps"]), int(b["steps"])
        a["wall time per step"] = str((float(b["wall time"]) - float(a["wall time"])) /
                                      (n_b - n_a))
    except (KeyError, ValueError, ZeroDivisionError):
        pass
    return a  # the error and memory of the N-step run, the time per step of the difference


def build_old(revision):
    work = "/tmp/valvefsi-" + revision
    exe = os.path.join(work, "build", "valvefsi")
    if os.path.exists(exe):
        return exe
    os.makedirs(work, exist_ok=True)
    archive = subprocess.run(["git", "-C", ROOT, "archive", revision], stdout=subprocess.PIPE,
                             check=True)
    subprocess.run(["tar", "-x", "-C", work], input=archive.stdout, check=True)
    launcher = ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"] if shutil.which("ccache") else []
    subprocess.run(["cmake", "-S", work, "-B", os.path.join(work, "build"),
                    "-DCMAKE_BUILD_TYPE=Release"] + launcher, check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run(["make", "-C", os.path.join(work, "build"), "-j2", "valvefsi"], check=True,
                   stdout=subprocess.DEVNULL)
    return exe


def number(summary, key):
    try:
        return float(summary[key])
    except (KeyError, ValueError):
        return None


def row(case, path, s):
    if "failed" in s and "steps" not in s:
        return "| %s | %s | failed: %s |" % (case, path, s["failed"])
    steps = number(s, "steps") or 0
    u = number(s, "velocity dofs") or 0
    p = number(s, "pressure dofs") or 0
    per_step = number(s, "wall time per step")
    peak = number(s, "peak memory kB")
    product = number(s, "momentum product seconds")
    error = number(s, "relative_velocity_error")
    cells = [case, path, "%d" % u, "%d" % steps,
             "%.3f" % per_step if per_step and per_step > 0 else "-",
             "%.1f" % (number(s, "momentum iterations") / steps) if steps else "-",
             "%.1f" % (number(s, "pressure iterations") / steps) if steps else "-",
             "%.3e" % error if error is not None else "-",
             "%.0f" % (peak / 1024) if peak else "-",
             "%.2f" % (peak / (u + p)) if peak and u else "-",
             "%.2f" % (1e3 * product) if product and product > 0 else "-",
             "%.0f" % (per_step / product) if per_step and product and product > 0 else "-"]
    if "failed" in s:
        cells.append("failed: " + s["failed"])
    return "| " + " | ".join(cells) + " |"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--cases", default="abc3,abc4,dfg1z")
    parser.add_argument("--paths", default=",".join(PATHS))
    parser.add_argument("--old", default="")
    parser.add_argument("--steps", type=int, default=40, help="dfg, wom: steps per run")
    args = parser.parse_args()
    exe = os.path.join(ROOT, "build", "valvefsi")
    old_exe = build_old(args.old) if args.old else None
    print("| case | path | velocity DoFs | steps | s/step | momentum its/step | pressure its/step "
          "| rel. velocity error | peak MB | kB/DoF | product [ms] | products/step |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    sys.stdout.flush()
    for case in args.cases.split(","):
        text = scene(case, args.steps)
        if old_exe:
            s = first_run_wall(old_exe, with_path(text, "implicit/ilu", True),
                                  "old_" + case, args.ranks, args.steps)
            print(row(case, args.old + " implicit/ilu", s))
            sys.stdout.flush()
        for path in args.paths.split(","):
            s = run(exe, with_path(text, path, False), case + "_" + path.replace("/", "_"),
                    args.ranks)
            print(row(case, path, s))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
