"""Loading of libasphaltdem, its version check, the error type and the C prototypes.

The library is looked up, in this order:

1. the path in the environment variable ``ASPHALTDEM_LIBRARY``;
2. a copy next to this package (``asphaltdem/libasphaltdem.so*``, as a wheel installs it);
3. the library directory recorded at install time by meson (``_install_config.py``);
4. ``ctypes.util.find_library('asphaltdem')`` (the system's search path).

Its major version (``adem_version_number() // 10000``) must equal ``EXPECTED_MAJOR``: another
major has another ABI, so the import fails with an ``ImportError`` naming both versions.
"""

import ctypes
import ctypes.util
import glob
import os
import sys

from . import _structs as S

EXPECTED_MAJOR = 0

c_double_p = ctypes.POINTER(ctypes.c_double)
c_int64_p = ctypes.POINTER(ctypes.c_int64)
c_int32_p = ctypes.POINTER(ctypes.c_int32)
c_size_t_p = ctypes.POINTER(ctypes.c_size_t)
c_void_pp = ctypes.POINTER(ctypes.c_void_p)

# Callback types of fixture.h and integrator.h. The handles are passed as plain addresses:
# the Python side maps them back to its objects through the closure.
FIXTURE_FN = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_double,
                              ctypes.c_double, ctypes.c_void_p)
STEP_FN = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_int64, ctypes.c_double,
                           ctypes.c_void_p)


def _candidates():
    env = os.environ.get("ASPHALTDEM_LIBRARY")
    if env:
        # An explicit request is not second-guessed: if it cannot be loaded, fail.
        return [env], True
    here = os.path.dirname(os.path.abspath(__file__))
    names = []
    for pat in ("libasphaltdem.so.%d" % EXPECTED_MAJOR, "libasphaltdem.so*",
                "libasphaltdem.%d.dylib" % EXPECTED_MAJOR, "libasphaltdem*.dylib",
                "asphaltdem*.dll", "libasphaltdem*.dll"):
        names += sorted(glob.glob(os.path.join(here, pat)))
    try:
        from . import _install_config  # written by bindings/python/meson.build at install
        libdir = getattr(_install_config, "LIBDIR", "")
        if libdir:
            names += sorted(glob.glob(os.path.join(libdir, "libasphaltdem.so.%d" % EXPECTED_MAJOR)))
            names += sorted(glob.glob(os.path.join(libdir, "libasphaltdem*.dylib")))
    except ImportError:
        pass
    found = ctypes.util.find_library("asphaltdem")
    if found:
        names.append(found)
    return names, False


def _load():
    names, explicit = _candidates()
    if not names:
        raise ImportError(
            "asphaltdem: libasphaltdem not found; set ASPHALTDEM_LIBRARY to the path of "
            "libasphaltdem.so (e.g. <build>/lib/libasphaltdem.so)")
    errors = []
    for name in names:
        try:
            return ctypes.CDLL(name), name
        except OSError as e:
            if explicit:
                raise ImportError("asphaltdem: cannot load ASPHALTDEM_LIBRARY=%r: %s"
                                  % (name, e)) from e
            errors.append("%s: %s" % (name, e))
    raise ImportError("asphaltdem: no candidate libasphaltdem could be loaded:\n  "
                      + "\n  ".join(errors))


lib, path = _load()

lib.adem_version_number.restype = ctypes.c_int
lib.adem_version_number.argtypes = []
lib.adem_version.restype = ctypes.c_char_p
lib.adem_version.argtypes = []

version_number = lib.adem_version_number()
version = lib.adem_version().decode()
version_major = version_number // 10000


def check_major(number, expected=EXPECTED_MAJOR, where=None):
    """Raises ImportError unless ``number // 10000 == expected`` (exposed for the tests)."""
    major = number // 10000
    if major != expected:
        raise ImportError(
            "asphaltdem: the library %s has version %d.%d.%d (major %d), but this Python "
            "package is written for major version %d; use matching versions"
            % (where or path, major, number // 100 % 100, number % 100, major, expected))


check_major(version_number)


# ------------------------------------------------------------------------------ errors

lib.adem_status_name.restype = ctypes.c_char_p
lib.adem_status_name.argtypes = [ctypes.c_int]
lib.adem_status_str.restype = ctypes.c_char_p
lib.adem_status_str.argtypes = [ctypes.c_int]
lib.adem_last_error.restype = ctypes.c_char_p
lib.adem_last_error.argtypes = []
lib.adem_clear_error.restype = None
lib.adem_clear_error.argtypes = []


class Error(RuntimeError):
    """A libasphaltdem call failed.

    Attributes: ``status`` (the negative adem_status), ``name`` (e.g. "ADEM_ERR_INVALID") and
    ``message`` (adem_last_error() right after the failure, naming the bad value; when the
    library left none, its generic description of the status).
    """

    def __init__(self, status, message=None, name=None):
        self.status = int(status)
        self.name = name if name is not None else lib.adem_status_name(self.status).decode()
        if not message:
            message = lib.adem_status_str(self.status).decode()
        self.message = message
        super().__init__("%s (%s, %d)" % (message, self.name, self.status))


class ClosedError(Error):
    """An object was used after its world (or itself) was closed or destroyed."""

    def __init__(self, what):
        super().__init__(-8, "%s is closed (its world was closed or it was destroyed)" % what)


class Handle:
    """Owns one library object: close() destroys it once (also at the end of a with-block or
    when the Python object is collected); a closed handle raises ClosedError when used.

    Subclasses set ``_ptr`` and name the library's destroy function in ``_destroy``.
    """

    _ptr = None
    _destroy = None

    def _require(self):
        if self._ptr is None:
            raise ClosedError(type(self).__name__)
        return self._ptr

    @property
    def closed(self):
        return self._ptr is None

    def close(self):
        ptr, self._ptr = self._ptr, None
        if ptr is not None:
            getattr(lib, self._destroy)(ptr)

    def _may_collect(self):
        """False while collecting the object must not close it (e.g. inside a run)."""
        return True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        if getattr(self, "_ptr", None) is not None and not is_finalizing() and self._may_collect():
            self.close()


def check(status):
    """Raises Error for a non-zero status, with the library's message of this thread."""
    if status:
        raise Error(status, lib.adem_last_error().decode(errors="replace"))


def call(fn, *args):
    """Calls a fallible C function and raises on failure.

    The thread's last message is cleared first, so that a code returned without a message
    (possible for out-of-memory paths) does not carry a stale text from an older failure.
    """
    lib.adem_clear_error()
    check(fn(*args))


def status_name(status):
    return lib.adem_status_name(int(status)).decode()


def status_str(status):
    return lib.adem_status_str(int(status)).decode()


# ------------------------------------------------------------------------------ prototypes

_i, _i32, _i64, _u32, _u64 = (ctypes.c_int, ctypes.c_int32, ctypes.c_int64, ctypes.c_uint32,
                              ctypes.c_uint64)
_d, _sz, _vp = ctypes.c_double, ctypes.c_size_t, ctypes.c_void_p
_ptr = ctypes.POINTER

_PROTOS = {
    # world.h
    "adem_world_def_init": (None, [_ptr(S.WorldDef)]),
    "adem_world_create": (_i, [c_void_pp, _ptr(S.WorldDef)]),
    "adem_world_destroy": (None, [_vp]),
    "adem_world_set_threads": (_i, [_vp, _i]),
    "adem_world_set_gravity": (_i, [_vp, c_double_p]),
    "adem_material_def_init": (None, [_ptr(S.MaterialDef)]),
    "adem_world_add_material": (_i, [_vp, _ptr(S.MaterialDef), c_int32_p]),
    "adem_world_material_count": (_i32, [_vp]),
    "adem_world_add_ball": (_i, [_vp, _i32, c_double_p, _d, c_int64_p]),
    "adem_world_add_balls": (_i, [_vp, _i32, _sz, c_double_p, c_double_p, c_int64_p]),
    "adem_clump_def_init": (None, [_ptr(S.ClumpDef)]),
    "adem_world_add_clump": (_i, [_vp, _ptr(S.ClumpDef), c_int64_p]),
    "adem_world_body_mass_props": (_i, [_vp, _i64, _ptr(S.MassProps)]),
    "adem_world_body_count": (_i64, [_vp]),
    "adem_world_sphere_count": (_i64, [_vp]),
    "adem_world_body_info": (_i, [_vp, _i64, _ptr(ctypes.c_int), c_int32_p, c_int32_p]),
    "adem_state_width": (_i, [_i]),
    "adem_world_get_state": (_i, [_vp, _i, _i64, _i64, c_double_p, _sz]),
    "adem_world_set_state": (_i, [_vp, _i, _i64, _i64, c_double_p]),
    "adem_world_set_external_force": (_i, [_vp, _i64, c_double_p, c_double_p]),
    "adem_world_set_fixed": (_i, [_vp, _i64, _i]),
    "adem_world_get_stats": (_i, [_vp, _ptr(S.WorldStats)]),
    "adem_world_get_timings": (_i, [_vp, _ptr(S.WorldTimings)]),
    "adem_world_reset_timings": (_i, [_vp]),
    "adem_world_state_hash": (_u64, [_vp]),
    "adem_world_state_copy": (_i, [_vp, _vp, _d]),
    "adem_world_time_set": (_i, [_vp, _d]),
    "adem_world_get_contacts": (_i, [_vp, _vp, _sz, c_size_t_p]),
    # contact.h
    "adem_linear_def_init": (None, [_ptr(S.LinearDef)]),
    "adem_contact_model_linear_create": (_i, [c_void_pp, _ptr(S.LinearDef)]),
    "adem_contact_model_destroy": (None, [_vp]),
    "adem_contact_model_law": (_i, [_vp]),
    "adem_world_set_contact_model": (_i, [_vp, _i32, _i32, _vp]),
    "adem_burgers_def_init": (None, [_ptr(S.BurgersDef)]),
    "adem_contact_model_burgers_create": (_i, [c_void_pp, _ptr(S.BurgersDef)]),
    "adem_world_bond_contacts": (_i, [_vp, _i32, _i32, _d, c_int64_p]),
    "adem_world_contact_states_get": (_i, [_vp, _sz, c_size_t_p, _vp]),
    "adem_world_contact_states_set": (_i, [c_size_t_p, _vp, _vp, _sz]),
    "adem_world_bond_counts": (_i, [_vp, c_int64_p, c_int64_p]),
    "adem_world_bonds_add": (_i, [c_int64_p, _vp, c_int64_p, _sz]),
    "adem_world_contact_law_get": (_i, [ctypes.POINTER(ctypes.c_int), _vp, _i32, _i32]),
    # fixture.h
    "adem_plane_def_init": (None, [_ptr(S.PlaneDef)]),
    "adem_fixture_plane_create": (_i, [c_void_pp, _vp, _ptr(S.PlaneDef)]),
    "adem_fixture_box_create": (_i, [c_void_pp, _vp, c_double_p, c_double_p, _i32]),
    "adem_fixture_user_create": (_i, [c_void_pp, _vp, FIXTURE_FN, _vp]),
    "adem_fixture_destroy": (None, [_vp]),
    "adem_fixture_set_velocity": (_i, [_vp, c_double_p]),
    "adem_fixture_translate": (_i, [_vp, c_double_p]),
    "adem_fixture_position": (_i, [_vp, _i, c_double_p]),
    "adem_fixture_wall_force": (_i, [_vp, _i, c_double_p]),
    "adem_fixture_contact_count": (_i, [_vp, _i, c_int64_p]),
    "adem_cylinder_def_init": (None, [_ptr(S.CylinderDef)]),
    "adem_fixture_cylinder_create": (_i, [c_void_pp, _vp, _ptr(S.CylinderDef)]),
    "adem_fixture_angular_velocity_set": (_i, [_vp, c_double_p]),
    "adem_fixture_wall_torque_get": (_i, [c_double_p, _vp, _i]),
    "adem_fixture_contacts_get": (_i, [_vp, _sz, c_size_t_p, _vp]),
    # integrator.h
    "adem_integrator_def_init": (None, [_ptr(S.IntegratorDef)]),
    "adem_integrator_create": (_i, [c_void_pp, _vp, _ptr(S.IntegratorDef)]),
    "adem_integrator_destroy": (None, [_vp]),
    "adem_integrator_run_steps": (_i, [_vp, _i64, STEP_FN, _vp]),
    "adem_integrator_run_until": (_i, [_vp, _d, STEP_FN, _vp]),
    "adem_integrator_dt": (_d, [_vp]),
    "adem_integrator_set_dt": (_i, [_vp, _d]),
    "adem_integrator_critical_dt": (_i, [_vp, c_double_p]),
    "adem_integrator_mass_scaling_get": (_i, [c_double_p, c_double_p, _vp]),
}

# material.h (the macro Burger's model). Bound only when the library exports all of it, so
# that a library built while that module is being written still serves the core API.
_MATERIAL_PROTOS = {
    "adem_burgers_creep_analytic": (_i, [c_double_p, _ptr(S.BurgersParams), _d, c_double_p,
                                         _sz]),
    "adem_stress_history_create": (_i, [c_void_pp, c_double_p, c_double_p, _sz]),
    "adem_stress_history_ramp_hold": (_i, [c_void_pp, _d, _d]),
    "adem_stress_history_creep_recovery": (_i, [c_void_pp, _d, _d, _d]),
    "adem_cyclic_load_def_init": (None, [_ptr(S.CyclicLoadDef)]),
    "adem_stress_history_cyclic": (_i, [c_void_pp, _ptr(S.CyclicLoadDef)]),
    "adem_stress_history_destroy": (None, [_vp]),
    "adem_stress_history_count": (_sz, [_vp]),
    "adem_stress_history_knots": (_i, [c_double_p, c_double_p, _sz, _vp]),
    "adem_stress_history_eval": (_i, [c_double_p, _vp, _d]),
    "adem_burgers_solver_def_init": (None, [_ptr(S.BurgersSolverDef)]),
    "adem_burgers_response": (_i, [c_double_p, c_double_p, _ptr(S.BurgersParams), _vp,
                                   c_double_p, _sz, _ptr(S.BurgersSolverDef)]),
    "adem_burgers_fit_def_init": (None, [_ptr(S.BurgersFitDef)]),
    "adem_burgers_fit": (_i, [_ptr(S.BurgersFitResult), _vp, c_double_p, c_double_p, _sz,
                              _ptr(S.BurgersFitDef)]),
    "adem_creep_csv_def_init": (None, [_ptr(S.CreepCsvDef)]),
    "adem_creep_data_read": (_i, [_ptr(S.CreepData), ctypes.c_char_p, _ptr(S.CreepCsvDef)]),
    "adem_creep_data_read_into": (_i, [c_size_t_p, c_double_p, c_double_p, c_double_p, _sz,
                                       ctypes.c_char_p, _ptr(S.CreepCsvDef)]),
    "adem_creep_data_free": (None, [_ptr(S.CreepData)]),
    "adem_creep_data_history_create": (_i, [c_void_pp, _ptr(S.CreepData)]),
    "adem_creep_data_ramp_get": (_i, [c_double_p, c_double_p, _ptr(S.CreepData)]),
    "adem_burgers_micro_from_macro": (_i, [_ptr(S.BurgersMicro), _ptr(S.BurgersParams), _d,
                                           _d]),
    "adem_burgers_micro_mastic_aggregate": (_i, [_ptr(S.BurgersMicro), _ptr(S.BurgersMicro),
                                                 _d, _d]),
}


def _bind(table):
    missing = []
    for name, (res, args) in table.items():
        try:
            f = getattr(lib, name)
        except AttributeError:
            missing.append(name)
            continue
        f.restype = res
        f.argtypes = args
    return missing


_missing_core = _bind(_PROTOS)
if _missing_core:
    raise ImportError("asphaltdem: the library %s lacks the symbols %s; it is not the "
                      "libasphaltdem this package was written for"
                      % (path, ", ".join(_missing_core)))

material_missing = _bind(_MATERIAL_PROTOS)
has_material = not material_missing


def as_vec(v, n, what):
    """A ctypes double[n] filled from a sequence of n finite-or-not numbers (C checks them)."""
    try:
        vals = [float(x) for x in v]
    except TypeError:
        raise TypeError("%s must be a sequence of %d numbers, got %r" % (what, n, v)) from None
    if len(vals) != n:
        raise ValueError("%s must have %d components, got %d" % (what, n, len(vals)))
    return (ctypes.c_double * n)(*vals)


def dptr(a):
    """double* of a float64 C-contiguous numpy array (no copy)."""
    return a.ctypes.data_as(c_double_p)


def is_finalizing():
    return sys.is_finalizing()
