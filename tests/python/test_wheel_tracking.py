"""Bindings of wheel_tracking.h (the wheel, the virtual wheel tracking test), skipped when the
library lacks it. Set-ups follow tests/analysis/test_wheel.c, kept small."""
import math

import numpy as np
import pytest

import asphaltdem as adem
from asphaltdem import wheel_tracking as WT

if not WT.has_wheel_tracking:
    pytest.skip("the library does not export wheel_tracking.h: missing %s"
                % ", ".join(WT.wheel_tracking_missing), allow_module_level=True)


# ---------------------------------------------------------------- defaults

def test_wheel_defaults_are_the_c_ones():
    d = WT._definition_dict(WT.wheel_def())
    assert d == {"radius": 0.1, "width": 0.05, "centre": (0.15, 0.15, 0.15),
                 "axis": (0.0, 1.0, 0.0), "direction": (1.0, 0.0, 0.0), "travel": 0.23,
                 "pass_time": 60.0 / 42.0, "drive": "constant", "reversal_fraction": 0.1,
                 "rolling": 1, "load": 765.0, "load_ramp_time": 0.1, "start_delay": 0.2,
                 "contact_stiffness": 1e4, "relax": 0.5, "integral_time": 0.0,
                 "max_velocity": 0.0, "material": 0}
    assert WT.wheel_def(drive="crank", load=10).drive == 1


def test_tracking_defaults_are_the_c_ones():
    d, source = WT.tracking_def()
    assert source is None and d.source is None
    assert (d.specimen, d.slice_width, d.section_thickness, d.min_chip_area, d.seed) == \
        (0, 0.06, 0.0, 0.5e-6, 1)
    assert tuple(d.macro) == (50e6, 5e9, 12e6, 180e6) and d.nu == 0.35
    assert all(getattr(d.micro, k) == 0.0 for k in WT._MICRO_FIELDS)
    assert (d.aggregate_stiffness, d.aggregate_stiffness_ratio, d.aggregate_friction) == \
        (0.0, 100.0, 0.5)
    assert (d.patch_length, d.wheel_friction, d.mould_friction) == (0.022, 0.5, 0.5)
    assert (d.minutes, d.passes, d.passes_per_minute) == (60.0, 0, 42.0)
    assert (getattr(d, "lambda"), d.density_scale, d.raise_light_bodies) == (50.0, 1.0, 1)
    assert (d.dt, d.safety, d.local_damping, d.threads) == (0.0, 0.5, 0.7, 0)
    assert WT._definition_dict(d.wheel) == WT._definition_dict(WT.wheel_def())
    # nested fields: only those given change
    d, _ = WT.tracking_def(specimen="slab", wheel={"travel": 0.05}, macro={"E1": 1e6},
                           micro={"K_mn": 2.0}, lambda_=10)
    assert d.specimen == 1 and d.wheel.travel == 0.05 and d.wheel.load == 765.0
    assert tuple(d.macro) == (1e6, 5e9, 12e6, 180e6) and d.micro.K_mn == 2.0
    assert getattr(d, "lambda") == 10.0
    with pytest.raises(TypeError, match="wheel_size"):
        WT.tracking_def(wheel_size=1)
    with pytest.raises(TypeError, match="radious"):
        WT.tracking_def(wheel={"radious": 1})
    with pytest.raises(ValueError, match="specimen"):
        WT.tracking_def(specimen="disc")
    assert WT.tracking_def()[0].micro_basis == 0
    assert WT.tracking_def(micro_basis="bulk")[0].micro_basis == 1
    with pytest.raises(ValueError, match="micro_basis"):
        WT.tracking_def(micro_basis="fcc")


# ---------------------------------------------------------------- drive law, DS

def test_drive_eval_closed_form():
    d = WT.wheel_def()
    T, L, sd, a = d.pass_time, d.travel, d.start_delay, d.reversal_fraction
    V = L / (T * (1.0 - a))
    assert WT.drive_eval(0.0) == (-0.5 * L, 0)
    u, p = WT.drive_eval(sd + 0.5 * T)
    assert p == 1 and abs(u) < 1e-14 * L
    for f in (0.2, 0.3, 0.6, 0.85):  # the constant-speed part of a pass
        s = V * (0.5 * a * T + (f * T - a * T))
        u, p = WT.drive_eval(sd + f * T)
        assert p == 1 and u == pytest.approx(-0.5 * L + s, rel=0, abs=1e-12 * L)
        u, p = WT.drive_eval(sd + (1.0 + f) * T)  # pass 2 comes back
        assert p == 2 and u == pytest.approx(0.5 * L - s, rel=0, abs=1e-12 * L)
    for k in range(1, 8):  # the crank: u = -(L/2) cos(pi t / T)
        c = sd + 0.37 * T * k
        u, p = WT.drive_eval(c, drive="crank")
        assert abs(u + 0.5 * L * math.cos(math.pi * (c - sd) / T)) <= 1e-14 * L
        assert p == math.floor((c - sd) / T) + 1
    with pytest.raises(adem.Error, match="def->load"):
        WT.drive_eval(0.1, load=-1.0)


def test_ds():
    assert WT.ds(1.0e-3, 1.2e-3) == pytest.approx(3150.0, rel=1e-12)
    assert WT.ds(1.0e-3, 1.2e-3, passes_per_minute=21.0) == pytest.approx(1575.0, rel=1e-12)
    with pytest.raises(adem.Error, match="d60") as e:
        WT.ds(1.2e-3, 1.2e-3)
    assert e.value.name == "ADEM_ERR_ILL_POSED"
    with pytest.raises(adem.Error, match="passes_per_minute"):
        WT.ds(0.0, 1e-3, -1.0)


# ---------------------------------------------------------------- a wheel on fixed balls

BED_R, BED_K = 1e-3, 1e4


def bed(rolling=1):
    """test_wheel.c's bed: 61 fixed balls (r = 1 mm, touching) along x; a wheel of radius
    20 mm, 10 N, 40 mm travel, 20 ms a pass, dt = 1e-6 s."""
    w = adem.World(gravity=(0, 0, 0), lo=(-0.08, -0.02, -0.01), hi=(0.08, 0.02, 0.06),
                   threads=1)
    ball, rubber = w.add_material(), w.add_material()
    w.set_contact_model(ball, rubber, adem.LinearModel(kn=BED_K, ks=BED_K * 2.0 / 7.0,
                                                       friction=0.5))
    x = np.zeros((61, 3))
    x[:, 0] = -0.06 + 2e-3 * np.arange(61)
    x[:, 2] = BED_R
    first = w.add_balls(ball, x, BED_R)
    for k in range(61):
        w.set_fixed(first + k)
    wheel = adem.Wheel(w, radius=0.02, width=0.01, travel=0.04, pass_time=0.02, load=10.0,
                       load_ramp_time=0.002, start_delay=0.004,
                       centre=(0, 0, 2 * BED_R + 0.02), contact_stiffness=BED_K,
                       rolling=rolling, material=rubber)
    return w, wheel, adem.Integrator(w, dt=1e-6)


def test_wheel_rolls_without_slip_and_completes_a_pass():
    w, wheel, it = bed()
    assert wheel.definition["travel"] == 0.04 and wheel.definition["drive"] == "constant"
    with pytest.raises(adem.Error, match="not completed a pass"):
        wheel.last_pass()
    slip = []

    def check(_w, _step, _t):
        s = wheel.state()
        v, om = s["velocity"][0], s["angular_velocity"][1]
        if abs(v) > 1e-3:
            slip.append(abs(om * 0.02 - v) / abs(v))

    # the start delay (4000 steps) and pass 1 (20000)
    assert it.run_steps(4000 + 20000, check)
    assert len(slip) > 15000 and max(slip) < 1e-9
    s = wheel.state()
    # (direction: +1 in pass 1; at its very end the drive law may already be in pass 2)
    assert s["passes_done"] == 1 and s["crossings"] == 1 and s["direction"] in (1, -1)
    assert s["position"] == pytest.approx([0.02, 0.0, s["position"][2]], rel=1e-9, abs=1e-12)
    P = wheel.last_pass()
    assert P["pass"] == 1 and P["steps"] == 20000
    assert P["t_end"] == pytest.approx(0.004 + 0.02, rel=1e-9)
    assert abs(P["load_mean"] / 10.0 - 1.0) < 5e-3
    assert abs(P["crossing_height"] - (3 * BED_R + 0.02)) < 1.5e-3
    # the cylinder: the generic fixture queries; the load is the force against "down"
    cyl = wheel.cylinder
    assert isinstance(cyl, adem.Fixture)
    assert cyl.wall_force()[2] == pytest.approx(s["load"], rel=1e-12)
    assert cyl.contact_count() == s["contacts"] > 0
    c = cyl.contacts()
    assert c["body"].shape == (s["contacts"],) and c["force"].shape == (s["contacts"], 3)
    assert np.all(wheel.wall_torque() == cyl.wall_torque())
    np.testing.assert_array_equal(wheel.position(), s["position"])
    with pytest.raises(adem.Error, match="belongs"):
        cyl.destroy()
    with pytest.raises(adem.Error):
        wheel.set_velocity((1, 0, 0))
    # state round trip (what a restart or a pass-jumping driver writes)
    z = s["position"][2] + 1e-4
    wheel.set_state(passes_done=100, crossings=100, position=(s["position"][0], 0.0, z))
    s2 = wheel.state()
    assert (s2["passes_done"], s2["crossings"]) == (100, 100)
    assert abs(s2["position"][2] - z) < 1e-15
    with pytest.raises(adem.Error, match="clock"):
        wheel.set_state(clock=math.nan)
    with pytest.raises(TypeError, match="velocity"):
        wheel.set_state(velocity=(0, 0, 0))
    # destroy: the wheel and its cylinder go; the world stays
    wheel.destroy()
    assert not wheel.alive and not cyl.alive
    with pytest.raises(adem.ClosedError):
        cyl.wall_force()
    assert wheel not in w.fixtures
    w.close()


def test_wheel_bad_input_names_the_field():
    with adem.World() as w:
        w.add_material()
        with pytest.raises(adem.Error, match="def->load") as e:
            adem.Wheel(w, load=-765)
        assert e.value.name == "ADEM_ERR_INVALID"
        with pytest.raises(adem.Error, match="def->radius"):
            adem.Wheel(w, radius=0)
        with pytest.raises(adem.Error, match="def->material"):
            adem.Wheel(w, material=5)
        with pytest.raises(ValueError, match="drive"):
            adem.Wheel(w, drive="zigzag")
        with pytest.raises(TypeError, match="wheel_def"):
            adem.Wheel(w, diameter=0.2)
        assert w.fixtures == ()
        wheel = adem.Wheel(w)
    with pytest.raises(adem.ClosedError):
        wheel.state()


# ---------------------------------------------------------------- the test on a small box

@pytest.fixture(scope="module")
def small_box():
    """test_wheel.c's small_box: a 100 x 40 x 30 mm box specimen without mastic, seed 7."""
    sp = adem.Specimen.generate(mould="box", mould_size=(0.1, 0.04, 0.03), fill_mastic=0,
                                seed=7, threads=1)
    yield sp
    sp.close()


def small(source, **kw):
    """test_wheel.c's small_def, with 2 passes: wheel travel 50 mm, lambda 1000."""
    kw.setdefault("passes", 2)
    kw["wheel"] = dict({"travel": 0.05}, **kw.get("wheel", {}))
    return adem.WheelTracking(source=source, lambda_=1000.0, threads=1, **kw)


def test_info_after_create_reports_the_protocol(small_box):
    # everything but the travel (the box is 100 mm long) at the study's protocol
    with adem.WheelTracking(source=small_box, wheel={"travel": 0.05}) as wt:
        i = wt.info()
        assert i["lambda"] == 50.0 and i["passes_planned"] == 2520
        assert i["lab_minutes"] == pytest.approx(60.0, rel=1e-12)
        assert i["density_scale"] == 1.0 and i["acceleration"] == 50.0
        assert i["plane_mode"] == 1 and i["lo"].shape == (3,) and i["hi"].shape == (3,)
        assert set(i["micro"]) == set(WT._MICRO_FIELDS)
        assert wt.passes_done == 0 and len(wt.passes()) == 0
        assert wt.definition["source"] is small_box
        assert wt.definition["wheel"]["travel"] == 0.05


def test_small_section_runs(small_box, tmp_path):
    wt = small(small_box)
    info = wt.info()
    assert info["passes_planned"] == 2 and info["plane_mode"] == 1
    assert info["bonds"] > 0 and info["aggregates"] > 0 and info["mastic_balls"] > 0
    seen = []
    assert wt.run(callback=lambda p: seen.append(p)) is True
    assert [p["pass"] for p in seen] == [1, 2]
    P = wt.passes()
    assert P.dtype == WT.PASS_DTYPE and P.shape == (2,) and wt.passes_done == 2
    assert list(P["pass"]) == [1, 2]
    assert [p["rut"] for p in seen] == list(P["rut"])
    # pass 1 is the rut's reference; the mean settlement under the path is positive and grows
    # (the rut gauge samples one point: over two passes its sign is the stone under it)
    assert P["rut"][0] == 0.0
    assert P["settlement"][1] > P["settlement"][0] > 0.0
    assert np.all(P["patch"] > 0.0) and np.all(P["pressure"] > 0.0)
    assert P["steps"][1] - P["steps"][0] == info["steps_per_pass"]
    # a finished run goes on only when asked for more
    assert wt.run() is True and wt.passes_done == 2
    # the aggregates' kinematics: one record per aggregate, plane mode keeps y
    A = wt.aggregates()
    n = info["aggregates"]
    assert A["body"].shape == (n,) and A["sieve_size"].shape == (n,)
    assert A["x0"].shape == A["dx"].shape == A["rotation"].shape == (n, 3)
    assert np.all(A["dx"][:, 1] == 0.0) and np.abs(A["rotation"][:, [0, 2]]).max() < 1e-12
    assert np.abs(A["dx"][:, 2]).sum() > 0.0
    # contact statistics: 5 types x (unbonded, bonded)
    C = wt.contacts()
    assert len(C) == 10
    assert [(r["type"], r["bonded"]) for r in C] == [
        (t, b) for t in ("agg-agg", "agg-mastic", "mastic-mastic", "wheel", "mould")
        for b in (False, True)]
    assert C.get("mastic-mastic", True)["count"] > 0
    assert C.get("wheel")["count"] == wt.wheel.cylinder.contact_count() > 0
    assert C.get("mould")["count"] > 0
    assert C.get("wheel", True)["count"] == 0 and C.get("mould", True)["count"] == 0
    assert C.broken >= 0 and C.coordination >= 0.0
    for r in C:
        if r["count"]:
            assert r["fn_max"] >= r["fn_p95"] and r["fn_max"] >= r["fn_mean"]
    # sphere-sphere contacts of the statistics = the world's contacts
    world = wt.world
    n_sphere = sum(r["count"] for r in C if r["type"] not in ("wheel", "mould"))
    assert n_sphere == len(world.contacts())
    # force chains: contacts above the mean normal force
    ch = wt.chains()
    m = ch["fn"].shape[0]
    assert 0 < m <= n_sphere
    assert ch["body"].shape == (m, 2) and ch["point"].shape == (m, 3)
    assert np.all(ch["fn"] > ch["fn_mean"])
    # the world and wheel views
    assert world.body_count == info["bodies"] and world.sphere_count == info["spheres"]
    assert wt.state_hash() == world.state_hash()
    assert wt.wheel.state()["passes_done"] == 2 and wt.wheel.last_pass()["pass"] == 2
    with pytest.raises(adem.Error, match="belongs"):
        wt.wheel.destroy()
    # the specimen it runs: the plane section, saved and read back
    path = tmp_path / "section.h5"
    wt.specimen_save(str(path))
    with adem.Specimen.load(str(path)) as sp:
        assert sp.section_info()["is_section"] == 1
        assert sp.counts["mastic"] == info["mastic_balls"]
    wt.close()
    wt.close()  # idempotent
    with pytest.raises(adem.ClosedError):
        world.body_count
    with pytest.raises(adem.ClosedError):
        wt.passes()


def test_callback_stops_the_run(small_box):
    with small(small_box) as wt:
        calls = []

        def stop(p):
            calls.append(p["pass"])
            return True

        assert wt.run(callback=stop) is False
        assert calls == [1] and wt.passes_done == 1


def test_callback_exception_stops_the_run_and_propagates(small_box):
    class Boom(Exception):
        pass

    with small(small_box) as wt:
        def boom(p):
            if p["pass"] == 1:
                wt.close()  # refused inside the run
            raise Boom("pass %d" % p["pass"])

        with pytest.raises(adem.Error, match="own pass callback"):
            wt.run(callback=boom)  # the refusal is the callback's exception
        assert wt.passes_done == 1

        def boom2(p):
            raise Boom("pass %d" % p["pass"])

        with pytest.raises(Boom, match="pass 2"):
            wt.run(callback=boom2)
        assert wt.passes_done == 2 and not wt.closed


def test_tracking_bad_input_names_the_field(small_box):
    with pytest.raises(adem.Error, match="def->lambda") as e:
        adem.WheelTracking(lambda_=0.5)
    assert e.value.name == "ADEM_ERR_INVALID"
    with pytest.raises(adem.Error):
        small(small_box, wheel={"load": -765.0})
    with pytest.raises(adem.Error, match="micro_lambda"):
        adem.WheelTracking(micro_lambda=500.0)
    with pytest.raises(TypeError, match="Specimen"):
        adem.WheelTracking(source="slab.h5")


def test_tracking_negative_wheel_load_names_the_field(small_box):
    with pytest.raises(adem.Error, match=r"def->wheel\.load"):
        small(small_box, wheel={"load": -765.0})


def test_a_given_section_runs_as_it_is(small_box, tmp_path):
    section = small_box.plane_section()
    with small(section, passes=1) as wt:
        assert wt.info()["mastic_balls"] == section.counts["mastic"]
        section.close()  # the test runs it as it is: saving it now is refused, not a crash
        with pytest.raises(adem.ClosedError):
            wt.specimen_save(str(tmp_path / "s.h5"))


def test_checkpoint_restart_is_bit_identical(small_box, tmp_path):
    # 2 passes in one go against 1 pass, a checkpoint, a new test restored from it and 1 more
    with small(small_box) as a:
        a.run()
        want, ruts = a.state_hash(), a.passes()["rut"].copy()
    path = str(tmp_path / "ckpt.h5")
    with small(small_box) as b:
        b.run(passes=1)
        b.checkpoint_write(path)
    with small(small_box) as c:
        c.checkpoint_restore(path)
        assert len(c.passes()) == 1
        c.run()
        assert c.state_hash() == want
        assert (c.passes()["rut"] == ruts).all()
        with pytest.raises(adem.Error, match="restore into a new one"):
            c.checkpoint_restore(path)


def test_state_transfer_goes_on_at_another_lambda(small_box):
    # 1 pass at lambda 1000 moved into a test of the same lambda (on bit-identically) and into
    # one of lambda 500 (on from there: the pass numbering and the rut curve continue)
    with small(small_box) as a:
        a.run()
        want = a.state_hash()
    with small(small_box) as b, small(small_box) as c, \
            adem.WheelTracking(source=small_box, lambda_=500.0, threads=1, passes=2,
                               wheel={"travel": 0.05}) as d:
        b.run(passes=1)
        with pytest.raises(TypeError, match="src must be a WheelTracking"):
            c.state_transfer("b")
        c.state_transfer(b)
        d.state_transfer(b)
        c.run()
        assert c.state_hash() == want
        d.run()
        p = d.passes()
        assert list(p["pass"]) == [1, 2] and p["rut"][1] > p["rut"][0]
        with pytest.raises(adem.Error, match="dst has run"):
            d.state_transfer(b)
