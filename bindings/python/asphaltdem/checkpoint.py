"""Checkpoint/restart of a plain world (io.h, experimental): a run that stops and goes on later,
bit for bit.

    asphaltdem.checkpoint_write("run.ckpt.h5", world, it, extra={"servo": [integral]})
    ...
    # later, maybe in another process: build the world again the same way (materials and
    # contact models, bodies added in the same order, fixtures created in the same order,
    # user fixtures with their callbacks, an integrator of the same definition), then
    asphaltdem.checkpoint_restore(world, it, "run.ckpt.h5")
    servo = asphaltdem.checkpoint_extra("run.ckpt.h5", "servo")
    it.run_steps(1000)   # the same states as the run that was never stopped

The file is written crash-safe (a writer killed at any point leaves the previous checkpoint
whole). What the caller's own protocol keeps (a servo's integral, a counter) travels as named
extra arrays of float64. The wheel tracking test has its own WheelTracking.checkpoint_write.
"""

import ctypes
import os

import numpy as np

from . import _structs as S
from ._lib import _bind, call, lib

_i, _vp, _sz = ctypes.c_int, ctypes.c_void_p, ctypes.c_size_t
_ptr = ctypes.POINTER

_PROTOS = {
    "adem_io_checkpoint_write": (_i, [ctypes.c_char_p, _vp, _vp, _ptr(S.IoExtra), _sz]),
    "adem_io_checkpoint_restore": (_i, [_vp, _vp, ctypes.c_char_p]),
    "adem_io_checkpoint_extra_get": (_i, [_ptr(ctypes.c_double), _sz, _ptr(_sz),
                                          ctypes.c_char_p, ctypes.c_char_p]),
}
checkpoint_missing = _bind(_PROTOS)
has_checkpoint = not checkpoint_missing

#: schema version of the checkpoints written (ADEM_CHECKPOINT_SCHEMA_VERSION)
SCHEMA_VERSION = 1


def _require():
    if not has_checkpoint:
        raise ImportError("asphaltdem: the library lacks %s" % ", ".join(checkpoint_missing))


def checkpoint_write(path, world, integrator, extra=None):
    """Writes a checkpoint of `world` and its `integrator` to `path`, between steps
    (adem_io_checkpoint_write). `extra`: a dict of name -> 1-D array of float64 (names of 1
    to 63 characters without '/') stored with it."""
    _require()
    extra = dict(extra or {})
    keep = []
    arr = (S.IoExtra * max(len(extra), 1))()
    for k, (name, values) in enumerate(extra.items()):
        a = np.ascontiguousarray(np.atleast_1d(np.asarray(values, dtype=np.float64)))
        if a.ndim != 1:
            raise ValueError("extra %r must be one-dimensional, got shape %s" % (name, a.shape))
        b = os.fsencode(name)
        keep += [a, b]
        arr[k].name = b
        arr[k].data = a.ctypes.data_as(_ptr(ctypes.c_double)) if a.size else None
        arr[k].n = a.size
    call(lib.adem_io_checkpoint_write, os.fsencode(path), world._require(),
         integrator._require(), arr if extra else None, len(extra))
    del keep


def checkpoint_restore(world, integrator, path):
    """Restores the checkpoint at `path` into `world` and `integrator`, built again with the
    same make-up (adem_io_checkpoint_restore; all or nothing: on an error the world is left
    as it was). The runs that follow are those of the run that wrote it, bit for bit."""
    _require()
    call(lib.adem_io_checkpoint_restore, world._require(), integrator._require(),
         os.fsencode(path))


def checkpoint_extra(path, name):
    """The extra array `name` of the checkpoint at `path`, as float64 (ADEM_ERR_RANGE: the
    checkpoint has no such array)."""
    _require()
    n = _sz()
    p, b = os.fsencode(path), os.fsencode(name)
    call(lib.adem_io_checkpoint_extra_get, None, 0, ctypes.byref(n), p, b)
    out = np.empty(n.value)
    if n.value:
        call(lib.adem_io_checkpoint_extra_get, out.ctypes.data_as(_ptr(ctypes.c_double)),
             out.size, ctypes.byref(n), p, b)
    return out


__all__ = ["SCHEMA_VERSION", "checkpoint_extra", "checkpoint_missing", "checkpoint_restore",
           "checkpoint_write", "has_checkpoint"]
