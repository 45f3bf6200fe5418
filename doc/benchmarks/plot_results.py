#!/usr/bin/python3
"""Plots of benchmark runs against their references, written to doc/figures/.

  doc/benchmarks/plot_results.py [output root (default output)]

Uses the monitor/profile CSV files of the scenes' default output directories; a plot whose
run is missing is skipped. Needs python3-matplotlib (Debian)."""
import csv
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, 'output')
figures = os.path.join(root, 'doc', 'figures')
reference = os.path.join(root, 'doc', 'reference-data')
os.makedirs(figures, exist_ok=True)


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith('#')))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def exists(*paths):
    return all(os.path.exists(p) for p in paths)


# ------------------------------------------------------------------ shell curves
for scene, ref_file, curves, xlabel, title in [
        ('pullout_cylinder', 'sze2004_pullout_cylinder.csv',
         [('A_ux', 1, 'w_A', 'A (load point)'), ('B_uy', -1, 'minus_u_B', 'B (mid-length, 90 deg)'),
          ('C_uy', -1, 'minus_u_C', 'C (free end, 90 deg)')],
         'displacement', 'Pull-out of an open cylinder, P = 40000 load_factor'),
        ('pinched_hemisphere_nonlinear', 'sze2004_hemisphere.csv',
         [('A_ux', 1, 'u_A', 'A (pulled)'), ('B_uy', -1, 'u_B', 'B (pushed)')],
         'displacement', 'Hemisphere with 18 deg hole, P = 400 load_factor')]:
    monitor = os.path.join(out, scene, 'monitor.csv')
    if not exists(monitor):
        continue
    m, r = read(monitor), read(os.path.join(reference, ref_file))
    plt.figure(figsize=(6, 4.5))
    for i, (column, sign, ref_column, label) in enumerate(curves):
        colour = 'C%d' % i
        plt.plot([sign * v for v in m[column]], m['load_factor'], '-', color=colour,
                 label=label + ', valvefsi')
        plt.plot(r[ref_column], r['load_factor'], 'o', color=colour, mfc='none',
                 label=label + ', Sze et al. 2004')
    plt.xlabel(xlabel)
    plt.ylabel('load factor')
    plt.title(title, fontsize=10)
    plt.legend(fontsize=7)
    plt.grid(alpha=0.3)
    plt.tight_layout()
    plt.savefig(os.path.join(figures, scene + '.png'), dpi=110)
    plt.close()

# ------------------------------------------------------------------ cavity profiles
for re, scene in [(100, 'cavity_re100'), (1000, 'cavity_re1000')]:
    v_path = os.path.join(out, scene, 'profile_vertical.csv')
    h_path = os.path.join(out, scene, 'profile_horizontal.csv')
    if not exists(v_path, h_path):
        continue
    v, h = read(v_path), read(h_path)
    g = read(os.path.join(reference, 'ghia1982_cavity.csv'))
    fig, ax = plt.subplots(1, 2, figsize=(9, 4))
    ax[0].plot(v['ux'], v['y'], '-', label='valvefsi')
    ax[0].plot(g['u_Re%d' % re], g['y'], 'o', mfc='none', label='Ghia et al. 1982')
    ax[1].plot(h['x'], h['uy'], '-', label='valvefsi')
    ax[1].plot(g['x'], g['v_Re%d' % re], 'o', mfc='none', label='Ghia et al. 1982')
    if re == 1000:
        b = read(os.path.join(reference, 'botella_peyret1998_cavity_re1000.csv'))
        ax[0].plot(b['u_bp'], b['y'], 'x', label='Botella & Peyret 1998')
        ax[1].plot(b['x'], b['v_bp'], 'x', label='Botella & Peyret 1998')
    ax[0].set_xlabel('u(0.5, y)'); ax[0].set_ylabel('y')
    ax[1].set_xlabel('x'); ax[1].set_ylabel('v(x, 0.5)')
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle('Lid-driven cavity, Re = %d' % re, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(figures, scene + '.png'), dpi=110)
    plt.close(fig)

# ------------------------------------------------------------------ DFG 2D-2 forces
monitor = os.path.join(out, 'dfg_2d_2', 'monitor.csv')
if not exists(monitor):
    monitor = os.path.join(root, 'doc', 'dfg_2d_2_monitor.csv')  # the run of doc/fluid-benchmarks.md
if exists(monitor):
    m = read(monitor)
    fig, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    ax[0].plot(m['time'], m['c_D'])
    ax[0].axhspan(3.22, 3.24, color='C1', alpha=0.3, label='1996 interval of c_D,max')
    ax[0].set_ylim(3.0, 3.3)
    ax[1].plot(m['time'], m['c_L'])
    ax[1].axhspan(0.99, 1.01, color='C1', alpha=0.3, label='1996 interval of c_L,max')
    ax[0].set_ylabel('c_D'); ax[1].set_ylabel('c_L'); ax[1].set_xlabel('t')
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=7, loc='lower right')
    fig.suptitle('DFG 2D-2 (Re 100)', fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(figures, 'dfg_2d_2.png'), dpi=110)
    plt.close(fig)
# ------------------------------------------------------------------ sphere-sphere energies
cases = [(scene, label) for scene, label in
         [('sphere_sphere_impact', 'case 1: +-20 m/s'),
          ('sphere_sphere_impact_case2', 'case 2: u2 = 2 u1'),
          ('sphere_sphere_impact_case3', 'case 3: rho2 = 3 rho1')]
         if exists(os.path.join(out, scene, 'monitor.csv'))]
if cases:
    fig, ax = plt.subplots(1, len(cases), figsize=(4 * len(cases), 3.6), squeeze=False)
    for a, (scene, label) in zip(ax[0], cases):
        m = read(os.path.join(out, scene, 'monitor.csv'))
        t = [1e3 * x for x in m['time']]
        for column, name in [('kinetic', 'kinetic'), ('strain', 'strain'), ('total', 'total')]:
            a.plot(t, m[column], label=name)
        drift = max(abs(x - m['total'][0]) for x in m['total']) / max(m['total'][0], 1e-300)
        a.set_title('%s, drift %.2f %%' % (label, 100 * drift), fontsize=9)
        a.set_xlabel('t (ms)')
        a.set_ylabel('energy (J)')
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(figures, 'sphere_sphere_energy.png'), dpi=110)
    plt.close(fig)

print('figures in', figures)
