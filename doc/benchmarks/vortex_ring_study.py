#!/usr/bin/env python3
"""Ring speeds of the pulsed-jet cases of thesis Table 4.1 from the vortex-ring tracker's files.

  vortex_ring_study.py [--run] [--np 2] [--cases 1,3] [--dirs output] [--suffix ""]
                       [--plot doc/figures/vortex_rings.png] [--fit doc/figures/scaling.png]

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


ORIGIN = False  # --fi-through-origin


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
    rings first seen near the nozzle (0 <= S < 0.5) between a quarter period before the pulse
    and the end of its stroke, the one that lives longest (the shear layer also sheds
    short-lived pieces, and the nozzle's inner boundary layer gives cores at S < 0)."""
    best = None
    for k, r in rings.items():
        t0 = r["t"][0]
        if not (n * period - 0.25 * period <= t0 <= n * period + stroke):
            continue
        if not (0 <= r["s"][0] < 0.5) or r["circulation"][0] <= 0:
            continue
        life = r["t"][-1] - t0
        if best is None or life > best[0]:
            best = (life, k)
    return best[1] if best else None


LAST_PERIOD = None  # --last-period: periods n <= this only (to compare runs of different length)


def periodic(rings, events, period, t_end, stroke):
    pinch = {}
    for e in events:
        if e["event"] == "pinch-off":
            pinch.setdefault(int(e["ring"]), float(e["t"]))
    follows_formation = any("attached" in r for r in rings.values())
    fi, fe, used, tracks = [], [], [], []
    n = 2
    while (n + 1) * period <= t_end + 1e-9 and (LAST_PERIOD is None or n <= LAST_PERIOD):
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
                tracks.append(([t - n * period for t in ts], ss))
            if k in pinch and pinch[k] + period <= t_end:
                ts, ss = window(ring, pinch[k], pinch[k] + period)
                if ts and ts[-1] - ts[0] > 0.5 * period:
                    fe.append(slope(ts, ss))
        n += 1
    return fi, fe, used, tracks


def fit_power_law(points):
    """c, a, b of thesis eq. 4.4, U_v/U_jet = c T*^(a Re^b), by least squares on
    ln U = ln c + a Re^b ln T* (linear in ln c and a for each b; b on a fine grid) from
    points (Re_ave, T*_ave, U). Returns c, a, b and R^2 of ln U."""
    best = None
    for i in range(-2000, 501):
        b = i / 2000.0
        rows = [(1.0, re ** b * math.log(t)) for re, t, u in points]
        y = [math.log(u) for re, t, u in points]
        s11 = sum(r[0] * r[0] for r in rows)
        s12 = sum(r[0] * r[1] for r in rows)
        s22 = sum(r[1] * r[1] for r in rows)
        det = s11 * s22 - s12 * s12
        if abs(det) < 1e-14:
            continue
        g1 = sum(r[0] * v for r, v in zip(rows, y))
        g2 = sum(r[1] * v for r, v in zip(rows, y))
        lnc = (s22 * g1 - s12 * g2) / det
        a = (s11 * g2 - s12 * g1) / det
        res = sum((lnc + a * r[1] - v) ** 2 for r, v in zip(rows, y))
        if best is None or res < best[0]:
            best = (res, math.exp(lnc), a, b)
    res, c, a, b = best
    my = sum(math.log(u) for _, _, u in points) / len(points)
    tot = sum((math.log(u) - my) ** 2 for _, _, u in points)
    return c, a, b, 1 - res / tot if tot > 0 else math.nan


def collapse(tracks, law):
    """R^2 of the scaled locations about the zero-error line of eq. 4.7: y = S/D over
    c T*^(1 + a Re^b), x = t/T_s, R^2 = 1 - sum (y - x)^2 / sum (y - mean y)^2."""
    c, a, b = law
    xs, ys = [], []
    for re, t_ave, stroke, ts, ss in tracks:
        scale = c * t_ave ** (1 + a * re ** b)
        for t, s in zip(ts, ss):
            xs.append(t / stroke)
            ys.append(s / scale)
    my = sum(ys) / len(ys)
    tot = sum((y - my) ** 2 for y in ys)
    return 1 - sum((y - x) ** 2 for x, y in zip(xs, ys)) / tot, xs, ys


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
    ap.add_argument("--fit", default="", help="fit eq. 4.4 to the periodic cases' FI speeds and "
                    "plot S/D against t/T_s before and after the scaling of eq. 4.7 into this PNG")
    ap.add_argument("--last-period", type=int, default=None,
                    help="use the periods n = 2 .. this one only (FE needs the next one too)")
    ap.add_argument("--fi-through-origin", action="store_true",
                    help="FI as the least-squares S/(t - nT), the line through S = 0 at the "
                    "pulse's start, instead of the slope with an intercept")
    args = ap.parse_args()
    global LAST_PERIOD, ORIGIN
    LAST_PERIOD = args.last_period
    ORIGIN = args.fi_through_origin
    table = load_table()
    cases = [int(c) for c in args.cases.split(",")]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    print("| case | Re_jet | T*_jet | T_s/T | (U_v/U_jet)_FI | thesis | (U_v/U_jet)_FE | thesis "
          "| periods used | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    curves = {}
    fitted, all_tracks = [], []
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
            fi, fe, used, tracks = periodic(rings, events, t_jet, t_end, t_jet * ratio)
            (a, a0, a1), (b, b0, b1) = mean(fi), mean(fe)
            if not math.isnan(a):
                fitted.append((case, re_ave, t_ave, a, fi_ref))
                for ts, ss in tracks:
                    all_tracks.append((case, re_ave, t_ave, t_jet * ratio, ts, ss))
            print(f"| {case} | {re_jet} | {t_jet:g} | {ratio:g} | {a:.3f} ({a0:.3f}-{a1:.3f}) | {fi_ref} "
                  f"| {b:.3f} ({b0:.3f}-{b1:.3f}) | {fe_ref} | {len(fi)} / {len(fe)} | {wall_text} |")
    if args.fit and len(fitted) >= 3:
        ours = fit_power_law([(re, t, u) for _, re, t, u, _ in fitted])
        theirs = fit_power_law([(re, t, u) for _, re, t, _, u in fitted])
        tr = [(re, t, st, ts, ss) for _, re, t, st, ts, ss in all_tracks]
        r2_ours, xs, ys = collapse(tr, ours[:3])
        r2_thesis, xt, yt = collapse(tr, (0.27, 1.31, -0.2))
        print()
        print("| eq. 4.4 fit to (U_v/U_jet)_FI | c | a | b | R^2 of ln U | R^2 of the collapse (eq. 4.7) |")
        print("|---|---|---|---|---|---|")
        print(f"| valvefsi, {len(fitted)} cases | {ours[0]:.3f} | {ours[1]:.3f} | {ours[2]:.3f} "
              f"| {ours[3]:.3f} | {r2_ours:.3f} |")
        print(f"| thesis' law on valvefsi's tracks | 0.27 | 1.31 | -0.2 | - | {r2_thesis:.3f} |")
        print(f"| fit to the thesis' FI of the same cases | {theirs[0]:.3f} | {theirs[1]:.3f} "
              f"| {theirs[2]:.3f} | {theirs[3]:.3f} | - |")
        print("| thesis (18 periodic cases) | 0.27 | 1.31 | -0.2 | - | 0.98 |")
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
        cmap = plt.get_cmap("tab20")
        seen = {}
        for case, re, t_ave, stroke, ts, ss in all_tracks:
            colour = cmap(sorted({c for c, *_ in all_tracks}).index(case) % 20)
            scale = ours[0] * t_ave ** (1 + ours[1] * re ** ours[2])
            label = None if case in seen else f"case {case} (Re {re:g}, T* {t_ave:g})"
            seen[case] = True
            axes[0].plot([t / stroke for t in ts], ss, color=colour, lw=1, label=label)
            axes[1].plot([t / stroke for t in ts], [x / scale for x in ss], color=colour, lw=1)
        x_max = max(xs) if xs else 1
        axes[1].plot([0, x_max], [0, x_max], "k--", lw=1, label="zero-error line")
        axes[0].set_xlabel("t / T_s (from the start of the ring's pulse)")
        axes[0].set_ylabel("S / D")
        axes[0].set_title("ring core locations, periods 2 onwards")
        axes[1].set_xlabel("t / T_s")
        axes[1].set_ylabel("(S / D) / (c T*^(1 + a Re^b))")
        axes[1].set_title(f"scaled with c {ours[0]:.2f}, a {ours[1]:.2f}, b {ours[2]:.2f}: "
                          f"R² {r2_ours:.2f} (thesis law {r2_thesis:.2f})", fontsize=9)
        axes[0].legend(fontsize=6)
        axes[1].legend(fontsize=7)
        for ax in axes:
            ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(args.fit, dpi=120)
        print("wrote", args.fit)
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
