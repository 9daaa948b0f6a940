#!/usr/bin/python3
"""Plot of the creep calibration: creep data, the fitted Burger's model, and the DEM creep
curve of the virtual specimen before and after the correction of its contact parameters.

Usage: plot_creep.py DEM.csv FIT.csv OUT.png   (the files written by adem-creep-calibration)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head, body = rows[0], rows[1:]
    return {h: [float(r[k]) for r in body] for k, h in enumerate(head)}


def main():
    dem, fit, out = sys.argv[1], sys.argv[2], sys.argv[3]
    d = read(dem)
    f = read(fit)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for a, scale in zip(ax, ("linear", "log")):
        t = [x for x in f["time_s"] if x > 0]
        k0 = len(f["time_s"]) - len(t)
        a.plot(t, [100 * e for e in f["strain_data"][k0:]], ".", ms=3, color="0.45",
               label="creep data")
        a.plot(t, [100 * e for e in f["strain_fit"][k0:]], "-", color="k", lw=1.2,
               label="Burger's fit")
        a.plot(d["time_s"], [100 * e for e in d["strain_dem_before"]], "s--", ms=3,
               color="tab:orange", label="DEM, Liu/Dai/You parameters")
        a.plot(d["time_s"], [100 * e for e in d["strain_dem_after"]], "o-", ms=3,
               color="tab:blue", label="DEM, corrected parameters")
        a.set_xlabel("time (s)")
        a.set_ylabel("axial strain (%)")
        if scale == "log":
            a.set_xscale("log")
            a.set_yscale("log")
        a.grid(True, which="both", alpha=0.3)
    ax[0].legend(loc="lower right", fontsize=8)
    fig.suptitle("Virtual creep test of the mastic against the macro Burger's model")
    fig.tight_layout()
    fig.savefig(out, dpi=130)


if __name__ == "__main__":
    main()
