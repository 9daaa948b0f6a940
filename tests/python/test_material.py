"""Bindings of material.h (the macro Burger's model), skipped when the library lacks it."""
import math
import os

import numpy as np
import pytest

import asphaltdem as adem

from conftest import SOURCE_ROOT

if not adem.has_material:
    pytest.skip("the library does not export material.h yet: missing %s"
                % ", ".join(adem.material_missing), allow_module_level=True)

from asphaltdem import material as M  # noqa: E402

P = M.BurgersParams(E1=50e6, eta1=5e9, E2=12e6, eta2=180e6)
CSV = os.path.join(SOURCE_ROOT, "examples", "data", "mastic_creep_60C.csv")


def compliance(t):
    return 1 / P.E1 + t / P.eta1 + (1 - np.exp(-P.E2 * t / P.eta2)) / P.E2


def test_creep_analytic_formula():
    t = np.linspace(0, 1800, 37)
    s0 = 0.07e6
    # the same closed form evaluated in another order: rounding only
    np.testing.assert_allclose(M.creep_analytic(P, s0, t), s0 * compliance(t), rtol=1e-13)
    np.testing.assert_allclose(M.creep_analytic(tuple(P), s0, [10.0]),
                               M.creep_analytic({"E1": 50e6, "eta1": 5e9, "E2": 12e6,
                                                 "eta2": 180e6}, s0, 10.0), rtol=0)
    with pytest.raises(adem.Error, match="eta2 = -4") as ei:
        M.creep_analytic((1, 2, 3, -4), 1.0, [0.0])
    assert ei.value.name == "ADEM_ERR_INVALID"


def test_stress_histories():
    h = M.StressHistory([0, 1, 2], [0, 10, 10])
    assert len(h) == 3 and h(0.5) == pytest.approx(5.0, rel=1e-15)
    np.testing.assert_allclose(h([0.25, 1.5, 99]), [2.5, 10, 10], rtol=1e-15)
    t, s = h.knots()
    np.testing.assert_array_equal(t, [0, 1, 2])
    np.testing.assert_array_equal(s, [0, 10, 10])
    step = M.StressHistory.ramp_hold(7e4)
    assert step(0.0) == 7e4  # right-continuous at the jump
    cr = M.StressHistory.creep_recovery(1e3, 0.5, 10.0)
    assert cr(5.0) == 1e3 and cr(10.25) == pytest.approx(500.0, rel=1e-12) and cr(11) == 0
    cy = M.StressHistory.cyclic(shape="square", n_cycles=3, t_pulse=0.2, t_rest=0.3)
    assert cy(0.1) == 1e5 and cy(0.35) == 0.0 and cy(1.1) == 1e5
    with pytest.raises(adem.Error, match="sigma0"):
        M.StressHistory.ramp_hold(0.0)
    with pytest.raises(ValueError):
        M.StressHistory([0, 1], [0, 1, 2])
    h.close()
    with pytest.raises(adem.ClosedError):
        len(h)


def test_response_matches_analytic_creep():
    t = np.geomspace(1e-3, 1800, 60)
    h = M.StressHistory.ramp_hold(7e4)
    strain, sens = M.response(P, h, t, sensitivities=True)
    # CVODES at rtol 1e-10 (default): 1e-7 relative is a wide margin
    np.testing.assert_allclose(strain, 7e4 * compliance(t), rtol=1e-7)
    assert sens.shape == (60, 4)
    # p d eps / d p for E1 is -sigma0 / E1 (the instantaneous strain)
    np.testing.assert_allclose(sens[:, 0], -7e4 / P.E1, rtol=1e-5)
    loose = M.response(P, h, t, rtol=1e-6)
    np.testing.assert_allclose(loose, strain, rtol=1e-4)


def test_read_csv_and_fit_recovers_the_parameters(tmp_path):
    d = M.read_creep_csv(CSV, stress_column=2, stress_unit="MPa")
    assert d["t"].shape == d["strain"].shape == d["stress"].shape == (200,)
    assert d["stress"].max() == pytest.approx(0.07e6, rel=1e-12)
    assert M.read_creep_csv(CSV)["stress"] is None
    # the load as the data give it: a 0.5 s ramp from rest (stresses to 6 digits)
    ramp, hold = M.creep_ramp(d["t"], d["stress"])
    assert ramp == pytest.approx(0.5, rel=1e-5) and hold == pytest.approx(0.07e6, rel=1e-12)
    rec = M.StressHistory.from_creep_data(d["t"], d["stress"])
    assert rec(0.25) == pytest.approx(0.035e6, rel=1e-5)
    h = M.StressHistory.ramp_hold(hold, ramp)
    r = M.fit(h, d["t"], d["strain"])
    assert r["converged"] and r["n"] == 200 and r["r2"] > 0.999
    # the file was generated from P with 1 % noise: each parameter within 4 standard errors
    for name in ("E1", "eta1", "E2", "eta2"):
        got, se = getattr(r["params"], name), getattr(r["std_error"], name)
        assert abs(got - getattr(P, name)) < 4 * se, name
    assert r["log_cov"].shape == (4, 4)
    bad = tmp_path / "bad.csv"
    bad.write_text("t,strain\n0,0\n1,oops\n")
    with pytest.raises(adem.Error, match="bad.csv:3") as ei:
        M.read_creep_csv(bad)
    assert ei.value.name == "ADEM_ERR_FORMAT"
    with pytest.raises(adem.Error) as ei:
        M.read_creep_csv(tmp_path / "missing.csv")
    assert ei.value.name == "ADEM_ERR_IO"


def test_micro_conversion():
    L, nu = 2e-3, 0.35
    mic = M.micro_from_macro(P, L, nu)
    assert (mic.K_mn, mic.C_mn, mic.K_kn, mic.C_kn) == pytest.approx(
        (P.E1 * L, P.eta1 * L, P.E2 * L, P.eta2 * L), rel=1e-15)
    assert mic.K_ms == pytest.approx(mic.K_mn / (2 * (1 + nu)), rel=1e-15)
    agg = M.micro_mastic_aggregate(mic, 1e6, math.inf)
    assert agg.K_mn == pytest.approx(1 / (1 / mic.K_mn + 1 / 1e6), rel=1e-15)
    assert agg.K_ms == mic.K_ms and agg.C_mn == mic.C_mn
    with pytest.raises(adem.Error, match="nu"):
        M.micro_from_macro(P, L, 0.5)
