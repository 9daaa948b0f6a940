"""The macro Burger's model of the mastic (material.h): analytic creep, stress histories,
CVODES response, Levenberg-Marquardt calibration, the creep CSV reader and the macro -> micro
conversion.

Arrays: time and strain inputs are passed to C as pointers after
``np.ascontiguousarray(x, dtype=float64)`` (a copy only when needed); results are new arrays
that C fills directly. read_creep_csv() copies the library's arrays into numpy and frees them.
"""

import ctypes
import os

import numpy as np

from . import _structs as S
from ._lib import Error, Handle, call, dptr, lib
from ._lib import check as _check
from .world import input_array

BurgersParams = S.BurgersParams
BurgersMicro = S.BurgersMicro

PULSE_SHAPES = {"haversine": 0, "square": 1}
WEIGHTINGS = {"relative": 0, "absolute": 1}
STRAIN_KINDS = {"strain": 0, "deformation_mm": 1}
STRESS_UNITS = {"Pa": 0, "kPa": 1, "MPa": 2}


def _choice(table, value, what):
    if isinstance(value, int) and value in table.values():
        return value
    try:
        return table[value]
    except (KeyError, TypeError):
        raise ValueError("%s must be one of %s, got %r"
                         % (what, ", ".join(map(repr, table)), value)) from None


def params(p):
    """BurgersParams from a BurgersParams, a dict with E1, eta1, E2, eta2 or a 4-sequence."""
    if isinstance(p, S.BurgersParams):
        return p
    if isinstance(p, dict):
        return S.BurgersParams(**{k: float(p[k]) for k in ("E1", "eta1", "E2", "eta2")})
    vals = [float(x) for x in p]
    if len(vals) != 4:
        raise ValueError("Burger's parameters need 4 values (E1, eta1, E2, eta2), got %d"
                         % len(vals))
    return S.BurgersParams(*vals)


def _times(t):
    arr = np.ascontiguousarray(np.atleast_1d(t), dtype=np.float64)
    if arr.ndim != 1:
        raise ValueError("times must be one-dimensional, got shape %s" % (arr.shape,))
    return arr


def creep_analytic(p, sigma0, t):
    """Analytic creep strain under a stress step sigma0 (Pa) at t = 0, at times `t` (s)."""
    tt = _times(t)
    out = np.empty_like(tt)
    call(lib.adem_burgers_creep_analytic, dptr(out), ctypes.byref(params(p)), float(sigma0),
         dptr(tt), tt.shape[0])
    return out


class StressHistory(Handle):
    """A piecewise linear stress history (adem_stress_history): knots (t, sigma) in s and Pa.

    Build it from knots, ``StressHistory(t, sigma)``, or with the class methods ramp_hold(),
    creep_recovery() and cyclic().
    """

    _destroy = "adem_stress_history_destroy"

    def __init__(self, t, sigma):
        tt = _times(t)
        ss = input_array(sigma, (tt.shape[0],), "sigma")
        self._ptr = None
        out = ctypes.c_void_p()
        call(lib.adem_stress_history_create, ctypes.byref(out), dptr(tt), dptr(ss),
             tt.shape[0])
        self._ptr = out.value

    @classmethod
    def _wrap(cls, fn, *args):
        self = cls.__new__(cls)
        self._ptr = None
        out = ctypes.c_void_p()
        call(fn, ctypes.byref(out), *args)
        self._ptr = out.value
        return self

    @classmethod
    def from_creep_data(cls, t, stress):
        """The history of creep records from rest at t = 0 (adem_creep_data_history_create):
        a knot (0, 0), then the records (t s, stress Pa) joined linearly."""
        d, keep = _creep_data(t, stress)
        return cls._wrap(lib.adem_creep_data_history_create, ctypes.byref(d))

    @classmethod
    def ramp_hold(cls, sigma0, t_ramp=0.0):
        """Ramp from 0 to sigma0 (Pa) over t_ramp (s), then held (t_ramp = 0: a step)."""
        return cls._wrap(lib.adem_stress_history_ramp_hold, float(sigma0), float(t_ramp))

    @classmethod
    def creep_recovery(cls, sigma0, t_ramp, t_unload):
        """Ramp to sigma0 over t_ramp, hold until t_unload, ramp back to 0 over t_ramp."""
        return cls._wrap(lib.adem_stress_history_creep_recovery, float(sigma0), float(t_ramp),
                         float(t_unload))

    @classmethod
    def cyclic(cls, *, shape=None, sigma_peak=None, sigma_rest=None, t_pulse=None,
               t_rest=None, n_cycles=None, n_segments=None, t_edge=None):
        """Repeated pulses (adem_cyclic_load_def). None keeps the C defaults: shape
        'haversine', sigma_peak 1e5 Pa, sigma_rest 0, t_pulse 0.1 s, t_rest 0.9 s,
        n_cycles 1, n_segments 16, t_edge 0."""
        d = S.CyclicLoadDef()
        lib.adem_cyclic_load_def_init(ctypes.byref(d))
        if shape is not None:
            d.shape = _choice(PULSE_SHAPES, shape, "shape")
        for name, v in (("sigma_peak", sigma_peak), ("sigma_rest", sigma_rest),
                        ("t_pulse", t_pulse), ("t_rest", t_rest), ("t_edge", t_edge)):
            if v is not None:
                setattr(d, name, float(v))
        for name, v in (("n_cycles", n_cycles), ("n_segments", n_segments)):
            if v is not None:
                if int(v) < 0:
                    raise ValueError("%s = %r must be >= 0" % (name, v))
                setattr(d, name, int(v))
        return cls._wrap(lib.adem_stress_history_cyclic, ctypes.byref(d))

    def __len__(self):
        return lib.adem_stress_history_count(self._require())

    def knots(self):
        """(t, sigma): the knot times (s) and stresses (Pa)."""
        ptr = self._require()
        n = lib.adem_stress_history_count(ptr)
        t, s = np.empty(n), np.empty(n)
        call(lib.adem_stress_history_knots, dptr(t), dptr(s), n, ptr)
        return t, s

    def __call__(self, t):
        """Stress (Pa) at time(s) `t`: a float for a number, an array for an array."""
        ptr = self._require()
        out = ctypes.c_double()
        if np.ndim(t) == 0:
            call(lib.adem_stress_history_eval, ctypes.byref(out), ptr, float(t))
            return out.value
        tt = np.asarray(t, dtype=np.float64)
        res = np.empty(tt.shape)
        for i, x in np.ndenumerate(tt):
            call(lib.adem_stress_history_eval, ctypes.byref(out), ptr, float(x))
            res[i] = out.value
        return res

    eval = __call__


def _solver_def(rtol=None, atol=None, max_steps=None, into=None):
    d = into if into is not None else S.BurgersSolverDef()
    if into is None:
        lib.adem_burgers_solver_def_init(ctypes.byref(d))
    if rtol is not None:
        d.rtol = float(rtol)
    if atol is not None:
        d.atol = float(atol)
    if max_steps is not None:
        d.max_steps = int(max_steps)
    return d


def response(p, history, t, sensitivities=False, *, rtol=None, atol=None, max_steps=None):
    """Strain response to a StressHistory at times `t` (s), integrated by CVODES.

    Solver settings left at None keep the C defaults (rtol 1e-10, atol 0 = automatic,
    max_steps 100000). With ``sensitivities=True`` returns (strain (n,), sens (n, 4)) with
    sens[i, j] = p_j d strain_i / d p_j, p = (E1, eta1, E2, eta2).
    """
    tt = _times(t)
    n = tt.shape[0]
    strain = np.empty(n)
    sens = np.empty((n, 4)) if sensitivities else None
    d = _solver_def(rtol, atol, max_steps)
    call(lib.adem_burgers_response, dptr(strain), dptr(sens) if sens is not None else None,
         ctypes.byref(params(p)), history._require(), dptr(tt), n, ctypes.byref(d))
    return (strain, sens) if sensitivities else strain


class FitError(Error):
    """adem_burgers_fit() failed after iterating (ADEM_ERR_NOT_CONVERGED or
    ADEM_ERR_ILL_POSED); ``result`` holds the last iterate (a dict as fit() returns)."""

    def __init__(self, status, message, result):
        super().__init__(status, message)
        self.result = result


def _fit_result(r):
    return {"params": S.BurgersParams(*r.params), "std_error": S.BurgersParams(*r.std_error),
            "log_cov": np.array([list(row) for row in r.log_cov]),
            "initial": S.BurgersParams(*r.initial), "rms": r.rms,
            "rms_weighted": r.rms_weighted, "r2": r.r2, "condition": r.condition,
            "iterations": r.iterations, "converged": bool(r.converged), "n": r.n}


def fit(history, t, strain, *, initial=None, weighting=None, relative_floor=None,
        max_iter=None, xtol=None, ftol=None, gtol=None, max_condition=None, rtol=None,
        atol=None, max_steps=None):
    """Fits (E1, eta1, E2, eta2) to measured strains under `history` (adem_burgers_fit).

    Settings left at None keep the C defaults (initial estimated from the data, weighting
    'relative', relative_floor 1e-3, max_iter 100, xtol 1e-9, ftol 1e-12, gtol 1e-10,
    max_condition 1e10, solver defaults). Returns a dict: params, std_error (BurgersParams),
    log_cov (4, 4), initial, rms, rms_weighted, r2, condition, iterations, converged, n.
    Raises FitError (with .result) when the fit iterated but did not converge or is
    ill-posed, asphaltdem.Error otherwise.
    """
    tt = _times(t)
    n = tt.shape[0]
    ee = input_array(strain, (n,), "strain")
    d = S.BurgersFitDef()
    lib.adem_burgers_fit_def_init(ctypes.byref(d))
    if initial is not None:
        d.initial = params(initial)
    if weighting is not None:
        d.weighting = _choice(WEIGHTINGS, weighting, "weighting")
    for name, v in (("relative_floor", relative_floor), ("xtol", xtol), ("ftol", ftol),
                    ("gtol", gtol), ("max_condition", max_condition)):
        if v is not None:
            setattr(d, name, float(v))
    if max_iter is not None:
        d.max_iter = int(max_iter)
    _solver_def(rtol, atol, max_steps, into=d.solver)
    r = S.BurgersFitResult()
    lib.adem_clear_error()
    st = lib.adem_burgers_fit(ctypes.byref(r), history._require(), dptr(tt), dptr(ee), n,
                              ctypes.byref(d))
    if st and r.iterations > 0:
        raise FitError(st, lib.adem_last_error().decode(errors="replace"), _fit_result(r))
    _check(st)
    return _fit_result(r)


def read_creep_csv(path, *, delimiter=None, time_column=None, strain_column=None,
                   stress_column=None, strain_kind=None, height=None, stress_unit=None):
    """Reads a laboratory creep CSV (adem_creep_data_read).

    Settings left at None keep the C defaults: delimiter detected, time_column 0,
    strain_column 1, stress_column -1 (none), strain_kind 'strain' (or 'deformation_mm',
    which needs height in m), stress_unit 'Pa' ('kPa', 'MPa'). Returns a dict with
    t (s), strain and stress (Pa, or None without a stress column) as numpy arrays.
    """
    d = S.CreepCsvDef()
    lib.adem_creep_csv_def_init(ctypes.byref(d))
    if delimiter is not None:
        b = delimiter.encode() if isinstance(delimiter, str) else bytes(delimiter)
        if len(b) > 1:
            raise ValueError("delimiter must be one character, got %r" % (delimiter,))
        d.delimiter = b or b"\0"
    for name, v in (("time_column", time_column), ("strain_column", strain_column),
                    ("stress_column", stress_column)):
        if v is not None:
            setattr(d, name, int(v))
    if strain_kind is not None:
        d.strain_kind = _choice(STRAIN_KINDS, strain_kind, "strain_kind")
    if stress_unit is not None:
        d.stress_unit = _choice(STRESS_UNITS, stress_unit, "stress_unit")
    if height is not None:
        d.height = float(height)
    data = S.CreepData()
    call(lib.adem_creep_data_read, ctypes.byref(data), os.fsencode(path), ctypes.byref(d))
    try:
        n = data.n

        def take(p):
            return np.ctypeslib.as_array(p, shape=(n,)).copy() if p else None

        return {"t": take(data.t), "strain": take(data.strain), "stress": take(data.stress)}
    finally:
        lib.adem_creep_data_free(ctypes.byref(data))


def _creep_data(t, stress):
    """An adem_creep_data over numpy copies of t and stress (kept alive by the caller through
    the second value returned)."""
    tt = _times(t)
    ss = input_array(stress, (tt.shape[0],), "stress")
    zero = np.zeros(tt.shape[0])
    d = S.CreepData()
    d.n, d.t, d.strain, d.stress = tt.shape[0], dptr(tt), dptr(zero), dptr(ss)
    return d, (tt, ss, zero)


def creep_ramp(t, stress):
    """(ramp time s, hold stress Pa) of a creep test loaded from rest at t = 0 by a linear
    ramp, read from its records (adem_creep_data_ramp_get): e.g. creep_ramp(d["t"],
    d["stress"]) for d = read_creep_csv(..., stress_column=2)."""
    d, keep = _creep_data(t, stress)
    ramp, hold = ctypes.c_double(), ctypes.c_double()
    call(lib.adem_creep_data_ramp_get, ctypes.byref(ramp), ctypes.byref(hold), ctypes.byref(d))
    return ramp.value, hold.value


def micro_from_macro(macro, L, nu):
    """Mastic-mastic Burger's contact parameters (BurgersMicro) for balls of diameter L (m)
    and Poisson's ratio nu (Liu, Dai & You 2009)."""
    out = S.BurgersMicro()
    call(lib.adem_burgers_micro_from_macro, ctypes.byref(out), ctypes.byref(params(macro)),
         float(L), float(nu))
    return out


def micro_mastic_aggregate(mastic, k_n_agg, k_s_agg):
    """Mastic-aggregate parameters: the Maxwell springs of `mastic` (BurgersMicro) in series
    with the aggregate stiffnesses (N/m, may be inf)."""
    if not isinstance(mastic, S.BurgersMicro):
        raise TypeError("mastic must be a BurgersMicro, got %s" % type(mastic).__name__)
    out = S.BurgersMicro()
    call(lib.adem_burgers_micro_mastic_aggregate, ctypes.byref(out), ctypes.byref(mastic),
         float(k_n_agg), float(k_s_agg))
    return out
