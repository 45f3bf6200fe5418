#!/usr/bin/python3
"""Membrane midpoint of Mok's driven cavity (parameters/fsi/mok_cavity_slab.prm) against the
published results, and the coupling cost of each run.

  doc/benchmarks/mok_cavity.py RUN_DIRECTORY[=LABEL] ... [--from T0] [--to T1] [--plot FILE.png]

For each RUN_DIRECTORY/monitor.csv: the vertical displacement mid_uy of the membrane midpoint
over T0 <= t <= T1 (default 20 .. 70 s, the window of the references): its largest value
(peak), smallest value (trough) and time mean; the peaks and troughs of every lid period
(5 s windows from T0) to show whether the response is periodic; the coupling iterations per
step (mean and largest over the whole run, and over the window), the steps that did not
converge, and the wall time (log.txt). A run that stopped before T1 is evaluated up to its last
row and says so. --plot draws mid_uy(t) of all runs with the band of the references' peaks and
troughs (python3-matplotlib).
--energy prints the coupled energy budget per lid period (columns of postprocessor 'energy
budget' and of the shell): the fluid's kinetic energy change + dissipation - boundary work is
the work W_f the immersed forcing did on the fluid; the structure's energy change equals the
work W_s of the fluid's tractions on it. W_f + W_s is the energy the interface coupling makes
(> 0) or removes (< 0: penalty slip); it is reported against the gross exchanged work
sum |dW_s| and against the boundary work.
"""
import argparse
import math
import os

from monitor_tools import read_monitor, wall_time

# peak / trough / mean of the midpoint displacement over t = 20 .. 70 s, fixed 0.125 m openings
# (as collected in the solids4foam verification notes for this case)
REFERENCES = [('Valdes 2007', 0.2695, 0.1967, 0.2321),
              ('Kratos (fixed openings)', 0.2835, 0.2057, 0.2439),
              ('solids4foam, 32 x 32', 0.289, 0.198, 0.243)]
LID_PERIOD = 5.0


def read(directory):
    d = read_monitor(directory)
    if 'mid_uy' not in d:
        raise SystemExit(directory + '/monitor.csv has no column mid_uy (shell monitor "mid")')
    return d


def time_mean(t, w):
    """Trapezoidal time mean of w over the rows given."""
    if len(t) < 2:
        return math.nan
    area = sum(0.5 * (w[i] + w[i - 1]) * (t[i] - t[i - 1]) for i in range(1, len(t)))
    return area / (t[-1] - t[0])


parser = argparse.ArgumentParser()
parser.add_argument('runs', nargs='+')
parser.add_argument('--from', dest='start', type=float, default=20.)
parser.add_argument('--to', dest='end', type=float, default=70.)
parser.add_argument('--plot')
parser.add_argument('--energy', action='store_true')
args = parser.parse_args()


def energy_budget(label, d):
    need = ['kinetic_energy', 'dissipated_energy', 'boundary_work', 'structure_kinetic_energy',
            'structure_strain_energy', 'structure_fluid_work']
    if any(k not in d for k in need):
        print('    %s: no energy budget columns (fluid/monitors/energy budget = true)' % label)
        return
    t = d['time']

    def at(key, time):
        i = min(range(len(t)), key=lambda j: abs(t[j] - time))
        return d[key][i], i

    print('    energy per lid period [J per slab]: dE_fluid, dissipated, boundary work, W_f, '
          'dE_structure, W_s, (W_f + W_s) / sum|dW_s|, (W_f + W_s) / W_boundary')
    a = args.start
    while a + LID_PERIOD <= min(args.end, t[-1]) + 1e-9:
        b = a + LID_PERIOD
        (ef0, i0), (ef1, i1) = at('kinetic_energy', a), at('kinetic_energy', b)
        dis = d['dissipated_energy'][i1] - d['dissipated_energy'][i0]
        wb = d['boundary_work'][i1] - d['boundary_work'][i0]
        w_f = ef1 - ef0 + dis - wb
        es = [d['structure_kinetic_energy'][i] + d['structure_strain_energy'][i] for i in (i0, i1)]
        ws = d['structure_fluid_work'][i1] - d['structure_fluid_work'][i0]
        gross = sum(abs(d['structure_fluid_work'][i] - d['structure_fluid_work'][i - 1])
                    for i in range(i0 + 1, i1 + 1))
        print('    %g-%g: %.3e %.3e %.3e %.3e %.3e %.3e %+.3f %+.4f' %
              (a, b, ef1 - ef0, dis, wb, w_f, es[1] - es[0], ws, (w_f + ws) / gross,
               (w_f + ws) / wb))
        a = b

print('references (t = %g .. %g s):' % (20, 70))
print('  %-26s %8s %8s %8s' % ('', 'peak', 'trough', 'mean'))
for name, peak, trough, mean in REFERENCES:
    print('  %-26s %8.4f %8.4f %8.4f' % (name, peak, trough, mean))
ref_peaks = [r[1] for r in REFERENCES]
ref_troughs = [r[2] for r in REFERENCES]
ref_means = [r[3] for r in REFERENCES]

curves = []
print()
print('%-20s %8s %8s %8s %6s  %s' % ('run', 'peak', 'trough', 'mean', 'in', 'coupling / time'))
for item in args.runs:
    directory, _, label = item.partition('=')
    label = label or os.path.basename(os.path.normpath(directory))
    d = read(directory)
    t, w = d['time'], d['mid_uy']
    curves.append((label, t, w))
    window = [i for i in range(len(t)) if args.start - 1e-9 <= t[i] <= args.end + 1e-9]
    if not window:
        print('%-20s stopped at t = %g, before the window' % (label, t[-1]))
        continue
    tw, ww = [t[i] for i in window], [w[i] for i in window]
    peak, trough, mean = max(ww), min(ww), time_mean(tw, ww)
    inside = (min(ref_peaks) <= peak <= max(ref_peaks), min(ref_troughs) <= trough <=
              max(ref_troughs), min(ref_means) <= mean <= max(ref_means))
    its = d.get('coupling_iterations', [])
    steps = [i for i in range(len(t)) if d['step'][i] > 0]
    mean_its = sum(its[i] for i in steps) / len(steps) if its and steps else math.nan
    window_its = [its[i] for i in window if d['step'][i] > 0] if its else []
    unconverged = int(sum(d.get('coupling_unconverged', [0.]) or [0.]))
    wt = wall_time(directory)
    print('%-20s %8.4f %8.4f %8.4f %6s  %.2f its/step (window %.2f, max %d), %d unconverged%s%s'
          % (label, peak, trough, mean, ''.join('y' if x else 'n' for x in inside), mean_its,
             sum(window_its) / len(window_its) if window_its else math.nan,
             max(its) if its else 0, unconverged,
             ', %.0f s' % wt if wt else '',
             ', stopped at t = %g' % t[-1] if t[-1] < args.end - 1e-9 else ''))
    # per lid period: is the response periodic?
    k, periods = 0, []
    while args.start + k * LID_PERIOD < min(args.end, t[-1]) - 1e-9:
        a, b = args.start + k * LID_PERIOD, args.start + (k + 1) * LID_PERIOD
        p = [w[i] for i in window if a - 1e-9 <= t[i] <= b + 1e-9]
        if p:
            periods.append('%g-%g: %.4f/%.4f' % (a, b, max(p), min(p)))
        k += 1
    print('    per period (peak/trough): ' + ', '.join(periods))
    if args.energy:
        energy_budget(label, d)
print('("in": peak, trough, mean inside the spread of the references, y/n)')

if args.plot:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.axhspan(min(ref_peaks), max(ref_peaks), color='0.85', label='references: peaks')
    ax.axhspan(min(ref_troughs), max(ref_troughs), color='0.7', label='references: troughs')
    for label, t, w in curves:
        ax.plot(t, w, lw=1, label=label)
    ax.set_xlabel('t [s]')
    ax.set_ylabel('membrane midpoint $u_y$ [m]')
    ax.set_xlim(0, args.end)
    ax.legend(loc='lower right', fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.plot, dpi=120)
    print('wrote ' + args.plot)
