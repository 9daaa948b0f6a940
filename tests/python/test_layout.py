"""The ctypes mirrors of the C structs match the headers byte for byte.

Two checks: (1) every *_def_init writes exactly sizeof(struct) bytes (it memsets the struct
first), so a ctypes struct shorter than the C one would show as a clobbered guard zone; the
defaults it writes land in the fields of the same name. (2) With a C compiler at hand, the
offsets and sizes of every field are compared with the compiler's offsetof/sizeof.
"""
import ctypes
import os
import shutil
import subprocess

import pytest

import asphaltdem
from asphaltdem import _lib, _structs as S, specimen as SP

from conftest import INCLUDE_DIR

DEF_INITS = [
    (S.WorldDef, "adem_world_def_init"),
    (S.MaterialDef, "adem_material_def_init"),
    (S.ClumpDef, "adem_clump_def_init"),
    (S.LinearDef, "adem_linear_def_init"),
    (S.BurgersDef, "adem_burgers_def_init"),
    (S.PlaneDef, "adem_plane_def_init"),
    (S.CylinderDef, "adem_cylinder_def_init"),
    (S.IntegratorDef, "adem_integrator_def_init"),
]
if asphaltdem.has_material:
    DEF_INITS += [
        (S.CyclicLoadDef, "adem_cyclic_load_def_init"),
        (S.BurgersSolverDef, "adem_burgers_solver_def_init"),
        (S.BurgersFitDef, "adem_burgers_fit_def_init"),
        (S.CreepCsvDef, "adem_creep_csv_def_init"),
    ]

ADEM_DEF_VERSION = 0x41440001

# Definition structs with a version tag of their own (wheel_tracking.h).
TAGGED_DEF_INITS = [
    (S.WheelDef, "adem_wheel_def_init", 0x57480001),
    (S.WheelTrackingDef, "adem_wheel_tracking_def_init", 0x57540003),
    (S.SnapshotDef, "adem_snapshot_def_init", 0x534E0001),
    (SP.SliceDef, "adem_slice_def_init", 0x534C0001),
]


@pytest.mark.parametrize("cls,fn", DEF_INITS, ids=[f for _, f in DEF_INITS])
def test_def_init_writes_exactly_the_struct(cls, fn):
    guard = 64
    size = ctypes.sizeof(cls)
    buf = (ctypes.c_ubyte * (size + guard))(*([0xAB] * (size + guard)))
    getattr(_lib.lib, fn)(ctypes.cast(buf, ctypes.POINTER(cls)))
    assert bytes(buf[size:]) == b"\xab" * guard, "C wrote past the ctypes struct"
    d = cls.from_buffer(buf)
    assert d.version == ADEM_DEF_VERSION


@pytest.mark.parametrize("cls,fn,tag", TAGGED_DEF_INITS, ids=[f for _, f, _ in TAGGED_DEF_INITS])
def test_tagged_def_init_writes_exactly_the_struct(cls, fn, tag):
    if not hasattr(_lib.lib, fn):
        pytest.skip("the library does not export %s" % fn)
    guard = 64
    size = ctypes.sizeof(cls)
    buf = (ctypes.c_ubyte * (size + guard))(*([0xAB] * (size + guard)))
    getattr(_lib.lib, fn)(ctypes.cast(buf, ctypes.POINTER(cls)))
    assert bytes(buf[size:]) == b"\xab" * guard, "C wrote past the ctypes struct"
    assert cls.from_buffer(buf).version == tag


def test_defaults_land_in_named_fields():
    w = asphaltdem.World()
    assert w.definition == {"gravity": (0.0, 0.0, -9.81), "lo": (0.0, 0.0, 0.0),
                            "hi": (1.0, 1.0, 1.0), "periodic": (0, 0, 0), "threads": 0,
                            "skin": 0.0}
    w.close()
    m = asphaltdem.LinearModel()
    assert m.definition == {"stiffness_mode": "contact", "kn": 1e5, "ks": 1e5 * 2.0 / 7.0,
                            "emod": 55.5e9, "kratio": 2.5, "friction": 0.5,
                            "damping_mode": "ratio", "damping": 0.0, "clip_attraction": False}
    b = asphaltdem.BurgersModel()
    assert b.law == "burgers"
    assert b.definition == {"K_mn": 1e5, "C_mn": 1e7, "K_kn": 2.4e4, "C_kn": 3.6e5,
                            "K_ms": 1e5 / 2.7, "C_ms": 1e7 / 2.7, "K_ks": 2.4e4 / 2.7,
                            "C_ks": 3.6e5 / 2.7, "friction": 0.5, "tension_mode": "bonded",
                            "tensile_strength": 0.0, "shear_strength": 0.0,
                            "kelvin_update": "trapezoidal"}
    w = asphaltdem.World()
    it = asphaltdem.Integrator(w)
    assert it.definition == {"dt": 0.0, "safety": 0.2, "auto_dt_interval": 0,
                             "local_damping": 0.0, "density_scaling": False, "max_speed": 1e3,
                             "plane_axis": -1, "min_body_mass": 0.0}
    p = S.PlaneDef()
    _lib.lib.adem_plane_def_init(ctypes.byref(p))
    assert tuple(p.normal) == (0.0, 0.0, 1.0) and p.material == 0
    c = S.ClumpDef()
    _lib.lib.adem_clump_def_init(ctypes.byref(c))
    assert c.resolution == 128 and c.n_pebbles == 0


def _field_rows(cls):
    """(C expression, ctypes offset, ctypes size) for each field, nested structs flattened."""
    rows = []
    for name, _t in cls._fields_:
        desc = getattr(cls, name)
        rows.append((name, desc.offset, desc.size))
    return rows


def _compiler():
    for cc in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cc and shutil.which(cc):
            return cc
    return None


@pytest.mark.skipif(_compiler() is None, reason="no C compiler to read the C layout")
@pytest.mark.skipif(not os.path.isdir(INCLUDE_DIR), reason="headers not found")
def test_offsets_match_the_c_compiler(tmp_path):
    headers = ["world.h", "contact.h", "fixture.h", "integrator.h", "io.h"]
    structs = list(S.C_NAMES)
    if asphaltdem.has_material:
        # wheel_tracking.h embeds material.h's structs (and includes specimen.h)
        headers += ["material.h", "wheel_tracking.h"]
    else:
        structs = [c for c in structs if c not in
                   (S.BurgersParams, S.CyclicLoadDef, S.BurgersSolverDef, S.BurgersFitDef,
                    S.BurgersFitResult, S.CreepCsvDef, S.CreepData, S.BurgersMicro)
                   + S.WHEEL_TRACKING_STRUCTS]
    # version.h is generated in the build tree; a stand-in is enough for the layout.
    (tmp_path / "asphaltdem").mkdir()
    n = asphaltdem.library_version_number
    (tmp_path / "asphaltdem" / "version.h").write_text(
        "#define ADEM_VERSION_MAJOR %d\n#define ADEM_VERSION_MINOR %d\n"
        "#define ADEM_VERSION_PATCH %d\n#define ADEM_VERSION_STRING \"x\"\n"
        % (n // 10000, n // 100 % 100, n % 100))
    lines = ["#include <stdio.h>", "#include <stddef.h>"]
    lines += ["#include <asphaltdem/%s>" % h for h in headers]
    lines += ["int main(void) {"]
    expected = []
    for cls in structs:
        cname = S.C_NAMES[cls]
        lines.append('printf("%%s sizeof %%zu\\n", "%s", sizeof(%s));' % (cname, cname))
        expected.append("%s sizeof %d" % (cname, ctypes.sizeof(cls)))
        for name, off, size in _field_rows(cls):
            lines.append('printf("%%s.%%s %%zu %%zu\\n", "%s", "%s", offsetof(%s, %s), '
                         'sizeof(((%s *)0)->%s));' % (cname, name, cname, name, cname, name))
            expected.append("%s.%s %d %d" % (cname, name, off, size))
    lines += ["return 0; }"]
    src = tmp_path / "layout.c"
    src.write_text("\n".join(lines) + "\n")
    exe = tmp_path / "layout"
    subprocess.run([_compiler(), "-std=c11", "-I", str(tmp_path), "-I", INCLUDE_DIR,
                    str(src), "-o", str(exe)], check=True, capture_output=True)
    got = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    assert got.split("\n")[:-1] == expected
