"""meson test `example-creep-snapshots` (suite python): runs adem-creep-calibration on a tiny
specimen (6 x 9 mm, lambda 40000: a second or two) with --snapshot-every 10 and checks
PREFIX_snapshots.h5/.xdmf: one step per 10 of the 40 outputs of the corrected creep run (4),
stamped with those outputs' physical times (PREFIX.csv), each holding the run's balls.

    example_creep_snapshots.py path/to/adem-creep-calibration
"""
import os
import re
import subprocess
import sys
import tempfile


def main():
    exe = sys.argv[1]
    with tempfile.TemporaryDirectory() as d:
        prefix = os.path.join(d, "cc")
        out = subprocess.run([exe, "--diameter", "0.006", "--height", "0.009", "--lambda",
                              "40000", "--snapshot-every", "10", "--no-plot", "--out", prefix],
                             capture_output=True, text=True, timeout=240)
        print(out.stdout[-3000:])
        if out.returncode != 0:
            print(out.stderr[-3000:])
            return 1
        m = re.search(r"DEM with the corrected parameters \((\d+) balls", out.stdout)
        balls = int(m.group(1))
        # the corrected run's output times: column time_s of PREFIX.csv
        with open(prefix + ".csv") as f:
            rows = [ln for ln in f if ln[:1].isdigit()]
        times = [float(r.split(",")[0]) for r in rows]
        want = [times[i] for i in range(9, len(times), 10)]
        ok = len(times) == 40 and len(want) == 4
        with open(prefix + "_snapshots.xdmf") as f:
            xdmf = f.read()
        got = [float(t) for t in re.findall(r'<Time Value="([^"]+)"', xdmf)]
        # the CSV prints 6 significant digits, the XDMF 17
        if len(got) != len(want) or any(abs(g - w) > 1e-5 * abs(w) for g, w in zip(got, want)):
            print("XDMF times %s, expected %s" % (got, want))
            ok = False
        try:
            import h5py
        except ImportError:
            print("h5py is not installed: the .h5 itself is not checked")
        else:
            with h5py.File(prefix + "_snapshots.h5", "r") as h:
                steps = sorted(k for k in h if k.startswith("step_"))
                if len(steps) != 4:
                    print("%d steps in the .h5, expected 4" % len(steps))
                    ok = False
                for k in steps:
                    n = h[k]["spheres/position"].shape[0]
                    if n != balls:
                        print("%s holds %d spheres, expected %d" % (k, n, balls))
                        ok = False
        print("OK" if ok else "FAILED")
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
