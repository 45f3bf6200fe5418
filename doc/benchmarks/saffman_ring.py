#!/usr/bin/env python3
"""Speed of the thin viscous ring of parameters/vortex/saffman_ring.prm against Saffman (1970).

  saffman_ring.py [output/saffman_ring]

From the tracker's file of the strongest positive ring: at each time t in 1, 2, ... the
measured speed dS/dt (least squares over t +- 0.5), the ring radius R, the core radius sigma
(the 1/e radius, equal to the Gaussian core's sigma) and the circulation G = G_core / (1 - 1/e)
(the whole circulation of a Gaussian core); Saffman's U = G / (4 pi R) [ln(8 R / sigma) - 0.558]
from those measured values, and with the initial G = 1 and sigma^2 = 4 nu (t + t0) for
comparison.
"""
import csv
import math
import os
import sys

directory = sys.argv[1] if len(sys.argv) > 1 else "output/saffman_ring"
nu, a0, gamma0 = 0.001, 0.1, 1.0
best = None
for name in os.listdir(directory):
    if name.startswith("vortex_ring_") and name[12:-4].isdigit():
        with open(os.path.join(directory, name)) as f:
            rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
        if rows and rows[0]["circulation"] > 0:
            span = rows[-1]["t"] - rows[0]["t"]
            if best is None or span > best[0]:
                best = (span, name, rows)
span, name, rows = best
print(f"ring file {name}, t = {rows[0]['t']:g} .. {rows[-1]['t']:g}")
print("| t | dS/dt | R | sigma (exact Gaussian) | G = G_core/(1-1/e) | Saffman U (measured R, sigma, G) | difference | Saffman U (G = 1, exact sigma) |")
print("|---|---|---|---|---|---|---|---|")
t_end = rows[-1]["t"]
t = 1.0
while t + 0.5 <= t_end + 1e-9:
    sel = [r for r in rows if t - 0.5 <= r["t"] <= t + 0.5]
    n = len(sel)
    mt = sum(r["t"] for r in sel) / n
    ms = sum(r["s"] for r in sel) / n
    u = sum((r["t"] - mt) * (r["s"] - ms) for r in sel) / sum((r["t"] - mt) ** 2 for r in sel)
    here = min(rows, key=lambda r: abs(r["t"] - t))
    R, sigma = here["r"], here["core_radius"]
    gamma = here["circulation"] / (1 - math.exp(-1))
    saffman = gamma / (4 * math.pi * R) * (math.log(8 * R / sigma) - 0.558)
    sigma_exact = math.sqrt(a0 * a0 + 4 * nu * t)
    saffman0 = gamma0 / (4 * math.pi * R) * (math.log(8 * R / sigma_exact) - 0.558)
    print(f"| {t:g} | {u:.4f} | {R:.4f} | {sigma:.4f} ({sigma_exact:.4f}) | {gamma:.4f} | {saffman:.4f} "
          f"| {100 * (u / saffman - 1):+.1f} % | {saffman0:.4f} |")
    t += 1.0
