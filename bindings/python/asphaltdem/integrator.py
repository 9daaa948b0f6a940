"""The explicit integrator (integrator.h)."""

import ctypes

from . import _structs as S
from ._lib import STEP_FN, ClosedError, Error, Handle, call, lib

ADEM_ERR_STATE = -8
ADEM_ERR_CALLBACK = -16

# adem_integrator_def.density_scaling
DENSITY_SCALING_OFF = 0
DENSITY_SCALING_ALL = 1
DENSITY_SCALING_RAISE = 2
_SCALING_NAMES = {"off": 0, "all": 1, "raise": 2}


class Integrator(Handle):
    """Velocity-Verlet integrator of a world (adem_integrator_def).

    Arguments left at None keep the C defaults of adem_integrator_def_init(): dt = 0
    (automatic: safety x critical step), safety = 0.2, local_damping = 0,
    density_scaling = False, auto_dt_interval = 0, max_speed = 1e3 m/s, plane_axis = -1
    (3-D), min_body_mass = 0 kg (off).

    density_scaling: False/True (off / all bodies scaled), or 0, 1, 2, or "off", "all",
    "raise" (2: masses only raised where a body's critical step is below dt / safety).
    plane_axis: 0, 1 or 2 for plane mode with the section normal along x, y or z.

    The integrator keeps its world object alive; after the world is closed it raises
    ClosedError.
    """

    _destroy = "adem_integrator_destroy"  # frees only: safe after the world is gone

    def __init__(self, world, dt=None, safety=None, local_damping=None, density_scaling=None,
                 auto_dt_interval=None, max_speed=None, plane_axis=None, min_body_mass=None):
        self._ptr = None
        self._world = world
        self._in_run = False
        d = S.IntegratorDef()
        lib.adem_integrator_def_init(ctypes.byref(d))
        for name, v in (("dt", dt), ("safety", safety), ("local_damping", local_damping),
                        ("max_speed", max_speed), ("min_body_mass", min_body_mass)):
            if v is not None:
                setattr(d, name, float(v))
        if density_scaling is not None:
            if isinstance(density_scaling, str):
                if density_scaling not in _SCALING_NAMES:
                    raise ValueError("density_scaling must be one of %s, not %r"
                                     % (sorted(_SCALING_NAMES), density_scaling))
                d.density_scaling = _SCALING_NAMES[density_scaling]
            elif isinstance(density_scaling, bool):
                d.density_scaling = 1 if density_scaling else 0
            else:
                d.density_scaling = int(density_scaling)
        if plane_axis is not None:
            d.plane_axis = int(plane_axis)
        if auto_dt_interval is not None:
            d.auto_dt_interval = int(auto_dt_interval)
        out = ctypes.c_void_p()
        call(lib.adem_integrator_create, ctypes.byref(out), world._require(), ctypes.byref(d))
        self._ptr = out.value
        self._def = d

    def _require(self):
        if self._ptr is None or self._world._ptr is None:
            raise ClosedError("Integrator")
        return self._ptr

    @property
    def world(self):
        return self._world

    @property
    def definition(self):
        d = self._def.as_dict()
        d.pop("version")
        # False / True as before for modes 0 and 1; "raise" for mode 2
        ds = d["density_scaling"]
        d["density_scaling"] = "raise" if ds == DENSITY_SCALING_RAISE else bool(ds)
        return d

    def mass_scaling(self):
        """(added_fraction, max_factor) of the inertial masses at the last step
        (adem_integrator_mass_scaling_get)."""
        a, m = ctypes.c_double(), ctypes.c_double()
        call(lib.adem_integrator_mass_scaling_get, ctypes.byref(a), ctypes.byref(m),
             self._require())
        return a.value, m.value

    def _may_collect(self):
        return not getattr(self, "_in_run", False)

    @property
    def dt(self):
        """Current step, s (the automatic estimate after the first step or estimate)."""
        return lib.adem_integrator_dt(self._require())

    @dt.setter
    def dt(self, value):
        """A fixed step (s); 0 returns to the automatic step."""
        call(lib.adem_integrator_set_dt, self._require(), float(value))

    def critical_dt(self):
        """Critical-step estimate of the world now, s."""
        out = ctypes.c_double()
        call(lib.adem_integrator_critical_dt, self._require(), ctypes.byref(out))
        return out.value

    def run_steps(self, n, callback=None):
        """Runs `n` steps. ``callback(world, step, time)`` (optional) runs after each step; a
        true return value stops the run. Returns True if the run completed, False if a
        callback (this one or a UserFixture's) stopped it. An exception raised in a callback
        stops the run and is re-raised here; other failures raise asphaltdem.Error."""
        return self._run(lib.adem_integrator_run_steps, int(n), callback)

    def run_until(self, t, callback=None):
        """Runs until the world's time reaches `t` (s); see run_steps()."""
        return self._run(lib.adem_integrator_run_until, float(t), callback)

    def _run(self, cfn, arg, callback):
        ptr = self._require()
        w = self._world
        if w._running:
            raise Error(ADEM_ERR_STATE, "a run of this world is already in progress (an "
                        "integrator was run from inside a callback)")
        stopped = []
        if callback is None:
            fp = STEP_FN()  # NULL
        else:
            if not callable(callback):
                raise TypeError("callback must be callable as callback(world, step, time)")

            def trampoline(_world, step, time, _user):
                try:
                    if callback(w, step, time):
                        stopped.append(step)
                        return 1
                    return 0
                except BaseException as e:  # noqa: B902 -- nothing may unwind through C
                    w._set_pending(e)
                    return 1

            fp = STEP_FN(trampoline)  # referenced by `fp` until the call returns
        w._pending = None
        w._stop_requested = False
        w._running += 1
        self._in_run = True
        try:
            lib.adem_clear_error()
            st = cfn(ptr, arg, fp, None)
            msg = lib.adem_last_error().decode(errors="replace") if st else ""
        finally:
            w._running -= 1
            self._in_run = False
        pending, w._pending = w._pending, None
        fixture_stop, w._stop_requested = w._stop_requested, False
        if pending is not None:
            if hasattr(pending, "add_note"):
                pending.add_note("(raised in an asphaltdem callback; the run stopped: %s)"
                                 % (msg or "no message"))
            raise pending
        if st == ADEM_ERR_CALLBACK and (stopped or fixture_stop):
            return False
        if st:
            raise Error(st, msg)
        return True
