"""Snapshots for viewing (io.h): HDF5 steps with an XDMF time series that ParaView opens.

    with asphaltdem.Snapshot("out/run.h5") as snap:      # out/run.h5 + out/run.xdmf
        snap.add_fixture(floor, "floor")
        for k in range(10):
            it.run_steps(1000)
            snap.write(world)                             # at the world's time

The layout of the file is written down in include/asphaltdem/io.h (h5py reads it directly:
``f["step_000000/spheres/position"]`` and so on). The writer keeps the fixtures it was given
and refuses to write once one of them (or its world) is closed.
"""

import ctypes
import os

from . import _structs as S
from ._lib import ClosedError, Handle, _bind, call, lib

_i, _i64, _d, _vp = ctypes.c_int, ctypes.c_int64, ctypes.c_double, ctypes.c_void_p
_ptr = ctypes.POINTER

_PROTOS = {
    "adem_snapshot_def_init": (None, [_ptr(S.SnapshotDef)]),
    "adem_snapshot_create": (_i, [_ptr(_vp), ctypes.c_char_p, _ptr(S.SnapshotDef)]),
    "adem_snapshot_fixture_add": (_i, [_vp, _vp, ctypes.c_char_p]),
    "adem_snapshot_write": (_i, [_vp, _vp, _d]),
    "adem_snapshot_step_count": (_i64, [_vp]),
    "adem_snapshot_close": (None, [_vp]),
}
snapshot_missing = _bind(_PROTOS)
has_snapshot = not snapshot_missing

#: schema version of the files written (ADEM_SNAPSHOT_SCHEMA_VERSION)
SCHEMA_VERSION = 1


class Snapshot(Handle):
    """A snapshot writer at `path` (.h5; the .xdmf goes beside it).

    contacts: write the sphere-sphere contacts; one_file_per_step: path_000000.h5, ... instead
    of one file; deflate: compression level 0-9.
    """

    _destroy = "adem_snapshot_close"

    def __init__(self, path, contacts=True, one_file_per_step=False, deflate=4):
        if not has_snapshot:
            raise ImportError("asphaltdem: the library lacks %s" % ", ".join(snapshot_missing))
        d = S.SnapshotDef()
        lib.adem_snapshot_def_init(ctypes.byref(d))
        d.contacts = int(bool(contacts))
        d.one_file_per_step = int(bool(one_file_per_step))
        d.deflate = int(deflate)
        out = _vp()
        call(lib.adem_snapshot_create, ctypes.byref(out), os.fsencode(path), ctypes.byref(d))
        self._ptr = out.value
        self._fixtures = []
        self.path = os.fspath(path)
        root, ext = os.path.splitext(self.path)
        self.xdmf_path = (root if ext == ".h5" else self.path) + ".xdmf"

    def add_fixture(self, fixture, name):
        """Adds the surface of a Plane, Box or Cylinder (a wheel's cylinder too) to every
        following write, under `name` (A-Z a-z 0-9 _ - .)."""
        call(lib.adem_snapshot_fixture_add, self._require(), fixture._require(), name.encode())
        self._fixtures.append((fixture, name))

    def write(self, world, time=None):
        """Writes one step of `world` at `time` (s; default: the world's time)."""
        ptr = self._require()
        for f, name in self._fixtures:
            if not f.alive:
                raise ClosedError("fixture %r of the snapshot" % name)
        if time is None:
            time = world.stats()["time"]
        call(lib.adem_snapshot_write, ptr, world._require(), float(time))

    @property
    def step_count(self):
        """Steps written so far."""
        return int(lib.adem_snapshot_step_count(self._require()))

    def __repr__(self):
        return "Snapshot(%r, %s)" % (self.path, "closed" if self.closed else
                                     "%d steps" % self.step_count)


def read_snapshots(path, fields=("spheres/position",)):
    """Reads a snapshot series (the .h5 of Snapshot or adem_snapshot_create) into numpy arrays
    with h5py (Debian: python3-h5py): returns ``(times, data)`` where ``times`` is a float64
    array of the steps' times (s) and ``data[field]`` a list with one array per step (the
    dataset ``step_NNNNNN/<field>``, e.g. "spheres/position", "bodies/orientation",
    "contacts/normal_force"; a step without that dataset gives None). Raises ImportError
    without h5py and ValueError for a file that is not a snapshot series."""
    import h5py
    import numpy as np

    with h5py.File(path, "r") as f:
        fmt = f.attrs.get("format")
        if isinstance(fmt, bytes):
            fmt = fmt.decode()
        if fmt != "asphaltdem-snapshot":
            raise ValueError("%s: not an asphaltdem snapshot file (format %r)" % (path, fmt))
        if int(f.attrs.get("schema_version", 0)) > SCHEMA_VERSION:
            raise ValueError("%s: schema version %s is newer than %d" %
                             (path, f.attrs.get("schema_version"), SCHEMA_VERSION))
        steps = sorted(k for k in f.keys() if k.startswith("step_"))
        times = np.array([float(f[k].attrs["time"]) for k in steps], dtype=np.float64)
        data = {field: [np.asarray(f[k][field]) if field in f[k] else None for k in steps]
                for field in fields}
    return times, data
