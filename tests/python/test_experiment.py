"""Bindings of experiment.h (servo platen, virtual creep test), skipped when the library
lacks it. Set-ups follow tests/analysis/test_analysis.c, kept small."""
import ctypes
import math

import numpy as np
import pytest

import asphaltdem as adem
from asphaltdem import _lib
from asphaltdem import experiment as X

if not X.has_experiment:
    pytest.skip("the library does not export experiment.h: missing %s"
                % ", ".join(X.experiment_missing), allow_module_level=True)

ADEM_DEF_VERSION = 0x41440001
ADEM_CREEP_TEST_DEF_VERSION = 0x43540002  # experiment.h: the def ends with on_output


def fcc_cylinder(D, H, r):
    """The FCC cylinder of adem_creep_test_def (lattice_make of test_analysis.c)."""
    h = math.sqrt(2.0) * r
    R = 0.5 * D - r
    ni = int(math.floor(R / h)) + 1
    nk = int(math.floor((H - 2.0 * r + 1e-9 * r) / h))
    pts = []
    for k in range(nk + 1):
        for j in range(-ni, ni + 1):
            for i in range(-ni, ni + 1):
                if abs(i + j + k) % 2:
                    continue
                x, y, z = i * h, j * h, r + k * h
                if x * x + y * y > R * R * (1.0 + 1e-9):
                    continue
                pts.append((x, y, z))
    return np.array(pts)


@pytest.mark.parametrize("cls,fn,tag", [(X.ServoDef, "adem_servo_def_init", ADEM_DEF_VERSION),
                                        (X.CreepTestDef, "adem_creep_test_def_init",
                                         ADEM_CREEP_TEST_DEF_VERSION)])
def test_def_init_writes_exactly_the_struct(cls, fn, tag):
    guard = 64
    size = ctypes.sizeof(cls)
    buf = (ctypes.c_ubyte * (size + guard))(*([0xAB] * (size + guard)))
    getattr(_lib.lib, fn)(ctypes.cast(buf, ctypes.POINTER(cls)))
    assert bytes(buf[size:]) == b"\xab" * guard, "C wrote past the ctypes struct"
    d = cls.from_buffer(buf)
    assert d.version == tag


def test_defaults_land_in_named_fields():
    d = X.CreepTestDef()
    _lib.lib.adem_creep_test_def_init(ctypes.byref(d))
    assert (d.diameter, d.height, d.ball_radius, d.density) == (0.1, 0.15, 1e-3, 2300.0)
    assert tuple(d.macro) == (50e6, 5e9, 12e6, 180e6)
    assert d.nu == 0.35 and d.stress == 0.07e6 and d.ramp_time == 0.5
    assert d.duration == 1800.0 and getattr(d, "lambda") == 1000.0
    assert (d.safety, d.local_damping, d.n_output, d.error_from) == (0.8, 0.7, 40, 5.0)
    assert (d.correction, d.fit_iterations) == (1, 1)
    assert d.on_output is None and d.output_user is None
    s = X.ServoDef()
    _lib.lib.adem_servo_def_init(ctypes.byref(s))
    assert (s.mode, s.target, s.relax, s.interval) == (0, 0.07e6, 0.5, 1)
    assert tuple(s.normal) == (0.0, 0.0, -1.0)


def test_servo_holds_stress_on_bonded_lattice():
    r, D, H, kn, sigma = 1e-3, 0.01, 0.015, 1e5, 0.07e6
    ks = kn / 2.7
    x = fcc_cylinder(D, H, r)
    with adem.World(gravity=(0, 0, 0), lo=(-D, -D, -r), hi=(D, D, H + r), threads=1) as w:
        mastic = w.add_material(density=2300)
        wall = w.add_material(density=2300)
        bm = adem.BurgersModel(K_mn=kn, K_ms=ks, C_mn=math.inf, C_ms=math.inf,
                               K_kn=math.inf, K_ks=math.inf, C_kn=0.0, C_ks=0.0)
        w.set_contact_model(mastic, mastic, bm)
        w.set_contact_model(mastic, wall, adem.LinearModel(kn=kn, ks=0.0, friction=0.0))
        w.add_balls(mastic, x, np.full(len(x), r))
        assert w.bond_contacts(mastic, mastic, 1e-3 * r) > 0
        adem.Plane(w, material=wall)
        area = math.pi * 0.25 * D * D
        height = x[:, 2].max() + r
        servo = adem.Servo(w, target=sigma, area=area, contact_stiffness=kn,
                           point=(0, 0, height), material=wall, ramp_time=1e-3)
        assert servo.definition["mode"] == "stress"
        assert servo.target == sigma
        it = adem.Integrator(w, local_damping=0.7, safety=0.5)
        assert it.run_until(1.5e-2)
        s = servo.stress
        # the C test's tolerance: at rest on an elastic specimen
        assert s == pytest.approx(sigma, rel=1e-5)
        assert servo.force == pytest.approx(sigma * area, rel=1e-5)
        d = servo.displacement
        assert d > 0
        assert servo.position()[2] == pytest.approx(height - d, rel=1e-12)
        assert servo.contact_count() > 0
        # F_m = -F_wall . n with n = (0, 0, -1)
        assert servo.wall_force()[2] == pytest.approx(servo.force, rel=1e-9)
        servo.set_target(2 * sigma)
        assert servo.target == 2 * sigma
        with pytest.raises(adem.Error, match="not a finite|inf"):
            servo.set_target(math.inf)
        it.close()
        servo.destroy()
        assert not servo.alive
        with pytest.raises(adem.ClosedError):
            servo.stress


def test_servo_bad_def_names_field():
    with adem.World() as w:
        w.add_material(density=2300)
        with pytest.raises(adem.Error, match="material 5"):
            adem.Servo(w, area=1e-4, contact_stiffness=1e5, material=5)
        with pytest.raises(adem.Error, match="area") as ei:
            adem.Servo(w, contact_stiffness=1e5)  # stress mode without an area
        assert ei.value.name == "ADEM_ERR_INVALID"
        with pytest.raises(adem.Error, match="mode = 7"):
            adem.Servo(w, mode=7, area=1e-4, contact_stiffness=1e5)
        s = adem.Servo(w, mode="force", target=1.0, contact_stiffness=1e5)
        with pytest.raises(adem.Error) as ei:
            s.stress  # force mode without an area
        assert ei.value.name == "ADEM_ERR_STATE"
    assert not s.alive  # closing the world released the servo


TINY = dict(diameter=0.006, height=0.006, duration=1.0, lambda_=1e4, n_output=5,
            error_from=0.0, threads=1)


def test_creep_test_run_tiny():
    seen = []
    res = adem.creep_test_run(progress=lambda p: seen.append(p) and False, **TINY)
    n = TINY["n_output"]
    assert res["n"] == n
    for k in ("t", "strain", "strain_macro", "stress"):
        assert isinstance(res[k], np.ndarray) and res[k].shape == (n,)
        assert np.all(np.isfinite(res[k])), k
    assert np.all(np.diff(res["t"]) > 0) and res["t"][-1] == pytest.approx(1.0)
    assert np.all(res["strain_macro"] > 0)
    for k in ("max_rel_error", "rms_rel_error", "mean_stress_error"):
        assert math.isfinite(res[k]) and res[k] >= 0, k
    assert res["balls"] > 0 and res["bonds"] > 0 and res["steps"] > 0
    assert res["micro"].K_mn > 0
    assert seen and seen[0]["stage"] == "creep"
    # explicit output times
    res2 = adem.creep_test_run(output_times=[0.25, 0.5, 1.0], **{k: v for k, v in TINY.items()
                                                                 if k != "n_output"})
    np.testing.assert_allclose(res2["t"], [0.25, 0.5, 1.0])


def test_creep_test_stop_and_exception():
    with pytest.raises(adem.Error) as ei:
        adem.creep_test_run(progress=lambda p: True, **TINY)
    assert ei.value.name == "ADEM_ERR_CALLBACK"

    def boom(p):
        raise KeyError("from progress")

    with pytest.raises(KeyError, match="from progress"):
        adem.creep_test_run(progress=boom, **TINY)


@pytest.mark.parametrize("field,value,needle", [
    ("ball_radius", 0.0, "ball_radius = 0"), ("density", 0.0, "density = 0"),
    ("nu", 0.5, "nu = 0.5"), ("lambda_", 0.5, "lambda = 0.5"),
    ("wall_model", 9, "wall_model = 9"), ("n_output", 1, "n_output = 1"),
    ("macro", (0.0, 5e9, 12e6, 180e6), "macro.E1 = 0"),
])
def test_creep_test_bad_def_names_field(field, value, needle):
    for fn in (adem.creep_test_run, adem.creep_test_calibrate):
        with pytest.raises(adem.Error, match=needle) as ei:
            fn(**{field: value})
        assert ei.value.name == "ADEM_ERR_INVALID"
    with pytest.raises(TypeError, match="no_such"):
        adem.creep_test_run(no_such=1.0)
    with pytest.raises(TypeError, match="on_output"):  # the C callback is not bound
        adem.creep_test_run(on_output=1)


def test_creep_elastic_run_and_prediction():
    # the pieces multiply to the elastic factor; the bulk factor is the closed form of the FCC
    # lattice (Liu/Dai/You at nu = 0.35: b = 1 / 2.7)
    e = adem.creep_test_elastic_run(diameter=0.008, height=0.012, threads=1)
    b = 1.0 / 2.7
    assert e["bulk_factor"] == pytest.approx((3 + b) / (2 * math.sqrt(2) * (1 + 3 * b)), rel=1e-12)
    assert e["factor"] == pytest.approx(e["bulk_factor"] * e["area_ratio"] * e["surface_factor"]
                                        * e["end_factor"], rel=1e-12)
    assert e["size_factor"] > 1 and len(e["end_balls"]) == 2 and e["balls"] > 0
    # the prediction is bulk x the radius ratio x the specimen's size factor, at lambda x the
    # calibration's height / the specimen's
    cal = {"micro_bulk": [1e5, 1e7, 2.4e4, 3.6e5, 3.7e4, 3.7e6, 8.9e3, 1.3e5],
           "ball_radius": 2e-3, "lambda": 1000.0, "height": 0.024}
    m, lam, g = adem.creep_test_micro_predict(cal, diameter=0.008, height=0.012, threads=1)
    # the same specimen: the same size factor up to the geometric nonlinearity, O(strain),
    # and K_ms / K_mn = 0.37 instead of 1 / 2.7
    assert g == pytest.approx(e["size_factor"], rel=5e-3)
    assert m.C_kn == pytest.approx(3.6e5 * 0.5 * g, rel=1e-12)
    assert lam == pytest.approx(1000.0 * 0.024 / e["height"], rel=1e-12)
    with pytest.raises(adem.Error, match="cal->ball_radius = 0") as ei:
        adem.creep_test_micro_predict(dict(cal, ball_radius=0.0), diameter=0.008, height=0.012)
    assert ei.value.name == "ADEM_ERR_INVALID"
