"""The loaded rolling wheel and the virtual wheel tracking test (wheel_tracking.h).

- Wheel(world, **fields of adem_wheel_def): a cylinder wall driven along its travel, rolling
  without slip and pressed down by a load servo; owned by its world like every fixture;
- drive_eval(clock, **fields of adem_wheel_def) -> (u, pass): the drive law;
- WheelTracking(**fields of adem_wheel_tracking_def): the study's protocol built from a
  specimen, run pass by pass; results per pass and the micromechanics of the skeleton;
- ds(d45, d60, passes_per_minute=42.0): dynamic stability, passes/mm.

Definition structs are filled by the C ``*_def_init`` and only the fields given (not None)
are changed; the C library validates them and names a bad one in asphaltdem.Error.
``lambda`` is a Python keyword: pass the time scaling as ``lambda_`` (``**{"lambda": x}``
works too). Units are SI (m, N, s, Pa).
"""

import ctypes
import os

import numpy as np

from . import _structs as S
from ._lib import ClosedError, Error, Handle, _bind, as_vec, call, check, lib
from .fixture import Fixture
from .specimen import Specimen
from .world import World

_i, _i64, _d, _sz, _vp = ctypes.c_int, ctypes.c_int64, ctypes.c_double, ctypes.c_size_t, \
    ctypes.c_void_p
_ptr = ctypes.POINTER
_vpp = _ptr(_vp)
_cd_p = _ptr(_d)

ADEM_ERR_CAPACITY = -6
ADEM_ERR_STATE = -8
ADEM_ERR_CALLBACK = -16
ADEM_WT_CONTACT_TYPES = 5

DRIVES = {"constant": 0, "crank": 1}
SPECIMENS = {"section": 0, "slab": 1, "slice": 2}
RUBBER_FITS = {"path": 0, "centre": 1}
MICRO_BASES = {"as_given": 0, "bulk": 1}
#: adem_wheel_tracking_contact_type -> name
CONTACT_TYPES = {0: "agg-agg", 1: "agg-mastic", 2: "mastic-mastic", 3: "wheel", 4: "mould"}

PASS_FN = ctypes.CFUNCTYPE(_i, _vp, _ptr(S.WheelTrackingPass), _vp)

_PROTOS = {
    "adem_wheel_def_init": (None, [_ptr(S.WheelDef)]),
    "adem_fixture_wheel_create": (_i, [_vpp, _vp, _ptr(S.WheelDef)]),
    "adem_fixture_wheel_destroy": (None, [_vp]),
    "adem_fixture_wheel_state_get": (_i, [_ptr(S.WheelState), _vp]),
    "adem_fixture_wheel_state_set": (_i, [_vp, _ptr(S.WheelState)]),
    "adem_fixture_wheel_pass_get": (_i, [_ptr(S.WheelPass), _vp]),
    "adem_fixture_wheel_cylinder_get": (_i, [_vpp, _vp]),
    "adem_wheel_drive_eval": (_i, [_cd_p, _ptr(_i64), _ptr(S.WheelDef), _d]),
    "adem_wheel_tracking_def_init": (None, [_ptr(S.WheelTrackingDef)]),
    "adem_wheel_tracking_create": (_i, [_vpp, _ptr(S.WheelTrackingDef)]),
    "adem_wheel_tracking_destroy": (None, [_vp]),
    "adem_wheel_tracking_info_get": (_i, [_ptr(S.WheelTrackingInfo), _vp]),
    "adem_wheel_tracking_run": (_i, [_vp, _i64, PASS_FN, _vp]),
    "adem_wheel_tracking_passes_get": (_i, [_vp, _sz, _ptr(_sz), _vp]),
    "adem_wheel_tracking_ds_compute": (_i, [_cd_p, _d, _d, _d]),
    "adem_wheel_tracking_parts_get": (_i, [_vpp, _vpp, _vpp, _vp]),
    "adem_wheel_tracking_specimen_get": (_i, [_vpp, _vp]),
    "adem_wheel_tracking_checkpoint_write": (_i, [_vp, ctypes.c_char_p]),
    "adem_wheel_tracking_checkpoint_restore": (_i, [_vp, ctypes.c_char_p]),
    "adem_wheel_tracking_state_transfer": (_i, [_vp, _vp]),
    "adem_fixture_wheel_load_set": (_i, [_vp, _d]),
    "adem_wheel_tracking_aggregates_get": (_i, [_vp, _sz, _ptr(_sz), _vp]),
    "adem_wheel_tracking_contacts_get": (_i, [_ptr(S.WheelTrackingContacts), _sz, _ptr(_i64),
                                              _cd_p, _vp]),
    "adem_wheel_tracking_chains_get": (_i, [_vp, _sz, _ptr(_sz), _cd_p, _vp]),
}

wheel_tracking_missing = _bind(_PROTOS)
has_wheel_tracking = not wheel_tracking_missing


def _require_lib():
    if wheel_tracking_missing:
        raise Error(-15, "the library does not export wheel_tracking.h: missing %s"
                    % ", ".join(wheel_tracking_missing))


# ---------------------------------------------------------------- numpy records

_NP = {_i: np.intc, ctypes.c_int32: np.int32, _i64: np.int64, _d: np.float64,
       ctypes.c_uint64: np.uint64}


def _dtype(cls):
    """The numpy dtype of a flat ctypes struct (scalars and 1-D arrays), offsets from ctypes."""
    names, formats, offsets = [], [], []
    for name, t in cls._fields_:
        names.append(name)
        if issubclass(t, ctypes.Array):
            formats.append((_NP[t._type_], (t._length_,)))
        else:
            formats.append(_NP[t])
        offsets.append(getattr(cls, name).offset)
    dt = np.dtype({"names": names, "formats": formats, "offsets": offsets,
                   "itemsize": ctypes.sizeof(cls)})
    for name in names:
        if dt.fields[name][0].itemsize != getattr(cls, name).size:
            raise ImportError("asphaltdem: record size mismatch at %s.%s" % (cls.__name__, name))
    return dt


#: One record of adem_wheel_tracking_pass.
PASS_DTYPE = _dtype(S.WheelTrackingPass)
AGGREGATE_DTYPE = _dtype(S.WheelTrackingAggregate)
CHAIN_DTYPE = _dtype(S.WheelTrackingChain)


def _np_dict(st):
    """as_dict() with the array fields as numpy arrays."""
    out = st.as_dict()
    for name, t in st._fields_:
        if issubclass(t, ctypes.Array):
            out[name] = np.array(out[name])
    return out


def _fill_array(getter, dtype):
    """Two-call fill of a C array of records: getter(buf_or_None, cap, count_ptr) -> status."""
    n = ctypes.c_size_t()
    call(getter, None, 0, ctypes.byref(n))
    while True:
        arr = np.zeros(n.value, dtype=dtype)
        if n.value == 0:
            return arr
        lib.adem_clear_error()
        st = getter(arr.ctypes.data, arr.shape[0], ctypes.byref(n))
        if st == ADEM_ERR_CAPACITY and n.value > arr.shape[0]:
            continue
        check(st)
        return arr[:n.value]


# ---------------------------------------------------------------- definitions

def _choice(table, value, what):
    if isinstance(value, str):
        try:
            return table[value.lower()]
        except KeyError:
            raise ValueError("%s must be one of %s, got %r"
                             % (what, ", ".join(map(repr, table)), value)) from None
    return int(value)  # an unknown integer goes to C, which names it


def _choice_name(table, value):
    """The name of a C enum value in `table` (the value itself if it has none)."""
    return next((k for k, v in table.items() if v == value), value)


_WHEEL_VECS = ("centre", "axis", "direction")
_WHEEL_INTS = ("rolling", "material")


def _wheel_fields(d, kw):
    """Sets the fields of an S.WheelDef from keyword arguments (None keeps the default)."""
    names = {n for n, _ in S.WheelDef._fields_} - {"version"}
    unknown = set(kw) - names
    if unknown:
        raise TypeError("unknown adem_wheel_def field(s): %s" % ", ".join(sorted(unknown)))
    for name, v in kw.items():
        if v is None:
            continue
        if name in _WHEEL_VECS:
            setattr(d, name, as_vec(v, 3, name))
        elif name == "drive":
            d.drive = _choice(DRIVES, v, "drive")
        elif name in _WHEEL_INTS:
            setattr(d, name, int(v))
        else:
            setattr(d, name, float(v))
    return d


def wheel_def(**fields):
    """An S.WheelDef: the C defaults (adem_wheel_def_init, the study's wheel) overridden by
    `fields` (radius 0.1 m, width 0.05 m, centre (0.15, 0.15, 0.15) m, axis (0, 1, 0),
    direction (1, 0, 0), travel 0.23 m, pass_time 60/42 s, drive 'constant' ('crank'),
    reversal_fraction 0.1, rolling 1, load 765 N, load_ramp_time 0.1 s, start_delay 0.2 s,
    contact_stiffness 1e4 N/m, relax 0.5, integral_time 0 s, max_velocity 0 m/s, material 0)."""
    _require_lib()
    d = S.WheelDef()
    lib.adem_wheel_def_init(ctypes.byref(d))
    return _wheel_fields(d, fields)


def _definition_dict(d):
    out = d.as_dict()
    out.pop("version")
    inv = {v: k for k, v in DRIVES.items()}
    out["drive"] = inv.get(out["drive"], out["drive"])
    return out


def drive_eval(clock, **wheel_fields):
    """The drive law of a wheel of `wheel_fields` (adem_wheel_drive_eval): its position u (m)
    along the travel relative to the centre at `clock` s after its first step, and the pass
    it is in (0 before pass 1). Returns (u, pass)."""
    d = wheel_def(**wheel_fields)
    u, p = ctypes.c_double(), ctypes.c_int64()
    call(lib.adem_wheel_drive_eval, ctypes.byref(u), ctypes.byref(p), ctypes.byref(d),
         float(clock))
    return u.value, p.value


def ds(d45, d60, passes_per_minute=42.0):
    """Dynamic stability DS = 15 N / ((d60 - d45) in mm), passes/mm, from the rut depths d45
    and d60 (m) at lab minutes 45 and 60 (adem_wheel_tracking_ds_compute). A rut that did not
    grow (d60 <= d45: DS infinite) raises asphaltdem.Error ADEM_ERR_ILL_POSED."""
    _require_lib()
    out = ctypes.c_double()
    call(lib.adem_wheel_tracking_ds_compute, ctypes.byref(out), float(d45), float(d60),
         float(passes_per_minute))
    return out.value


# ---------------------------------------------------------------- borrowed objects

class _PartFixture(Fixture):
    """A fixture that belongs to another library object (the wheel's cylinder, the test's
    mould plate): the generic queries work, destroy() is refused."""

    n_walls = 1

    def __init__(self, world, ptr, owner):
        # not registered in world._fixtures: its owner ends it (and the world's end closes
        # it through _require, which checks the world)
        self._world = world
        self._ptr = ptr
        self._owner = owner

    def destroy(self):
        raise Error(ADEM_ERR_STATE, "this fixture belongs to its %s; destroy that instead"
                    % self._owner)


SETTABLE_STATE = ("position", "clock", "servo_integral", "passes_done", "crossings",
                  "crossing_height", "crossing_time", "crossing_load")


class Wheel(Fixture):
    """A loaded rolling wheel (adem_fixture_wheel_create): a cylinder wall driven back and
    forth along its travel by a user fixture, rolling without slip (omega = v / R) or
    sliding, pressed onto the specimen by a force servo on its height; it counts passes and
    records the axle height at each crossing of the travel's centre.

    Keyword arguments are the fields of adem_wheel_def (see wheel_def() for the C defaults);
    ``drive`` is 'constant' or 'crank' (or 0, 1).

    Owned by its world like every fixture; ``destroy()`` removes it (cylinder and driver)
    earlier. ``cylinder`` is the wheel's cylinder wall as a fixture object (wall_force(),
    wall_torque(), contacts(), contact_count(), position()); it belongs to the wheel. The
    same queries on the Wheel itself go to the cylinder. The driver sets the wall's velocity:
    set_velocity() and translate() are refused (use set_state(position=...)).
    """

    n_walls = 1

    def __init__(self, world, **fields):
        _require_lib()
        d = wheel_def(**fields)
        super().__init__(world, self._create(lib.adem_fixture_wheel_create, world,
                                             ctypes.byref(d)))
        self._def = d
        self._cyl = self._cylinder_part()

    @classmethod
    def _borrow(cls, world, ptr, owner):
        """A Wheel object for a wheel made by the library (not registered in the world)."""
        self = cls.__new__(cls)
        self._world = world
        self._ptr = ptr
        self._def = None
        self._owner = owner
        self._cyl = self._cylinder_part()
        return self

    def _cylinder_part(self):
        out = ctypes.c_void_p()
        call(lib.adem_fixture_wheel_cylinder_get, ctypes.byref(out), self._require())
        return _PartFixture(self._world, out.value, "wheel")

    @property
    def cylinder(self):
        """The wheel's cylinder wall (a fixture that belongs to the wheel)."""
        self._require()
        return self._cyl

    @property
    def definition(self):
        """The adem_wheel_def the wheel was made with, as a dict (None for the wheel of a
        WheelTracking)."""
        return None if self._def is None else _definition_dict(self._def)

    def destroy(self):
        """Removes the wheel (its cylinder and driver) from its world now."""
        if getattr(self, "_owner", None):
            raise Error(ADEM_ERR_STATE, "this wheel belongs to its %s" % self._owner)
        if not self.alive:
            self._ptr = None
            self._cyl._ptr = None
            return
        if self._world._running:
            raise Error(ADEM_ERR_STATE, "Wheel.destroy() called during a run of its world")
        ptr, self._ptr = self._ptr, None
        self._cyl._ptr = None
        self._world._fixtures.remove(self)
        lib.adem_fixture_wheel_destroy(ptr)

    # ------------------------------------------------------------ state

    def _state(self):
        s = S.WheelState()
        call(lib.adem_fixture_wheel_state_get, ctypes.byref(s), self._require())
        return s

    def state(self):
        """adem_wheel_state as a dict: position, velocity, angular_velocity ((3,) arrays),
        clock, load, load_target, servo_integral, contacts, passes_done, crossings,
        crossing_height, crossing_time, crossing_load, direction."""
        return _np_dict(self._state())

    def set_state(self, **fields):
        """Writes the settable fields of the state (%s), the others as they are now
        (adem_fixture_wheel_state_set); the cylinder moves to `position` at once."""
        bad = set(fields) - set(SETTABLE_STATE)
        if bad:
            raise TypeError("set_state() takes %s; not %s"
                            % (", ".join(SETTABLE_STATE), ", ".join(sorted(bad))))
        s = self._state()
        for name, v in fields.items():
            if v is None:
                continue
            if name == "position":
                s.position = as_vec(v, 3, "position")
            elif name in ("passes_done", "crossings"):
                setattr(s, name, int(v))
            else:
                setattr(s, name, float(v))
        call(lib.adem_fixture_wheel_state_set, self._require(), ctypes.byref(s))

    set_state.__doc__ = set_state.__doc__ % ", ".join(SETTABLE_STATE)

    def last_pass(self):
        """adem_wheel_pass of the last completed pass as a dict (pass, t_begin, t_end,
        load_mean, load_min, load_max, load_rms_error, crossing_height, crossing_load,
        steps); asphaltdem.Error ADEM_ERR_STATE before the first pass ends."""
        p = S.WheelPass()
        call(lib.adem_fixture_wheel_pass_get, ctypes.byref(p), self._require())
        return p.as_dict()

    # ------------------------------------------------------------ the cylinder's queries

    def wall_force(self, i=0):
        return self.cylinder.wall_force(i)

    def wall_torque(self, i=0):
        return self.cylinder.wall_torque(i)

    def contacts(self):
        return self.cylinder.contacts()

    def contact_count(self, i=0):
        return self.cylinder.contact_count(i)

    def position(self, i=0):
        return self.cylinder.position(i)

    wall_force.__doc__ = Fixture.wall_force.__doc__
    wall_torque.__doc__ = Fixture.wall_torque.__doc__
    contacts.__doc__ = Fixture.contacts.__doc__
    contact_count.__doc__ = Fixture.contact_count.__doc__
    position.__doc__ = "Current centre of the wheel's axle, m, shape (3,)."

    def set_velocity(self, v):
        raise Error(ADEM_ERR_STATE, "the wheel's driver sets its velocity itself")

    def translate(self, dx):
        raise Error(ADEM_ERR_STATE, "the wheel's driver moves it; use set_state(position=...)")

    def set_angular_velocity(self, w):
        raise Error(ADEM_ERR_STATE, "the wheel's driver sets its angular velocity itself")


class _BorrowedWorld(World):
    """The world of a WheelTracking: a World object over its handle that does not own it.
    close() only detaches this object (and the fixtures made through it); the test destroys
    the C world."""

    def __init__(self, ptr):  # noqa: super().__init__ would create a world
        self._ptr = ptr
        self._fixtures = []
        self._pending = None
        self._stop_requested = False
        self._running = 0
        self._def = None

    def close(self):
        if self._ptr is None:
            return
        if self._running:
            raise Error(ADEM_ERR_STATE, "the world of a WheelTracking cannot be closed during "
                        "a run")
        for f in self._fixtures:
            f._ptr = None  # a Servo frees its control state here, while the world exists
        self._fixtures = []
        self._ptr = None

    def __del__(self):
        pass  # nothing owned

    @property
    def definition(self):
        raise Error(ADEM_ERR_STATE, "the world of a WheelTracking was made by the library: "
                    "its definition is not known (see WheelTracking.info())")

    def __repr__(self):
        return "<asphaltdem.World of a WheelTracking%s>" % (
            "" if self._ptr is not None else " (closed)")


# ---------------------------------------------------------------- the test

_MICRO_FIELDS = [n for n, _ in S.BurgersMicro._fields_]
_MACRO_FIELDS = [n for n, _ in S.BurgersParams._fields_]
_WT_INTS = ("passes", "raise_light_bodies", "threads", "seed")


def _params_into(dst, v, names, what):
    """Fills a BurgersParams / BurgersMicro in place from a struct, a dict (the names it
    gives; the others keep their value) or a full sequence."""
    if isinstance(v, type(dst)):
        ctypes.memmove(ctypes.addressof(dst), ctypes.addressof(v), ctypes.sizeof(v))
        return
    if isinstance(v, dict):
        bad = set(v) - set(names)
        if bad:
            raise TypeError("%s has no field(s) %s; fields: %s"
                            % (what, ", ".join(sorted(bad)), ", ".join(names)))
        for k, x in v.items():
            setattr(dst, k, float(x))
        return
    vals = [float(x) for x in v]
    if len(vals) != len(names):
        raise ValueError("%s needs %d values (%s), got %d"
                         % (what, len(names), ", ".join(names), len(vals)))
    for k, x in zip(names, vals):
        setattr(dst, k, x)


def tracking_def(**fields):
    """(S.WheelTrackingDef, source): the C defaults (adem_wheel_tracking_def_init, the
    study's protocol) overridden by `fields`; see WheelTracking."""
    _require_lib()
    kw = dict(fields)
    if "lambda_" in kw:
        if "lambda" in kw:
            raise TypeError("give lambda_ or lambda, not both")
        kw["lambda"] = kw.pop("lambda_")
    d = S.WheelTrackingDef()
    lib.adem_wheel_tracking_def_init(ctypes.byref(d))
    names = {n for n, _ in S.WheelTrackingDef._fields_} - {"version"}
    unknown = set(kw) - names
    if unknown:
        raise TypeError("unknown adem_wheel_tracking_def field(s): %s"
                        % ", ".join(sorted(unknown)))
    source = None
    for name, v in kw.items():
        if v is None:
            continue
        if name == "specimen":
            d.specimen = _choice(SPECIMENS, v, "specimen")
        elif name == "rubber_fit":
            d.rubber_fit = _choice(RUBBER_FITS, v, "rubber_fit")
        elif name == "micro_basis":
            d.micro_basis = _choice(MICRO_BASES, v, "micro_basis")
        elif name == "source":
            if not isinstance(v, Specimen):
                raise TypeError("source must be an asphaltdem.Specimen or None, got %s"
                                % type(v).__name__)
            d.source = v._require()
            source = v
        elif name == "wheel":
            if not isinstance(v, dict):
                raise TypeError("wheel must be a dict of adem_wheel_def fields, got %s"
                                % type(v).__name__)
            _wheel_fields(d.wheel, v)
        elif name == "macro":
            _params_into(d.macro, v, _MACRO_FIELDS, "macro")
        elif name == "micro":
            _params_into(d.micro, v, _MICRO_FIELDS, "micro")
        elif name in _WT_INTS:
            setattr(d, name, int(v))
        else:
            setattr(d, name, float(v))
    return d, source


class WheelTracking(Handle):
    """A virtual wheel tracking test (adem_wheel_tracking_create): the specimen (generated,
    or `source`), the world, Burger's mastic, linear aggregates, the rigid mould and the
    wheel, built at once; run() runs it pass by pass.

    Keyword arguments are the fields of adem_wheel_tracking_def (None or absent keeps the C
    default, the study's protocol): specimen 'section' ('slab', or 'slice': a 3-D slice
    between frictionless side walls, experimental), source None (an asphaltdem.Specimen: a
    3-D specimen, or a plane section run as it is; kept alive by this object), slice_width
    0.06 m, section_thickness 0 m, slice_thickness 0.01 m, min_chip_area 0.5e-6 m^2, seed 1,
    macro {E1: 50e6, eta1: 5e9, E2: 12e6, eta2: 180e6} (a dict of the fields to change, a
    BurgersParams or a 4-sequence), nu 0.35, micro all zero (from macro; a dict, BurgersMicro
    or 8-sequence), micro_lambda 0, micro_basis 'as_given' ('bulk': micro is a creep
    calibration's micro_bulk, mapped onto the test's lattice), aggregate_stiffness 0 N/m, aggregate_stiffness_ratio 100,
    aggregate_friction 0.5, wheel {adem_wheel_def fields to change} (the study's wheel),
    patch_length 0.022 m, rubber_fit 'path' ('centre'), wheel_friction 0.5, mould_friction
    0.5, minutes 60, passes 0, passes_per_minute 42, lambda_ 50, density_scale 1,
    raise_light_bodies 1, dt 0 s, safety 0.5, local_damping 0.7, threads 0.

    Ownership: close() (or leaving a ``with`` block, or garbage collection) destroys the
    test and everything it made; ``world``, ``wheel`` and ``mould`` are views that belong to
    it (they do not keep it alive) and raise ClosedError afterwards. Not allowed from inside a
    run's callback. A plane section given as `source` is run as it is: do not close it
    before the test (specimen_save() refuses then).
    """

    _destroy = "adem_wheel_tracking_destroy"

    def __init__(self, **fields):
        self._ptr = None
        self._in_run = False
        d, self._source = tracking_def(**fields)
        out = ctypes.c_void_p()
        call(lib.adem_wheel_tracking_create, ctypes.byref(out), ctypes.byref(d))
        self._ptr = out.value
        self._def = d
        w, wh, m = ctypes.c_void_p(), ctypes.c_void_p(), ctypes.c_void_p()
        call(lib.adem_wheel_tracking_parts_get, ctypes.byref(w), ctypes.byref(wh),
             ctypes.byref(m), self._ptr)
        self._world = _BorrowedWorld(w.value)
        self._wheel = Wheel._borrow(self._world, wh.value, "WheelTracking")
        self._mould = _PartFixture(self._world, m.value, "WheelTracking") if m.value else None

    # ------------------------------------------------------------ life cycle

    def close(self):
        """Destroys the test (its world, wheel, mould and specimen). Idempotent."""
        if self._ptr is None:
            return
        if self._in_run:
            raise Error(ADEM_ERR_STATE, "WheelTracking.close() called from its own pass "
                        "callback; return True from the callback to stop the run first")
        self._world._running = 0
        self._world.close()
        self._wheel._ptr = None
        self._wheel._cyl._ptr = None
        if self._mould is not None:
            self._mould._ptr = None
        super().close()
        self._source = None

    def _may_collect(self):
        return not getattr(self, "_in_run", False)

    def __repr__(self):
        if self._ptr is None:
            return "<asphaltdem.WheelTracking (closed)>"
        n = self.passes_done
        return "<asphaltdem.WheelTracking: %d of %d passes>" % (n, self.info()["passes_planned"])

    @property
    def definition(self):
        """The adem_wheel_tracking_def it was built with, as a dict (version left out; source
        the Specimen object or None)."""
        out = self._def.as_dict()
        out.pop("version")
        out["source"] = self._source
        for name, table in (("specimen", SPECIMENS), ("rubber_fit", RUBBER_FITS),
                            ("micro_basis", MICRO_BASES)):
            out[name] = _choice_name(table, out[name])
        out["wheel"] = _definition_dict(self._def.wheel)
        return out

    @property
    def world(self):
        """The test's world (it belongs to the test: closing this object only detaches it)."""
        self._require()
        return self._world

    @property
    def wheel(self):
        """The test's wheel as a Wheel (state(), last_pass(), cylinder; it belongs to the
        test)."""
        self._require()
        return self._wheel

    @property
    def mould(self):
        """The mould's bottom plate as a fixture (it belongs to the test)."""
        self._require()
        return self._mould

    def state_hash(self):
        """FNV-1a hash of the exact bits of the world's state (adem_world_state_hash)."""
        return self.world.state_hash()

    # ------------------------------------------------------------ info and run

    def info(self):
        """adem_wheel_tracking_info as a dict (lo, hi as (3,) arrays, micro as a dict)."""
        i = S.WheelTrackingInfo()
        call(lib.adem_wheel_tracking_info_get, ctypes.byref(i), self._require())
        return _np_dict(i)

    def run(self, passes=0, callback=None):
        """Runs until `passes` passes are complete in all (0 = the protocol's
        passes_planned); can be called again to go on. ``callback(pass_dict)`` (optional)
        runs after each pass with the dict of its adem_wheel_tracking_pass; a true return
        value stops the run after that pass. Returns True if the passes were completed,
        False if the callback stopped the run. An exception raised by the callback stops the
        run and is re-raised here; other failures raise asphaltdem.Error."""
        ptr = self._require()
        if self._in_run or self._world._running:
            raise Error(ADEM_ERR_STATE, "a run of this WheelTracking is already in progress")
        stopped, pending = [], []
        if callback is None:
            fp = PASS_FN()  # NULL
        else:
            if not callable(callback):
                raise TypeError("callback must be callable as callback(pass_dict), got %r"
                                % (callback,))

            def trampoline(_wt, p, _user):
                try:
                    if callback(p.contents.as_dict()):
                        stopped.append(True)
                        return 1
                    return 0
                except BaseException as e:  # noqa: B902 -- nothing may unwind through C
                    pending.append(e)
                    return 1

            fp = PASS_FN(trampoline)  # referenced by `fp` until the call returns
        self._in_run = True
        self._world._running += 1
        try:
            lib.adem_clear_error()
            st = lib.adem_wheel_tracking_run(ptr, int(passes), fp, None)
            msg = lib.adem_last_error().decode(errors="replace") if st else ""
        finally:
            self._world._running -= 1
            self._in_run = False
        del fp
        if pending:
            e = pending[0]
            if hasattr(e, "add_note"):
                e.add_note("(raised in the WheelTracking pass callback; the run stopped: %s)"
                           % (msg or "no message"))
            raise e
        if st == ADEM_ERR_CALLBACK and stopped:
            return False
        if st:
            raise Error(st, msg)
        return True

    # ------------------------------------------------------------ results

    @property
    def passes_done(self):
        n = ctypes.c_size_t()
        call(lib.adem_wheel_tracking_passes_get, None, 0, ctypes.byref(n), self._require())
        return n.value

    def passes(self):
        """The results of every completed pass as a numpy structured array of PASS_DTYPE
        (pass, lab_minutes, rut, settlement, load_mean, load_error_crossing,
        load_error_mean, patch, pressure, ke_ratio, steps, wall_seconds)."""
        ptr = self._require()
        return _fill_array(lambda buf, cap, n: lib.adem_wheel_tracking_passes_get(
            buf, cap, n, ptr), PASS_DTYPE)

    def aggregates(self):
        """Kinematics of the coarse aggregates since the start as a dict of numpy arrays:
        body (n,) int64 world ids, sieve_size (n,) m, x0 (n, 3) m, dx (n, 3) m,
        rotation (n, 3) rad (axis x angle)."""
        ptr = self._require()
        arr = _fill_array(lambda buf, cap, n: lib.adem_wheel_tracking_aggregates_get(
            buf, cap, n, ptr), AGGREGATE_DTYPE)
        return {name: np.ascontiguousarray(arr[name]) for name in AGGREGATE_DTYPE.names}

    def contacts(self):
        """Contact statistics now, by type and bonded (adem_wheel_tracking_contacts_get): a
        list (a ContactStats) of 10 dicts, type ('agg-agg', 'agg-mastic', 'mastic-mastic',
        'wheel', 'mould') x bonded (False: the other contacts; True: intact bonds), with
        count, fn_mean, fn_p95, fn_max, fs_mean (N); its attributes ``broken`` (bonds broken
        so far) and ``coordination`` (the aggregates' mean number of aggregate contacts)."""
        ptr = self._require()
        n = 2 * ADEM_WT_CONTACT_TYPES
        buf = (S.WheelTrackingContacts * n)()
        broken, coord = ctypes.c_int64(), ctypes.c_double()
        call(lib.adem_wheel_tracking_contacts_get, buf, n, ctypes.byref(broken),
             ctypes.byref(coord), ptr)
        rows = []
        for c in buf:
            r = c.as_dict()
            r["type"] = CONTACT_TYPES.get(r["type"], r["type"])
            r["bonded"] = bool(r["bonded"])
            rows.append(r)
        return ContactStats(rows, broken.value, coord.value)

    def chains(self):
        """The force chains now (contacts whose normal force exceeds the mean) as a dict:
        body (n, 2) int64, point (n, 3) m, fn (n,) N, and fn_mean (N, the mean normal force
        of all sphere contacts)."""
        ptr = self._require()
        mean = ctypes.c_double()
        arr = _fill_array(lambda buf, cap, n: lib.adem_wheel_tracking_chains_get(
            buf, cap, n, ctypes.byref(mean), ptr), CHAIN_DTYPE)
        out = {name: np.ascontiguousarray(arr[name]) for name in CHAIN_DTYPE.names}
        out["fn_mean"] = mean.value
        return out

    def checkpoint_write(self, path):
        """Writes a checkpoint of the test (world, integrator, wheel, pass records) to `path`,
        crash-safe (adem_wheel_tracking_checkpoint_write); call it between passes."""
        call(lib.adem_wheel_tracking_checkpoint_write, self._require(), os.fsencode(path))

    def checkpoint_restore(self, path):
        """Restores a checkpoint into this test, which must be new and built from the same
        definition: run() then continues bit-identically (adem_wheel_tracking_checkpoint_restore)."""
        call(lib.adem_wheel_tracking_checkpoint_restore, self._require(), os.fsencode(path))

    def state_transfer(self, src):
        """Moves the state of `src` (a WheelTracking of the same specimen and protocol that has
        run passes) into this new test, which may have another lambda: run() then goes on at
        this test's acceleration from where `src` stands (experimental:
        adem_wheel_tracking_state_transfer)."""
        if not isinstance(src, WheelTracking):
            raise TypeError("WheelTracking.state_transfer: src must be a WheelTracking, got %s"
                            % type(src).__name__)
        call(lib.adem_wheel_tracking_state_transfer, self._require(), src._require())

    def specimen_save(self, path):
        """Saves the specimen the test runs (the plane section in SECTION) to an HDF5 file
        (adem_wheel_tracking_specimen_get + adem_specimen_save)."""
        sp = ctypes.c_void_p()
        call(lib.adem_wheel_tracking_specimen_get, ctypes.byref(sp), self._require())
        if self._source is not None and self._source.closed and sp.value == self._def.source:
            raise ClosedError("the source Specimen of this WheelTracking")
        call(lib.adem_specimen_save, sp.value, os.fsencode(path))


class ContactStats(list):
    """The list of WheelTracking.contacts() with ``broken`` and ``coordination``."""

    def __init__(self, rows, broken, coordination):
        super().__init__(rows)
        self.broken = broken
        self.coordination = coordination

    def get(self, type, bonded=False):
        """The row of contact type `type` (a name) and `bonded`."""
        for r in self:
            if r["type"] == type and r["bonded"] == bool(bonded):
                return r
        raise KeyError((type, bonded))

    def __repr__(self):
        return "ContactStats(%s, broken=%d, coordination=%g)" % (
            list.__repr__(self), self.broken, self.coordination)


__all__ = ["AGGREGATE_DTYPE", "CHAIN_DTYPE", "CONTACT_TYPES", "ContactStats", "DRIVES",
           "PASS_DTYPE", "SETTABLE_STATE", "SPECIMENS", "Wheel", "WheelTracking", "drive_eval",
           "ds", "has_wheel_tracking", "tracking_def", "wheel_def", "wheel_tracking_missing"]
