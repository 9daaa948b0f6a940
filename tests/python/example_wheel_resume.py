"""meson test `example-wheel-resume` (suite python): the IO issue's acceptance of
adem-wheel-tracking's restart. On the default section at lambda 1000 (a pass is ~550 steps):
run A makes 4 passes; run B makes 2 passes on A's specimen file and stops; run C resumes B's
DIR/checkpoint.h5 to 4 passes in all; run D takes B's checkpoint on at lambda 500
(--resume-acceleration 1000) to pass 4. C must print the state hash of A in summary.json and
continue rut.csv (and the other series) so that B's DIR holds A's rows bit for bit (the
per-aggregate and contact series also hold B's last pass, 2, which it wrote as it ended).

    example_wheel_resume.py path/to/adem-wheel-tracking
"""
import json
import os
import subprocess
import sys
import tempfile


def run(exe, args):
    out = subprocess.run([exe, "--lambda", "1000", "--threads", "2", "--quiet", "--no-plot"]
                         + args, capture_output=True, text=True, timeout=600)
    if out.returncode != 0:
        print(out.stdout[-3000:])
        print(out.stderr[-3000:])
        raise SystemExit("adem-wheel-tracking %s failed (%d)" % (" ".join(args), out.returncode))
    return out.stdout


def read(path):
    with open(path) as f:
        return f.read()


def main():
    exe = sys.argv[1]
    with tempfile.TemporaryDirectory() as d:
        a, b = os.path.join(d, "a"), os.path.join(d, "b")
        run(exe, ["--passes", "4", "--out", a])
        spec = os.path.join(a, "specimen.h5")
        run(exe, ["--passes", "2", "--specimen-file", spec, "--out", b])
        if json.loads(read(os.path.join(b, "summary.json")))["protocol"]["passes"] != 2:
            raise SystemExit("run B did not stop at 2 passes")
        ck2 = os.path.join(d, "b_pass2.h5")
        with open(os.path.join(b, "checkpoint.h5"), "rb") as src, open(ck2, "wb") as dst:
            dst.write(src.read())
        out = run(exe, ["--passes", "4", "--specimen-file", spec, "--out", b,
                        "--resume", os.path.join(b, "checkpoint.h5")])
        sa = json.loads(read(os.path.join(a, "summary.json")))
        sb = json.loads(read(os.path.join(b, "summary.json")))
        ok = True
        if sa["state_hash"] != sb["state_hash"]:
            print("state hash %s (4 passes) != %s (2 + 2 resumed)" % (sa["state_hash"],
                                                                      sb["state_hash"]))
            ok = False
        for name in ("rut.csv", "aggregates.csv", "contacts.csv"):
            # wall-clock columns aside, the series must be the same rows
            ra = [ln for ln in read(os.path.join(a, name)).splitlines()]
            rb = [ln for ln in read(os.path.join(b, name)).splitlines()]
            if name == "rut.csv":
                cut = ra[0].split(",").index("wall_s") if "wall_s" in ra[0] else None
                if cut is not None:
                    ra = [",".join(r.split(",")[:cut] + r.split(",")[cut + 1:]) for r in ra]
                    rb = [",".join(r.split(",")[:cut] + r.split(",")[cut + 1:]) for r in rb]
            if name != "rut.csv":
                # the first run also wrote its last pass (2) as it ended: those rows aside, the
                # series are the 4-pass run's
                rb = [r for r in rb if r.split(",")[0] != "2"]
            if ra != rb:
                print("%s differs: %d rows (4 passes) against %d (resumed)" % (name, len(ra),
                                                                             len(rb)))
                ok = False
        rows = len(read(os.path.join(b, "rut.csv")).splitlines()) - 1
        if rows != 4:
            print("rut.csv of the resumed run has %d rows, not 4" % rows)
            ok = False
        print("4 passes: state hash %s; 2 passes resumed to 4: %s; %s" % (
            sa["state_hash"], sb["state_hash"], "identical" if ok else "DIFFERENT"))
        if "resum" not in out.lower():
            print("the resumed run does not say it resumed")
            ok = False
        # D: B's checkpoint (lambda 1000, pass 2) goes on at lambda 500 to pass 4
        dd = os.path.join(d, "d")
        out = run(exe, ["--passes", "4", "--specimen-file", spec, "--out", dd, "--lambda", "500",
                        "--resume", ck2, "--resume-acceleration", "1000"])
        sd = json.loads(read(os.path.join(dd, "summary.json")))
        rows = [r.split(",") for r in read(os.path.join(dd, "rut.csv")).splitlines()[1:]]
        if sd.get("resumed_from") != {"pass": 2, "acceleration": 1000} or sd["lambda"] != 500:
            print("run D's summary: resumed_from %s, lambda %s" % (sd.get("resumed_from"),
                                                                   sd["lambda"]))
            ok = False
        if [r[0] for r in rows] != ["3", "4"] or not float(rows[1][2]) > float(rows[0][2]) > 0:
            print("run D's rut.csv: %s" % rows)
            ok = False
        if "going on at acceleration 500" not in out:
            print("run D does not say at which acceleration it goes on")
            ok = False
        print("2 passes at lambda 1000, then 2 at lambda 500: rut %s, %s mm" % (rows[0][2],
                                                                              rows[-1][2]))
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
