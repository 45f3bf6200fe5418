#!/usr/bin/env python3
"""Compare a computed load-displacement curve (monitor.csv of a shell scene) with a reference
curve (CSV with a header row; '#' lines are comments) at the reference's load factors.

  compare_curves.py monitor.csv reference.csv REF_COLUMN=[-]MONITOR_COLUMN ... [--skip a:b]

Each mapping compares the reference column with the (optionally negated) monitor column,
linearly interpolated in the load factor. Prints a Markdown table of the relative deviations
at every reference point with load factor >= 0.05, and the maximum per column (also without
the load-factor window given by --skip, e.g. a snap-through the reference resolves coarsely).
Exit status 1 if the computed curve does not reach the last reference load factor."""
import csv
import sys


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith('#')))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def interpolate(xs, ys, x):
    for i in range(1, len(xs)):
        if (xs[i - 1] - x) * (xs[i] - x) <= 0 and xs[i] != xs[i - 1]:
            t = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            return ys[i - 1] + t * (ys[i] - ys[i - 1])
    return None


def main(argv):
    monitor, reference = read(argv[1]), read(argv[2])
    skip = None
    maps = []
    for a in argv[3:]:
        if a.startswith('--skip'):
            continue
        if ':' in a and '=' not in a:
            skip = tuple(float(v) for v in a.split(':'))
            continue
        ref, mon = a.split('=')
        sign = -1.0 if mon.startswith('-') else 1.0
        maps.append((ref, mon.lstrip('-'), sign))
    lam = monitor['load_factor']
    if max(lam) < max(reference['load_factor']) - 1e-9:
        print(f"computed curve ends at load factor {max(lam)}", file=sys.stderr)
        return 1
    print('| load factor | ' + ' | '.join(f'{r} ref | computed | dev' for r, _, _ in maps) + ' |')
    print('|---|' + '---|---|---|' * len(maps))
    worst = {r: 0.0 for r, _, _ in maps}
    worst_outside = {r: 0.0 for r, _, _ in maps}
    for i, l in enumerate(reference['load_factor']):
        if l < 0.05:
            continue
        cells = []
        for r, m, s in maps:
            value = s * interpolate(lam, monitor[m], l)
            ref = reference[r][i]
            dev = abs(value - ref) / abs(ref)
            worst[r] = max(worst[r], dev)
            if skip is None or not (skip[0] < l < skip[1]):
                worst_outside[r] = max(worst_outside[r], dev)
            cells.append(f'{ref:.3f} | {value:.3f} | {100 * dev:.1f}%')
        print(f'| {l:.3f} | ' + ' | '.join(cells) + ' |')
    print()
    for r, _, _ in maps:
        line = f'max deviation {r}: {100 * worst[r]:.2f}%'
        if skip is not None:
            line += f' ({100 * worst_outside[r]:.2f}% outside {skip[0]} < load factor < {skip[1]})'
        print(line)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
