"""Core bindings: loading, errors, world state, contacts, fixtures, integrator and callbacks.

Worlds use threads=1 unless a test is about threads: the systems are tiny and OpenMP's start-up
per step would dominate the run time.
"""
import gc
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import asphaltdem as adem
from asphaltdem import _lib, _structs as S


def ball_world(**kw):
    kw.setdefault("threads", 1)
    return adem.World(**kw)


# ----------------------------------------------------------------------- loading, version

def test_version_and_major():
    n = adem.library_version_number
    assert n // 10000 == adem.EXPECTED_MAJOR == 0
    assert adem.library_version == "%d.%d.%d" % (n // 10000, n // 100 % 100, n % 100)
    assert os.path.exists(adem.library_path)
    adem.check_major(n)  # the running library passes
    with pytest.raises(ImportError, match="major 1"):
        adem.check_major(10203)


def _cc():
    for cc in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cc and shutil.which(cc):
            return cc
    return None


@pytest.mark.skipif(_cc() is None, reason="needs a C compiler to build a fake library")
def test_import_refuses_another_major(tmp_path):
    src = tmp_path / "fake.c"
    src.write_text('int adem_version_number(void) { return 10000; }\n'
                   'const char *adem_version(void) { return "1.0.0"; }\n')
    so = tmp_path / "libasphaltdem.so.1"
    subprocess.run([_cc(), "-shared", "-fPIC", str(src), "-o", str(so)], check=True)
    env = dict(os.environ, ASPHALTDEM_LIBRARY=str(so))
    r = subprocess.run([sys.executable, "-c", "import asphaltdem"], env=env,
                       capture_output=True, text=True)
    assert r.returncode != 0
    assert "ImportError" in r.stderr and "major 1" in r.stderr and "major version 0" in r.stderr


def test_import_fails_clearly_on_a_missing_library(tmp_path):
    env = dict(os.environ, ASPHALTDEM_LIBRARY=str(tmp_path / "nothing.so"))
    r = subprocess.run([sys.executable, "-c", "import asphaltdem"], env=env,
                       capture_output=True, text=True)
    assert r.returncode != 0 and "ASPHALTDEM_LIBRARY" in r.stderr


# ----------------------------------------------------------------------- errors

def test_error_carries_status_name_and_message():
    w = ball_world()
    m = w.add_material(2650)
    with pytest.raises(adem.Error) as ei:
        w.add_ball(m, (0, 0, 0), -0.001)
    e = ei.value
    assert isinstance(e, RuntimeError)
    assert e.status == -2 and e.name == "ADEM_ERR_INVALID" == adem.status_name(e.status)
    assert "radius" in e.message and "-0.001" in e.message
    assert e.message in str(e)


def test_unknown_material():
    w = ball_world()
    w.add_material(2650)
    with pytest.raises(adem.Error, match="material 7 is not defined") as ei:
        w.add_ball(7, (0, 0, 0), 1e-3)
    assert ei.value.name == "ADEM_ERR_RANGE"
    with pytest.raises(adem.Error, match="material 3"):
        adem.Box(w, (0, 0, 0), (1, 1, 1), 3)
    with pytest.raises(adem.Error, match=r"material pair \(0, 5\)"):
        w.set_contact_model(0, 5, adem.LinearModel())


def test_messages_name_the_bad_value():
    w = ball_world()
    m = w.add_material()
    with pytest.raises(adem.Error, match=r"radius\[2\] = 0"):  # all or nothing
        w.add_balls(m, np.zeros((3, 3)), [1e-3, 1e-3, 0.0])
    assert w.body_count == 0
    with pytest.raises(adem.Error, match=r"hi\[2\]"):
        adem.World(hi=(1, 1, -1))
    with pytest.raises(adem.Error, match="restitution"):
        adem.LinearModel(damping_mode="restitution", damping=1.5)
    with pytest.raises(adem.Error, match="density"):
        w.add_material(-1.0)
    with pytest.raises(adem.Error, match="n_pebbles = 0"):
        w.add_clump(m, np.zeros((0, 3)), np.zeros(0))
    with pytest.raises(adem.Error, match="body id 9 out of range"):
        w.set_fixed(9)
    box = adem.Box(w, (0, 0, 0), (1, 1, 1), m)
    with pytest.raises(adem.Error, match="wall 6 out of range") as ei:
        box.wall_force(6)
    assert ei.value.name == "ADEM_ERR_RANGE"
    it = adem.Integrator(w)  # automatic dt and no contact model: nothing to estimate from
    w.add_ball(m, (0.5, 0.5, 0.5), 1e-3)
    with pytest.raises(adem.Error, match="no contact model") as ei:
        it.run_steps(1)
    assert ei.value.name == "ADEM_ERR_STATE"


def test_null_and_uninitialised_defs_through_the_raw_api():
    with pytest.raises(adem.Error, match="argument 'out' is NULL") as ei:
        _lib.call(_lib.lib.adem_world_create, None, None)
    assert ei.value.name == "ADEM_ERR_NULL" and ei.value.status == -1
    import ctypes
    raw = S.WorldDef()  # never passed through adem_world_def_init
    out = ctypes.c_void_p()
    with pytest.raises(adem.Error, match="not initialised") as ei:
        _lib.call(_lib.lib.adem_world_create, ctypes.byref(out), ctypes.byref(raw))
    assert ei.value.name == "ADEM_ERR_UNINIT" and out.value is None


def test_python_side_argument_checks():
    w = ball_world()
    m = w.add_material()
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        w.add_balls(m, np.zeros((4, 2)), 1e-3)
    with pytest.raises(ValueError, match="radius"):
        w.add_balls(m, np.zeros((4, 3)), np.ones(3))
    with pytest.raises(ValueError, match="3 components"):
        w.add_ball(m, (0, 0), 1e-3)
    w.add_ball(m, (0, 0, 0), 1e-3)
    with pytest.raises(ValueError, match="unknown state field"):
        w.get("colour")
    with pytest.raises(ValueError, match="read only"):
        w.set("force", np.zeros((1, 3)))
    with pytest.raises(ValueError, match="damping_mode"):
        adem.LinearModel(damping_mode="viscous")


def test_use_after_close_raises():
    with ball_world() as w:
        m = w.add_material()
        w.add_ball(m, (0.5, 0.5, 0.5), 1e-3)
        box = adem.Box(w, (0, 0, 0), (1, 1, 1), m)
        it = adem.Integrator(w, dt=1e-5)
    assert w.closed and not box.alive
    for call in (lambda: w.add_ball(m, (0, 0, 0), 1e-3), lambda: w.get("position"),
                 lambda: box.position(0), lambda: it.run_steps(1), lambda: it.dt,
                 lambda: adem.Integrator(w), lambda: adem.Plane(w)):
        with pytest.raises(adem.ClosedError, match="closed"):
            call()
    assert issubclass(adem.ClosedError, adem.Error)
    w.close()  # idempotent
    it.close()
    model = adem.LinearModel()
    model.close()
    w2 = ball_world()
    w2.add_material()
    with pytest.raises(adem.ClosedError):
        w2.set_contact_model(0, 0, model)


def test_close_inside_a_callback_is_refused():
    w = ball_world(gravity=(0, 0, 0))
    m = w.add_material()
    w.add_ball(m, (0.5, 0.5, 0.5), 1e-3)
    it = adem.Integrator(w, dt=1e-5)
    with pytest.raises(adem.Error, match="close"):
        it.run_steps(5, lambda world, step, t: world.close())
    assert not w.closed and w.stats()["steps"] == 1
    fx = adem.Plane(w, point=(0, 0, 0))
    with pytest.raises(adem.Error, match="during a run"):
        it.run_steps(5, lambda world, step, t: fx.destroy())
    fx.destroy()
    assert w.fixtures == ()


# ----------------------------------------------------------------------- world and state

def test_state_round_trip_and_shapes():
    w = ball_world()
    m = w.add_material(2000.0, name="mastic")
    rng = np.random.default_rng(3)
    pos = rng.uniform(0.1, 0.9, (5, 3))
    r = rng.uniform(1e-3, 2e-3, 5)
    assert w.add_balls(m, pos, r) == 0
    assert w.add_ball(m, (0.5, 0.5, 0.5), 1e-3) == 5
    assert (w.body_count, w.sphere_count, w.material_count, len(w)) == (6, 6, 1, 6)
    np.testing.assert_array_equal(w.get("position")[:5], pos)
    np.testing.assert_array_equal(w.get("radius")[:5], r)
    np.testing.assert_allclose(w.get("mass")[:5], 2000.0 * 4.0 / 3.0 * math.pi * r ** 3,
                               rtol=1e-15)  # the same formula up to the order of the products
    for f, shape in (("position", (6, 3)), ("velocity", (6, 3)), ("angvel", (6, 3)),
                     ("force", (6, 3)), ("torque", (6, 3)), ("orientation", (6, 4)),
                     ("radius", (6,)), ("mass", (6,)), ("displacement", (6, 3))):
        assert w.get(f).shape == shape
    np.testing.assert_array_equal(w.get("orientation"), np.tile([1.0, 0, 0, 0], (6, 1)))
    v = rng.normal(size=(6, 3))
    w.set("velocity", v)
    np.testing.assert_array_equal(w.get("velocity"), v)
    w.set("velocity", np.zeros((2, 3)), first=2)
    np.testing.assert_array_equal(w.get("velocity", first=2, count=2), 0.0)
    np.testing.assert_array_equal(w.get("velocity", first=4), v[4:])
    # a Fortran-ordered or integer input is accepted (converted once)
    w.set("position", np.asfortranarray(pos))
    w.set("angvel", np.ones((6, 3), dtype=int))
    np.testing.assert_array_equal(w.get("angvel"), 1.0)
    info = w.body_info(5)
    assert info == {"kind": "ball", "material": m, "n_spheres": 1}
    mp = w.mass_props(5)
    assert mp["volume"] == pytest.approx(4 / 3 * math.pi * 1e-9, rel=1e-15)
    s = w.stats()
    assert s["bodies"] == 6 and s["steps"] == 0 and s["time"] == 0.0
    assert isinstance(w.state_hash(), int)


def test_get_out_fills_in_place():
    w = ball_world()
    m = w.add_material()
    w.add_balls(m, np.random.default_rng(0).uniform(0, 1, (7, 3)), 1e-3)
    buf = np.full((7, 3), np.nan)
    res = w.get("position", out=buf)
    assert res is buf and np.shares_memory(res, buf)
    np.testing.assert_array_equal(buf, w.get("position"))
    q = np.empty((7, 4))
    assert w.get("orientation", out=q) is q
    r = np.empty(7)
    assert w.get("radius", out=r) is r and np.all(r == 1e-3)
    # a view into a bigger C-contiguous block is fine too: rows 2..4 of a (10, 3) buffer
    big = np.zeros((10, 3))
    view = big[2:5]
    w.get("position", out=view, first=0, count=3)
    np.testing.assert_array_equal(big[2:5], w.get("position")[:3])
    for bad in (np.empty((7, 3), dtype=np.float32), np.empty((3, 7)).T, np.empty((6, 3)),
                np.empty((7, 3, 1)), np.empty(21), [[0.0] * 3] * 7):
        with pytest.raises(ValueError):
            w.get("position", out=bad)
    ro = np.empty((7, 3))
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="writeable"):
        w.get("position", out=ro)


def test_clump_of_separate_pebbles_is_exact():
    # centred on the origin: moments taken about a far origin would cancel digits
    w = ball_world(lo=(-1, -1, -1))
    m = w.add_material(2650)
    R = 1e-3
    pp = np.array([[-1.5 * R, 0.0, 0.0], [1.5 * R, 0.0, 0.0]])
    cid = w.add_clump(m, pp, [R, R])
    assert w.body_info(cid) == {"kind": "clump", "material": m, "n_spheres": 2}
    assert w.sphere_count == 2 and w.body_count == 1
    mp = w.mass_props(cid)
    m1 = 2650 * 4 / 3 * math.pi * R ** 3
    # no overlap: the union is exact (world.h); 1e-12 covers the summation order
    assert mp["mass"] == pytest.approx(2 * m1, rel=1e-12)
    np.testing.assert_allclose(mp["centre"], [0, 0, 0], atol=1e-12 * R)
    # principal moments: 2 x (2/5 m R^2) about the axis, + 2 m d^2 across it (d = 1.5 R)
    i_axis = 2 * 0.4 * m1 * R ** 2
    i_cross = i_axis + 2 * m1 * (1.5 * R) ** 2
    np.testing.assert_allclose(mp["inertia"], [i_axis, i_cross, i_cross], rtol=1e-12)
    q = w.get("orientation")
    assert q.shape == (1, 4) and abs(np.linalg.norm(q[0]) - 1) < 1e-14
    assert w.get("radius")[0] == pytest.approx(2.5 * R, rel=1e-12)


def test_contacts_structured_array():
    w = ball_world(gravity=(0, 0, 0), lo=(-0.01,) * 3, hi=(0.01,) * 3)
    m = w.add_material()
    w.set_contact_model(m, m, adem.LinearModel(kn=1e4))
    R, d = 1e-3, 1e-5
    w.add_balls(m, [(-R + d / 2, 0, 0), (R - d / 2, 0, 0)], R)
    assert len(w.contacts()) == 0  # no step yet: no contact list
    it = adem.Integrator(w, dt=1e-9)
    it.run_steps(1)
    c = w.contacts()
    assert c.dtype == adem.CONTACT_DTYPE and c.shape == (1,)
    assert tuple(c["body"][0]) == (0, 1) and tuple(c["material"][0]) == (m, m)
    np.testing.assert_allclose(c["normal"][0], [1, 0, 0], atol=1e-12)
    assert c["overlap"][0] == pytest.approx(d, rel=1e-3)  # moved for 1 ns only
    assert c["force"][0][0] == pytest.approx(1e4 * c["overlap"][0], rel=1e-12)
    dd = w.contacts(as_dict=True)
    assert set(dd) == set(adem.CONTACT_DTYPE.names) and dd["point"].shape == (1, 3)
    assert w.stats()["contacts"] == 1


def test_burgers_bonds_hold_and_break():
    for strength, intact in ((0.0, True), (1e-6, False)):
        w = ball_world(gravity=(0, 0, 0), lo=(-0.01,) * 3, hi=(0.01,) * 3)
        m = w.add_material(2650)
        model = adem.BurgersModel(K_mn=1e3, C_mn=math.inf, K_kn=math.inf, C_kn=0.0,
                                  tensile_strength=strength)
        assert model.law == "burgers"
        w.set_contact_model(m, m, model)
        R, gap = 1e-3, 1e-6
        w.add_balls(m, [(-R - gap / 2, 0, 0), (R + gap / 2, 0, 0)], R)
        assert w.bond_contacts(m, m, 2 * gap) == 1
        assert w.bond_counts() == (1, 0)
        w.set("velocity", [(-1e-3, 0, 0), (1e-3, 0, 0)])
        it = adem.Integrator(w, dt=1e-6)
        it.run_steps(1)
        assert w.bond_counts() == ((1, 0) if intact else (0, 1))
        it.run_steps(199)
        # (a broken bond is forgotten with its pair once the spheres are apart)
        assert w.bond_counts()[0] == (1 if intact else 0)
        v1 = w.get("velocity")[1, 0]
        if intact:
            # the bond pulls back: a spring of 1e3 N/m on m_eff = m/2 turns the motion round
            # within a quarter period (~120 steps of 1 us)
            assert v1 < 0
        else:
            # broken at 1e-6 N of tension, i.e. after ~1e-9 m of stretch: nearly free flight
            assert v1 > 0.99e-3
    with pytest.raises(adem.Error, match="gap"):
        w.bond_contacts(m, m, 1.0)  # beyond the neighbour skin


def test_bonds_add_beyond_the_skin():
    # two balls 1 mm apart (five times the automatic skin of 0.2 mm): bonds_add bonds them
    # unloaded; pulled apart, the bond (a spring of 1e3 N/m) turns the motion round
    w = ball_world(gravity=(0, 0, 0), lo=(-0.01,) * 3, hi=(0.01,) * 3)
    m = w.add_material(2650)
    w.set_contact_model(m, m, adem.BurgersModel(K_mn=1e3, C_mn=math.inf, K_kn=math.inf,
                                                C_kn=0.0))
    R, gap = 1e-3, 1e-3
    w.add_balls(m, [(-R - gap / 2, 0, 0), (R + gap / 2, 0, 0)], R)
    assert w.bonds_add([(0, 1)]) == 1
    assert w.bonds_add(np.array([[1, 0]])) == 0  # bonded already
    assert w.bond_counts() == (1, 0)
    it = adem.Integrator(w, dt=1e-6)
    it.run_steps(2)
    assert np.all(w.get("velocity") == 0)  # unloaded at its distance
    w.set("velocity", [(-1e-3, 0, 0), (1e-3, 0, 0)])
    it.run_steps(200)
    assert w.get("velocity")[1, 0] < 0
    with pytest.raises(adem.Error) as e:
        w.bonds_add([(0, 5)])
    assert e.value.name == "ADEM_ERR_RANGE" and "sphere_ids[1] = 5" in e.value.message
    if adem.has_material:
        mic = adem.material.micro_from_macro((50e6, 5e9, 12e6, 180e6), 2e-3, 0.35)
        bm = adem.BurgersModel.from_micro(mic, friction=0.2)
        assert bm.definition["K_mn"] == mic.K_mn and bm.definition["friction"] == 0.2


# ----------------------------------------------------------------------- dynamics

def test_free_fall_matches_analytic():
    g = np.array([0.0, 0.0, -9.81])
    w = ball_world(gravity=g)
    m = w.add_material(2650)
    x0, v0 = np.array([0.2, 0.3, 0.9]), np.array([0.05, -0.02, 0.5])
    w.add_ball(m, x0, 1e-3)
    w.set("velocity", [v0])
    dt, n = 1e-4, 2000
    it = adem.Integrator(w, dt=dt)
    assert it.dt == dt
    assert it.run_steps(n) is True
    # Velocity Verlet is exact for a constant force, for any step: only rounding is left,
    # n steps of ~1e-16 relative each, so 1e-12 relative.
    t = n * dt
    np.testing.assert_allclose(w.get("position")[0], x0 + v0 * t + 0.5 * g * t * t,
                               rtol=1e-12, atol=0)
    np.testing.assert_allclose(w.get("velocity")[0], v0 + g * t, rtol=1e-12, atol=0)
    np.testing.assert_allclose(w.get("displacement")[0], v0 * t + 0.5 * g * t * t,
                               rtol=1e-11, atol=0)  # a difference of positions near 1
    # run_until makes whole steps: it ends within one step below the time; still exact
    t_end = 0.2345
    assert it.run_until(t_end) is True
    t_end = w.stats()["time"]
    assert 0.2345 - dt < t_end <= 0.2345
    np.testing.assert_allclose(w.get("position")[0], x0 + v0 * t_end + 0.5 * g * t_end ** 2,
                               rtol=1e-12, atol=0)
    np.testing.assert_allclose(w.get("force")[0], w.get("mass")[0] * g, rtol=1e-14)


@pytest.mark.parametrize("e", [0.5, 0.9])
def test_two_ball_restitution(e):
    R, v = 1e-3, 0.1
    w = ball_world(gravity=(0, 0, 0), lo=(-0.01,) * 3, hi=(0.01,) * 3)
    m = w.add_material(2650)
    kn = 1e5
    w.set_contact_model(m, m, adem.LinearModel(kn=kn, damping_mode="restitution", damping=e,
                                               friction=0.0))
    gap = 1e-6
    w.add_balls(m, [(-R - gap, 0, 0), (R + gap, 0, 0)], R)
    w.set("velocity", [(v, 0, 0), (-v, 0, 0)])
    mass = w.get("mass")[0]
    omega = math.sqrt(kn / (mass / 2))
    # dt = 1/100 of 1/omega, ~1/300 of the contact: the discrete dashpot then errs by ~0.1-0.3 %
    it = adem.Integrator(w, dt=0.01 / omega)
    touched = []

    def apart(world, step, time):
        touched.append(world.stats()["contacts"])
        x = world.get("position")
        return x[1, 0] - x[0, 0] > 2 * (R + gap)

    assert it.run_until(1e-2, apart) is False  # stopped by the callback after the rebound
    assert max(touched) == 1
    vel = w.get("velocity")
    e_measured = (vel[1, 0] - vel[0, 0]) / (2 * v)
    # the linear dashpot with ratio -ln e / sqrt(pi^2 + ln^2 e) gives exactly e in continuous
    # time (attraction kept, clip_attraction=False); 1 % covers the time discretisation
    assert e_measured == pytest.approx(e, rel=0.01)
    # momentum: equal masses, opposite velocities, to rounding
    assert abs(vel[0, 0] + vel[1, 0]) < 1e-12 * v


def _settle_world(threads=1):
    R, L, H = 1e-3, 6e-3, 0.02
    w = adem.World(lo=(0, 0, 0), hi=(L, L, H), threads=threads)
    grain, wall = w.add_material(2650), w.add_material(2650)
    kn = 1e3
    w.set_contact_model(grain, grain, adem.LinearModel(kn=kn, ks=kn * 2 / 7, friction=0.3,
                                                       damping=0.3))
    # frictionless walls: the side walls then carry no vertical load (see the test)
    w.set_contact_model(grain, wall, adem.LinearModel(kn=kn, ks=kn * 2 / 7, friction=0.0,
                                                      damping=0.3))
    box = adem.Box(w, (0, 0, 0), (L, L, H), wall)
    rng = np.random.default_rng(1)
    pts = [((i + 0.5) * L / 3, (j + 0.5) * L / 3, 1.05e-3 + k * 2.1e-3)
           for k in range(2) for i in range(3) for j in range(3)]
    pts = np.array(pts) + rng.uniform(-5e-5, 5e-5, (len(pts), 3))
    w.add_balls(grain, pts, R * (0.9 + 0.1 * rng.random(len(pts))))
    return w, box


def test_settle_in_box_floor_carries_the_weight():
    w, box = _settle_world()
    it = adem.Integrator(w, local_damping=0.7)
    weight = w.get("mass").sum() * 9.81
    for _ in range(100):  # at most 1.5 s of settling; ~0.4 s is needed
        it.run_steps(1000)
        s = w.stats()
        if s["ke_trans"] + s["ke_rot"] < 1e-14:
            break
    assert s["ke_trans"] + s["ke_rot"] < 1e-14, "the pack did not settle"
    floor = box.wall_force(adem.Box.ZMIN)
    # Equilibrium: with frictionless walls the side walls push horizontally only, so the floor
    # alone balances the weight, up to the pack's residual vertical momentum change, which is
    # ~1e-5 W once the kinetic energy is below 1e-14 J (velocities ~ 3e-5 m/s); 1e-3 W is a
    # margin of ~30 on that.
    assert floor[2] == pytest.approx(-weight, rel=1e-3)
    assert abs(floor[0]) < 1e-12 and abs(floor[1]) < 1e-12
    assert box.wall_force(adem.Box.ZMAX)[2] == 0.0 and box.contact_count(adem.Box.ZMAX) == 0
    assert box.contact_count(adem.Box.ZMIN) >= 3
    for i in range(4):
        f = box.wall_force(i)
        assert f[2] == 0.0  # no friction on the side walls
    np.testing.assert_array_equal(box.position(adem.Box.ZMAX), [6e-3, 6e-3, 0.02])  # hi
    assert w.stats()["contacts"] > 0


def test_timings_breakdown():
    w, _box = _settle_world()
    it = adem.Integrator(w, local_damping=0.7)
    assert w.timings()["steps"] == 0
    it.run_steps(500)
    t = w.timings(reset=True)
    assert t["steps"] == 500
    parts = t["integrate"] + t["neighbour"] + t["pair"] + t["wall"] + t["fixture"]
    assert t["pair"] > 0 and t["integrate"] > 0 and 0.5 * t["total"] <= parts <= t["total"]
    assert 0 < t["busy"] <= t["busy_max"] <= t["total"]
    assert w.timings()["steps"] == 0 and w.timings()["total"] == 0.0


def test_results_do_not_depend_on_threads():
    hashes = []
    for threads in (1, 3):
        w, _box = _settle_world(threads)
        it = adem.Integrator(w, local_damping=0.7)
        it.run_steps(3000)
        hashes.append(w.state_hash())
        w.set_threads(2)  # accepted on the fly
    assert hashes[0] == hashes[1]


def test_critical_dt_and_dt_setter():
    w = ball_world()
    m = w.add_material(2650)
    w.set_contact_model(m, m, adem.LinearModel(kn=1e4, ks=0.0))
    w.add_ball(m, (0.5, 0.5, 0.5), 1e-3)
    it = adem.Integrator(w, safety=0.5)
    mass = w.get("mass")[0]
    dc = it.critical_dt()
    # at most the translational estimate sqrt(m / (kn + ks)) of one contact with the stiffest
    # model the material can meet (the rotational one may be smaller)
    assert 0 < dc <= math.sqrt(mass / 1e4) * (1 + 1e-12)
    assert it.dt == 0.0  # automatic, not estimated yet
    it.run_steps(1)
    assert it.dt == pytest.approx(0.5 * dc, rel=1e-12)
    it.dt = 1e-6
    assert it.dt == 1e-6
    with pytest.raises(adem.Error, match="dt"):
        it.dt = -1.0


def test_external_force_and_fixed():
    w = ball_world(gravity=(0, 0, 0))
    m = w.add_material(2650)
    a, b = w.add_ball(m, (0.4, 0.5, 0.5), 1e-3), w.add_ball(m, (0.6, 0.5, 0.5), 1e-3)
    w.set_external_force(a, (1e-5, 0, 0), t=(0, 0, 1e-9))
    w.set_external_force(b, (1e-5, 0, 0))
    w.set_fixed(b)
    it = adem.Integrator(w, dt=1e-4)
    it.run_steps(100)
    assert w.get("velocity")[a, 0] > 0 and w.get("angvel")[a, 2] > 0
    np.testing.assert_array_equal(w.get("velocity")[b], 0.0)
    w.set_fixed(b, False)
    it.run_steps(10)
    assert w.get("velocity")[b, 0] > 0


def test_plane_fixture_moves():
    w = ball_world()
    m = w.add_material()
    p = adem.Plane(w, point=(0, 0, 0.1), normal=(0, 0, 2), velocity=(0, 0, 1e-3), material=m)
    assert w.fixtures == (p,) and p.world is w
    np.testing.assert_array_equal(p.position(), [0, 0, 0.1])
    p.translate((0, 0, 0.05))
    np.testing.assert_allclose(p.position(), [0, 0, 0.15], rtol=1e-15)
    w.add_ball(m, (0.5, 0.5, 0.5), 1e-3)
    it = adem.Integrator(w, dt=1e-3)
    it.run_steps(10)
    np.testing.assert_allclose(p.position(), [0, 0, 0.15 + 10 * 1e-6], rtol=1e-12)
    p.set_velocity((0, 0, 0))
    assert p.contact_count() == 0 and np.all(p.wall_force() == 0)


# ----------------------------------------------------------------------- callbacks

def test_step_callback_stops_the_run():
    w = ball_world(gravity=(0, 0, -1))
    m = w.add_material()
    w.add_ball(m, (0.5, 0.5, 0.5), 1e-3)
    it = adem.Integrator(w, dt=1e-4)
    seen = []

    def cb(world, step, time):
        assert world is w
        seen.append((step, time))
        return step == 5

    assert it.run_steps(100, cb) is False
    assert [s for s, _ in seen] == [1, 2, 3, 4, 5]
    assert seen[-1][1] == pytest.approx(5e-4, rel=1e-12)
    assert w.stats()["steps"] == 5
    assert it.run_steps(3) is True  # the world carries on
    assert w.stats()["steps"] == 8
    assert it.run_until(1.5e-3, lambda *_: False) is True
    assert it.run_until(1e-2, lambda world, step, t: t >= 2e-3) is False
    assert w.stats()["time"] == pytest.approx(2e-3, rel=1e-9)


def test_user_fixture_applies_a_force():
    w = ball_world(gravity=(0, 0, 0))
    m = w.add_material(2650)
    ball = w.add_ball(m, (0.5, 0.5, 0.5), 1e-3)
    mass = w.get("mass")[ball]
    F = 2e-4
    calls = []

    def push(world, time, dt):
        calls.append((time, dt))
        world.set_external_force(ball, (F, 0, 0))

    adem.UserFixture(w, push)  # no Python reference kept: the world keeps it
    gc.collect()
    dt, n = 1e-4, 1000
    it = adem.Integrator(w, dt=dt)
    assert it.run_steps(n) is True
    # once when the run sets up the forces of the initial state (at t = 0), then once per step
    # with the time at the end of the step (fixture.h)
    assert len(calls) == n + 1
    assert calls[0][0] == 0.0
    assert calls[1] == (pytest.approx(dt, rel=1e-12), dt)
    assert calls[-1][0] == pytest.approx(n * dt, rel=1e-12)
    a, t = F / mass, n * dt
    v = w.get("velocity")[ball]
    # The force is set inside the first step, after that step's first half kick, so the
    # motion lags the analytic a t by at most one half step: |v - a t| <= a dt.
    assert abs(v[0] - a * t) <= a * dt and v[1] == 0.0 and v[2] == 0.0
    assert abs(w.get("displacement")[ball, 0] - 0.5 * a * t * t) <= a * t * dt
    assert len(w.fixtures) == 1 and isinstance(w.fixtures[0], adem.UserFixture)


def test_user_fixture_stops_the_run():
    w = ball_world(gravity=(0, 0, 0))
    m = w.add_material()
    w.add_ball(m, (0.5, 0.5, 0.5), 1e-3)
    adem.UserFixture(w, lambda world, t, dt: t > 2.5e-4)
    it = adem.Integrator(w, dt=1e-4)
    assert it.run_steps(10) is False
    assert w.stats()["steps"] == 3  # the stopping step is completed (fixture.h)


class Boom(Exception):
    pass


def test_exception_in_step_callback_propagates():
    w = ball_world(gravity=(0, 0, 0))
    m = w.add_material()
    w.add_ball(m, (0.5, 0.5, 0.5), 1e-3)
    it = adem.Integrator(w, dt=1e-4)
    err = Boom("at step 3")

    def cb(world, step, time):
        if step == 3:
            raise err

    with pytest.raises(Boom) as ei:
        it.run_steps(10, cb)
    assert ei.value is err
    assert any("stopped the run at step 3" in n for n in getattr(err, "__notes__", [""]))
    assert w.stats()["steps"] == 3
    assert it.run_steps(2) is True  # nothing left pending
    with pytest.raises(KeyboardInterrupt):  # also BaseException, e.g. Ctrl-C in a callback
        it.run_steps(10, lambda *a: (_ for _ in ()).throw(KeyboardInterrupt()))


def test_exception_in_user_fixture_propagates():
    w = ball_world(gravity=(0, 0, 0))
    m = w.add_material()
    w.add_ball(m, (0.5, 0.5, 0.5), 1e-3)

    def bad(world, time, dt):
        if time > 2.5e-4:
            raise ZeroDivisionError("fixture failed")

    fx = adem.UserFixture(w, bad)
    it = adem.Integrator(w, dt=1e-4)
    with pytest.raises(ZeroDivisionError, match="fixture failed"):
        it.run_steps(10)
    fx.destroy()
    assert it.run_steps(2) is True


def test_callback_type_errors():
    w = ball_world()
    with pytest.raises(TypeError):
        adem.UserFixture(w, 42)
    it = adem.Integrator(w, dt=1e-4)
    with pytest.raises(TypeError):
        it.run_steps(1, callback="not callable")


def test_plane_mode_and_density_scaling_raise():
    # plane mode keeps y to the bit (v_y is 0 exactly); "raise" is density scaling mode 2
    w = ball_world(gravity=(0.0, -3.0, -9.81))
    m = w.add_material()
    w.set_contact_model(m, m, adem.LinearModel(kn=1e5))
    w.add_ball(m, (0.5, 0.5, 0.5), 1e-3)
    w.set("velocity", np.array([[0.1, 0.2, 0.3]]))
    it = adem.Integrator(w, dt=1e-6, plane_axis=1, density_scaling="raise")
    d = it.definition
    assert d["plane_axis"] == 1 and d["density_scaling"] == "raise"
    assert d["min_body_mass"] == 0.0
    it.run_steps(20)
    x = w.get("position")
    assert x[0, 1] == 0.5 and w.get("velocity")[0, 1] == 0.0
    added, factor = it.mass_scaling()
    assert added >= 0.0 and factor >= 1.0
    with pytest.raises(adem.Error, match="plane_axis"):
        adem.Integrator(w, dt=1e-6, plane_axis=3)
    with pytest.raises(ValueError, match="density_scaling"):
        adem.Integrator(w, dt=1e-6, density_scaling="some")
    assert adem.Integrator(w).definition["plane_axis"] == -1
    w.close()


def test_contact_states_move_a_creep_into_another_world():
    """The bond's history read from one world and written into a fresh one: the creep goes on
    there step for step (the C test contact_state_transplant checks it against the curve)."""
    def pair():
        w = ball_world(gravity=(0, 0, 0), lo=(-0.01,) * 3, hi=(0.01,) * 3)
        m = w.add_material(2650)
        w.set_contact_model(m, m, adem.BurgersModel(K_mn=1e5, C_mn=2e3, K_kn=1e4, C_kn=100))
        R = 1e-3
        w.add_balls(m, [(-R, 0, 0), (R, 0, 0)], R)
        w.set_fixed(0, True)
        assert w.bond_contacts(m, m, 1e-9) == 1
        w.set_external_force(1, (0.5, 0, 0))
        return w, adem.Integrator(w, dt=1e-6)
    wa, ia = pair()
    assert len(wa.contact_states()) == 1  # the bond, before the first step
    ia.run_steps(3000)
    cs = wa.contact_states()
    assert cs.dtype == adem.CONTACT_STATE_DTYPE and cs.shape == (1,)
    assert tuple(cs["sphere"][0]) == (0, 1) and tuple(cs["image"][0]) == (0, 0, 0)
    assert cs["law"][0] == 1 and cs["width"][0] == 10 and cs["state"][0][0] == 1.0
    assert cs["state"][0][2] < 0  # the bond is in tension
    wb, ib = pair()
    for f in ("position", "velocity"):
        wb.set(f, wa.get(f))
    assert wb.set_contact_states(cs) == 1
    ia.run_steps(500)
    ib.run_steps(500)
    assert wa.state_hash() == wb.state_hash()
    bad = cs.copy()
    bad["state"][0][3] = np.nan
    with pytest.raises(adem.Error, match=r"in\[0\]\.state\[3\]"):
        wb.set_contact_states(bad)
