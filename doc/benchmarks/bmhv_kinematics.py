#!/usr/bin/env python3
"""Leaflet kinematics of a bileaflet mechanical valve run (parameters/fsi/bmhv_sinus_coarse.prm).

usage: bmhv_kinematics.py RUN_DIR [RUN_DIR ...] [--period 0.85] [--open 5,-5] [--closed 59,-59]
                          [--margin 1] [--plot FILE.png]

For every run directory (its monitor.csv with angle_upper and angle_lower) and every cycle
(t in [k T, (k + 1) T)), per leaflet:
  - angle at the cycle's start (deg from the stream);
  - opening start: the first time the angle is more than `margin` deg more open than then;
  - fully open: the first time it is within `margin` deg of the open stop ('-' if never),
    and the most open angle of the cycle (deg from the stream);
  - closing start: the last time it is within 5 deg of its most open angle before it closes;
  - fully closed: the first time after the opening that it is back within `margin` deg of the
    closed stop ('-' if never);
  - rebounds: how often it leaves the closed stop again by more than 2 deg after that;
  - stop violation: how far the angle ever went beyond a stop (must be 0).
Then the cycle-to-cycle differences of the fully-open and fully-closed times, per leaflet.
Times are in ms from the start of the cycle.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from monitor_tools import read_monitor  # noqa: E402


def leaflet_cycle(t, a, t0, period, closed, opened, margin):
    sel = [(ti - t0, ai) for ti, ai in zip(t, a) if t0 <= ti < t0 + period]
    if len(sel) < 3:
        return None
    ts = [s[0] for s in sel]
    ang = [s[1] for s in sel]
    dist_closed = [abs(x - closed) for x in ang]
    dist_open = [abs(x - opened) for x in ang]
    r = {}
    # opening: more than margin deg more open than at the cycle's start (a leaflet that lifted
    # off its closed stop in diastole starts the cycle a little open)
    i0 = next((i for i, d in enumerate(dist_closed) if d > dist_closed[0] + margin), None)
    r['start_angle'] = abs(ang[0])
    r['open_start'] = ts[i0] if i0 is not None else math.nan
    i1 = next((i for i, d in enumerate(dist_open) if d <= margin), None)
    r['fully_open'] = ts[i1] if i1 is not None else math.nan
    imax = min(range(len(ang)), key=lambda i: dist_open[i])
    r['most_open'] = abs(ang[imax])
    r['most_open_at'] = ts[imax]
    ic = None
    if i0 is not None:
        ic = next((i for i in range(max(imax, i0), len(ang)) if dist_closed[i] <= margin), None)
    r['fully_closed'] = ts[ic] if ic is not None else math.nan
    iend = ic if ic is not None else len(ang) - 1
    cs = max((i for i in range(imax, iend + 1) if abs(ang[i] - ang[imax]) <= 5), default=imax)
    r['close_start'] = ts[cs]
    rebounds, away = 0, False
    if ic is not None:
        for d in dist_closed[ic:]:
            if d > 2 and not away:
                rebounds, away = rebounds + 1, True
            elif d <= margin:
                away = False
    r['rebounds'] = rebounds
    return r


def stop_violation(a, lo, hi):
    return max([max(lo - x, 0) for x in a] + [max(x - hi, 0) for x in a])


def fmt(x):
    return '-' if x != x else '%.1f' % (1e3 * x)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('runs', nargs='+')
    ap.add_argument('--period', type=float, default=0.85)
    ap.add_argument('--open', default='5,-5', help='open stops of upper, lower [deg]')
    ap.add_argument('--closed', default='59,-59', help='closed stops of upper, lower [deg]')
    ap.add_argument('--margin', type=float, default=1.0)
    ap.add_argument('--plot')
    args = ap.parse_args()
    opened = [float(x) for x in args.open.split(',')]
    closed = [float(x) for x in args.closed.split(',')]
    curves = []
    for run in args.runs:
        m = read_monitor(run)
        t = m['time']
        n_cycles = int(math.floor(t[-1] / args.period + 1e-9))
        print('## %s: t = 0 - %.4f s, %d complete cycle(s)' % (run, t[-1], n_cycles))
        print()
        print('| cycle | leaflet | angle at start [deg] | opening starts | fully open '
              '| most open [deg] | closing starts | fully closed | rebounds |')
        print('|---|---|---|---|---|---|---|---|---|')
        summary = {}
        for k in range(max(n_cycles, 1)):
            for j, name in enumerate(('upper', 'lower')):
                r = leaflet_cycle(t, m['angle_' + name], k * args.period, args.period,
                                  closed[j], opened[j], args.margin)
                if r is None:
                    continue
                summary.setdefault(name, []).append(r)
                print('| %d | %s | %.1f | %s | %s | %.1f (at %s) | %s | %s | %d |' % (
                    k + 1, name, r['start_angle'], fmt(r['open_start']), fmt(r['fully_open']), r['most_open'],
                    fmt(r['most_open_at']), fmt(r['close_start']), fmt(r['fully_closed']),
                    r['rebounds']))
        print()
        for j, name in enumerate(('upper', 'lower')):
            a = m['angle_' + name]
            lo, hi = sorted((closed[j], opened[j]))
            v = stop_violation(a, lo, hi)
            rs = summary.get(name, [])
            spread = lambda key: (max(r[key] for r in rs) - min(r[key] for r in rs)) \
                if rs and all(r[key] == r[key] for r in rs) else math.nan
            print('%s: beyond a stop by at most %.3g deg; cycle-to-cycle spread of fully open '
                  '%s ms, of fully closed %s ms' % (name, v, fmt(spread('fully_open')),
                                                    fmt(spread('fully_closed'))))
        print()
        curves.append((run, t, m['angle_upper'], m['angle_lower']))
    if args.plot:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(len(curves), 1, figsize=(9, 2.6 * len(curves)), squeeze=False)
        for ax, (run, t, up, lo) in zip(axes[:, 0], curves):
            ax.plot(t, [abs(x) for x in up], label='upper')
            ax.plot(t, [abs(x) for x in lo], '--', label='lower')
            ax.set_ylabel('angle from stream [deg]')
            ax.set_title(os.path.basename(os.path.normpath(run)), fontsize=9)
            ax.axhline(abs(opened[0]), color='gray', lw=0.5)
            ax.axhline(abs(closed[0]), color='gray', lw=0.5)
            for k in range(1, int(t[-1] / args.period) + 1):
                ax.axvline(k * args.period, color='gray', lw=0.5, ls=':')
            ax.legend(loc='lower right', fontsize=8)
        axes[-1, 0].set_xlabel('t [s]')
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print('wrote', args.plot)


if __name__ == '__main__':
    main()
