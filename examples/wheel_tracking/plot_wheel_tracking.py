#!/usr/bin/python3
"""Plots of a wheel tracking run: the rut depth curve, the aggregates' displacement and rotation
field over the section, and the force network.

Usage: plot_wheel_tracking.py DIR   (the folder adem-wheel-tracking wrote)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    cols = {h: [] for h in head}
    for r in body:
        for h, v in zip(head, r):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(v)
    return cols


def last_pass(cols):
    p = max(cols["pass"]) if cols["pass"] else 0
    return p, [i for i, q in enumerate(cols["pass"]) if q == p]


def main():
    d = sys.argv[1]
    rut = read(os.path.join(d, "rut.csv"))
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    ax[0].plot(rut["lab_time_min"], rut["rut_mm"], "o-", ms=3, label="rut depth (axle at the centre)")
    ax[0].plot(rut["lab_time_min"], rut["settlement_mm"], "s-", ms=3, label="mean surface settlement")
    ax[0].set_xlabel("lab time (min)")
    ax[0].set_ylabel("mm")
    ax[0].set_title("rut depth")
    ax[0].legend()
    ax[0].grid(alpha=0.3)
    ax[1].plot(rut["pass"], rut["wheel_force_N"], "o-", ms=3)
    ax[1].set_xlabel("pass")
    ax[1].set_ylabel("mean wheel load over the pass (N)")
    ax[1].set_title("load servo")
    ax[1].grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "rut.png"), dpi=120)
    plt.close(fig)

    agg = read(os.path.join(d, "aggregates.csv"))
    p, idx = last_pass(agg)
    if idx:
        x = [agg["x0_mm"][i] for i in idx]
        z = [agg["z0_mm"][i] for i in idx]
        dx = [agg["dx_mm"][i] for i in idx]
        dz = [agg["dz_mm"][i] for i in idx]
        rot = [agg["rot_deg"][i] for i in idx]
        fig, ax = plt.subplots(2, 1, figsize=(11, 6.5), sharex=True)
        q = ax[0].quiver(x, z, dx, dz, [(a * a + b * b) ** 0.5 for a, b in zip(dx, dz)],
                         cmap="viridis", angles="xy")
        fig.colorbar(q, ax=ax[0], label="|displacement| (mm)")
        ax[0].set_ylabel("z (mm)")
        ax[0].set_title("aggregate displacement after pass %d (arrows not to scale)" % p)
        lim = max(1e-9, max(abs(r) for r in rot))
        s = ax[1].scatter(x, z, c=rot, cmap="coolwarm", vmin=-lim, vmax=lim, s=12)
        fig.colorbar(s, ax=ax[1], label="rotation about y (deg)")
        ax[1].set_xlabel("x (mm)")
        ax[1].set_ylabel("z (mm)")
        ax[1].set_title("aggregate rotation")
        for a in ax:
            a.set_aspect("equal")
        fig.tight_layout()
        fig.savefig(os.path.join(d, "aggregates.png"), dpi=120)
        plt.close(fig)

    ch = read(os.path.join(d, "force_chains.csv"))
    p, idx = last_pass(ch)
    if idx:
        segs = [((ch["x0_mm"][i], ch["z0_mm"][i]), (ch["x1_mm"][i], ch["z1_mm"][i])) for i in idx]
        fn = [ch["fn_N"][i] for i in idx]
        fmax = max(fn)
        fig, ax = plt.subplots(figsize=(11, 3.2))
        lc = LineCollection(segs, linewidths=[0.3 + 2.7 * f / fmax for f in fn],
                            array=fn, cmap="inferno_r")
        ax.add_collection(lc)
        ax.autoscale()
        ax.set_aspect("equal")
        fig.colorbar(lc, ax=ax, label="normal force (N)")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm)")
        ax.set_title("force chains (contacts above the mean normal force) after pass %d" % p)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "force_network.png"), dpi=120)
        plt.close(fig)


if __name__ == "__main__":
    main()
