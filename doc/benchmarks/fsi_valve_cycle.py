#!/usr/bin/python3
"""Cycle measures of an FSI run of the bioprosthetic valve (parameters/fsi/bhv_pipe_coarse.prm).

  doc/benchmarks/fsi_valve_cycle.py RUN_DIRECTORY [--plot FILE.png] [--times t1,t2,...]
                                    [--reduced FILE.csv]

Reads RUN_DIRECTORY/monitor.csv (and log.txt for the wall time) and prints:
- a markdown table of the leaflet kinematics, transvalvular pressure, flux, divergence, contact
  and coupling iterations at the given times;
- opening and closing times (the opening fraction rising above / falling below 10, 50 and 90 %
  of the way from its rest value to its largest), the largest opening and when it occurs, and
  when the orifice falls below its rest value (closed);
- the forward, closing and leakage volumes: the outlet flux integrated while it is positive
  (forward), while it is negative before the valve is closed (closing volume) and after it
  (leakage), in ml;
- coupling iterations per step (mean, largest), unconverged steps, contact nodes and the
  coaptation area, the largest principal strain, wall time and seconds per step.
--plot writes a figure of these against time (python3-matplotlib); --reduced writes the main
columns every 8th row to a CSV (the record kept in doc/reference-data/).
"""
import argparse
import csv
import os
import re

parser = argparse.ArgumentParser()
parser.add_argument('run')
parser.add_argument('--plot')
parser.add_argument('--reduced')
parser.add_argument('--times', default='0.02,0.05,0.1,0.15,0.2,0.25,0.3,0.32,0.34,0.36,0.4,'
                                        '0.5,0.6,0.7,0.8,0.85')
args = parser.parse_args()

with open(os.path.join(args.run, 'monitor.csv')) as f:
    rows = list(csv.DictReader(line for line in f if not line.startswith('#')))
if not rows:
    raise SystemExit(args.run + '/monitor.csv has no rows')
col = {k: [float(r[k]) if r[k] not in ('', 'nan') else float('nan') for r in rows]
       for k in rows[0]}
t = col['time']
n = len(t)


def at(time):
    """Index of the row closest to time."""
    return min(range(n), key=lambda i: abs(t[i] - time))


columns = [('time', 't (s)', '{:.3f}'), ('centre_ux', 'centre_ux (mm)', None),
           ('opening_fraction', 'opening', '{:.3f}'),
           ('max_principal_strain', 'max strain', '{:.3f}'), ('dp', 'dp (Pa)', '{:.0f}'),
           ('flux_2', 'outlet flux (ml/s)', None), ('divergence_l2', '‖∇·u‖', '{:.2f}'),
           ('max_cfl', 'max CFL', '{:.2f}'), ('active_contacts', 'contacts', '{:.0f}'),
           ('coaptation_area', 'coaptation (mm²)', None),
           ('coupling_iterations', 'coupling its', '{:.0f}')]
print('| ' + ' | '.join(c[1] for c in columns) + ' |')
print('|' + '---|' * len(columns))
for time in [float(x) for x in args.times.split(',')]:
    if time > t[-1] + 1e-9:
        continue
    i = at(time)
    cells = []
    for key, _, fmt in columns:
        v = col[key][i]
        if key == 'centre_ux':
            cells.append('{:.2f}'.format(1e3 * v))
        elif key == 'flux_2':
            cells.append('{:.1f}'.format(1e6 * v))
        elif key == 'coaptation_area':
            cells.append('{:.1f}'.format(1e6 * v))
        else:
            cells.append(fmt.format(v))
    print('| ' + ' | '.join(cells) + ' |')

opening = col['opening_fraction']
i_max = max(range(n), key=lambda i: opening[i])
print('\nlargest opening {:.3f} of the stent area at t = {:.4f} s'.format(opening[i_max], t[i_max]))
rest = opening[0]
print('opening fraction at rest (t = {:.4f}) {:.3f}; levels below are between it and the '
      'largest'.format(t[0], rest))
for level in (0.1, 0.5, 0.9):
    threshold = rest + level * (opening[i_max] - rest)
    rise = next((t[i] for i in range(n) if opening[i] >= threshold), None)
    fall = next((t[i] for i in range(i_max, n) if opening[i] < threshold), None)
    print('opening fraction above {:.0f} % of the way from rest to its largest value from '
          't = {} to t = {} s'.format(
        100 * level, 'n/a' if rise is None else '{:.4f}'.format(rise),
        'n/a' if fall is None else '{:.4f}'.format(fall)))
# closed: the orifice below the rest opening (the generated valve rests slightly open)
closed_at = next((t[i] for i in range(i_max, n) if opening[i] < rest), None)
print('closed (opening below its rest value) from t = {}'.format(
    'n/a' if closed_at is None else '{:.4f}'.format(closed_at)))

q = col['flux_2']
forward = closing = leakage = 0.
for i in range(1, n):
    dt = t[i] - t[i - 1]
    qm = 0.5 * (q[i] + q[i - 1])
    if qm >= 0:
        forward += qm * dt
    elif closed_at is None or t[i] <= closed_at:
        closing -= qm * dt
    else:
        leakage -= qm * dt
print('outlet volumes: forward {:.2f} ml, reverse before closure (closing volume) {:.2f} ml, '
      'reverse after closure (leakage) {:.3f} ml'.format(1e6 * forward, 1e6 * closing,
                                                          1e6 * leakage))

its = col['coupling_iterations']
unconverged = sum(1 for v in col.get('coupling_unconverged', []) if v > 0)
print('coupling iterations per monitored step: mean {:.2f}, largest {:.0f} (t = {:.4f}); '
      'unconverged steps among the rows: {}'.format(sum(its) / n, max(its),
                                                    t[max(range(n), key=lambda i: its[i])],
                                                    unconverged))
contacts = col['active_contacts']
coapt = col['coaptation_area']
i_c = max(range(n), key=lambda i: contacts[i])
print('contact nodes at most {:.0f} (t = {:.4f}); coaptation area at most {:.2f} mm^2; '
      'after t = 0.4: mean {:.2f} mm^2'.format(
          contacts[i_c], t[i_c], 1e6 * max(coapt),
          1e6 * sum(coapt[i] for i in range(n) if t[i] > 0.4) /
          max(1, sum(1 for i in range(n) if t[i] > 0.4))))
strain = col['max_principal_strain']
i_s = max(range(n), key=lambda i: strain[i])
print('largest principal strain {:.3f} at t = {:.4f}'.format(strain[i_s], t[i_s]))
print('largest penetration after the contact response {:.3e} m'.format(
    max(col['max_penetration_after'])))

log = os.path.join(args.run, 'log.txt')
if os.path.exists(log):
    wall = None
    first_step = 0  # a restarted run continues from a step of the checkpoint
    for line in open(log):
        m = re.search(r'continued from step (\d+)', line)
        if m:
            first_step = int(m.group(1))
        m = re.search(r'step\s+(\d+)\s+t =\s+(\S+).*wall (\S+) s', line)
        if m:
            wall = (int(m.group(1)), float(m.group(2)), float(m.group(3)))
    if wall:
        n_run = wall[0] - first_step
        print('wall time of this run {:.0f} s for {} steps (from step {}) to t = {} ({:.2f} s '
              'per step)'.format(wall[2], n_run, first_step, wall[1], wall[2] / max(1, n_run)))

if args.reduced:
    keep = ['time', 'step', 'dp', 'flux_1', 'flux_2', 'divergence_l2', 'max_cfl',
            'coupling_iterations', 'coupling_residual', 'centre_ux', 'opening_fraction',
            'max_principal_strain', 'active_contacts', 'coaptation_area',
            'max_penetration_after', 'wall_contacts', 'kinetic_energy',
            'structure_kinetic_energy', 'structure_strain_energy']
    with open(args.reduced, 'w') as f:
        f.write('# every 8th row of monitor.csv of ' + os.path.basename(os.path.normpath(args.run)) +
                ' (doc/benchmarks/fsi_valve_cycle.py --reduced)\n')
        f.write(','.join(keep) + '\n')
        for i in range(0, n, 8):
            f.write(','.join('{:.6g}'.format(col[k][i]) for k in keep) + '\n')

if args.plot:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(5, 1, figsize=(8, 11), sharex=True)
    ax[0].plot(t, opening)
    ax[0].set_ylabel('opening fraction')
    ax[1].plot(t, [1e6 * v for v in q])
    ax[1].axhline(0, color='k', lw=0.5)
    ax[1].set_ylabel('outlet flux (ml/s)')
    ax[2].plot(t, col['dp'])
    ax[2].axhline(0, color='k', lw=0.5)
    ax[2].set_ylabel('dp (Pa)')
    ax[3].plot(t, strain, label='max principal strain')
    ax[3].plot(t, [1e6 * v for v in coapt], label='coaptation (mm²)')
    ax[3].legend()
    ax[4].plot(t, its)
    ax[4].set_ylabel('coupling its')
    ax[4].set_xlabel('t (s)')
    fig.suptitle('Bioprosthetic valve in a pipe, FSI (bhv_pipe_coarse)')
    fig.tight_layout()
    fig.savefig(args.plot, dpi=110)
    print('wrote ' + args.plot)
