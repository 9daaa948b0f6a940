"""Fixtures: plane walls, boxes, cylinders (wheels) and user fixtures (fixture.h).

A fixture belongs to its world: the World keeps the Python object (and a user fixture's
callback) alive, and destroying the world destroys its fixtures; using a fixture after that
raises ClosedError. ``destroy()`` removes one fixture earlier.
"""

import ctypes

import numpy as np

from ._lib import FIXTURE_FN, ClosedError, Error, as_vec, call, check, lib
from . import _structs as S

ADEM_ERR_CAPACITY = -6
ADEM_ERR_STATE = -8

# One record of adem_wall_contact_info (checked against the ctypes mirror below).
WALL_CONTACT_DTYPE = np.dtype([("body", np.int64), ("wall", np.int32),
                               ("point", np.float64, (3,)), ("normal", np.float64, (3,)),
                               ("force", np.float64, (3,)), ("overlap", np.float64)], align=True)
for _name, _t in S.WallContactInfo._fields_:
    if WALL_CONTACT_DTYPE.fields[_name][1] != getattr(S.WallContactInfo, _name).offset:
        raise ImportError("asphaltdem: wall contact record layout mismatch at field %r" % _name)
if WALL_CONTACT_DTYPE.itemsize != ctypes.sizeof(S.WallContactInfo):
    raise ImportError("asphaltdem: wall contact record size mismatch")


class Fixture:
    """Base of all fixtures; not created directly."""

    n_walls = 0

    def __init__(self, world, ptr):
        self._world = world
        self._ptr = ptr
        world._fixtures.append(self)

    @staticmethod
    def _create(fn, world, *args):
        out = ctypes.c_void_p()
        call(fn, ctypes.byref(out), world._require(), *args)
        return out.value

    def _require(self):
        if self._ptr is None or self._world._ptr is None:
            raise ClosedError(type(self).__name__)
        return self._ptr

    @property
    def world(self):
        return self._world

    @property
    def alive(self):
        return self._ptr is not None and self._world._ptr is not None

    def destroy(self):
        """Removes the fixture from its world now (not allowed during a run)."""
        if not self.alive:
            self._ptr = None
            return
        if self._world._running:
            raise Error(ADEM_ERR_STATE, "%s.destroy() called during a run of its world"
                        % type(self).__name__)
        ptr, self._ptr = self._ptr, None
        self._world._fixtures.remove(self)
        lib.adem_fixture_destroy(ptr)

    def wall_force(self, i=0):
        """Force (N, shape (3,)) the spheres exerted on wall `i` in the last step."""
        out = (ctypes.c_double * 3)()
        call(lib.adem_fixture_wall_force, self._require(), int(i), out)
        return np.array(out)

    def contact_count(self, i=0):
        """Number of sphere contacts on wall `i` in the last step."""
        out = ctypes.c_int64()
        call(lib.adem_fixture_contact_count, self._require(), int(i), ctypes.byref(out))
        return out.value

    def position(self, i=0):
        """Current point (m, shape (3,)) of wall `i`."""
        out = (ctypes.c_double * 3)()
        call(lib.adem_fixture_position, self._require(), int(i), out)
        return np.array(out)

    def set_velocity(self, v):
        """Prescribed velocity (m/s) of the wall (all walls of a box)."""
        call(lib.adem_fixture_set_velocity, self._require(), as_vec(v, 3, "velocity"))

    def translate(self, dx):
        """Moves the wall(s) by `dx` (m) at once."""
        call(lib.adem_fixture_translate, self._require(), as_vec(dx, 3, "dx"))

    def set_angular_velocity(self, w):
        """Angular velocity (rad/s) of the wall(s) about their reference point; it only
        enters the contact velocities (a plane does not tilt, a cylinder spins in place)."""
        call(lib.adem_fixture_angular_velocity_set, self._require(), as_vec(w, 3, "w"))

    def wall_torque(self, i=0):
        """Torque (N m, shape (3,)) the spheres exerted on wall `i` about its reference point
        in the last step."""
        out = (ctypes.c_double * 3)()
        call(lib.adem_fixture_wall_torque_get, out, self._require(), int(i))
        return np.array(out)

    def contacts(self):
        """The active contacts of the fixture's walls in the last step, as a dict of numpy
        arrays: body (n,), wall (n,), point (n, 3), normal (n, 3) wall -> sphere, force
        (n, 3) on the sphere, overlap (n,)."""
        ptr = self._require()
        n = ctypes.c_size_t()
        call(lib.adem_fixture_contacts_get, None, 0, ctypes.byref(n), ptr)
        while True:
            arr = np.zeros(n.value, dtype=WALL_CONTACT_DTYPE)
            if n.value == 0:
                break
            lib.adem_clear_error()
            st = lib.adem_fixture_contacts_get(arr.ctypes.data, arr.shape[0], ctypes.byref(n),
                                               ptr)
            if st == ADEM_ERR_CAPACITY:
                continue
            check(st)
            arr = arr[:n.value]
            break
        return {name: np.ascontiguousarray(arr[name]) for name in WALL_CONTACT_DTYPE.names}

    def __repr__(self):
        return "<asphaltdem.%s%s>" % (type(self).__name__, "" if self.alive else " (closed)")


class Plane(Fixture):
    """A plane wall (adem_plane_def). Arguments left at None keep the C defaults:
    point (0, 0, 0) m, normal (0, 0, 1) (towards the spheres; normalised by C),
    velocity (0, 0, 0) m/s, material 0, half_extent (0, 0) m (0 = infinite)."""

    n_walls = 1

    def __init__(self, world, point=None, normal=None, velocity=None, material=None,
                 half_extent=None):
        d = S.PlaneDef()
        lib.adem_plane_def_init(ctypes.byref(d))
        if point is not None:
            d.point = as_vec(point, 3, "point")
        if normal is not None:
            d.normal = as_vec(normal, 3, "normal")
        if velocity is not None:
            d.velocity = as_vec(velocity, 3, "velocity")
        if material is not None:
            d.material = int(material)
        if half_extent is not None:
            d.half_extent = as_vec(half_extent, 2, "half_extent")
        super().__init__(world, self._create(lib.adem_fixture_plane_create, world,
                                             ctypes.byref(d)))
        self._def = d


class Cylinder(Fixture):
    """A finite solid cylinder wall, a wheel (adem_cylinder_def). Arguments left at None keep
    the C defaults: centre (0, 0, 0) m, axis (0, 1, 0) (normalised by C), radius 0.1 m,
    half_length 0.025 m, velocity (0, 0, 0) m/s, angular_velocity (0, 0, 0) rad/s about the
    centre (spins the surface only), material 0. ``position()`` is its centre."""

    n_walls = 1

    def __init__(self, world, centre=None, axis=None, radius=None, half_length=None,
                 velocity=None, angular_velocity=None, material=None):
        d = S.CylinderDef()
        lib.adem_cylinder_def_init(ctypes.byref(d))
        for name, val in (("centre", centre), ("axis", axis), ("velocity", velocity),
                          ("angular_velocity", angular_velocity)):
            if val is not None:
                setattr(d, name, as_vec(val, 3, name))
        if radius is not None:
            d.radius = float(radius)
        if half_length is not None:
            d.half_length = float(half_length)
        if material is not None:
            d.material = int(material)
        super().__init__(world, self._create(lib.adem_fixture_cylinder_create, world,
                                             ctypes.byref(d)))
        self._def = d


class Box(Fixture):
    """The six inward-facing walls of the box [lo, hi] (m), numbered XMIN..ZMAX = 0..5."""

    n_walls = 6
    XMIN, XMAX, YMIN, YMAX, ZMIN, ZMAX = range(6)

    def __init__(self, world, lo, hi, material=0):
        super().__init__(world, self._create(lib.adem_fixture_box_create, world,
                                             as_vec(lo, 3, "lo"), as_vec(hi, 3, "hi"),
                                             int(material)))


class UserFixture(Fixture):
    """A fixture whose Python callable ``fn(world, time, dt)`` runs every step, after the
    contact forces and before the integration (it may read state, set external forces and
    move walls). A true return value stops the run (run_* then return False).

    An exception raised by ``fn`` does not cross into C: it is stored, the run stops with
    ADEM_ERR_CALLBACK, and Integrator.run_* re-raises the original exception.
    """

    def __init__(self, world, fn):
        if not callable(fn):
            raise TypeError("fn must be callable as fn(world, time, dt), got %r" % (fn,))
        self.fn = fn

        def trampoline(_fixture, _world, time, dt, _user):
            try:
                if fn(world, time, dt):
                    world._stop_requested = True
                    return 1
                return 0
            except BaseException as e:  # noqa: B902 -- nothing may unwind through C
                world._set_pending(e)
                return 1

        # The CFUNCTYPE object must outlive the C fixture: it is kept here, and the world
        # keeps this fixture.
        self._cfn = FIXTURE_FN(trampoline)
        super().__init__(world, self._create(lib.adem_fixture_user_create, world, self._cfn,
                                             None))
