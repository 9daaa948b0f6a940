"""Snapshots through the bindings, read back with h5py: the layout of io.h (groups, shapes,
dtypes, units), values against the world at each write, the XDMF beside the file, the
context manager, and bad input. Skipped without h5py (Debian: python3-h5py)."""
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import asphaltdem as adem

h5py = pytest.importorskip("h5py")


def _scene():
    w = adem.World(gravity=(0, 0, -200.0), lo=(-0.02, -0.02, -0.01), hi=(0.04, 0.04, 0.05),
                   threads=1)
    mastic, agg, steel = w.add_material(2000), w.add_material(2650), w.add_material(7800)
    for a in range(3):
        for b in range(a, 3):
            w.set_contact_model(a, b, adem.LinearModel(kn=1e4, ks=4e3, friction=0.4,
                                                       damping=0.2))
    r = 0.002
    pos = [(0.004 * i, 0.004 * j, r + 0.004 * k) for k in range(3) for j in range(3)
           for i in range(3)]
    w.add_balls(mastic, np.array(pos), np.full(len(pos), r))
    clump = w.add_clump(agg, [(0.002, 0.004, 0.014), (0.0045, 0.004, 0.014)], [0.0018, 0.0015])
    floor = adem.Plane(w, material=steel)
    wheel = adem.Cylinder(w, centre=(0.004, 0.004, 0.035), radius=0.01, half_length=0.005,
                          velocity=(0.5, 0, 0), material=steel)
    it = adem.Integrator(w, dt=1e-5, local_damping=0.1)
    return w, it, floor, wheel, clump


def test_snapshot_read_with_h5py(tmp_path):
    w, it, floor, wheel, clump = _scene()
    path = tmp_path / "run.h5"
    ref = []
    with adem.Snapshot(path) as snap:
        snap.add_fixture(floor, "floor")
        snap.add_fixture(wheel, "wheel")
        for k in range(3):
            it.run_steps(300 if k == 0 else 200)
            ref.append((w.stats()["time"], w.get("position"), w.get("orientation"),
                        w.contacts(), wheel.position()))
            snap.write(w)
            assert snap.step_count == k + 1
        assert "3 steps" in repr(snap)
    assert snap.closed
    with pytest.raises(adem.ClosedError):
        snap.write(w)
    with h5py.File(path, "r") as f:
        assert f.attrs["format"] == b"asphaltdem-snapshot"
        assert f.attrs["schema_version"] == adem.snapshot.SCHEMA_VERSION
        assert sorted(f) == ["step_000000", "step_000001", "step_000002"]
        for k, (t, bx, bq, con, wp) in enumerate(ref):
            g = f["step_%06d" % k]
            assert g.attrs["time"] == t and g.attrs["time_units"] == b"s"
            sp = g["spheres"]
            assert sp["position"].shape == (29, 3) and sp["position"].dtype == np.float64
            assert sp["position"].attrs["units"] == b"m"
            assert sp["velocity"].attrs["units"] == b"m/s"
            assert sp["radius"].shape == (29,) and sp["body"].dtype == np.int64
            assert sp["material"].dtype == np.int32
            assert sp["position"].compression == "gzip" and sp["position"].chunks is not None
            np.testing.assert_array_equal(sp["position"][:27], bx[:27])  # balls: their centre
            np.testing.assert_array_equal(sp["body"][27:], [clump, clump])
            b = g["bodies"]
            np.testing.assert_array_equal(b["position"][()], bx)
            np.testing.assert_array_equal(b["orientation"][()], bq)
            assert b["angular_velocity"].attrs["units"] == b"rad/s"
            np.testing.assert_array_equal(b["type"][()], [0] * 27 + [1])
            np.testing.assert_array_equal(b["material"][()], [0] * 27 + [1])
            c = g["contacts"]
            assert len(con) > 0 and c["body"].shape == (len(con), 2)
            np.testing.assert_array_equal(c["body"][()], con["body"])
            np.testing.assert_array_equal(c["bonded"][()], con["bond"])
            fn = np.einsum("ij,ij->i", con["force"], con["normal"])
            # (numpy may sum the dot product in another order: a rounding apart)
            np.testing.assert_allclose(c["normal_force"][()], fn, rtol=1e-15, atol=1e-20)
            assert c["normal_force"].attrs["units"] == b"N"
            # |F|^2 = Fn^2 + Fs^2 (to roundings of the split)
            f2 = np.einsum("ij,ij->i", con["force"], con["force"])
            np.testing.assert_allclose(c["normal_force"][()] ** 2 + c["shear_force"][()] ** 2,
                                       f2, rtol=1e-12)
            wh = g["fixtures/wheel"]
            assert wh["points"].shape == (98, 3) and wh["triangles"].shape == (192, 3)
            d = wh["points"][:96] - wp
            np.testing.assert_allclose(np.hypot(d[:, 0], d[:, 2]), 0.01, rtol=1e-12)
            assert g["fixtures/floor/points"].shape == (4, 3)
            assert (g["fixtures/floor/points"][:, 2] == 0).all()
    # the XDMF: three times, every data path in the file
    root = ET.parse(tmp_path / "run.xdmf").getroot()
    times = [float(e.get("Value")) for e in root.iter("Time")]
    assert times == [r[0] for r in ref]
    with h5py.File(path, "r") as f:
        for item in root.iter("DataItem"):
            fname, ds = item.text.strip().split(":")
            assert fname == "run.h5"
            dims = tuple(int(x) for x in item.get("Dimensions").split())
            assert f[ds].shape == dims
    w.close()


def test_snapshot_options_and_bad_input(tmp_path):
    w, it, floor, wheel, _ = _scene()
    with adem.Snapshot(tmp_path / "s.h5", contacts=False, one_file_per_step=True,
                       deflate=0) as snap:
        snap.write(w, 0.25)
        snap.write(w, 0.5)
    assert snap.xdmf_path == str(tmp_path / "s.xdmf")
    for k in range(2):
        with h5py.File(tmp_path / ("s_%06d.h5" % k), "r") as f:
            g = f["step_%06d" % k]
            assert "contacts" not in g and "fixtures" not in g
            assert g.attrs["time"] == 0.25 * (k + 1)
            assert g["spheres/position"].compression is None
    with pytest.raises(adem.Error, match="def->deflate = 10"):
        adem.Snapshot(tmp_path / "x.h5", deflate=10)
    with pytest.raises(adem.Error, match="cannot create"):
        adem.Snapshot(tmp_path / "no-such-folder" / "x.h5")
    snap = adem.Snapshot(tmp_path / "y.h5")
    with pytest.raises(adem.Error, match="name 'a/b'"):
        snap.add_fixture(floor, "a/b")
    snap.add_fixture(floor, "floor")
    w.close()
    with pytest.raises(adem.ClosedError):
        snap.write(w)
    snap.close()
    snap.close()


def test_read_snapshots_into_numpy(tmp_path):
    w, it, floor, wheel, clump = _scene()
    path = tmp_path / "series.h5"
    times, pos = [], []
    with adem.Snapshot(path) as snap:
        snap.add_fixture(floor, "floor")
        for k in range(3):
            it.run_steps(100)
            times.append(w.stats()["time"])
            pos.append(w.get("position"))
            snap.write(w)
    t, data = adem.read_snapshots(path, fields=("bodies/position", "contacts/normal_force",
                                                "no/such"))
    assert t.tolist() == times
    assert len(data["bodies/position"]) == 3
    for k in range(3):
        assert (data["bodies/position"][k] == pos[k]).all()  # written as read: exact
    assert all(x is None for x in data["no/such"])
    with pytest.raises(ValueError, match="not an asphaltdem snapshot"):
        bad = tmp_path / "bad.h5"
        with h5py.File(bad, "w") as f:
            f.attrs["format"] = "something else"
        adem.read_snapshots(bad)
