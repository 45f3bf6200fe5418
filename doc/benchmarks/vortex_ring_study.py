#!/usr/bin/env python3
"""Ring speeds of the pulsed-jet cases of thesis Table 4.1 from the vortex-ring tracker's files.

  vortex_ring_study.py [--run] [--np 2] [--cases 1,3] [--dirs output] [--suffix ""]
                       [--plot doc/figures/vortex_rings.png]

--run runs build/valvefsi on parameters/vortex/case_NN<suffix>.prm first (written by
scripts/vortex-cases), each into output/case_NN<suffix>. Then, per case, from
vortex_ring_<id>.csv (t, S = s, the axial distance of the core from the nozzle exit, r, ...)
and vortex_ring_events.csv:

- isolated rings (cases 1, 2, a single pulse of L/D = 1): U_v/U_jet (FE) is the slope of a
  least-squares line through S(t) of the leading ring from t = T_s + 1 (the ring formed and
  detached, as the thesis tracks after t U_jet/D = 1) until it reaches S = 4 or the run ends;
- periodic cases: each period n >= 2 (the first two are the start-up) has one leading ring, the
  strongest positive core formed in it. (U_v/U_jet)_FI is the slope of S(t) over the period from
  the start of that ring's inflow pulse, t in [n T, (n + 1) T] (formation included, thesis 4.4);
  (U_v/U_jet)_FE the slope over one period from the ring's pinch-off (formation excluded). The
  values are averaged over the periods that have them; their spread is printed.

Units are those of the scenes: D = 1, U_jet = 1, so slopes are U_v/U_jet.
"""
import argparse
import csv
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__))))
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))


def load_table():
    """Table 4.1 from scripts/vortex-cases (one source of the numbers)."""
    import importlib.machinery
    import importlib.util

    path = os.path.join(ROOT, "scripts", "vortex-cases")
    loader = importlib.machinery.SourceFileLoader("vortex_cases", path)
    spec = importlib.util.spec_from_loader("vortex_cases", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module.TABLE


def read_rings(directory):
    rings = {}
    for name in os.listdir(directory):
        if name.startswith("vortex_ring_") and name.endswith(".csv") and "events" not in name:
            ring = int(name[len("vortex_ring_"):-4])
            with open(os.path.join(directory, name)) as f:
                rows = list(csv.DictReader(f))
            rings[ring] = {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else None
    events = []
    path = os.path.join(directory, "vortex_ring_events.csv")
    if os.path.exists(path):
        with open(path) as f:
            events = list(csv.DictReader(f))
    # files of an earlier run in the same directory: only rings formed in this one
    formed = {int(e["ring"]) for e in events if e["event"] == "formed"}
    return {k: v for k, v in rings.items() if v and (not formed or k in formed)}, events


def slope(ts, ss):
    n = len(ts)
    if n < 3:
        return math.nan
    mt, ms = sum(ts) / n, sum(ss) / n
    stt = sum((t - mt) ** 2 for t in ts)
    return sum((t - mt) * (s - ms) for t, s in zip(ts, ss)) / stt if stt > 0 else math.nan


ORIGIN = os.environ.get("FI_ORIGIN") == "1"


def origin_slope(ts, ss, t0):
    """S/(t - t0) in the least-squares sense: the line through S = 0 at the pulse's start."""
    num = sum((t - t0) * s for t, s in zip(ts, ss))
    den = sum((t - t0) ** 2 for t in ts)
    return num / den if den > 0 else math.nan


def window(ring, t0, t1, s_max=4.0):
    ts, ss = [], []
    for t, s in zip(ring["t"], ring["s"]):
        if t0 <= t <= t1 and s <= s_max:
            ts.append(t)
            ss.append(s)
    return ts, ss


def isolated(rings, stroke):
    # the leading ring: the one with the largest circulation once the pulse is over
    candidates = [(max(abs(c) for c in r["circulation"]), k) for k, r in rings.items()
                  if r["t"][-1] > stroke + 1]
    if not candidates:
        return math.nan, None
    _, k = max(candidates)
    ring = rings[k]
    ts, ss = window(ring, stroke + 1, math.inf)
    return slope(ts, ss), (k, ts[0] if ts else math.nan, ts[-1] if ts else math.nan)


def pulse_ring(rings, n, period, stroke):
    """The ring of pulse n when the tracker followed the formation ('attached' column): of the
    rings first seen near the nozzle (S < 0.5) between a quarter period before the pulse and
    the end of its stroke, the one that lives longest (the shear layer also sheds short-lived
    pieces)."""
    best = None
    for k, r in rings.items():
        t0 = r["t"][0]
        if n * period - 0.25 * period <= t0 <= n * period + stroke and r["s"][0] < 0.5 \
                and r["circulation"][0] > 0:
            life = r["t"][-1] - t0
            if best is None or life > best[0]:
                best = (life, k)
    return best[1] if best else None


def periodic(rings, events, period, t_end, stroke):
    pinch = {}
    for e in events:
        if e["event"] == "pinch-off":
            pinch.setdefault(int(e["ring"]), float(e["t"]))
    follows_formation = any("attached" in r for r in rings.values())
    fi, fe, used = [], [], []
    n = 2
    while (n + 1) * period <= t_end + 1e-9:
        if follows_formation:
            k = pulse_ring(rings, n, period, stroke)
        else:
            # the leading ring of period n: the strongest ring born in it that lives for at
            # least half a period (the tracker also follows short-lived shear-layer vortices)
            born = [(max(r["circulation"]), k) for k, r in rings.items()
                    if n * period <= r["t"][0] < (n + 1) * period and r["circulation"][0] > 0
                    and r["t"][-1] - r["t"][0] >= 0.5 * period]
            k = max(born)[1] if born else None
        if k is not None:
            ring = rings[k]
            used.append(k)
            ts, ss = window(ring, n * period, (n + 1) * period)
            if ts and ts[-1] - ts[0] > 0.25 * period:
                fi.append(origin_slope(ts, ss, n * period) if ORIGIN else slope(ts, ss))
            if k in pinch and pinch[k] + period <= t_end:
                ts, ss = window(ring, pinch[k], pinch[k] + period)
                if ts and ts[-1] - ts[0] > 0.5 * period:
                    fe.append(slope(ts, ss))
        n += 1
    return fi, fe, used


def mean(v):
    v = [x for x in v if not math.isnan(x)]
    return (sum(v) / len(v), min(v), max(v)) if v else (math.nan, math.nan, math.nan)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--run", action="store_true")
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--cases", default="1")
    ap.add_argument("--dirs", default=os.path.join(ROOT, "output"))
    ap.add_argument("--suffix", default="")
    ap.add_argument("--plot", default="")
    args = ap.parse_args()
    table = load_table()
    cases = [int(c) for c in args.cases.split(",")]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    print("| case | Re_jet | T*_jet | T_s/T | (U_v/U_jet)_FI | thesis | (U_v/U_jet)_FE | thesis "
          "| periods used | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    curves = {}
    for case in cases:
        name = f"case_{case:02d}{args.suffix}"
        directory = os.path.join(args.dirs, name)
        if args.run:
            scene = os.path.join(ROOT, "parameters", "vortex", name + ".prm")
            os.makedirs(directory, exist_ok=True)
            with open(os.path.join(directory, "run.log"), "w") as log:
                subprocess.run(["mpirun", "-np", str(args.np),
                                os.path.join(ROOT, "build", "valvefsi"), scene],
                               cwd=ROOT, stdout=log, stderr=subprocess.STDOUT, env=env, check=False)
        re_jet, t_jet, ratio, re_ave, t_ave, fi_ref, fe_ref = table[case]
        rings, events = read_rings(directory)
        from monitor_tools import wall_time

        wall = wall_time(directory)
        wall_text = f"{wall:.0f}" if wall else "-"
        if t_jet is None:
            u, info = isolated(rings, 1.0)
            print(f"| {case} | {re_jet} | - | - | - | - | {u:.3f} | {fe_ref} | ring {info[0] if info else '-'}"
                  f", t = {info[1]:.2f}-{info[2]:.2f} | {wall_text} |" if info else
                  f"| {case} | {re_jet} | - | - | - | - | nan | {fe_ref} | - | {wall_text} |")
            if info:
                curves[case] = (rings[info[0]]["t"], rings[info[0]]["s"], 1.0)
        else:
            t_end = max(max(r["t"]) for r in rings.values()) if rings else 0
            fi, fe, used = periodic(rings, events, t_jet, t_end, t_jet * ratio)
            (a, a0, a1), (b, b0, b1) = mean(fi), mean(fe)
            print(f"| {case} | {re_jet} | {t_jet:g} | {ratio:g} | {a:.3f} ({a0:.3f}-{a1:.3f}) | {fi_ref} "
                  f"| {b:.3f} ({b0:.3f}-{b1:.3f}) | {fe_ref} | {len(fi)} / {len(fe)} | {wall_text} |")
    if args.plot and curves:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(5, 4))
        for case, (t, s, stroke) in curves.items():
            ax.plot(t, s, label=f"case {case}")
        ax.set_xlabel("t U_jet / D")
        ax.set_ylabel("S / D")
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print("wrote", args.plot)


if __name__ == "__main__":
    main()
