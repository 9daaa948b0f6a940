"""ctypes mirrors of the public C structs, field for field in header order.

Enums are C ``int`` (``c_int``), ``size_t`` is ``c_size_t``. Every definition struct starts with
its ``uint32_t version``; fill it with the C ``*_def_init`` function (never by hand), so that
the defaults live in one place, the C library. tests/python/test_layout.py compares these
layouts with the C compiler's ``offsetof``/``sizeof``.
"""

import ctypes

_u32, _i32, _i64, _i, _d, _sz = (ctypes.c_uint32, ctypes.c_int32, ctypes.c_int64, ctypes.c_int,
                                 ctypes.c_double, ctypes.c_size_t)
_cd_p = ctypes.POINTER(ctypes.c_double)


class _Struct(ctypes.Structure):
    def as_dict(self):
        """Fields as Python values (arrays as tuples, nested structs as dicts)."""
        out = {}
        for name, _t in self._fields_:
            v = getattr(self, name)
            if isinstance(v, ctypes.Array):
                v = tuple(tuple(x) if isinstance(x, ctypes.Array) else x for x in v)
            elif isinstance(v, _Struct):
                v = v.as_dict()
            out[name] = v
        return out

    def __repr__(self):
        return "%s(%s)" % (type(self).__name__,
                           ", ".join("%s=%r" % kv for kv in self.as_dict().items()))


# ---------------------------------------------------------------- world.h

class WorldDef(_Struct):
    _fields_ = [("version", _u32), ("gravity", _d * 3), ("lo", _d * 3), ("hi", _d * 3),
                ("periodic", _i * 3), ("threads", _i), ("skin", _d)]


class MaterialDef(_Struct):
    _fields_ = [("version", _u32), ("density", _d), ("name", ctypes.c_char_p)]


class ClumpDef(_Struct):
    _fields_ = [("version", _u32), ("material", _i32), ("n_pebbles", _sz),
                ("pebble_pos", _cd_p), ("pebble_radius", _cd_p), ("resolution", _i)]


class MassProps(_Struct):
    _fields_ = [("mass", _d), ("volume", _d), ("centre", _d * 3), ("inertia", _d * 3),
                ("orientation", _d * 4)]


class WorldStats(_Struct):
    _fields_ = [("steps", _i64), ("time", _d), ("bodies", _i64), ("spheres", _i64),
                ("contacts", _i64), ("wall_contacts", _i64), ("neighbour_pairs", _i64),
                ("rebuilds", _i64), ("ke_trans", _d), ("ke_rot", _d), ("pe_gravity", _d),
                ("pe_elastic", _d), ("dt_last", _d)]


class WorldTimings(_Struct):
    _fields_ = [("integrate", _d), ("neighbour", _d), ("pair", _d), ("wall", _d),
                ("fixture", _d), ("total", _d), ("steps", _i64), ("busy", _d),
                ("busy_max", _d)]


class ContactInfo(_Struct):
    _fields_ = [("body", _i64 * 2), ("material", _i32 * 2), ("point", _d * 3),
                ("normal", _d * 3), ("force", _d * 3), ("overlap", _d), ("bond", _i32)]


# ---------------------------------------------------------------- contact.h

CONTACT_STATE_MAX = 16  # ADEM_CONTACT_STATE_MAX


class ContactState(_Struct):
    _fields_ = [("sphere", _i64 * 2), ("image", _i32 * 3), ("law", _i), ("width", _i32),
                ("state", _d * CONTACT_STATE_MAX)]


class LinearDef(_Struct):
    _fields_ = [("version", _u32), ("stiffness_mode", _i), ("kn", _d), ("ks", _d),
                ("emod", _d), ("kratio", _d), ("friction", _d), ("damping_mode", _i),
                ("damping", _d), ("clip_attraction", _i)]


class BurgersDef(_Struct):
    _fields_ = [("version", _u32), ("K_mn", _d), ("C_mn", _d), ("K_kn", _d), ("C_kn", _d),
                ("K_ms", _d), ("C_ms", _d), ("K_ks", _d), ("C_ks", _d), ("friction", _d),
                ("tension_mode", _i), ("tensile_strength", _d), ("shear_strength", _d),
                ("kelvin_update", _i)]


# ---------------------------------------------------------------- fixture.h

class PlaneDef(_Struct):
    _fields_ = [("version", _u32), ("point", _d * 3), ("normal", _d * 3),
                ("velocity", _d * 3), ("material", _i32), ("half_extent", _d * 2)]


class CylinderDef(_Struct):
    _fields_ = [("version", _u32), ("centre", _d * 3), ("axis", _d * 3), ("radius", _d),
                ("half_length", _d), ("velocity", _d * 3), ("angular_velocity", _d * 3),
                ("material", _i32)]


class WallContactInfo(_Struct):
    _fields_ = [("body", _i64), ("wall", _i32), ("point", _d * 3), ("normal", _d * 3),
                ("force", _d * 3), ("overlap", _d)]


# ---------------------------------------------------------------- integrator.h

class IntegratorDef(_Struct):
    _fields_ = [("version", _u32), ("dt", _d), ("safety", _d), ("auto_dt_interval", _i),
                ("local_damping", _d), ("density_scaling", _i), ("max_speed", _d),
                ("plane_axis", _i), ("min_body_mass", _d)]


# ---------------------------------------------------------------- material.h

class BurgersParams(_Struct):
    """Macro Burger's parameters: E1 (Pa), eta1 (Pa s), E2 (Pa), eta2 (Pa s)."""
    _fields_ = [("E1", _d), ("eta1", _d), ("E2", _d), ("eta2", _d)]

    def __iter__(self):
        return iter((self.E1, self.eta1, self.E2, self.eta2))


class CyclicLoadDef(_Struct):
    _fields_ = [("version", _u32), ("shape", _i), ("sigma_peak", _d), ("sigma_rest", _d),
                ("t_pulse", _d), ("t_rest", _d), ("n_cycles", _sz), ("n_segments", _sz),
                ("t_edge", _d)]


class BurgersSolverDef(_Struct):
    _fields_ = [("version", _u32), ("rtol", _d), ("atol", _d), ("max_steps", ctypes.c_long)]


class BurgersFitDef(_Struct):
    _fields_ = [("version", _u32), ("initial", BurgersParams), ("weighting", _i),
                ("relative_floor", _d), ("max_iter", _i), ("xtol", _d), ("ftol", _d),
                ("gtol", _d), ("max_condition", _d), ("solver", BurgersSolverDef)]


class BurgersFitResult(_Struct):
    _fields_ = [("params", BurgersParams), ("std_error", BurgersParams),
                ("log_cov", (_d * 4) * 4), ("initial", BurgersParams), ("rms", _d),
                ("rms_weighted", _d), ("r2", _d), ("condition", _d), ("iterations", _i),
                ("converged", _i), ("n", _sz)]


class CreepCsvDef(_Struct):
    _fields_ = [("version", _u32), ("delimiter", ctypes.c_char), ("time_column", _i),
                ("strain_column", _i), ("stress_column", _i), ("strain_kind", _i),
                ("height", _d), ("stress_unit", _i)]


class CreepData(_Struct):
    _fields_ = [("n", _sz), ("t", _cd_p), ("strain", _cd_p), ("stress", _cd_p)]


class BurgersMicro(_Struct):
    """Burger's contact parameters: Maxwell (m) and Kelvin (k), normal (n) and shear (s)."""
    _fields_ = [("K_mn", _d), ("C_mn", _d), ("K_kn", _d), ("C_kn", _d), ("K_ms", _d),
                ("C_ms", _d), ("K_ks", _d), ("C_ks", _d)]


# ---------------------------------------------------------------- wheel_tracking.h

class WheelDef(_Struct):
    _fields_ = [("version", _u32), ("radius", _d), ("width", _d), ("centre", _d * 3),
                ("axis", _d * 3), ("direction", _d * 3), ("travel", _d), ("pass_time", _d),
                ("drive", _i), ("reversal_fraction", _d), ("rolling", _i), ("load", _d),
                ("load_ramp_time", _d), ("start_delay", _d), ("contact_stiffness", _d),
                ("relax", _d), ("integral_time", _d), ("max_velocity", _d),
                ("material", _i32)]


class WheelState(_Struct):
    _fields_ = [("position", _d * 3), ("velocity", _d * 3), ("angular_velocity", _d * 3),
                ("clock", _d), ("load", _d), ("load_target", _d), ("servo_integral", _d),
                ("contacts", _i64), ("passes_done", _i64), ("crossings", _i64),
                ("crossing_height", _d), ("crossing_time", _d), ("crossing_load", _d),
                ("direction", _i)]


class WheelPass(_Struct):
    _fields_ = [("pass", _i64), ("t_begin", _d), ("t_end", _d), ("load_mean", _d),
                ("load_min", _d), ("load_max", _d), ("load_rms_error", _d),
                ("crossing_height", _d), ("crossing_load", _d), ("steps", _i64)]


class WheelTrackingDef(_Struct):
    _fields_ = [("version", _u32), ("specimen", _i), ("source", ctypes.c_void_p),
                ("slice_width", _d), ("section_thickness", _d), ("slice_thickness", _d),
                ("min_chip_area", _d),
                ("seed", ctypes.c_uint64), ("macro", BurgersParams), ("nu", _d),
                ("micro", BurgersMicro), ("micro_lambda", _d), ("micro_basis", _i),
                ("aggregate_stiffness", _d),
                ("aggregate_stiffness_ratio", _d), ("aggregate_friction", _d),
                ("wheel", WheelDef), ("patch_length", _d), ("rubber_fit", _i), ("wheel_friction", _d),
                ("mould_friction", _d), ("minutes", _d), ("passes", _i64),
                ("passes_per_minute", _d), ("lambda", _d), ("density_scale", _d),
                ("raise_light_bodies", _i), ("dt", _d), ("safety", _d),
                ("local_damping", _d), ("threads", _i)]


class WheelTrackingInfo(_Struct):
    _fields_ = [("passes_planned", _i64), ("lab_minutes", _d), ("lambda", _d),
                ("density_scale", _d), ("acceleration", _d), ("dt", _d),
                ("steps_per_pass", _i64), ("bodies", _i64), ("spheres", _i64),
                ("aggregates", _i64), ("mastic_balls", _i64), ("bonds", _i64),
                ("thickness", _d), ("wheel_load", _d), ("wheel_stiffness", _d),
                ("surface_spacing", _d), ("aggregate_stiffness", _d), ("lattice_factor", _d),
                ("micro", BurgersMicro), ("mass_added_fraction", _d), ("mass_max_factor", _d),
                ("plane_mode", _i), ("lo", _d * 3), ("hi", _d * 3),
                ("rubber_patch_mean", _d), ("rubber_patch_sd", _d), ("rubber_pressure", _d),
                ("rubber_deflection", _d)]


class WheelTrackingPass(_Struct):
    _fields_ = [("pass", _i64), ("lab_minutes", _d), ("rut", _d), ("settlement", _d),
                ("load_mean", _d), ("load_error_crossing", _d), ("load_error_mean", _d),
                ("patch", _d), ("pressure", _d), ("ke_ratio", _d), ("steps", _i64),
                ("wall_seconds", _d)]


class WheelTrackingAggregate(_Struct):
    _fields_ = [("body", _i64), ("sieve_size", _d), ("x0", _d * 3), ("dx", _d * 3),
                ("rotation", _d * 3)]


class WheelTrackingContacts(_Struct):
    _fields_ = [("type", _i), ("bonded", _i), ("count", _i64), ("fn_mean", _d),
                ("fn_p95", _d), ("fn_max", _d), ("fs_mean", _d)]


class WheelTrackingChain(_Struct):
    _fields_ = [("body", _i64 * 2), ("point", _d * 3), ("fn", _d)]


#: The structs of wheel_tracking.h (they embed material.h's, so they go with it).
WHEEL_TRACKING_STRUCTS = (WheelDef, WheelState, WheelPass, WheelTrackingDef, WheelTrackingInfo,
                          WheelTrackingPass, WheelTrackingAggregate, WheelTrackingContacts,
                          WheelTrackingChain)


# ---------------------------------------------------------------- io.h (snapshots)

class SnapshotDef(_Struct):
    _fields_ = [("version", _u32), ("one_file_per_step", _i), ("contacts", _i),
                ("deflate", _i)]


class IoExtra(_Struct):
    _fields_ = [("name", ctypes.c_char_p), ("data", ctypes.POINTER(_d)), ("n", ctypes.c_size_t)]


# The C name of every mirrored struct, for the layout test.
C_NAMES = {
    SnapshotDef: "adem_snapshot_def", IoExtra: "adem_io_extra",
    WorldDef: "adem_world_def", MaterialDef: "adem_material_def", ClumpDef: "adem_clump_def",
    MassProps: "adem_mass_props", WorldStats: "adem_world_stats",
    ContactInfo: "adem_contact_info", ContactState: "adem_contact_state",
    LinearDef: "adem_linear_def",
    BurgersDef: "adem_burgers_def", PlaneDef: "adem_plane_def",
    CylinderDef: "adem_cylinder_def", WallContactInfo: "adem_wall_contact_info",
    IntegratorDef: "adem_integrator_def", BurgersParams: "adem_burgers_params",
    CyclicLoadDef: "adem_cyclic_load_def", BurgersSolverDef: "adem_burgers_solver_def",
    BurgersFitDef: "adem_burgers_fit_def", BurgersFitResult: "adem_burgers_fit_result",
    CreepCsvDef: "adem_creep_csv_def", CreepData: "adem_creep_data",
    BurgersMicro: "adem_burgers_micro",
    WheelDef: "adem_wheel_def", WheelState: "adem_wheel_state", WheelPass: "adem_wheel_pass",
    WheelTrackingDef: "adem_wheel_tracking_def", WheelTrackingInfo: "adem_wheel_tracking_info",
    WheelTrackingPass: "adem_wheel_tracking_pass",
    WheelTrackingAggregate: "adem_wheel_tracking_aggregate",
    WheelTrackingContacts: "adem_wheel_tracking_contacts",
    WheelTrackingChain: "adem_wheel_tracking_chain",
}
