#!/usr/bin/env python3
"""Render ASCII .vtu shell surfaces (valvefsi output) with matplotlib, for quick looks and the
figures in doc/. Usage: plot_surface.py out.png file1.vtu [file2.vtu ...] [--view elev,azim]
[--field name] (a cell field, e.g. major_strain, colours the surface)."""
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection


def read_vtu(path):
    text = open(path).read()
    arrays = {}
    for m in re.finditer(r'<DataArray[^>]*Name="([^"]+)"[^>]*>(.*?)</DataArray>', text, re.S):
        arrays[m.group(1)] = np.array(m.group(2).split(), dtype=float)
    pts = arrays["Points"].reshape(-1, 3) if "Points" in arrays else None
    if pts is None:
        m = re.search(r"<Points>\s*<DataArray[^>]*>(.*?)</DataArray>", text, re.S)
        pts = np.array(m.group(1).split(), dtype=float).reshape(-1, 3)
    m = re.search(r'<DataArray[^>]*Name="connectivity"[^>]*>(.*?)</DataArray>', text, re.S)
    conn = np.array(m.group(1).split(), dtype=int).reshape(-1, 3)
    return pts, conn, arrays


def main():
    args = sys.argv[1:]
    view = (25, -60)
    field = None
    if "--view" in args:
        i = args.index("--view")
        view = tuple(float(v) for v in args[i + 1].split(","))
        del args[i:i + 2]
    if "--field" in args:
        i = args.index("--field")
        field = args[i + 1]
        del args[i:i + 2]
    out, files = args[0], args[1:]
    fig = plt.figure(figsize=(5 * len(files), 5))
    for k, f in enumerate(files):
        pts, conn, arrays = read_vtu(f)
        x = pts + arrays["displacement"].reshape(-1, 3) if "displacement" in arrays else pts
        ax = fig.add_subplot(1, len(files), k + 1, projection="3d")
        polys = x[conn]
        col = Poly3DCollection(polys, linewidths=0.05, edgecolors="k")
        if field and field in arrays and arrays[field].size == len(conn):
            v = arrays[field]
            col.set_array(v)
            col.set_cmap("viridis")
            fig.colorbar(col, ax=ax, shrink=0.6, label=field)
        else:
            col.set_facecolor((0.7, 0.75, 0.9))
        ax.add_collection3d(col)
        lo, hi = x.min(0), x.max(0)
        c, r = 0.5 * (lo + hi), 0.5 * (hi - lo).max()
        ax.set_xlim(c[0] - r, c[0] + r)
        ax.set_ylim(c[1] - r, c[1] + r)
        ax.set_zlim(c[2] - r, c[2] + r)
        ax.view_init(*view)
        ax.set_title(f.split("/")[-1], fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
