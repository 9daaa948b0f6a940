"""asphaltdem.checkpoint_write / checkpoint_restore / checkpoint_extra (io.h) on a plain world:
a run that checkpoints at step k, goes on, and a fresh world of the same make-up restored from
the checkpoint that goes on the same number of steps end with the same adem_world_state_hash
and the same contact forces, bit for bit (also against the run never stopped, and restored on
2 threads); extras come back; a mismatched world and a bad file raise and leave the world as
it was."""
import numpy as np
import pytest

import asphaltdem as adem

pytestmark = pytest.mark.skipif(not adem.has_checkpoint, reason="no checkpoint functions")

K, M = 400, 300  # steps before the checkpoint and after it


def scene(threads=1, n_side=3):
    """Bonded Burger's mastic balls (a lattice of touching balls: Kelvin and Maxwell state in
    every bond), a frictional two-pebble clump falling on them (shear springs), a floor and a
    cylinder moving over them (fixture state), local damping."""
    w = adem.World(gravity=(0, 0, -200.0), lo=(-0.02, -0.02, -0.01), hi=(0.04, 0.04, 0.05),
                   threads=threads)
    mastic, agg, steel = w.add_material(2000), w.add_material(2650), w.add_material(7800)
    w.set_contact_model(mastic, mastic, adem.BurgersModel(K_mn=1e4, C_mn=50.0, K_kn=5e3,
                                                          C_kn=5.0, K_ms=4e3, C_ms=20.0,
                                                          K_ks=2e3, C_ks=2.0, friction=0.5))
    lin = adem.LinearModel(kn=1e4, ks=4e3, friction=0.4, damping=0.2)
    for a, b in ((mastic, agg), (mastic, steel), (agg, agg), (agg, steel), (steel, steel)):
        w.set_contact_model(a, b, lin)
    r = 0.002
    pos = [(2 * r * i, 2 * r * j, r + 2 * r * k) for k in range(3) for j in range(n_side)
           for i in range(3)]
    w.add_balls(mastic, np.array(pos), np.full(len(pos), r))
    w.bond_contacts(mastic, mastic, 1e-9)
    w.add_clump(agg, [(0.002, 0.004, 0.016), (0.0045, 0.004, 0.016)], [0.0018, 0.0015])
    adem.Plane(w, material=steel)
    adem.Cylinder(w, centre=(0.004, 0.004, 0.032), radius=0.01, half_length=0.005,
                  velocity=(0.5, 0, 0), material=steel)
    it = adem.Integrator(w, dt=1e-5, local_damping=0.1)
    return w, it


def forces(w):
    c = w.contacts()
    return c["body"].copy(), c["force"].copy()


def test_restart_is_bit_identical(tmp_path):
    path = str(tmp_path / "run.ckpt.h5")
    # the run never stopped
    w0, it0 = scene()
    assert w0.bond_counts()[0] > 0  # the lattice is bonded
    it0.run_steps(K + M)
    want, (wb, wf) = w0.state_hash(), forces(w0)
    assert len(wf) > 0
    w0.close()
    # the run that writes the checkpoint at step K and goes on
    w1, it1 = scene()
    it1.run_steps(K)
    h_k = w1.state_hash()
    adem.checkpoint_write(path, w1, it1, extra={"counter": [1.0, 2.5, -3.0], "empty": []})
    assert w1.state_hash() == h_k  # writing does not touch the state
    it1.run_steps(M)
    assert w1.state_hash() == want
    w1.close()
    # fresh worlds of the same make-up, restored, on 1 and 2 threads
    for threads in (1, 2):
        w2, it2 = scene(threads)
        assert w2.state_hash() != h_k
        adem.checkpoint_restore(w2, it2, path)
        assert w2.state_hash() == h_k
        assert w2.stats()["steps"] == K
        it2.run_steps(M)
        assert w2.state_hash() == want, "restored on %d threads" % threads
        b, f = forces(w2)
        assert np.array_equal(b, wb) and np.array_equal(f, wf)  # the same forces, bit for bit
        w2.close()
    np.testing.assert_array_equal(adem.checkpoint_extra(path, "counter"), [1.0, 2.5, -3.0])
    assert adem.checkpoint_extra(path, "empty").shape == (0,)
    with pytest.raises(adem.Error) as e:
        adem.checkpoint_extra(path, "nothing")
    assert e.value.name == "ADEM_ERR_RANGE"


def test_bad_restores_leave_the_world(tmp_path):
    path = str(tmp_path / "run.ckpt.h5")
    w1, it1 = scene()
    it1.run_steps(50)
    adem.checkpoint_write(path, w1, it1)
    # a world of another make-up (fewer balls)
    w2, it2 = scene(n_side=2)
    h = w2.state_hash()
    with pytest.raises(adem.Error) as e:
        adem.checkpoint_restore(w2, it2, path)
    assert e.value.name == "ADEM_ERR_STATE" and "adem_io_checkpoint_restore" in str(e.value)
    assert w2.state_hash() == h
    # not a checkpoint; no file; an integrator of another world
    bad = tmp_path / "bad.h5"
    bad.write_bytes(b"not hdf5 at all")
    with pytest.raises(adem.Error) as e:
        adem.checkpoint_restore(w2, it2, str(bad))
    assert e.value.name == "ADEM_ERR_FORMAT"
    with pytest.raises(adem.Error) as e:
        adem.checkpoint_restore(w2, it2, str(tmp_path / "missing.h5"))
    assert e.value.name == "ADEM_ERR_IO"
    with pytest.raises(adem.Error) as e:
        adem.checkpoint_restore(w2, it1, path)
    assert e.value.name == "ADEM_ERR_INVALID"
    assert w2.state_hash() == h
    with pytest.raises(ValueError, match="one-dimensional"):
        adem.checkpoint_write(path, w1, it1, extra={"m": np.zeros((2, 2))})
    with pytest.raises(adem.Error) as e:
        adem.checkpoint_write(path, w1, it1, extra={"a/b": [1.0]})
    assert e.value.name == "ADEM_ERR_INVALID"
    w1.close()
    w2.close()
