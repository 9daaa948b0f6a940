"""The world: domain, materials, bodies and their state (world.h)."""

import ctypes

import numpy as np

from . import _structs as S
from ._lib import Error, Handle, as_vec, call, check, dptr, is_finalizing, lib

ADEM_ERR_STATE = -8
ADEM_ERR_CAPACITY = -6

#: State fields of get()/set(): name -> adem_state_field code. The width per body (3, 4 or 1)
#: comes from adem_state_width(), so that it is defined in one place.
FIELDS = {"position": 0, "velocity": 1, "angvel": 2, "force": 3, "torque": 4,
          "orientation": 5, "radius": 6, "mass": 7, "displacement": 8}
WIDTHS = {name: lib.adem_state_width(code) for name, code in FIELDS.items()}
#: Fields that set() accepts (the others are read only in the C API).
WRITABLE = ("position", "velocity", "angvel", "orientation")

BODY_KINDS = {0: "ball", 1: "clump"}

#: numpy mirror of adem_contact_info (one record per sphere-sphere contact).
CONTACT_DTYPE = np.dtype([("body", np.int64, (2,)), ("material", np.int32, (2,)),
                          ("point", np.float64, (3,)), ("normal", np.float64, (3,)),
                          ("force", np.float64, (3,)), ("overlap", np.float64),
                          ("bond", np.int32)], align=True)
for _name, _t in S.ContactInfo._fields_:
    if CONTACT_DTYPE.fields[_name][1] != getattr(S.ContactInfo, _name).offset:
        raise ImportError("asphaltdem: contact record layout mismatch at field %r" % _name)
if CONTACT_DTYPE.itemsize != ctypes.sizeof(S.ContactInfo):
    raise ImportError("asphaltdem: contact record size mismatch")

#: One contact's history (adem_contact_state): the two stable sphere ids (lower first), the
#: periodic image of the second, the law (0 linear, 1 Burger's), the width in use and the
#: state (see contact.h for each law's layout).
CONTACT_STATE_DTYPE = np.dtype([("sphere", np.int64, (2,)), ("image", np.int32, (3,)),
                                ("law", np.int32), ("width", np.int32),
                                ("state", np.float64, (S.CONTACT_STATE_MAX,))], align=True)
for _name, _t in S.ContactState._fields_:
    if CONTACT_STATE_DTYPE.fields[_name][1] != getattr(S.ContactState, _name).offset:
        raise ImportError("asphaltdem: contact state layout mismatch at field %r" % _name)
if CONTACT_STATE_DTYPE.itemsize != ctypes.sizeof(S.ContactState):
    raise ImportError("asphaltdem: contact state size mismatch")


def input_array(a, shape, what):
    """A float64 C-contiguous view of `a` (a copy only when `a` is not one already).

    `shape` may contain None for "any length"; the checked array is returned.
    """
    arr = np.ascontiguousarray(a, dtype=np.float64)
    if arr.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, arr.shape)):
        want = "(" + ", ".join("n" if s is None else str(s) for s in shape) + \
            ("," if len(shape) == 1 else "") + ")"
        raise ValueError("%s must have shape %s, got %s" % (what, want, arr.shape))
    return arr


def check_out(out, shape, what="out"):
    """Checks a caller buffer that C fills in place: no copy is ever made of it."""
    if not isinstance(out, np.ndarray):
        raise ValueError("%s must be a numpy.ndarray, got %s" % (what, type(out).__name__))
    if out.dtype != np.float64:
        raise ValueError("%s must have dtype float64, got %s" % (what, out.dtype))
    if not out.flags.c_contiguous:
        raise ValueError("%s must be C-contiguous" % what)
    if not out.flags.writeable:
        raise ValueError("%s must be writeable" % what)
    if out.shape != tuple(shape):
        raise ValueError("%s must have shape %s, got %s" % (what, tuple(shape), out.shape))
    return out


class World(Handle):
    """A simulation world (adem_world).

    Keyword arguments are the fields of adem_world_def; those left at None keep the C default
    of adem_world_def_init():

    - ``gravity`` (m/s^2): default (0, 0, -9.81)
    - ``lo``, ``hi`` (m): domain corners; default (0, 0, 0) and (1, 1, 1)
    - ``periodic``: three flags; default (0, 0, 0)
    - ``threads``: OpenMP threads, 0 = OpenMP's default; default 0 (results do not depend on it)
    - ``skin`` (m): Verlet skin, 0 = automatic; default 0

    Arrays: inputs (positions, radii, ...) are passed to C as pointers; they are converted with
    ``np.ascontiguousarray(x, dtype=float64)``, which copies only when the input is not already
    a C-contiguous float64 array. ``get(field, out=buf)`` writes into ``buf`` itself.

    Ownership: the world owns its fixtures (they live until the world is closed or they are
    destroyed) and keeps their Python objects, and so the Python callbacks of user fixtures,
    alive. ``close()`` (or leaving a ``with`` block, or garbage collection) destroys the C
    world and with it every fixture; afterwards the world, its fixtures and integrators raise
    ``ClosedError``. Not thread safe: use one world from one thread at a time.
    """

    def __init__(self, *, gravity=None, lo=None, hi=None, periodic=None, threads=None,
                 skin=None):
        self._ptr = None
        self._fixtures = []
        self._pending = None       # first exception raised by a Python callback in a run
        self._stop_requested = False  # a user fixture returned a true value
        self._running = 0
        d = S.WorldDef()
        lib.adem_world_def_init(ctypes.byref(d))
        if gravity is not None:
            d.gravity = as_vec(gravity, 3, "gravity")
        if lo is not None:
            d.lo = as_vec(lo, 3, "lo")
        if hi is not None:
            d.hi = as_vec(hi, 3, "hi")
        if periodic is not None:
            p = [int(x) for x in periodic]
            if len(p) != 3:
                raise ValueError("periodic must have 3 flags, got %d" % len(p))
            d.periodic = (ctypes.c_int * 3)(*p)
        if threads is not None:
            d.threads = int(threads)
        if skin is not None:
            d.skin = float(skin)
        out = ctypes.c_void_p()
        call(lib.adem_world_create, ctypes.byref(out), ctypes.byref(d))
        self._ptr = out.value
        self._def = d

    # ------------------------------------------------------------ life cycle

    def close(self):
        """Destroys the C world and all its fixtures. Idempotent; not allowed during a run."""
        if self._ptr is None:
            return
        if self._running:
            raise Error(ADEM_ERR_STATE, "World.close() called from a callback of a running "
                        "integrator; stop the run first (return True from the callback)")
        for f in self._fixtures:
            f._ptr = None
        self._fixtures = []
        ptr, self._ptr = self._ptr, None
        lib.adem_world_destroy(ptr)

    def __del__(self):
        if getattr(self, "_ptr", None) is not None and not is_finalizing():
            self._running = 0
            self.close()

    def __repr__(self):
        if self._ptr is None:
            return "<asphaltdem.World (closed)>"
        return "<asphaltdem.World: %d bodies, %d spheres, %d materials>" % (
            self.body_count, self.sphere_count, self.material_count)

    @property
    def definition(self):
        """The adem_world_def used to create the world, as a dict (version left out)."""
        d = self._def.as_dict()
        d.pop("version")
        return d

    @property
    def fixtures(self):
        """The fixtures alive in this world, in order of creation."""
        return tuple(self._fixtures)

    def set_threads(self, threads):
        """OpenMP threads (0 = default); results are bit-identical for any count."""
        call(lib.adem_world_set_threads, self._require(), int(threads))

    def set_gravity(self, g):
        """Gravity, m/s^2."""
        call(lib.adem_world_set_gravity, self._require(), as_vec(g, 3, "gravity"))

    # ------------------------------------------------------------ materials and bodies

    def add_material(self, density=None, name=None):
        """Adds a material (density in kg/m^3, C default 2650) and returns its id."""
        d = S.MaterialDef()
        lib.adem_material_def_init(ctypes.byref(d))
        if density is not None:
            d.density = float(density)
        if name is not None:
            d.name = name.encode() if isinstance(name, str) else bytes(name)
        out = ctypes.c_int32()
        call(lib.adem_world_add_material, self._require(), ctypes.byref(d), ctypes.byref(out))
        return out.value

    @property
    def material_count(self):
        return lib.adem_world_material_count(self._require())

    def add_ball(self, material, pos, radius):
        """Adds a ball of `radius` (m) at `pos` (m); returns its body id."""
        out = ctypes.c_int64()
        call(lib.adem_world_add_ball, self._require(), int(material), as_vec(pos, 3, "pos"),
             float(radius), ctypes.byref(out))
        return out.value

    def add_balls(self, material, pos, radius):
        """Adds n balls at once (all or nothing); returns the first of their consecutive ids.

        `pos` is (n, 3) in m, `radius` (n,) in m or one number for all.
        """
        ptr = self._require()
        p = input_array(pos, (None, 3), "pos")
        n = p.shape[0]
        if np.ndim(radius) == 0:
            r = np.full(n, float(radius))
        else:
            r = input_array(radius, (n,), "radius")
        out = ctypes.c_int64()
        call(lib.adem_world_add_balls, ptr, int(material), n, dptr(p), dptr(r),
             ctypes.byref(out))
        return out.value

    def add_clump(self, material, pebble_pos, pebble_radius, resolution=None):
        """Adds a rigid clump of overlapping pebbles; returns its body id.

        `pebble_pos` (n, 3) m in world coordinates, `pebble_radius` (n,) m; `resolution`
        (C default 128) sets the grid that integrates the mass properties of the union.
        """
        ptr = self._require()
        p = input_array(pebble_pos, (None, 3), "pebble_pos")
        n = p.shape[0]
        r = input_array(pebble_radius, (n,), "pebble_radius")
        d = S.ClumpDef()
        lib.adem_clump_def_init(ctypes.byref(d))
        d.material = int(material)
        d.n_pebbles = n
        d.pebble_pos = dptr(p)
        d.pebble_radius = dptr(r)
        if resolution is not None:
            d.resolution = int(resolution)
        out = ctypes.c_int64()
        call(lib.adem_world_add_clump, ptr, ctypes.byref(d), ctypes.byref(out))
        return out.value

    @property
    def body_count(self):
        return lib.adem_world_body_count(self._require())

    @property
    def sphere_count(self):
        return lib.adem_world_sphere_count(self._require())

    def __len__(self):
        return self.body_count

    def mass_props(self, id):
        """Mass properties of body `id`: dict of mass (kg), volume (m^3), centre (3,) m,
        inertia (3,) kg m^2 (principal, ascending for clumps), orientation (4,) (w, x, y, z)."""
        m = S.MassProps()
        call(lib.adem_world_body_mass_props, self._require(), int(id), ctypes.byref(m))
        return {"mass": m.mass, "volume": m.volume, "centre": np.array(m.centre),
                "inertia": np.array(m.inertia), "orientation": np.array(m.orientation)}

    def body_info(self, id):
        """Kind ('ball' or 'clump'), material id and number of spheres of body `id`."""
        kind, mat, ns = ctypes.c_int(), ctypes.c_int32(), ctypes.c_int32()
        call(lib.adem_world_body_info, self._require(), int(id), ctypes.byref(kind),
             ctypes.byref(mat), ctypes.byref(ns))
        return {"kind": BODY_KINDS.get(kind.value, kind.value), "material": mat.value,
                "n_spheres": ns.value}

    # ------------------------------------------------------------ state

    @staticmethod
    def _field(field):
        try:
            return FIELDS[field], WIDTHS[field]
        except KeyError:
            raise ValueError("unknown state field %r; one of %s"
                             % (field, ", ".join(FIELDS))) from None

    def get(self, field, out=None, first=0, count=None):
        """State of bodies [first, first + count) (default: all) in id order.

        Shape (count, 3) for position, velocity, angvel, force, torque, displacement;
        (count, 4) for orientation (w, x, y, z); (count,) for radius and mass. With `out`
        given it must be a writeable C-contiguous float64 array of exactly that shape; it is
        filled in place (no copy) and returned. Otherwise a new array is returned.
        """
        ptr = self._require()
        code, width = self._field(field)
        first = int(first)
        if count is None:
            count = max(lib.adem_world_body_count(ptr) - first, 0)
        count = int(count)
        shape = (count,) if width == 1 else (count, width)
        if out is None:
            out = np.empty(shape, dtype=np.float64)
        else:
            check_out(out, shape)
        call(lib.adem_world_get_state, ptr, code, first, count, dptr(out), out.size)
        return out

    def set(self, field, values, first=0):
        """Sets position, velocity, angvel or orientation of bodies [first, first + n) from
        `values` of shape (n, 3) (orientation: (n, 4), normalised by C)."""
        ptr = self._require()
        code, width = self._field(field)
        if field not in WRITABLE:
            raise ValueError("state field %r is read only; set() accepts %s"
                             % (field, ", ".join(WRITABLE)))
        v = input_array(values, (None, width), "values for %r" % field)
        call(lib.adem_world_set_state, ptr, code, int(first), v.shape[0], dptr(v))

    def set_external_force(self, id, f, t=None):
        """Persistent external force `f` (N) and torque `t` (N m, default none) on body `id`."""
        call(lib.adem_world_set_external_force, self._require(), int(id),
             as_vec(f, 3, "force"), None if t is None else as_vec(t, 3, "torque"))

    def set_fixed(self, id, flag=True):
        """Fixes (True) or frees (False) body `id`."""
        call(lib.adem_world_set_fixed, self._require(), int(id), 1 if flag else 0)

    def stats(self):
        """Counters and energies (adem_world_stats) as a dict."""
        s = S.WorldStats()
        call(lib.adem_world_get_stats, self._require(), ctypes.byref(s))
        return s.as_dict()

    def timings(self, reset=False):
        """Wall-clock seconds spent in each part of the steps so far (adem_world_timings:
        integrate, neighbour, pair, wall, fixture, total, steps, and busy / busy_max: the
        mean and the largest thread's working time) as a dict; with reset=True the counters
        start again from zero afterwards."""
        t = S.WorldTimings()
        call(lib.adem_world_get_timings, self._require(), ctypes.byref(t))
        if reset:
            call(lib.adem_world_reset_timings, self._require())
        return t.as_dict()

    def state_copy(self, src, velocity_factor=1.0):
        """Copies the whole state of `src`, a World of the same make-up, into this one, the
        velocities times `velocity_factor` (experimental: adem_world_state_copy)."""
        if not isinstance(src, World):
            raise TypeError("World.state_copy: src must be a World, got %s" % type(src).__name__)
        call(lib.adem_world_state_copy, self._require(), src._require(), float(velocity_factor))

    def set_time(self, time):
        """Sets the world's clock, s (experimental: adem_world_time_set)."""
        call(lib.adem_world_time_set, self._require(), float(time))

    def state_hash(self):
        """FNV-1a hash of the exact bits of the state (equal hashes: bit-identical states)."""
        return int(lib.adem_world_state_hash(self._require()))

    def contacts(self, as_dict=False):
        """Active sphere-sphere contacts as a numpy structured array of CONTACT_DTYPE (fields
        body (2,), material (2,), point (3,), normal (3,), force (3,) on side 1, overlap);
        with ``as_dict=True`` a dict of those fields as arrays (views of the records)."""
        ptr = self._require()
        n = ctypes.c_size_t()
        call(lib.adem_world_get_contacts, ptr, None, 0, ctypes.byref(n))
        while True:
            arr = np.zeros(n.value, dtype=CONTACT_DTYPE)
            if n.value == 0:
                break
            lib.adem_clear_error()
            st = lib.adem_world_get_contacts(ptr, arr.ctypes.data, arr.shape[0],
                                             ctypes.byref(n))
            if st == ADEM_ERR_CAPACITY:
                continue
            check(st)
            arr = arr[:n.value]
            break
        if as_dict:
            return {name: arr[name] for name in CONTACT_DTYPE.names}
        return arr

    def contact_states(self):
        """The history of every listed sphere-sphere contact that has one, as a numpy
        structured array of CONTACT_STATE_DTYPE sorted by sphere pair (experimental:
        adem_world_contact_states_get). Burger's state columns: flags, overlap of the last
        step, F_n, u_kn, F_s (3), u_ks (3)."""
        ptr = self._require()
        n = ctypes.c_size_t()
        call(lib.adem_world_contact_states_get, None, 0, ctypes.byref(n), ptr)
        arr = np.zeros(n.value, dtype=CONTACT_STATE_DTYPE)
        if n.value:
            call(lib.adem_world_contact_states_get, arr.ctypes.data, arr.shape[0],
                 ctypes.byref(n), ptr)
        return arr

    def set_contact_states(self, states):
        """Writes histories (an array of CONTACT_STATE_DTYPE, e.g. from contact_states())
        into the contact list; returns how many found their pair (experimental:
        adem_world_contact_states_set)."""
        ptr = self._require()
        arr = np.ascontiguousarray(states, dtype=CONTACT_STATE_DTYPE)
        if arr.ndim != 1:
            raise ValueError("World.set_contact_states: states must be a 1-D array, got shape "
                             "%s" % (arr.shape,))
        matched = ctypes.c_size_t()
        call(lib.adem_world_contact_states_set, ctypes.byref(matched), ptr,
             arr.ctypes.data if arr.shape[0] else None, arr.shape[0])
        return matched.value

    def set_contact_model(self, mat_a, mat_b, model):
        """Assigns a copy of `model` (a ContactModel, or None to remove) to the material pair."""
        ptr = self._require()
        if model is None:
            mp = None
        else:
            mp = model._require()
        call(lib.adem_world_set_contact_model, ptr, int(mat_a), int(mat_b), mp)

    def bond_contacts(self, mat_a, mat_b, gap=0.0):
        """Marks the present sphere pairs of materials (mat_a, mat_b) within `gap` (m) as
        bonds (their model must be a BurgersModel); returns the number of new bonds."""
        out = ctypes.c_int64()
        call(lib.adem_world_bond_contacts, self._require(), int(mat_a), int(mat_b),
             float(gap), ctypes.byref(out))
        return out.value

    def bonds_add(self, sphere_ids):
        """Bonds the sphere pairs of `sphere_ids` ((n, 2) stable sphere ids, as spheres()
        numbers them) at their present distance, however far apart (their model must be a
        BurgersModel); returns the number of new bonds."""
        ids = np.ascontiguousarray(sphere_ids, dtype=np.int64).reshape(-1, 2)
        out = ctypes.c_int64()
        call(lib.adem_world_bonds_add, ctypes.byref(out), self._require(),
             ids.ctypes.data_as(ctypes.POINTER(ctypes.c_int64)), ids.shape[0])
        return out.value

    def contact_law(self, mat_a, mat_b):
        """'linear' or 'burgers': the law of the model assigned to the material pair."""
        law = ctypes.c_int()
        call(lib.adem_world_contact_law_get, ctypes.byref(law), self._require(), int(mat_a),
             int(mat_b))
        return {0: "linear", 1: "burgers"}[law.value]

    def bond_counts(self):
        """(intact, broken) numbers of bonds."""
        a, b = ctypes.c_int64(), ctypes.c_int64()
        call(lib.adem_world_bond_counts, self._require(), ctypes.byref(a), ctypes.byref(b))
        return a.value, b.value

    # ------------------------------------------------------------ used by fixtures, runs

    def _set_pending(self, exc):
        if self._pending is None:
            self._pending = exc
