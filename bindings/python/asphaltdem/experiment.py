"""Laboratory experiments (experiment.h): the stress servo platen and the virtual uniaxial
creep test of the mastic, with the calibration of its contact parameters.

- Servo(world, **fields of adem_servo_def): a servo-controlled plane wall, owned by its world;
- creep_test_run(**fields of adem_creep_test_def, progress=None) -> dict;
- creep_test_calibrate(**the same, progress=None) -> dict.

Definition structs are filled by the C ``*_def_init`` and only the fields given (not None) are
changed; the C library validates them and names a bad one in asphaltdem.Error. The result
arrays allocated by C are copied into numpy arrays and the C result is freed at once (as
material.read_creep_csv does). ``lambda`` is a Python keyword: pass the time scaling factor as
``lambda_`` (``**{"lambda": x}`` works too).
"""

import ctypes

import numpy as np

from . import _structs as S
from ._lib import Error, _bind, as_vec, call, dptr, lib
from .fixture import Fixture

_u32, _i32, _i64, _i, _d, _sz = (ctypes.c_uint32, ctypes.c_int32, ctypes.c_int64, ctypes.c_int,
                                 ctypes.c_double, ctypes.c_size_t)
_cd_p = ctypes.POINTER(ctypes.c_double)
_vp = ctypes.c_void_p
_ptr = ctypes.POINTER

ADEM_ERR_STATE = -8

SERVO_MODES = {"stress": 0, "force": 1}
WALL_MODELS = {"burgers": 0, "linear": 1}
CORRECTIONS = {"elastic": 0, "fit": 1}
STAGES = {0: "creep", 1: "elastic", 2: "fit"}


# ---------------------------------------------------------------- struct mirrors

class ServoDef(S._Struct):
    _fields_ = [("version", _u32), ("mode", _i), ("target", _d), ("area", _d), ("gain", _d),
                ("contact_stiffness", _d), ("relax", _d), ("max_velocity", _d),
                ("integral_time", _d), ("interval", _i), ("ramp_time", _d),
                ("point", _d * 3), ("normal", _d * 3), ("material", _i32),
                ("half_extent", _d * 2)]


class CreepTestDef(S._Struct):
    _fields_ = [("version", _u32), ("diameter", _d), ("height", _d), ("ball_radius", _d),
                ("density", _d), ("macro", S.BurgersParams), ("nu", _d),
                ("micro", S.BurgersMicro), ("wall_model", _i), ("stress", _d),
                ("ramp_time", _d), ("duration", _d), ("lambda", _d), ("dt", _d),
                ("safety", _d), ("local_damping", _d), ("bond_gap", _d),
                ("output_times", _cd_p), ("n_output", _sz), ("error_from", _d),
                ("threads", _i), ("correction", _i), ("fit_iterations", _i),
                # adem_creep_output_fn and its user pointer (not bound: left NULL)
                ("on_output", ctypes.c_void_p), ("output_user", ctypes.c_void_p)]


class CreepProgress(S._Struct):
    _fields_ = [("stage", _i), ("run", _i), ("time", _d), ("duration", _d), ("strain", _d),
                ("stress", _d), ("steps", _i64), ("wall_seconds", _d)]


class CreepResult(S._Struct):
    _fields_ = [("n", _sz), ("t", _cd_p), ("strain", _cd_p), ("strain_macro", _cd_p),
                ("stress", _cd_p), ("max_rel_error", _d), ("rms_rel_error", _d),
                ("mean_stress_error", _d), ("micro", S.BurgersMicro), ("balls", _i64),
                ("bonds", _i64), ("steps", _i64), ("dt", _d), ("ramp_time", _d),
                ("wave_period", _d), ("height", _d), ("area", _d), ("wall_seconds", _d)]


class CreepCalibration(S._Struct):
    _fields_ = [("micro_initial", S.BurgersMicro), ("micro_corrected", S.BurgersMicro),
                ("elastic_factor", _d), ("elastic_strain", _d), ("scale", _d * 4),
                ("fit_before", S.BurgersParams), ("fit_after", S.BurgersParams),
                ("fit_used", _i), ("iterations", _i), ("before", CreepResult),
                ("after", CreepResult), ("size_factor", _d), ("micro_bulk", S.BurgersMicro),
                ("ball_radius", _d), ("lambda", _d), ("height", _d)]


class CreepElasticResult(S._Struct):
    _fields_ = [("strain", _d), ("factor", _d), ("gauge_strain", _d), ("gauge_layer", _i64 * 2),
                ("bulk_factor", _d), ("size_factor", _d), ("area", _d), ("lattice_area", _d),
                ("area_ratio", _d), ("surface_factor", _d), ("end_factor", _d), ("height", _d),
                ("balls", _i64), ("bonds", _i64), ("layers", _i64), ("end_balls", _i64 * 2),
                ("surface_balls", _i64), ("steps", _i64), ("wall_seconds", _d)]


# The C name of every struct mirrored here, for a layout test.
C_NAMES = {ServoDef: "adem_servo_def", CreepTestDef: "adem_creep_test_def",
           CreepProgress: "adem_creep_progress", CreepResult: "adem_creep_result",
           CreepCalibration: "adem_creep_calibration",
           CreepElasticResult: "adem_creep_elastic_result"}

PROGRESS_FN = ctypes.CFUNCTYPE(_i, _ptr(CreepProgress), _vp)

_PROTOS = {
    "adem_servo_def_init": (None, [_ptr(ServoDef)]),
    "adem_fixture_servo_create": (_i, [ctypes.POINTER(_vp), _vp, _ptr(ServoDef)]),
    "adem_fixture_servo_destroy": (None, [_vp]),
    "adem_fixture_servo_stress": (_i, [_vp, _cd_p]),
    "adem_fixture_servo_force": (_i, [_vp, _cd_p]),
    "adem_fixture_servo_target": (_i, [_vp, _cd_p]),
    "adem_fixture_servo_set_target": (_i, [_vp, _d]),
    "adem_fixture_servo_position": (_i, [_vp, _cd_p]),
    "adem_fixture_servo_displacement": (_i, [_vp, _cd_p]),
    "adem_fixture_servo_wall": (_i, [_vp, ctypes.POINTER(_vp)]),
    "adem_creep_test_def_init": (None, [_ptr(CreepTestDef)]),
    "adem_creep_result_free": (None, [_ptr(CreepResult)]),
    "adem_creep_test_run": (_i, [_ptr(CreepResult), _ptr(CreepTestDef), PROGRESS_FN, _vp]),
    "adem_creep_calibration_free": (None, [_ptr(CreepCalibration)]),
    "adem_creep_test_calibrate": (_i, [_ptr(CreepCalibration), _ptr(CreepTestDef),
                                       PROGRESS_FN, _vp]),
    "adem_creep_test_elastic_run": (_i, [_ptr(CreepElasticResult), _ptr(CreepTestDef),
                                         PROGRESS_FN, _vp]),
    "adem_creep_test_micro_predict": (_i, [_ptr(S.BurgersMicro), _cd_p, _cd_p,
                                           _ptr(CreepTestDef), _ptr(CreepCalibration),
                                           PROGRESS_FN, _vp]),
}

experiment_missing = _bind(_PROTOS)
has_experiment = not experiment_missing


def _require_lib():
    if experiment_missing:
        raise Error(-15, "the library does not export experiment.h: missing %s"
                    % ", ".join(experiment_missing))


def _choice(table, value, what):
    if isinstance(value, int) and value in table.values():
        return value
    try:
        return table[value]
    except (KeyError, TypeError):
        # an unknown integer goes to C, which names it (e.g. "mode = 7")
        if isinstance(value, int):
            return value
        raise ValueError("%s must be one of %s, got %r"
                         % (what, ", ".join(map(repr, table)), value)) from None


# ---------------------------------------------------------------- servo

class Servo(Fixture):
    """A stress (or force) servo platen: a plane wall moved by the control law of
    adem_servo_def (see experiment.h). Arguments left at None keep the C defaults:
    mode 'stress' ('force'), target 0.07e6 Pa (or N), area 0 m^2 (required > 0 in stress
    mode), gain 0 (automatic from contact_stiffness, N/m, required then), relax 0.5,
    max_velocity 0 (no limit), integral_time 0 s (proportional only), interval 1 step,
    ramp_time 0 s (a step load), point (0, 0, 0) m, normal (0, 0, -1) (towards the spheres),
    material 0, half_extent (0, 0) m (infinite).

    Owned by its world like every fixture. ``destroy()`` (or closing the world) frees it with
    adem_fixture_servo_destroy(), which also frees the servo's control state, before the
    world is destroyed.
    """

    n_walls = 1

    def __init__(self, world, *, mode=None, target=None, area=None, gain=None,
                 contact_stiffness=None, relax=None, max_velocity=None, integral_time=None,
                 interval=None, ramp_time=None, point=None, normal=None, material=None,
                 half_extent=None):
        _require_lib()
        self._raw = None
        d = ServoDef()
        lib.adem_servo_def_init(ctypes.byref(d))
        if mode is not None:
            d.mode = _choice(SERVO_MODES, mode, "mode")
        for name, v in (("target", target), ("area", area), ("gain", gain),
                        ("contact_stiffness", contact_stiffness), ("relax", relax),
                        ("max_velocity", max_velocity), ("integral_time", integral_time),
                        ("ramp_time", ramp_time)):
            if v is not None:
                setattr(d, name, float(v))
        if interval is not None:
            d.interval = int(interval)
        if material is not None:
            d.material = int(material)
        if point is not None:
            d.point = as_vec(point, 3, "point")
        if normal is not None:
            d.normal = as_vec(normal, 3, "normal")
        if half_extent is not None:
            d.half_extent = as_vec(half_extent, 2, "half_extent")
        super().__init__(world, self._create(lib.adem_fixture_servo_create, world,
                                             ctypes.byref(d)))
        self._def = d

    # World.close() sets every fixture's _ptr to None while its C world still exists, then
    # destroys the world. The servo's handle is released here at that moment, so that its
    # control state (which adem_world_destroy does not free) is freed too.
    @property
    def _ptr(self):
        return self._raw

    @_ptr.setter
    def _ptr(self, value):
        old = getattr(self, "_raw", None)
        self._raw = value
        if value is None and old is not None:
            w = getattr(self, "_world", None)
            if w is not None and w._ptr is not None:
                lib.adem_fixture_servo_destroy(old)

    def destroy(self):
        """Removes the servo (its wall and control fixture) from its world now."""
        if not self.alive:
            self._raw = None
            return
        if self._world._running:
            raise Error(ADEM_ERR_STATE, "Servo.destroy() called during a run of its world")
        self._world._fixtures.remove(self)
        self._ptr = None  # adem_fixture_servo_destroy

    @property
    def definition(self):
        d = self._def.as_dict()
        d.pop("version")
        inv = {v: k for k, v in SERVO_MODES.items()}
        d["mode"] = inv.get(d["mode"], d["mode"])
        return d

    def _get(self, fn):
        out = ctypes.c_double()
        call(fn, self._require(), ctypes.byref(out))
        return out.value

    @property
    def stress(self):
        """Compressive stress on the wall at the last step, Pa (force / area)."""
        return self._get(lib.adem_fixture_servo_stress)

    @property
    def force(self):
        """Compressive force on the wall at the last step, N."""
        return self._get(lib.adem_fixture_servo_force)

    @property
    def target(self):
        """Target after the ramp (Pa or N as the mode says)."""
        return self._get(lib.adem_fixture_servo_target)

    def set_target(self, target):
        """Changes the target from the next step on (ends any ramp)."""
        call(lib.adem_fixture_servo_set_target, self._require(), float(target))

    @property
    def displacement(self):
        """Displacement of the wall along its normal since creation, m (> 0 = into the
        spheres)."""
        return self._get(lib.adem_fixture_servo_displacement)

    def position(self, i=0):
        """Current point of the wall, m, shape (3,)."""
        if int(i) != 0:
            raise IndexError("a servo has one wall, got index %r" % (i,))
        out = (ctypes.c_double * 3)()
        call(lib.adem_fixture_servo_position, self._require(), out)
        return np.array(out)

    def _wall(self):
        out = ctypes.c_void_p()
        call(lib.adem_fixture_servo_wall, self._require(), ctypes.byref(out))
        return out.value

    def wall_force(self, i=0):
        """Force (N, shape (3,)) the spheres exerted on the servo wall in the last step."""
        out = (ctypes.c_double * 3)()
        call(lib.adem_fixture_wall_force, self._wall(), int(i), out)
        return np.array(out)

    def contact_count(self, i=0):
        """Number of sphere contacts on the servo wall in the last step."""
        out = ctypes.c_int64()
        call(lib.adem_fixture_contact_count, self._wall(), int(i), ctypes.byref(out))
        return out.value

    def set_velocity(self, v):
        raise Error(ADEM_ERR_STATE, "the servo sets its wall velocity itself")

    def translate(self, dx):
        raise Error(ADEM_ERR_STATE, "the servo moves its wall itself")


# ---------------------------------------------------------------- creep test

_MICRO_FIELDS = [n for n, _ in S.BurgersMicro._fields_]


def _creep_def(kw):
    """A CreepTestDef from keyword fields; returns (def, keep-alive arrays)."""
    kw = dict(kw)
    if "lambda_" in kw:
        if "lambda" in kw:
            raise TypeError("give lambda_ or lambda, not both")
        kw["lambda"] = kw.pop("lambda_")
    d = CreepTestDef()
    lib.adem_creep_test_def_init(ctypes.byref(d))
    keep = []
    names = {n for n, _ in CreepTestDef._fields_} - {"version", "on_output", "output_user"}
    unknown = set(kw) - names
    if unknown:
        raise TypeError("unknown adem_creep_test_def field(s): %s" % ", ".join(sorted(unknown)))
    for name, v in kw.items():
        if v is None:
            continue
        if name == "macro":
            from .material import params
            d.macro = params(v)
        elif name == "micro":
            if isinstance(v, S.BurgersMicro):
                d.micro = v
            elif isinstance(v, dict):
                d.micro = S.BurgersMicro(**{k: float(v.get(k, 0.0)) for k in _MICRO_FIELDS})
            else:
                vals = [float(x) for x in v]
                if len(vals) != 8:
                    raise ValueError("micro needs 8 values (%s), got %d"
                                     % (", ".join(_MICRO_FIELDS), len(vals)))
                d.micro = S.BurgersMicro(*vals)
        elif name == "wall_model":
            d.wall_model = _choice(WALL_MODELS, v, "wall_model")
        elif name == "correction":
            d.correction = _choice(CORRECTIONS, v, "correction")
        elif name == "output_times":
            arr = np.ascontiguousarray(np.atleast_1d(v), dtype=np.float64)
            if arr.ndim != 1:
                raise ValueError("output_times must be one-dimensional, got shape %s"
                                 % (arr.shape,))
            keep.append(arr)
            d.output_times = dptr(arr)
            if "n_output" not in kw or kw["n_output"] is None:
                d.n_output = arr.shape[0]
        elif name == "n_output":
            if int(v) < 0:
                raise ValueError("n_output = %r must be >= 0" % (v,))
            d.n_output = int(v)
        elif name in ("threads", "fit_iterations"):
            setattr(d, name, int(v))
        else:
            setattr(d, name, float(v))
    return d, keep


def _progress_fn(progress, pending):
    if progress is None:
        return PROGRESS_FN()  # NULL
    if not callable(progress):
        raise TypeError("progress must be callable as progress(dict), got %r" % (progress,))

    def trampoline(p, _user):
        try:
            info = p.contents.as_dict()
            info["stage"] = STAGES.get(info["stage"], info["stage"])
            return 1 if progress(info) else 0
        except BaseException as e:  # noqa: B902 -- nothing may unwind through C
            if not pending:
                pending.append(e)
            return 1

    return PROGRESS_FN(trampoline)


def _result(r):
    """The dict of an adem_creep_result (arrays copied; the C result is freed by the caller)."""
    n = r.n

    def take(p):
        return np.ctypeslib.as_array(p, shape=(n,)).copy() if (p and n) else np.empty(0)

    out = {name: getattr(r, name) for name, _ in CreepResult._fields_
           if name not in ("n", "t", "strain", "strain_macro", "stress", "micro")}
    out.update(n=n, t=take(r.t), strain=take(r.strain), strain_macro=take(r.strain_macro),
               stress=take(r.stress), micro=S.BurgersMicro(*[getattr(r.micro, k)
                                                              for k in _MICRO_FIELDS]))
    return out


def _run(cfn, out, kw, progress, outs=(), ins=()):
    """cfn(out, *outs, def, *ins, progress, NULL) with the def of the keywords `kw`."""
    _require_lib()
    d, keep = _creep_def(kw)
    pending = []
    fp = _progress_fn(progress, pending)  # kept alive by `fp` during the call
    lib.adem_clear_error()
    st = cfn(ctypes.byref(out), *outs, ctypes.byref(d), *ins, fp, None)
    msg = lib.adem_last_error().decode(errors="replace") if st else ""
    del keep
    if pending:
        raise pending[0]
    if st:
        raise Error(st, msg)


def creep_test_run(progress=None, **fields):
    """Runs one virtual creep test (adem_creep_test_run).

    Keywords are the fields of adem_creep_test_def (None or absent keeps the C default):
    diameter 0.1 m, height 0.15 m, ball_radius 1e-3 m, density 2300 kg/m^3, macro (E1, eta1,
    E2, eta2) = (50e6, 5e9, 12e6, 180e6) (a BurgersParams, dict or 4-sequence), nu 0.35,
    micro all zero (= converted from macro; a BurgersMicro, dict or 8-sequence), wall_model
    'burgers' ('linear'), stress 0.07e6 Pa, ramp_time 0.5 s, duration 1800 s, lambda_ 1000,
    dt 0 (automatic), safety 0.8, local_damping 0.7, bond_gap 0 (= 1e-3 r), output_times None
    (n_output log-spaced times; an array sets n_output to its length), n_output 40,
    error_from 5 s, threads 0, correction 'fit' ('elastic'), fit_iterations 1.

    ``progress(info)`` (optional) gets a dict of adem_creep_progress (stage 'creep',
    'elastic' or 'fit', run, time, duration, strain, stress, steps, wall_seconds); a true
    return value stops the test (asphaltdem.Error ADEM_ERR_CALLBACK); an exception it raises
    stops the test and is re-raised.

    Returns a dict: t (s), strain (DEM), strain_macro, stress (Pa) as numpy arrays of n
    values, and max_rel_error, rms_rel_error, mean_stress_error, micro (BurgersMicro), balls,
    bonds, steps, dt, ramp_time, wave_period, height, area, wall_seconds, n.
    """
    r = CreepResult()
    try:
        _run(lib.adem_creep_test_run, r, fields, progress)
        return _result(r)
    finally:
        if not experiment_missing:
            lib.adem_creep_result_free(ctypes.byref(r))


def creep_test_calibrate(progress=None, **fields):
    """Corrects the contact parameters so that the DEM creep curve matches the macro one
    (adem_creep_test_calibrate; method: the ``correction`` field). Keywords and progress as
    creep_test_run(). Returns a dict: micro_initial, micro_corrected (BurgersMicro),
    elastic_factor, elastic_strain, scale (4 factors: Maxwell spring, Maxwell dashpot, Kelvin
    spring, Kelvin dashpot), fit_before, fit_after (BurgersParams), fit_used (bool),
    iterations, before and after (dicts as creep_test_run() returns), size_factor,
    micro_bulk (the corrected parameters of the unbounded lattice), ball_radius, lambda and
    height (what creep_test_micro_predict() reads)."""
    c = CreepCalibration()
    try:
        _run(lib.adem_creep_test_calibrate, c, fields, progress)

        def micro(m):
            return S.BurgersMicro(*[getattr(m, k) for k in _MICRO_FIELDS])

        return {"micro_initial": micro(c.micro_initial),
                "micro_corrected": micro(c.micro_corrected),
                "elastic_factor": c.elastic_factor, "elastic_strain": c.elastic_strain,
                "scale": np.array(c.scale), "fit_before": S.BurgersParams(*c.fit_before),
                "fit_after": S.BurgersParams(*c.fit_after), "fit_used": bool(c.fit_used),
                "iterations": c.iterations, "before": _result(c.before),
                "after": _result(c.after), "size_factor": c.size_factor,
                "micro_bulk": micro(c.micro_bulk), "ball_radius": c.ball_radius,
                "lambda": getattr(c, "lambda"), "height": c.height}
    finally:
        if not experiment_missing:
            lib.adem_creep_calibration_free(ctypes.byref(c))


def creep_test_elastic_run(progress=None, **fields):
    """The elastic stage of the calibration alone (adem_creep_test_elastic_run; experimental):
    keywords and progress as creep_test_run(). Returns a dict of adem_creep_elastic_result:
    strain, factor (the elastic factor), gauge_strain, gauge_layer, bulk_factor, size_factor,
    area, lattice_area, area_ratio, surface_factor, end_factor (factor = bulk_factor x
    area_ratio x surface_factor x end_factor), height, balls, bonds, layers, end_balls,
    surface_balls, steps, wall_seconds."""
    e = CreepElasticResult()
    _run(lib.adem_creep_test_elastic_run, e, fields, progress)
    return e.as_dict()


def creep_test_micro_predict(cal, progress=None, **fields):
    """The contact parameters with which the specimen of the keyword fields follows the macro
    curve, predicted from a calibration on another specimen (adem_creep_test_micro_predict;
    experimental). ``cal``: the dict of creep_test_calibrate(), or any mapping with its keys
    micro_bulk (BurgersMicro, dict or 8-sequence), ball_radius, lambda and height. Returns
    (micro, lambda_, size_factor): a BurgersMicro, the time scaling to run the specimen at
    and its size factor."""
    _require_lib()
    c = CreepCalibration()
    c.micro_bulk = _creep_def({"micro": cal["micro_bulk"]})[0].micro
    c.ball_radius, c.height = float(cal["ball_radius"]), float(cal["height"])
    setattr(c, "lambda", float(cal["lambda"]))
    out, lam, g = S.BurgersMicro(), ctypes.c_double(0.0), ctypes.c_double(0.0)
    _run(lib.adem_creep_test_micro_predict, out, fields, progress,
         outs=(ctypes.byref(lam), ctypes.byref(g)), ins=(ctypes.byref(c),))
    return S.BurgersMicro(*[getattr(out, k) for k in _MICRO_FIELDS]), lam.value, g.value


__all__ = ["CORRECTIONS", "CreepCalibration", "CreepElasticResult", "CreepProgress",
           "CreepResult", "CreepTestDef", "SERVO_MODES", "STAGES", "Servo", "ServoDef",
           "WALL_MODELS", "creep_test_calibrate", "creep_test_elastic_run",
           "creep_test_micro_predict", "creep_test_run", "experiment_missing", "has_experiment"]
