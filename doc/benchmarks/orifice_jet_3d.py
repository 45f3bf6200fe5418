#!/usr/bin/env python3
"""The axisymmetric mode against the 3D solver on one pulsed jet (issue 23).

  orifice_jet_3d.py [--run] [--ranks 2] [--fine] [--out output/orifice_jet]
                    [--plot doc/figures/orifice_jet_3d.png]

Scenes: parameters/vortex/orifice_jet_axisymmetric.prm and its 3D twin orifice_jet_3d.prm (a
quarter tank with the same grid lines; Re_jet = 1000, one pulse of L/D = 2). --run runs both
(the 3D one on --ranks ranks, about an hour on 2 ranks here) into <out>/axisymmetric and
<out>/3d; --fine also runs the axisymmetric scene with the cells halved (<out>/axisymmetric_fine)
as the converged reference. Without --run the directories are read as they are.

Per run, from the tracker's vortex_ring_<id>.csv: the strongest positive ring (largest
circulation) at t = 2.5, 3, 3.5, 4 with its axial position S (from the orifice), radius R and
circulation; its speed dS/dt by least squares over t in [3, 4]; from monitor.csv the kinetic
energy (the 3D quarter's times 4) and the inflow (flux_0, times 4). Prints a Markdown table and
the relative difference of S(t = 4), 3D against axisymmetric (target: within 2 %). --plot
draws S(t) and the circulation of the strongest ring of every run (matplotlib).
"""
import argparse
import csv
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1", OMP_NUM_THREADS="1")
TIMES = (2.5, 3.0, 3.5, 4.0)


def write_scene(name, out, text):
    """The scene text next to a copy of the waveform (scene-relative file), its output into out."""
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(ROOT, "parameters", "vortex", "orifice_jet_waveform.csv")) as f:
        wave = f.read()
    with open(os.path.join(out, "orifice_jet_waveform.csv"), "w") as f:
        f.write(wave)
    text = text.replace("set problem   = fluid",
                        "set problem   = fluid\nset output directory = " + os.path.abspath(out),
                        1)
    path = os.path.join(out, name + ".prm")
    with open(path, "w") as f:
        f.write(text)
    return path


def run(scene_file, ranks):
    exe = os.path.join(ROOT, "build", "valvefsi")
    command = [exe, scene_file] if ranks == 1 else ["mpirun", "-np", str(ranks), exe, scene_file]
    with open(scene_file[:-4] + ".log", "w") as log:
        subprocess.run(command, check=True, env=ENV, stdout=log, stderr=subprocess.STDOUT)


def read_csv(path):
    with open(path) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def rings(directory):
    """Every tracked positive ring: {name: rows}."""
    result = {}
    for name in os.listdir(directory):
        if name.startswith("vortex_ring_") and name[12:-4].isdigit():
            rows = read_csv(os.path.join(directory, name))
            if rows:
                result[name] = rows
    return result


def strongest_at(all_rings, t):
    best = None
    for name, rows in all_rings.items():
        for row in rows:
            if abs(row["t"] - t) < 1e-9 and (best is None or row["circulation"] > best[1]["circulation"]):
                best = (name, row)
    return best


def strongest_track(all_rings):
    """(t, S, circulation) of the strongest ring at every tracked time."""
    best = {}
    for rows in all_rings.values():
        for row in rows:
            if row["t"] not in best or row["circulation"] > best[row["t"]][1]:
                best[row["t"]] = (row["s"], row["circulation"])
    return [(t, s, g) for t, (s, g) in sorted(best.items())]


def plot(directories, name):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for label, directory in directories.items():
        track = strongest_track(rings(directory))
        left.plot([p[0] for p in track], [p[1] for p in track], label=label)
        right.plot([p[0] for p in track], [p[2] for p in track], label=label)
    left.set_xlabel("t U_jet / D")
    left.set_ylabel("S / D of the strongest ring")
    right.set_xlabel("t U_jet / D")
    right.set_ylabel("its circulation / (U_jet D)")
    left.legend()
    left.grid(alpha=0.3)
    right.grid(alpha=0.3)
    figure.suptitle("Orifice jet, Re_jet = 1000, L/D = 2: axisymmetric mode against 3D")
    figure.tight_layout()
    figure.savefig(name, dpi=120)
    print(f"plot: {name}")


def slope(points):
    n = len(points)
    mt = sum(p[0] for p in points) / n
    ms = sum(p[1] for p in points) / n
    return sum((p[0] - mt) * (p[1] - ms) for p in points) / sum((p[0] - mt) ** 2 for p in points)


def analyse(directory, factor):
    all_rings = rings(directory)
    result = {"S": {}, "R": {}, "G": {}}
    for t in TIMES:
        hit = strongest_at(all_rings, t)
        if hit:
            result["S"][t], result["R"][t], result["G"][t] = (hit[1]["s"], hit[1]["r"],
                                                                hit[1]["circulation"])
    # the speed of the ring that is strongest at t = 4, over t in [3, 4]
    hit = strongest_at(all_rings, 4.0)
    result["U"] = None
    if hit:
        points = [(r["t"], r["s"]) for r in all_rings[hit[0]] if 3.0 - 1e-9 <= r["t"] <= 4.0 + 1e-9]
        if len(points) > 2:
            result["U"] = slope(points)
    monitor = read_csv(os.path.join(directory, "monitor.csv"))
    last = monitor[-1]
    result["E"] = factor * last["kinetic_energy"]
    result["Q"] = factor * min(row["flux_0"] for row in monitor)
    result["t_end"] = last["time"]
    result["wall"] = None
    summary = os.path.join(directory, "summary.txt")
    if os.path.exists(summary):
        with open(summary) as f:
            for line in f:
                if line.startswith("wall time "):
                    result["wall"] = float(line.split()[2])
                    break
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--run", action="store_true")
    parser.add_argument("--fine", action="store_true")
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--out", default=os.path.join(ROOT, "output", "orifice_jet"))
    parser.add_argument("--plot")
    args = parser.parse_args()

    with open(os.path.join(ROOT, "parameters", "vortex", "orifice_jet_axisymmetric.prm")) as f:
        axi = f.read()
    with open(os.path.join(ROOT, "parameters", "vortex", "orifice_jet_3d.prm")) as f:
        three = f.read()
    fine = (axi.replace("set grid x = 0 : 2.5 : 50 ; 2.5 : 5 : 8 : 4",
                        "set grid x = 0 : 2.5 : 100 ; 2.5 : 5 : 16 : 4")
               .replace("set grid y = 0 : 1 : 20 ; 1 : 2 : 5 : 3",
                        "set grid y = 0 : 1 : 40 ; 1 : 2 : 10 : 3"))
    cases = [("axisymmetric", axi, 1, 1.0), ("3d", three, args.ranks, 4.0)]
    if args.fine or os.path.isdir(os.path.join(args.out, "axisymmetric_fine")):
        cases.insert(1, ("axisymmetric_fine", fine, 1, 1.0))
    results = {}
    for name, text, ranks, factor in cases:
        directory = os.path.join(args.out, name)
        if args.run and (name != "axisymmetric_fine" or args.fine):
            run(write_scene(name, directory, text), ranks)
        if not os.path.exists(os.path.join(directory, "monitor.csv")):
            print(f"{directory}: no monitor.csv (run with --run)", file=sys.stderr)
            continue
        results[name] = analyse(directory, factor)

    if args.plot:
        plot({name: os.path.join(args.out, name) for name in results}, args.plot)
    print("| run | " + " | ".join(f"S(t={t:g})" for t in TIMES) +
          " | R(4) | Γ(4) | dS/dt, t = 3-4 | kinetic energy | peak inflow | t_end | wall [s] |")
    print("|---" * (len(TIMES) + 8) + "|")
    for name, r in results.items():
        cells = [f"{r['S'][t]:.4f}" if t in r["S"] else "–" for t in TIMES]
        print(f"| {name} | " + " | ".join(cells) +
              f" | {r['R'].get(4.0, float('nan')):.4f} | {r['G'].get(4.0, float('nan')):.4f} | "
              f"{r['U'] if r['U'] is None else format(r['U'], '.4f')} | {r['E']:.5f} | "
              f"{-r['Q']:.5f} | {r['t_end']:g} | "
              f"{'–' if r['wall'] is None else format(r['wall'], '.0f')} |")
    if "axisymmetric" in results and "3d" in results:
        a, b = results["axisymmetric"], results["3d"]
        for t in TIMES:
            if t in a["S"] and t in b["S"]:
                print(f"S(t = {t:g}): 3D against axisymmetric {100 * (b['S'][t] / a['S'][t] - 1):+.2f} %")
        if 4.0 in a["S"] and 4.0 in b["S"]:
            difference = abs(b["S"][4.0] / a["S"][4.0] - 1)
            print(f"ring position at t = 4 within 2 %: {'yes' if difference <= 0.02 else 'no'} "
                  f"({100 * difference:.2f} %)")


if __name__ == "__main__":
    main()
