#!/usr/bin/python3
"""Plot of the creep calibration: creep data, the fitted Burger's model with its parameters
and their standard errors, the residuals of the fit, and the DEM creep curve of the virtual
specimen before and after the correction of its contact parameters.

Usage: plot_creep.py DEM.csv FIT.csv OUT.png   (the files written by adem-creep-calibration)

FIT.csv carries the fit in lines '#= name value standard_error' before its header.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    """The columns of a CSV file by header name, and the '#=' lines as {name: (value, se)}."""
    meta, lines = {}, []
    with open(path) as f:
        for line in f:
            if line.startswith("#="):
                name, value, se = line[2:].split()
                meta[name] = (float(value), float(se))
            elif not line.startswith("#"):
                lines.append(line)
    rows = list(csv.reader(lines))
    head, body = rows[0], rows[1:]
    return {h: [float(r[k]) for r in body] for k, h in enumerate(head)}, meta


def parameter_text(meta):
    """The fitted parameters with their standard errors, in MPa and MPa s."""
    out = []
    for name, label, unit in (("E1", "E$_1$", "MPa"), ("eta1", "$\\eta_1$", "MPa s"),
                              ("E2", "E$_2$", "MPa"), ("eta2", "$\\eta_2$", "MPa s")):
        if name in meta:
            v, se = meta[name]
            out.append(f"{label} = {v / 1e6:.5g} $\\pm$ {se / 1e6:.2g} {unit}")
    if "rms" in meta:
        out.append(f"RMS residual {meta['rms'][0]:.2g}")
    if "ramp_s" in meta:
        out.append(f"ramp {meta['ramp_s'][0]:.4g} s to {meta['hold_Pa'][0] / 1e6:.3g} MPa")
    return "\n".join(out)


def main():
    dem, fit, out = sys.argv[1], sys.argv[2], sys.argv[3]
    d, _ = read(dem)
    f, meta = read(fit)
    fig = plt.figure(figsize=(12, 7.2))
    grid = fig.add_gridspec(2, 2, height_ratios=(2.2, 1.0))
    ax = [fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])]
    res = fig.add_subplot(grid[1, :])
    t = [x for x in f["time_s"] if x > 0]
    k0 = len(f["time_s"]) - len(t)
    data, model = f["strain_data"][k0:], f["strain_fit"][k0:]
    for a, scale in zip(ax, ("linear", "log")):
        a.plot(t, [100 * e for e in data], ".", ms=3, color="0.45", label="creep data")
        a.plot(t, [100 * e for e in model], "-", color="k", lw=1.2, label="Burger's fit")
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
    text = parameter_text(meta)
    if text:
        ax[0].text(0.03, 0.97, "Burger's fit to the data\n" + text, transform=ax[0].transAxes,
                   va="top", ha="left", fontsize=8,
                   bbox=dict(boxstyle="round", fc="white", ec="0.7", alpha=0.9))
    # residuals of the fit, relative to the data (the fit's default weighting)
    rel = [100 * (m - e) / e if e != 0 else 0.0 for m, e in zip(model, data)]
    res.axhline(0.0, color="k", lw=0.8)
    res.plot(t, rel, ".", ms=3, color="0.3")
    res.set_xscale("log")
    res.set_xlabel("time (s)")
    res.set_ylabel("fit - data (% of data)")
    res.set_title("residuals of the Burger's fit", fontsize=9)
    res.grid(True, which="both", alpha=0.3)
    fig.suptitle("Virtual creep test of the mastic against the macro Burger's model")
    fig.tight_layout()
    fig.savefig(out, dpi=130)


if __name__ == "__main__":
    main()
