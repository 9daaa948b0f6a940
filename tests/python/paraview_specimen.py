"""meson test `paraview-specimen` (suite 'paraview', not in the default run): saves a small
specimen through the bindings and loads the XDMF that adem_specimen_save writes beside it with
ParaView's pvpython (or pvbatch), through its Xdmf3 Reader (T) and its XDMF Reader, which must
each see the pebbles and the mastic balls as two point sets of one vertex cell per point, with a
`radius` point array equal to the specimen's radii.
Exits 77 (skipped) when neither pvpython nor pvbatch is installed (Debian: paraview
python3-paraview)."""
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paraview_snapshot import PV_WALK  # noqa: E402

PV_SCRIPT = PV_WALK + r'''
import sys
from paraview.simple import Xdmf3ReaderT, XDMFReader
from paraview import servermanager as sm
def leaf(o, name):
    a = o.GetPointData().GetArray("radius")
    lo, hi = a.GetRange() if a is not None else (-1.0, -1.0)
    p0 = o.GetPoint(0) if o.GetNumberOfPoints() else (0.0, 0.0, 0.0)
    print("block %s %s %d %d %.17g %.17g %.17g %.17g %.17g" % (reader, name,
          o.GetNumberOfPoints(), o.GetNumberOfCells(), lo, hi, p0[0], p0[1], p0[2]))
for reader, r in (("xdmf3", Xdmf3ReaderT(FileName=[sys.argv[1]])),
                  ("xdmf2", XDMFReader(FileNames=[sys.argv[1]]))):
    r.UpdatePipeline()
    walk(sm.Fetch(r), "?", leaf)
'''


def main():
    pv = shutil.which("pvpython") or shutil.which("pvbatch")
    if not pv:
        print("SKIP: neither pvpython nor pvbatch is installed (Debian: paraview, "
              "python3-paraview)")
        return 77
    import asphaltdem as adem

    with tempfile.TemporaryDirectory() as d:
        # a small box (as tests/python/test_specimen.py): a fraction of a second
        with adem.Specimen.generate(mould="box", mould_size=(0.03, 0.03, 0.025),
                                    pebble_max=8) as s:
            s.save(os.path.join(d, "spec.h5"))
            ppos, prad, _ = s.pebbles()
            mpos = s.mastic()
            rm = s.mastic_radius
        script = os.path.join(d, "check.py")
        with open(script, "w") as f:
            f.write(PV_SCRIPT)
        out = subprocess.run([pv, "--force-offscreen-rendering", script,
                              os.path.join(d, "spec.xdmf")], capture_output=True, text=True,
                             timeout=240)
        print(out.stdout)
        if out.returncode != 0:
            print(out.stderr)
            return 1
        blocks = {}
        for ln in out.stdout.splitlines():
            if ln.startswith("block "):
                w = ln.split()
                blocks[w[1] + " " + w[2]] = [int(w[3]), int(w[4])] + [float(x) for x in w[5:]]
        # ParaView reads the file's doubles as they are: exact equality
        want = {}
        for reader in ("xdmf3", "xdmf2"):
            want[reader + " pebbles"] = [len(prad), len(prad), prad.min(), prad.max()] + \
                list(ppos[0])
            want[reader + " mastic"] = [len(mpos), len(mpos), rm, rm] + list(mpos[0])
        ok = set(blocks) == set(want)
        if not ok:
            print("expected the blocks %s, ParaView read %s" % (sorted(want), sorted(blocks)))
        for name, w in want.items():
            if name in blocks and blocks[name] != w:
                print("%s: expected points, cells, radius range, first point %s, read %s"
                      % (name, w, blocks[name]))
                ok = False
        print("OK" if ok else "FAILED")
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
