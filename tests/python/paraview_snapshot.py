"""meson test `paraview` (suite 'paraview', not in the default run): writes 3 steps of a small
scene through the bindings and loads the XDMF with ParaView's pvpython (or pvbatch), which must
see 3 time steps, the spheres and bodies as vertex cells, the contacts as lines and both
fixtures' triangles. Exits 77 (skipped) when neither pvpython nor pvbatch is installed
(Debian: paraview python3-paraview)."""
import os
import shutil
import subprocess
import sys
import tempfile

# pvpython code shared with paraview_specimen.py: calls leaf(dataset, block name) for every
# dataset of a reader's output
PV_WALK = r'''
def walk(o, name, leaf):
    if o.IsA("vtkMultiBlockDataSet"):
        for i in range(o.GetNumberOfBlocks()):
            md = o.GetMetaData(i)
            nm = md.Get(o.NAME()) if md is not None and md.Has(o.NAME()) else name
            walk(o.GetBlock(i), nm, leaf)
    elif o.IsA("vtkMultiPieceDataSet"):
        for i in range(o.GetNumberOfPieces()):
            walk(o.GetPiece(i), name, leaf)
    elif o is not None:
        leaf(o, name)
'''

PV_SCRIPT = PV_WALK + r'''
import sys
from paraview.simple import Xdmf3ReaderS
from paraview import servermanager as sm
r = Xdmf3ReaderS(FileName=[sys.argv[1]])
print("times", len(r.TimestepValues))
for t in r.TimestepValues:
    r.UpdatePipeline(t)
    seen = []
    walk(sm.Fetch(r), "?", lambda o, name: seen.append(
        "%s %d %d" % (name, o.GetNumberOfPoints(), o.GetNumberOfCells())))
    print("step", " | ".join(seen))
'''


def main():
    pv = shutil.which("pvpython") or shutil.which("pvbatch")
    if not pv:
        print("SKIP: neither pvpython nor pvbatch is installed (Debian: paraview, "
              "python3-paraview)")
        return 77
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import asphaltdem as adem
    from test_snapshot import _scene

    with tempfile.TemporaryDirectory() as d:
        w, it, floor, wheel, _ = _scene()
        ncon = []
        with adem.Snapshot(os.path.join(d, "pv.h5")) as snap:
            snap.add_fixture(floor, "floor")
            snap.add_fixture(wheel, "wheel")
            for k in range(3):
                it.run_steps(300 if k == 0 else 200)
                ncon.append(len(w.contacts()))
                snap.write(w)
        nb, ns = w.stats()["bodies"], w.stats()["spheres"]
        w.close()
        script = os.path.join(d, "check.py")
        with open(script, "w") as f:
            f.write(PV_SCRIPT)
        env = dict(os.environ, HDF5_USE_FILE_LOCKING="FALSE")
        out = subprocess.run([pv, "--force-offscreen-rendering", script,
                              os.path.join(d, "pv.xdmf")], capture_output=True, text=True,
                             timeout=240, env=env)
        print(out.stdout)
        if out.returncode != 0:
            print(out.stderr)
            return 1
        lines = out.stdout.splitlines()
        ok = "times 3" in lines
        steps = [ln for ln in lines if ln.startswith("step ")]
        ok = ok and len(steps) == 3
        for k, ln in enumerate(steps):
            want = ["%d %d" % (ns, ns), "%d %d" % (nb, nb), "%d %d" % (nb, ncon[k]), "98 192",
                    "4 2"]
            for piece in want:
                if piece not in ln:
                    print("step %d: expected a block of '%s' points and cells in: %s"
                          % (k, piece, ln))
                    ok = False
        print("OK" if ok else "FAILED")
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
