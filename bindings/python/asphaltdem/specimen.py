"""Virtual asphalt-mixture specimens (specimen.h): gradation, irregular aggregates as pebble
clumps, mastic balls, air voids, bonds; HDF5 files, sections, compaction, adding to a World.

The structs of specimen.h are mirrored here field for field (with their leading
``uint32 version`` where the C struct has one); definition structs are filled by the C
``*_def_init`` so that the defaults live in the library. Results are new numpy arrays that C
fills directly (no copies).
"""

import ctypes
import os

import numpy as np

from . import _structs as S
from ._lib import Handle, as_vec, call, dptr, lib

_u32, _u64, _i32, _i64, _i, _d, _sz, _vp = (ctypes.c_uint32, ctypes.c_uint64, ctypes.c_int32,
                                            ctypes.c_int64, ctypes.c_int, ctypes.c_double,
                                            ctypes.c_size_t, ctypes.c_void_p)
_ptr = ctypes.POINTER
_c_double_p, _c_int64_p, _c_int32_p = _ptr(_d), _ptr(_i64), _ptr(_i32)
_c_size_t_p, _c_void_pp = _ptr(_sz), _ptr(_vp)

#: ADEM_SPECIMEN_MAX_SIEVES
MAX_SIEVES = 16
#: ADEM_SPECIMEN_SCHEMA_VERSION
SCHEMA_VERSION = 1

MOULDS = {"slab": 0, "cylinder": 1, "beam": 2, "box": 3}
SIZE_DISTRIBUTIONS = {"uniform": 0, "log_uniform": 1, "mass_log_uniform": 2}
LATTICES = {"fcc": 0, "hcp": 1}
PEBBLE_FITS = {"inscribed": 0, "volume_matched": 1}
PACKINGS = {"strict": 0, "accept_lower": 1, "loose": 2}
BOND_TYPES = {0: "mastic_mastic", 1: "mastic_aggregate"}

# ---------------------------------------------------------------- structs of specimen.h


class SpecimenDef(S._Struct):
    _fields_ = [("version", _u32),
                ("n_sieves", _i), ("sieve_size", _d * MAX_SIEVES),
                ("passing_pct", _d * MAX_SIEVES), ("coarse_limit", _d),
                ("size_distribution", _i),
                ("asphalt_content_pct", _d), ("aggregate_density", _d), ("binder_density", _d),
                ("mastic_density", _d), ("air_voids_pct", _d), ("coarse_fraction", _d),
                ("mould", _i), ("mould_size", _d * 3),
                ("shape_points", _i), ("elongation_mean", _d), ("elongation_sd", _d),
                ("elongation_min", _d), ("flatness_mean", _d), ("flatness_sd", _d),
                ("flatness_min", _d),
                ("pebble_grid", _i), ("pebble_max", _i), ("pebble_min_ratio", _d),
                ("pebble_volume_tol", _d), ("pebble_fit", _i),
                ("packing", _i), ("placement_attempts", _i), ("aggregate_gap", _d),
                ("loose_height_factor", _d),
                ("fill_mastic", _i), ("mastic_radius", _d), ("lattice", _i),
                ("mastic_overlap_ratio", _d), ("mastic_relocate", _i), ("bond_gap_ratio", _d),
                ("seed", _u64), ("threads", _i), ("clump_resolution", _i),
                ("mastic_fill_spacing", _d)]


class SpecimenStats(S._Struct):
    _fields_ = [("n_sieves", _i), ("sieve_size", _d * MAX_SIEVES),
                ("passing_target_pct", _d * MAX_SIEVES), ("passing_pct", _d * MAX_SIEVES),
                ("coarse_passing_target_pct", _d * MAX_SIEVES),
                ("coarse_passing_pct", _d * MAX_SIEVES),
                ("mould_volume", _d), ("aggregate_fraction_target", _d),
                ("aggregate_fraction", _d), ("pebble_fraction", _d),
                ("mastic_fraction_target", _d), ("mastic_fraction", _d),
                ("air_voids_target_pct", _d), ("air_voids_pct", _d),
                ("mastic_solid_fraction", _d), ("mastic_fill_ratio", _d),
                ("mastic_density", _d), ("mastic_ball_density", _d),
                ("aggregate_clump_density", _d),
                ("aggregates", _i64), ("aggregates_unplaced", _i64), ("pebbles", _i64),
                ("mastic_balls", _i64), ("mastic_sites", _i64), ("mastic_deleted", _i64),
                ("bonds", _i64), ("bonds_mastic_mastic", _i64),
                ("bonds_mastic_aggregate", _i64),
                ("pebbles_per_aggregate_mean", _d), ("pebbles_per_aggregate_min", _i32),
                ("pebbles_per_aggregate_max", _i32),
                ("volume_error_mean", _d), ("volume_error_max", _d),
                ("shape_error_mean", _d), ("shape_error_max", _d),
                ("elongation_mean", _d), ("flatness_mean", _d), ("angularity_mean", _d),
                ("max_aggregate_overlap", _d), ("max_mould_excess", _d),
                ("compaction_steps", _i64),
                ("air_voids_true_pct", _d), ("air_voids_true_se_pct", _d),
                ("air_voids_unreached_pct", _d), ("mastic_true_fraction", _d),
                ("volume_samples", _i64), ("max_polyhedron_penetration", _d),
                ("coarse_passing_se_pct", _d * MAX_SIEVES)]


class AggregateInfo(S._Struct):
    _fields_ = [("sieve_size", _d), ("volume", _d), ("volume_error", _d),
                ("shape_error", _d), ("centroid", _d * 3), ("extent", _d * 3),
                ("angularity", _d), ("first_pebble", _i64), ("n_pebbles", _i32),
                ("n_vertices", _i32), ("n_faces", _i32)]


class SectionInfo(S._Struct):
    _fields_ = [("is_section", _i), ("cut_axis", _i), ("point", _d * 3), ("normal", _d * 3),
                ("thickness", _d), ("max_protrusion", _d)]


class PlaneSectionDef(S._Struct):
    _fields_ = [("version", _u32), ("normal_axis", _i), ("position", _d), ("thickness", _d),
                ("mastic_radius", _d), ("air_voids_pct", _d), ("bond_gap_ratio", _d),
                ("pebble_max", _i), ("min_chip_area", _d), ("seed", _u64), ("threads", _i)]


class PlaneSectionStats(S._Struct):
    _fields_ = [("section_area", _d), ("thickness", _d), ("position", _d),
                ("normal_axis", _i32), ("rows", _i32), ("row_spacing_ratio", _d),
                ("aggregate_area_fraction", _d), ("aggregate_area_fraction_before", _d),
                ("chips_removed", _i64), ("chip_area_fraction", _d), ("disk_area_error", _d),
                ("disk_area_error_max", _d), ("disk_shape_error", _d), ("disk_fraction", _d),
                ("mastic_area_fraction", _d), ("air_voids_target_pct", _d),
                ("air_voids_pct", _d), ("air_voids_raster_error_pct", _d),
                ("raster_pixel", _d), ("aggregates", _i64), ("disks", _i64),
                ("disks_per_aggregate_max", _i32), ("mastic_balls", _i64),
                ("lattice_sites", _i64), ("relocated", _i64), ("gap_filled", _i64),
                ("relaxed", _i64),
                ("deleted", _i64), ("stray_deleted", _i64), ("attach_added", _i64),
                ("attach_moved", _i64), ("aggregates_dropped", _i64),
                ("air_voids_unfillable_pct", _d), ("bonds", _i64),
                ("bonds_mastic_mastic", _i64), ("bonds_mastic_aggregate", _i64),
                ("cluster_mastic_fraction", _d), ("cluster_aggregates", _i64),
                ("isolated_balls", _i64), ("top_gap", _d), ("bottom_gap", _d),
                ("max_mould_excess", _d), ("mastic_density", _d), ("mastic_ball_density", _d),
                ("aggregate_clump_density", _d), ("clump_factor_min", _d),
                ("clump_factor_max", _d), ("lightest_aggregate_mass", _d),
                ("lightest_aggregate_area", _d), ("mastic_ball_mass", _d),
                ("air_voids_true_pct", _d), ("air_voids_true_raster_error_pct", _d),
                ("air_voids_unreached_pct", _d), ("mastic_true_area_fraction", _d),
                ("n_sieves", _i32), ("sieve_size", _d * MAX_SIEVES),
                ("passing_target_pct", _d * MAX_SIEVES), ("passing_pct", _d * MAX_SIEVES),
                ("coarse_passing_target_pct", _d * MAX_SIEVES),
                ("coarse_passing_pct", _d * MAX_SIEVES),
                ("coarse_passing_se_pct", _d * MAX_SIEVES)]


class SliceDef(S._Struct):
    _fields_ = [("version", _u32), ("normal_axis", _i), ("position", _d), ("thickness", _d),
                ("min_chip_volume", _d)]


class SliceStats(S._Struct):
    _fields_ = [("aggregates_whole", _i64), ("aggregates_cut", _i64), ("chips_dropped", _i64),
                ("aggregate_fraction_cut", _d), ("aggregate_fraction", _d),
                ("chip_fraction", _d), ("max_trim", _d), ("max_separation", _d),
                ("position", _d), ("thickness", _d), ("normal_axis", _i)]


class SpecimenConnectivity(S._Struct):
    _fields_ = [("mastic_balls", _i64), ("aggregates", _i64), ("clusters", _i64),
                ("isolated_balls", _i64), ("largest_cluster", _i64),
                ("largest_cluster_fraction", _d), ("aggregates_joined", _i64),
                ("aggregates_unbonded", _i64), ("joint_cluster_fraction", _d),
                ("joint_cluster_aggregates", _i64)]


class CompactDef(S._Struct):
    _fields_ = [("version", _u32), ("gravity", _d), ("kn", _d), ("ks_ratio", _d),
                ("friction", _d), ("wall_friction", _d), ("local_damping", _d),
                ("platen_speed", _d), ("max_steps", _i64), ("settle_steps", _i64),
                ("settle_speed", _d), ("density_scaling", _i), ("dt", _d), ("threads", _i)]


#: ctypes mirror -> C struct name (for layout checks against the compiler).
C_NAMES = {SpecimenDef: "adem_specimen_def", SpecimenStats: "adem_specimen_stats",
           AggregateInfo: "adem_aggregate_info", SectionInfo: "adem_section_info",
           CompactDef: "adem_compact_def", PlaneSectionDef: "adem_plane_section_def",
           PlaneSectionStats: "adem_plane_section_stats", SliceDef: "adem_slice_def",
           SliceStats: "adem_slice_stats",
           SpecimenConnectivity: "adem_specimen_connectivity"}

# ---------------------------------------------------------------- prototypes

_PROTOS = {
    "adem_specimen_def_init": (None, [_ptr(SpecimenDef)]),
    "adem_specimen_generate": (_i, [_c_void_pp, _ptr(SpecimenDef)]),
    "adem_specimen_destroy": (None, [_vp]),
    "adem_specimen_get_def": (_i, [_vp, _ptr(SpecimenDef)]),
    "adem_specimen_is_loose": (_i, [_vp]),
    "adem_specimen_bounds": (_i, [_vp, _c_double_p, _c_double_p]),
    "adem_specimen_stats_get": (_i, [_vp, _ptr(SpecimenStats)]),
    "adem_specimen_aggregate_count": (_i64, [_vp]),
    "adem_specimen_pebble_count": (_i64, [_vp]),
    "adem_specimen_mastic_count": (_i64, [_vp]),
    "adem_specimen_bond_count": (_i64, [_vp]),
    "adem_specimen_mastic_radius": (_d, [_vp]),
    "adem_specimen_get_aggregate": (_i, [_vp, _i64, _ptr(AggregateInfo)]),
    "adem_specimen_get_aggregate_shape": (_i, [_vp, _i64, _c_double_p, _sz, _c_int32_p, _sz]),
    "adem_specimen_get_pebbles": (_i, [_vp, _c_double_p, _c_double_p, _c_int64_p, _sz,
                                       _c_size_t_p]),
    "adem_specimen_get_pebble_offsets": (_i, [_vp, _c_int64_p, _sz]),
    "adem_specimen_get_mastic": (_i, [_vp, _c_double_p, _sz, _c_size_t_p]),
    "adem_specimen_get_bonds": (_i, [_vp, _c_int64_p, _c_int32_p, _c_int32_p, _sz,
                                     _c_size_t_p]),
    "adem_specimen_add_to_world": (_i, [_vp, _vp, _i32, _i32, _c_int64_p]),
    "adem_specimen_connectivity_get": (_i, [_ptr(SpecimenConnectivity), _vp]),
    "adem_specimen_get_world_ids": (_i, [_vp, _i64, _i64, _c_int64_p, _sz]),
    "adem_compact_def_init": (None, [_ptr(CompactDef)]),
    "adem_specimen_compact": (_i, [_vp, _ptr(CompactDef)]),
    "adem_specimen_section": (_i, [_c_void_pp, _vp, _c_double_p, _c_double_p, _d]),
    "adem_specimen_section_info": (_i, [_vp, _ptr(SectionInfo)]),
    "adem_plane_section_def_init": (None, [_ptr(PlaneSectionDef)]),
    "adem_specimen_plane_section_create": (_i, [_c_void_pp, _vp, _ptr(PlaneSectionDef)]),
    "adem_specimen_plane_section_stats_get": (_i, [_ptr(PlaneSectionStats), _vp]),
    "adem_specimen_get_section_polygon": (_i, [_vp, _i64, _c_double_p, _sz, _c_int32_p]),
    "adem_slice_def_init": (None, [_ptr(SliceDef)]),
    "adem_specimen_slice_create": (_i, [_c_void_pp, _vp, _ptr(SliceDef)]),
    "adem_specimen_slice_stats_get": (_i, [_ptr(SliceStats), _vp]),
    "adem_specimen_save": (_i, [_vp, ctypes.c_char_p]),
    "adem_specimen_load": (_i, [_c_void_pp, ctypes.c_char_p]),
    "adem_specimen_aperture_compute": (_i, [_c_double_p, _c_double_p, _c_double_p, _sz]),
}

_missing = []
for _name, (_res, _args) in _PROTOS.items():
    try:
        _f = getattr(lib, _name)
    except AttributeError:
        _missing.append(_name)
        continue
    _f.restype = _res
    _f.argtypes = _args
if _missing:
    raise ImportError("asphaltdem.specimen: the library lacks the symbols %s"
                      % ", ".join(_missing))

_ENUMS = {"mould": MOULDS, "size_distribution": SIZE_DISTRIBUTIONS, "lattice": LATTICES,
          "pebble_fit": PEBBLE_FITS, "packing": PACKINGS}


def _i64p(a):
    return a.ctypes.data_as(_c_int64_p)


def _i32p(a):
    return a.ctypes.data_as(_c_int32_p)


def _set_fields(d, kwargs, enums=None):
    """Sets the fields of a def struct from keyword arguments (TypeError for unknown ones)."""
    enums = enums or {}
    types = dict(d._fields_)
    for name, v in kwargs.items():
        if name == "version" or name not in types:
            raise TypeError("%s has no field %r" % (type(d).__name__, name))
        if v is None:
            continue
        t = types[name]
        if issubclass(t, ctypes.Array):
            vals = [float(x) for x in v]
            if len(vals) > t._length_:
                raise ValueError("%s takes at most %d values, got %d"
                                 % (name, t._length_, len(vals)))
            arr = getattr(d, name)
            for k, x in enumerate(vals):
                arr[k] = x
            if name in ("sieve_size", "passing_pct") and "n_sieves" not in kwargs:
                d.n_sieves = len(vals)
        elif name in enums:
            table = enums[name]
            if isinstance(v, str):
                try:
                    v = table[v.lower()]
                except KeyError:
                    raise ValueError("%s must be one of %s, got %r"
                                     % (name, ", ".join(map(repr, table)), v)) from None
            setattr(d, name, int(v))
        elif t is _d:
            setattr(d, name, float(v))
        else:
            setattr(d, name, int(v))
    return d


def aperture(points):
    """Sieve size of a convex body (adem_specimen_aperture_compute, experimental): the side of
    the smallest square aperture the convex hull of `points` ((n, 3), m) passes through, and
    the unit direction of passage. Returns (size, passage)."""
    p = np.ascontiguousarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError("points must have shape (n, 3), got %s" % (p.shape,))
    out = ctypes.c_double()
    n = np.zeros(3)
    call(lib.adem_specimen_aperture_compute, ctypes.byref(out),
         n.ctypes.data_as(_c_double_p), p.ctypes.data_as(_c_double_p), p.shape[0])
    return out.value, n


def default_def(**fields):
    """The C defaults (adem_specimen_def_init, the AC13 slab), overridden by `fields`."""
    d = SpecimenDef()
    lib.adem_specimen_def_init(ctypes.byref(d))
    return _set_fields(d, fields, _ENUMS)


def default_plane_section_def(**fields):
    """The C defaults of adem_plane_section_def_init, overridden by `fields`."""
    d = PlaneSectionDef()
    lib.adem_plane_section_def_init(ctypes.byref(d))
    return _set_fields(d, fields)


def default_slice_def(**fields):
    """The C defaults of adem_slice_def_init, overridden by `fields`."""
    d = SliceDef()
    lib.adem_slice_def_init(ctypes.byref(d))
    return _set_fields(d, fields)


def default_compact_def(**fields):
    """The C defaults of adem_compact_def_init, overridden by `fields`."""
    d = CompactDef()
    lib.adem_compact_def_init(ctypes.byref(d))
    return _set_fields(d, fields)


class Specimen(Handle):
    """A virtual specimen (adem_specimen): pure geometry, independent of any world.

    Make one with Specimen.generate(**def_fields) (the fields of adem_specimen_def; those
    not given keep the C defaults; enums accept ints or names such as mould='box'), or
    Specimen.load(path). close() (or a ``with`` block, or garbage collection) destroys it.
    """

    _destroy = "adem_specimen_destroy"

    _ptr = None

    def __init__(self):
        raise TypeError("use Specimen.generate(), Specimen.load(), Specimen.section() or "
                        "Specimen.plane_section()")

    @classmethod
    def _wrap(cls, fn, *args):
        self = cls.__new__(cls)
        self._ptr = None
        out = ctypes.c_void_p()
        call(fn, ctypes.byref(out), *args)
        self._ptr = out.value
        return self

    @classmethod
    def generate(cls, **def_fields):
        """Generates a specimen (adem_specimen_generate). Passing sieve_size/passing_pct
        without n_sieves sets n_sieves to their length."""
        d = default_def(**def_fields)
        return cls._wrap(lib.adem_specimen_generate, ctypes.byref(d))

    @classmethod
    def load(cls, path):
        """Loads a specimen saved by save() (adem_specimen_load: every value is checked, a
        damaged or hostile file raises asphaltdem.Error)."""
        return cls._wrap(lib.adem_specimen_load, os.fsencode(path))

    # ------------------------------------------------------------ life cycle

    def __repr__(self):
        if self._ptr is None:
            return "<Specimen closed>"
        return "<Specimen %s>" % ", ".join("%s=%d" % kv for kv in self.counts.items())

    # ------------------------------------------------------------ files

    def save(self, path):
        """Saves to an HDF5 file and an XDMF file beside it for ParaView (path with .h5
        replaced by .xdmf), each crash-safe (adem_specimen_save; schema in specimen.h)."""
        call(lib.adem_specimen_save, self._require(), os.fsencode(path))

    # ------------------------------------------------------------ description

    def definition(self):
        """The def the specimen was generated from (mould_size resolved), as a dict without
        version."""
        d = SpecimenDef()
        call(lib.adem_specimen_get_def, self._require(), ctypes.byref(d))
        out = d.as_dict()
        del out["version"]
        return out

    @property
    def is_loose(self):
        return bool(lib.adem_specimen_is_loose(self._require()))

    def bounds(self):
        """(lo, hi): the mould's bounding box, m, as two (3,) arrays."""
        lo, hi = np.empty(3), np.empty(3)
        call(lib.adem_specimen_bounds, self._require(), dptr(lo), dptr(hi))
        return lo, hi

    def stats(self):
        """adem_specimen_stats as a dict (sieve arrays cut to n_sieves as numpy arrays)."""
        st = SpecimenStats()
        call(lib.adem_specimen_stats_get, self._require(), ctypes.byref(st))
        out = st.as_dict()
        n = st.n_sieves
        for name, t in st._fields_:
            if issubclass(t, ctypes.Array):
                out[name] = np.array(out[name][:n])
        return out

    @property
    def counts(self):
        """dict of aggregates, pebbles, mastic, bonds."""
        p = self._require()
        return {"aggregates": lib.adem_specimen_aggregate_count(p),
                "pebbles": lib.adem_specimen_pebble_count(p),
                "mastic": lib.adem_specimen_mastic_count(p),
                "bonds": lib.adem_specimen_bond_count(p)}

    @property
    def mastic_radius(self):
        return lib.adem_specimen_mastic_radius(self._require())

    def aggregate(self, index):
        """adem_aggregate_info of aggregate `index` as a dict."""
        info = AggregateInfo()
        call(lib.adem_specimen_get_aggregate, self._require(), int(index), ctypes.byref(info))
        out = info.as_dict()
        out["centroid"] = np.array(out["centroid"])
        out["extent"] = np.array(out["extent"])
        return out

    def aggregate_shape(self, index):
        """(vertices (n_v, 3) m, faces (n_f, 3) int32) of aggregate `index`'s polyhedron."""
        info = self.aggregate(index)
        v = np.empty((info["n_vertices"], 3))
        f = np.empty((info["n_faces"], 3), dtype=np.int32)
        call(lib.adem_specimen_get_aggregate_shape, self._ptr, int(index), dptr(v), v.size,
             _i32p(f), f.size)
        return v, f

    def pebbles(self):
        """(pos (n, 3) m, radius (n,) m, aggregate (n,) int64), aggregate by aggregate."""
        p = self._require()
        n = lib.adem_specimen_pebble_count(p)
        pos, r = np.empty((n, 3)), np.empty(n)
        agg = np.empty(n, dtype=np.int64)
        call(lib.adem_specimen_get_pebbles, p, dptr(pos), dptr(r), _i64p(agg), n, None)
        return pos, r, agg

    def pebble_offsets(self):
        """int64 (n_aggregates + 1,): aggregate a owns pebbles [off[a], off[a+1])."""
        p = self._require()
        off = np.empty(lib.adem_specimen_aggregate_count(p) + 1, dtype=np.int64)
        call(lib.adem_specimen_get_pebble_offsets, p, _i64p(off), off.shape[0])
        return off

    def mastic(self):
        """Mastic ball centres, (n, 3) m."""
        p = self._require()
        n = lib.adem_specimen_mastic_count(p)
        pos = np.empty((n, 3))
        call(lib.adem_specimen_get_mastic, p, dptr(pos), n, None)
        return pos

    def bonds(self):
        """dict: body (n, 2) int64 specimen body indices, pebble (n, 2) int32 (-1 on a
        mastic side), type (n,) int32 (0 mastic-mastic, 1 mastic-aggregate)."""
        p = self._require()
        n = lib.adem_specimen_bond_count(p)
        body = np.empty((n, 2), dtype=np.int64)
        peb = np.empty((n, 2), dtype=np.int32)
        typ = np.empty(n, dtype=np.int32)
        call(lib.adem_specimen_get_bonds, p, _i64p(body), _i32p(peb), _i32p(typ), n, None)
        return {"body": body, "pebble": peb, "type": typ}

    # ------------------------------------------------------------ world

    def connectivity(self):
        """adem_specimen_connectivity (the mastic's clusters through the bonds) as a dict."""
        c = SpecimenConnectivity()
        call(lib.adem_specimen_connectivity_get, ctypes.byref(c), self._require())
        return c.as_dict()

    def add_to_world(self, world, aggregate_material, mastic_material):
        """Adds one clump per aggregate then all mastic balls to `world` and makes the
        specimen's bonds (the world needs a BurgersModel for (mastic, mastic) and (mastic,
        aggregate) first); returns the world id of body 0 (ids are consecutive, world id =
        first + body index)."""
        out = ctypes.c_int64()
        call(lib.adem_specimen_add_to_world, self._require(), world._require(),
             int(aggregate_material), int(mastic_material), ctypes.byref(out))
        return out.value

    def world_ids(self, first=0, count=None):
        """World ids (int64) of bodies [first, first + count) from the last add_to_world."""
        p = self._require()
        if count is None:
            count = lib.adem_specimen_aggregate_count(p) + lib.adem_specimen_mastic_count(p) \
                - int(first)
        out = np.empty(max(int(count), 0), dtype=np.int64)
        call(lib.adem_specimen_get_world_ids, p, int(first), int(count), _i64p(out),
             out.shape[0])
        return out

    # ------------------------------------------------------------ sections, compaction

    def section(self, point, normal, thickness=0.0):
        """The slab |normal . (x - point)| <= thickness / 2 as a new Specimen (thickness 0 =
        one mastic ball diameter)."""
        return Specimen._wrap(lib.adem_specimen_section, self._require(),
                              as_vec(point, 3, "point"), as_vec(normal, 3, "normal"),
                              float(thickness))

    def section_info(self):
        """adem_section_info as a dict."""
        info = SectionInfo()
        call(lib.adem_specimen_section_info, self._require(), ctypes.byref(info))
        out = info.as_dict()
        out["point"], out["normal"] = np.array(out["point"]), np.array(out["normal"])
        return out

    def plane_section(self, **plane_section_def_fields):
        """A true 2-D sample in the plane x[normal_axis] = position as a new Specimen
        (adem_specimen_plane_section_create); fields of adem_plane_section_def not given keep
        the C defaults (the x-z section at mid-y, one ball diameter thick)."""
        d = default_plane_section_def(**plane_section_def_fields)
        return Specimen._wrap(lib.adem_specimen_plane_section_create, self._require(),
                              ctypes.byref(d))

    def plane_section_stats(self):
        """adem_plane_section_stats of a plane section as a dict."""
        st = PlaneSectionStats()
        call(lib.adem_specimen_plane_section_stats_get, ctypes.byref(st), self._require())
        return st.as_dict()

    def slice(self, **slice_def_fields):
        """A 3-D slice with its stones cut flat at the two faces, its mastic filled anew, as a
        new Specimen (adem_specimen_slice_create, experimental); fields of adem_slice_def not
        given keep the C defaults (10 mm about the middle of y)."""
        d = default_slice_def(**slice_def_fields)
        return Specimen._wrap(lib.adem_specimen_slice_create, self._require(), ctypes.byref(d))

    def slice_stats(self):
        """adem_slice_stats of a slice made in this process, as a dict."""
        st = SliceStats()
        call(lib.adem_specimen_slice_stats_get, ctypes.byref(st), self._require())
        return st.as_dict()

    def section_polygon(self, index):
        """Cross-section polygon of aggregate `index` of a plane section: (n, 3) array, m."""
        p = self._require()
        n = _i32()
        call(lib.adem_specimen_get_section_polygon, p, int(index), None, 0, ctypes.byref(n))
        out = np.empty((n.value, 3))
        call(lib.adem_specimen_get_section_polygon, p, int(index), dptr(out), n.value, None)
        return out

    def compact(self, **compact_def_fields):
        """Compacts the aggregate skeleton with the engine (adem_specimen_compact), then
        (re)fills the mastic; fields of adem_compact_def not given keep the C defaults."""
        d = default_compact_def(**compact_def_fields)
        call(lib.adem_specimen_compact, self._require(), ctypes.byref(d))
        return self


__all__ = ["AggregateInfo", "CompactDef", "PlaneSectionDef", "PlaneSectionStats", "SectionInfo",
           "SliceDef", "SliceStats", "Specimen", "SpecimenConnectivity", "SpecimenDef",
           "SpecimenStats", "default_compact_def", "default_def", "default_plane_section_def",
           "default_slice_def"]
